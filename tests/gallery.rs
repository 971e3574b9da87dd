//! The README's gallery: one explorer frame per figure preset of the paper, kept in sync with what the program draws.
//! Each frame is also pinned as an insta snapshot; beside it the README shows the preset's SVG figure (written into
//! `docs/figures` by `tests/figures.rs`). Then the track presets' trajectory frames, with the profile r(x) drawn
//! under the wheel (their own views are the contact force and a 72-run map, which would make this test slow).
//!
//! These are the only frames drawn from real runs (the layout snapshots of tests/tui_snapshots.rs use a synthetic
//! one), so they change whenever the physics or the integrator does: a step count, a peak, a flight's end. That is
//! expected; regenerate them and review the diff as the change's visible effect.
//!
//! After an intended change: `BEAMSEP_UPDATE_README=1 cargo test --test gallery` rewrites the README section, and
//! `cargo insta review` (or `INSTA_UPDATE=always`) the snapshots.

mod common;

use std::time::Duration;

use beamsep::presets;
use beamsep::tui::MarkerSet;
use beamsep::tui::app::{App, AppConfig};
use beamsep::tui::runtime::settle;
use beamsep::tui::view::render_text;
use beamsep::view_section::ViewName;

const START: &str = "<!-- GALLERY START: written by tests/gallery.rs -->";
const END: &str = "<!-- GALLERY END -->";
const WIDTH: u16 = 100;
const HEIGHT: u16 = 30;

/// A figure preset's frame as the explorer draws it once its runs are done, wall-clock times pinned (12 ms a run,
/// 1.5 s a sweep) so the text is the same on every machine.
fn frame(preset: &presets::Preset) -> String {
    frame_in(preset, preset.view.open)
}

/// The frame of a preset in chart view `view`.
fn frame_in(preset: &presets::Preset, view: ViewName) -> String {
    let mut view_settings = preset.view.clone();
    view_settings.open = view;
    let mut app = App::new(
        preset.scenario.clone(),
        view_settings,
        AppConfig::plain(MarkerSet::Braille),
    );
    settle(&mut app);
    for slot in [&mut app.main, &mut app.compare] {
        if let Some(shown) = slot.shown.as_mut() {
            shown.elapsed = Duration::from_millis(12);
        }
    }
    app.sweep.elapsed = Duration::from_millis(1500);
    render_text(&app, WIDTH, HEIGHT)
}

fn gallery() -> String {
    let mut text = String::new();
    for preset in presets::built_in()
        .iter()
        .filter(|p| p.name.starts_with("fig"))
    {
        let frame = frame(preset);
        insta::assert_snapshot!(preset.name.clone(), frame);
        text.push_str(&format!(
            "### {name}: {}\n\n`beamsep tui --preset presets/{name}.toml` (or `beamsep render --preset {name} --width {WIDTH} --height {HEIGHT}`)\n\n```text\n{}\n```\n\n`beamsep plot --preset {name} --output {name}.svg` ([docs/figures/{name}.svg](docs/figures/{name}.svg), kept in sync by `tests/figures.rs`):\n\n![{name}: {}](docs/figures/{name}.svg)\n\n",
            preset.description,
            frame.trim_end(),
            preset.description,
            name = preset.name,
        ));
    }
    let built_in = presets::built_in();
    for name in TRACK_PRESETS {
        let preset = built_in
            .iter()
            .find(|p| p.name == name)
            .expect("a built-in track preset");
        let frame = frame_in(preset, ViewName::Trajectory);
        assert!(frame.contains("track r(x)"), "{name} draws its profile");
        insta::assert_snapshot!(format!("{name}-trajectory"), frame);
        text.push_str(&format!(
            "### {name}: {}\n\n`beamsep tui --preset presets/{name}.toml`, view 2 (or `beamsep render --preset {name} --view trajectory --width {WIDTH} --height {HEIGHT}`)\n\n```text\n{}\n```\n\n",
            preset.description,
            frame.trim_end(),
        ));
    }
    text
}

/// The track presets whose trajectory frames end the gallery.
const TRACK_PRESETS: [&str; 2] = ["track-bump", "track-random"];

#[test]
fn readme_gallery_matches_the_rendered_frames() {
    let expected = format!("\n\n{}", gallery());
    common::readme_section_matches(START, END, &expected, "gallery", "gallery");
}
