//! The work behind the explorer: solver jobs on their own threads (never the UI thread), each with a cancel flag the
//! solver checks every step, and quick preset file work. Results go back as [`Message`]s into the channel the input
//! thread feeds. A panic in a job is caught and reported as [`Message::WorkerFailed`].

use std::collections::HashMap;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::Sender;
use std::thread;
use std::time::Instant;

use beamsep_core::simulation::{Progress, RunOptions, SimError, simulate};
use beamsep_core::sweep::SweepPlan;

use crate::presets::{self, PresetSource};

use super::message::{Command, JobError, JobKind, Message, SolverJob, Task};

/// Samples of a run's series: enough for a 200-column chart, as the command line's default.
pub const SAMPLES: usize = 1001;

/// Instants at which the shape view can draw the whole beam. Its playback steps through the series' samples, so the
/// modal coordinates are kept at those same instants and the beam is drawn exactly under the oscillator's marker; that
/// costs SAMPLES × N × 8 bytes (3.2 MB at the 400-mode maximum).
pub const SHAPE_INSTANTS: usize = SAMPLES;

/// Runs one solver job to its end on the calling thread, sending its progress and result.
pub fn solve(job: SolverJob, cancel: &AtomicBool, send: &(dyn Fn(Message) + Sync)) {
    let started = Instant::now();
    let SolverJob {
        kind,
        generation,
        scenario,
    } = job;
    match kind {
        JobKind::Main | JobKind::Compare => {
            let report = |fraction| {
                send(Message::RunProgress {
                    kind,
                    generation,
                    fraction,
                    elapsed: started.elapsed(),
                })
            };
            let options = RunOptions {
                samples: SAMPLES,
                modal_samples: SHAPE_INSTANTS,
                cancel: Some(cancel),
                progress: Some(Progress(&report)),
            };
            let result = simulate(&scenario, &options)
                .map(Box::new)
                .map_err(job_error);
            send(Message::RunFinished {
                kind,
                generation,
                result,
                elapsed: started.elapsed(),
            });
        }
        JobKind::Sweep => {
            let result = SweepPlan::from_scenario(&scenario)
                .map_err(|e| JobError::Failed(e.to_string()))
                .and_then(|plan| {
                    let progress = |progress| {
                        send(Message::SweepProgress {
                            generation,
                            progress,
                            elapsed: started.elapsed(),
                        })
                    };
                    plan.run(&progress, Some(cancel))
                        .map(drop)
                        .map_err(job_error)
                });
            send(Message::SweepFinished {
                generation,
                result,
                elapsed: started.elapsed(),
            });
        }
    }
}

fn job_error(error: SimError) -> JobError {
    match error {
        SimError::Cancelled => JobError::Cancelled,
        other => JobError::Failed(other.to_string()),
    }
}

/// Runs `work` for a job and turns a panic in it into [`Message::WorkerFailed`], so that the explorer shows the error
/// and goes on.
pub fn guarded(
    kind: JobKind,
    generation: u64,
    send: &(dyn Fn(Message) + Sync),
    work: impl FnOnce(),
) {
    let work = || {
        if super::fault_injected(super::Fault::WorkerPanic) {
            panic!("injected by BEAMSEP_FAULT=worker-panic");
        }
        work()
    };
    if let Err(payload) = catch_unwind(AssertUnwindSafe(work)) {
        send(Message::WorkerFailed {
            kind,
            generation,
            message: panic_message(payload.as_ref()),
        });
    }
}

/// The text of a panic's payload.
pub fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "a panic without a message".to_string())
}

/// Does one file task and says how it went.
pub fn perform(task: Task) -> Message {
    match task {
        Task::ListPresets { dir } => Message::PresetsListed(
            presets::catalog(dir.as_deref())
                .into_iter()
                .flat_map(|group| group.entries)
                .collect(),
        ),
        Task::LoadPreset { name, source } => {
            let result = match &source {
                PresetSource::BuiltIn => presets::load_built_in(&name)
                    .map(Box::new)
                    .ok_or_else(|| format!("no built-in preset is named {name}")),
                PresetSource::File(path) => presets::load_file_with_text(path)
                    .map(Box::new)
                    .map_err(|e| e.to_string()),
            };
            Message::PresetLoaded { source, result }
        }
        Task::SavePreset {
            text,
            path,
            overwrite,
        } => {
            let result = presets::save(&text, &path, overwrite);
            Message::Saved { path, text, result }
        }
        Task::Export { dir, export } => Message::Exported {
            result: crate::export::write(&dir, &export),
            left_out: export.left_out,
        },
    }
}

/// Carries out commands: solver jobs on threads of their own, file tasks at once.
pub struct Worker {
    sender: Sender<Message>,
    running: HashMap<JobKind, Arc<AtomicBool>>,
}

impl Worker {
    pub fn new(sender: Sender<Message>) -> Worker {
        Worker {
            sender,
            running: HashMap::new(),
        }
    }

    pub fn execute(&mut self, command: Command) {
        match command {
            Command::Solve(job) => self.spawn(job),
            Command::Cancel(kind) => {
                if let Some(flag) = self.running.get(&kind) {
                    flag.store(true, Ordering::Relaxed);
                }
            }
            Command::Io(task) => {
                let _ = self.sender.send(perform(task));
            }
        }
    }

    /// Starts a job on a new thread; the running job of its kind is cancelled and its result will be stale.
    fn spawn(&mut self, job: SolverJob) {
        let (kind, generation) = (job.kind, job.generation);
        let cancel = Arc::new(AtomicBool::new(false));
        if let Some(previous) = self.running.insert(kind, cancel.clone()) {
            previous.store(true, Ordering::Relaxed);
        }
        let sender = self.sender.clone();
        let spawned = thread::Builder::new()
            .name(format!("beamsep-{}", kind.name().replace(' ', "-")))
            .spawn(move || {
                let send = |message| {
                    let _ = sender.send(message);
                };
                guarded(kind, generation, &send, || solve(job, &cancel, &send));
            });
        if let Err(e) = spawned {
            let _ = self.sender.send(Message::WorkerFailed {
                kind,
                generation,
                message: format!("no thread could be started: {e}"),
            });
        }
    }
}

impl Drop for Worker {
    /// Leaving the explorer stops every job.
    fn drop(&mut self) {
        for flag in self.running.values() {
            flag.store(true, Ordering::Relaxed);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::Mutex;

    #[test]
    fn a_panic_becomes_a_message() {
        let messages = Mutex::new(Vec::new());
        let send = |m| messages.lock().unwrap().push(m);
        guarded(JobKind::Sweep, 7, &send, || panic!("boom at x/L = {}", 0.5));
        let messages = messages.into_inner().unwrap();
        assert!(
            matches!(&messages[..], [Message::WorkerFailed { kind: JobKind::Sweep, generation: 7, message }]
                if message == "boom at x/L = 0.5"),
            "{messages:?}"
        );
    }

    #[test]
    fn a_missing_built_in_preset_is_an_error() {
        let message = perform(Task::LoadPreset {
            name: "nope".into(),
            source: PresetSource::BuiltIn,
        });
        assert!(
            matches!(message, Message::PresetLoaded { result: Err(e), .. } if e.contains("nope"))
        );
    }
}
