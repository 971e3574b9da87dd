//! The claims of the paper's Section 4 (Stăncioiu, Ouyang & Mottershead 2008), checked on the presets that replay its
//! figures (`presets/fig*.toml`). The numbers in the assertions were measured with this program; each tolerance says
//! why it is what it is. Where the program and the paper disagree the test pins the program's answer and says so.
//!
//! The presets use 20 modes. Sweeps here run on coarser grids than the presets' (5 km/h) to stay fast in debug builds,
//! some at 10 modes where the claim holds the same at 10, 20 and 40 modes. `cargo test --release -- --ignored` runs
//! the presets' own full sweeps.

use beamsep_core::scenario::{ContactLaw, Scenario};
use beamsep_core::simulation::{EventKind, Interval, Run, RunOptions, simulate};
use beamsep_core::sweep::{SweepLayer, SweepPlan};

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
    let run = simulate(
        scenario,
        &RunOptions {
            samples: 2001,
            cancel: None,
        },
    )
    .expect("the scenario runs");
    assert!(run.complete, "{:?}", run.warnings);
    run
}

fn with(scenario: &Scenario, key: &str, value: &str) -> Scenario {
    let mut changed = scenario.clone();
    changed.set(key, value).expect("a valid setting");
    changed
}

fn with_law(scenario: &Scenario, law: ContactLaw) -> Scenario {
    with(scenario, "contact.law", law.name())
}

/// The preset's run with impact (plastic) and without (velocity matching), sampled at the same instants.
fn with_and_without_impact(scenario: &Scenario) -> (Run, Run) {
    (
        run(&with_law(scenario, ContactLaw::Plastic)),
        run(&with_law(scenario, ContactLaw::VelocityMatching)),
    )
}

/// The largest difference of the deflection under the load between two runs of one traverse, as a fraction of the
/// second run's largest deflection.
fn deflection_difference(a: &Run, b: &Run) -> f64 {
    let peak = b.series.w_load.iter().fold(0.0_f64, |m, w| m.max(w.abs()));
    let difference = a
        .series
        .w_load
        .iter()
        .zip(&b.series.w_load)
        .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()));
    difference / peak
}

/// The largest contact force (N) at x/L ≥ `from`.
fn peak_contact_force_after(run: &Run, from: f64) -> f64 {
    let s = &run.series;
    s.xi.iter()
        .zip(&s.contact_force)
        .filter(|(xi, _)| **xi >= from)
        .fold(0.0, |m, (_, f)| m.max(*f))
}

/// x/L of the largest contact force of the run.
fn where_contact_force_peaks(run: &Run) -> f64 {
    let s = &run.series;
    let (index, _) = s
        .contact_force
        .iter()
        .enumerate()
        .fold(
            (0, f64::MIN),
            |best, (i, f)| {
                if *f > best.1 { (i, *f) } else { best }
            },
        );
    s.xi[index]
}

/// Time in flight over the traverse (s).
fn flight_time(run: &Run) -> f64 {
    run.separations.iter().map(|i| i.t_end - i.t_start).sum()
}

fn first_landing(run: &Run) -> f64 {
    run.events
        .iter()
        .find(|e| e.kind == EventKind::Reattachment)
        .expect("the oscillator lands")
        .xi
}

fn largest_impulse(run: &Run) -> f64 {
    run.events
        .iter()
        .filter_map(|e| e.impulse)
        .fold(0.0, f64::max)
}

/// A sweep of `param` over `values` on the scenario, with its own overlay (if any).
fn sweep(scenario: &Scenario, param: &str, values: &[f64]) -> Vec<SweepLayer> {
    let w = &scenario.sweep;
    let overlay =
        (!w.overlay.is_empty()).then_some((w.overlay.as_str(), w.overlay_values.as_slice()));
    let plan = SweepPlan::new(scenario, param, values, overlay).expect("a valid sweep");
    let layers = plan.run(&|_| {}, None).expect("the sweep runs");
    for run in layers.iter().flat_map(|l| &l.runs) {
        assert!(run.error.is_none() && run.warnings.is_empty(), "{run:?}");
    }
    layers
}

fn range(from: f64, to: f64, step: f64) -> Vec<f64> {
    let count = ((to - from) / step).round() as usize + 1;
    (0..count).map(|i| from + step * i as f64).collect()
}

/// The lowest swept value at which the oscillator leaves the beam, if any.
fn onset(layer: &SweepLayer) -> Option<f64> {
    layer
        .runs
        .iter()
        .find(|r| !r.separations.is_empty())
        .map(|r| r.value)
}

fn reaches_exit(interval: &Interval) -> bool {
    interval.xi_end == 1.0
}

#[test]
fn every_figure_preset_names_itself_and_its_sweep_is_valid() {
    for scenario in all_figures() {
        assert!(
            scenario.description.starts_with("Fig. "),
            "{}: {}",
            scenario.name,
            scenario.description
        );
        assert_eq!(
            scenario.beam.modes, 20,
            "{}: the figure presets share one mode count",
            scenario.name
        );
        let plan = SweepPlan::from_scenario(&scenario)
            .unwrap_or_else(|e| panic!("{}: {e}", scenario.name));
        assert_eq!(
            plan.layer_count(),
            scenario.sweep.overlay_values.len(),
            "{}",
            scenario.name
        );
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
        let layer = with(&scenario, "oscillator.mass_ratio", &value.to_string());
        assert!(
            (layer.oscillator.unsprung_mass - unsprung).abs() < 1e-8,
            "{value}: {:?}",
            layer.oscillator
        );
        assert!(
            (layer.oscillator.sprung_mass - sprung).abs() < 1e-8,
            "{value}: {:?}",
            layer.oscillator
        );
    }
}

/// Figs. 3a and 3b: separation at x/L = 0.668, landing at x/L = 0.870 (both measured). "No change in the system
/// dynamics occurs before the reattachment": the two laws share the integrator's steps until the landing, so the
/// deflections agree there to rounding; the plastic landing then gives the beam a jump in velocity (an impulse,
/// 1.89 N s measured at 20 modes; PHYSICS.md: it shrinks as modes are added, 3.4 N s at 10 and 1.1 at 40).
#[test]
fn fig03_the_impact_changes_nothing_before_the_landing_and_jolts_the_beam_at_it() {
    let without = run(&figure!("fig03a"));
    let with_impact = run(&figure!("fig03b"));
    for r in [&without, &with_impact] {
        // 0.005 x/L: the spread of these instants between 10 and 40 modes.
        assert!(
            (r.separations[0].xi_start - 0.668).abs() < 0.005,
            "{:?}",
            r.separations
        );
        assert!((first_landing(r) - 0.870).abs() < 0.005, "{:?}", r.events);
    }
    let landing = with_impact
        .events
        .iter()
        .find(|e| e.kind == EventKind::Reattachment)
        .unwrap();
    let before = without
        .series
        .t
        .iter()
        .take_while(|t| **t < landing.t)
        .count();
    for i in 0..before {
        assert!(
            (without.series.w_load[i] - with_impact.series.w_load[i]).abs() < 1e-12,
            "differ at sample {i}"
        );
    }
    assert!(landing.impulse.unwrap() > 1.0, "{landing:?}");
    let first_without = without
        .events
        .iter()
        .find(|e| e.kind == EventKind::Reattachment)
        .unwrap();
    assert_eq!(first_without.impulse, Some(0.0));
    let after = deflection_difference(&with_impact, &without);
    assert!(
        after > 0.1,
        "the impact should change the deflection after the landing: {after}"
    );
}

/// Figs. 4 and 5: "when the impact is taken into account, the contact force near the end of the beam becomes higher",
/// and the deflections differ noticeably. Measured at 20 modes: peak force with / without impact 1.33 (fixed-pinned)
/// and 1.49 (simply supported), both peaks past x/L = 0.85; deflections differ by 19.7 % and 23.0 % of their peak.
/// The ratio stays within 1.33–1.60 from 5 to 40 modes although the peaks themselves (N) grow with the mode count, so
/// the test asks for 1.2; the deflection difference stays within 18–23 %, so it asks for 10 %.
#[test]
fn fig04_fig05_the_impact_raises_the_contact_force_near_the_exit() {
    for (name, scenario) in [("fig04", figure!("fig04")), ("fig05", figure!("fig05"))] {
        let (plastic, matching) = with_and_without_impact(&scenario);
        let ratio =
            peak_contact_force_after(&plastic, 0.85) / peak_contact_force_after(&matching, 0.85);
        let peak_at = where_contact_force_peaks(&plastic);
        let difference = deflection_difference(&plastic, &matching);
        eprintln!(
            "{name}: force ratio {ratio:.3}, plastic peak at x/L {peak_at:.3}, deflection difference {difference:.3}"
        );
        assert!(ratio > 1.2, "{name}: {ratio}");
        assert!(peak_at > 0.85, "{name}: {peak_at}");
        assert!(difference > 0.10, "{name}: {difference}");
    }
}

/// Fig. 6: on the cantilever the impact matters less, and the separation is shorter. Measured at 20 modes: deflections
/// with and without impact differ by < 0.01 % of their peak (the one landing, at x/L = 0.643, is nearly at the beam's
/// speed: impulse 6e-4 N s) against 23 % on the simply supported beam (fig05); time in flight 4.5 ms against 9.9 ms.
/// The paper shows a small difference; here there is almost none. Bounds: 1 % for the difference (0.3 % at 5 modes,
/// the largest measured), and the flight shorter by a factor 0.7.
#[test]
fn fig06_the_impact_matters_less_for_a_cantilever() {
    let (plastic, matching) = with_and_without_impact(&figure!("fig06"));
    let difference = deflection_difference(&plastic, &matching);
    let (ss_plastic, _) = with_and_without_impact(&figure!("fig05"));
    eprintln!(
        "fig06: deflection difference {difference:.5}, impulse {:.2e}, flight {:.4} s vs simply supported {:.4} s",
        largest_impulse(&plastic),
        flight_time(&plastic),
        flight_time(&ss_plastic)
    );
    assert!(difference < 0.01, "{difference}");
    assert!(flight_time(&plastic) < 0.7 * flight_time(&ss_plastic));
}

/// Fig. 7: the impact matters less at 260 km/h than at 360 km/h. Measured at 20 modes: deflections differ by 6.3 % of
/// their peak (23.0 % at 360 km/h), the largest impulse is 0.49 N s (1.89), the contact-force ratio near the exit is
/// 1.05 (1.49). Asked: half of each at 360 km/h (the ratios of the two speeds are 3–4 from 5 to 40 modes).
#[test]
fn fig07_the_impact_matters_less_at_260_kmh() {
    let (slow_plastic, slow_matching) = with_and_without_impact(&figure!("fig07"));
    let (fast_plastic, fast_matching) = with_and_without_impact(&figure!("fig05"));
    let slow = deflection_difference(&slow_plastic, &slow_matching);
    let fast = deflection_difference(&fast_plastic, &fast_matching);
    let excess = |p: &Run, m: &Run| {
        peak_contact_force_after(p, 0.85) / peak_contact_force_after(m, 0.85) - 1.0
    };
    let (slow_excess, fast_excess) = (
        excess(&slow_plastic, &slow_matching),
        excess(&fast_plastic, &fast_matching),
    );
    eprintln!(
        "fig07: deflection difference {slow:.3} vs {fast:.3}; impulse {:.3} vs {:.3}; force excess {slow_excess:.3} vs \
         {fast_excess:.3}",
        largest_impulse(&slow_plastic),
        largest_impulse(&fast_plastic)
    );
    assert!(slow < 0.5 * fast);
    assert!(largest_impulse(&slow_plastic) < 0.5 * largest_impulse(&fast_plastic));
    assert!(slow_excess < 0.5 * fast_excess);
}

/// Fig. 8 and Section 4.1: "a speed of 160 km/h is found to be approximately the minimum speed at which separation
/// might occur", near the exit. Measured (10, 20 and 40 modes alike, 5 km/h steps): the oscillator flies from
/// x/L = 0.97 to the exit at every speed from 155 km/h up (at 150 km/h it lands again at x/L = 0.99), in line with the
/// paper. But it also flies briefly at 125–135 km/h (x/L = 0.975–0.994), below the paper's minimum, which a sweep in
/// 10 or 20 km/h steps would miss. Before either of the two laws lands the two are the same run, so one law suffices.
#[test]
fn fig08_separation_first_appears_near_160_kmh_near_the_exit() {
    let mut scenario = with(&figure!("fig08"), "beam.modes", "10");
    scenario.sweep.overlay.clear();
    let layers = sweep(&scenario, "oscillator.speed_kmh", &range(100.0, 200.0, 5.0));
    let runs = &layers[0].runs;
    for r in runs {
        eprintln!(
            "{:5.0} {:?}",
            r.value,
            r.separations
                .iter()
                .map(|i| (i.xi_start, i.xi_end))
                .collect::<Vec<_>>()
        );
    }
    let lasting = runs
        .iter()
        .find(|r| {
            runs.iter()
                .filter(|s| s.value >= r.value)
                .all(|s| s.separations.iter().any(reaches_exit))
        })
        .expect("a lasting separation");
    assert_eq!(lasting.value, 155.0, "the paper: about 160 km/h");
    for r in runs.iter().filter(|r| r.value >= lasting.value) {
        let start = r.separations[0].xi_start;
        assert!(
            (0.96..0.99).contains(&start),
            "{} km/h leaves at x/L = {start}",
            r.value
        );
    }
    assert_eq!(
        onset(&layers[0]),
        Some(125.0),
        "the program's brief flight below the paper's minimum"
    );
    assert!(
        runs.iter()
            .filter(|r| r.value < 155.0)
            .flat_map(|r| &r.separations)
            .all(|i| i.xi_start > 0.96)
    );
}

/// Fig. 8: "the effect of the impact influences the occurrence of the separation". At 20 modes (the presets') the
/// plastic landing brings extra flights at x/L = 0.84–0.93 from 295 km/h up that velocity matching does not have (at
/// 40 modes more of them, from 280 km/h; at 10 modes none: PHYSICS.md, secondary separations after an impact are not
/// converged in the mode count).
#[test]
fn fig08_the_impact_brings_flights_that_velocity_matching_lacks() {
    let layers = sweep(
        &figure!("fig08"),
        "oscillator.speed_kmh",
        &[320.0, 360.0, 400.0],
    );
    let labels: Vec<_> = layers
        .iter()
        .map(|l| l.overlay_value.clone().unwrap())
        .collect();
    assert_eq!(labels, ["velocity-matching", "plastic"]);
    let late = |i: &&Interval| (0.84..0.95).contains(&i.xi_start);
    for (matching, plastic) in layers[0].runs.iter().zip(&layers[1].runs) {
        assert!(
            !matching.separations.iter().any(|i| late(&i)),
            "{matching:?}"
        );
        assert!(plastic.separations.iter().any(|i| late(&i)), "{plastic:?}");
    }
}

/// Fig. 9: "for a stiffer moving structure, a new SR appears at high speeds". Measured at 20 modes (10 modes within
/// 0.003 x/L): at 230, 240 and 250 km/h the 200 kN/m spring leaves the beam at x/L = 0.552, 0.560 and 0.574, where the
/// 10 kN/m spring stays on it (its first flight starts at x/L = 0.643, 0.653, 0.664). Asked: before and after x/L = 0.62.
/// Not in the paper: the hard spring also flies near the exit at 40–65 km/h (from x/L = 0.90 at 40 km/h), as a rigid
/// 70 kg mass does, and the soft spring does not.
#[test]
fn fig09_the_stiff_spring_has_a_separation_region_the_soft_one_lacks() {
    let layers = sweep(
        &figure!("fig09"),
        "oscillator.speed_kmh",
        &[230.0, 240.0, 250.0],
    );
    let labels: Vec<_> = layers
        .iter()
        .map(|l| l.overlay_value.clone().unwrap())
        .collect();
    assert_eq!(labels, ["10000", "200000"]);
    for (soft, hard) in layers[0].runs.iter().zip(&layers[1].runs) {
        let first =
            |r: &beamsep_core::sweep::SweepRun| r.separations.first().map_or(1.0, |i| i.xi_start);
        eprintln!(
            "{} km/h: soft from {:.3}, hard from {:.3}",
            soft.value,
            first(soft),
            first(hard)
        );
        assert!(first(hard) < 0.60, "{hard:?}");
        assert!(first(soft) > 0.62, "{soft:?}");
    }
    let slow = sweep(
        &with(&figure!("fig09"), "beam.modes", "10"),
        "oscillator.speed_kmh",
        &[50.0],
    );
    assert!(slow[0].runs[0].separations.is_empty());
    assert!(
        slow[1].runs[0]
            .separations
            .iter()
            .any(|i| i.xi_start > 0.9 && reaches_exit(i))
    );
}

/// Fig. 10: "the ratio m_s/m_u at the same total mass pushes the separation towards higher speed". Measured in 5 km/h
/// steps (10 and 20 modes alike): first separation at 125, 90, 65 and 50 km/h for m_u/m_s = 20/50, 30/40, 40/30,
/// 50/20. Here in 10 km/h steps at 10 modes: 130, 90, 70, 50.
#[test]
fn fig10_a_larger_sprung_to_unsprung_ratio_moves_separation_to_higher_speed() {
    let scenario = with(&figure!("fig10"), "beam.modes", "10");
    let layers = sweep(&scenario, "oscillator.speed_kmh", &range(40.0, 130.0, 10.0));
    let onsets: Vec<Option<f64>> = layers.iter().map(onset).collect();
    eprintln!("fig10 onsets {onsets:?}");
    assert_eq!(onsets, [Some(130.0), Some(90.0), Some(70.0), Some(50.0)]);
}

/// Fig. 11: at 250 km/h, "the influence of the impact is seen to be small as the SRs with and without impact overlap",
/// and the stiffness acts in "a complicated pattern". Measured at 20 modes, on the preset's 100 stiffnesses and on the
/// 9 here alike: of the x/L cells in flight for either law, 94 % are in flight for both (what differs comes after a
/// first landing: shifted ends and flights shorter than 0.02 L); asked: 90 %. The number of flights goes 2, 3, 1, 2
/// at 10, 200, 550, 800 kN/m. (Fig. 8's map overlaps as much below 300 km/h, 99 %, and less above, 92 %.)
#[test]
fn fig11_the_laws_overlap_on_the_stiffness_map() {
    let stiffness = [10e3, 50e3, 100e3, 200e3, 300e3, 400e3, 550e3, 800e3, 1000e3];
    let layers = sweep(&figure!("fig11"), "oscillator.stiffness", &stiffness);
    let cells = 1000;
    let flying = |r: &beamsep_core::sweep::SweepRun, cell: usize| {
        let xi = (cell as f64 + 0.5) / cells as f64;
        r.separations
            .iter()
            .any(|i| (i.xi_start..i.xi_end).contains(&xi))
    };
    let (mut both, mut either) = (0, 0);
    for (matching, plastic) in layers[0].runs.iter().zip(&layers[1].runs) {
        for cell in 0..cells {
            let (a, b) = (flying(matching, cell), flying(plastic, cell));
            both += usize::from(a && b);
            either += usize::from(a || b);
        }
    }
    let overlap = both as f64 / either as f64;
    let regions: Vec<usize> = layers[0].runs.iter().map(|r| r.separations.len()).collect();
    eprintln!("fig11: overlap {overlap:.4}, regions {regions:?}");
    assert!(overlap > 0.9, "{overlap}");
    assert_eq!(
        [regions[0], regions[3], regions[6], regions[7]],
        [2, 3, 1, 2],
        "{regions:?}"
    );
}

/// The figures' own sweeps, in full (Figs. 8–11: 146 to 292 runs each at 20 modes): every run finishes without a
/// warning. Slow in debug builds; `cargo test --release -p beamsep-core --test paper_claims -- --ignored`.
#[test]
#[ignore = "the presets' full sweeps: about 15 s in release, minutes in debug"]
fn the_figures_full_sweeps_run_cleanly() {
    for scenario in [
        figure!("fig08"),
        figure!("fig09"),
        figure!("fig10"),
        figure!("fig11"),
    ] {
        let plan = SweepPlan::from_scenario(&scenario).unwrap();
        let layers = plan.run(&|_| {}, None).unwrap();
        for run in layers.iter().flat_map(|l| &l.runs) {
            assert!(
                run.error.is_none() && run.warnings.is_empty(),
                "{}: {run:?}",
                scenario.name
            );
        }
    }
}
