//! Small systems with known solutions, shared by the tests of the stepper, its dense output and event location.

use differential_equations::prelude::ODE;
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

/// The restricted three-body problem with Arenstorf's periodic initial values (HNW I, Sect. II.0, eq. 0.1).
/// The constants are those of HNW I, rounded to the nearest f64.
pub(super) struct Arenstorf;

impl Arenstorf {
    pub(super) const MU: f64 = 0.012277471;
    pub(super) const PERIOD: f64 = 17.065_216_560_157_964;
    pub(super) const Y0: [f64; 4] = [0.994, 0.0, 0.0, -2.001_585_106_379_082_4];

    pub(super) fn rhs(y: &[f64], dydt: &mut [f64]) {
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
pub(super) struct VanDerPol;

impl VanDerPol {
    pub(super) fn rhs(y: &[f64], dydt: &mut [f64]) {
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
