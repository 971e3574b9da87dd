//! The rigid contact laws' flight in closed form (docs/model.md "Closed-form flight"): while the unsprung mass is off
//! the beam, the beam is N free damped oscillators and the oscillator a free two-mass system under gravity, so the
//! state at any time follows exactly from the state at the separation, and the landing is found on the exact gap
//! with a certified step instead of by integrating.
//!
//! - [`FreeMotion`]: the whole state's free motion, the modal part by [`FreeOscillator`] (exact in every regime) and
//!   each vehicle's slots by its own closed form ([`crate::vehicle::Vehicle::free_flight`]);
//! - [`LandingFinder`]: the first instant the gap reaches −tolerance, with the guarantee stated on
//!   [`LandingFinder::first_landing`];
//! - [`FlightStep`]: a piece of the flight as a [`DenseOutput`] whose interpolation is exact, so that the event loop
//!   samples the series and the extremes of a flight as it does an integrator's step.

use std::ops::Range;

use nalgebra::DVector;

use super::model::Model;
use crate::beam::ModalBasis;
use crate::integrate::{DenseOutput, FreeOscillator};
use crate::vehicle::FreeFlight;

/// The weight (s) of the gap's rate in the landing's event function (the event loop's `locate_event`, and the closed
/// form's landing finder here). Any positive weight keeps the root. With 1 s the function equals gap + tolerance
/// wherever the gap closes faster than |gap + tolerance| per second, which near an ordinary landing's root (a few
/// atol) is any speed above about 1e-7 m/s, so ordinary landings are located exactly as by the gap alone; and a weight
/// of at least 1 never rounds a positive rate to zero.
pub(super) const RATE_WEIGHT: f64 = 1.0;

/// The most gap evaluations one landing search spends before it hands the flight back to the integrator. An ordinary
/// landing takes ten to a few hundred; only a gap that hugs −tolerance for long (many short proven steps) needs more.
const MAX_EVALUATIONS: usize = 4096;

/// How a flight's landing search ended.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum FlightEnd {
    /// The landing, at this time (s).
    Landing(f64),
    /// No landing up to the end of the search's span.
    Exit,
    /// The evaluations allowed were spent: no landing up to this time (s), proven as for a landing; the rest of the
    /// flight is left to the integrator.
    Undecided(f64),
}

/// The free motion of the whole state in flight: every mode, and each vehicle with all its wheels off the beam.
#[derive(Debug)]
pub(super) struct FreeMotion {
    modes: Vec<FreeOscillator>,
    /// Each vehicle's flight in closed form, and its slots of the state.
    vehicles: Vec<(Box<dyn FreeFlight>, Range<usize>)>,
}

impl FreeMotion {
    /// None if a vehicle's flight has no closed form.
    pub(super) fn new(model: &Model) -> Option<Self> {
        let modes = model
            .omega_sq
            .iter()
            .zip(&model.two_zeta_omega)
            .map(|(&omega_sq, &two_zeta_omega)| FreeOscillator::new(omega_sq, two_zeta_omega))
            .collect();
        let train = &model.train;
        let vehicles = (0..train.vehicles())
            .map(|v| Some((train.vehicle(v).free_flight()?, train.slots(v))))
            .collect::<Option<_>>()?;
        Some(FreeMotion { modes, vehicles })
    }

    fn mode_count(&self) -> usize {
        self.modes.len()
    }

    /// The state a time dt ≥ 0 after `y0`, exactly, into `out` (both of the state dimension).
    pub(super) fn propagate(&self, y0: &DVector<f64>, dt: f64, out: &mut DVector<f64>) {
        let n = self.mode_count();
        let (from, to) = (y0.as_slice(), out.as_mut_slice());
        for (i, mode) in self.modes.iter().enumerate() {
            (to[i], to[n + i]) = mode.propagate(from[i], from[n + i], dt);
        }
        for (flight, slots) in &self.vehicles {
            flight.propagate(&from[slots.clone()], dt, &mut to[slots.clone()]);
        }
    }
}

/// Finds the landing of a flight on the exact gap g(t) = u(t) − w(x(t), t), with a step that provably cannot pass
/// over g = −tolerance (one wheel, the train's first).
pub(super) struct LandingFinder<'m> {
    model: &'m Model,
    pub(super) motion: FreeMotion,
    /// The wheel's slots: its mass's displacement (its velocity next), and its vehicle's.
    u_slot: usize,
    vehicle_slots: Range<usize>,
    /// Bₙ and βₙ (1/m) of [`ModalBasis::shape_bounds`], ωₙ (rad/s).
    shape_bounds: Vec<f64>,
    beta: Vec<f64>,
    omega: Vec<f64>,
    psi: Vec<f64>,
    dpsi: Vec<f64>,
    ddpsi: Vec<f64>,
    /// The state at the last time the gap was evaluated.
    pub(super) state: DVector<f64>,
    gap_tolerance: f64,
    time_tolerance: f64,
    /// Gap evaluations of the last search, and the most it may spend ([`MAX_EVALUATIONS`]).
    pub(super) evaluations: usize,
    pub(super) max_evaluations: usize,
}

impl<'m> LandingFinder<'m> {
    /// `gap_tolerance` (m) is the depth below zero that is a landing (the event loop's `solver.atol`),
    /// `time_tolerance` (s) the width to which the landing is bracketed (`solver.event_tolerance`).
    /// None if the vehicle's flight has no closed form.
    pub(super) fn new(model: &'m Model, gap_tolerance: f64, time_tolerance: f64) -> Option<Self> {
        let n = model.modes.count();
        let bounds = model.modes.shape_bounds();
        Some(LandingFinder {
            model,
            motion: FreeMotion::new(model)?,
            u_slot: model.train.u(0),
            vehicle_slots: model.train.slots(model.train.contact(0).vehicle),
            shape_bounds: bounds.iter().map(|b| b.amplitude).collect(),
            beta: bounds.iter().map(|b| b.wavenumber).collect(),
            omega: model.omega_sq.iter().map(|w2| w2.sqrt()).collect(),
            psi: vec![0.0; n],
            dpsi: vec![0.0; n],
            ddpsi: vec![0.0; n],
            state: DVector::zeros(model.layout().dimension()),
            gap_tolerance,
            time_tolerance,
            evaluations: 0,
            max_evaluations: MAX_EVALUATIONS,
        })
    }

    fn mode_count(&self) -> usize {
        self.omega.len()
    }

    /// The state at t of the flight that started at (t_start, y_start) into `self.state`, Ψ, Ψ′, Ψ″ at x(t), and the
    /// gap u − w there (m).
    fn gap_at(&mut self, t_start: f64, y_start: &DVector<f64>, t: f64) -> f64 {
        self.gap_and_rate_at(t_start, y_start, t).0
    }

    /// [`LandingFinder::gap_at`] with the gap's rate u̇ − ẇ (m/s), ẇ = Ψq̇ + ẋΨ′q the total derivative under the
    /// moving point.
    fn gap_and_rate_at(&mut self, t_start: f64, y_start: &DVector<f64>, t: f64) -> (f64, f64) {
        self.evaluations += 1;
        self.motion.propagate(y_start, t - t_start, &mut self.state);
        let model = self.model;
        model.modes.evaluate(
            model.position(t),
            &mut self.psi,
            &mut self.dpsi,
            &mut self.ddpsi,
        );
        let n = self.mode_count();
        let y = self.state.as_slice();
        let xd = model.velocity(t);
        let (mut w, mut w_dot) = (0.0, 0.0);
        for i in 0..n {
            w += self.psi[i] * y[i];
            w_dot += self.psi[i] * y[n + i] + xd * self.dpsi[i] * y[i];
        }
        (y[self.u_slot] - w, y[self.u_slot + 1] - w_dot)
    }

    /// The longest s such that g + tolerance > 0 on [t, t + s) is proven, from the state and shapes at t (as left by
    /// [`LandingFinder::gap_at`]), for a flight that lasts at most until `t_max`.
    ///
    /// Split the modes at K: the first K are followed by their Taylor bound, the rest only by their amplitude. With
    /// f_K = u − Σ_{n<K} ψₙqₙ,
    /// g(t + s) ≥ f_K(t) + ḟ_K(t) s − ½ C_K s² − Σ_{n≥K} Hₙ, where
    /// - Hₙ = Bₙ Rₙ/ωₙ bounds |ψₙqₙ| at every later time (Rₙ the mode's energy radius, Bₙ its shape bound);
    /// - C_K = −(least ü) + Σ_{n<K} Mₙ bounds −f̈_K, with Mₙ = Bₙ Rₙ [ωₙ + 2σₙ + 2Vβₙ + (V²βₙ² + |ẍ|βₙ)/ωₙ]
    ///   bounding |d²(ψₙ(x)qₙ)/dt²| = |ψₙq̈ₙ + 2ẋψₙ′q̇ₙ + ẋ²ψₙ″qₙ + ẍψₙ′qₙ| for |ẋ| ≤ V on [t, t_max].
    ///
    /// The wheel's mass enters by the vehicle's bounds on its motion ([`FreeFlight::contact_bounds`]: for the
    /// two-mass oscillator either whole or by its centre of mass and vibration amplitude). Each choice gives a
    /// parabola whose first root past t is landing-free; the largest over K = 0..N and both choices is taken. The high
    /// modes, whose curvature bound grows like ωₙ, then cost only their small amplitude while the gap is wide, and
    /// the full Taylor bound (K = N) takes over as the gap closes, where its step tends to gap/rate (the step of
    /// Newton's method from the safe side: the remaining distance to a transversal landing shrinks quadratically).
    fn landing_free_step(&self, t: f64, t_max: f64) -> f64 {
        let model = self.model;
        let n = self.mode_count();
        let y = self.state.as_slice();
        let u = y[self.u_slot];
        let xd = model.velocity(t);
        let v_max = xd.abs().max(model.velocity(t_max).abs());
        let xdd = model.acceleration.abs();
        let radius = |i: usize| self.motion.modes[i].energy_radius(y[i], y[n + i]);
        let amplitude_bound = |i: usize, r: f64| self.shape_bounds[i] * r / self.omega[i];
        let total_amplitude: f64 = (0..n).map(|i| amplitude_bound(i, radius(i))).sum();
        // Rounding of the sums below, with room to spare: a few ulps of every magnitude that enters them.
        let magnitude = u.abs() + (0..n).map(|i| (self.psi[i] * y[i]).abs()).sum::<f64>();
        let rounding = 16.0 * f64::EPSILON * (magnitude + total_amplitude);
        let first_root = |a: f64, b: f64, c: f64| {
            // The first s > 0 with a + b s − ½ c s² = 0, for a > 0 and c > 0, in the form without cancellation.
            let root = (b * b + 2.0 * c * a).sqrt();
            if b <= 0.0 {
                2.0 * a / (root - b)
            } else {
                (b + root) / c
            }
        };
        // The beam's part of f_K, ḟ_K and C_K, and the amplitudes of the modes followed by their Taylor bound.
        let (mut w, mut w_dot, mut curvature) = (0.0, 0.0, 0.0);
        let mut taylor_amplitude = 0.0;
        let mut best = 0.0_f64;
        let contact = self.model.train.contact(0);
        let flight = &self.motion.vehicles[contact.vehicle].0;
        let unsprung = flight.contact_bounds(&y[self.vehicle_slots.clone()], contact.index);
        for k in 0..=n {
            for bound in unsprung {
                let a = bound.position - w + self.gap_tolerance
                    - (total_amplitude - taylor_amplitude)
                    - bound.amplitude
                    - rounding;
                if a > 0.0 {
                    best = best.max(first_root(
                        a,
                        bound.rate - w_dot,
                        curvature + bound.curvature,
                    ));
                }
            }
            if k == n {
                break;
            }
            let r = radius(k);
            let (beta, omega) = (self.beta[k], self.omega[k]);
            let sigma = self.motion.modes[k].sigma();
            w += self.psi[k] * y[k];
            w_dot += self.psi[k] * y[n + k] + xd * self.dpsi[k] * y[k];
            curvature += self.shape_bounds[k]
                * r
                * (omega
                    + 2.0 * sigma
                    + 2.0 * v_max * beta
                    + (v_max * v_max * beta * beta + xdd * beta) / omega);
            taylor_amplitude += amplitude_bound(k, r);
        }
        // A hair short of the root, so that rounding in the root itself cannot put the step past it.
        best * (1.0 - 1e-9)
    }

    /// The first landing of the flight that started at (t_start, y_start), in (t_start, t_max]: the first t at which
    /// the gap u − w is at or below −tolerance. That is where the event loop's landing function
    /// max(gap + tolerance, RATE_WEIGHT·(u̇ − ẇ)) first reaches zero (the gap comes down to −tolerance from above, so it
    /// is closing there). Returns the landing time with the exact state there in [`LandingFinder::state`], or None
    /// if the flight lasts to t_max (the state at t_max is then in `state`).
    ///
    /// Guarantee: the search steps by [`LandingFinder::landing_free_step`], so g > −tolerance is proven on every
    /// step. Where the proven step is shorter than `time_tolerance` ε (the gap within ½Cε² of −tolerance, C the
    /// curvature bound), it probes ε ahead: if the gap is at or below −tolerance there, that is the landing,
    /// bracketed to ε as the event loop brackets its events; if not, the search moves on to the probe, and a dip of g
    /// below −tolerance inside that ε could only be missed if shallower than Cε²/8 (a function with |g̈| ≤ C lies
    /// at most Cε²/8 below its chord): 1e-17 m with ε = 1e-10 s and C = 10⁴ m/s², far below any tolerance.
    /// The landing returned is therefore within ε after the first instant the gap reaches −tolerance.
    ///
    /// A search that has spent `max_evaluations` ends [`FlightEnd::Undecided`], with the state where it stopped.
    pub(super) fn first_landing(
        &mut self,
        t_start: f64,
        y_start: &DVector<f64>,
        t_max: f64,
    ) -> FlightEnd {
        self.evaluations = 0;
        let tolerance = self.gap_tolerance;
        let mut t = t_start;
        self.gap_at(t_start, y_start, t);
        loop {
            if self.evaluations >= self.max_evaluations {
                return FlightEnd::Undecided(t);
            }
            let proven = self.landing_free_step(t, t_max);
            if t + proven >= t_max {
                self.gap_at(t_start, y_start, t_max);
                return FlightEnd::Exit;
            }
            let next = if proven >= self.time_tolerance {
                t + proven
            } else {
                (t + self.time_tolerance).min(t_max)
            };
            if self.gap_at(t_start, y_start, next) + tolerance <= 0.0
                && let Some(landing) = self.closing_point(t_start, y_start, t, next)
            {
                return FlightEnd::Landing(landing);
            }
            if next >= t_max {
                return FlightEnd::Exit;
            }
            t = next;
        }
    }

    /// The landing inside a bracket (a, b] where g(a) + tolerance > 0 and g(b) + tolerance ≤ 0: the first point, to
    /// `time_tolerance`, where the landing function max(g + tolerance, u̇ − ẇ) is ≤ 0 (with its state in `state`).
    /// When the gap already opens again at b (b past the bottom of a dip), a point of the dip with g ≤ −tolerance
    /// that still closes is found first by bisection; None if the bisection runs out of digits without one (a dip
    /// that reaches −tolerance only where it no longer closes, within rounding).
    fn closing_point(
        &mut self,
        t_start: f64,
        y_start: &DVector<f64>,
        a: f64,
        b: f64,
    ) -> Option<f64> {
        let tolerance = self.gap_tolerance;
        let landing = |finder: &mut Self, t: f64| {
            let (gap, rate) = finder.gap_and_rate_at(t_start, y_start, t);
            (gap + tolerance).max(RATE_WEIGHT * rate)
        };
        let (mut lo, mut hi) = (a, b);
        if landing(self, hi) > 0.0 {
            // A closing point of the dip: before it g + tolerance > 0 while closing, after it the gap opens.
            let mut found = None;
            while found.is_none() && hi - lo > 4.0 * f64::EPSILON * hi.abs() {
                let mid = 0.5 * (lo + hi);
                let (gap, rate) = self.gap_and_rate_at(t_start, y_start, mid);
                if gap + tolerance <= 0.0 && rate <= 0.0 {
                    found = Some(mid);
                } else if rate > 0.0 {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            hi = found?;
        }
        // Bisection of the landing function on (lo, hi]: > 0 at lo, ≤ 0 at hi.
        while hi - lo > self.time_tolerance {
            let mid = 0.5 * (lo + hi);
            if landing(self, mid) <= 0.0 {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        self.gap_at(t_start, y_start, hi);
        Some(hi)
    }

    /// The naive search the certified step replaces, for the tests: the gap sampled every `spacing` seconds.
    #[cfg(test)]
    fn sampled_landing(
        &mut self,
        t_start: f64,
        y_start: &DVector<f64>,
        t_max: f64,
        spacing: f64,
    ) -> Option<f64> {
        let mut k = 1.0;
        loop {
            let t = (t_start + k * spacing).min(t_max);
            if self.gap_at(t_start, y_start, t) + self.gap_tolerance <= 0.0 {
                return Some(t);
            }
            if t >= t_max {
                return None;
            }
            k += 1.0;
        }
    }
}

/// A piece [t0, t1] of a flight that started at (t_start, y_start), as a dense output that is the exact solution.
pub(super) struct FlightStep<'f> {
    pub(super) motion: &'f FreeMotion,
    pub(super) t_start: f64,
    pub(super) y_start: &'f DVector<f64>,
    pub(super) t0: f64,
    pub(super) t1: f64,
}

impl DenseOutput for FlightStep<'_> {
    fn t0(&self) -> f64 {
        self.t0
    }

    fn t1(&self) -> f64 {
        self.t1
    }

    fn interpolate(&self, t: f64, out: &mut DVector<f64>) {
        self.motion.propagate(self.y_start, t - self.t_start, out);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrate::{Crossing, Dopri5, OdeSystem, Tolerances, find_crossing};
    use crate::scenario::GRAVITY;
    use crate::scenario::{LoadModel, Scenario};
    use crate::simulation::dynamics::{Dynamics, Phase};

    const TIGHT: Tolerances = Tolerances {
        rtol: 1e-12,
        atol: 1e-16,
    };

    fn integrate<S: OdeSystem>(
        system: &mut S,
        t0: f64,
        y0: &DVector<f64>,
        t1: f64,
    ) -> DVector<f64> {
        let mut solver = Dopri5::new(y0.len(), TIGHT);
        solver.reset(system, t0, y0);
        while solver.t() < t1 {
            solver.step(system, t1).unwrap();
        }
        solver.y().clone()
    }

    fn scenario(model: LoadModel, damped: bool) -> Scenario {
        let mut s = Scenario::default();
        s.oscillator.model = model;
        s.oscillator.damping = if damped { 800.0 } else { 0.0 };
        s.beam.damping_ratio = if damped { 0.03 } else { 0.0 };
        s
    }

    /// A flight state: the beam vibrating in all its modes, the unsprung mass above it and the sprung mass (if
    /// `sprung`) moving.
    fn flight_state(model: &Model, sprung: bool, height: f64, fall_speed: f64) -> DVector<f64> {
        let l = model.layout();
        let mut y = DVector::zeros(l.dimension());
        for i in 0..l.n {
            let n = (i + 1) as f64;
            y[l.q(i)] = -2e-3 / (n * n);
            y[l.qd(i)] = 0.05 / n;
        }
        y[l.u(0)] = height;
        y[l.ud(0)] = -fall_speed;
        if sprung {
            y[l.z(0)] = height - 0.03;
            y[l.z(0) + 1] = 0.1;
        }
        y
    }

    /// The exact free flight against DOPRI5 integrating the flight phase's right-hand side at rtol 1e-12 over 40 ms
    /// (nearly the whole traverse at 360 km/h, 170 periods of mode 10), every state component, with and without
    /// damping (modal ζ and the suspension's c), for the two-mass oscillator and the moving mass.
    #[test]
    fn free_motion_matches_integration_of_the_flight_phase() {
        for model_kind in [LoadModel::TwoMass, LoadModel::MovingMass] {
            for damped in [false, true] {
                let s = scenario(model_kind, damped);
                let model = Model::new(&s).unwrap();
                let motion = FreeMotion::new(&model).unwrap();
                let mut dynamics = Dynamics::new(&model);
                dynamics.phases[0] = Phase::Flight;
                let y0 = flight_state(&model, model_kind == LoadModel::TwoMass, 0.01, 0.3);
                let (t0, t1) = (0.002, 0.042);
                let expected = integrate(&mut dynamics, t0, &y0, t1);
                let mut exact = DVector::zeros(y0.len());
                motion.propagate(&y0, t1 - t0, &mut exact);
                let l = model.layout();
                for i in 0..y0.len() {
                    // Per component scale: the modal coordinates' and velocities' initial size, 1 (m, m/s) for
                    // the masses' positions and velocities.
                    let scale = if i < 2 * l.n { y0[i].abs() } else { 1.0 };
                    assert!(
                        (exact[i] - expected[i]).abs() <= 1e-8 * scale,
                        "{model_kind:?} damped {damped}, slot {i}: {} vs {}",
                        exact[i],
                        expected[i]
                    );
                }
                // Damping takes energy out: the check compares something that changes.
                if damped {
                    assert!(model.beam_energy(&exact) < 0.9 * model.beam_energy(&y0));
                }
            }
        }
    }

    /// The landing found on the exact gap against the DOPRI5 path's: the flight phase integrated at rtol 1e-12 and
    /// its landing located by the event loop's own landing function max(gap + tol, RATE_WEIGHT·(u̇ − ẇ)) on the dense
    /// output; the two agree within the event tolerance plus the integration's error.
    #[test]
    fn landing_matches_the_integrated_flight() {
        for (model_kind, damped, height, fall) in [
            (LoadModel::TwoMass, false, 0.004, 0.2),
            (LoadModel::TwoMass, true, 0.01, 0.0),
            (LoadModel::MovingMass, false, 0.002, -0.05),
        ] {
            let s = scenario(model_kind, damped);
            let model = Model::new(&s).unwrap();
            let (gap_tolerance, time_tolerance) = (s.solver.atol, s.solver.event_tolerance);
            let mut finder = LandingFinder::new(&model, gap_tolerance, time_tolerance).unwrap();
            let y0 = flight_state(&model, model_kind == LoadModel::TwoMass, height, fall);
            let t0 = 0.005;
            let t_max = model.exit_time();
            let FlightEnd::Landing(landing) = finder.first_landing(t0, &y0, t_max) else {
                panic!("{model_kind:?}: no landing");
            };

            let mut dynamics = Dynamics::new(&model);
            dynamics.phases[0] = Phase::Flight;
            let mut solver = Dopri5::new(y0.len(), TIGHT).with_max_step(1e-4);
            solver.reset(&mut dynamics, t0, &y0);
            let (mut scratch, mut y_event) = (y0.clone(), y0.clone());
            let integrated = loop {
                let step = solver.step(&mut dynamics, t_max).unwrap();
                let found = find_crossing(
                    step,
                    |t, y| {
                        let v = dynamics.values(t, y);
                        (v.gap + gap_tolerance).max(RATE_WEIGHT * v.gap_rate)
                    },
                    Crossing::Falling,
                    3,
                    time_tolerance,
                    &mut scratch,
                    &mut y_event,
                );
                if let Some(t) = found {
                    break t;
                }
                assert!(solver.t() < t_max, "the integrated flight does not land");
            };
            assert!(
                (landing - integrated).abs() <= 1e-9,
                "{model_kind:?}: landing at {landing} s, integrated {integrated} s"
            );
            // Closing at the landing, and the state there is the finder's.
            let values = dynamics.values(landing, &finder.state);
            assert!(
                values.gap <= -gap_tolerance && values.gap_rate <= 0.0,
                "{values:?}"
            );
            assert!(landing - t0 > 1e-3, "a flight of {} s", landing - t0);
        }
    }

    /// A constructed graze: the unsprung mass (a moving mass near the top of its arc) passes over the beam while
    /// mode 10 vibrates, so the gap dips once, for a few microseconds, 1e-10 m below −tolerance. The certified
    /// finder must land in that dip; sampling the gap every 1/ω₁₀ (the event loop's sampling of a DOP853 step at
    /// its cap h·ω_N = 4 with 3 interior points) misses it, so the case is one a naive search gets wrong.
    #[test]
    fn a_grazing_landing_is_not_missed() {
        let mut s = scenario(LoadModel::MovingMass, false);
        s.oscillator.speed_kmh = 100.0;
        let model = Model::new(&s).unwrap();
        let l = model.layout();
        let tolerance = s.solver.atol;
        let mut finder = LandingFinder::new(&model, tolerance, s.solver.event_tolerance).unwrap();
        // A flat arc (it drops 2e-5 m in 2 ms) under mode 10's crests of 1.4e-4 m: the gap's least value is a dip
        // inside the span.
        let (t0, span) = (0.05, 0.004);
        let mut y0 = DVector::zeros(l.dimension());
        y0[l.q(9)] = 1e-4;
        // At rest at the top of its arc at t0 + span/2: u = u_top − ½g(t − t_top)².
        let t_top = t0 + 0.5 * span;
        y0[l.ud(0)] = GRAVITY * (t_top - t0);
        let gap = |finder: &mut LandingFinder, y0: &DVector<f64>, t: f64| finder.gap_at(t0, y0, t);
        // The gap's least value over the span, on a grid of 1e-7 s refined by golden section (the test's own search).
        let fine = 40_000;
        let (mut best_t, mut best) = (t0, f64::INFINITY);
        for k in 0..=fine {
            let t = t0 + span * f64::from(k) / f64::from(fine);
            let g = gap(&mut finder, &y0, t);
            if g < best {
                (best_t, best) = (t, g);
            }
        }
        let (mut a, mut b) = (
            best_t - span / f64::from(fine),
            best_t + span / f64::from(fine),
        );
        for _ in 0..60 {
            let (c, d) = (b - 0.618 * (b - a), a + 0.618 * (b - a));
            if gap(&mut finder, &y0, c) < gap(&mut finder, &y0, d) {
                b = d;
            } else {
                a = c;
            }
        }
        let bottom = 0.5 * (a + b);
        let least = gap(&mut finder, &y0, bottom);
        assert!(
            bottom - t0 > 0.1 * span && t0 + span - bottom > 0.1 * span,
            "a dip inside the span"
        );
        // Lift the mass so that the least gap is 1e-10 m below −tolerance.
        let depth = 1e-10;
        y0[l.u(0)] += -tolerance - depth - least;
        let omega_n = model.omega_sq[9].sqrt();
        let naive = finder.sampled_landing(t0, &y0, t0 + span, 1.0 / omega_n);
        assert_eq!(naive, None, "the naive search should miss this graze");
        let FlightEnd::Landing(landing) = finder.first_landing(t0, &y0, t0 + span) else {
            panic!("the certified finder should land in the graze");
        };
        assert!(
            landing <= bottom && bottom - landing < 1e-5,
            "landing at {landing} s, bottom of the dip at {bottom} s"
        );
        assert!(gap(&mut finder, &y0, landing) <= -tolerance);
        // Lifted 2e-10 m more, the dip stays above −tolerance: no landing (the finder does not invent one).
        y0[l.u(0)] += 2.0 * depth;
        assert_eq!(finder.first_landing(t0, &y0, t0 + span), FlightEnd::Exit);
    }
}
