//! The presets built into the binary: the same as the files of `presets/`, each one loads and runs.

use std::path::PathBuf;

use beamsep::presets::{self, PresetSource};
use beamsep_core::simulation::{RunOptions, simulate};

/// (stem, text) of every `.toml` file in the repository's `presets/`, sorted by name.
fn preset_files() -> Vec<(String, String)> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("presets");
    let mut files: Vec<(String, String)> = std::fs::read_dir(&dir)
        .expect("the presets folder")
        .map(|entry| entry.expect("a folder entry").path())
        .filter(|path| path.extension().is_some_and(|x| x == "toml"))
        .map(|path| {
            let stem = path.file_stem().unwrap().to_string_lossy().into_owned();
            let text = std::fs::read_to_string(&path).expect("a readable preset");
            (stem, text)
        })
        .collect();
    files.sort();
    files
}

#[test]
fn every_file_in_presets_is_built_in_unchanged() {
    let files = preset_files();
    assert!(
        files.iter().any(|(stem, _)| stem == "fig11"),
        "the figure presets are in presets/"
    );
    for (stem, text) in &files {
        assert_eq!(
            presets::built_in_text(stem),
            Some(text.as_str()),
            "presets/{stem}.toml is not built in, or the built-in copy differs (add it to BUILT_IN in src/presets.rs)"
        );
    }
    let built_in: Vec<String> = presets::built_in().into_iter().map(|p| p.name).collect();
    let stems: Vec<String> = files.into_iter().map(|(stem, _)| stem).collect();
    assert_eq!(
        built_in, stems,
        "every built-in preset loads, in file-name order, and none lacks its file"
    );
}

#[test]
fn every_built_in_preset_names_itself_and_says_what_it_shows() {
    for preset in presets::built_in() {
        assert_eq!(preset.source, PresetSource::BuiltIn);
        assert_eq!(
            preset.scenario.name, preset.name,
            "the name field of {}.toml",
            preset.name
        );
        let description = &preset.description;
        assert!(
            !description.is_empty() && !description.contains('\n'),
            "{}: {description:?}",
            preset.name
        );
    }
}

#[test]
fn every_built_in_preset_runs_with_finite_results() {
    for preset in presets::built_in() {
        let run = simulate(
            &preset.scenario,
            &RunOptions {
                samples: 101,
                cancel: None,
                ..RunOptions::default()
            },
        )
        .unwrap_or_else(|e| panic!("{}: {e}", preset.name));
        assert!(run.complete, "{}: {:?}", preset.name, run.warnings);
        let s = &run.series;
        let values = [
            &s.t,
            &s.xi,
            &s.w_load,
            &s.u,
            &s.z,
            &s.contact_force,
            &s.w_midspan,
        ];
        assert!(
            values
                .iter()
                .all(|v| v.len() == 101 && v.iter().all(|x| x.is_finite())),
            "{}",
            preset.name
        );
        let m = &run.summary;
        let extremes = [
            m.max_contact_force,
            m.min_contact_force,
            m.min_w_load,
            m.max_abs_w_midspan,
        ];
        assert!(
            extremes.iter().all(|x| x.is_finite()),
            "{}: {m:?}",
            preset.name
        );
    }
}

#[test]
fn load_finds_a_built_in_preset_by_name() {
    let scenario = presets::load("fig05").expect("the built-in fig05");
    assert_eq!(scenario.name, "fig05");
    assert_eq!(
        presets::load("fig05.toml").expect("the built-in fig05"),
        scenario
    );
}
