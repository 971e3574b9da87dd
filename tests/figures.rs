//! The figures: `docs/figures/NAME.svg` for every figure preset, exactly as `beamsep plot --preset NAME --output
//! NAME.svg` draws it (the paper's layout, the default size), made by `beamsep::docgen::figures`. The test fails when a
//! file drifts from the program, e.g. after a change of the physics or of the renderer; then `cargo run --example
//! regenerate-docs` writes them anew (review the pictures before committing).

use std::path::Path;

use beamsep::docgen;

#[test]
fn figures_match_what_plot_draws() {
    let figures = docgen::figures();
    assert!(!figures.is_empty(), "the figure presets have figures");
    for (name, svg) in &figures {
        roxmltree::Document::parse(svg)
            .unwrap_or_else(|e| panic!("{name} is well-formed XML: {e}"));
    }
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    if let Err(why) = docgen::check_figures(root, &figures) {
        panic!("{why}");
    }
}
