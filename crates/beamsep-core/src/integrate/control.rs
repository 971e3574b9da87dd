//! The step-size control shared by the embedded Runge–Kutta pairs ([`super::Dopri5`], [`super::Dop853`],
//! [`super::Sdirk4`]), as in Hairer's codes (HNW I, Sect. II.4; HNW II, Sect. IV.2 and IV.8): a trial is accepted
//! when its error norm is at most 1; the next step is h · safety · err^−α · err_old^β within [fac_min, fac_max] of h,
//! never larger than h right after a rejection; a rejected trial is retried with h · safety · err^−α, at least
//! fac_min · h, or with fac_min · h when it overflowed or its stages could not be solved; the step lands on `t_max`
//! when that is within 1 % of a step; and the run stops once 0.1 h no longer changes t.
//!
//! Each method brings its tableau, stages, error estimate and dense output ([`EmbeddedPair`]) and its constants
//! ([`Control`]).

use nalgebra::DVector;

use super::{IntegratorError, OdeSystem, Stats, Tolerances};

/// One method's constants of the step-size control.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Control {
    /// The method's name in panic messages.
    pub name: &'static str,
    /// Safety factor on the optimal step.
    pub safety: f64,
    /// Smallest allowed ratio h_new / h.
    pub fac_min: f64,
    /// Largest allowed ratio h_new / h.
    pub fac_max: f64,
    /// α, the exponent of the current error: 1/(q + 1) for an estimate of order q, less the part the PI term takes.
    pub exponent: f64,
    /// β, the weight of the previous accepted error in Hairer's "stabilized step size control" (HNW II, Sect. IV.2),
    /// which damps the step-size oscillation of an explicit method at its edge of stability; 0 for none.
    pub beta: f64,
    /// How the ratio is rounded.
    pub ratio: RatioForm,
}

/// How the step ratio is computed. The two forms are the same rule and round differently, so the next step can
/// differ in its last bit, and the trajectory then by up to the tolerance where an accept/reject decision flips.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum RatioForm {
    /// h_new = h / clamp(err^α / err_old^β / safety, 1 / fac_max, 1 / fac_min), and after a rejection
    /// h / min(err^α / safety, 1 / fac_min): Hairer's Fortran (`dopri5.f`, `dop853.f`, `sdirk4.f`).
    Quotient,
    /// h_new = h · clamp(safety / err^α · err_old^β, fac_min, fac_max), and after a rejection
    /// h · clamp(safety / err^α, fac_min, 1): the formula as HNW II, Sect. IV.8 writes it.
    Product,
}

/// Floor on the remembered error, so that one nearly exact step does not make the next grow without bound
/// (`dopri5.f` FACOLD); also its value at a (re)start, where there is no history.
const ERR_OLD_FLOOR: f64 = 1.0e-4;

/// What a trial step found.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Trial {
    /// The error norm (1 = the tolerance), every stage, the new state and the norm finite.
    Error(f64),
    /// A stage, the new state or the error overflowed or turned NaN: retried with fac_min · h, since a large step
    /// can overflow where a small one does not, and reported as [`IntegratorError::NonFinite`] if that drives the
    /// step to underflow.
    NonFinite,
    /// A stage equation was not solved (an implicit method's linear solver gave up): retried with fac_min · h, and
    /// reported as a step-size underflow if that drives the step to nothing.
    Unsolved,
}

/// The controller's state, which each method owns one of.
#[derive(Clone, Debug)]
pub(super) struct StepControl {
    control: Control,
    tolerances: Tolerances,
    max_step: f64,
    /// Time of the current state (s).
    t: f64,
    /// Size of the next trial step; `None` until the first reset.
    step_guess: Option<f64>,
    /// Error norm of the last accepted step, the memory of the PI term.
    err_old: f64,
    /// Hairer's rule: right after a rejection the step must not grow, or the controller oscillates.
    last_rejected: bool,
    /// Whether t, y and f(t, y) at the last reset were finite; no step size can repair a bad start.
    start_is_finite: bool,
    /// Work done so far; the methods count their evaluations of f here.
    pub stats: Stats,
}

impl StepControl {
    /// # Panics
    /// If a tolerance is negative, non-finite, or both are zero (the error norm would divide by zero).
    pub fn new(control: Control, tolerances: Tolerances) -> Self {
        let Tolerances { rtol, atol } = tolerances;
        assert!(
            rtol.is_finite() && atol.is_finite() && rtol >= 0.0 && atol >= 0.0 && rtol + atol > 0.0,
            "{} tolerances must be finite, non-negative and not both zero (got rtol = {rtol}, atol = {atol})",
            control.name
        );
        Self {
            control,
            tolerances,
            max_step: f64::INFINITY,
            t: 0.0,
            step_guess: None,
            err_old: ERR_OLD_FLOOR,
            last_rejected: false,
            start_is_finite: false,
            stats: Stats::default(),
        }
    }

    /// Caps every step at `max_step` (s).
    ///
    /// # Panics
    /// If `max_step` is not positive.
    pub fn set_max_step(&mut self, max_step: f64) {
        assert!(
            max_step > 0.0,
            "the maximum step must be positive (got {max_step} s)"
        );
        self.max_step = max_step;
    }

    pub fn max_step(&self) -> f64 {
        self.max_step
    }

    pub fn tolerances(&self) -> Tolerances {
        self.tolerances
    }

    pub fn t(&self) -> f64 {
        self.t
    }

    /// (Re)starts at t, where the state and f were found finite or not; clears the error memory, since it described
    /// the trajectory before the jump. True if there is no usable step guess yet, and the method must set one
    /// ([`StepControl::set_step_guess`]).
    pub fn restart(&mut self, t: f64, start_is_finite: bool) -> bool {
        self.t = t;
        self.start_is_finite = t.is_finite() && start_is_finite;
        self.err_old = ERR_OLD_FLOOR;
        self.last_rejected = false;
        !self.step_guess.is_some_and(|h| h.is_finite() && h > 0.0)
    }

    pub fn set_step_guess(&mut self, h: f64) {
        self.step_guess = Some(h);
    }

    /// The weight of component i in the error norm, atol + rtol · max(|y_i(t)|, |y_i(t + h)|) (HNW I, Sect. II.4).
    pub fn scale(&self, y0: f64, y1: f64) -> f64 {
        self.tolerances.atol + self.tolerances.rtol * y0.abs().max(y1.abs())
    }

    /// The next step after an accepted one of size h with error norm err.
    fn next_step(&self, h: f64, err: f64) -> f64 {
        let Control {
            safety,
            fac_min,
            fac_max,
            exponent,
            beta,
            ratio,
            ..
        } = self.control;
        let h_new = match ratio {
            RatioForm::Quotient => {
                h / (err.powf(exponent) / self.err_old.powf(beta) / safety)
                    .clamp(1.0 / fac_max, 1.0 / fac_min)
            }
            RatioForm::Product => {
                h * (safety / err.powf(exponent) * self.err_old.powf(beta)).clamp(fac_min, fac_max)
            }
        };
        if self.last_rejected {
            h_new.min(h)
        } else {
            h_new
        }
    }

    /// The retry after a trial of size h was rejected with error norm err > 1.
    fn retry_step(&self, h: f64, err: f64) -> f64 {
        let Control {
            safety,
            fac_min,
            exponent,
            ratio,
            ..
        } = self.control;
        let error_factor = err.powf(exponent);
        match ratio {
            RatioForm::Quotient => h / (error_factor / safety).min(1.0 / fac_min),
            RatioForm::Product => h * (safety / error_factor).clamp(fac_min, 1.0),
        }
    }
}

/// A Runge–Kutta method with an embedded error estimate, as [`step`] drives it.
pub(super) trait EmbeddedPair {
    fn control(&mut self) -> &mut StepControl;
    /// The stages of a step of size h from the current state, the new state and its error norm.
    fn trial<S: OdeSystem>(&mut self, system: &mut S, h: f64) -> Trial;
    /// Completes a trial whose error is accepted: evaluates the stages a method needs only then (f at the new point,
    /// t_new). False if they are not finite: the trial is then rejected as [`Trial::NonFinite`].
    fn complete<S: OdeSystem>(&mut self, system: &mut S, t_new: f64) -> bool;
    /// Makes the completed step of size h, from [`StepControl::t`] to t_new, current, with its dense output.
    fn accept(&mut self, t_new: f64, h: f64);
}

/// One accepted step of `method`, never past `t_max`: rejected trials are retried inside.
///
/// # Panics
/// If the method was never reset, or if `t_max` is not after the current time.
pub(super) fn step<M: EmbeddedPair, S: OdeSystem>(
    method: &mut M,
    system: &mut S,
    t_max: f64,
) -> Result<(), IntegratorError> {
    let control = method.control();
    let name = control.control.name;
    let t = control.t;
    let mut h = control.step_guess.unwrap_or_else(|| {
        panic!("{name}::step needs {name}::reset first, to set the initial state")
    });
    assert!(
        t_max > t,
        "{name}::step integrates forward: t_max = {t_max} s must be after t = {t} s"
    );
    if !control.start_is_finite {
        return Err(IntegratorError::NonFinite { t });
    }
    let fac_min = control.control.fac_min;
    let max_step = control.max_step;
    let mut last_trial_finite = true;
    loop {
        h = h.min(max_step);
        // dopri5.f: the step is lost once 0.1 h no longer changes t in floating point.
        if h.is_nan() || h <= 10.0 * f64::EPSILON * t.abs() {
            method.control().step_guess = Some(h);
            return Err(if last_trial_finite {
                IntegratorError::StepSizeUnderflow { t, h }
            } else {
                IntegratorError::NonFinite { t }
            });
        }
        // dopri5.f: take the rest when it is within 1 % of a step, rather than leave a sliver for later.
        let remaining = t_max - t;
        let lands_on_t_max = remaining <= 1.01 * h && remaining <= max_step;
        if lands_on_t_max {
            h = remaining;
        }
        let t_new = if lands_on_t_max { t_max } else { t + h };

        let mut trial = method.trial(system, h);
        if let Trial::Error(err) = trial
            && err <= 1.0
            && !method.complete(system, t_new)
        {
            trial = Trial::NonFinite;
        }
        let control = method.control();
        match trial {
            Trial::Error(err) if err <= 1.0 => {
                let h_new = control.next_step(h, err);
                control.err_old = err.max(ERR_OLD_FLOOR);
                control.last_rejected = false;
                control.step_guess = Some(h_new);
                control.stats.accepted += 1;
                method.accept(t_new, h);
                method.control().t = t_new;
                return Ok(());
            }
            Trial::Error(err) => {
                last_trial_finite = true;
                h = control.retry_step(h, err);
            }
            Trial::NonFinite => {
                last_trial_finite = false;
                h *= fac_min;
            }
            Trial::Unsolved => {
                last_trial_finite = true;
                h *= fac_min;
            }
        }
        control.stats.rejected += 1;
        control.last_rejected = true;
    }
}

/// Hairer's starting step for a method of order p (HNW I, Sect. II.4, "Starting Step Size"; `dopri5.f` and
/// `dop853.f` HINIT): an explicit Euler step of a size set by ‖y‖ / ‖f‖ estimates the second derivative, and the step
/// is chosen so that h^p · max(‖f‖, ‖y''‖) = 0.01. Costs one evaluation of f, into `f1`; `y_euler` is a work vector.
#[allow(clippy::too_many_arguments)]
pub(super) fn hairer_initial_step<S: OdeSystem>(
    control: &mut StepControl,
    system: &mut S,
    order: f64,
    y: &DVector<f64>,
    f0: &DVector<f64>,
    y_euler: &mut DVector<f64>,
    f1: &mut DVector<f64>,
) -> f64 {
    let Tolerances { rtol, atol } = control.tolerances;
    let max_step = control.max_step;
    let (mut norm_f_sq, mut norm_y_sq) = (0.0, 0.0);
    for (&y, &f) in y.iter().zip(f0.iter()) {
        let scale = atol + rtol * y.abs();
        norm_f_sq += (f / scale).powi(2);
        norm_y_sq += (y / scale).powi(2);
    }
    let euler_step = if norm_f_sq <= 1e-10 || norm_y_sq <= 1e-10 {
        1e-6
    } else {
        0.01 * (norm_y_sq / norm_f_sq).sqrt()
    }
    .min(max_step);

    y_euler.copy_from(y);
    y_euler.axpy(euler_step, f0, 1.0);
    system.rhs(control.t + euler_step, y_euler, f1);
    control.stats.rhs_evaluations += 1;

    let mut second_derivative_sq = 0.0;
    for ((&y, &f0), &f1) in y.iter().zip(f0.iter()).zip(f1.iter()) {
        let scale = atol + rtol * y.abs();
        second_derivative_sq += ((f1 - f0) / scale).powi(2);
    }
    let second_derivative = second_derivative_sq.sqrt() / euler_step;
    let largest = second_derivative.max(norm_f_sq.sqrt());
    let from_derivatives = if largest <= 1e-15 {
        (euler_step * 1e-3).max(1e-6)
    } else {
        (0.01 / largest).powf(1.0 / order)
    };
    (100.0 * euler_step).min(from_derivatives).min(max_step)
}

pub(super) fn all_finite(v: &DVector<f64>) -> bool {
    v.as_slice().iter().all(|x| x.is_finite())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn controller(ratio: RatioForm, beta: f64) -> StepControl {
        let control = Control {
            name: "Test",
            safety: 0.9,
            fac_min: 0.2,
            fac_max: 5.0,
            exponent: 0.25,
            beta,
            ratio,
        };
        StepControl::new(
            control,
            Tolerances {
                rtol: 1e-6,
                atol: 1e-6,
            },
        )
    }

    #[test]
    fn both_ratio_forms_follow_the_error_within_their_bounds() {
        for form in [RatioForm::Quotient, RatioForm::Product] {
            let mut c = controller(form, 0.0);
            // 0.9 · err^(−1/4) = 2 at err = (0.9 / 2)⁴.
            let doubling = (0.9_f64 / 2.0).powi(4);
            assert!((c.next_step(1.0, doubling) - 2.0).abs() < 1e-15, "{form:?}");
            assert!(
                (c.next_step(1.0, 1e-30) - 5.0).abs() < 1e-15,
                "{form:?}: fac_max"
            );
            // 0.9 · 16^(−1/4) = 0.45 after a rejection; 0.9 · (1e8)^(−1/4) = 0.009 is held at fac_min.
            assert!((c.retry_step(1.0, 16.0) - 0.45).abs() < 1e-15, "{form:?}");
            assert!(
                (c.retry_step(1.0, 1e8) - 0.2).abs() < 1e-15,
                "{form:?}: fac_min"
            );
            c.last_rejected = true;
            assert_eq!(
                c.next_step(1.0, doubling),
                1.0,
                "{form:?}: no growth after a rejection"
            );
        }
    }

    #[test]
    fn the_pi_term_scales_the_next_step_with_the_previous_error_to_the_beta() {
        let (err, beta) = ((0.9_f64 / 2.0).powi(4), 0.04);
        let mut c = controller(RatioForm::Quotient, beta);
        let after_restart = c.next_step(1.0, err);
        c.err_old = 1.0;
        let after_an_error_at_the_tolerance = c.next_step(1.0, err);
        // h_new = h · safety · err^(−α) · err_old^β: err_old from the floor 1e-4 to 1 multiplies it by (1e4)^β.
        let expected = 1e4_f64.powf(beta);
        assert!((after_an_error_at_the_tolerance / after_restart - expected).abs() < 1e-12);
    }
}
