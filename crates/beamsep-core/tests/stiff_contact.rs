//! SDIRK4 (`solver.method = "sdirk4"`, what `auto` takes for a rigid contact at many modes and low speed) against
//! DOP853, an independent integrator of the same equations: the same events and extremes on the rigid laws and a
//! train, and at 5 km/h with many modes the same contact force to the tolerance asked, in far fewer steps.

use beamsep_core::scenario::{ContactLaw, Scenario, SolverMethod};
use beamsep_core::simulation::{Run, RunOptions, Summary, simulate};

fn run(scenario: &Scenario) -> Run {
    let options = RunOptions {
        samples: 0,
        ..RunOptions::default()
    };
    simulate(scenario, &options).expect("the scenario runs")
}

fn with_method(mut s: Scenario, method: SolverMethod) -> Scenario {
    s.solver.method = method;
    s
}

/// Events (kind, wheel, time) and the summary's extremes agree: times to `dt` s, forces to `force` of the peak, the
/// least deflection under the wheel to `w` of itself.
fn assert_agree(label: &str, a: &Run, b: &Run, [dt, force, w]: [f64; 3]) {
    assert_eq!(
        a.events.len(),
        b.events.len(),
        "{label}: {:?}\n{:?}",
        a.events,
        b.events
    );
    for (x, y) in a.events.iter().zip(&b.events) {
        assert_eq!((x.kind, x.wheel), (y.kind, y.wheel), "{label}");
        assert!((x.t - y.t).abs() <= dt, "{label}: {x:?} against {y:?}");
    }
    let (sa, sb) = (&a.summary, &b.summary);
    let peak = sb.max_contact_force.abs();
    for (what, p, q) in [
        (
            "max_contact_force",
            sa.max_contact_force,
            sb.max_contact_force,
        ),
        (
            "min_contact_force",
            sa.min_contact_force,
            sb.min_contact_force,
        ),
    ] {
        assert!(
            (p - q).abs() <= force * peak,
            "{label}: {what} {p} against {q}"
        );
    }
    assert!(
        (sa.min_w_load - sb.min_w_load).abs() <= w * sb.min_w_load.abs(),
        "{label}: min_w_load {} against {}",
        sa.min_w_load,
        sb.min_w_load
    );
}

/// The default scenario (10 modes, 360 km/h) under each rigid law, and a two-axle vehicle (2.5 m), whose flights
/// SDIRK4 integrates, at the default tolerances. Measured: event times within 2.4e-8 s, force extremes within 6.6e-7
/// of the peak, least deflection within 4.9e-8 (DOPRI5 against DOP853: 3.6e-8 s, 5.9e-7, 2.8e-7). It guards GMRES's
/// breakdown test, which must be relative to the product's own size: relative to the right-hand side's it stops early
/// on a direction still worth 1e-5 of it, and the two-axle vehicle's events come out 7e-6 s off.
#[test]
fn sdirk4_finds_the_events_and_extremes_dop853_finds() {
    let mut cases = Vec::new();
    for law in [
        ContactLaw::Plastic,
        ContactLaw::Restitution,
        ContactLaw::Bilateral,
    ] {
        let mut s = Scenario::default();
        s.contact.law = law;
        cases.push((format!("{law}"), s));
    }
    let mut train = Scenario::default();
    train.train.offsets = vec![0.0, 2.5];
    cases.push(("two-axle".to_string(), train));
    for (label, s) in cases {
        let sdirk = run(&with_method(s.clone(), SolverMethod::Sdirk4));
        let dop853 = run(&with_method(s, SolverMethod::Dop853));
        assert!(sdirk.complete && dop853.complete, "{label}");
        assert_agree(&label, &sdirk, &dop853, [1e-7, 1e-5, 1e-6]);
    }
}

#[test]
fn sdirk4_refuses_a_hertz_contact_naming_both_keys() {
    let mut s = Scenario::default();
    s.contact.law = ContactLaw::Hertz;
    s.solver.method = SolverMethod::Sdirk4;
    let message = s.validate().unwrap_err().to_string();
    assert!(
        message.contains("solver.method = sdirk4") && message.contains("contact.law = hertz"),
        "{message}"
    );
}

/// The peak and the least contact force of `ours` within `limit` N of the reference's.
fn assert_forces_within(label: &str, ours: &Summary, reference: &Summary, limit: f64) {
    for (what, p, q) in [
        ("peak", ours.max_contact_force, reference.max_contact_force),
        ("least", ours.min_contact_force, reference.min_contact_force),
    ] {
        assert!(
            (p - q).abs() <= limit,
            "{label}: {what} {p} N against {q} N"
        );
    }
}

fn low_speed(modes: usize) -> Scenario {
    let mut s = Scenario::default();
    s.beam.modes = modes;
    s.oscillator.speed_kmh = 5.0;
    s
}

/// At 5 km/h the wheel never leaves the beam and the contact force stays near the weight; the highest modes follow
/// the load quasi-statically, and the lower ones ring after the entry. At 40 modes SDIRK4 at rtol 1e-8 gives DOP853's
/// peak and least force at rtol 1e-11 to 0.02 N, and at the default tolerances to 0.3 N (measured 0.13 and 0.14 N
/// against DOPRI5 at rtol 1e-10; docs/validation.md).
#[test]
#[ignore = "release: about 10 s (cargo test --release --test stiff_contact -- --ignored)"]
fn sdirk4_converges_to_dop853s_contact_force_at_low_speed() {
    let mut reference = with_method(low_speed(40), SolverMethod::Dop853);
    reference.solver.rtol = 1e-11;
    reference.solver.atol = 1e-13;
    let reference = run(&reference).summary;
    for (rtol, atol, limit) in [(1e-6, 1e-8, 0.3), (1e-8, 1e-10, 0.02)] {
        let mut s = with_method(low_speed(40), SolverMethod::Sdirk4);
        s.solver.rtol = rtol;
        s.solver.atol = atol;
        let ours = run(&s);
        assert!(ours.events.is_empty(), "{:?}", ours.events);
        let label = format!("rtol {rtol:e}");
        assert_forces_within(&label, &ours.summary, &reference, limit);
    }
}

/// Issue 9's 200 modes at 5 km/h: `auto` takes SDIRK4 and finishes without a bound in under 20 000 steps (DOP853 at its
/// stability cap: 880 910), with the contact force of DOP853 at 80 modes, where it has converged in the mode count
/// (695.31 N and 674.55 N; 200 modes by DOP853: 695.36 and 674.53 N), to 0.5 N (measured 695.26 and 674.82 N in
/// 15 816 steps).
#[test]
#[ignore = "release: about 10 s (cargo test --release --test stiff_contact -- --ignored)"]
fn two_hundred_modes_at_5_kmh_take_sdirk4_and_agree_with_dop853_at_80() {
    let ours = run(&low_speed(200));
    assert!(ours.complete, "{:?}", ours.warnings);
    assert!(ours.summary.steps < 20_000, "{} steps", ours.summary.steps);
    let reference = run(&with_method(low_speed(80), SolverMethod::Dop853)).summary;
    assert_forces_within("200 modes", &ours.summary, &reference, 0.5);
}

/// A case the property test comparing SDIRK4 with DOPRI5 found (1 mode, bilateral, a 10 kg sprung mass on a damper of
/// 1 896 N s/m, 393 km/h): the peak contact force, at the exit, converges to DOPRI5's at rtol 1e-11 as the tolerance
/// tightens, within 1000 × rtol of itself (measured 4.7e-9, 5.4e-10, 5.2e-11 at rtol 1e-6, 1e-8, 1e-9). A GMRES that
/// stops early (its breakdown test relative to the right-hand side's size) fails it: its error grows as the tolerance
/// tightens, 4.6e-5 at rtol 1e-9, 2.8e-4 at 1e-11.
#[test]
fn sdirk4_converges_on_a_fast_damped_suspension() {
    let mut s = Scenario::default();
    s.beam.length = 2.0;
    s.beam.flexural_rigidity = 1e4;
    s.beam.mass_per_length = 10.0;
    s.beam.modes = 1;
    s.oscillator.sprung_mass = 10.0;
    s.oscillator.unsprung_mass = 1.0;
    s.oscillator.stiffness = 1000.0;
    s.oscillator.damping = 1896.0348522270342;
    s.oscillator.speed_kmh = 393.4527721342958;
    s.contact.law = ContactLaw::Bilateral;
    let mut reference = with_method(s.clone(), SolverMethod::Dopri5);
    (reference.solver.rtol, reference.solver.atol) = (1e-11, 1e-14);
    let peak = run(&reference).summary.max_contact_force;
    for rtol in [1e-6, 1e-8, 1e-9] {
        let mut ours = with_method(s.clone(), SolverMethod::Sdirk4);
        (ours.solver.rtol, ours.solver.atol) = (rtol, rtol * 1e-3);
        let got = run(&ours).summary.max_contact_force;
        let error = (got - peak).abs() / peak;
        assert!(
            error <= 1e3 * rtol,
            "rtol {rtol:e}: {got} N against {peak} N, {error:e}"
        );
    }
}
