//! Solver speed (issue targets, on one core of a developer machine): the default scenario in under 200 µs per run,
//! a 400-speed sweep from 100 to 400 km/h in under 0.2 s on two cores, cost per step linear in the mode count.
//!
//! `cargo bench -p beamsep-core --bench solver`

use beamsep_core::modes::Supports;
use beamsep_core::scenario::Scenario;
use beamsep_core::simulation::{RunOptions, simulate};
use beamsep_core::sweep::SweepPlan;

fn main() {
    divan::main();
}

fn no_samples() -> RunOptions<'static> {
    RunOptions {
        samples: 0,
        cancel: None,
        ..RunOptions::default()
    }
}

/// The paper's case: 10 modes, 360 km/h, plastic law, events only.
#[divan::bench]
fn default_scenario() -> usize {
    let scenario = Scenario::default();
    simulate(divan::black_box(&scenario), &no_samples())
        .unwrap()
        .summary
        .steps
}

/// The same with the 1001-sample series that `beamsep run` writes.
#[divan::bench]
fn default_scenario_with_series() -> usize {
    let scenario = Scenario::default();
    simulate(divan::black_box(&scenario), &RunOptions::default())
        .unwrap()
        .series
        .len()
}

/// 400 speeds from 100 to 400 km/h, in parallel on all cores (rayon).
#[divan::bench(sample_count = 10)]
fn sweep_400_speeds() -> usize {
    let mut scenario = Scenario::default();
    scenario.sweep.from = 100.0;
    scenario.sweep.to = 400.0;
    scenario.sweep.steps = 400;
    scenario.sweep.overlay.clear();
    let plan = SweepPlan::from_scenario(&scenario).unwrap();
    plan.run(&|_| {}, None).unwrap().len()
}

/// Cost against the mode count. The step count grows like N² (the highest mode's frequency), so the run grows
/// like N³; divan's "steps/s" throughput shows the cost per integrator step, which should grow like N.
#[divan::bench(args = [5, 10, 20, 40, 80])]
fn per_mode_count(bencher: divan::Bencher, modes: usize) {
    let mut scenario = Scenario::default();
    scenario.beam.modes = modes;
    let steps = simulate(&scenario, &no_samples()).unwrap().summary.steps;
    bencher
        .counter(divan::counter::ItemsCount::new(steps))
        .bench(|| {
            simulate(divan::black_box(&scenario), &no_samples())
                .unwrap()
                .summary
                .steps
        });
}

/// Clamped supports evaluate hyperbolic mode shapes: the fixed-pinned beam of the paper's Fig. 4.
#[divan::bench]
fn fixed_pinned() -> usize {
    let mut scenario = Scenario::default();
    scenario.beam.supports = Supports::FixedPinned;
    simulate(divan::black_box(&scenario), &no_samples())
        .unwrap()
        .summary
        .steps
}
