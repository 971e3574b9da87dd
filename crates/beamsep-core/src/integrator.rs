//! Time integration of one smooth phase of the hybrid beam–oscillator system, and event location.
//!
//! Contact and flight are each a smooth ODE; the switch between them (the contact force reaching zero, the gap
//! closing) is an event. The simulation therefore needs an adaptive explicit Runge–Kutta whose accepted steps come
//! with a continuous extension, so that events are found as roots of the dense output instead of by shrinking steps
//! onto them, and a restart after the state jumps (an impact changes velocities).
//!
//! The method is Dormand & Prince's 5(4) pair, "A family of embedded Runge–Kutta formulae", J. Comput. Appl. Math. 6
//! (1980) 19–26, implemented as in Hairer's DOPRI5 (E. Hairer, S. P. Nørsett, G. Wanner, *Solving Ordinary
//! Differential Equations I*, 2nd ed., Springer 1993, Sect. II.4–II.6, and its Fortran code `dopri5.f`): the same
//! tableau, error norm, step-size controller, starting step and continuous extension.
//!
//! This is the hot loop of a run, so nothing here allocates after [`Dopri5::new`]: every work vector is owned by the
//! integrator or passed in by the caller.

use nalgebra::DVector;

/// A smooth first-order system y' = f(t, y).
///
/// `&mut self` lets a system keep its own scratch space (modal forces, say) without allocating in `rhs`.
pub trait OdeSystem {
    /// Writes f(t, y) into `dydt`, which has the dimension of `y`.
    fn rhs(&mut self, t: f64, y: &DVector<f64>, dydt: &mut DVector<f64>);
}

/// Error tolerances of the step-size control: component i of the local error is measured against
/// `atol + rtol · max(|y_i(t)|, |y_i(t + h)|)` (HNW I, Sect. II.4).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tolerances {
    /// Relative tolerance (dimensionless).
    pub rtol: f64,
    /// Absolute tolerance, in the units of the state components.
    pub atol: f64,
}

/// Work done so far, counted since [`Dopri5::new`] across all resets.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Stats {
    /// Steps that met the tolerance and advanced the solution.
    pub accepted: usize,
    /// Trial steps thrown away and retried with a smaller step.
    pub rejected: usize,
    /// Calls of [`OdeSystem::rhs`], including those of resets and of the starting step guess.
    pub rhs_evaluations: usize,
}

/// Why a step could not be completed.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum IntegratorError {
    #[error(
        "step size underflow at t = {t} s (h = {h} s): the problem is too stiff or not smooth there"
    )]
    StepSizeUnderflow { t: f64, h: f64 },
    #[error("the state became non-finite at t = {t} s")]
    NonFinite { t: f64 },
}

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

/// Weights of the last coefficient of the 4th-order continuous extension (HNW I, Sect. II.6, and `dopri5.f`,
/// D1…D7); the other coefficients follow from y0, y1, k1 and k7 (see [`DenseStep::store`]).
const D: [f64; 7] = [
    -12715105075.0 / 11282082432.0,
    0.0,
    87487479700.0 / 32700410799.0,
    -10690763975.0 / 1880347072.0,
    701980252875.0 / 199316789632.0,
    -1453857185.0 / 822651844.0,
    69997945.0 / 29380423.0,
];

/// Safety factor on the optimal step (`dopri5.f` default).
const SAFETY: f64 = 0.9;
/// Smallest allowed ratio h_new / h (`dopri5.f` FAC1).
const FAC_MIN: f64 = 0.2;
/// Largest allowed ratio h_new / h (`dopri5.f` FAC2).
const FAC_MAX: f64 = 10.0;
/// Weight of the previous error in the PI controller: Hairer's "stabilized step size control", which damps the
/// step-size oscillation of explicit methods at the edge of stability (Hairer & Wanner, *Solving Ordinary
/// Differential Equations II*, Sect. IV.2; `dopri5.f` BETA).
const BETA: f64 = 0.04;
/// Exponent of the current error: 1/5 for the pair's order, less the part taken by the PI term (`dopri5.f` EXPO1).
const EXPO1: f64 = 0.2 - 0.75 * BETA;
/// Floor on the remembered error, so that one nearly exact step does not make the next grow without bound
/// (`dopri5.f` FACOLD); also its value at a (re)start, where there is no history.
const ERR_OLD_FLOOR: f64 = 1.0e-4;

/// Dormand–Prince 5(4) with FSAL, PI step-size control (Hairer's DOPRI5 defaults: safety 0.9, facmin 0.2, facmax 10,
/// beta 0.04), Hairer's initial step guess, and the 4th-order continuous extension (dense output) of Hairer–Wanner.
///
/// Integrates forward in time only. A run is `reset` at the initial state, then `step` repeatedly; after an event,
/// cut the step at the event time, change the state and `reset` there.
#[derive(Clone, Debug)]
pub struct Dopri5 {
    tolerances: Tolerances,
    max_step: f64,
    t: f64,
    y: DVector<f64>,
    /// Stage derivatives k1…k7 of the current trial; between steps k1 = f(t, y), the k7 of the last accepted step.
    k: [DVector<f64>; 7],
    /// Argument of stages 2…6.
    y_stage: DVector<f64>,
    /// The 5th-order solution of the current trial (the argument of stage 7).
    y_new: DVector<f64>,
    /// Size of the next trial step; `None` until the first reset.
    step_guess: Option<f64>,
    /// Error norm of the last accepted step, the memory of the PI controller.
    err_old: f64,
    /// Hairer's rule: right after a rejection the step must not grow, or the controller oscillates.
    last_rejected: bool,
    /// Whether t, y and f(t, y) at the last reset were finite; no step size can repair a bad start.
    start_is_finite: bool,
    dense: DenseStep,
    stats: Stats,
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
        let Tolerances { rtol, atol } = tolerances;
        assert!(
            rtol.is_finite() && atol.is_finite() && rtol >= 0.0 && atol >= 0.0 && rtol + atol > 0.0,
            "Dopri5 tolerances must be finite, non-negative and not both zero (got rtol = {rtol}, atol = {atol})"
        );
        Self {
            tolerances,
            max_step: f64::INFINITY,
            t: 0.0,
            y: DVector::zeros(dimension),
            k: std::array::from_fn(|_| DVector::zeros(dimension)),
            y_stage: DVector::zeros(dimension),
            y_new: DVector::zeros(dimension),
            step_guess: None,
            err_old: ERR_OLD_FLOOR,
            last_rejected: false,
            start_is_finite: false,
            dense: DenseStep::new(dimension),
            stats: Stats::default(),
        }
    }

    /// Caps every step at `max_step` (s), so that no feature of an event function shorter than that can hide inside
    /// one step between the samples of [`find_crossing`].
    ///
    /// # Panics
    /// If `max_step` is not positive.
    pub fn with_max_step(mut self, max_step: f64) -> Self {
        assert!(
            max_step > 0.0,
            "the maximum step must be positive (got {max_step} s)"
        );
        self.max_step = max_step;
        self
    }

    /// (Re)start at (t, y): evaluates f(t, y) (FSAL invalidated: needed after an event changes the state). Keeps the
    /// last step size as the next guess if there was one, else uses Hairer's initial step guess.
    ///
    /// The controller's error memory is cleared, since it described the trajectory before the jump.
    pub fn reset<S: OdeSystem>(&mut self, system: &mut S, t: f64, y: &DVector<f64>) {
        self.t = t;
        self.y.copy_from(y);
        system.rhs(t, &self.y, &mut self.k[0]);
        self.stats.rhs_evaluations += 1;
        self.start_is_finite = t.is_finite() && all_finite(&self.y) && all_finite(&self.k[0]);
        self.err_old = ERR_OLD_FLOOR;
        self.last_rejected = false;
        if !self.step_guess.is_some_and(|h| h.is_finite() && h > 0.0) {
            self.step_guess = Some(self.initial_step_guess(system));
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
        let mut h = self
            .step_guess
            .expect("Dopri5::step needs Dopri5::reset first, to set the initial state");
        assert!(
            t_max > self.t,
            "Dopri5::step integrates forward: t_max = {t_max} s must be after t = {} s",
            self.t
        );
        if !self.start_is_finite {
            return Err(IntegratorError::NonFinite { t: self.t });
        }
        let mut last_trial_finite = true;
        loop {
            h = h.min(self.max_step);
            // dopri5.f: the step is lost once 0.1 h no longer changes t in floating point.
            if h.is_nan() || h <= 10.0 * f64::EPSILON * self.t.abs() {
                self.step_guess = Some(h);
                return Err(if last_trial_finite {
                    IntegratorError::StepSizeUnderflow { t: self.t, h }
                } else {
                    IntegratorError::NonFinite { t: self.t }
                });
            }
            // dopri5.f: take the rest when it is within 1 % of a step, rather than leave a sliver for later.
            let remaining = t_max - self.t;
            let lands_on_t_max = remaining <= 1.01 * h && remaining <= self.max_step;
            if lands_on_t_max {
                h = remaining;
            }

            let (err, finite) = self.trial(system, h);
            self.stats.rhs_evaluations += 6;
            // Optimal step ratio from the error alone (HNW I, Sect. II.4), with the exponent lowered for the PI term.
            let fac11 = err.powf(EXPO1);
            if finite && err <= 1.0 {
                // PI controller (`dopri5.f`): fac is h / h_new, kept in [1 / FAC_MAX, 1 / FAC_MIN].
                let fac =
                    (fac11 / self.err_old.powf(BETA) / SAFETY).clamp(1.0 / FAC_MAX, 1.0 / FAC_MIN);
                let mut h_new = h / fac;
                if self.last_rejected {
                    h_new = h_new.min(h);
                }
                self.err_old = err.max(ERR_OLD_FLOOR);
                self.last_rejected = false;
                self.step_guess = Some(h_new);
                self.stats.accepted += 1;

                let t_new = if lands_on_t_max { t_max } else { self.t + h };
                self.dense
                    .store(self.t, t_new, h, &self.y, &self.y_new, &self.k);
                std::mem::swap(&mut self.y, &mut self.y_new);
                // FSAL: f(t_new, y_new) was stage 7 and is stage 1 of the next step.
                self.k.swap(0, 6);
                self.t = t_new;
                return Ok(&self.dense);
            }
            self.stats.rejected += 1;
            self.last_rejected = true;
            last_trial_finite = finite;
            h = if finite {
                h / (fac11 / SAFETY).min(1.0 / FAC_MIN)
            } else {
                h * FAC_MIN
            };
        }
    }

    /// Time of the current state (s).
    pub fn t(&self) -> f64 {
        self.t
    }

    /// Current state, at [`Dopri5::t`].
    pub fn y(&self) -> &DVector<f64> {
        &self.y
    }

    /// Work done since [`Dopri5::new`].
    pub fn stats(&self) -> Stats {
        self.stats
    }

    /// Computes stages 2…7 of a step of size h from (t, y) into `k`, and the 5th-order solution into `y_new`.
    /// Returns the weighted RMS norm of the local error estimate (HNW I, Sect. II.4) and whether the new state
    /// and the error estimate are finite.
    fn trial<S: OdeSystem>(&mut self, system: &mut S, h: f64) -> (f64, bool) {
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
            system.rhs(self.t + C[stage] * h, argument, &mut unknown[0]);
        }

        let Tolerances { rtol, atol } = self.tolerances;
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
            let scale = atol + rtol * self.y[i].abs().max(self.y_new[i].abs());
            sum += (local_error / scale).powi(2);
            finite &= self.y_new[i].is_finite();
        }
        let err = (sum / self.y.len() as f64).sqrt();
        (err, finite && err.is_finite())
    }

    /// Hairer's starting step (HNW I, Sect. II.4, "Starting Step Size"; `dopri5.f` HINIT): an explicit Euler step
    /// of a size set by ‖y‖ / ‖f‖ estimates the second derivative, and the step is chosen so that
    /// h⁵ · max(‖f‖, ‖y''‖) = 0.01. Costs one evaluation of f; needs k1 = f(t, y).
    fn initial_step_guess<S: OdeSystem>(&mut self, system: &mut S) -> f64 {
        let Tolerances { rtol, atol } = self.tolerances;
        let (mut norm_f_sq, mut norm_y_sq) = (0.0, 0.0);
        for (&y, &f) in self.y.iter().zip(self.k[0].iter()) {
            let scale = atol + rtol * y.abs();
            norm_f_sq += (f / scale).powi(2);
            norm_y_sq += (y / scale).powi(2);
        }
        let euler_step = if norm_f_sq <= 1e-10 || norm_y_sq <= 1e-10 {
            1e-6
        } else {
            0.01 * (norm_y_sq / norm_f_sq).sqrt()
        }
        .min(self.max_step);

        self.y_stage.copy_from(&self.y);
        self.y_stage.axpy(euler_step, &self.k[0], 1.0);
        let (f0, rest) = self.k.split_at_mut(1);
        system.rhs(self.t + euler_step, &self.y_stage, &mut rest[0]);
        self.stats.rhs_evaluations += 1;

        let mut second_derivative_sq = 0.0;
        for ((&y, &f0), &f1) in self.y.iter().zip(f0[0].iter()).zip(rest[0].iter()) {
            let scale = atol + rtol * y.abs();
            second_derivative_sq += ((f1 - f0) / scale).powi(2);
        }
        let second_derivative = second_derivative_sq.sqrt() / euler_step;
        let largest = second_derivative.max(norm_f_sq.sqrt());
        let from_derivatives = if largest <= 1e-15 {
            (euler_step * 1e-3).max(1e-6)
        } else {
            (0.01 / largest).powf(0.2)
        };
        (100.0 * euler_step)
            .min(from_derivatives)
            .min(self.max_step)
    }
}

fn all_finite(v: &DVector<f64>) -> bool {
    v.iter().all(|x| x.is_finite())
}

/// Dense output of one accepted step on [t0, t1].
///
/// Stored in Hairer's form (`dopri5.f`, CONTD5): with θ = (t − t0) / h,
/// y(t) ≈ r1 + θ (r2 + (1 − θ) (r3 + θ (r4 + (1 − θ) r5))), a polynomial of degree 4 that is y0 at θ = 0, y1 at
/// θ = 1, and has derivative f there, so the interpolant is continuous (indeed C¹) across steps.
#[derive(Clone, Debug)]
pub struct DenseStep {
    t0: f64,
    t1: f64,
    h: f64,
    coefficients: [DVector<f64>; 5],
}

impl DenseStep {
    fn new(dimension: usize) -> Self {
        Self {
            t0: 0.0,
            t1: 0.0,
            h: 0.0,
            coefficients: std::array::from_fn(|_| DVector::zeros(dimension)),
        }
    }

    /// Takes the coefficients of the step of size h from (t0, y0) to (t1, y1) with stages k (`dopri5.f`, RCONT).
    fn store(
        &mut self,
        t0: f64,
        t1: f64,
        h: f64,
        y0: &DVector<f64>,
        y1: &DVector<f64>,
        k: &[DVector<f64>; 7],
    ) {
        self.t0 = t0;
        self.t1 = t1;
        self.h = h;
        let [r1, r2, r3, r4, r5] = &mut self.coefficients;
        let [k1, _, k3, k4, k5, k6, k7] = k;
        r1.copy_from(y0);
        for i in 0..y0.len() {
            let increment = y1[i] - y0[i];
            let bspl = h * k1[i] - increment;
            r2[i] = increment;
            r3[i] = bspl;
            r4[i] = increment - h * k7[i] - bspl;
            r5[i] = h
                * (D[0] * k1[i]
                    + D[2] * k3[i]
                    + D[3] * k4[i]
                    + D[4] * k5[i]
                    + D[5] * k6[i]
                    + D[6] * k7[i]);
        }
    }

    /// Start of the step (s).
    pub fn t0(&self) -> f64 {
        self.t0
    }

    /// End of the step (s).
    pub fn t1(&self) -> f64 {
        self.t1
    }

    /// Interpolated state at t ∈ [t0, t1] (4th order, continuous across steps).
    ///
    /// Outside [t0, t1] the polynomial extrapolates, with no accuracy promised.
    ///
    /// # Panics
    /// If `out` does not have the state dimension.
    pub fn interpolate(&self, t: f64, out: &mut DVector<f64>) {
        let [r1, r2, r3, r4, r5] = &self.coefficients;
        assert_eq!(
            out.len(),
            r1.len(),
            "interpolate needs a vector of the state dimension"
        );
        let theta = (t - self.t0) / self.h;
        let theta1 = 1.0 - theta;
        for (i, value) in out.iter_mut().enumerate() {
            *value = r1[i] + theta * (r2[i] + theta1 * (r3[i] + theta * (r4[i] + theta1 * r5[i])));
        }
    }
}

/// Which way an event function must cross zero to count.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Crossing {
    /// From strictly positive to zero or below (a contact force reaching zero).
    Falling,
    /// From strictly negative to zero or above.
    Rising,
}

/// Which end of the bracket survived the last Illinois update.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Kept {
    Left,
    Right,
}

/// The first crossing of g in the given direction inside the step: g must be strictly > 0 (Falling) / < 0 (Rising)
/// at the left end of a bracket and <= 0 / >= 0 at the right. g is evaluated at t0, at `interior_samples` equally
/// spaced interior points and at t1 (to catch a crossing that goes down and back up within one step), the first
/// bracket is refined on the dense output by a safeguarded method (Illinois / Anderson–Björck or Brent) until the
/// bracket is shorter than `time_tolerance` (s). Returns the event time (the right end of the final bracket, so
/// g(t_event) is on the far side of zero or at it) and writes the state there into `y_event`. `scratch` is a work
/// vector of the state dimension.
///
/// Requiring g strictly on the near side at the left end means that a restart exactly at an event (g = 0 at t0)
/// does not find the same event again.
///
/// The refinement is the Illinois variant of regula falsi (Dowell & Jarratt, BIT 11 (1971) 168–174), with two
/// safeguards. A trial point closer than half the tolerance to an end is moved to half the tolerance from it, as
/// the root finding of SUNDIALS' CVODE does (Hindmarsh et al., ACM TOMS 31 (2005) 363–396): regula falsi pins the
/// root from one side only, and this puts the next point across it, so the bracket closes from both sides. And a
/// bisection is taken whenever two iterations have not halved the bracket, which bounds the work by about three
/// times that of bisection. A smooth g is located in about four iterations after the sampling. `time_tolerance` is
/// raised to a few ulps of t when smaller, so that the loop ends.
pub fn find_crossing(
    step: &DenseStep,
    mut g: impl FnMut(f64, &DVector<f64>) -> f64,
    crossing: Crossing,
    interior_samples: usize,
    time_tolerance: f64,
    scratch: &mut DVector<f64>,
    y_event: &mut DVector<f64>,
) -> Option<f64> {
    step.interpolate(step.t0(), scratch);
    let g0 = g(step.t0(), scratch);
    step.interpolate(step.t1(), scratch);
    let g1 = g(step.t1(), scratch);
    find_crossing_with_ends(
        step,
        g,
        (g0, g1),
        crossing,
        interior_samples,
        time_tolerance,
        scratch,
        y_event,
    )
}

/// The most sampling intervals per step [`find_crossing_with_ends`] uses.
const MAX_SAMPLE_INTERVALS: usize = 16;

/// Sampled values that stay positive can still hide a dip through zero between them: a contact force grazing zero
/// for a few microseconds. When the smallest sample is a local minimum close to zero (below a quarter of the largest
/// |g| sampled), a golden-section search of the two intervals around it looks for the dip's bottom; a bottom at or
/// below zero gives the bracket (the sample on its left, the bottom).
fn graze(
    samples: &[(f64, f64)],
    g: &mut impl FnMut(f64) -> f64,
) -> Option<((f64, f64), (f64, f64))> {
    let (k, &(_, lowest)) = samples
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.1.total_cmp(&b.1.1))?;
    let largest = samples.iter().map(|s| s.1.abs()).fold(0.0, f64::max);
    if !(lowest > 0.0 && lowest < 0.25 * largest) {
        return None;
    }
    let (mut a, mut b) = (
        samples[k.saturating_sub(1)].0,
        samples[(k + 1).min(samples.len() - 1)].0,
    );
    const RATIO: f64 = 0.618_033_988_749_895;
    let (mut c, mut d) = (b - RATIO * (b - a), a + RATIO * (b - a));
    let (mut gc, mut gd) = (g(c), g(d));
    for _ in 0..GRAZE_ITERATIONS {
        if gc.min(gd) <= 0.0 {
            break;
        }
        if gc < gd {
            (b, d, gd) = (d, c, gc);
            c = b - RATIO * (b - a);
            gc = g(c);
        } else {
            (a, c, gc) = (c, d, gd);
            d = a + RATIO * (b - a);
            gd = g(d);
        }
    }
    let (bottom, g_bottom) = if gc <= gd { (c, gc) } else { (d, gd) };
    if g_bottom > 0.0 {
        return None;
    }
    let left = samples.iter().rev().find(|s| s.0 < bottom && s.1 > 0.0)?;
    Some((*left, (bottom, g_bottom)))
}

/// Golden-section steps of [`graze`]: they shrink the searched span to 0.618¹⁶ ≈ 5e-4 of two sampling intervals.
const GRAZE_ITERATIONS: usize = 16;

/// [`find_crossing`] for a caller that already knows g at both ends of the step (the end of the previous step, and
/// the step's last stage, which the FSAL property evaluates at exactly (t1, y1)): saves two evaluations per step.
#[allow(clippy::too_many_arguments)]
pub fn find_crossing_with_ends(
    step: &DenseStep,
    mut g: impl FnMut(f64, &DVector<f64>) -> f64,
    (g_start, g_end): (f64, f64),
    crossing: Crossing,
    interior_samples: usize,
    time_tolerance: f64,
    scratch: &mut DVector<f64>,
    y_event: &mut DVector<f64>,
) -> Option<f64> {
    // Signed so that the near side is positive for either direction.
    let sign = match crossing {
        Crossing::Falling => 1.0,
        Crossing::Rising => -1.0,
    };
    let mut signed_g = |t: f64| {
        step.interpolate(t, scratch);
        sign * g(t, scratch)
    };

    let (t0, t1) = (step.t0(), step.t1());
    let intervals = (interior_samples + 1).min(MAX_SAMPLE_INTERVALS);
    let mut samples = [(0.0, 0.0); MAX_SAMPLE_INTERVALS + 1];
    samples[0] = (t0, sign * g_start);
    let mut bracket = None;
    for i in 1..=intervals {
        samples[i] = if i == intervals {
            (t1, sign * g_end)
        } else {
            let t = t0 + (t1 - t0) * (i as f64 / intervals as f64);
            (t, signed_g(t))
        };
        if samples[i - 1].1 > 0.0 && samples[i].1 <= 0.0 {
            bracket = Some((samples[i - 1], samples[i]));
            break;
        }
    }
    let bracket = bracket.or_else(|| graze(&samples[..=intervals], &mut signed_g));
    let ((mut left, mut g_left), (mut right, mut g_right)) = bracket?;

    let tolerance = time_tolerance.max(4.0 * f64::EPSILON * t0.abs().max(t1.abs()));
    let mut widths_before = [f64::INFINITY; 2];
    let mut last_kept = None;
    while right - left > tolerance {
        let width = right - left;
        let mut t = if width > 0.5 * widths_before[0] {
            0.5 * (left + right)
        } else {
            // Regula falsi; g_left > 0 >= g_right, so the point lies in (left, right].
            let t = left + width * g_left / (g_left - g_right);
            t.max(left + 0.5 * tolerance).min(right - 0.5 * tolerance)
        };
        // Rounding in a bracket of a few ulps, or a NaN g, could put the point on an end.
        if t <= left || t >= right {
            t = 0.5 * (left + right);
        }
        widths_before = [widths_before[1], width];

        let g_t = signed_g(t);
        if g_t > 0.0 {
            left = t;
            g_left = g_t;
            // Illinois: an end kept twice in a row has its value halved, so the next point moves towards it.
            if last_kept == Some(Kept::Right) {
                g_right *= 0.5;
            }
            last_kept = Some(Kept::Right);
        } else {
            right = t;
            g_right = g_t;
            if last_kept == Some(Kept::Left) {
                g_left *= 0.5;
            }
            last_kept = Some(Kept::Left);
        }
    }
    step.interpolate(right, y_event);
    Some(right)
}

#[cfg(test)]
mod tests {
    use super::*;
    use differential_equations::prelude::{ExplicitRungeKutta, IVP, ODE};
    use proptest::prelude::*;
    use std::f64::consts::{FRAC_PI_2, PI};

    /// y0'' = −ω² y0, as (position, velocity).
    struct Harmonic {
        omega: f64,
    }

    impl OdeSystem for Harmonic {
        fn rhs(&mut self, _t: f64, y: &DVector<f64>, dydt: &mut DVector<f64>) {
            dydt[0] = y[1];
            dydt[1] = -self.omega * self.omega * y[0];
        }
    }

    /// y' = −y.
    struct Decay;

    impl OdeSystem for Decay {
        fn rhs(&mut self, _t: f64, y: &DVector<f64>, dydt: &mut DVector<f64>) {
            dydt[0] = -y[0];
        }
    }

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

    /// Free fall y'' = −g, as (height, velocity).
    struct Ball {
        gravity: f64,
    }

    impl OdeSystem for Ball {
        fn rhs(&mut self, _t: f64, y: &DVector<f64>, dydt: &mut DVector<f64>) {
            dydt[0] = y[1];
            dydt[1] = -self.gravity;
        }
    }

    /// y' = 4 t³ and y' = 3 t², whose solutions t⁴ and t³ the 4th-order dense output must reproduce exactly.
    struct Polynomials;

    impl OdeSystem for Polynomials {
        fn rhs(&mut self, t: f64, _y: &DVector<f64>, dydt: &mut DVector<f64>) {
            dydt[0] = 4.0 * t.powi(3);
            dydt[1] = 3.0 * t.powi(2);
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

    fn tolerances(tol: f64) -> Tolerances {
        Tolerances {
            rtol: tol,
            atol: tol,
        }
    }

    fn state(values: &[f64]) -> DVector<f64> {
        DVector::from_column_slice(values)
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

    #[test]
    fn dense_output_matches_closed_form_inside_steps_and_is_continuous() {
        let omega = 1.5;
        let mut system = Harmonic { omega };
        let mut solver = Dopri5::new(2, tolerances(1e-9));
        solver.reset(&mut system, 0.0, &state(&[1.0, 0.0]));
        let mut value = DVector::zeros(2);
        let mut end_of_previous: Option<DVector<f64>> = None;
        let mut worst = 0.0_f64;
        let t_end = 20.0;
        while solver.t() < t_end {
            let step = solver.step(&mut system, t_end).unwrap();
            step.interpolate(step.t0(), &mut value);
            if let Some(previous) = &end_of_previous {
                assert!(
                    (&value - previous).amax() < 1e-14,
                    "jump at t = {}",
                    step.t0()
                );
            }
            for j in 1..10 {
                let t = step.t0() + (step.t1() - step.t0()) * f64::from(j) / 10.0;
                step.interpolate(t, &mut value);
                worst = worst.max((value[0] - (omega * t).cos()).abs());
            }
            step.interpolate(step.t1(), &mut value);
            end_of_previous = Some(value.clone());
            assert!((&value - solver.y()).amax() < 1e-14);
        }
        assert!(worst < 1e-7, "dense output error {worst} at rtol 1e-9");
    }

    #[test]
    fn dense_output_is_exact_for_quartic_solutions() {
        // The continuous extension has order 4, so it reproduces t⁴ and t³ exactly at any θ: a wrong dense-output
        // weight would show here even though the step ends stay exact.
        let mut solver = Dopri5::new(2, tolerances(1e-6));
        solver.reset(&mut Polynomials, 0.0, &state(&[0.0, 0.0]));
        let mut value = DVector::zeros(2);
        let mut steps = 0;
        while solver.t() < 3.0 {
            let step = solver.step(&mut Polynomials, 3.0).unwrap();
            steps += 1;
            for j in 0..=8 {
                let t = step.t0() + (step.t1() - step.t0()) * f64::from(j) / 8.0;
                step.interpolate(t, &mut value);
                assert!(
                    (value[0] - t.powi(4)).abs() < 1e-12 * (1.0 + t.powi(4)),
                    "t = {t}"
                );
                assert!(
                    (value[1] - t.powi(3)).abs() < 1e-12 * (1.0 + t.powi(3)),
                    "t = {t}"
                );
            }
        }
        assert!(steps > 1);
    }

    /// The restricted three-body problem with Arenstorf's periodic initial values (HNW I, Sect. II.0, eq. 0.1).
    /// The constants are those of HNW I, rounded to the nearest f64.
    struct Arenstorf;

    impl Arenstorf {
        const MU: f64 = 0.012277471;
        const PERIOD: f64 = 17.065_216_560_157_964;
        const Y0: [f64; 4] = [0.994, 0.0, 0.0, -2.001_585_106_379_082_4];

        fn rhs(y: &[f64], dydt: &mut [f64]) {
            let (mu, mu1) = (Self::MU, 1.0 - Self::MU);
            let d1 = ((y[0] + mu).powi(2) + y[1].powi(2)).powf(1.5);
            let d2 = ((y[0] - mu1).powi(2) + y[1].powi(2)).powf(1.5);
            dydt[0] = y[2];
            dydt[1] = y[3];
            dydt[2] = y[0] + 2.0 * y[3] - mu1 * (y[0] + mu) / d1 - mu * (y[0] - mu1) / d2;
            dydt[3] = y[1] - 2.0 * y[2] - mu1 * y[1] / d1 - mu * y[1] / d2;
        }
    }

    impl OdeSystem for Arenstorf {
        fn rhs(&mut self, _t: f64, y: &DVector<f64>, dydt: &mut DVector<f64>) {
            Self::rhs(y.as_slice(), dydt.as_mut_slice());
        }
    }

    impl ODE<f64, [f64; 4]> for Arenstorf {
        fn diff(&self, _t: f64, y: &[f64; 4], dydt: &mut [f64; 4]) {
            Self::rhs(y, dydt);
        }
    }

    /// Van der Pol's oscillator, μ = 1: y0'' = μ (1 − y0²) y0' − y0.
    struct VanDerPol;

    impl VanDerPol {
        fn rhs(y: &[f64], dydt: &mut [f64]) {
            dydt[0] = y[1];
            dydt[1] = (1.0 - y[0] * y[0]) * y[1] - y[0];
        }
    }

    impl OdeSystem for VanDerPol {
        fn rhs(&mut self, _t: f64, y: &DVector<f64>, dydt: &mut DVector<f64>) {
            Self::rhs(y.as_slice(), dydt.as_mut_slice());
        }
    }

    impl ODE<f64, [f64; 2]> for VanDerPol {
        fn diff(&self, _t: f64, y: &[f64; 2], dydt: &mut [f64; 2]) {
            Self::rhs(y, dydt);
        }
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

    /// Steps cos t (the harmonic oscillator with ω = 1) from 0 and returns the first crossing of g in the given
    /// direction with its state, located to `time_tolerance`.
    fn first_crossing_of_cosine(
        g: impl Fn(f64, &DVector<f64>) -> f64,
        crossing: Crossing,
        t_end: f64,
    ) -> Option<(f64, DVector<f64>)> {
        let mut system = Harmonic { omega: 1.0 };
        let mut solver = Dopri5::new(2, tolerances(1e-12));
        solver.reset(&mut system, 0.0, &state(&[1.0, 0.0]));
        let (mut scratch, mut y_event) = (DVector::zeros(2), DVector::zeros(2));
        while solver.t() < t_end {
            let step = solver.step(&mut system, t_end).unwrap();
            if let Some(t) = find_crossing(step, &g, crossing, 4, 1e-12, &mut scratch, &mut y_event)
            {
                return Some((t, y_event));
            }
        }
        None
    }

    #[test]
    fn falling_crossing_of_cosine_is_at_half_pi() {
        let (t, y) =
            first_crossing_of_cosine(|_, y| y[0], Crossing::Falling, 10.0).expect("cos t falls");
        assert!((t - FRAC_PI_2).abs() < 1e-10, "t = {t}");
        assert!(y[0] <= 0.0, "the event state is on the far side of zero");
        assert!(
            (y[1] + 1.0).abs() < 1e-10,
            "velocity −sin(π/2) = −1, got {}",
            y[1]
        );
    }

    #[test]
    fn rising_crossing_of_cosine_is_at_three_half_pi() {
        // The falling zero at π/2 comes first and must be passed over.
        let (t, y) =
            first_crossing_of_cosine(|_, y| y[0], Crossing::Rising, 10.0).expect("cos t rises");
        assert!((t - 3.0 * FRAC_PI_2).abs() < 1e-10, "t = {t}");
        assert!(y[0] >= 0.0);
    }

    #[test]
    fn no_event_while_g_stays_positive() {
        let found = first_crossing_of_cosine(|_, y| y[0] + 1.5, Crossing::Falling, 20.0);
        assert_eq!(found, None);
    }

    #[test]
    fn dip_inside_one_step_is_caught_by_interior_samples() {
        let mut solver = Dopri5::new(1, tolerances(1e-6));
        solver.reset(&mut Decay, 0.0, &state(&[1.0]));
        let step = solver.step(&mut Decay, 10.0).unwrap();
        let (t0, h) = (step.t0(), step.t1() - step.t0());
        // Positive at both ends of the step, negative on (centre − half_width, centre + half_width).
        let (centre, half_width) = (t0 + 0.37 * h, 0.05 * h);
        let dip = |t: f64, _: &DVector<f64>| (t - centre).powi(2) - half_width.powi(2);
        let (mut scratch, mut y_event) = (DVector::zeros(1), DVector::zeros(1));
        let tolerance = 1e-9 * h;

        let unsampled = find_crossing(
            step,
            dip,
            Crossing::Falling,
            0,
            tolerance,
            &mut scratch,
            &mut y_event,
        );
        assert_eq!(unsampled, None, "the ends alone cannot see the dip");

        let t = find_crossing(
            step,
            dip,
            Crossing::Falling,
            20,
            tolerance,
            &mut scratch,
            &mut y_event,
        )
        .expect("samples every h/21 < 2 · half_width see the dip");
        let expected = centre - half_width;
        assert!(
            t >= expected && t - expected <= tolerance,
            "t = {t}, expected {expected}"
        );
        let mut at_t = DVector::zeros(1);
        step.interpolate(t, &mut at_t);
        assert_eq!(y_event, at_t);
    }

    #[test]
    fn bouncing_ball_impact_times_match_closed_form() {
        let (gravity, height, restitution) = (9.81, 1.0, 0.8_f64);
        let mut ball = Ball { gravity };
        let mut solver = Dopri5::new(2, tolerances(1e-10));
        solver.reset(&mut ball, 0.0, &state(&[height, 0.0]));
        let (mut scratch, mut y_event) = (DVector::zeros(2), DVector::zeros(2));
        let first_fall = (2.0 * height / gravity).sqrt();
        let t_end = 5.0;
        let mut impacts = Vec::new();
        while impacts.len() < 6 {
            let step = solver.step(&mut ball, t_end).unwrap();
            if let Some(t) = find_crossing(
                step,
                |_, y| y[0],
                Crossing::Falling,
                8,
                1e-12,
                &mut scratch,
                &mut y_event,
            ) {
                let k = impacts.len() as i32;
                // Impact speed after k bounces: e^k g t1.
                let speed = restitution.powi(k) * gravity * first_fall;
                assert!(
                    (y_event[1] + speed).abs() < 1e-8,
                    "impact {k}: v = {}",
                    y_event[1]
                );
                impacts.push(t);
                y_event[1] *= -restitution;
                solver.reset(&mut ball, t, &y_event);
            }
        }
        for (k, &t) in impacts.iter().enumerate() {
            // t_k = t1 (1 + 2 (e + e² + … + e^k)): each flight after a bounce lasts 2 e^k t1.
            let flights: f64 = (1..=k as i32).map(|j| restitution.powi(j)).sum();
            let expected = first_fall * (1.0 + 2.0 * flights);
            assert!((t - expected).abs() < 1e-9, "impact {k}: {t} vs {expected}");
        }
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

    proptest! {
        /// For a linear g with its root r anywhere in the step, the located time is the right end of a bracket of
        /// r no longer than the tolerance: r ≤ t_event ≤ r + tolerance.
        #[test]
        fn located_time_brackets_the_root_from_the_right(
            fraction in 0.001_f64..0.999,
            slope in prop_oneof![-1e3_f64..-1e-3, 1e-3_f64..1e3],
            curvature in -1.0_f64..1.0,
            samples in 0_usize..6,
        ) {
            let mut solver = Dopri5::new(1, tolerances(1e-6));
            solver.reset(&mut Decay, 0.0, &state(&[1.0]));
            let step = solver.step(&mut Decay, 10.0).unwrap();
            let root = step.t0() + fraction * (step.t1() - step.t0());
            // g = slope · (root − t) · (1 + curvature² (t − root)²) has the single root `root`.
            let g = |t: f64, _: &DVector<f64>| slope * (root - t) * (1.0 + (curvature * (t - root)).powi(2));
            let crossing = if slope > 0.0 { Crossing::Falling } else { Crossing::Rising };
            let tolerance = 1e-10;
            let (mut scratch, mut y_event) = (DVector::zeros(1), DVector::zeros(1));
            let t = find_crossing(step, g, crossing, samples, tolerance, &mut scratch, &mut y_event);
            let t = t.expect("the root lies inside the step");
            prop_assert!(t >= root && t - root <= tolerance, "t = {}, root = {}", t, root);
            let opposite = if slope > 0.0 { Crossing::Rising } else { Crossing::Falling };
            prop_assert_eq!(
                find_crossing(step, g, opposite, samples, tolerance, &mut scratch, &mut y_event),
                None
            );
        }
    }
}
