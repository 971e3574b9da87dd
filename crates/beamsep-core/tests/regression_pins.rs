//! Regression pins: numbers that **this program produced** for the paper's figure presets, written down so that an
//! unintended change to the physics or the solver shows up. They are not evidence that the program is right: the
//! paper's claims are asserted, as the paper states them, in `paper_claims.rs`, and the checks against closed forms
//! and conservation laws are in `validation.rs` and the unit tests.
//!
//! When a change is meant to move these numbers (a better integrator, a fixed bug, a different default), regenerate
//! them deliberately: run the failing test, read the new value in its message, check that the move is explained by the
//! change, and update the pin here together with docs/validation.md ("The paper's claims, measured") and the presets'
//! comments that quote it.
//!
//! Tolerances are those of the printed digits (x/L to 1e-4, other values to about 1e-3 relative), far above rounding
//! noise between platforms and far below any change of the physics. The presets' full maps are pinned in the one
//! ignored test: `cargo test --release -p beamsep-core --test regression_pins -- --ignored`.

#[macro_use]
mod figures;

use beamsep_core::simulation::{EventKind, Run};
use beamsep_core::sweep::{SweepLayer, SweepRun};
use figures::*;

/// Asserts that a measured value is still the pinned one, within `tolerance` (absolute).
#[track_caller]
fn pin(what: &str, measured: f64, pinned: f64, tolerance: f64) {
    assert!(
        (measured - pinned).abs() <= tolerance,
        "{what}: measured {measured}, pinned {pinned} (± {tolerance}); regenerate the pin if the change is meant"
    );
}

/// [`pin`] with a tolerance relative to the pinned value.
#[track_caller]
fn pin_relative(what: &str, measured: f64, pinned: f64, tolerance: f64) {
    pin(what, measured, pinned, tolerance * pinned.abs());
}

/// (kind, x/L, impulse) of every event of a run.
fn events(run: &Run) -> Vec<(EventKind, f64, Option<f64>)> {
    run.events
        .iter()
        .map(|e| (e.kind, e.xi, e.impulse))
        .collect()
}

/// Pins every event of a run: the kinds exactly, x/L to 1e-4, impulses to 1e-3 relative.
#[track_caller]
fn pin_events(what: &str, run: &Run, pinned: &[(EventKind, f64, Option<f64>)]) {
    let measured = events(run);
    let kinds =
        |list: &[(EventKind, f64, Option<f64>)]| list.iter().map(|e| e.0).collect::<Vec<_>>();
    assert_eq!(kinds(&measured), kinds(pinned), "{what}: {measured:?}");
    for (i, (got, want)) in measured.iter().zip(pinned).enumerate() {
        pin(&format!("{what}, event {i} x/L"), got.1, want.1, 1e-4);
        match (got.2, want.2) {
            (Some(got), Some(want)) => {
                pin_relative(&format!("{what}, event {i} impulse"), got, want, 1e-3)
            }
            (got, want) => assert_eq!(got, want, "{what}, event {i} impulse"),
        }
    }
}

fn onsets(layers: &[SweepLayer]) -> Vec<Option<f64>> {
    layers.iter().map(onset).collect()
}

fn flight_counts(layer: &SweepLayer) -> Vec<usize> {
    layer.runs.iter().map(|r| r.separations.len()).collect()
}

/// Figs. 3a, 3b at 20 modes: both laws leave at x/L = 0.6683 and land at 0.8695; the plastic landing's impulse is
/// 1.889 N s (3.42 at 10 modes, 1.13 at 40: docs/model.md, "Pitfalls") and brings a second flight; the beam's velocity
/// under the load, read off the samples, jumps by −0.4442 m/s at the plastic landing and by 0.0022 m/s without impact.
#[test]
fn fig03_events() {
    use EventKind::{Reattachment, Separation};
    let without = run(&figure!("fig03a"));
    let with_impact = run(&figure!("fig03b"));
    pin_events(
        "fig03a",
        &without,
        &[
            (Separation, 0.6683, None),
            (Reattachment, 0.8695, Some(0.0)),
            (Separation, 0.9929, None),
        ],
    );
    pin_events(
        "fig03b",
        &with_impact,
        &[
            (Separation, 0.6683, None),
            (Reattachment, 0.8695, Some(1.8888)),
            (Separation, 0.8918, None),
            (Reattachment, 0.9132, Some(0.88734)),
            (Separation, 0.9921, None),
        ],
    );
    pin_relative(
        "fig03b velocity jump",
        measured_velocity_jump(&with_impact),
        -0.4442,
        1e-3,
    );
    pin(
        "fig03a velocity jump",
        measured_velocity_jump(&without),
        0.0022,
        1e-4,
    );
}

/// Figs. 4–7, with (plastic) and without (velocity matching) impact at 20 modes: the contact-force peak near the exit
/// and its excess with impact, the deflection difference, the time in flight and the largest impulse.
#[test]
fn fig04_to_fig07_impact_measures() {
    // (preset, excess, peak with impact (N), at x/L, deflection difference, flight with impact (s), largest impulse (N s))
    // fig06's deflection difference and impulse are mostly integration error at the default tolerances (its landing
    // is a touch): 0.000516 and 1.4218e-3 N s with DOPRI5, 0.000502 and 1.3834e-3 with DOP853, 0.000220 and 6.21e-4
    // with either at rtol 1e-11..1e-12 (measured when DOP853 became the default: it is the closer of the two).
    let pinned = [
        ("fig04", 0.3297, 23659.0, 0.9805, 0.19723, 0.009223, 1.4292),
        ("fig05", 0.4870, 25245.0, 0.9850, 0.23010, 0.010374, 1.8888),
        (
            "fig06", 0.00022, 4237.8, 0.8625, 0.000502, 0.004382, 1.3834e-3,
        ),
        (
            "fig07", 0.05146, 10252.0, 0.9635, 0.06275, 0.005935, 0.49227,
        ),
    ];
    let scenarios = [
        figure!("fig04"),
        figure!("fig05"),
        figure!("fig06"),
        figure!("fig07"),
    ];
    for (scenario, (name, excess, peak, peak_at, difference, flight, impulse)) in
        scenarios.iter().zip(pinned)
    {
        assert_eq!(scenario.name, name);
        let (plastic, matching) = with_and_without_impact(scenario);
        let (measured_peak, measured_at) = peak_contact_force_after(&plastic, 0.0);
        pin(
            &format!("{name} excess"),
            contact_force_excess(&plastic, &matching),
            excess,
            2e-3 * excess.max(0.01),
        );
        pin_relative(
            &format!("{name} peak contact force"),
            measured_peak,
            peak,
            1e-3,
        );
        pin(&format!("{name} peak at x/L"), measured_at, peak_at, 1e-4);
        pin_relative(
            &format!("{name} deflection difference"),
            deflection_difference(&plastic, &matching),
            difference,
            1e-2,
        );
        pin_relative(
            &format!("{name} time in flight"),
            flight_time(&plastic),
            flight,
            1e-3,
        );
        pin_relative(
            &format!("{name} largest impulse"),
            largest_impulse(&plastic),
            impulse,
            1e-3,
        );
    }
}

/// Fig. 8 at 10 modes, 100–200 km/h in 5 km/h steps: brief flights near the exit at 125 and 130 km/h, below the
/// paper's "about 160 km/h", then a flight to the exit at every speed from 155 km/h.
#[test]
fn fig08_onsets() {
    let mut scenario = with(&figure!("fig08"), "beam.modes", "10");
    scenario.sweep.overlay.clear();
    let layers = sweep(&scenario, "oscillator.speed_kmh", &range(100.0, 200.0, 5.0));
    let layer = &layers[0];
    assert_eq!(
        (onset(layer), lasting_onset(layer)),
        (Some(125.0), Some(155.0))
    );
    let flying: Vec<f64> = layer
        .runs
        .iter()
        .filter(|r| !r.separations.is_empty())
        .map(|r| r.value)
        .collect();
    assert_eq!(flying[..2], [125.0, 130.0], "{flying:?}");
    assert_eq!(flying[2], 155.0, "{flying:?}");
}

/// Where the plastic run starts a flight over a stretch where the velocity-matching run stays on the beam, if it does.
fn extra_flight_start(matching: &SweepRun, plastic: &SweepRun) -> Option<f64> {
    (plastic.separations.iter())
        .find(|i| !flying_at(matching, 0.5 * (i.xi_start + i.xi_end)))
        .map(|i| i.xi_start)
}

/// Fig. 8 at 20 modes, high speed: the flight that follows the plastic landing, which velocity matching lacks, starts
/// at x/L = 0.8639, 0.8918, 0.9223 at 320, 360, 400 km/h and covers 2.2 %, 2.2 %, 1.3 % of the span.
#[test]
fn fig08_flights_after_the_impact() {
    let layers = sweep(
        &figure!("fig08"),
        "oscillator.speed_kmh",
        &[320.0, 360.0, 400.0],
    );
    assert_eq!(labels(&layers), ["velocity-matching", "plastic"]);
    let pinned = [(0.8639, 0.022), (0.8918, 0.022), (0.9223, 0.013)];
    for ((matching, plastic), (start, alone)) in
        layers[0].runs.iter().zip(&layers[1].runs).zip(pinned)
    {
        let v = plastic.value;
        pin(
            &format!("{v} km/h: extra flight start"),
            extra_flight_start(matching, plastic).expect("an extra flight"),
            start,
            1e-4,
        );
        pin(
            &format!("{v} km/h: span in flight alone"),
            flying_alone(plastic, matching),
            alone,
            1e-3,
        );
    }
}

/// Fig. 9 at 20 modes: first flights at 230, 240, 250 km/h; and at 50 km/h (10 modes) the stiff spring flies from
/// x/L = 0.9327 to the exit while the soft one stays on the beam (not in the paper; a rigid 70 kg mass does the same).
#[test]
fn fig09_first_flights() {
    let layers = sweep(
        &figure!("fig09"),
        "oscillator.speed_kmh",
        &[230.0, 240.0, 250.0],
    );
    let soft = [0.6425, 0.6534, 0.6641];
    let stiff = [0.5524, 0.5596, 0.5744];
    for (i, (s, k)) in layers[0].runs.iter().zip(&layers[1].runs).enumerate() {
        pin(
            &format!("{} km/h soft", s.value),
            first_flight(s),
            soft[i],
            1e-4,
        );
        pin(
            &format!("{} km/h stiff", k.value),
            first_flight(k),
            stiff[i],
            1e-4,
        );
    }
    let slow = with(&figure!("fig09"), "beam.modes", "10");
    let slow = sweep(&slow, "oscillator.speed_kmh", &[50.0]);
    assert!(slow[0].runs[0].separations.is_empty());
    let flights = &slow[1].runs[0].separations;
    assert_eq!(flights.len(), 1, "{flights:?}");
    pin(
        "50 km/h stiff flight start",
        flights[0].xi_start,
        0.9327,
        1e-4,
    );
    assert!(reaches_exit(&flights[0]));
}

/// Fig. 10 at 10 modes, 40–130 km/h in 10 km/h steps: first separation at 130, 90, 70, 50 km/h for
/// m_u/m_s = 20/50, 30/40, 40/30, 50/20.
#[test]
fn fig10_onsets() {
    let scenario = with(&figure!("fig10"), "beam.modes", "10");
    let layers = sweep(&scenario, "oscillator.speed_kmh", &range(40.0, 130.0, 10.0));
    assert_eq!(
        onsets(&layers),
        [Some(130.0), Some(90.0), Some(70.0), Some(50.0)]
    );
}

/// Section 4.2's total mass at 10 modes, 20–160 km/h in 5 km/h steps: 70 kg first separates at 125 km/h (10 kN/m)
/// and 40 km/h (200 kN/m), 140 kg at 65 and 30 km/h.
#[test]
fn total_mass_onsets() {
    let mut measured = Vec::new();
    for stiffness in ["10000", "200000"] {
        for (sprung, unsprung) in [("50", "20"), ("100", "40")] {
            let mut scenario = with(&figure!("fig08"), "beam.modes", "10");
            scenario.sweep.overlay.clear();
            let scenario = with(&scenario, "oscillator.stiffness", stiffness);
            let scenario = with(&scenario, "oscillator.sprung_mass", sprung);
            let scenario = with(&scenario, "oscillator.unsprung_mass", unsprung);
            measured.push(onset(
                &sweep(&scenario, "oscillator.speed_kmh", &range(20.0, 160.0, 5.0))[0],
            ));
        }
    }
    assert_eq!(measured, [Some(125.0), Some(65.0), Some(40.0), Some(30.0)]);
}

/// Fig. 11 at 20 modes, 250 km/h, nine stiffnesses: the count of flights (velocity matching) and the overlap of the two
/// laws' maps (93.97 %).
#[test]
fn fig11_flights_and_overlap() {
    let stiffness = [10e3, 50e3, 100e3, 200e3, 300e3, 400e3, 550e3, 800e3, 1000e3];
    let layers = sweep(&figure!("fig11"), "oscillator.stiffness", &stiffness);
    assert_eq!(flight_counts(&layers[0]), [2, 3, 4, 3, 3, 3, 1, 2, 3]);
    assert_eq!(flight_counts(&layers[1]), [2, 3, 4, 4, 3, 3, 1, 2, 3]);
    pin("overlap", overlap(&layers[0], &layers[1]), 0.9397, 1e-4);
}

/// The presets' full maps (Figs. 8–11 at 20 modes), as docs/validation.md quotes them.
#[test]
#[ignore = "the presets' full sweeps: about 15 s in release, minutes in debug"]
fn the_figures_full_maps_pins() {
    let fig08 = own_sweep(&figure!("fig08"));
    for layer in &fig08 {
        assert_eq!(
            (onset(layer), lasting_onset(layer)),
            (Some(125.0), Some(155.0))
        );
    }
    // The flights after a plastic landing that velocity matching lacks: every run has one from 295 km/h on, starting
    // between x/L = 0.8426 and 0.9223.
    let extra: Vec<(f64, Option<f64>)> = (fig08[0].runs.iter().zip(&fig08[1].runs))
        .map(|(matching, plastic)| (plastic.value, extra_flight_start(matching, plastic)))
        .collect();
    let from = (0..extra.len())
        .find(|&i| extra[i..].iter().all(|(_, start)| start.is_some()))
        .map(|i| extra[i].0);
    assert_eq!(from, Some(295.0), "{extra:?}");
    let starts = extra.iter().filter_map(|(_, start)| *start);
    let (first, last) = starts.fold((1.0_f64, 0.0_f64), |(lo, hi), x| (lo.min(x), hi.max(x)));
    pin("fig08 earliest extra flight start", first, 0.8426, 1e-4);
    pin("fig08 latest extra flight start", last, 0.9223, 1e-4);

    let fig09 = own_sweep(&figure!("fig09"));
    // The soft spring never leaves before x/L = 0.59; the stiff one does at every speed from 225 to 260 km/h.
    assert!(fig09[0].runs.iter().all(|r| first_flight(r) > 0.59));
    let stiff_early: Vec<&SweepRun> = (fig09[1].runs.iter())
        .filter(|r| (225.0..=260.0).contains(&r.value))
        .collect();
    assert_eq!(stiff_early.len(), 8);
    assert!(stiff_early.iter().all(|r| first_flight(r) < 0.59));

    let fig10 = own_sweep(&figure!("fig10"));
    assert_eq!(
        onsets(&fig10),
        [Some(125.0), Some(90.0), Some(65.0), Some(50.0)]
    );

    let fig11 = own_sweep(&figure!("fig11"));
    pin("fig11 overlap", overlap(&fig11[0], &fig11[1]), 0.94, 5e-3);
}
