//! The design-code quantities of a run (docs/model.md "Design-code quantities") against independent answers: the
//! filtered deck acceleration against the second time derivative of the midspan deflection, the dynamic amplification
//! factor against the static closed form at a crawling speed, and a train's static deflection against superposition.

use beamsep_core::beam::Supports;
use beamsep_core::scenario::{LoadModel, Scenario};
use beamsep_core::simulation::{Run, RunOptions, simulate};

fn run(scenario: &Scenario, samples: usize) -> Run {
    let options = RunOptions {
        samples,
        ..RunOptions::default()
    };
    simulate(scenario, &options).expect("the scenario runs")
}

fn moving_force(speed_kmh: f64) -> Scenario {
    let mut s = Scenario::default();
    s.oscillator.model = LoadModel::MovingForce;
    s.oscillator.speed_kmh = speed_kmh;
    s.beam.damping_ratio = 0.02;
    s.solver.rtol = 1e-11;
    s.solver.atol = 1e-14;
    s
}

/// With a cut-off above every mode the filter keeps them all, so a_midspan is the whole ∂²w(L/2, t)/∂t²: checked
/// against the fourth-order central difference of the w_midspan series (an independent derivative of another
/// output). A moving force keeps the beam linear and smooth, so the difference converges; the check can fail, since
/// a cut-off that drops modes changes a_midspan by far more than the tolerance.
#[test]
fn the_unfiltered_deck_acceleration_is_the_second_derivative_of_the_midspan_deflection() {
    let mut s = moving_force(200.0);
    s.beam.modes = 6;
    s.beam.accel_cutoff = 1e6;
    let samples = 4001;
    let r = run(&s, samples);
    let (t, w, a) = (&r.series.t, &r.series.w_midspan, &r.series.a_midspan);
    let h = t[1] - t[0];
    let peak = a.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    let mut worst = 0.0_f64;
    for i in 2..samples - 2 {
        let d2 = (-w[i + 2] + 16.0 * w[i + 1] - 30.0 * w[i] + 16.0 * w[i - 1] - w[i - 2])
            / (12.0 * h * h);
        worst = worst.max((d2 - a[i]).abs());
    }
    assert!(peak > 1.0, "a visible acceleration: {peak} m/s²");
    assert!(worst < 1e-4 * peak, "off by {worst:e} of a peak {peak}");
    assert!((r.summary.max_abs_a_midspan / peak - 1.0).abs() < 1e-3);
    assert!(r.summary.accel_cutoff == 1e6);

    // The default cut-off (38.9 Hz for this beam: f₃ = 9 f₁) keeps the first three modes of the six; mode 5 moves
    // the midspan (modes 2, 4 and 6 do not), so the filtered acceleration differs visibly from the whole one.
    s.beam.accel_cutoff = 0.0;
    let filtered = run(&s, samples);
    assert!((filtered.summary.accel_cutoff - 38.94).abs() < 0.05);
    let change = filtered
        .series
        .a_midspan
        .iter()
        .zip(a)
        .fold(0.0_f64, |m, (f, u)| m.max((f - u).abs()));
    assert!(
        change > 1e-2 * peak,
        "filtering changes a_midspan: {change}"
    );
}

/// At a crawl the beam follows the load statically, so the largest midspan deflection is the largest static one as
/// the load crosses, and the dynamic amplification factor is 1, for every support: under one load at midspan on the
/// symmetric beams (PL³/48EI, PL³/192EI), at the tip of the cantilever (5PL³/48EI), somewhere between for the propped
/// cantilever. So too for a train: two loads 1 cm apart give twice one load's static deflection, and a train of eight
/// loads 1.5 m apart, longer than the 4.5 m beam, has three on the span at a time (taking the whole train's weight at
/// midspan instead, as beamsep did before, gave this train a DAF of 0.25).
#[test]
fn a_crawling_load_has_a_dynamic_amplification_of_one() {
    for supports in Supports::ALL {
        let mut s = moving_force(0.5);
        s.beam.supports = supports;
        s.beam.modes = 6;
        s.solver.rtol = 1e-9;
        s.solver.atol = 1e-12;
        let r = run(&s, 11);
        let ei = s.beam.flexural_rigidity;
        let l = s.beam.length;
        let p = (s.oscillator.sprung_mass + s.oscillator.unsprung_mass) * 9.81;
        let closed = match supports {
            Supports::PinnedPinned => Some(p * l.powi(3) / (48.0 * ei)),
            Supports::FixedFixed => Some(p * l.powi(3) / (192.0 * ei)),
            Supports::FixedFree => Some(5.0 * p * l.powi(3) / (48.0 * ei)),
            Supports::FixedPinned => None,
        };
        if let Some(closed) = closed {
            assert!(
                (r.summary.static_w_midspan / closed - 1.0).abs() < 1e-9,
                "{supports:?}: {} vs {closed}",
                r.summary.static_w_midspan
            );
        }
        // Six modes reproduce the static midspan deflection to about 1e-3 (the modal sum's tail, design.rs's tests);
        // the crawl (v = 0.14 m/s against 2 f₁ L = 39 m/s) adds a dynamic part of a few 1e-3 at most.
        assert!(
            (r.summary.dynamic_amplification - 1.0).abs() < 1e-2,
            "{supports:?}: DAF {}",
            r.summary.dynamic_amplification
        );
        assert!(r.summary.max_abs_w_beam >= r.summary.max_abs_w_midspan);
    }
    let mut two = moving_force(0.5);
    two.train.offsets = vec![0.0, 0.01];
    two.beam.modes = 6;
    let r = run(&two, 11);
    let mut one = moving_force(0.5);
    one.beam.modes = 6;
    let single = run(&one, 11);
    assert!(
        (r.summary.static_w_midspan / single.summary.static_w_midspan / 2.0 - 1.0).abs() < 1e-4
    );
    assert!((r.summary.dynamic_amplification - 1.0).abs() < 2e-2);

    let mut long = moving_force(0.5);
    long.train.offsets = (0..8).map(|k| 1.5 * f64::from(k)).collect();
    long.beam.modes = 6;
    let r = run(&long, 11);
    assert!(
        (r.summary.dynamic_amplification - 1.0).abs() < 2e-2,
        "DAF {}",
        r.summary.dynamic_amplification
    );
}

/// The rule's cut-off on the paper's beam is its own f₃ (38.9 Hz): a model of three modes sums every mode the filter
/// keeps, so it is not warned of; two modes stop at f₂ = 17.3 Hz and are, with the count that reaches the cut-off
/// (fₙ = n² f₁ on a pinned span, so 3).
#[test]
fn the_cutoff_warning_comes_only_when_the_highest_mode_is_below_the_cutoff() {
    let warned = |modes: usize| {
        let mut s = Scenario::default();
        s.beam.modes = modes;
        run(&s, 2)
            .warnings
            .into_iter()
            .find(|w| w.contains("deck-acceleration cut-off"))
    };
    assert_eq!(warned(3), None);
    assert_eq!(warned(4), None);
    let two = warned(2).expect("two modes are below the cut-off");
    assert!(
        two.starts_with(
            "beam.modes = 2 reaches only 17.3 Hz, below the deck-acceleration cut-off 38.9 Hz"
        ) && two.ends_with("; beam.modes = 3 reaches it"),
        "{two}"
    );
    // A cantilever's rule gives the 30 Hz floor, between f₃ = 27.1 Hz and f₄ = 53.1 Hz ((β₄/β₁)² f₁, β₄L = 10.9955).
    let mut s = Scenario::default();
    s.beam.supports = Supports::FixedFree;
    s.beam.modes = 3;
    let three = run(&s, 2).warnings.join("\n");
    assert!(three.contains("; beam.modes = 4 reaches it"), "{three}");
}

/// A wheel that never flew has spent 0 s in flight and taken no impulse: 0, not the −0 of an empty sum, which the
/// JSON would write as -0.0.
#[test]
fn a_wheel_that_never_flew_has_zero_flight_time_and_impulse() {
    let mut s = Scenario::default();
    s.oscillator.speed_kmh = 100.0;
    let r = run(&s, 2);
    assert_eq!(r.summary.separation_count, 0);
    for wheel in &r.summary.wheels {
        assert!(wheel.time_in_flight == 0.0 && wheel.time_in_flight.is_sign_positive());
        assert!(wheel.impulse_sum == 0.0 && wheel.impulse_sum.is_sign_positive());
    }
}
