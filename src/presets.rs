//! Presets: the ones built into the binary (the files of `presets/`, so the program replays the paper's figures with
//! no file at hand) and the files of a presets folder chosen by the user.

use std::path::{Path, PathBuf};

use beamsep_core::scenario::{Scenario, ScenarioError};

/// Where a preset came from.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum PresetSource {
    BuiltIn,
    File(PathBuf),
}

/// A preset as listed by `beamsep presets` and the explorer's picker.
#[derive(Clone, Debug, PartialEq)]
pub struct Preset {
    /// The file stem, e.g. `fig03a`, which `--preset` also accepts for a built-in preset.
    pub name: String,
    pub description: String,
    pub source: PresetSource,
    pub scenario: Scenario,
}

/// (file stem, text) of every file in `presets/`, compiled in.
const BUILT_IN: &[(&str, &str)] = &[
    ("default", include_str!("../presets/default.toml")),
    ("fig03a", include_str!("../presets/fig03a.toml")),
    ("fig03b", include_str!("../presets/fig03b.toml")),
    ("fig04", include_str!("../presets/fig04.toml")),
    ("fig05", include_str!("../presets/fig05.toml")),
    ("fig06", include_str!("../presets/fig06.toml")),
    ("fig07", include_str!("../presets/fig07.toml")),
    ("fig08", include_str!("../presets/fig08.toml")),
    ("fig09", include_str!("../presets/fig09.toml")),
    ("fig10", include_str!("../presets/fig10.toml")),
    ("fig11", include_str!("../presets/fig11.toml")),
];

/// The presets built into the binary, in file-name order. They are checked by the tests, so a broken one cannot ship.
pub fn built_in() -> Vec<Preset> {
    BUILT_IN
        .iter()
        .filter_map(|(name, text)| {
            let scenario = Scenario::from_toml(text, &format!("built-in preset {name}")).ok()?;
            Some(Preset {
                name: name.to_string(),
                description: scenario.description.clone(),
                source: PresetSource::BuiltIn,
                scenario,
            })
        })
        .collect()
}

/// The text of a built-in preset by name.
pub fn built_in_text(name: &str) -> Option<&'static str> {
    BUILT_IN
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, text)| *text)
}

/// Why a preset could not be loaded: always names the file, and the line and column of a syntax error.
pub type PresetError = ScenarioError;

/// Reads a preset file; `spec` may also name a built-in preset (`fig03a`) when no such file exists.
pub fn load(spec: &str) -> Result<Scenario, PresetError> {
    let path = Path::new(spec);
    if !path.exists()
        && let Some(text) = built_in_text(spec.trim_end_matches(".toml"))
    {
        return Scenario::from_toml(text, &format!("built-in preset {spec}"));
    }
    load_file(path)
}

/// Reads a preset file from disk.
pub fn load_file(path: &Path) -> Result<Scenario, PresetError> {
    let origin = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| ScenarioError::Read {
        origin: origin.clone(),
        message: e.to_string(),
    })?;
    if text.trim().is_empty() {
        return Err(ScenarioError::Read {
            origin,
            message: "the file is empty (a preset needs at least a name or one section)".into(),
        });
    }
    Scenario::from_toml(&text, &origin)
}

/// The `.toml` files of a folder, each read (or its error), sorted by name. A missing folder lists nothing.
pub fn list_dir(dir: &Path) -> Vec<(PathBuf, Result<Scenario, PresetError>)> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Vec::new();
    };
    let mut paths: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    paths.sort();
    paths
        .into_iter()
        .map(|p| {
            let loaded = load_file(&p);
            (p, loaded)
        })
        .collect()
}

/// Why a preset could not be saved; the old file, if any, is untouched.
#[derive(Debug, thiserror::Error)]
pub enum SaveError {
    #[error("{path} exists; saving over it needs confirmation")]
    Exists { path: String },
    #[error("cannot save {path}: {message}")]
    Io { path: String, message: String },
}

/// Writes a preset atomically: to a temporary file beside the target, then renamed over it. Without `overwrite`, an
/// existing file is never replaced.
pub fn save(scenario: &Scenario, path: &Path, overwrite: bool) -> Result<(), SaveError> {
    let shown = path.display().to_string();
    if path.exists() && !overwrite {
        return Err(SaveError::Exists { path: shown });
    }
    let text = scenario.to_toml();
    crate::atomic_file::write_atomically(path, |out| out.write_all(text.as_bytes())).map_err(
        |e| SaveError::Io {
            path: shown,
            message: e.to_string(),
        },
    )?;
    Ok(())
}
