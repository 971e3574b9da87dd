//! The same scenario at several mode counts, side by side (docs/model.md "Pitfalls"): deflections and the first
//! separation converge by about 10 modes, but the plastic impulse (1/M = ΣΨₙ²/ρAL grows with N), contact-force peaks
//! (they carry m_u v² w″) and what follows an impact do not. The user is shown this rather than one number, with each
//! quantity's relative change from the previous mode count, flagged above [`CONVERGED_CHANGE`].

use rayon::prelude::*;
use serde::Serialize;

use crate::scenario::Scenario;
use crate::simulation::{EventKind, Integrator, Interval, RunOptions, SimError, simulate};

/// One mode count's results.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ConvergenceRow {
    pub modes: usize,
    pub first_separation: Option<Interval>,
    pub separation_count: usize,
    /// m.
    pub min_w_load: f64,
    /// N.
    pub max_contact_force: f64,
    /// N s, of the first landing (None without one).
    pub first_impulse: Option<f64>,
    pub steps: usize,
    pub complete: bool,
    /// The integrator that took the steps: under `auto` it may change with the mode count.
    pub integrator: Integrator,
    /// The relative change of each quantity from the previous row's mode count (None in the first row).
    pub change: Option<Changes>,
}

/// The largest relative change between two mode counts (1 %) that counts as converged.
pub const CONVERGED_CHANGE: f64 = 0.01;

/// Relative changes |b − a| / |b| of a row's quantities (b) from the previous row's (a). A quantity that one of the two
/// has and the other has not (a first flight, a first landing) changes by 1, as does one that goes from zero to
/// nonzero; none on either side is no change.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Changes {
    pub first_separation_start: f64,
    pub first_separation_end: f64,
    pub separation_count: f64,
    pub min_w_load: f64,
    pub max_contact_force: f64,
    pub first_impulse: f64,
    /// The quantities whose change exceeds [`CONVERGED_CHANGE`], by name (those of the fields above).
    pub unconverged: Vec<&'static str>,
}

impl Changes {
    fn between(a: &ConvergenceRow, b: &ConvergenceRow) -> Changes {
        let optional = |x: Option<f64>, y: Option<f64>| match (x, y) {
            (Some(x), Some(y)) => relative_change(x, y),
            (None, None) => 0.0,
            _ => 1.0,
        };
        let start = |r: &ConvergenceRow| r.first_separation.map(|i| i.xi_start);
        let end = |r: &ConvergenceRow| r.first_separation.map(|i| i.xi_end);
        let values = [
            ("first_separation_start", optional(start(a), start(b))),
            ("first_separation_end", optional(end(a), end(b))),
            (
                "separation_count",
                relative_change(a.separation_count as f64, b.separation_count as f64),
            ),
            ("min_w_load", relative_change(a.min_w_load, b.min_w_load)),
            (
                "max_contact_force",
                relative_change(a.max_contact_force, b.max_contact_force),
            ),
            ("first_impulse", optional(a.first_impulse, b.first_impulse)),
        ];
        Changes {
            first_separation_start: values[0].1,
            first_separation_end: values[1].1,
            separation_count: values[2].1,
            min_w_load: values[3].1,
            max_contact_force: values[4].1,
            first_impulse: values[5].1,
            unconverged: values
                .iter()
                .filter(|(_, change)| *change > CONVERGED_CHANGE)
                .map(|&(name, _)| name)
                .collect(),
        }
    }
}

/// |b − a| / |b|, 0 when both are 0 and 1 when only b is.
fn relative_change(a: f64, b: f64) -> f64 {
    if a == b {
        0.0
    } else if b == 0.0 {
        1.0
    } else {
        ((b - a) / b).abs()
    }
}

/// Runs `scenario` once per mode count, in parallel.
pub fn mode_convergence(
    scenario: &Scenario,
    mode_counts: &[usize],
) -> Result<Vec<ConvergenceRow>, SimError> {
    mode_counts
        .par_iter()
        .map(|&modes| {
            let mut s = scenario.clone();
            s.beam.modes = modes;
            let run = simulate(
                &s,
                &RunOptions {
                    samples: 0,
                    cancel: None,
                    ..RunOptions::default()
                },
            )?;
            Ok(ConvergenceRow {
                modes,
                first_separation: run.separations.first().copied(),
                separation_count: run.separations.len(),
                min_w_load: run.summary.min_w_load,
                max_contact_force: run.summary.max_contact_force,
                first_impulse: run
                    .events
                    .iter()
                    .find(|e| e.kind != EventKind::Separation)
                    .and_then(|e| e.impulse),
                steps: run.summary.steps,
                complete: run.complete,
                integrator: run.summary.integrator,
                change: None,
            })
        })
        .collect::<Result<Vec<_>, SimError>>()
        .map(with_changes)
}

/// Fills in each row's change from the row before.
fn with_changes(mut rows: Vec<ConvergenceRow>) -> Vec<ConvergenceRow> {
    for i in 1..rows.len() {
        rows[i].change = Some(Changes::between(&rows[i - 1], &rows[i]));
    }
    rows
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The pitfall itself, measured: the first separation is converged at 10 modes, the plastic impulse is not.
    #[test]
    fn first_separation_converges_but_the_impulse_does_not() {
        let rows = mode_convergence(&Scenario::default(), &[10, 20, 40]).unwrap();
        let start = |r: &ConvergenceRow| r.first_separation.unwrap().xi_start;
        assert!((start(&rows[0]) - start(&rows[2])).abs() < 1e-3 * start(&rows[2]));
        let impulse = |r: &ConvergenceRow| r.first_impulse.unwrap();
        assert!(impulse(&rows[0]) > 1.2 * impulse(&rows[2]), "{rows:?}");
        // And the verdict says so: from 20 to 40 modes the impulse is flagged, the deflection is not.
        assert!(rows[0].change.is_none());
        let last = rows[2].change.as_ref().unwrap();
        assert!(last.unconverged.contains(&"first_impulse"), "{last:?}");
        assert!(!last.unconverged.contains(&"min_w_load"), "{last:?}");
        let expected = (impulse(&rows[2]) - impulse(&rows[1])).abs() / impulse(&rows[2]);
        assert!((last.first_impulse - expected).abs() < 1e-15);
    }

    #[test]
    fn relative_changes_say_what_appeared() {
        assert_eq!(relative_change(2.0, 2.0), 0.0);
        assert_eq!(relative_change(0.0, 3.0), 1.0);
        assert_eq!(relative_change(3.0, 0.0), 1.0);
        assert!((relative_change(99.0, 100.0) - 0.01).abs() < 1e-15);
    }
}
