//! `beamsep modes`: the beam's natural frequencies (and, with `--shapes N`, its mode shapes), for reading before a
//! run.

use super::*;
use beamsep_core::beam::{Basis, ModalBasis};

/// The most points a shape may be sampled at.
const MAX_SHAPE_POINTS: usize = 100_000;

#[derive(Clone, Copy, Debug, PartialEq, ValueEnum)]
pub(super) enum ModesFormat {
    /// A table for people: each mode's frequency, then the shapes.
    Text,
    /// An object with `frequencies_hz` (ascending) and, with --shapes, `x_m` and `shapes`.
    Json,
}

#[derive(Args, Debug)]
pub(super) struct ModesArgs {
    #[command(flatten)]
    scenario: ScenarioArgs,
    /// The output format.
    #[arg(long, value_enum, default_value_t = ModesFormat::Text)]
    format: ModesFormat,
    /// Also sample each shape ψₙ (normalised so that ∫ψₙ² dx = L) at N evenly spaced points from the entry to the
    /// exit, N from 2 to 100000.
    #[arg(long, value_name = "N", value_parser = parse_shape_points)]
    shapes: Option<usize>,
}

fn parse_shape_points(text: &str) -> Result<usize, String> {
    let points: usize = text
        .parse()
        .map_err(|_| format!("expected a whole number from 2 to {MAX_SHAPE_POINTS}"))?;
    if !(2..=MAX_SHAPE_POINTS).contains(&points) {
        return Err(format!("from 2 to {MAX_SHAPE_POINTS} points"));
    }
    Ok(points)
}

/// The frequencies (Hz) and, for `points`, x (m) and each mode's shape at those x.
fn modes_of(scenario: &Scenario, points: Option<usize>) -> (Vec<f64>, Vec<f64>, Vec<Vec<f64>>) {
    let basis = Basis::new(&scenario.beam);
    let hz: Vec<f64> = basis
        .angular_frequencies()
        .iter()
        .map(|w| w / std::f64::consts::TAU)
        .collect();
    let Some(points) = points else {
        return (hz, Vec::new(), Vec::new());
    };
    let length = basis.length();
    let x: Vec<f64> = (0..points)
        .map(|i| length * i as f64 / (points - 1) as f64)
        .collect();
    let mut shapes = vec![Vec::with_capacity(points); basis.count()];
    let mut psi = vec![0.0; basis.count()];
    for &x in &x {
        basis.values(x, &mut psi);
        for (shape, value) in shapes.iter_mut().zip(&psi) {
            shape.push(*value);
        }
    }
    (hz, x, shapes)
}

pub(super) fn modes(args: ModesArgs) -> anyhow::Result<()> {
    let scenario = args.scenario.scenario()?;
    let (hz, x, shapes) = modes_of(&scenario, args.shapes);
    let mut out = std::io::BufWriter::new(std::io::stdout().lock());
    match args.format {
        ModesFormat::Json => {
            let mut object = serde_json::json!({ "frequencies_hz": hz });
            if args.shapes.is_some() {
                object["x_m"] = serde_json::json!(x);
                object["shapes"] = serde_json::json!(shapes);
            }
            serde_json::to_writer_pretty(&mut out, &object)?;
            writeln!(out)?;
        }
        ModesFormat::Text => {
            let b = &scenario.beam;
            let spans = b.span_lengths();
            let spans_text: Vec<String> = spans.iter().map(|l| format_number(*l)).collect();
            writeln!(
                out,
                "{} modes of a beam of {} m over {} span{} [{}] m, {}",
                hz.len(),
                format_number(b.length),
                spans.len(),
                if spans.len() == 1 { "" } else { "s" },
                spans_text.join(", "),
                b.supports
            )?;
            writeln!(out, "{:>5}  {:>14}", "mode", "f (Hz)")?;
            for (n, f) in hz.iter().enumerate() {
                writeln!(out, "{:>5}  {:>14}", n + 1, format!("{f:.6}"))?;
            }
            if args.shapes.is_some() {
                writeln!(out)?;
                write!(out, "{:>12}", "x (m)")?;
                for n in 1..=shapes.len() {
                    write!(out, "  {:>12}", format!("ψ{n}"))?;
                }
                writeln!(out)?;
                for (i, x) in x.iter().enumerate() {
                    write!(out, "{x:>12.6}")?;
                    for shape in &shapes {
                        write!(out, "  {:>12.6}", shape[i])?;
                    }
                    writeln!(out)?;
                }
            }
        }
    }
    Ok(out.flush()?)
}
