//! Snapshots of explorer frames, drawn into ratatui's TestBackend with no terminal: each view of the default preset
//! at 80×24 and 120×40, the help, a refused field value, the too-small notice, the ASCII marker set, a map filling, the
//! shape view mid-traverse, the preset picker and the overwrite question.
//!
//! The runs are real and deterministic; only the wall-clock times are pinned (to 12 ms a run, 1.5 s a sweep).

use std::path::PathBuf;
use std::sync::OnceLock;
use std::time::Duration;

use insta::assert_snapshot;
use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyModifiers};

use beamsep::tui::MarkerSet;
use beamsep::tui::app::{App, AppConfig};
use beamsep::tui::message::{Command, Message};
use beamsep::tui::runtime::settle;
use beamsep::tui::update::{start, update};
use beamsep::tui::view::render_text;
use beamsep_core::scenario::{Scenario, ViewName};

fn config(marker: MarkerSet) -> AppConfig {
    AppConfig::plain(marker)
}

/// Pins what the clock would say.
fn freeze(app: &mut App) {
    for slot in [&mut app.main, &mut app.compare] {
        if let Some(shown) = slot.shown.as_mut() {
            shown.elapsed = Duration::from_millis(12);
        }
    }
    app.sweep.elapsed = Duration::from_millis(1500);
}

/// The default preset with its runs and its sweep finished, computed once for all the snapshots.
fn settled() -> &'static App {
    static APP: OnceLock<App> = OnceLock::new();
    APP.get_or_init(|| {
        let mut scenario = Scenario::default();
        scenario.view.open = ViewName::Map;
        let mut app = App::new(scenario, config(MarkerSet::Braille));
        settle(&mut app);
        freeze(&mut app);
        app
    })
}

fn in_view(view: ViewName) -> App {
    let mut app = settled().clone();
    app.scenario.view.open = view;
    app
}

fn key(code: KeyCode) -> Message {
    Message::Key(KeyEvent::new(code, KeyModifiers::NONE))
}

fn keys(app: &mut App, text: &str) {
    for c in text.chars() {
        update(app, key(KeyCode::Char(c)));
    }
}

#[test]
fn every_view_at_80x24_and_120x40() {
    for view in ViewName::ALL {
        let app = in_view(view);
        for (width, height) in [(80, 24), (120, 40)] {
            assert_snapshot!(
                format!("{view}_{width}x{height}"),
                render_text(&app, width, height)
            );
        }
    }
}

#[test]
fn help_overlay() {
    let mut app = in_view(ViewName::Trajectory);
    keys(&mut app, "?");
    assert_snapshot!("help_80x24", render_text(&app, 80, 24));
    assert_snapshot!("help_120x40", render_text(&app, 120, 40));
}

#[test]
fn a_refused_value_shows_its_reason_beside_the_field() {
    let mut app = in_view(ViewName::Deflection);
    while app.form.field().key != "oscillator.sprung_mass" {
        keys(&mut app, "j");
    }
    update(&mut app, key(KeyCode::Enter));
    for _ in 0..4 {
        update(&mut app, key(KeyCode::Backspace));
    }
    keys(&mut app, "-5");
    update(&mut app, key(KeyCode::Enter));
    assert_snapshot!("form_error_80x24", render_text(&app, 80, 24));
}

#[test]
fn too_small_a_terminal_is_told_so() {
    let app = in_view(ViewName::Trajectory);
    assert_snapshot!("too_small_40x10", render_text(&app, 40, 10));
    for (width, height) in [(0, 0), (1, 1), (59, 40), (200, 15)] {
        assert!(render_text(&app, width, height).contains("too small") || width < 8);
    }
}

#[test]
fn ascii_marker_set() {
    let mut app = in_view(ViewName::Trajectory);
    app.config.marker = MarkerSet::Ascii;
    let text = render_text(&app, 80, 24);
    assert!(text.is_ascii(), "{text}");
    assert_snapshot!("ascii_trajectory_80x24", text);
    app.scenario.view.open = ViewName::Map;
    let text = render_text(&app, 80, 24);
    assert!(text.is_ascii(), "{text}");
    assert_snapshot!("ascii_map_80x24", text);
}

#[test]
fn the_map_fills_as_runs_finish() {
    let finished = settled();
    let mut app = App::new(finished.scenario.clone(), config(MarkerSet::Braille));
    let generation = start(&mut app)
        .into_iter()
        .find_map(|c| match c {
            Command::Solve(job) if job.kind == beamsep::tui::message::JobKind::Sweep => {
                Some(job.generation)
            }
            _ => None,
        })
        .expect("the map view starts its sweep");
    app.main = finished.main.clone();
    app.compare = finished.compare.clone();
    // The slower half: every other speed of the first layer, and the lower speeds of the second.
    let mut reported = 0;
    for (layer, runs) in finished.sweep.runs.iter().enumerate() {
        for (index, run) in runs.iter().enumerate() {
            let wanted = if layer == 0 {
                index % 2 == 0
            } else {
                index < runs.len() / 2
            };
            if wanted {
                reported += 1;
                update(
                    &mut app,
                    Message::SweepProgress {
                        generation,
                        progress: beamsep_core::sweep::SweepProgress {
                            layer,
                            index,
                            run: run.clone().expect("the settled sweep finished"),
                        },
                        elapsed: Duration::from_millis(40 * reported),
                    },
                );
            }
        }
    }
    assert_eq!(app.sweep.done, reported as usize);
    assert_snapshot!("map_filling_80x24", render_text(&app, 80, 24));
}

#[test]
fn the_shape_mid_traverse() {
    let mut app = in_view(ViewName::Shape);
    let t_end = app.main.shown.as_ref().unwrap().run.t_end;
    app.scenario.view.playback_time = 0.72 * t_end;
    assert_snapshot!("shape_mid_traverse_80x24", render_text(&app, 80, 24));
}

#[test]
fn the_picker_and_the_overwrite_question() {
    let mut app = in_view(ViewName::Deflection);
    app.config.presets_dir = Some(PathBuf::from("a folder that does not exist"));
    let commands = update(&mut app, key(KeyCode::Char('o')));
    for command in commands {
        if let Command::Io(task) = command {
            update(&mut app, beamsep::tui::worker::perform(task));
        }
    }
    assert_snapshot!("picker_80x24", render_text(&app, 80, 24));
    update(&mut app, key(KeyCode::Esc));
    keys(&mut app, "w");
    update(
        &mut app,
        Message::Saved {
            path: PathBuf::from("default.toml"),
            text: String::new(),
            result: Err(beamsep::presets::SaveError::Exists {
                path: "default.toml".into(),
            }),
        },
    );
    assert_snapshot!("save_overwrite_question_80x24", render_text(&app, 80, 24));
}

#[test]
fn no_color_means_no_colour_and_glyphs_still_tell_the_curves_apart() {
    use ratatui::Terminal;
    use ratatui::backend::TestBackend;
    use ratatui::style::Color;

    let coloured_cells = |color: bool| {
        let mut app = in_view(ViewName::Trajectory);
        app.config.color = color;
        let mut terminal = Terminal::new(TestBackend::new(80, 24)).unwrap();
        terminal
            .draw(|frame| beamsep::tui::view::draw(frame, &app))
            .unwrap();
        let buffer = terminal.backend().buffer().clone();
        buffer
            .content
            .iter()
            .filter(|cell| cell.fg != Color::Reset || cell.bg != Color::Reset)
            .count()
    };
    assert_eq!(coloured_cells(false), 0);
    assert!(coloured_cells(true) > 0);
    let text = render_text(&in_view(ViewName::Trajectory), 80, 24);
    for sample in ["⣿ u", "• w", "+ u", "x w"] {
        assert!(text.contains(sample), "the legend shows {sample}");
    }
}

/// Every view and overlay at sizes around the minimum and far from it: a frame of exactly that size, never a panic.
#[test]
fn no_size_makes_a_frame_panic() {
    let widths = [0, 1, 59, 60, 61, 67, 80, 133, 200];
    let heights = [0, 1, 15, 16, 17, 19, 24, 61];
    let mut states: Vec<App> = ViewName::ALL.into_iter().map(in_view).collect();
    for overlay in ['?', 'w', 'o'] {
        let mut app = in_view(ViewName::Shape);
        app.config.presets_dir = Some(PathBuf::from("a folder that does not exist"));
        let commands = update(&mut app, key(KeyCode::Char(overlay)));
        for command in commands {
            if let Command::Io(task) = command {
                update(&mut app, beamsep::tui::worker::perform(task));
            }
        }
        states.push(app);
    }
    let mut editing = in_view(ViewName::Map);
    update(&mut editing, key(KeyCode::Enter));
    keys(
        &mut editing,
        "a value far too long to fit in the form panel of any terminal",
    );
    update(&mut editing, key(KeyCode::Enter));
    states.push(editing);
    for app in &states {
        for width in widths {
            for height in heights {
                let text = render_text(app, width, height);
                let rows: Vec<&str> = text.split('\n').collect();
                assert_eq!(rows.len(), usize::from(height).max(1));
                assert!(
                    rows.iter()
                        .all(|row| row.chars().count() <= usize::from(width))
                );
            }
        }
    }
}
