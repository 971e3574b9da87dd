//! The same scenario at several mode counts, side by side (docs/model.md "Pitfalls"): deflections and the first
//! separation converge by about 10 modes, but the plastic impulse (1/M = ΣΨₙ²/ρAL grows with N), contact-force peaks
//! (they carry m_u v² w″) and what follows an impact do not. The user is shown this rather than one number.

use rayon::prelude::*;
use serde::Serialize;

use crate::scenario::Scenario;
use crate::simulation::{EventKind, Interval, RunOptions, SimError, simulate};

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
            })
        })
        .collect()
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
    }
}
