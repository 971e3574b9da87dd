//! What the event loop asks of any adaptive stepper with dense output, so that it can run DOPRI5 or DOP853.

use nalgebra::DVector;

use super::{DenseOutput, DenseStep, Dopri5, IntegratorError, OdeSystem, Stats};

/// An adaptive one-step method with dense output, restartable after an event changes the state.
///
/// The view a step returns borrows the stepper; in code generic over `Stepper` that borrow lasts to the end of the
/// view's scope (the compiler cannot see that the view has no destructor), so close that scope before calling the
/// stepper again.
pub trait Stepper {
    /// What [`Stepper::step`] hands back: a view of the accepted step's dense output.
    type Dense<'a>: DenseOutput
    where
        Self: 'a;
    /// (Re)start at (t, y), evaluating f(t, y); keeps the last step size as the next guess if there was one.
    fn reset<S: OdeSystem>(&mut self, system: &mut S, t: f64, y: &DVector<f64>);
    /// One accepted step, never past `t_max`; rejected trials are retried inside.
    fn step<S: OdeSystem>(
        &mut self,
        system: &mut S,
        t_max: f64,
    ) -> Result<Self::Dense<'_>, IntegratorError>;
    /// Time of the current state (s).
    fn t(&self) -> f64;
    /// Current state, at [`Stepper::t`].
    fn y(&self) -> &DVector<f64>;
    /// Work done since the stepper was made.
    fn stats(&self) -> Stats;
}

impl DenseOutput for &DenseStep {
    fn t0(&self) -> f64 {
        DenseStep::t0(self)
    }

    fn t1(&self) -> f64 {
        DenseStep::t1(self)
    }

    fn interpolate(&self, t: f64, out: &mut DVector<f64>) {
        DenseStep::interpolate(self, t, out);
    }
}

impl Stepper for Dopri5 {
    type Dense<'a> = &'a DenseStep;

    fn reset<S: OdeSystem>(&mut self, system: &mut S, t: f64, y: &DVector<f64>) {
        Dopri5::reset(self, system, t, y);
    }

    fn step<S: OdeSystem>(
        &mut self,
        system: &mut S,
        t_max: f64,
    ) -> Result<&DenseStep, IntegratorError> {
        Dopri5::step(self, system, t_max)
    }

    fn t(&self) -> f64 {
        Dopri5::t(self)
    }

    fn y(&self) -> &DVector<f64> {
        Dopri5::y(self)
    }

    fn stats(&self) -> Stats {
        Dopri5::stats(self)
    }
}
