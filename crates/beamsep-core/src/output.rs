//! Results for scripts: JSON documents and CSV tables of runs, sweeps and mode-convergence studies.
//!
//! Every output says what made it ([`Provenance`]): the program's version and the full resolved scenario, as a table
//! with the preset's own keys, so that it can be saved as a `.toml` and rerun to the same result. JSON documents carry
//! them as `"version"` and `"scenario"`; CSV tables begin with `#` comment lines: a version line, then the scenario's
//! TOML, each line prefixed `# ` (with the prefix removed they are a preset file).

use std::io::Write;

use serde::Serialize;

use crate::convergence::ConvergenceRow;
use crate::scenario::{Scenario, format_number};
use crate::simulation::Run;
use crate::sweep::{SweepLayer, SweepPlan};

/// What made an output: the program version and the scenario exactly as it ran.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Provenance<'a> {
    /// The program version (the binary's `CARGO_PKG_VERSION`).
    pub version: &'a str,
    pub scenario: &'a Scenario,
}

impl Provenance<'_> {
    /// The `#` comment lines that open a CSV table: `# # beamsep VERSION`, then the scenario's TOML, each line
    /// prefixed `# ` (an empty line as a lone `#`), so that the lines with `# ` removed read back as a preset.
    fn write_csv_comments(&self, out: &mut impl Write) -> std::io::Result<()> {
        writeln!(out, "# # beamsep {}", self.version)?;
        for line in self.scenario.to_toml().lines() {
            if line.is_empty() {
                writeln!(out, "#")?;
            } else {
                writeln!(out, "# {line}")?;
            }
        }
        Ok(())
    }
}

/// Why a result could not be written.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    #[error("{0}")]
    Io(#[from] std::io::Error),
    #[error("{0}")]
    Csv(#[from] csv::Error),
    #[error("{0}")]
    Json(#[from] serde_json::Error),
    #[error("refusing to write a non-finite number ({what})")]
    NonFinite { what: String },
}

impl OutputError {
    /// The reader closed the pipe (`beamsep run | head`): not a failure worth a message.
    pub fn is_broken_pipe(&self) -> bool {
        use std::io::ErrorKind::BrokenPipe;
        match self {
            OutputError::Io(e) => e.kind() == BrokenPipe,
            OutputError::Csv(e) => {
                matches!(e.kind(), csv::ErrorKind::Io(io) if io.kind() == BrokenPipe)
            }
            OutputError::Json(e) => e.io_error_kind() == Some(BrokenPipe),
            OutputError::NonFinite { .. } => false,
        }
    }
}

#[derive(Serialize)]
struct RunDocument<'a> {
    #[serde(flatten)]
    provenance: &'a Provenance<'a>,
    /// The scenario's name, also at the top for a quick look.
    name: &'a str,
    #[serde(flatten)]
    run: &'a Run,
}

/// Writes the JSON document of one run (version, scenario, name, separations, events, series, summary, warnings),
/// pretty-printed and ended by a newline, straight to `out` (no document tree is built, so a long series costs no
/// second copy).
pub fn write_run_json(
    run: &Run,
    provenance: &Provenance,
    mut out: impl Write,
) -> Result<(), OutputError> {
    check_finite(run)?;
    let doc = RunDocument {
        provenance,
        name: &provenance.scenario.name,
        run,
    };
    serde_json::to_writer_pretty(&mut out, &doc)?;
    writeln!(out)?;
    Ok(())
}

/// Writes `value` pretty-printed and ended by a newline.
fn write_json(value: &impl Serialize, mut out: impl Write) -> Result<(), OutputError> {
    serde_json::to_writer_pretty(&mut out, value)?;
    writeln!(out)?;
    Ok(())
}

/// The series of one run as CSV, one row per sample, with a header, after the provenance comments.
pub fn write_run_csv(
    run: &Run,
    provenance: &Provenance,
    mut out: impl Write,
) -> Result<(), OutputError> {
    check_finite(run)?;
    provenance.write_csv_comments(&mut out)?;
    let mut csv = csv::Writer::from_writer(out);
    csv.write_record([
        "t",
        "xi",
        "w_load",
        "u",
        "z",
        "contact_force",
        "w_midspan",
        "in_contact",
    ])?;
    let s = &run.series;
    for i in 0..s.len() {
        let numbers = [
            s.t[i],
            s.xi[i],
            s.w_load[i],
            s.u[i],
            s.z[i],
            s.contact_force[i],
            s.w_midspan[i],
        ];
        let mut row: Vec<String> = numbers.into_iter().map(csv_number).collect();
        row.push(u8::from(s.in_contact[i]).to_string());
        csv.write_record(&row)?;
    }
    csv.flush()?;
    Ok(())
}

#[derive(Serialize)]
struct SweepDocument<'a> {
    #[serde(flatten)]
    provenance: &'a Provenance<'a>,
    param: &'a str,
    #[serde(skip_serializing_if = "Option::is_none")]
    overlay: Option<&'a str>,
    /// The runs of the first layer (the only one without an overlay).
    runs: &'a [crate::sweep::SweepRun],
    #[serde(skip_serializing_if = "Option::is_none")]
    layers: Option<&'a [SweepLayer]>,
}

/// Writes `{"version", "scenario", "param": KEY, "runs": [{"value", "separations"}]}`, plus `overlay` and `layers` when
/// the sweep has an overlay.
pub fn write_sweep_json(
    plan: &SweepPlan,
    layers: &[SweepLayer],
    provenance: &Provenance,
    out: impl Write,
) -> Result<(), OutputError> {
    let doc = SweepDocument {
        provenance,
        param: &plan.param,
        overlay: plan.overlay.as_deref(),
        runs: layers.first().map_or(&[], |l| l.runs.as_slice()),
        layers: plan.overlay.is_some().then_some(layers),
    };
    write_json(&doc, out)
}

#[derive(Serialize)]
struct ConvergenceDocument<'a> {
    #[serde(flatten)]
    provenance: &'a Provenance<'a>,
    rows: &'a [ConvergenceRow],
}

/// Writes `{"version", "scenario", "rows": [...]}`, one row per mode count.
pub fn write_convergence_json(
    rows: &[ConvergenceRow],
    provenance: &Provenance,
    out: impl Write,
) -> Result<(), OutputError> {
    write_json(&ConvergenceDocument { provenance, rows }, out)
}

/// One row per separation interval (a run without separation has one row with empty interval fields), after the
/// provenance comments; the overlay column is there only when the sweep has an overlay.
pub fn write_sweep_csv(
    plan: &SweepPlan,
    layers: &[SweepLayer],
    provenance: &Provenance,
    mut out: impl Write,
) -> Result<(), OutputError> {
    provenance.write_csv_comments(&mut out)?;
    let mut csv = csv::Writer::from_writer(out);
    let mut header = vec![plan.param.clone()];
    header.extend(plan.overlay.clone());
    header.extend(["xi_start", "xi_end", "t_start", "t_end"].map(String::from));
    csv.write_record(&header)?;
    for layer in layers {
        for run in &layer.runs {
            let mut lead = vec![csv_number(run.value)];
            if plan.overlay.is_some() {
                lead.push(layer.overlay_value.clone().unwrap_or_default());
            }
            if run.separations.is_empty() {
                csv.write_record(
                    lead.iter()
                        .cloned()
                        .chain(std::iter::repeat_n(String::new(), 4)),
                )?;
            }
            for s in &run.separations {
                let interval = [s.xi_start, s.xi_end, s.t_start, s.t_end].map(csv_number);
                csv.write_record(lead.iter().cloned().chain(interval))?;
            }
        }
    }
    csv.flush()?;
    Ok(())
}

/// One row per mode count, after the provenance comments; the interval and impulse fields are empty where there is
/// none.
pub fn write_convergence_csv(
    rows: &[ConvergenceRow],
    provenance: &Provenance,
    mut out: impl Write,
) -> Result<(), OutputError> {
    provenance.write_csv_comments(&mut out)?;
    let mut csv = csv::Writer::from_writer(out);
    csv.write_record([
        "modes",
        "first_xi_start",
        "first_xi_end",
        "separation_count",
        "min_w_load",
        "max_contact_force",
        "first_impulse",
        "steps",
        "complete",
    ])?;
    for r in rows {
        let optional = |x: Option<f64>| x.map(csv_number).unwrap_or_default();
        csv.write_record([
            r.modes.to_string(),
            optional(r.first_separation.map(|i| i.xi_start)),
            optional(r.first_separation.map(|i| i.xi_end)),
            r.separation_count.to_string(),
            csv_number(r.min_w_load),
            csv_number(r.max_contact_force),
            optional(r.first_impulse),
            r.steps.to_string(),
            u8::from(r.complete).to_string(),
        ])?;
    }
    csv.flush()?;
    Ok(())
}

/// A number in a CSV cell: the shortest text that reads back to the same `f64`, plain between 0.001 and 10⁷ and
/// in scientific notation outside (`1.5e-9`, not `0.0000000015`), which every CSV reader parses.
fn csv_number(x: f64) -> String {
    format_number(x)
}

fn check_finite(run: &Run) -> Result<(), OutputError> {
    let s = &run.series;
    let columns = [
        ("t", &s.t),
        ("xi", &s.xi),
        ("w_load", &s.w_load),
        ("u", &s.u),
        ("z", &s.z),
        ("contact_force", &s.contact_force),
        ("w_midspan", &s.w_midspan),
    ];
    for (name, column) in columns {
        if let Some(i) = column.iter().position(|x| !x.is_finite()) {
            return Err(OutputError::NonFinite {
                what: format!("series.{name}[{i}]"),
            });
        }
    }
    let m = &run.summary;
    for (name, x) in [
        ("max_contact_force", m.max_contact_force),
        ("min_contact_force", m.min_contact_force),
        ("min_w_load", m.min_w_load),
        ("max_abs_w_midspan", m.max_abs_w_midspan),
    ] {
        if !x.is_finite() {
            return Err(OutputError::NonFinite {
                what: format!("summary.{name}"),
            });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_numbers_read_back_exactly_and_tiny_ones_in_scientific_notation() {
        for (x, text) in [
            (1.5e-9, "1.5e-9"),
            (-3.25e-6, "-3.25e-6"),
            (0.1 + 0.2, "0.30000000000000004"),
            (12026.463335195935, "12026.463335195935"),
            (0.0, "0"),
            (2.5e9, "2.5e9"),
        ] {
            assert_eq!(csv_number(x), text);
            assert_eq!(text.parse::<f64>(), Ok(x));
        }
    }
}
