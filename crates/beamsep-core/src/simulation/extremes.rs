//! The summary's extremes of a run: each wheel's largest and least contact force and lowest deflection under it, and
//! the largest |w_midspan| and |a_midspan|, observed at every step end and event and looked for inside each step on
//! its dense output, refined by golden-section search, so that they depend neither on the series' samples nor on
//! where the steps end.

use nalgebra::DVector;

use super::deck::Deck;
use super::dynamics::{Dynamics, Place};
use super::run::Summary;
use crate::integrate::DenseOutput;
use crate::numeric::golden_section_max;

/// Interior points per step (or part of a step up to an event) at which the summary's extremes are sampled on the
/// dense output besides its ends; an interior sampled extreme that may beat the run's so far is then refined by a
/// golden-section search, so that the extremes depend neither on the series' samples nor on where the steps end.
const EXTREME_SAMPLES: usize = 4;
/// Where an extreme sampled at an end of the interval is probed, as a fraction of the sampling interval from that end:
/// a larger value there means the function peaks just inside.
const END_PROBE: f64 = 1e-3;
/// Golden-section steps of that refinement: they shrink the bracket (two sampling intervals) by 0.618²⁴ ≈ 1e-5, so a
/// smooth extreme is off by about 1e-10 of the function's curvature across the bracket.
const EXTREME_ITERATIONS: usize = 24;

/// The extremes so far, and the scratch of their search.
pub(super) struct Extremes {
    wheels: usize,
    /// The extremes, signed so that larger is more extreme ([`Extremes::values_at`]): per wheel F, −F, −w_load
    /// (K entries each), then |w_midspan|, then |a_midspan|.
    values: Vec<f64>,
    /// Scratch of the extremes' sampling ((EXTREME_SAMPLES + 2) × extremes) and of one evaluation.
    samples: Vec<f64>,
    now: Vec<f64>,
}

impl Extremes {
    /// None yet: −∞ for the wheels' (a wheel that never reaches the beam has none), 0 for the midspan's.
    pub(super) fn new(wheels: usize) -> Extremes {
        let count = 3 * wheels + 2;
        let mut values = vec![f64::NEG_INFINITY; count];
        values[3 * wheels] = 0.0;
        values[3 * wheels + 1] = 0.0;
        Extremes {
            wheels,
            values,
            samples: vec![0.0; (EXTREME_SAMPLES + 2) * count],
            now: vec![0.0; count],
        }
    }

    /// The largest |w_midspan| so far (m).
    pub(super) fn w_midspan(&self) -> f64 {
        self.values[3 * self.wheels]
    }

    /// The largest |a_midspan| so far (m/s²).
    pub(super) fn a_midspan(&self) -> f64 {
        self.values[3 * self.wheels + 1]
    }

    /// Updates the extremes with a state whose values `dynamics` holds and whose deflection at midspan is `midspan`.
    pub(super) fn observe(&mut self, dynamics: &Dynamics, midspan: f64) {
        let wheels = self.wheels;
        for k in 0..wheels {
            if dynamics.places[k] != Place::OnBeam {
                continue;
            }
            let v = dynamics.values[k];
            let e = &mut self.values;
            e[k] = e[k].max(v.force);
            e[wheels + k] = e[wheels + k].max(-v.force);
            e[2 * wheels + k] = e[2 * wheels + k].max(-v.w);
        }
        self.values[3 * wheels] = self.values[3 * wheels].max(midspan.abs());
    }

    /// Like [`Extremes::observe`] for the filtered midspan acceleration `a`, at a step end or an event.
    pub(super) fn observe_acceleration(&mut self, a: f64) {
        let slot = 3 * self.wheels + 1;
        self.values[slot] = self.values[slot].max(a);
    }

    /// Looks for the summary's extremes inside [t0, until] of a prepared step ([`EXTREME_SAMPLES`]): an interior
    /// sampled extreme v with neighbours v₋, v₊ is refined when v + max(v − v₋, v − v₊) could beat the extreme so far.
    /// That margin is safe for a function close to a parabola over the two intervals: its peak exceeds the largest of
    /// three equally spaced samples by at most a quarter of the larger difference. `y` is scratch of the state's size.
    pub(super) fn refine<D: DenseOutput>(
        &mut self,
        step: &D,
        until: f64,
        dynamics: &mut Dynamics,
        deck: &mut Deck,
        y: &mut DVector<f64>,
    ) {
        let t0 = step.t0();
        if until <= t0 {
            return;
        }
        let (count, wheels) = (self.values.len(), self.wheels);
        let points = EXTREME_SAMPLES + 2;
        let time = |k: usize| t0 + (until - t0) * (k as f64 / (points - 1) as f64);
        for (k, sample) in self.samples.chunks_exact_mut(count).enumerate() {
            Self::values_at(&mut self.now, step, time(k), y, dynamics, deck);
            sample.copy_from_slice(&self.now);
        }
        let samples = &self.samples;
        let at = |k: usize, which: usize| samples[k * count + which];
        for which in 0..count {
            let (k, v) = (0..points)
                .map(|k| at(k, which))
                .enumerate()
                .max_by(|a, b| a.1.total_cmp(&b.1))
                .expect("at least two samples");
            if v == f64::NEG_INFINITY {
                // The wheel was off the beam.
                continue;
            }
            // The bracket around the sampled extreme; at an end of the interval, that end and its neighbour, searched
            // only if the function still rises into the interval there (else the extreme is the end itself).
            let at_end = k == 0 || k == points - 1;
            let (left, right) = match k {
                0 => (0, 1),
                _ if at_end => (k - 1, k),
                _ => (k - 1, k + 1),
            };
            let margin = (v - at(left, which)).max(v - at(right, which));
            if v + margin <= self.values[which] {
                continue;
            }
            // |w_midspan| needs the modal coordinates only: not the contact forces nor the deck acceleration that
            // `values_at` evaluates for the other extremes (the same sum, so the same value).
            let midspan_only = which == 3 * wheels;
            let now = &mut self.now;
            let mut value_at = |t: f64| {
                if midspan_only {
                    step.interpolate(t, y);
                    return deck.midspan_deflection(y).abs();
                }
                Self::values_at(now, step, t, y, dynamics, deck);
                now[which]
            };
            if at_end {
                let inner = if k == 0 { right } else { left };
                let probe = time(k) + END_PROBE * (time(inner) - time(k));
                if value_at(probe) <= v {
                    continue;
                }
            }
            let bracket = (time(left), time(right));
            let found = golden_section_max(&mut value_at, bracket, EXTREME_ITERATIONS, None);
            self.values[which] = self.values[which].max(v.max(found.lower.1).max(found.upper.1));
        }
    }

    /// The summary's extremes at t on the step's dense output, into `now`, each signed so that larger is more
    /// extreme: per wheel F, −F, −w_load (−∞ for a wheel off the beam), then |w_midspan| and |a_midspan|.
    fn values_at<D: DenseOutput>(
        now: &mut [f64],
        step: &D,
        t: f64,
        y: &mut DVector<f64>,
        dynamics: &mut Dynamics,
        deck: &mut Deck,
    ) {
        step.interpolate(t, y);
        dynamics.evaluate(t, y);
        let wheels = dynamics.places.len();
        for k in 0..wheels {
            let (f, w) = if dynamics.places[k] == Place::OnBeam {
                let v = dynamics.values[k];
                (v.force, v.w)
            } else {
                (f64::NAN, f64::NAN)
            };
            let off = |x: f64| if x.is_nan() { f64::NEG_INFINITY } else { x };
            now[k] = off(f);
            now[wheels + k] = off(-f);
            now[2 * wheels + k] = off(-w);
        }
        now[3 * wheels] = deck.midspan_deflection(y).abs();
        now[3 * wheels + 1] = deck.fresh_acceleration(dynamics, t, y).abs();
    }

    /// Wheel k's largest and least contact force (N), None if it never was on the beam.
    pub(super) fn contact_force_range(&self, k: usize) -> (Option<f64>, Option<f64>) {
        let e = &self.values;
        let finite = |x: f64| x.is_finite().then_some(x);
        // + 0.0 turns the −0 of a force that fell to exactly zero into 0.
        (finite(e[k]), finite(-e[self.wheels + k] + 0.0))
    }

    /// The summary's extremes over the whole train.
    pub(super) fn summarize(&self, summary: &mut Summary) {
        let (e, wheels) = (&self.values, self.wheels);
        let most = |range: std::ops::Range<usize>| {
            e[range].iter().copied().fold(f64::NEG_INFINITY, f64::max)
        };
        summary.max_contact_force = most(0..wheels);
        summary.min_contact_force = -most(wheels..2 * wheels) + 0.0;
        summary.min_w_load = -most(2 * wheels..3 * wheels) + 0.0;
        summary.max_abs_w_midspan = e[3 * wheels];
        summary.max_abs_a_midspan = e[3 * wheels + 1];
    }
}

#[cfg(test)]
mod tests {
    use crate::scenario::{ContactLaw, Scenario, SolverMethod};
    use crate::simulation::{RunOptions, simulate};

    /// The summary's extremes are found on the dense output, so 2 samples give the same extremes as 100001 (which
    /// sample the same steps' interpolants every 45 ns at 360 km/h), to the golden-section search's 1e-10 or so, with
    /// and without impacts, with the flights in closed form (`auto`) and with DOPRI5 too.
    #[test]
    fn extremes_do_not_depend_on_the_samples() {
        for (law, method) in [
            (ContactLaw::Plastic, SolverMethod::Auto),
            (ContactLaw::Plastic, SolverMethod::Dop853),
            (ContactLaw::Bilateral, SolverMethod::Dop853),
            (ContactLaw::Plastic, SolverMethod::Dopri5),
        ] {
            let mut s = Scenario::default();
            s.contact.law = law;
            s.solver.method = method;
            let summary = |samples| {
                let options = RunOptions {
                    samples,
                    ..RunOptions::default()
                };
                simulate(&s, &options).unwrap().summary
            };
            let (few, many) = (summary(2), summary(100_001));
            assert_eq!(few.steps, many.steps);
            let close = |a: f64, b: f64| (a - b).abs() <= 1e-8 * b.abs();
            assert!(
                close(few.max_contact_force, many.max_contact_force)
                    && close(few.min_contact_force, many.min_contact_force)
                    && close(few.min_w_load, many.min_w_load)
                    && close(few.max_abs_w_midspan, many.max_abs_w_midspan),
                "{law} {method}: {few:?} vs {many:?}"
            );
        }
    }
}
