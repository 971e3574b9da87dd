//! Snapshots of the separation map with four layers (the fig10 preset's mass ratios), drawn from a fixed synthetic
//! sweep built here by hand, so that they show the layout and not the solver: at 80×24 the layers share a cell (a
//! layer's glyph, or the count of layers in flight), at 160×48 they stand side by side in each x/L step.

#[path = "common/keyboard.rs"]
mod keyboard;
use keyboard::press;

use std::time::Duration;

use insta::assert_snapshot;
use ratatui::crossterm::event::KeyCode;

use beamsep::presets;
use beamsep::tui::MarkerSet;
use beamsep::tui::app::{Activity, App, AppConfig, Focus, SweepMap};
use beamsep::tui::view::render_text;
use beamsep::view_section::ViewName;
use beamsep_core::simulation::Interval;
use beamsep_core::sweep::SweepRun;

/// The flight of layer `layer` at swept speed `speed` (km/h): layer l flies from x/L 0.15 + 0.2 l over a stretch that
/// grows with the speed, once the speed passes 100 + 60 l km/h; the lightest layer also flies near the exit above
/// 300 km/h. Lone flights, pairs and all four at once all occur.
fn flights(layer: usize, speed: f64) -> Vec<Interval> {
    let l = layer as f64;
    let mut flights = Vec::new();
    if speed > 100.0 + 60.0 * l {
        let start = 0.15 + 0.2 * l;
        let end = (start + 0.1 + 0.6 * (speed - 100.0) / 300.0).min(1.0);
        flights.push(interval(start, end));
    }
    if layer == 0 && speed > 300.0 {
        flights.push(interval(0.9, 0.97));
    }
    flights
}

fn interval(xi_start: f64, xi_end: f64) -> Interval {
    Interval {
        wheel: 0,
        xi_start,
        xi_end,
        t_start: xi_start,
        t_end: xi_end,
    }
}

/// The fig10 preset with a finished four-layer sweep of made-up flights, and no single run.
fn fig10_map() -> App {
    let preset = presets::built_in()
        .into_iter()
        .find(|p| p.name == "fig10")
        .expect("fig10 is built in");
    let scenario = preset.scenario;
    let mut view = preset.view;
    view.open = ViewName::Map;
    let values = scenario.sweep.values();
    let layers = scenario.sweep.overlay_values.len();
    assert_eq!(layers, 4, "fig10 overlays four mass ratios");
    let runs: Vec<Vec<Option<SweepRun>>> = (0..layers)
        .map(|layer| {
            values
                .iter()
                .map(|&speed| {
                    Some(SweepRun {
                        value: speed,
                        complete: true,
                        separations: flights(layer, speed),
                        summary: None,
                        warnings: Vec::new(),
                        error: None,
                    })
                })
                .collect()
        })
        .collect();
    let mut app = App::new(scenario.clone(), view, AppConfig::plain(MarkerSet::Braille));
    app.sweep = SweepMap {
        generation: 1,
        inputs: Some(beamsep::tui::app::sweep_inputs(&scenario)),
        activity: Activity::Idle,
        param: scenario.sweep.param.clone(),
        done: layers * values.len(),
        values,
        // What the sweep was started with; the map names the layers from the scenario's overlay.
        labels: scenario
            .sweep
            .overlay_values
            .iter()
            .map(|v| v.to_string())
            .collect(),
        runs,
        failures: 0,
        elapsed: Duration::from_millis(1500),
        source: None,
    };
    app
}

#[test]
fn four_layers_share_a_cell_at_80x24() {
    let text = render_text(&fig10_map(), 80, 24);
    assert!(text.contains("m_u/m_s 1.33"), "layer values are formatted");
    assert!(!text.contains("1.3333"), "{text}");
    assert!(text.contains("2-4 layers in flight"), "{text}");
    assert_snapshot!("fig10_map_4_layers_80x24", text);
}

#[test]
fn four_layers_stand_side_by_side_at_160x48() {
    let text = render_text(&fig10_map(), 160, 48);
    assert!(text.contains("side by side"), "{text}");
    // Where all four fly, their glyphs follow each other in a step.
    assert!(text.contains("ox+*"), "{text}");
    assert_snapshot!("fig10_map_4_layers_160x48", text);
}

/// With the chart focused, ↑/↓ move the map cursor over the swept values and ←/→ along x/L; it reads off the speed,
/// the x/L and the layers whose made-up flights ([`flights`], evaluated here directly) cover that point.
#[test]
fn the_map_cursor_reads_off_the_layers_in_flight() {
    let mut app = fig10_map();
    let values = app.sweep.values.clone();
    press(&mut app, KeyCode::Tab);
    assert_eq!(app.focus, Focus::Chart);
    press(&mut app, KeyCode::Home);
    assert_eq!(app.map_reading().expect("a reading").index, 0);
    let mut checked_all_four = false;
    // Speeds 40 + 5·i km/h; x/L from the middle (0.5) in steps of 0.01.
    for (ups, rights) in [
        (12usize, -30i32),
        (30, 0),
        (50, -5),
        (72, 0),
        (72, 45),
        (60, -40),
    ] {
        press(&mut app, KeyCode::Home);
        for _ in 0..ups {
            press(&mut app, KeyCode::Char('k'));
        }
        app.cursor = 0.5;
        for _ in 0..rights.abs() {
            press(
                &mut app,
                if rights > 0 {
                    KeyCode::Right
                } else {
                    KeyCode::Left
                },
            );
        }
        let reading = app.map_reading().expect("a reading");
        let xi = 0.5 + 0.01 * f64::from(rights);
        assert_eq!(reading.index, ups);
        assert!((reading.xi - xi).abs() < 1e-9, "{} vs {xi}", reading.xi);
        assert!((reading.value - (40.0 + 5.0 * ups as f64)).abs() < 1e-9);
        let expected: Vec<usize> = (0..4)
            .filter(|&l| {
                flights(l, values[ups])
                    .iter()
                    .any(|f| f.xi_start <= xi && xi <= f.xi_end)
            })
            .collect();
        assert_eq!(
            reading.flying, expected,
            "at {} km/h, x/L {xi}",
            reading.value
        );
        checked_all_four |= expected.len() == 4;
        let text = render_text(&app, 80, 24);
        let speed = format!("cursor speed {} km/h, x/L", 40 + 5 * ups);
        assert!(text.contains(&speed), "{speed} in\n{text}");
        if expected.is_empty() {
            assert!(text.contains("none in flight"), "{text}");
        }
    }
    assert!(checked_all_four, "one point has all four layers in flight");
    // A page is a tenth of the values; the cursor stops at the last value.
    press(&mut app, KeyCode::PageUp);
    assert_eq!(app.map_reading().unwrap().index, 60 + 7);
    press(&mut app, KeyCode::End);
    press(&mut app, KeyCode::Char('k'));
    assert_eq!(app.map_reading().unwrap().index, values.len() - 1);
}

#[test]
fn the_map_cursor_at_80x24() {
    let mut app = fig10_map();
    press(&mut app, KeyCode::Tab);
    for _ in 0..50 {
        press(&mut app, KeyCode::Char('k'));
    }
    let text = render_text(&app, 80, 24);
    assert!(text.contains("m_u/m_s 1.33"), "{text}");
    assert_snapshot!("fig10_map_cursor_80x24", text);
}

/// The cells of the map's plot in a frame drawn with the form folded: what lies between the y axis and the panel's
/// right border, on the rows that have an axis, less the focused chart's cursor lines.
fn plot_cells(text: &str) -> Vec<char> {
    text.lines()
        .filter_map(|line| {
            let inner = line.strip_prefix('│')?.strip_suffix('│')?;
            let axis = inner.find(['┤', '│'])?;
            Some(
                inner[axis..]
                    .chars()
                    .skip(1)
                    .filter(|c| !matches!(c, '│' | '─' | '┼'))
                    .collect::<Vec<char>>(),
            )
        })
        .flatten()
        .collect()
}

/// Issue 24 item 3: `L` steps the map through fig10's four layers, one at a time (the title says which), then all of
/// them again. A layer drawn alone marks its own flights with its glyph and nothing else: no other layer's glyph and
/// no count of layers in flight, and the cursor reads off that layer only.
#[test]
fn l_steps_through_the_layers_of_the_map() {
    const GLYPHS: [char; 4] = ['o', 'x', '+', '*'];
    let mut app = fig10_map();
    press(&mut app, KeyCode::Char('f'));
    assert_eq!(app.focus, Focus::Chart);
    let all = render_text(&app, 80, 24);
    assert!(!all.contains("layer 1 of 4"), "{all}");
    let cells = plot_cells(&all);
    assert!(cells.iter().any(|c| c.is_ascii_digit()), "counts: {all}");
    for (layer, glyph) in GLYPHS.into_iter().enumerate() {
        press(&mut app, KeyCode::Char('L'));
        assert_eq!(app.shown_layer(), Some(layer));
        for (width, height) in [(80, 24), (60, 20)] {
            let text = render_text(&app, width, height);
            let title = text.lines().nth(1).expect("a title row");
            assert!(
                title.contains(&format!("layer {} of 4 (L)", layer + 1)),
                "{text}"
            );
            let cells = plot_cells(&text);
            assert!(cells.contains(&glyph), "{text}");
            assert!(
                cells.iter().all(|&c| c == ' ' || c == glyph),
                "layer {layer} alone: {text}"
            );
        }
    }
    // Where all four fly (400 km/h at x/L 0.95, as `flights` has it), layer 4 alone is read off: its label in the
    // legend and in the read-off, no other's.
    press(&mut app, KeyCode::Home);
    for _ in 0..72 {
        press(&mut app, KeyCode::Char('k'));
    }
    app.cursor = 0.95;
    assert_eq!(app.map_reading().expect("a reading").flying, [0, 1, 2, 3]);
    let text = render_text(&app, 80, 24);
    assert_eq!(text.matches("m_u/m_s").count(), 2, "{text}");
    assert!(text.contains("in flight"), "{text}");
    press(&mut app, KeyCode::Char('L'));
    assert_eq!(app.shown_layer(), None);
    let text = render_text(&app, 80, 24);
    assert_eq!(text.matches("m_u/m_s").count(), 8, "{text}");
    assert!(
        plot_cells(&text).iter().any(|c| c.is_ascii_digit()),
        "{text}"
    );
}

/// A map of one layer has nothing to step through: `L` says so and draws the same map.
#[test]
fn one_layer_has_no_layers_to_step() {
    let mut app = fig10_map();
    app.sweep.runs.truncate(1);
    press(&mut app, KeyCode::Char('f'));
    press(&mut app, KeyCode::Char('L'));
    assert_eq!(app.shown_layer(), None);
    assert!(
        app.notice
            .as_ref()
            .is_some_and(|n| n.text.contains("one layer")),
        "{:?}",
        app.notice
    );
    assert!(!render_text(&app, 80, 24).contains("layer 1"));
}
