//! Everything that can happen to the explorer ([`Message`]) and everything `update` can ask the runtime to do
//! ([`Command`]). Keys, resizes and ticks come from the input thread; results from the worker threads; all of them
//! through one channel.

use std::path::PathBuf;
use std::time::Duration;

use ratatui::crossterm::event::{KeyEvent, MouseEvent};

use beamsep_core::scenario::Scenario;
use beamsep_core::simulation::Run;
use beamsep_core::sweep::SweepProgress;

use crate::presets::{LoadedPreset, PresetSource, SaveError};

pub use crate::presets::PresetEntry;

/// The solver jobs, at most one of each running at a time.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum JobKind {
    /// The scenario as edited.
    Main,
    /// The scenario with the comparison law.
    Compare,
    /// The separation map.
    Sweep,
}

impl JobKind {
    pub fn name(self) -> &'static str {
        match self {
            JobKind::Main => "run",
            JobKind::Compare => "comparison run",
            JobKind::Sweep => "sweep",
        }
    }
}

/// Why a solver job gave no result.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum JobError {
    Cancelled,
    Failed(String),
}

/// A job for the solver threads. `generation` tells a result from a stale one.
#[derive(Clone, Debug, PartialEq)]
pub struct SolverJob {
    pub kind: JobKind,
    pub generation: u64,
    pub scenario: Box<Scenario>,
}

/// Quick file work, done by the runtime on its own thread.
#[derive(Clone, Debug, PartialEq)]
pub enum Task {
    /// The built-in presets and the `.toml` files of the presets folder (if one was given) and the current directory.
    ListPresets {
        dir: Option<PathBuf>,
    },
    LoadPreset {
        name: String,
        source: PresetSource,
    },
    /// Write a preset file (its text made by `update`, so that the state knows what the file now holds).
    SavePreset {
        text: String,
        path: PathBuf,
        overwrite: bool,
    },
    /// Write the files of an export (made by `update`) into `dir`, never over an existing file.
    Export {
        dir: PathBuf,
        export: crate::export::Export,
    },
}

/// What `update` asks the runtime to do.
#[derive(Clone, Debug, PartialEq)]
pub enum Command {
    /// Start a solver job, cancelling the running one of the same kind.
    Solve(SolverJob),
    Cancel(JobKind),
    Io(Task),
}

/// Everything that can happen.
#[derive(Debug)]
pub enum Message {
    Key(KeyEvent),
    /// A click of the left button or a turn of the wheel.
    Mouse(MouseEvent),
    Resize(u16, u16),
    /// Every 50 ms from the input thread: debouncing and playback count these.
    Tick,
    RunFinished {
        kind: JobKind,
        generation: u64,
        result: Result<Box<Run>, JobError>,
        /// How long the solver took.
        elapsed: Duration,
    },
    /// A run's progress: the fraction of its time (t / t_end) it has reached. That is x/L only for one wheel at a
    /// constant speed without `solver.after_exit`.
    RunProgress {
        kind: JobKind,
        generation: u64,
        fraction: f64,
        /// Since the run started.
        elapsed: Duration,
    },
    SweepProgress {
        generation: u64,
        progress: SweepProgress,
        /// Since the sweep started.
        elapsed: Duration,
    },
    SweepFinished {
        generation: u64,
        result: Result<(), JobError>,
        elapsed: Duration,
    },
    /// A worker thread panicked; the panic was caught.
    WorkerFailed {
        kind: JobKind,
        generation: u64,
        message: String,
    },
    PresetsListed(Vec<PresetEntry>),
    PresetLoaded {
        source: PresetSource,
        result: Result<Box<LoadedPreset>, String>,
    },
    Saved {
        path: PathBuf,
        /// What was written (or was to be).
        text: String,
        result: Result<(), SaveError>,
    },
    /// The files of an export were written (their paths), or why not; `left_out` says what the export could not hold.
    Exported {
        result: Result<Vec<PathBuf>, String>,
        left_out: Vec<String>,
    },
    /// The input thread stopped (a terminal error, or a panic): the explorer cannot go on.
    InputFailed(String),
}
