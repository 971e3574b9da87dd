//! `beamsep modes`: the beam's natural frequencies as a user reads them, checked against closed forms.

#[path = "common/binary.rs"]
mod binary;
use binary::{run_beamsep, stderr};

use std::f64::consts::PI;
use std::path::Path;

/// The paper's beam: EI = 63 000 N m², ρA = 20.245 kg/m.
fn hz(beta_l: f64, span: f64) -> f64 {
    (beta_l / span).powi(2) * (63_000.0_f64 / 20.245).sqrt() / (2.0 * PI)
}

fn json(args: &[&str]) -> serde_json::Value {
    let output = run_beamsep(Path::new("."), args);
    assert!(output.status.success(), "{}", stderr(&output));
    serde_json::from_slice(&output.stdout).expect("JSON")
}

/// Two equal pinned spans of 4.5 m: the pinned-pinned span's βL = π, 2π and the fixed-pinned span's 3.92660231,
/// 7.06858275 (tan βL = tanh βL), alternating.
#[test]
fn two_equal_spans_print_the_closed_form_frequencies_in_json() {
    let out = json(&[
        "modes",
        "--format",
        "json",
        "--set",
        "beam.spans=[4.5, 4.5]",
        "--set",
        "beam.modes=4",
    ]);
    let got: Vec<f64> = out["frequencies_hz"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    let want = [PI, 3.926_602_31, 2.0 * PI, 7.068_582_75].map(|b| hz(b, 4.5));
    assert_eq!(got.len(), 4);
    for (g, w) in got.iter().zip(want) {
        assert!((g - w).abs() < 1e-8 * w, "{g} vs {w}");
    }
    assert!(out.get("shapes").is_none());
}

/// `--shapes 3` samples the default span's shapes at the entry, midspan and the exit: √2 sin(nπx/L).
#[test]
fn shapes_are_sampled_along_the_beam() {
    let out = json(&["modes", "--format", "json", "--shapes", "3"]);
    let x: Vec<f64> = serde_json::from_value(out["x_m"].clone()).unwrap();
    assert_eq!(x, [0.0, 2.25, 4.5]);
    let shapes: Vec<Vec<f64>> = serde_json::from_value(out["shapes"].clone()).unwrap();
    assert_eq!(shapes.len(), 10);
    for (n, shape) in shapes.iter().enumerate() {
        let want = 2f64.sqrt() * ((n + 1) as f64 * PI / 2.0).sin();
        assert!((shape[1] - want).abs() < 1e-12, "mode {}: {shape:?}", n + 1);
        assert!(
            shape[0].abs() < 1e-12 && shape[2].abs() < 1e-12,
            "{shape:?}"
        );
    }
}

/// The text table names the beam and lists the first frequency of the paper's beam, 4.327 Hz.
#[test]
fn the_text_table_names_the_beam_and_lists_each_mode() {
    let output = run_beamsep(Path::new("."), &["modes"]);
    assert!(output.status.success(), "{}", stderr(&output));
    let text = String::from_utf8(output.stdout).unwrap();
    assert!(
        text.contains("10 modes of a beam of 4.5 m over 1 span"),
        "{text}"
    );
    let first = text.lines().nth(2).unwrap();
    assert!(
        first.trim_start().starts_with("1 ") && first.contains(&format!("{:.6}", hz(PI, 4.5))),
        "{text}"
    );
}

/// A bad key and a bad --shapes are refused with the key or flag named.
#[test]
fn bad_input_is_refused_by_name() {
    let output = run_beamsep(Path::new("."), &["modes", "--set", "beam.spans=[4, -1]"]);
    assert_eq!(output.status.code(), Some(1));
    assert!(
        stderr(&output).contains("beam.spans"),
        "{}",
        stderr(&output)
    );
    let output = run_beamsep(Path::new("."), &["modes", "--shapes", "1"]);
    assert_eq!(output.status.code(), Some(2));
    assert!(stderr(&output).contains("--shapes"), "{}", stderr(&output));
}
