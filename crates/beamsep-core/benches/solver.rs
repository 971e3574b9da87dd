//! Solver speed: the default scenario, a 400-speed sweep from 100 to 400 km/h on two cores, and the cost as the mode
//! count grows. Each bench runs with `solver.method = auto` (DOP853 in contact, the rigid laws' flights in closed form)
//! and `dopri5` side by side, so that their ratio is measured in one run on one machine; the default scenario's also
//! with `dop853` (DOP853 throughout), which isolates what the closed-form flight saves.
//! The Hertz benches compare the exact modal stepper with DOP853 at 10, 40 and 160 modes, and for a two-axle vehicle at
//! 10, 40 and 80; the one-mass sprung vehicle (m_u = 0) and the moving force at 10, 20 and 30 modes; SDIRK4 against
//! DOP853 at 5 km/h with 40 and 80 modes, and `auto` at 200. `tolerance_auto` and `tolerance_dopri5` time the default
//! scenario at rtol 1e-5 to 1e-10 (the tolerance study). What these measure is in docs/performance.md.
//!
//! `cargo bench -p beamsep-core --bench solver`

use beamsep_core::beam::Supports;
use beamsep_core::scenario::{Scenario, SolverMethod};
use beamsep_core::simulation::{RunOptions, simulate};
use beamsep_core::sweep::SweepPlan;

fn main() {
    divan::main();
}

/// The default and the cross-check.
const METHODS: [SolverMethod; 2] = [SolverMethod::Auto, SolverMethod::Dopri5];
/// The default, DOP853 with integrated flights, and the cross-check.
const ALL_METHODS: [SolverMethod; 3] = [
    SolverMethod::Auto,
    SolverMethod::Dop853,
    SolverMethod::Dopri5,
];

/// The default scenario with the given method.
fn with_method(method: SolverMethod) -> Scenario {
    let mut scenario = Scenario::default();
    scenario.solver.method = method;
    scenario
}

fn no_samples() -> RunOptions<'static> {
    RunOptions {
        samples: 0,
        cancel: None,
        ..RunOptions::default()
    }
}

/// The paper's case: 10 modes, 360 km/h, plastic law, events only.
#[divan::bench(args = ALL_METHODS)]
fn default_scenario(method: SolverMethod) -> usize {
    let scenario = with_method(method);
    simulate(divan::black_box(&scenario), &no_samples())
        .unwrap()
        .summary
        .steps
}

/// The same with the 1001-sample series that `beamsep run` writes.
#[divan::bench(args = ALL_METHODS)]
fn default_scenario_with_series(method: SolverMethod) -> usize {
    let scenario = with_method(method);
    simulate(divan::black_box(&scenario), &RunOptions::default())
        .unwrap()
        .series
        .len()
}

/// The tolerance study (docs/performance.md, "Tolerances"): the default scenario, events only, at rtol = 10⁻ᵏ and atol
/// = rtol/100 (the defaults' ratio), auto and dopri5 at the same values.
fn at_tolerance(method: SolverMethod, exponent: i32) -> usize {
    let mut scenario = with_method(method);
    scenario.solver.rtol = 10f64.powi(-exponent);
    scenario.solver.atol = 10f64.powi(-exponent - 2);
    simulate(divan::black_box(&scenario), &no_samples())
        .unwrap()
        .summary
        .steps
}

#[divan::bench(args = [5, 6, 7, 8, 9, 10])]
fn tolerance_auto(exponent: i32) -> usize {
    at_tolerance(SolverMethod::Auto, exponent)
}

#[divan::bench(args = [5, 6, 7, 8, 9, 10])]
fn tolerance_dopri5(exponent: i32) -> usize {
    at_tolerance(SolverMethod::Dopri5, exponent)
}

/// 400 speeds from 100 to 400 km/h, in parallel on all cores (rayon).
#[divan::bench(args = METHODS, sample_count = 10)]
fn sweep_400_speeds(method: SolverMethod) -> usize {
    let mut scenario = with_method(method);
    scenario.sweep.from = 100.0;
    scenario.sweep.to = 400.0;
    scenario.sweep.steps = 400;
    scenario.sweep.overlay.clear();
    let plan = SweepPlan::from_scenario(&scenario).unwrap();
    plan.run(&|_| {}, None).unwrap().len()
}

/// Cost against the mode count at 360 km/h. The step count grows like N² (the highest mode's frequency), so the run
/// grows like N³; divan's "steps/s" throughput shows the cost per integrator step, which should grow like N.
fn per_mode_count(bencher: divan::Bencher, method: SolverMethod, modes: usize) {
    let mut scenario = with_method(method);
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

#[divan::bench(args = [10, 20, 40, 80, 160], sample_count = 10)]
fn per_mode_count_auto(bencher: divan::Bencher, modes: usize) {
    per_mode_count(bencher, SolverMethod::Auto, modes);
}

#[divan::bench(args = [10, 20, 40, 80, 160], sample_count = 10)]
fn per_mode_count_dopri5(bencher: divan::Bencher, modes: usize) {
    per_mode_count(bencher, SolverMethod::Dopri5, modes);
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

/// The Hertz law (issue 9's target): 360 km/h, the default oscillator, k_H = 1e10 N/m^1.5, with the exact modal
/// stepper (what `auto` picks) and DOP853 side by side. The modal stepper's steps stay about constant in N (its step
/// is set by the contact, not by ω_N), so its cost grows about like N; DOP853's steps grow like N² under its
/// h·ω_N ≤ 4 cap. Target: t(160)/t(10) ≤ 256 for the modal stepper.
fn hertz(bencher: divan::Bencher, method: SolverMethod, modes: usize) {
    let mut scenario = with_method(method);
    scenario.beam.modes = modes;
    scenario.contact.law = beamsep_core::scenario::ContactLaw::Hertz;
    scenario.contact.stiffness = 1e10;
    weakly_coupled(bencher, scenario);
}

#[divan::bench(args = [10, 40, 160], sample_count = 10)]
fn hertz_modal(bencher: divan::Bencher, modes: usize) {
    hertz(bencher, SolverMethod::Modal, modes);
}

#[divan::bench(args = [10, 40, 160], sample_count = 10)]
fn hertz_dop853(bencher: divan::Bencher, modes: usize) {
    hertz(bencher, SolverMethod::Dop853, modes);
}

/// 200 modes at 5 km/h (rigid plastic), issue 9's "well under 30 s": the wheel never leaves the beam here. `auto`
/// takes SDIRK4 (about 15 000 steps); DOP853 at its cap h·ω_N = 4 would take about 880 000 (see `low_speed_*`).
#[divan::bench(sample_count = 1, sample_size = 1)]
fn two_hundred_modes_at_5_kmh() -> usize {
    simulate(
        divan::black_box(&low_speed(200, SolverMethod::Auto)),
        &no_samples(),
    )
    .unwrap()
    .summary
    .steps
}

fn low_speed(modes: usize, method: SolverMethod) -> Scenario {
    let mut scenario = with_method(method);
    scenario.beam.modes = modes;
    scenario.oscillator.speed_kmh = 5.0;
    scenario
}

/// SDIRK4 against DOP853 at 5 km/h, rigid plastic, 40 and 80 modes: where `auto`'s switch between them sits
/// (DOP853 capped at h·ω_N = 4 takes about N²; SDIRK4 about 20 000 steps at five DOP853 steps' cost each).
#[divan::bench(args = [40, 80], sample_count = 1, sample_size = 1)]
fn low_speed_sdirk4(modes: usize) -> usize {
    simulate(
        divan::black_box(&low_speed(modes, SolverMethod::Sdirk4)),
        &no_samples(),
    )
    .unwrap()
    .summary
    .steps
}

#[divan::bench(args = [40, 80], sample_count = 1, sample_size = 1)]
fn low_speed_dop853(modes: usize) -> usize {
    simulate(
        divan::black_box(&low_speed(modes, SolverMethod::Dop853)),
        &no_samples(),
    )
    .unwrap()
    .summary
    .steps
}

/// A Hertz two-axle vehicle (wheels 2.5 m apart, otherwise as [`hertz`]): where `auto` switches from DOP853 to the
/// modal stepper for a train.
fn hertz_two_axle(bencher: divan::Bencher, method: SolverMethod, modes: usize) {
    let mut scenario = with_method(method);
    scenario.beam.modes = modes;
    scenario.contact.law = beamsep_core::scenario::ContactLaw::Hertz;
    scenario.contact.stiffness = 1e10;
    scenario.train.offsets = vec![0.0, 2.5];
    weakly_coupled(bencher, scenario);
}

#[divan::bench(args = [10, 40, 80], sample_count = 10)]
fn hertz_two_axle_modal(bencher: divan::Bencher, modes: usize) {
    hertz_two_axle(bencher, SolverMethod::Modal, modes);
}

#[divan::bench(args = [10, 40, 80], sample_count = 10)]
fn hertz_two_axle_dop853(bencher: divan::Bencher, modes: usize) {
    hertz_two_axle(bencher, SolverMethod::Dop853, modes);
}

/// A run of a weakly coupled load, its steps as divan's counter.
fn weakly_coupled(bencher: divan::Bencher, scenario: Scenario) {
    let steps = simulate(&scenario, &no_samples()).unwrap().summary.steps;
    bencher
        .counter(divan::counter::ItemsCount::new(steps))
        .bench(|| {
            simulate(divan::black_box(&scenario), &no_samples())
                .unwrap()
                .summary
                .max_contact_force
        });
}

/// The one-mass sprung vehicle (issue 9's target: 30 modes cost less than 10× 10 modes): the default oscillator
/// without its unsprung mass, in bilateral contact, 360 km/h; the modal stepper and DOP853 side by side.
fn one_mass_sprung(bencher: divan::Bencher, method: SolverMethod, modes: usize) {
    let mut scenario = with_method(method);
    scenario.beam.modes = modes;
    scenario.oscillator.unsprung_mass = 0.0;
    scenario.contact.law = beamsep_core::scenario::ContactLaw::Bilateral;
    weakly_coupled(bencher, scenario);
}

#[divan::bench(args = [10, 20, 30], sample_count = 10)]
fn one_mass_sprung_modal(bencher: divan::Bencher, modes: usize) {
    one_mass_sprung(bencher, SolverMethod::Modal, modes);
}

#[divan::bench(args = [10, 20, 30], sample_count = 10)]
fn one_mass_sprung_dop853(bencher: divan::Bencher, modes: usize) {
    one_mass_sprung(bencher, SolverMethod::Dop853, modes);
}

/// A moving constant force (the default oscillator's weight), 360 km/h: the modal stepper and DOP853 side by side.
fn moving_force(bencher: divan::Bencher, method: SolverMethod, modes: usize) {
    let mut scenario = with_method(method);
    scenario.beam.modes = modes;
    scenario.oscillator.model = beamsep_core::scenario::LoadModel::MovingForce;
    weakly_coupled(bencher, scenario);
}

#[divan::bench(args = [10, 20, 30], sample_count = 10)]
fn moving_force_modal(bencher: divan::Bencher, modes: usize) {
    moving_force(bencher, SolverMethod::Modal, modes);
}

#[divan::bench(args = [10, 20, 30], sample_count = 10)]
fn moving_force_dop853(bencher: divan::Bencher, modes: usize) {
    moving_force(bencher, SolverMethod::Dop853, modes);
}
