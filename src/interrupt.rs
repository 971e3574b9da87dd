//! What an interrupt does to a command of the command line: Ctrl-C (SIGINT), SIGTERM, or SIGHUP when the terminal
//! closes. The command stops at once, removes the temporary file of its `--output` (so an existing target is as it
//! was and no `.beamsep-*.tmp` is left), says on stderr what was kept, and ends by the same signal, with its default
//! action: the shell then reports 128 + its number (130 for Ctrl-C, 143 for SIGTERM), and a shell loop or script
//! running the command stops too, which it would not for a plain `exit(130)` (a shell takes that to mean the command
//! handled the Ctrl-C itself).
//!
//! A thread waits for the signals ([`install`]). While the main thread runs a computation that checks the core's
//! cancel flag ([`cancellable`]: a run, a sweep), the thread sets the flag and the command ends itself as soon as the
//! computation returns, its progress bar cleared; if it has not returned within [`CANCEL_GRACE`] (a loop that does not
//! look at the flag), anywhere else, or at a second signal, the thread ends the process itself. Both remove the temporary file first. One lock orders that against the rename of the temporary file into
//! place ([`Tracked::rename`]), so the target is either as it was or whole, and the message says which.
//!
//! The explorer ([`explorer`]) is the third case: in raw mode Ctrl-C is a key, so a signal comes from outside (`kill`,
//! a closed terminal or SSH connection sends SIGHUP). Its event loop sees [`received`] and ends as its own quit does,
//! the terminal restored on the UI thread; then `main` ends the process by the signal. That wait is bounded
//! ([`EXPLORER_GRACE`]), and a second signal does not wait.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Mutex, MutexGuard, PoisonError, mpsc};
use std::time::Duration;

/// The cancel flag handed to the core while [`cancellable`] work runs; set by the first signal.
static CANCEL: AtomicBool = AtomicBool::new(false);

/// The number of the last signal delivered, stored by the signal handler itself, so at once: the signals' thread
/// takes a moment to wake, and a command that ends because of the signal (the explorer's terminal hung up, its next
/// write fails) may return in between.
static DELIVERED: AtomicUsize = AtomicUsize::new(0);

static STATE: Mutex<State> = Mutex::new(State {
    signal: None,
    cancellable: false,
    explorer: None,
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
    /// While the explorer runs, how to restore the terminal if the process must end without its UI thread.
    explorer: Option<fn()>,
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
        // A signal ignored when the process started stays ignored: `nohup` ignores SIGHUP, a shell SIGINT for a
        // command it starts in the background.
        let watched: Vec<i32> = [SIGINT, SIGTERM, SIGHUP]
            .into_iter()
            .filter(|&s| !is_ignored(s))
            .collect();
        for &signal in &watched {
            let number = usize::try_from(signal).expect("signal numbers are positive");
            signal_hook::flag::register_usize(signal, &DELIVERED, number)?;
        }
        let mut signals = signal_hook::iterator::Signals::new(watched)?;
        std::thread::Builder::new()
            .name("beamsep-signals".into())
            .spawn(move || {
                for signal in signals.forever() {
                    CANCEL.store(true, Ordering::Relaxed);
                    let mut state = state();
                    let first = state.signal.is_none();
                    let signal = *state.signal.get_or_insert(signal);
                    // The main thread (a cancellable computation, the explorer's UI thread) sees the flag and ends the
                    // command itself; a second signal does not wait.
                    if !first || !(state.cancellable || state.explorer.is_some()) {
                        end(&mut state, signal);
                    }
                    // The first signal during cancellable work or the explorer is left to the main thread, for a
                    // bounded time: a loop that does not look at the flag (a parse, a search) is ended from here.
                    let grace = if state.explorer.is_some() {
                        EXPLORER_GRACE
                    } else {
                        CANCEL_GRACE
                    };
                    drop(state);
                    end_after_grace(signal, grace);
                }
            })?;
    }
    Ok(())
}

/// Whether `signal` is ignored (`SIG_IGN`) in this process.
#[cfg(unix)]
pub(crate) fn is_ignored(signal: i32) -> bool {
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

/// Whether a signal came: the explorer's event loop polls this.
pub fn received() -> bool {
    delivered().is_some()
}

/// Waits at most `limit` for a signal to come.
pub fn wait_for_signal(limit: Duration) {
    let start = std::time::Instant::now();
    while !received() && start.elapsed() < limit {
        std::thread::sleep(Duration::from_millis(5));
    }
}

fn delivered() -> Option<i32> {
    i32::try_from(DELIVERED.load(Ordering::SeqCst))
        .ok()
        .filter(|&signal| signal != 0)
}

/// How long the explorer's UI thread has, after the first signal, to restore the terminal and return before the
/// process ends without it. It needs one turn of its loop (a message or
/// [`FRAME_INTERVAL`](crate::tui::runtime::FRAME_INTERVAL), and a frame: milliseconds); more means it is stuck, most
/// likely writing a frame to a terminal that no longer reads (a frozen SSH connection fills the output buffer), and
/// waiting longer would not help.
pub const EXPLORER_GRACE: Duration = Duration::from_secs(2);

/// How long [`end`] waits for the explorer's terminal to be restored (and its message written) from another thread
/// than the UI thread: those writes may block as the UI thread's did.
const RESTORE_GRACE: Duration = Duration::from_millis(500);

/// Marks the explorer running until dropped: the first signal is left to its event loop (it polls [`received`]),
/// which ends as the explorer's own quit does, the terminal restored on the UI thread, so that no escape sequence
/// of the restore lands inside a frame being written and a preset save or an export (done on the UI thread)
/// finishes first, leaving no temporary file. If the process must end without the UI thread (a second signal, or
/// [`EXPLORER_GRACE`] passed), `restore` restores the terminal first. Drop it once the terminal is restored.
pub fn explorer(restore: fn()) -> Explorer {
    state().explorer = Some(restore);
    Explorer(())
}

/// The explorer running, see [`explorer`].
pub struct Explorer(());

impl Drop for Explorer {
    fn drop(&mut self) {
        let mut state = state();
        state.explorer = None;
        // A preset saved in the explorer is no output of a command: the message says nothing of it.
        state.target = None;
        state.written = false;
    }
}

/// How long cancellable work has, after the first signal, to see the cancel flag and return before the process
/// ends without it. A run checks the flag every step and a sweep every run, so they return in milliseconds, their
/// progress bar cleared; what runs longer is a loop that does not check it, and the command must still end within a
/// second of the signal.
pub const CANCEL_GRACE: Duration = Duration::from_millis(500);

/// Gives the main thread (the explorer's UI thread, or a command in cancellable work) `grace` to return (then `main`
/// ends the process by `signal`), and ends it here if it has not. On a thread of its own, so that the signals' thread
/// still ends the process at once at a second signal.
#[cfg(unix)]
fn end_after_grace(signal: i32, grace: Duration) {
    let spawned = std::thread::Builder::new()
        .name("beamsep-grace".into())
        .spawn(move || {
            std::thread::sleep(grace);
            end(&mut state(), signal);
        });
    if spawned.is_err() {
        end(&mut state(), signal);
    }
}

/// Ends the process by the signal received, if one was: called by `main` when the command has returned.
pub fn end_if_interrupted() {
    let mut state = state();
    if let Some(signal) = state.signal.or_else(delivered) {
        end(&mut state, signal);
    }
}

/// Removes the temporary file, says what was kept, and ends the process by `signal`, holding the lock, so that no
/// rename follows.
fn end(state: &mut State, signal: i32) -> ! {
    if let Some(temporary) = state.temporary.take() {
        let _ = std::fs::remove_file(temporary);
    }
    #[cfg(unix)]
    let name = signal_hook::low_level::signal_name(signal).unwrap_or("a signal");
    #[cfg(not(unix))]
    let name = "a signal";
    let message = format!("interrupted by {name}{}", kept(state));
    match state.explorer {
        // The explorer's terminal, which may not be reading: restored and told with a bounded wait.
        Some(restore) => restore_bounded(move || {
            restore();
            say(&message);
        }),
        None => {
            // A progress bar the command had no time to clear is erased first, so the message starts its own line.
            if std::io::IsTerminal::is_terminal(&std::io::stderr()) {
                say_inline("\r\x1b[2K");
            }
            say(&message);
        }
    }
    #[cfg(unix)]
    let _ = signal_hook::low_level::emulate_default_handler(signal);
    std::process::exit(128 + signal)
}

/// Writes the line on stderr, which may be gone (SIGHUP from a closed terminal): nothing to do about that.
fn say(message: &str) {
    use std::io::Write;
    let _ = writeln!(std::io::stderr(), "{message}");
}

fn say_inline(text: &str) {
    use std::io::Write;
    let _ = write!(std::io::stderr(), "{text}");
}

/// Runs `restore` on a thread of its own and waits for it at most [`RESTORE_GRACE`].
fn restore_bounded(restore: impl FnOnce() + Send + 'static) {
    let (done, finished) = mpsc::channel();
    let spawned = std::thread::Builder::new()
        .name("beamsep-restore".into())
        .spawn(move || {
            restore();
            let _ = done.send(());
        });
    if spawned.is_ok() {
        let _ = finished.recv_timeout(RESTORE_GRACE);
    }
}

/// What the output is after an interrupt, for the message; nothing to say of standard output, which the reader
/// has had as far as it came.
fn kept(state: &State) -> String {
    match &state.target {
        None => String::new(),
        // The explorer's last preset save finished: nothing was cut short.
        Some(_) if state.explorer.is_some() && state.written => String::new(),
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

#[cfg(all(test, unix))]
mod tests {
    use super::*;
    use std::io::{BufRead, BufReader, Read};
    use std::os::unix::process::ExitStatusExt;
    use std::process::{Command, Stdio};
    use std::time::Instant;

    /// Set in the process [`cancellable_work_that_never_looks_at_the_flag`] runs in.
    const CHILD: &str = "BEAMSEP_INTERRUPT_TEST_CHILD";

    /// The child process of [`the_first_signal_ends_work_that_never_looks_at_the_flag`]: cancellable work that spins
    /// and never returns, as a parse or a search that does not check the cancel flag would.
    #[test]
    #[ignore = "the child of the_first_signal_ends_work_that_never_looks_at_the_flag, run by it in a process of its own"]
    fn cancellable_work_that_never_looks_at_the_flag() {
        if std::env::var_os(CHILD).is_none() {
            return;
        }
        install().expect("signals watched");
        let _ = cancellable(|_| -> Result<(), Interrupted> {
            println!("working");
            loop {
                std::hint::spin_loop();
            }
        });
    }

    #[test]
    fn the_first_signal_ends_work_that_never_looks_at_the_flag() {
        let mut child = Command::new(std::env::current_exe().expect("the test binary"))
            .args([
                "--exact",
                "interrupt::tests::cancellable_work_that_never_looks_at_the_flag",
                "--ignored",
                "--nocapture",
                "--test-threads=1",
            ])
            .env(CHILD, "1")
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("the child starts");
        let mut lines = BufReader::new(child.stdout.take().expect("piped")).lines();
        assert!(
            lines.any(|line| line.is_ok_and(|l| l.contains("working"))),
            "the child never started its work"
        );
        let pid = libc::pid_t::try_from(child.id()).expect("a pid fits");
        let sent = Instant::now();
        // SAFETY: kill has no memory preconditions; the pid is our own child's.
        assert_eq!(unsafe { libc::kill(pid, libc::SIGTERM) }, 0);
        let status = loop {
            if let Some(status) = child.try_wait().expect("wait") {
                break status;
            }
            if sent.elapsed() > Duration::from_secs(60) {
                let _ = child.kill();
                panic!("the first SIGTERM did not end the work in a minute");
            }
            std::thread::sleep(Duration::from_millis(5));
        };
        let took = sent.elapsed();
        let mut stderr = String::new();
        child
            .stderr
            .take()
            .expect("piped")
            .read_to_string(&mut stderr)
            .expect("stderr");
        assert_eq!(status.signal(), Some(libc::SIGTERM), "{status}: {stderr}");
        assert!(stderr.contains("interrupted by SIGTERM"), "{stderr}");
        // The grace is half a second; the bound is a second from the signal.
        assert!(
            took >= CANCEL_GRACE,
            "ended after {took:?}, before its grace"
        );
        assert!(took < Duration::from_secs(1), "ended only after {took:?}");
    }
}
