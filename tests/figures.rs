//! The README's figures: `docs/figures/NAME.svg` for every figure preset, exactly as `beamsep plot --preset NAME
//! --output NAME.svg` draws it (the paper's layout, the default size). The test fails when a file drifts from the
//! program, e.g. after a change of the physics or of the renderer; then
//! `BEAMSEP_UPDATE_README=1 cargo test --test figures` writes them anew (review the pictures before committing).

use std::path::PathBuf;

use beamsep::plot::{self, PANEL_HEIGHT, WIDTH, default_views};
use beamsep::presets;

#[test]
fn readme_figures_match_what_plot_draws() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("docs/figures");
    let update = std::env::var_os("BEAMSEP_UPDATE_README").is_some();
    let mut drifted = Vec::new();
    for preset in presets::built_in()
        .iter()
        .filter(|p| p.name.starts_with("fig"))
    {
        let views = default_views(&preset.scenario, &preset.view);
        let data = plot::compute(&preset.scenario, &preset.view, &views).expect("the preset runs");
        let svg = plot::render(
            &preset.scenario,
            &views,
            &data,
            WIDTH,
            PANEL_HEIGHT * views.len() as u32,
        )
        .expect("the figure renders");
        roxmltree::Document::parse(&svg).expect("the figure is well-formed XML");
        let path = dir.join(format!("{}.svg", preset.name));
        if std::fs::read_to_string(&path).ok().as_deref() == Some(svg.as_str()) {
            continue;
        }
        if update {
            std::fs::create_dir_all(&dir).expect("docs/figures can be made");
            std::fs::write(&path, svg).expect("docs/figures is writable");
        } else {
            drifted.push(preset.name.clone());
        }
    }
    assert!(
        drifted.is_empty(),
        "docs/figures/{{{}}}.svg differ from what `beamsep plot` draws; run \
         `BEAMSEP_UPDATE_README=1 cargo test --test figures` and review the pictures",
        drifted.join(",")
    );
}
