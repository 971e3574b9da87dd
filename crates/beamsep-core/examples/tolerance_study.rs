//! Accuracy against cost of the two Runge–Kutta pairs on the default scenario: for each method and tolerance, the
//! steps, the f evaluations and the error of the summary and of the exit state against a tight-tolerance run
//! (DOP853 at rtol 1e-12, atol 1e-15); then steps and time per method against the mode count at 360 km/h. Run with `cargo run --release -p beamsep-core --example tolerance_study`.

use std::time::Instant;

use beamsep_core::beam::ModalBasis;
use beamsep_core::scenario::{Scenario, SolverMethod};
use beamsep_core::simulation::{Run, RunOptions, simulate};

fn run(speed_kmh: f64, method: SolverMethod, rtol: f64, atol: f64) -> (Run, f64) {
    run_modes(speed_kmh, 10, method, rtol, atol)
}

fn run_modes(
    speed_kmh: f64,
    modes: usize,
    method: SolverMethod,
    rtol: f64,
    atol: f64,
) -> (Run, f64) {
    let mut s = Scenario::default();
    s.beam.modes = modes;
    s.oscillator.speed_kmh = speed_kmh;
    s.solver.method = method;
    s.solver.rtol = rtol;
    s.solver.atol = atol;
    let options = RunOptions {
        samples: 0,
        modal_samples: 2,
        ..RunOptions::default()
    };
    let started = Instant::now();
    let mut r = simulate(&s, &options).unwrap();
    let mut best = started.elapsed().as_secs_f64();
    for _ in 0..4 {
        let started = Instant::now();
        r = simulate(&s, &options).unwrap();
        best = best.min(started.elapsed().as_secs_f64());
    }
    (r, best)
}

/// The largest relative error of the summary's extremes, and of the separation instants relative to the traverse.
fn errors(r: &Run, reference: &Run) -> (f64, f64, f64) {
    let (a, b) = (&r.summary, &reference.summary);
    let rel = |x: f64, y: f64| ((x - y) / y).abs();
    let extremes = rel(a.max_contact_force, b.max_contact_force)
        .max(rel(a.min_w_load, b.min_w_load))
        .max(rel(a.max_abs_w_midspan, b.max_abs_w_midspan));
    let events = if r.events.len() == reference.events.len() {
        r.events
            .iter()
            .zip(&reference.events)
            .map(|(e, f)| (e.xi - f.xi).abs())
            .fold(0.0, f64::max)
    } else {
        f64::INFINITY
    };
    let n = reference.modes.count();
    let exit = |run: &Run| run.modal.q[n..].to_vec();
    let (q, q_ref) = (exit(r), exit(reference));
    let scale = q_ref.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let state = q
        .iter()
        .zip(&q_ref)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max)
        / scale;
    (extremes, events, state)
}

fn main() {
    for speed in [100.0, 360.0] {
        let (reference, _) = run(speed, SolverMethod::Dop853, 1e-12, 1e-15);
        println!(
            "{speed} km/h: reference {} events, peak force {:.6} N",
            reference.events.len(),
            reference.summary.max_contact_force
        );
        println!(
            "method  rtol    atol    steps  f-evals  time(us)  extremes-rel-err  event-xi-err  exit-q-rel-err"
        );
        for method in [SolverMethod::Dopri5, SolverMethod::Dop853] {
            for (rtol, atol) in [
                (1e-6, 1e-8),
                (1e-6, 1e-9),
                (1e-7, 1e-10),
                (1e-8, 1e-10),
                (1e-5, 1e-8),
                (1e-4, 1e-7),
            ] {
                let (r, time) = run(speed, method, rtol, atol);
                let (extremes, events, state) = errors(&r, &reference);
                println!(
                    "{:7} {rtol:.0e} {atol:.0e} {:6} {:8} {:9.0} {extremes:17.2e} {events:13.2e} {state:14.2e}",
                    method.name(),
                    r.summary.steps,
                    r.summary.rhs_evaluations,
                    time * 1e6
                );
            }
        }
    }
    println!("360 km/h, default tolerances: modes, then steps and time (ms) per method");
    for modes in [10, 20, 40, 80, 160] {
        let (a, ta) = run_modes(360.0, modes, SolverMethod::Dop853, 1e-6, 1e-8);
        let (b, tb) = run_modes(360.0, modes, SolverMethod::Dopri5, 1e-6, 1e-8);
        println!(
            "{modes:4}  dop853 {:6} {:8.3}  dopri5 {:6} {:8.3}  time ratio {:.2}",
            a.summary.steps,
            ta * 1e3,
            b.summary.steps,
            tb * 1e3,
            tb / ta
        );
    }
}
