//! The terminal explorer: parameter forms, a background solver and live charts, in the Elm shape: the state
//! ([`app`]), everything that can happen ([`message`]), the one function that changes the state ([`update`]) and the
//! view, a pure function of the state ([`view`]). Solver jobs run on worker threads ([`worker`]) and report through the
//! channel the input thread feeds ([`terminal`], [`runtime`]); every key is in one table ([`keys`]).

pub mod app;
pub mod form;
pub mod glyphs;
pub mod keys;
pub mod line_edit;
pub mod message;
pub mod runtime;
pub mod shown;
pub mod terminal;
pub mod update;
pub mod view;
pub mod worker;

use std::io::IsTerminal;
use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

use anyhow::Context;

use beamsep_core::output::SavedSweep;
use beamsep_core::scenario::Scenario;

use crate::view_section::View;

pub use glyphs::MarkerSet;

use app::{App, AppConfig};
use runtime::Runtime;

/// How the command line opens the explorer.
#[derive(Clone, Debug)]
pub struct ExplorerOptions {
    pub marker: MarkerSet,
    /// `--presets-dir`: listed by the preset picker, and where saves go (else the current directory).
    pub presets_dir: Option<PathBuf>,
    /// The text of the preset the scenario was loaded from, if any (a save keeps its comments).
    pub original: Option<String>,
    /// A sweep saved as JSON (`--sweep FILE`: the file's name, what it holds), shown on the map without running it;
    /// the scenario is its own.
    pub saved_sweep: Option<(String, SavedSweep)>,
}

/// Whether to use colours: not when NO_COLOR is set to anything but the empty string (no-color.org).
pub fn color_enabled() -> bool {
    std::env::var_os("NO_COLOR").is_none_or(|value| value.is_empty())
}

/// Faults the explorer can be told to suffer, so that a test in a real terminal can check that the terminal is
/// restored after a panic on the UI thread and that a worker's panic is shown, not fatal: `BEAMSEP_FAULT=ui-panic`
/// panics after the first frame, `BEAMSEP_FAULT=worker-panic` in every solver job.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Fault {
    UiPanic,
    WorkerPanic,
}

/// Whether the environment asks for `fault` (read once).
pub fn fault_injected(fault: Fault) -> bool {
    static FAULT: std::sync::OnceLock<Option<Fault>> = std::sync::OnceLock::new();
    *FAULT.get_or_init(|| match std::env::var("BEAMSEP_FAULT").as_deref() {
        Ok("ui-panic") => Some(Fault::UiPanic),
        Ok("worker-panic") => Some(Fault::WorkerPanic),
        _ => None,
    }) == Some(fault)
}

/// How long the explorer waits for the SIGHUP of a terminal that hung up (see [`run_explorer`]); the kernel sends it
/// at once, so this is only ever reached if the signal is ignored (`nohup`).
const HANGUP_GRACE: Duration = Duration::from_secs(1);

/// Opens the explorer on a scenario and runs it until the user quits or a signal comes. The terminal is restored
/// however it ends; after a signal the caller ends the process by it ([`crate::interrupt::end_if_interrupted`]).
pub fn run_explorer(
    scenario: Scenario,
    view: View,
    options: ExplorerOptions,
) -> anyhow::Result<()> {
    let mut app = App::new(
        scenario,
        view,
        AppConfig {
            marker: options.marker,
            color: color_enabled(),
            presets_dir: options.presets_dir,
        },
    );
    app.original = options.original;
    if let Some((source, saved)) = options.saved_sweep {
        update::show_saved_sweep(&mut app, saved, &source).map_err(anyhow::Error::msg)?;
    }
    // Before the session, so that a signal while the terminal is being set up is left to the event loop too.
    let explorer = crate::interrupt::explorer(terminal::restore);
    let mut session =
        terminal::Session::start().context("cannot open the terminal for the explorer")?;
    let mut runtime = Runtime::new(app);
    let stop = Arc::new(AtomicBool::new(false));
    let input = terminal::spawn_input(runtime.sender(), stop.clone())
        .context("cannot start the input thread")?;
    let result = runtime.run(&mut session);
    let fatal = runtime.app.fatal.take();
    // A terminal that hangs up (its window closed, an SSH connection dropped) fails the explorer's next write or read
    // a moment before the kernel's SIGHUP reaches the signal handler, which may wait for a thread to be scheduled:
    // give it that moment, so that the explorer ends by the signal, as after `kill -HUP`, not with an error nobody
    // can read. A hung-up terminal is no longer one (isatty fails).
    if (result.is_err() || fatal.is_some()) && !std::io::stdout().is_terminal() {
        crate::interrupt::wait_for_signal(HANGUP_GRACE);
    }
    stop.store(true, Ordering::Relaxed);
    // After a signal the process ends by it as soon as the terminal is restored, taking the input thread with it: it
    // is not waited for, as after a hangup crossterm's read of the dead terminal may never return. The workers are
    // never waited for (dropping the runtime cancels their jobs).
    if !crate::interrupt::received() {
        let _ = input.join();
    }
    drop(runtime);
    drop(session);
    drop(explorer);
    result?;
    match fatal {
        Some(message) => Err(anyhow::anyhow!(message)),
        None => Ok(()),
    }
}

/// One frame as plain text, exactly what the explorer draws at that size after the runs it needs have finished
/// (synchronously): the main run, the comparison run if view.compare, the sweep if the view is the map.
pub fn render_frame(
    scenario: &Scenario,
    view: &View,
    width: u16,
    height: u16,
    marker: MarkerSet,
) -> anyhow::Result<String> {
    render_frame_with_sweep(scenario, view, width, height, marker, None)
}

/// [`render_frame`] with the map's sweep read from a file instead of run (`beamsep render --sweep FILE`).
pub fn render_frame_with_sweep(
    scenario: &Scenario,
    view: &View,
    width: u16,
    height: u16,
    marker: MarkerSet,
    saved: Option<(String, SavedSweep)>,
) -> anyhow::Result<String> {
    let mut app = App::new(scenario.clone(), view.clone(), AppConfig::plain(marker));
    if let Some((source, saved)) = saved {
        update::show_saved_sweep(&mut app, saved, &source).map_err(anyhow::Error::msg)?;
    }
    runtime::settle(&mut app);
    Ok(view::render_text(&app, width, height))
}
