//! The event functions of each wheel (the contact force, the gap and its rate, the Hertz compression); the location of
//! their first root inside a step is in [`super::event_location`].

use super::dynamics::{Dynamics, Phase, PointValues};
use super::flight::RATE_WEIGHT;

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
