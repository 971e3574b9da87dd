//! The claims of the paper's Section 4 (Stăncioiu, Ouyang & Mottershead 2008), checked on the presets that replay its
//! figures (`presets/fig*.toml`). The numbers in the assertions were measured with this program; each tolerance says
//! why it is what it is. Where the program and the paper disagree the test pins the program's answer and says so.
//!
//! The presets use 20 modes. Sweeps here run on coarser grids than the presets' (5 km/h) to stay fast in debug builds,
//! some at 10 modes where the claim holds the same at 10, 20 and 40 modes. The presets' own full sweeps run with
//! `cargo test --release -p beamsep-core --test paper_claims -- --ignored`.

use beamsep_core::scenario::{ContactLaw, Scenario};
use beamsep_core::simulation::{EventKind, Interval, Run, RunOptions, simulate};
use beamsep_core::sweep::{SweepLayer, SweepPlan, SweepRun};

/// A figure preset, compiled in from `presets/`.
macro_rules! figure {
    ($name:literal) => {
        Scenario::from_toml(
            include_str!(concat!("../../../presets/", $name, ".toml")),
            $name,
        )
        .expect("the figure preset loads")
    };
}

fn all_figures() -> Vec<Scenario> {
    vec![
        figure!("fig03a"),
        figure!("fig03b"),
        figure!("fig04"),
        figure!("fig05"),
        figure!("fig06"),
        figure!("fig07"),
        figure!("fig08"),
        figure!("fig09"),
        figure!("fig10"),
        figure!("fig11"),
    ]
}

fn run(scenario: &Scenario) -> Run {
    let options = RunOptions {
        samples: 2001,
        cancel: None,
        ..RunOptions::default()
    };
    let run = simulate(scenario, &options).expect("the scenario runs");
    assert!(run.complete, "{}: {:?}", scenario.name, run.warnings);
    run
}

fn with(scenario: &Scenario, key: &str, value: &str) -> Scenario {
    let mut changed = scenario.clone();
    changed.set(key, value).expect("a valid setting");
    changed
}

/// The preset's run with impact (plastic) and without (velocity matching), sampled at the same instants.
fn with_and_without_impact(scenario: &Scenario) -> (Run, Run) {
    let law = |law: ContactLaw| with(scenario, "contact.law", law.name());
    (
        run(&law(ContactLaw::Plastic)),
        run(&law(ContactLaw::VelocityMatching)),
    )
}

/// The largest difference of the deflection under the load between two runs of one traverse, as a fraction of the
/// second run's largest deflection.
fn deflection_difference(a: &Run, b: &Run) -> f64 {
    let peak = b.series.w_load.iter().fold(0.0_f64, |m, w| m.max(w.abs()));
    let difference = (a.series.w_load.iter())
        .zip(&b.series.w_load)
        .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()));
    difference / peak
}

/// The largest contact force (N) at x/L ≥ `from`, and where it is (x/L).
fn peak_contact_force_after(run: &Run, from: f64) -> (f64, f64) {
    let s = &run.series;
    (s.xi.iter().zip(&s.contact_force))
        .filter(|(xi, _)| **xi >= from)
        .fold(
            (0.0, from),
            |peak, (xi, f)| if *f > peak.0 { (*f, *xi) } else { peak },
        )
}

/// How much higher (as a fraction) the contact force peaks past x/L = 0.85 with impact than without.
fn contact_force_excess(plastic: &Run, matching: &Run) -> f64 {
    peak_contact_force_after(plastic, 0.85).0 / peak_contact_force_after(matching, 0.85).0 - 1.0
}

/// Time in flight over the traverse (s).
fn flight_time(run: &Run) -> f64 {
    run.separations.iter().map(|i| i.t_end - i.t_start).sum()
}

fn largest_impulse(run: &Run) -> f64 {
    run.events
        .iter()
        .filter_map(|e| e.impulse)
        .fold(0.0, f64::max)
}

/// A sweep of `param` over `values` on the scenario, in the layers of the scenario's overlay (if any).
fn sweep(scenario: &Scenario, param: &str, values: &[f64]) -> Vec<SweepLayer> {
    let w = &scenario.sweep;
    let overlay =
        (!w.overlay.is_empty()).then_some((w.overlay.as_str(), w.overlay_values.as_slice()));
    let plan = SweepPlan::new(scenario, param, values, overlay).expect("a valid sweep");
    checked(plan.run(&|_| {}, None).expect("the sweep runs"))
}

/// The scenario's own sweep, as the preset sets it.
fn own_sweep(scenario: &Scenario) -> Vec<SweepLayer> {
    let plan = SweepPlan::from_scenario(scenario).expect("a valid sweep");
    checked(plan.run(&|_| {}, None).expect("the sweep runs"))
}

/// Every run of the sweep finished cleanly: no integrator error, no bound reached.
fn checked(layers: Vec<SweepLayer>) -> Vec<SweepLayer> {
    for run in layers.iter().flat_map(|l| &l.runs) {
        assert!(run.error.is_none() && run.warnings.is_empty(), "{run:?}");
    }
    layers
}

fn labels(layers: &[SweepLayer]) -> Vec<String> {
    layers
        .iter()
        .map(|l| l.overlay_value.clone().unwrap_or_default())
        .collect()
}

fn range(from: f64, to: f64, step: f64) -> Vec<f64> {
    let count = ((to - from) / step).round() as usize + 1;
    (0..count).map(|i| from + step * i as f64).collect()
}

/// The lowest swept value at which the oscillator leaves the beam, if any.
fn onset(layer: &SweepLayer) -> Option<f64> {
    (layer.runs.iter())
        .find(|r| !r.separations.is_empty())
        .map(|r| r.value)
}

fn reaches_exit(interval: &Interval) -> bool {
    interval.xi_end == 1.0
}

/// The lowest swept value from which on every run flies to the exit, if any.
fn lasting_onset(layer: &SweepLayer) -> Option<f64> {
    let runs = &layer.runs;
    let flies_out = |r: &SweepRun| r.separations.iter().any(reaches_exit);
    (0..runs.len())
        .find(|&i| runs[i..].iter().all(flies_out))
        .map(|i| runs[i].value)
}

/// x/L where the first flight of the run starts (1 for a run that never leaves the beam).
fn first_flight(run: &SweepRun) -> f64 {
    run.separations.first().map_or(1.0, |i| i.xi_start)
}

/// Of the map's cells (1000 across x/L per run) in flight in either layer, the fraction in flight in both.
fn overlap(a: &SweepLayer, b: &SweepLayer) -> f64 {
    let cells = 1000;
    let flying = |r: &SweepRun, cell: usize| {
        let xi = (cell as f64 + 0.5) / cells as f64;
        (r.separations.iter()).any(|i| (i.xi_start..i.xi_end).contains(&xi))
    };
    let (mut both, mut either) = (0, 0);
    for (ra, rb) in a.runs.iter().zip(&b.runs) {
        for cell in 0..cells {
            let (fa, fb) = (flying(ra, cell), flying(rb, cell));
            both += usize::from(fa && fb);
            either += usize::from(fa || fb);
        }
    }
    both as f64 / either as f64
}

/// A flight that starts after the first landing near the exit, x/L in [0.84, 0.95) (Fig. 8 at high speed).
fn late_flight(run: &SweepRun) -> bool {
    (run.separations.iter()).any(|i| (0.84..0.95).contains(&i.xi_start))
}

#[test]
fn every_figure_preset_names_itself_and_its_sweep_is_valid() {
    for scenario in all_figures() {
        let name = &scenario.name;
        assert!(scenario.description.starts_with("Fig. "), "{name}");
        assert_eq!(scenario.beam.modes, 20, "{name}: one mode count for all");
        let plan = SweepPlan::from_scenario(&scenario).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(plan.layer_count(), scenario.sweep.overlay_values.len());
    }
}

/// Fig. 10's overlay is the derived key m_u/m_s at constant total mass: its layers are the paper's 20/50, 30/40,
/// 40/30 and 50/20 kg (to 1e-8 kg: the preset writes 4/3 with ten decimals).
#[test]
fn fig10_overlays_the_mass_ratio_at_constant_total_mass() {
    let scenario = figure!("fig10");
    assert_eq!(scenario.sweep.overlay, "oscillator.mass_ratio");
    let expected = [(20.0, 50.0), (30.0, 40.0), (40.0, 30.0), (50.0, 20.0)];
    for (value, (unsprung, sprung)) in scenario.sweep.overlay_values.iter().zip(expected) {
        let o = with(&scenario, "oscillator.mass_ratio", &value.to_string()).oscillator;
        assert!((o.unsprung_mass - unsprung).abs() < 1e-8, "{value}: {o:?}");
        assert!((o.sprung_mass - sprung).abs() < 1e-8, "{value}: {o:?}");
    }
}

/// Figs. 3a and 3b: separation at x/L = 0.668, landing at x/L = 0.870 (measured; from 10 to 40 modes both move by
/// less than 0.001, so 0.005 is asked). "No change in the system dynamics occurs before the reattachment": the two
/// laws share the integrator's steps until the landing, so the deflections agree there to rounding; the plastic
/// landing then jolts the beam (impulse 1.89 N s at 20 modes; PHYSICS.md: it shrinks as modes are added, 3.4 N s at
/// 10 and 1.1 at 40, hence > 1 asked) and the deflections part (by 23 % of their peak; asked: 10 %).
#[test]
fn fig03_the_impact_changes_nothing_before_the_landing_and_jolts_the_beam_at_it() {
    let without = run(&figure!("fig03a"));
    let with_impact = run(&figure!("fig03b"));
    let landing = |r: &Run| {
        *r.events
            .iter()
            .find(|e| e.kind == EventKind::Reattachment)
            .unwrap()
    };
    for r in [&without, &with_impact] {
        assert!(
            (r.separations[0].xi_start - 0.668).abs() < 0.005,
            "{:?}",
            r.events
        );
        assert!((landing(r).xi - 0.870).abs() < 0.005, "{:?}", r.events);
    }
    let before = (without.series.t.iter())
        .take_while(|t| **t < landing(&with_impact).t)
        .count();
    for i in 0..before {
        let (a, b) = (without.series.w_load[i], with_impact.series.w_load[i]);
        assert!(
            (a - b).abs() < 1e-12,
            "the runs differ at sample {i}: {a} {b}"
        );
    }
    assert_eq!(landing(&without).impulse, Some(0.0));
    assert!(landing(&with_impact).impulse.unwrap() > 1.0);
    assert!(deflection_difference(&with_impact, &without) > 0.1);
}

/// Figs. 4 and 5: "when the impact is taken into account, the contact force near the end of the beam becomes higher",
/// and the deflections differ noticeably. Measured at 20 modes: the contact force past x/L = 0.85 peaks 33 %
/// (fixed-pinned) and 49 % (simply supported) higher with impact, at x/L = 0.98; the deflections differ by 19.7 % and
/// 23.0 % of their peak. From 5 to 40 modes the excess stays within 33–60 % although the peaks themselves (N) grow
/// with the mode count, so 20 % is asked; the deflection difference stays within 18–23 %, so 10 % is asked.
#[test]
fn fig04_fig05_the_impact_raises_the_contact_force_near_the_exit() {
    for scenario in [figure!("fig04"), figure!("fig05")] {
        let name = &scenario.name;
        let (plastic, matching) = with_and_without_impact(&scenario);
        let excess = contact_force_excess(&plastic, &matching);
        let (_, peak_at) = peak_contact_force_after(&plastic, 0.0);
        let difference = deflection_difference(&plastic, &matching);
        eprintln!("{name}: excess {excess:.3} peak at {peak_at:.3} difference {difference:.3}");
        assert!(excess > 0.2, "{name}: {excess}");
        assert!(peak_at > 0.95, "{name}: {peak_at}");
        assert!(difference > 0.1, "{name}: {difference}");
    }
}

/// Fig. 6: on the cantilever the impact matters less, and the separation is shorter. Measured at 20 modes: deflections
/// with and without impact differ by 0.05 % of their peak (the one landing, at x/L = 0.643, is nearly at the beam's
/// speed: impulse 1.4e-3 N s) against 23 % on the simply supported beam (fig05); time in flight 4.4 ms against
/// 10.4 ms. The paper shows a small difference; here there is almost none. Asked: 1 % (0.3 % at 5 modes, the most
/// measured), and a flight shorter by a factor 0.7.
#[test]
fn fig06_the_impact_matters_less_for_a_cantilever() {
    let (plastic, matching) = with_and_without_impact(&figure!("fig06"));
    let (simply_supported, _) = with_and_without_impact(&figure!("fig05"));
    let difference = deflection_difference(&plastic, &matching);
    eprintln!(
        "fig06: difference {difference:.5}, impulse {:.2e} N s, flight {:.4} s (fig05 {:.4} s)",
        largest_impulse(&plastic),
        flight_time(&plastic),
        flight_time(&simply_supported)
    );
    assert!(difference < 0.01, "{difference}");
    assert!(flight_time(&plastic) < 0.7 * flight_time(&simply_supported));
}

/// Fig. 7: the impact matters less at 260 km/h than at 360 km/h. Measured at 20 modes: the deflections differ by 6.3 %
/// of their peak (23.0 % at 360 km/h), the largest impulse is 0.49 N s (1.89), the contact force near the exit peaks
/// 5 % higher with impact (49 %). Asked: less than half of each at 360 km/h (the two speeds differ by a factor 3.7–16
/// in each from 5 to 40 modes).
#[test]
fn fig07_the_impact_matters_less_at_260_kmh() {
    let (slow_plastic, slow_matching) = with_and_without_impact(&figure!("fig07"));
    let (fast_plastic, fast_matching) = with_and_without_impact(&figure!("fig05"));
    let slow = deflection_difference(&slow_plastic, &slow_matching);
    let fast = deflection_difference(&fast_plastic, &fast_matching);
    let slow_excess = contact_force_excess(&slow_plastic, &slow_matching);
    let fast_excess = contact_force_excess(&fast_plastic, &fast_matching);
    let (slow_impulse, fast_impulse) = (
        largest_impulse(&slow_plastic),
        largest_impulse(&fast_plastic),
    );
    eprintln!(
        "fig07: difference {slow:.3} vs {fast:.3}, impulse {slow_impulse:.3} vs {fast_impulse:.3}, \
         excess {slow_excess:.3} vs {fast_excess:.3}"
    );
    assert!(slow < 0.5 * fast);
    assert!(slow_impulse < 0.5 * fast_impulse);
    assert!(slow_excess < 0.5 * fast_excess);
}

/// Fig. 8 and Section 4.1: "a speed of 160 km/h is found to be approximately the minimum speed at which separation
/// might occur", near the exit. Measured in 5 km/h steps (10, 20 and 40 modes alike): the oscillator flies from
/// x/L = 0.97 to the exit at every speed from 155 km/h up, in line with the paper. But it also flies briefly at
/// 125–135 km/h (x/L = 0.975–0.994) and 150 km/h, below the paper's minimum, which a sweep in 20 km/h steps would
/// miss. Until it first lands both laws make the same run, so one law suffices here.
#[test]
fn fig08_separation_first_appears_near_160_kmh_near_the_exit() {
    let mut scenario = with(&figure!("fig08"), "beam.modes", "10");
    scenario.sweep.overlay.clear();
    let layers = sweep(&scenario, "oscillator.speed_kmh", &range(100.0, 200.0, 5.0));
    let layer = &layers[0];
    assert_eq!(
        lasting_onset(layer),
        Some(155.0),
        "the paper: about 160 km/h"
    );
    assert_eq!(
        onset(layer),
        Some(125.0),
        "brief flights below the paper's minimum"
    );
    for r in &layer.runs {
        assert!(r.separations.iter().all(|i| i.xi_start > 0.96), "{r:?}");
    }
}

/// Fig. 8: "the effect of the impact influences the occurrence of the separation". At 20 modes (the presets') the
/// plastic landing brings extra flights at x/L = 0.84–0.93 at every speed from 295 km/h up that velocity matching
/// never has (at 40 modes more of them, from 280 km/h; at 10 modes none: PHYSICS.md, secondary separations after an
/// impact are not converged in the mode count).
#[test]
fn fig08_the_impact_brings_flights_that_velocity_matching_lacks() {
    let layers = sweep(
        &figure!("fig08"),
        "oscillator.speed_kmh",
        &[320.0, 360.0, 400.0],
    );
    assert_eq!(labels(&layers), ["velocity-matching", "plastic"]);
    assert!(!layers[0].runs.iter().any(late_flight));
    assert!(layers[1].runs.iter().all(late_flight));
}

/// Fig. 9: "for a stiffer moving structure, a new SR appears at high speeds". Measured at 20 modes (10 modes within
/// 0.003 x/L): at 230, 240 and 250 km/h the 200 kN/m spring leaves the beam at x/L = 0.552, 0.560 and 0.574, where the
/// 10 kN/m spring stays on it (its first flight starts at x/L = 0.643, 0.653, 0.664); asked: before and after
/// x/L = 0.6. Not in the paper: the hard spring also flies from near the exit at 40–65 km/h (from x/L = 0.93 at
/// 50 km/h), as a rigid 70 kg mass does, and the soft spring does not.
#[test]
fn fig09_the_stiff_spring_has_a_separation_region_the_soft_one_lacks() {
    let layers = sweep(
        &figure!("fig09"),
        "oscillator.speed_kmh",
        &[230.0, 240.0, 250.0],
    );
    assert_eq!(labels(&layers), ["10000", "200000"]);
    for (soft, hard) in layers[0].runs.iter().zip(&layers[1].runs) {
        assert!(first_flight(hard) < 0.6, "{hard:?}");
        assert!(first_flight(soft) > 0.6, "{soft:?}");
    }
    // At 10 modes to save time: the low-speed flights are the same at 10 and 20 modes to 0.001 x/L.
    let slow = with(&figure!("fig09"), "beam.modes", "10");
    let slow = sweep(&slow, "oscillator.speed_kmh", &[50.0]);
    assert!(slow[0].runs[0].separations.is_empty());
    let exit = |i: &Interval| i.xi_start > 0.9 && reaches_exit(i);
    assert!(slow[1].runs[0].separations.iter().any(exit));
}

/// Fig. 10: "the ratio m_s/m_u at the same total mass pushes the separation towards higher speed". Measured in 5 km/h
/// steps (10 and 20 modes alike): first separation at 125, 90, 65 and 50 km/h for m_u/m_s = 20/50, 30/40, 40/30,
/// 50/20. Here in 10 km/h steps at 10 modes: 130, 90, 70, 50.
#[test]
fn fig10_a_larger_sprung_to_unsprung_ratio_moves_separation_to_higher_speed() {
    let scenario = with(&figure!("fig10"), "beam.modes", "10");
    let layers = sweep(&scenario, "oscillator.speed_kmh", &range(40.0, 130.0, 10.0));
    let onsets: Vec<Option<f64>> = layers.iter().map(onset).collect();
    assert_eq!(onsets, [Some(130.0), Some(90.0), Some(70.0), Some(50.0)]);
}

/// Fig. 11: at 250 km/h, "the influence of the impact is seen to be small as the SRs with and without impact overlap",
/// and the stiffness acts in "a complicated pattern". Measured at 20 modes, on the preset's 100 stiffnesses and on the
/// 9 here alike: of the map's cells in flight for either law, 94 % are in flight for both (what differs comes after a
/// first landing: shifted ends and flights shorter than 0.02 L); asked: 90 %. The number of flights goes 2, 3, 1, 2
/// at 10, 200, 550, 800 kN/m. (Fig. 8's map overlaps as much below 300 km/h, 99 %, and less above, 92 %.)
#[test]
fn fig11_the_laws_overlap_on_the_stiffness_map() {
    let stiffness = [10e3, 50e3, 100e3, 200e3, 300e3, 400e3, 550e3, 800e3, 1000e3];
    let layers = sweep(&figure!("fig11"), "oscillator.stiffness", &stiffness);
    assert_eq!(labels(&layers), ["velocity-matching", "plastic"]);
    let common = overlap(&layers[0], &layers[1]);
    assert!(common > 0.9, "{common}");
    let flights: Vec<usize> = layers[0].runs.iter().map(|r| r.separations.len()).collect();
    assert_eq!(
        [flights[0], flights[3], flights[6], flights[7]],
        [2, 3, 1, 2],
        "{flights:?}"
    );
}

/// The presets' own maps (Figs. 8–11, 146 to 292 runs each at 20 modes), with the numbers the tests above check on
/// coarser grids, as measured on these full ones.
#[test]
#[ignore = "the presets' full sweeps: about 15 s in release, minutes in debug"]
fn the_figures_full_maps_show_the_measured_regions() {
    let fig08 = own_sweep(&figure!("fig08"));
    for layer in &fig08 {
        assert_eq!(
            (onset(layer), lasting_onset(layer)),
            (Some(125.0), Some(155.0))
        );
    }
    assert!(!fig08[0].runs.iter().any(late_flight));
    assert!((fig08[1].runs.iter().filter(|r| r.value >= 295.0)).all(late_flight));

    let fig09 = own_sweep(&figure!("fig09"));
    assert!(fig09[0].runs.iter().all(|r| first_flight(r) > 0.59));
    assert!(
        (fig09[1]
            .runs
            .iter()
            .filter(|r| (225.0..=260.0).contains(&r.value)))
        .all(|r| first_flight(r) < 0.59)
    );
    assert_eq!(
        (onset(&fig09[0]), onset(&fig09[1])),
        (Some(125.0), Some(40.0))
    );

    let fig10 = own_sweep(&figure!("fig10"));
    let onsets: Vec<Option<f64>> = fig10.iter().map(onset).collect();
    assert_eq!(onsets, [Some(125.0), Some(90.0), Some(65.0), Some(50.0)]);

    let fig11 = own_sweep(&figure!("fig11"));
    let common = overlap(&fig11[0], &fig11[1]);
    assert!(common > 0.9, "{common}");
}
