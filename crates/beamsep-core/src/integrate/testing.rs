//! Small systems with known solutions, shared by the tests of the stepper, its dense output and event location.

use nalgebra::DVector;

use super::{OdeSystem, Tolerances};

/// y0'' = −ω² y0, as (position, velocity).
pub(super) struct Harmonic {
    pub(super) omega: f64,
}

impl OdeSystem for Harmonic {
    fn rhs(&mut self, _t: f64, y: &DVector<f64>, dydt: &mut DVector<f64>) {
        dydt[0] = y[1];
        dydt[1] = -self.omega * self.omega * y[0];
    }
}

/// y' = −y.
pub(super) struct Decay;

impl OdeSystem for Decay {
    fn rhs(&mut self, _t: f64, y: &DVector<f64>, dydt: &mut DVector<f64>) {
        dydt[0] = -y[0];
    }
}

/// Free fall y'' = −g, as (height, velocity).
pub(super) struct Ball {
    pub(super) gravity: f64,
}

impl OdeSystem for Ball {
    fn rhs(&mut self, _t: f64, y: &DVector<f64>, dydt: &mut DVector<f64>) {
        dydt[0] = y[1];
        dydt[1] = -self.gravity;
    }
}

pub(super) fn tolerances(tol: f64) -> Tolerances {
    Tolerances {
        rtol: tol,
        atol: tol,
    }
}

pub(super) fn state(values: &[f64]) -> DVector<f64> {
    DVector::from_column_slice(values)
}
