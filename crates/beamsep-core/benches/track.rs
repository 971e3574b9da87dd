//! Reading a track profile's CSV: 10⁴ to 10⁶ rows of x, r (a 1 km track sampled every millimetre is 10⁶ rows), each
//! parsed, given its line and splined. The time should grow with the rows, not their square.
//!
//! `cargo bench -p beamsep-core --bench track`

use beamsep_core::track::{Coverage, FileProfile};

fn main() {
    divan::main();
}

/// `rows` rows 1 mm apart of a gentle sine (1 mm high, 2 m long), with a header and a comment every thousand rows.
fn profile_text(rows: usize) -> String {
    let mut text = String::from("x, r\n");
    for i in 0..rows {
        if i % 1000 == 0 {
            text.push_str("# another metre\n");
        }
        let x = i as f64 * 1e-3;
        text.push_str(&format!(
            "{x},{}\n",
            1e-3 * (std::f64::consts::PI * x).sin()
        ));
    }
    text
}

#[divan::bench(args = [10_000, 100_000, 1_000_000], sample_count = 5)]
fn parse(bencher: divan::Bencher, rows: usize) {
    let text = profile_text(rows);
    let coverage = Coverage {
        from: 0.0,
        to: (rows - 1) as f64 * 1e-3,
    };
    bencher.bench(|| FileProfile::parse(divan::black_box(&text), "bench.csv", coverage).unwrap());
}
