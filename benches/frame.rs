//! How long the explorer takes to draw one frame at 200×60, for each view, with the default preset's runs and sweep
//! finished, and for the map of fig10's four layers (the budget is 5 ms a frame: the explorer redraws up to 20 times a
//! second).

use std::sync::LazyLock;

use divan::Bencher;
use ratatui::Terminal;
use ratatui::backend::TestBackend;

use beamsep::presets;
use beamsep::tui::MarkerSet;
use beamsep::tui::app::{App, AppConfig, Focus};
use beamsep::tui::runtime::settle;
use beamsep::tui::view;
use beamsep::view_section::{View, ViewName};
use beamsep_core::scenario::Scenario;

fn main() {
    divan::main();
}

static SETTLED: LazyLock<App> = LazyLock::new(|| {
    let view = View {
        open: ViewName::Map,
        ..View::default()
    };
    let mut app = App::new(
        Scenario::default(),
        view,
        AppConfig {
            marker: MarkerSet::Braille,
            color: true,
            presets_dir: None,
        },
    );
    settle(&mut app);
    app
});

/// The fig10 preset (four mass ratios over the map) with its runs and sweep finished.
static FOUR_LAYERS: LazyLock<App> = LazyLock::new(|| {
    let preset = presets::built_in()
        .into_iter()
        .find(|p| p.name == "fig10")
        .expect("fig10 is built in");
    let mut view = preset.view;
    view.open = ViewName::Map;
    let mut app = App::new(preset.scenario, view, AppConfig::plain(MarkerSet::Braille));
    app.config.color = true;
    settle(&mut app);
    app
});

/// A full redraw: a new terminal each time, so that no cell is left over from the last frame.
#[divan::bench(args = ViewName::ALL)]
fn frame_200x60(bencher: Bencher, view: ViewName) {
    let mut app = SETTLED.clone();
    app.view.open = view;
    if view == ViewName::Shape {
        app.view.playback_time = 0.5 * app.main.shown.as_ref().map_or(0.0, |s| s.run.t_end);
    }
    bencher.bench_local(|| {
        let Ok(mut terminal) = Terminal::new(TestBackend::new(200, 60));
        let Ok(_) = terminal.draw(|frame| {
            view::draw(frame, &app);
        });
        terminal
    });
}

/// The ASCII marker set folds every cell of the frame.
#[divan::bench]
fn ascii_trajectory_200x60(bencher: Bencher) {
    let mut app = SETTLED.clone();
    app.view.open = ViewName::Trajectory;
    app.config.marker = MarkerSet::Ascii;
    bencher.bench_local(|| {
        let Ok(mut terminal) = Terminal::new(TestBackend::new(200, 60));
        let Ok(_) = terminal.draw(|frame| {
            view::draw(frame, &app);
        });
        terminal
    });
}

/// The map of four layers, side by side at this width.
#[divan::bench]
fn map_4_layers_200x60(bencher: Bencher) {
    let app = FOUR_LAYERS.clone();
    bencher.bench_local(|| {
        let Ok(mut terminal) = Terminal::new(TestBackend::new(200, 60));
        let Ok(_) = terminal.draw(|frame| {
            view::draw(frame, &app);
        });
        terminal
    });
}

/// The events table of the default preset's run, with the form folded away.
#[divan::bench]
fn events_folded_200x60(bencher: Bencher) {
    let mut app = SETTLED.clone();
    app.events_open = true;
    app.form_folded = true;
    bencher.bench_local(|| {
        let Ok(mut terminal) = Terminal::new(TestBackend::new(200, 60));
        let Ok(_) = terminal.draw(|frame| {
            view::draw(frame, &app);
        });
        terminal
    });
}

/// The state of issue 12's target: fig10's map of four layers, a run pinned as the reference and the chart cursor
/// (focus on the chart, zoomed in; on the map the cursor on the middle row, read off), drawn in the map view and in a
/// line view.
#[divan::bench(args = [ViewName::Map, ViewName::Trajectory])]
fn pinned_cursor_4_layers_200x60(bencher: Bencher, view: ViewName) {
    let mut app = FOUR_LAYERS.clone();
    app.pinned = app.main.shown.clone().map(|mut shown| {
        shown.pinned = true;
        shown
    });
    app.focus = Focus::Chart;
    app.cursor = 0.6;
    app.sweep_cursor = app.sweep.values.len() / 2;
    app.x_range = [0.25, 0.75];
    app.view.open = view;
    bencher.bench_local(|| {
        let Ok(mut terminal) = Terminal::new(TestBackend::new(200, 60));
        let Ok(_) = terminal.draw(|frame| {
            view::draw(frame, &app);
        });
        terminal
    });
}
