//! The README's gallery: one explorer frame per figure preset of the paper, kept in sync with what the program draws,
//! then frames of the train presets (`two-axle`: all wheels' trajectories and the shape with both wheels on the beam;
//! `hslm-a1`: the shape with several axles on the span) and the track presets' trajectory frames, with the profile
//! r(x) drawn under the wheel (their own views are the contact force and a 72-run map, which would make this test
//! slow). Each frame is also pinned as an insta snapshot; beside a
//! figure preset's frame the README shows its SVG figure (written into `docs/figures` by `tests/figures.rs`).
//!
//! Cost: `hslm-a1` runs 50 axles over 10 modes for 7.6 s of simulated time at the explorer's 2001 samples, about 1 s
//! of CPU in a debug build; `two-axle` about 0.2 s.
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
use beamsep::view_section::{View, ViewName};

/// The frames of the presets beyond the paper (trains, track profiles): the preset, the view, the playback instant
/// (s) and what the frame shows.
const EXTRA_FRAMES: [(&str, ViewName, f64, &str); 5] = [
    (
        "two-axle",
        ViewName::Trajectory,
        0.0,
        "both wheels' u and w under them, each against its own x/L, marked with the wheel's number",
    ),
    (
        "two-axle",
        ViewName::Shape,
        0.035,
        "the beam at 35 ms, both wheels on it",
    ),
    (
        "hslm-a1",
        ViewName::Shape,
        1.0,
        "the beam at 1 s, the axles on the span drawn, those to come and gone greyed at its ends",
    ),
    (
        "track-bump",
        ViewName::Trajectory,
        0.0,
        "the wheel's u and the running surface w + r under it, the bump's profile r(x) dotted",
    ),
    (
        "track-random",
        ViewName::Trajectory,
        0.0,
        "the wheel's u and the running surface w + r under it, the random profile r(x) dotted",
    ),
];

const START: &str = "<!-- GALLERY START: written by tests/gallery.rs -->";
const END: &str = "<!-- GALLERY END -->";
const WIDTH: u16 = 100;
const HEIGHT: u16 = 30;

/// A figure preset's frame as the explorer draws it once its runs are done, wall-clock times pinned (12 ms a run,
/// 1.5 s a sweep) so the text is the same on every machine.
fn frame(preset: &presets::Preset) -> String {
    frame_of(preset, preset.view.clone())
}

/// A preset's frame in the view settings `view` (another open view, a playback instant).
fn frame_of(preset: &presets::Preset, view: View) -> String {
    let mut app = App::new(
        preset.scenario.clone(),
        view,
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
    let all = presets::built_in();
    for (name, open, time, shows) in EXTRA_FRAMES {
        let preset = all
            .iter()
            .find(|p| p.name == name)
            .expect("a built-in preset");
        let view = View {
            open,
            playback_time: time,
            ..preset.view.clone()
        };
        let frame = frame_of(preset, view);
        let view_name = open.name();
        if name.starts_with("track") {
            assert!(frame.contains("track r(x)"), "{name} draws its profile");
        }
        insta::assert_snapshot!(format!("{name}_{view_name}"), frame);
        text.push_str(&format!(
            "### {name}, {view_name} view: {shows}\n\n{}\n\n`beamsep tui --preset presets/{name}.toml`, then `{}` for this view{}\n\n```text\n{}\n```\n\n",
            preset.description,
            ViewName::ALL.iter().position(|v| *v == open).map_or(0, |i| i + 1),
            if name.starts_with("track") { "" } else { " (`W` cycles the wheels)" },
            frame.trim_end(),
        ));
    }
    text
}

#[test]
fn readme_gallery_matches_the_rendered_frames() {
    let expected = format!("\n\n{}", gallery());
    common::readme_section_matches(START, END, &expected, "gallery", "gallery");
}
