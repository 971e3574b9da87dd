//! The event functions of each wheel (the contact force, the gap and its rate, the Hertz compression) and the location
//! of the first event inside a step, on its dense output.

use super::dynamics::{Dynamics, Phase, PointValues};
use super::event_loop::Simulation;
use super::flight::RATE_WEIGHT;
use crate::integrate::{Crossing, DenseOutput, find_crossing_with_ends};

/// Interior points per step at which the event functions are sampled besides the ends, so that a contact force or a
/// gap that dips through zero and back inside one step is still seen: where an event is near (in flight, or a
/// contact force below half the static weight at an end of the step) a dip at least a quarter of a step wide is found,
/// elsewhere one at least half a step wide (a step is about a tenth of the highest mode's period); a shorter graze can
/// be missed unless its sampled minimum comes near zero.
const EVENT_SAMPLES_NEAR: usize = 3;
const EVENT_SAMPLES_FAR: usize = 1;

/// The wheels' event functions, and how finely their roots are located.
#[derive(Clone, Copy, Debug)]
pub(super) struct EventFunctions {
    /// The landing's gap tolerance (m): a landing is where the gap reaches −tolerance (`solver.atol`).
    pub(super) gap_tolerance: f64,
    /// The tolerance of an event's time (s), `solver.event_tolerance`.
    pub(super) time_tolerance: f64,
}

impl EventFunctions {
    /// Whether wheel k can have an event now: on the beam or riding a slab, and in flight or under a law that lets it
    /// separate.
    pub(super) fn may_have_event(dynamics: &Dynamics, k: usize) -> bool {
        !dynamics.rests_off_beam(k)
            && (dynamics.phases[k] == Phase::Flight || dynamics.model.law.allows_separation())
    }

    /// Wheel k's event function: the contact force in rigid contact; in flight max(gap + tolerance, RATE_WEIGHT ·
    /// (u̇ − ẇ)); with a Hertz contact the compression δ = −gap in contact and the gap in flight. Each falls through
    /// zero at the wheel's event.
    pub(super) fn value(&self, dynamics: &Dynamics, k: usize, v: &PointValues) -> f64 {
        match (dynamics.phases[k], dynamics.model.hertz.is_some()) {
            (Phase::Contact, true) => -v.gap,
            (Phase::Flight, true) => v.gap,
            (Phase::Contact, false) => v.force,
            (Phase::Flight, false) => (v.gap + self.gap_tolerance).max(RATE_WEIGHT * v.gap_rate),
        }
    }

    /// The least event function over the wheels that may have an event (+∞ if none may).
    pub(super) fn least(&self, dynamics: &Dynamics, values: &[PointValues]) -> f64 {
        (0..values.len())
            .filter(|&k| Self::may_have_event(dynamics, k))
            .map(|k| self.value(dynamics, k, &values[k]))
            .fold(f64::INFINITY, f64::min)
    }
}

impl Simulation<'_, '_> {
    /// The first event inside the step, if any, of any wheel: the root of the least of the wheels' event functions
    /// ([`EventFunctions::value`]), so the earliest wheel's. For a landing, the first instant at which the gap is at
    /// or below −tolerance (so that a gap starting at zero after separation is not taken for a landing) while closing,
    /// u̇ − ẇ ≤ 0.
    ///
    /// The landing's event function is max(gap + tolerance, RATE_WEIGHT · (u̇ − ẇ)), which is ≤ 0 exactly where both
    /// are. The gap alone is not enough: just after a separation the true gap opens like (t − t_s)³ (the force, and so
    /// the relative acceleration, is zero there), while the computed gap u − Ψq carries the integration error of u and
    /// of every q, bounded per component by atol + rtol·|y|, not by atol. Where rtol·|u| ≫ atol the computed gap can
    /// dip below −atol while the velocities say it opens; that was taken for a landing with a separating velocity, a
    /// negative impulse that pulled the beam up. Requiring a closing rate, from the same u̇ − ẇ the impulse is computed
    /// from, makes every landing's impulse ≥ 0 with no clamp. A mass that the error has put a hair inside the beam
    /// lands when its rate turns closing (a touch, with no impulse to speak of).
    ///
    /// The step's dense output is completed ([`DenseOutput::prepare`]) only here, where an event is possible.
    pub(super) fn locate_event<D: DenseOutput>(&mut self, step: &mut D) -> Option<f64> {
        let wheels = self.layout.wheels;
        let may_have_event = EventFunctions::may_have_event;
        if !(0..wheels).any(|k| may_have_event(&self.dynamics, k)) {
            return None;
        }
        step.prepare(&mut self.dynamics);
        let near = (0..wheels).any(|k| {
            may_have_event(&self.dynamics, k)
                && (self.dynamics.phases[k] == Phase::Flight
                    || self.start[k].force.min(self.end[k].force) < 0.5 * self.model.weight())
        });
        let interior_samples = if near {
            EVENT_SAMPLES_NEAR
        } else {
            EVENT_SAMPLES_FAR
        };
        let functions = self.event_functions;
        let ends = (
            functions.least(&self.dynamics, &self.start),
            functions.least(&self.dynamics, &self.end),
        );
        let dynamics = &mut self.dynamics;
        find_crossing_with_ends(
            &*step,
            |t, y| {
                dynamics.evaluate(t, y);
                functions.least(dynamics, &dynamics.values)
            },
            ends,
            Crossing::Falling,
            interior_samples,
            functions.time_tolerance,
            &mut self.scratch,
            &mut self.y_event,
        )
    }
}

#[cfg(test)]
mod tests {
    use crate::scenario::Scenario;
    use crate::simulation::{EventKind, RunOptions, simulate};

    /// Found by the property tests: a 1 mg unsprung mass under 10⁷ kg on a soft cantilever, at a loose rtol. 3.7 ns
    /// after the separation the computed gap was −2e-10 m, far below −atol = −1.6e-12 m, while u̇ − ẇ = +5e-3 m/s
    /// (opening): the gap alone took that for a landing, with an impulse of −5.1e-9 N s. With the closing rate
    /// required there is no such landing, and every impulse is ≥ 0 unclamped.
    #[test]
    fn a_gap_error_just_after_separation_is_not_a_landing() {
        let mut s = Scenario::default();
        s.beam.supports = crate::beam::Supports::FixedFree;
        s.beam.length = 0.093_614_000_186_187_4;
        s.beam.flexural_rigidity = 1.0;
        s.beam.mass_per_length = 277_785.721_080_571_9;
        s.beam.modes = 4;
        s.oscillator.sprung_mass = 1e7;
        s.oscillator.unsprung_mass = 1e-6;
        s.oscillator.stiffness = 38_593.885_254_699_766;
        s.oscillator.damping = 0.0;
        s.oscillator.speed_kmh = 0.165_306_020_234_131_07;
        s.contact.restitution = 0.0;
        s.contact.stick_speed = 1e-9;
        s.solver.rtol = 0.001_689_677_099_595_839_3;
        s.solver.atol = 1.593_879_951_411_894e-12;
        s.solver.event_tolerance = 7.302_495_429_225e-9;
        s.solver.max_events = 2;
        s.solver.max_steps = 65;
        let run = simulate(&s, &RunOptions::default()).unwrap();
        let separation = run.events[0];
        assert_eq!(separation.kind, EventKind::Separation);
        for landing in &run.events[1..] {
            assert!(landing.impulse.unwrap() >= 0.0, "{:?}", run.events);
            assert!(landing.t - separation.t > 1e-6, "{:?}", run.events);
        }
    }
}
