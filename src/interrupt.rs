//! What an interrupt does to a command of the command line: Ctrl-C (SIGINT), SIGTERM, or SIGHUP when the terminal
//! closes. The command stops at once, removes the temporary file of its `--output` (so an existing target is as it
//! was and no `.beamsep-*.tmp` is left), says on stderr what was kept, and ends by the same signal, with its default
//! action: the shell then reports 128 + its number (130 for Ctrl-C, 143 for SIGTERM), and a shell loop or script
//! running the command stops too, which it would not for a plain `exit(130)` (a shell takes that to mean the command
//! handled the Ctrl-C itself).
//!
//! A thread waits for the signals ([`install`]). While the main thread runs a computation that checks the core's
//! cancel flag ([`cancellable`]: a run, a sweep), the thread sets the flag and the command ends itself as soon as the
//! computation returns, its progress bar cleared; anywhere else, or at a second signal, the thread ends the process
//! itself. Both remove the temporary file first. One lock orders that against the rename of the temporary file into
//! place ([`Tracked::rename`]), so the target is either as it was or whole, and the message says which.
//!
//! The explorer installs none of this: in raw mode Ctrl-C is a key, and its own quit restores the terminal.

use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicBool;
use std::sync::{Mutex, MutexGuard, PoisonError};

/// The cancel flag handed to the core while [`cancellable`] work runs; set by the first signal.
static CANCEL: AtomicBool = AtomicBool::new(false);

static STATE: Mutex<State> = Mutex::new(State {
    signal: None,
    cancellable: false,
    target: None,
    temporary: None,
    written: false,
});

/// What the process must know when a signal ends it.
struct State {
    /// The first signal received.
    signal: Option<i32>,
    /// Whether the main thread runs [`cancellable`] work, which sees [`CANCEL`] and returns.
    cancellable: bool,
    /// The output file as the user named it.
    target: Option<PathBuf>,
    /// The temporary file beside it, until it is renamed into place or removed.
    temporary: Option<PathBuf>,
    /// Whether the temporary file took the target's name.
    written: bool,
}

fn state() -> MutexGuard<'static, State> {
    STATE.lock().unwrap_or_else(PoisonError::into_inner)
}

/// The error a [`cancellable`] computation returns when a signal stopped it; [`end_if_interrupted`] then ends the
/// process.
#[derive(Debug, thiserror::Error)]
#[error("interrupted")]
pub struct Interrupted;

/// Starts waiting for SIGINT, SIGTERM and SIGHUP, those not ignored (from here on they no longer end the process by
/// themselves). On other systems than Unix it does nothing, and a Ctrl-C ends the process as it would.
pub fn install() -> std::io::Result<()> {
    #[cfg(unix)]
    {
        use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
        use std::sync::atomic::Ordering;
        // A signal ignored when the process started stays ignored: `nohup` ignores SIGHUP, a shell SIGINT for a
        // command it starts in the background.
        let watched = [SIGINT, SIGTERM, SIGHUP]
            .into_iter()
            .filter(|&s| !is_ignored(s));
        let mut signals = signal_hook::iterator::Signals::new(watched)?;
        std::thread::Builder::new()
            .name("beamsep-signals".into())
            .spawn(move || {
                for signal in signals.forever() {
                    CANCEL.store(true, Ordering::Relaxed);
                    let mut state = state();
                    let first = state.signal.is_none();
                    let signal = *state.signal.get_or_insert(signal);
                    // The main thread sees the flag and ends the command itself; a second signal does not wait.
                    if !(first && state.cancellable) {
                        end(&mut state, signal);
                    }
                }
            })?;
    }
    Ok(())
}

/// Whether `signal` is ignored (`SIG_IGN`) in this process.
#[cfg(unix)]
fn is_ignored(signal: i32) -> bool {
    let mut action = std::mem::MaybeUninit::<libc::sigaction>::uninit();
    // SAFETY: a null new action only reads the current one into `action`, which sigaction fills on success.
    let read = unsafe { libc::sigaction(signal, std::ptr::null(), action.as_mut_ptr()) };
    // SAFETY: filled, as sigaction succeeded.
    read == 0 && unsafe { action.assume_init() }.sa_sigaction == libc::SIG_IGN
}

/// Runs `work` with the cancel flag the first signal sets, and says [`Interrupted`] if a signal came meanwhile, even
/// if `work` finished: the caller then only cleans up (clears its progress bar) and returns the error.
pub fn cancellable<T, E>(work: impl FnOnce(&AtomicBool) -> Result<T, E>) -> anyhow::Result<T>
where
    anyhow::Error: From<E>,
{
    state().cancellable = true;
    let result = work(&CANCEL);
    let mut state = state();
    state.cancellable = false;
    if state.signal.is_some() {
        return Err(Interrupted.into());
    }
    Ok(result?)
}

/// Ends the process by the signal received, if one was: called by `main` when the command has returned.
pub fn end_if_interrupted() {
    let mut state = state();
    if let Some(signal) = state.signal {
        end(&mut state, signal);
    }
}

/// Removes the temporary file, says what was kept, and ends the process by `signal`, holding the lock, so that no
/// rename follows.
fn end(state: &mut State, signal: i32) -> ! {
    use std::io::Write;
    if let Some(temporary) = state.temporary.take() {
        let _ = std::fs::remove_file(temporary);
    }
    #[cfg(unix)]
    let name = signal_hook::low_level::signal_name(signal).unwrap_or("a signal");
    #[cfg(not(unix))]
    let name = "a signal";
    // stderr may be gone (SIGHUP from a closed terminal): nothing to do about that.
    let _ = writeln!(std::io::stderr(), "interrupted by {name}{}", kept(state));
    #[cfg(unix)]
    let _ = signal_hook::low_level::emulate_default_handler(signal);
    std::process::exit(128 + signal)
}

/// What the output is after an interrupt, for the message; nothing to say of standard output, which the reader
/// has had as far as it came.
fn kept(state: &State) -> String {
    match &state.target {
        None => String::new(),
        Some(target) if state.written => {
            format!(": {} was already written in full", target.display())
        }
        Some(target) if target.exists() => {
            format!(": nothing written, {} is as it was", target.display())
        }
        Some(target) => format!(": nothing written to {}", target.display()),
    }
}

/// A temporary file that the process removes if a signal ends it before [`Tracked::rename`]; dropped, it is removed
/// and forgotten under the same lock.
pub struct Tracked<T: AsRef<Path>>(Option<T>);

/// Makes the temporary file of the output `target` with `create`, under the lock, so that a signal finds it named.
pub fn track<T: AsRef<Path>>(
    target: &Path,
    create: impl FnOnce() -> std::io::Result<T>,
) -> std::io::Result<Tracked<T>> {
    let mut state = state();
    let file = create()?;
    state.target = Some(target.to_path_buf());
    state.temporary = Some(file.as_ref().to_path_buf());
    state.written = false;
    Ok(Tracked(Some(file)))
}

impl<T: AsRef<Path>> Tracked<T> {
    pub fn get(&self) -> &T {
        self.0.as_ref().expect("held until renamed or dropped")
    }

    /// Renames the file into place with `rename`, under the lock: a signal then either came before (the process
    /// ended, the target as it was) or finds the target written. `rename` drops the file if it fails, so that it is
    /// removed under the lock too.
    pub fn rename<R>(mut self, rename: impl FnOnce(T) -> std::io::Result<R>) -> std::io::Result<R> {
        let mut state = state();
        let file = self.0.take().expect("held until renamed or dropped");
        let result = rename(file);
        state.temporary = None;
        state.written = result.is_ok();
        result
    }
}

impl<T: AsRef<Path>> Drop for Tracked<T> {
    fn drop(&mut self) {
        if let Some(file) = self.0.take() {
            let mut state = state();
            drop(file);
            state.temporary = None;
        }
    }
}
