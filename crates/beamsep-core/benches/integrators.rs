//! DOP853 against DOPRI5 on the same stiff linear system, side by side in one run: ten undamped modes with
//! beam-like frequencies ω_n = 10 n² rad/s (10 … 1000 rad/s), forced at 30 rad/s from rest, integrated over 1 s.
//! Each bench returns the number of evaluations of f, so a reader can set time against work.
//!
//! `cargo bench -p beamsep-core --bench integrators`

use beamsep_core::integrate::{Dop853, Stepper};
use beamsep_core::integrate::{Dopri5, OdeSystem, Tolerances};
use nalgebra::DVector;

fn main() {
    divan::main();
}

const MODES: usize = 10;

/// q_n'' = −ω_n² q_n + ω_1² cos(30 t), as (q_1 … q_10, q̇_1 … q̇_10).
struct ModalBeam;

impl OdeSystem for ModalBeam {
    fn rhs(&mut self, t: f64, y: &DVector<f64>, dydt: &mut DVector<f64>) {
        let omega = |n: usize| 10.0 * ((n + 1) * (n + 1)) as f64;
        let force = omega(0).powi(2) * (30.0 * t).cos();
        for n in 0..MODES {
            dydt[n] = y[MODES + n];
            dydt[MODES + n] = force - omega(n).powi(2) * y[n];
        }
    }
}

fn tolerances(tol: f64) -> Tolerances {
    Tolerances {
        rtol: tol,
        atol: tol,
    }
}

/// Integrates the modal beam over 1 s and returns the evaluations of f.
fn run<M: Stepper>(mut stepper: M) -> usize {
    let t_end = 1.0;
    stepper.reset(&mut ModalBeam, 0.0, &DVector::zeros(2 * MODES));
    while stepper.t() < t_end {
        stepper.step(&mut ModalBeam, t_end).unwrap();
    }
    stepper.stats().rhs_evaluations
}

#[divan::bench(args = [1e-6, 1e-9])]
fn dop853(tol: f64) -> usize {
    run(Dop853::new(2 * MODES, tolerances(divan::black_box(tol))))
}

#[divan::bench(args = [1e-6, 1e-9])]
fn dopri5(tol: f64) -> usize {
    run(Dopri5::new(2 * MODES, tolerances(divan::black_box(tol))))
}
