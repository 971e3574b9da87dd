//! Dormand & Prince's 5(4) pair, "A family of embedded Runge–Kutta formulae", J. Comput. Appl. Math. 6 (1980) 19–26,
//! implemented as in Hairer's DOPRI5 (E. Hairer, S. P. Nørsett, G. Wanner, *Solving Ordinary Differential Equations I*,
//! 2nd ed., Springer 1993, Sect. II.4–II.6, and its Fortran code `dopri5.f`): the same tableau, error norm, step-size
//! controller, starting step and continuous extension ([`DenseStep`]).

use nalgebra::DVector;

use super::control::{
    self, Control, EmbeddedPair, RatioForm, StepControl, Trial, all_finite, hairer_initial_step,
};
use super::{DenseStep, IntegratorError, OdeSystem, Stats, Tolerances};

/// Nodes c of the Dormand–Prince 5(4) pair (HNW I, Table II.5.2).
const C: [f64; 7] = [0.0, 0.2, 0.3, 0.8, 8.0 / 9.0, 1.0, 1.0];

/// Rows of the Runge–Kutta matrix (HNW I, Table II.5.2). The last row equals the 5th-order weights b, so stage 7 is
/// f at the new point and serves as stage 1 of the next step ("first same as last", FSAL).
const A: [&[f64]; 7] = [
    &[],
    &[0.2],
    &[3.0 / 40.0, 9.0 / 40.0],
    &[44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0],
    &[
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
    ],
    &[
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
    ],
    &[
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];

/// b − b̂, the 5th- minus the 4th-order weights: h Σ E_j k_j estimates the local error (`dopri5.f`, E1…E7).
const E: [f64; 7] = [
    71.0 / 57600.0,
    0.0,
    -71.0 / 16695.0,
    71.0 / 1920.0,
    -17253.0 / 339200.0,
    22.0 / 525.0,
    -1.0 / 40.0,
];

/// Weight of the previous error in the PI term: Hairer's "stabilized step size control", which damps the step-size
/// oscillation of explicit methods at the edge of stability (Hairer & Wanner, *Solving Ordinary Differential
/// Equations II*, Sect. IV.2; `dopri5.f` BETA).
const BETA: f64 = 0.04;

/// `dopri5.f`'s defaults: safety 0.9, FAC1 = 0.2 and FAC2 = 10 bound h_new / h, and the exponent of the current error
/// (EXPO1) is 1/5 for the pair's order less the part taken by the PI term.
const CONTROL: Control = Control {
    name: "Dopri5",
    safety: 0.9,
    fac_min: 0.2,
    fac_max: 10.0,
    exponent: 0.2 - 0.75 * BETA,
    beta: BETA,
    ratio: RatioForm::Quotient,
};

/// Dormand–Prince 5(4) with FSAL, PI step-size control (Hairer's DOPRI5 defaults: safety 0.9, facmin 0.2, facmax 10,
/// beta 0.04), Hairer's initial step guess, and the 4th-order continuous extension (dense output) of Hairer–Wanner.
///
/// Integrates forward in time only. A run is `reset` at the initial state, then `step` repeatedly; after an event,
/// cut the step at the event time, change the state and `reset` there.
#[derive(Clone, Debug)]
pub struct Dopri5 {
    control: StepControl,
    y: DVector<f64>,
    /// Stage derivatives k1…k7 of the current trial; between steps k1 = f(t, y), the k7 of the last accepted step.
    k: [DVector<f64>; 7],
    /// Argument of stages 2…6.
    y_stage: DVector<f64>,
    /// The 5th-order solution of the current trial (the argument of stage 7).
    y_new: DVector<f64>,
    dense: DenseStep,
}

impl Dopri5 {
    /// An integrator for states of `dimension` components, with all work vectors allocated here.
    ///
    /// # Panics
    /// If `dimension` is zero or a tolerance is negative, non-finite, or both are zero (the error norm would
    /// divide by zero).
    pub fn new(dimension: usize, tolerances: Tolerances) -> Self {
        assert!(
            dimension > 0,
            "Dopri5 needs a state of at least one component"
        );
        Self {
            control: StepControl::new(CONTROL, tolerances),
            y: DVector::zeros(dimension),
            k: std::array::from_fn(|_| DVector::zeros(dimension)),
            y_stage: DVector::zeros(dimension),
            y_new: DVector::zeros(dimension),
            dense: DenseStep::new(dimension),
        }
    }

    /// Caps every step at `max_step` (s), so that no feature of an event function shorter than that can hide inside
    /// one step between the samples of [`find_crossing`](super::find_crossing).
    ///
    /// # Panics
    /// If `max_step` is not positive.
    pub fn with_max_step(mut self, max_step: f64) -> Self {
        self.control.set_max_step(max_step);
        self
    }

    /// (Re)start at (t, y): evaluates f(t, y) (FSAL invalidated: needed after an event changes the state). Keeps the
    /// last step size as the next guess if there was one, else uses Hairer's initial step guess.
    ///
    /// The controller's error memory is cleared, since it described the trajectory before the jump.
    pub fn reset<S: OdeSystem>(&mut self, system: &mut S, t: f64, y: &DVector<f64>) {
        self.y.copy_from(y);
        system.rhs(t, &self.y, &mut self.k[0]);
        self.control.stats.rhs_evaluations += 1;
        let start_is_finite = all_finite(&self.y) && all_finite(&self.k[0]);
        if self.control.restart(t, start_is_finite) {
            let (f0, rest) = self.k.split_at_mut(1);
            let h = hairer_initial_step(
                &mut self.control,
                system,
                5.0,
                &self.y,
                &f0[0],
                &mut self.y_stage,
                &mut rest[0],
            );
            self.control.set_step_guess(h);
        }
    }

    /// One accepted step, never past t_max (clamp the step so it lands exactly on t_max when close: if the remaining
    /// distance is < ~1.01 h, take it). Rejected trials are retried inside. Returns the accepted step's dense output.
    ///
    /// A trial whose values overflow or turn NaN is retried with a step five times smaller, since a large step can
    /// overflow where a small one does not; only when that drives the step to underflow is it reported as
    /// [`IntegratorError::NonFinite`].
    ///
    /// # Panics
    /// If [`Dopri5::reset`] was never called, or if `t_max` is not after the current time.
    pub fn step<S: OdeSystem>(
        &mut self,
        system: &mut S,
        t_max: f64,
    ) -> Result<&DenseStep, IntegratorError> {
        control::step(self, system, t_max)?;
        Ok(&self.dense)
    }

    /// Time of the current state (s).
    pub fn t(&self) -> f64 {
        self.control.t()
    }

    /// Current state, at [`Dopri5::t`].
    pub fn y(&self) -> &DVector<f64> {
        &self.y
    }

    /// Work done since [`Dopri5::new`].
    pub fn stats(&self) -> Stats {
        self.control.stats
    }
}

impl EmbeddedPair for Dopri5 {
    fn control(&mut self) -> &mut StepControl {
        &mut self.control
    }

    /// Computes stages 2…7 of a step of size h from (t, y) into `k`, and the 5th-order solution into `y_new`, with
    /// the weighted RMS norm of the local error estimate (HNW I, Sect. II.4).
    fn trial<S: OdeSystem>(&mut self, system: &mut S, h: f64) -> Trial {
        let t = self.control.t();
        for stage in 1..7 {
            let (known, unknown) = self.k.split_at_mut(stage);
            let argument = if stage == 6 {
                &mut self.y_new
            } else {
                &mut self.y_stage
            };
            argument.copy_from(&self.y);
            for (&a, k) in A[stage].iter().zip(known.iter()) {
                if a != 0.0 {
                    argument.axpy(h * a, k, 1.0);
                }
            }
            system.rhs(t + C[stage] * h, argument, &mut unknown[0]);
        }
        self.control.stats.rhs_evaluations += 6;

        let [k1, _, k3, k4, k5, k6, k7] = &self.k;
        let mut sum = 0.0;
        let mut finite = true;
        for i in 0..self.y.len() {
            let local_error = h
                * (E[0] * k1[i]
                    + E[2] * k3[i]
                    + E[3] * k4[i]
                    + E[4] * k5[i]
                    + E[5] * k6[i]
                    + E[6] * k7[i]);
            let scale = self.control.scale(self.y[i], self.y_new[i]);
            sum += (local_error / scale).powi(2);
            finite &= self.y_new[i].is_finite();
        }
        let err = (sum / self.y.len() as f64).sqrt();
        if finite && err.is_finite() {
            Trial::Error(err)
        } else {
            Trial::NonFinite
        }
    }

    /// Stage 7 was f at the new point already.
    fn complete<S: OdeSystem>(&mut self, _system: &mut S, _t_new: f64) -> bool {
        true
    }

    fn accept(&mut self, t_new: f64, h: f64) {
        self.dense
            .store(self.control.t(), t_new, h, &self.y, &self.y_new, &self.k);
        std::mem::swap(&mut self.y, &mut self.y_new);
        // FSAL: f(t_new, y_new) was stage 7 and is stage 1 of the next step.
        self.k.swap(0, 6);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrate::testing::{Arenstorf, Decay, Harmonic, VanDerPol, state, tolerances};
    use differential_equations::prelude::{ExplicitRungeKutta, IVP, ODE};
    use std::f64::consts::PI;

    /// y'' + ω0² y = F cos(Ω t), as (position, velocity): time enters the stages.
    struct Forced {
        omega0: f64,
        omega: f64,
        force: f64,
    }

    impl Forced {
        /// Closed form from rest: y = F / (ω0² − Ω²) (cos Ω t − cos ω0 t).
        fn exact(&self, t: f64) -> [f64; 2] {
            let amplitude = self.force / (self.omega0.powi(2) - self.omega.powi(2));
            [
                amplitude * ((self.omega * t).cos() - (self.omega0 * t).cos()),
                amplitude
                    * (self.omega0 * (self.omega0 * t).sin() - self.omega * (self.omega * t).sin()),
            ]
        }
    }

    impl OdeSystem for Forced {
        fn rhs(&mut self, t: f64, y: &DVector<f64>, dydt: &mut DVector<f64>) {
            dydt[0] = y[1];
            dydt[1] = self.force * (self.omega * t).cos() - self.omega0.powi(2) * y[0];
        }
    }

    /// Counts its own calls, to check [`Stats`] independently.
    struct Counted<S> {
        inner: S,
        calls: usize,
    }

    impl<S: OdeSystem> OdeSystem for Counted<S> {
        fn rhs(&mut self, t: f64, y: &DVector<f64>, dydt: &mut DVector<f64>) {
            self.calls += 1;
            self.inner.rhs(t, y, dydt);
        }
    }
    /// Integrates from (0, y0) to t_end and returns the final state.
    fn solve<S: OdeSystem>(system: &mut S, y0: &[f64], t_end: f64, tol: f64) -> DVector<f64> {
        let mut solver = Dopri5::new(y0.len(), tolerances(tol));
        solver.reset(system, 0.0, &state(y0));
        while solver.t() < t_end {
            solver.step(system, t_end).unwrap();
        }
        assert_eq!(solver.t(), t_end, "the last step lands exactly on t_end");
        solver.y().clone()
    }

    /// Errors of the same problem at tolerances 1e-4, 1e-6, 1e-8, 1e-10 (atol = rtol).
    fn errors_by_tolerance(mut error_at: impl FnMut(f64) -> f64) -> Vec<f64> {
        [1e-4, 1e-6, 1e-8, 1e-10]
            .into_iter()
            .map(&mut error_at)
            .collect()
    }

    /// Each hundredfold tightening gains at least a factor 10, and 1e-10 gives an error below 1e-8.
    fn assert_converges(errors: &[f64]) {
        for pair in errors.windows(2) {
            assert!(
                pair[1] < 0.1 * pair[0],
                "errors {errors:?} do not fall with the tolerance"
            );
        }
        assert!(errors[3] < 1e-8, "error {} at rtol 1e-10", errors[3]);
    }

    #[test]
    fn harmonic_oscillator_over_ten_periods_converges_with_tolerance() {
        let omega = 2.0;
        let t_end = 10.0 * 2.0 * PI / omega;
        let errors = errors_by_tolerance(|tol| {
            let y = solve(&mut Harmonic { omega }, &[1.0, 0.0], t_end, tol);
            let exact = [(omega * t_end).cos(), -omega * (omega * t_end).sin()];
            (y[0] - exact[0]).abs().max((y[1] - exact[1]).abs() / omega)
        });
        assert_converges(&errors);
    }

    #[test]
    fn exponential_decay_converges_with_tolerance() {
        let t_end = 10.0;
        let errors = errors_by_tolerance(|tol| {
            let y = solve(&mut Decay, &[1.0], t_end, tol);
            (y[0] - (-t_end).exp()).abs()
        });
        assert_converges(&errors);
    }

    #[test]
    fn forced_oscillator_converges_with_tolerance() {
        let forced = Forced {
            omega0: 3.0,
            omega: 1.3,
            force: 2.0,
        };
        let t_end = 20.0;
        let exact = forced.exact(t_end);
        let mut system = forced;
        let errors = errors_by_tolerance(|tol| {
            let y = solve(&mut system, &[0.0, 0.0], t_end, tol);
            (y[0] - exact[0]).abs().max((y[1] - exact[1]).abs())
        });
        assert_converges(&errors);
    }

    /// Largest ‖ours − reference‖∞ / ‖reference‖∞ over `times`, the reference being the DOP853 of the
    /// `differential-equations` crate (a different, 8th-order pair) at rtol = atol = 1e-13, and ours at 1e-12,
    /// each solution sampled on its own dense output.
    fn worst_relative_disagreement<S, const N: usize>(
        system: &mut S,
        y0: [f64; N],
        times: &[f64],
    ) -> f64
    where
        S: OdeSystem + ODE<f64, [f64; N]>,
    {
        let t_end = *times.last().unwrap();
        let reference = IVP::ode(&*system, 0.0, t_end, y0)
            .t_eval(times)
            .method(
                ExplicitRungeKutta::dop853()
                    .rtol(1e-13)
                    .atol(1e-13)
                    .max_steps(1_000_000),
            )
            .solve()
            .unwrap();
        assert_eq!(reference.t.len(), times.len());

        let mut solver = Dopri5::new(N, tolerances(1e-12));
        solver.reset(system, 0.0, &state(&y0));
        let mut ours = DVector::zeros(N);
        let mut worst = 0.0_f64;
        let mut next = 0;
        while next < times.len() {
            let step = solver.step(system, t_end).unwrap();
            while next < times.len() && times[next] <= step.t1() {
                step.interpolate(times[next], &mut ours);
                let expected = state(&reference.y[next]);
                assert_eq!(reference.t[next], times[next]);
                worst = worst.max((&ours - &expected).amax() / expected.amax());
                next += 1;
            }
        }
        worst
    }

    #[test]
    fn arenstorf_orbit_agrees_with_differential_equations_dop853() {
        let times: Vec<f64> = (1..=8)
            .map(|i| Arenstorf::PERIOD * f64::from(i) / 8.0)
            .collect();
        let worst = worst_relative_disagreement(&mut Arenstorf, Arenstorf::Y0, &times);
        assert!(worst < 1e-6, "relative disagreement {worst:e}");
    }

    #[test]
    fn van_der_pol_agrees_with_differential_equations_dop853() {
        let times: Vec<f64> = (1..=10).map(|i| 2.0 * f64::from(i)).collect();
        let worst = worst_relative_disagreement(&mut VanDerPol, [2.0, 0.0], &times);
        assert!(worst < 1e-6, "relative disagreement {worst:e}");
    }

    #[test]
    fn stats_count_six_evaluations_per_trial_after_the_start() {
        let mut system = Counted {
            inner: Harmonic { omega: 3.0 },
            calls: 0,
        };
        let mut solver = Dopri5::new(2, tolerances(1e-8));
        solver.reset(&mut system, 0.0, &state(&[1.0, 0.0]));
        assert_eq!(system.calls, 2, "f(t0, y0) and Hairer's starting step");
        for _ in 0..50 {
            solver.step(&mut system, 100.0).unwrap();
        }
        let stats = solver.stats();
        assert_eq!(stats.accepted, 50);
        assert_eq!(
            stats.rhs_evaluations,
            2 + 6 * (stats.accepted + stats.rejected)
        );
        assert_eq!(stats.rhs_evaluations, system.calls);

        // A restart keeps the step guess: one evaluation only.
        let y = solver.y().clone();
        solver.reset(&mut system, solver.t(), &y);
        assert_eq!(system.calls, stats.rhs_evaluations + 1);
        assert_eq!(solver.stats().rhs_evaluations, system.calls);
    }

    #[test]
    fn rejected_trials_are_counted_and_retried() {
        // A slow phase leaves a step guess of 1 s; the fast oscillator after the restart needs steps a hundred
        // times smaller, so the first trials must be rejected and retried.
        let mut slow = Counted {
            inner: SlowDecay,
            calls: 0,
        };
        let mut fast = Counted {
            inner: Harmonic { omega: 100.0 },
            calls: 0,
        };
        let mut solver = Dopri5::new(2, tolerances(1e-8)).with_max_step(1.0);
        solver.reset(&mut slow, 0.0, &state(&[1.0, 1.0]));
        for _ in 0..5 {
            solver.step(&mut slow, 100.0).unwrap();
        }
        assert_eq!(solver.stats().rejected, 0);
        let t_start = solver.t();
        solver.reset(&mut fast, t_start, &state(&[1.0, 0.0]));
        while solver.t() < t_start + 0.5 {
            solver.step(&mut fast, t_start + 0.5).unwrap();
        }
        let stats = solver.stats();
        assert!(stats.rejected > 0);
        assert_eq!(stats.rhs_evaluations, slow.calls + fast.calls);
        assert_eq!(
            stats.rhs_evaluations,
            3 + 6 * (stats.accepted + stats.rejected)
        );
        assert!((solver.y()[0] - 50.0_f64.cos()).abs() < 1e-6);
    }

    /// Two uncoupled slow decays, y' = −y / 10: smooth enough for steps of a second.
    struct SlowDecay;

    impl OdeSystem for SlowDecay {
        fn rhs(&mut self, _t: f64, y: &DVector<f64>, dydt: &mut DVector<f64>) {
            dydt[0] = -0.1 * y[0];
            dydt[1] = -0.1 * y[1];
        }
    }

    #[test]
    fn steps_respect_the_maximum_and_land_on_t_max() {
        let mut solver = Dopri5::new(1, tolerances(1e-4)).with_max_step(0.25);
        solver.reset(&mut Decay, 0.0, &state(&[1.0]));
        let t_max = 3.1;
        while solver.t() < t_max {
            let step = solver.step(&mut Decay, t_max).unwrap();
            assert!(step.t1() - step.t0() <= 0.25);
            assert!(step.t1() <= t_max);
        }
        assert_eq!(solver.t(), t_max);
    }

    /// y' = y², y(0) = 1: y = 1 / (1 − t) blows up at t = 1.
    struct BlowUp;

    impl OdeSystem for BlowUp {
        fn rhs(&mut self, _t: f64, y: &DVector<f64>, dydt: &mut DVector<f64>) {
            dydt[0] = y[0] * y[0];
        }
    }

    #[test]
    fn blow_up_ends_in_step_size_underflow_at_the_singularity() {
        let mut solver = Dopri5::new(1, tolerances(1e-8));
        solver.reset(&mut BlowUp, 0.0, &state(&[1.0]));
        let error = loop {
            assert!(
                solver.stats().accepted < 100_000,
                "no error after 100 000 steps"
            );
            if let Err(error) = solver.step(&mut BlowUp, 2.0) {
                break error;
            }
        };
        match error {
            IntegratorError::StepSizeUnderflow { t, h } => {
                assert!((t - 1.0).abs() < 1e-6, "t = {t}");
                assert!(h < 1e-12, "h = {h}");
            }
            other => panic!("expected a step size underflow, got {other}"),
        }
    }

    /// f is finite before t = 0.5 and NaN after: no step can cross.
    struct NanAfterHalf;

    impl OdeSystem for NanAfterHalf {
        fn rhs(&mut self, t: f64, _y: &DVector<f64>, dydt: &mut DVector<f64>) {
            dydt[0] = if t <= 0.5 { 1.0 } else { f64::NAN };
        }
    }

    #[test]
    fn non_finite_rhs_is_reported_where_it_begins() {
        let mut solver = Dopri5::new(1, tolerances(1e-8));
        solver.reset(&mut NanAfterHalf, 0.0, &state(&[0.0]));
        let error = loop {
            assert!(
                solver.stats().accepted < 100_000,
                "no error after 100 000 steps"
            );
            if let Err(error) = solver.step(&mut NanAfterHalf, 1.0) {
                break error;
            }
        };
        match error {
            IntegratorError::NonFinite { t } => assert!((t - 0.5).abs() < 1e-9, "t = {t}"),
            other => panic!("expected a non-finite state, got {other}"),
        }
        assert!(
            (solver.y()[0] - solver.t()).abs() < 1e-12,
            "y = t up to there"
        );
    }

    #[test]
    fn non_finite_start_is_reported_at_once() {
        let mut solver = Dopri5::new(1, tolerances(1e-8));
        solver.reset(&mut Decay, 0.0, &state(&[f64::NAN]));
        assert_eq!(
            solver.step(&mut Decay, 1.0).unwrap_err(),
            IntegratorError::NonFinite { t: 0.0 }
        );
    }
}
