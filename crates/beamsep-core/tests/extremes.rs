//! Extreme but valid scenarios: each one finishes, or stops at a documented bound (`solver.max_steps`,
//! `solver.max_events`) with a warning that says so; none hangs, and every number it reports is finite.
//!
//! The cost of a run grows with modes × exit time × highest mode frequency. Times below are for `cargo test` with the
//! core compiled at `opt-level = 3` in the dev profile (the workspace's Cargo.toml); without it a run is some 30 times
//! slower. Each heavy case also runs with a low `solver.max_steps`, where the bound acts, which is itself under test.
//! The one case that takes seconds even optimised is `#[ignore]`d: `cargo test --release --test extremes -- --ignored`.

use beamsep_core::output;
use beamsep_core::scenario::{ContactLaw, Scenario};
use beamsep_core::simulation::{EventKind, Model, Run, RunOptions, simulate};

/// How a run ended.
#[derive(Debug, PartialEq, Eq)]
enum End {
    /// At the exit.
    Exit,
    /// At the step bound, with a warning naming solver.max_steps.
    StepBound,
    /// At the event bound, with a warning naming solver.max_events.
    EventBound,
}

/// The paper's scenario with some keys set, as `--set` would.
fn scenario(settings: &[(&str, &str)]) -> Scenario {
    let mut s = Scenario::default();
    for (key, value) in settings {
        s.set(key, value)
            .unwrap_or_else(|e| panic!("{key}={value} is valid: {e}"));
    }
    s
}

/// Runs the scenario and checks that it ended at the exit or at a bound that says so, within its bounds, with finite
/// numbers throughout (the JSON writer refuses anything else).
fn run_to_an_end(s: &Scenario) -> (Run, End) {
    let samples = 201;
    let run = simulate(
        s,
        &RunOptions {
            samples,
            cancel: None,
            ..RunOptions::default()
        },
    )
    .expect("a valid scenario runs");
    assert!(run.summary.steps <= s.solver.max_steps, "{:?}", run.summary);
    assert!(
        run.events.len() <= s.solver.max_events,
        "{} events",
        run.events.len()
    );
    let provenance = output::Provenance {
        version: "test",
        scenario: s,
    };
    output::write_run_json(&run, &provenance, std::io::sink())
        .expect("every number of the run is finite");
    let exit_time = Model::new(s).unwrap().exit_time();
    let bound = |name: &str| {
        run.warnings
            .iter()
            .any(|w| w.contains(name) && w.contains("the run stopped there"))
    };
    let end = if run.complete {
        assert!(
            !bound("solver.max_"),
            "a complete run has no bound warning: {:?}",
            run.warnings
        );
        assert!((run.t_end - exit_time).abs() <= 1e-9 * exit_time);
        End::Exit
    } else if bound("solver.max_steps") {
        assert_eq!(run.summary.steps, s.solver.max_steps);
        End::StepBound
    } else {
        assert!(
            bound("solver.max_events"),
            "an incomplete run says which bound acted: {:?}",
            run.warnings
        );
        assert_eq!(run.events.len(), s.solver.max_events);
        End::EventBound
    };
    if !run.complete {
        assert!(
            run.t_end < exit_time,
            "stopped at {} before the exit at {}",
            run.t_end,
            exit_time
        );
    }
    (run, end)
}

#[test]
fn one_mode_reaches_the_exit() {
    let (run, end) = run_to_an_end(&scenario(&[("beam.modes", "1")]));
    assert_eq!(end, End::Exit);
    assert!(
        run.summary.min_w_load < 0.0,
        "the beam deflects under the load"
    );
}

/// 200 modes at the paper's speed: about 50 000 steps (≈ 2 s). Here the step bound stops it early; the full run is
/// below.
#[test]
fn two_hundred_modes_stop_at_the_step_bound() {
    let (run, end) = run_to_an_end(&scenario(&[
        ("beam.modes", "200"),
        ("solver.max_steps", "300"),
    ]));
    assert_eq!(end, End::StepBound);
    assert!(
        run.warnings[0].contains("solver.max_steps = 300"),
        "{:?}",
        run.warnings
    );
}

/// 200 modes over a short traverse (the top speed): the whole run, with its separations, in well under a second.
#[test]
fn two_hundred_modes_at_the_top_speed_reach_the_exit() {
    let (run, end) = run_to_an_end(&scenario(&[
        ("beam.modes", "200"),
        ("oscillator.speed_kmh", "1e5"),
    ]));
    assert_eq!(end, End::Exit);
    assert!(
        !run.separations.is_empty(),
        "at 100 000 km/h the oscillator leaves the beam"
    );
}

#[test]
fn two_hundred_modes_at_the_paper_speed_end() {
    // With 200 modes the contact-force peaks near the exit make the oscillator chatter: the event bound may act.
    let (_, end) = run_to_an_end(&scenario(&[("beam.modes", "200")]));
    assert_ne!(end, End::StepBound);
}

/// The most modes a scenario may have: a few steps only, to show it starts and stops cleanly.
#[test]
fn four_hundred_modes_stop_at_the_step_bound() {
    let (_, end) = run_to_an_end(&scenario(&[
        ("beam.modes", "400"),
        ("solver.max_steps", "10"),
    ]));
    assert_eq!(end, End::StepBound);
}

/// 1 km/h: a 16 s traverse, quasi-static. Three modes reach the exit quickly; ten (≈ 41 000 steps, ≈ 0.2 s) run in
/// full below and are stopped by the step bound here.
#[test]
fn one_km_h_reaches_the_exit_with_few_modes_and_stops_at_the_step_bound_with_more() {
    let (run, end) = run_to_an_end(&scenario(&[
        ("oscillator.speed_kmh", "1"),
        ("beam.modes", "3"),
    ]));
    assert_eq!(end, End::Exit);
    assert!(
        run.separations.is_empty(),
        "a crawling oscillator stays on the beam"
    );
    let (_, end) = run_to_an_end(&scenario(&[
        ("oscillator.speed_kmh", "1"),
        ("solver.max_steps", "3000"),
    ]));
    assert_eq!(end, End::StepBound);
}

#[test]
fn one_km_h_with_ten_modes_reaches_the_exit() {
    let (run, end) = run_to_an_end(&scenario(&[("oscillator.speed_kmh", "1")]));
    assert_eq!(end, End::Exit);
    // Quasi-static: the deflection under the load at midspan is PL³/48EI = 0.0207 m (docs/model.md "Validation").
    assert!(
        (run.summary.max_abs_w_midspan - 0.0207).abs() < 2e-4,
        "{:?}",
        run.summary
    );
}

/// The slowest speed allowed (1 m/h): a traverse of hours, stopped by the step bound.
#[test]
fn the_slowest_speed_stops_at_the_step_bound() {
    let (_, end) = run_to_an_end(&scenario(&[
        ("oscillator.speed_kmh", "1e-3"),
        ("solver.max_steps", "2000"),
    ]));
    assert_eq!(end, End::StepBound);
}

#[test]
fn two_thousand_km_h_reaches_the_exit() {
    let (run, end) = run_to_an_end(&scenario(&[("oscillator.speed_kmh", "2000")]));
    assert_eq!(end, End::Exit);
    assert!(!run.separations.is_empty());
}

#[test]
fn the_top_speed_reaches_the_exit() {
    let (_, end) = run_to_an_end(&scenario(&[("oscillator.speed_kmh", "1e5")]));
    assert_eq!(end, End::Exit);
}

/// A 1 g unsprung mass under every contact law.
#[test]
fn a_one_gram_unsprung_mass_reaches_the_exit_under_every_law() {
    for law in ContactLaw::ALL {
        let s = scenario(&[
            ("oscillator.unsprung_mass", "0.001"),
            ("contact.law", law.name()),
            ("contact.restitution", "1"),
        ]);
        let (_, end) = run_to_an_end(&s);
        assert_eq!(end, End::Exit, "{law}");
    }
}

/// The stiffest spring allowed, 10¹² N/m: hundreds of separation and landing events. At the default tolerances their
/// number depends on the method (546 with `auto`, 196 with `dop853`, 142 with `dopri5`; the contact phase's error
/// decides where the chatter starts: x/L 0.316 against 0.703 at rtol 1e-10, where `auto` and `dop853` agree on 44
/// and 42 events), so the event bound is raised to let every method reach the exit.
#[test]
fn the_stiffest_spring_reaches_the_exit() {
    let (run, end) = run_to_an_end(&scenario(&[
        ("oscillator.stiffness", "1e12"),
        ("solver.max_events", "1000"),
    ]));
    assert_eq!(end, End::Exit);
    assert!(
        run.events.len() > 20,
        "a stiff spring makes the oscillator chatter: {} events",
        run.events.len()
    );
}

/// The event bound stops a chattering run. When it acts at a landing after which the contact force is already below
/// zero (the oscillator would leave again at once), the run must stop there: holding the contact would pull the beam
/// up with a negative force, which no unilateral law allows. The stiff-spring run has such landings (a reattachment
/// and a separation at the same instant); the bound is set to end on the first of them.
#[test]
fn the_event_bound_stops_a_chattering_run_without_a_pulling_contact() {
    let mut s = scenario(&[("oscillator.stiffness", "1e12")]);
    let (full, _) = run_to_an_end(&s);
    let landing = full
        .events
        .windows(2)
        .position(|w| {
            w[0].kind == EventKind::Reattachment
                && w[1].kind == EventKind::Separation
                && w[0].t == w[1].t
        })
        .expect("the stiff spring leaves again at once after some landing");
    s.solver.max_events = landing + 1;
    let (run, end) = run_to_an_end(&s);
    assert_eq!(end, End::EventBound);
    let last = run.events.last().unwrap();
    assert_eq!(last.kind, EventKind::Reattachment, "{:?}", run.events);
    // The least force of the full run is that at its separation events (zero to within the event tolerance); the run
    // cut short is a prefix of it and may not go lower.
    assert!(
        run.summary.min_contact_force >= full.summary.min_contact_force,
        "with solver.max_events = {} the plastic law held contact with a pulling force of {} N (the full run's least \
         is {} N) after the bound acted at t = {} s; the run went on to t = {} s",
        s.solver.max_events,
        run.summary.min_contact_force,
        full.summary.min_contact_force,
        last.t,
        run.t_end
    );
}

/// A 1 g unsprung mass on the stiffest spring: the flight frequency √(k/m_u) is 3·10⁷ rad/s, about 535 000 steps
/// (≈ 2 s) when the flight is integrated (`dop853`; `auto` solves it in closed form, in no steps). Here the step
/// bound stops it; in full below.
#[test]
fn a_one_gram_mass_on_the_stiffest_spring_stops_at_the_step_bound() {
    let s = scenario(&[
        ("oscillator.unsprung_mass", "0.001"),
        ("oscillator.stiffness", "1e12"),
        ("solver.max_steps", "5000"),
        ("solver.method", "dop853"),
    ]);
    let (_, end) = run_to_an_end(&s);
    assert_eq!(end, End::StepBound);
}

#[test]
fn a_one_gram_mass_on_the_stiffest_spring_reaches_the_exit() {
    let s = scenario(&[
        ("oscillator.unsprung_mass", "0.001"),
        ("oscillator.stiffness", "1e12"),
    ]);
    let (_, end) = run_to_an_end(&s);
    assert_eq!(end, End::Exit);
}

/// A perfectly elastic bounce with the smallest stick speed: the bounces still end (they die out or hit the bound).
#[test]
fn elastic_bounces_end() {
    let s = scenario(&[
        ("contact.law", "restitution"),
        ("contact.restitution", "1"),
        ("contact.stick_speed", "1e-9"),
    ]);
    let (run, end) = run_to_an_end(&s);
    assert_ne!(end, End::StepBound);
    assert!(run.events.iter().any(|e| e.kind == EventKind::Bounce));
}

/// 10 000 t rolling over the paper's 90 kg beam: absurd, but valid; the numbers stay finite.
#[test]
fn the_heaviest_moving_mass_reaches_the_exit() {
    let s = scenario(&[
        ("oscillator.model", "moving-mass"),
        ("oscillator.sprung_mass", "1e7"),
    ]);
    let (_, end) = run_to_an_end(&s);
    assert_eq!(end, End::Exit);
}

/// The stiffest beam allowed, EI = 10¹⁵ N m²: its modes are at ~10⁵…10⁷ rad/s, so DOP853's step, bound by the highest
/// mode, is stopped by the step bound; `auto` takes SDIRK4 there, whose step follows the load, and reaches the exit.
/// The beam then barely moves (static deflection 10⁻¹³ m), so the contact force stays at the weight (m_s + m_u) g =
/// 686.7 N (measured: least 686.61 N).
#[test]
fn the_stiffest_beam_stops_dop853_at_the_step_bound_and_sdirk4_at_the_exit() {
    let s = scenario(&[
        ("beam.flexural_rigidity", "1e15"),
        ("solver.max_steps", "2000"),
        ("solver.method", "dop853"),
    ]);
    let (_, end) = run_to_an_end(&s);
    assert_eq!(end, End::StepBound);
    let s = scenario(&[
        ("beam.flexural_rigidity", "1e15"),
        ("solver.max_steps", "2000"),
    ]);
    let (run, end) = run_to_an_end(&s);
    assert_eq!(end, End::Exit);
    let weight = 686.7;
    for force in [run.summary.max_contact_force, run.summary.min_contact_force] {
        assert!((force - weight).abs() < 0.2, "{:?}", run.summary);
    }
}

/// The stiffest beam with the most modes: under DOP853 2 000 000 steps of 400 modes before the step bound acts (about
/// 5 minutes in release); `auto` (SDIRK4) reaches the exit in about 25 000 steps (9 s in release), the contact force at
/// the weight (measured: least 686.58 N).
#[test]
#[ignore = "about 10 s in release: cargo test --release --test extremes -- --ignored"]
fn the_stiffest_beam_with_the_most_modes_reaches_the_exit() {
    let s = scenario(&[("beam.flexural_rigidity", "1e15"), ("beam.modes", "400")]);
    let (run, end) = run_to_an_end(&s);
    assert_eq!(end, End::Exit);
    for force in [run.summary.max_contact_force, run.summary.min_contact_force] {
        assert!((force - 686.7).abs() < 0.2, "{:?}", run.summary);
    }
}

/// 10 000 t on a 1 m, 1 kg beam as floppy as allowed, bouncing (e = 0.97): the beam's deflection reaches metres, so
/// u − w carries rounding errors far above the gap tolerance (solver.atol). A landing is then found right after a
/// bounce with the mass moving away from the beam, and the impact law gives a negative impulse (the beam pulled up,
/// −1.3·10⁶ N s). A landing must close the gap: its impulse is never negative.
#[test]
fn a_landing_never_pulls_the_beam_up() {
    let s = scenario(&[
        ("beam.supports", "fixed-pinned"),
        ("beam.length", "1"),
        ("beam.flexural_rigidity", "1e-6"),
        ("beam.mass_per_length", "1"),
        ("beam.modes", "1"),
        ("oscillator.model", "moving-mass"),
        ("oscillator.sprung_mass", "1e7"),
        ("oscillator.unsprung_mass", "0"),
        ("oscillator.speed_kmh", "1"),
        ("contact.law", "restitution"),
        ("contact.restitution", "0.9712169398985255"),
        ("contact.stick_speed", "1"),
        ("solver.rtol", "1e-13"),
        ("solver.atol", "4.1947029206686395e-13"),
        ("solver.event_tolerance", "1.3418417695411504e-13"),
        ("solver.max_events", "104"),
        ("solver.max_steps", "336"),
    ]);
    let (run, _) = run_to_an_end(&s);
    let pulling: Vec<_> = run
        .events
        .iter()
        .filter(|e| e.impulse.is_some_and(|p| p < 0.0))
        .collect();
    assert!(
        pulling.is_empty(),
        "landings with a negative impulse: {pulling:?}"
    );
}

/// Nearly critical modal damping on 50 modes.
#[test]
fn the_largest_damping_ratio_reaches_the_exit() {
    let s = scenario(&[("beam.damping_ratio", "0.99"), ("beam.modes", "50")]);
    let (_, end) = run_to_an_end(&s);
    assert_eq!(end, End::Exit);
}
