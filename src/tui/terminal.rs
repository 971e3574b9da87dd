//! The real terminal: raw mode and the alternate screen for as long as a [`Session`] lives, restored on every way out
//! (normal exit, error, panic, a signal: see [`crate::interrupt::explorer`]) and while the process is stopped by
//! SIGTSTP, with the mouse reported (clicks and the wheel), and the input thread that turns keys, the mouse, resizes
//! and the clock into messages.

use std::io::{self, stdout};
use std::panic::{self, AssertUnwindSafe, PanicHookInfo, catch_unwind};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::Sender;
use std::thread::{self, JoinHandle};
use std::time::{Duration, Instant};

use ratatui::backend::CrosstermBackend;
use ratatui::crossterm::event::{
    self, DisableMouseCapture, EnableMouseCapture, Event, KeyEventKind, MouseButton, MouseEventKind,
};
use ratatui::crossterm::terminal::{
    EnterAlternateScreen, LeaveAlternateScreen, disable_raw_mode, enable_raw_mode,
};
use ratatui::crossterm::{cursor, execute};
use ratatui::{DefaultTerminal, Terminal};

use super::message::Message;
use super::worker::panic_message;

/// The clock of debouncing and playback.
pub const TICK: Duration = Duration::from_millis(50);

type PanicHook = Box<dyn Fn(&PanicHookInfo<'_>) + Sync + Send + 'static>;

/// The terminal in raw mode on the alternate screen, with a panic hook that restores it.
pub struct Session {
    /// Always there but in [`Session::drop`].
    terminal: Option<DefaultTerminal>,
    previous_hook: Arc<PanicHook>,
    #[cfg(unix)]
    job_control: JobControl,
}

/// SIGTSTP and SIGCONT, seen by the event loop through [`Session::follow_job_control`]. In raw mode Ctrl-Z is a key, so
/// a SIGTSTP comes from outside (`kill -TSTP`) or is raised for that key ([`Session::suspend`]); left to its default action it would stop the process with the terminal
/// in raw mode on the alternate screen, the mouse reported, under the shell that takes it back.
#[cfg(unix)]
struct JobControl {
    stop: Arc<AtomicBool>,
    continued: Arc<AtomicBool>,
    registered: Vec<signal_hook::SigId>,
}

#[cfg(unix)]
impl JobControl {
    /// Watches SIGTSTP (unless it was ignored when the process started: it stays so) and SIGCONT.
    fn watch() -> io::Result<JobControl> {
        use signal_hook::consts::{SIGCONT, SIGTSTP};
        let stop = Arc::new(AtomicBool::new(false));
        let continued = Arc::new(AtomicBool::new(false));
        let mut registered = vec![signal_hook::flag::register(SIGCONT, continued.clone())?];
        if !crate::interrupt::is_ignored(SIGTSTP) {
            registered.push(signal_hook::flag::register(SIGTSTP, stop.clone())?);
        }
        Ok(JobControl {
            stop,
            continued,
            registered,
        })
    }
}

#[cfg(unix)]
impl Drop for JobControl {
    fn drop(&mut self) {
        for id in self.registered.drain(..) {
            signal_hook::low_level::unregister(id);
        }
    }
}

impl Session {
    /// Enters raw mode and the alternate screen. A panic on this (the UI) thread restores the terminal before its
    /// message is printed; a panic on another thread is caught there and shown in the explorer (printing it would
    /// scribble over the screen), so the hook leaves the terminal alone.
    pub fn start() -> io::Result<Session> {
        let previous_hook: Arc<PanicHook> = Arc::new(panic::take_hook());
        let ui_thread = thread::current().id();
        let chained = previous_hook.clone();
        panic::set_hook(Box::new(move |info| {
            if thread::current().id() == ui_thread {
                restore();
                chained(info);
            }
        }));
        let started = enter().and_then(|()| Terminal::new(CrosstermBackend::new(stdout())));
        #[cfg(unix)]
        let started = started.and_then(|terminal| Ok((terminal, JobControl::watch()?)));
        match started {
            #[cfg(unix)]
            Ok((terminal, job_control)) => Ok(Session {
                terminal: Some(terminal),
                previous_hook,
                job_control,
            }),
            #[cfg(not(unix))]
            Ok(terminal) => Ok(Session {
                terminal: Some(terminal),
                previous_hook,
            }),
            Err(e) => {
                reinstate(&previous_hook);
                restore();
                Err(e)
            }
        }
    }

    pub fn terminal(&mut self) -> &mut DefaultTerminal {
        self.terminal
            .as_mut()
            .expect("taken only when the session ends")
    }

    /// After a SIGTSTP: gives the terminal back as quitting does, stops the process as the signal would have, and once
    /// continued takes the terminal again. After a SIGCONT alone (the process was stopped by SIGSTOP, which cannot be
    /// caught, and the shell may have changed the terminal meanwhile): takes the terminal again. Either way the next
    /// frame is drawn whole, over whatever the screen shows now. Returns whether it did either.
    pub fn follow_job_control(&mut self) -> io::Result<bool> {
        #[cfg(unix)]
        {
            let stop = self.job_control.stop.swap(false, Ordering::Relaxed);
            if stop {
                restore();
                // Raises SIGSTOP; returns when the process is continued.
                signal_hook::low_level::emulate_default_handler(signal_hook::consts::SIGTSTP)?;
            }
            if self.job_control.continued.swap(false, Ordering::Relaxed) || stop {
                // crossterm skips enabling raw mode when it believes it on: give it the mode it saved first.
                disable_raw_mode()?;
                enter()?;
                // Terminal::clear would ask the terminal where its cursor is, which a terminal may not answer; a
                // resize to its size now (it may have changed meanwhile) clears it all the same.
                let terminal = self.terminal();
                let size = terminal.size()?;
                terminal.resize(ratatui::layout::Rect::new(0, 0, size.width, size.height))?;
                return Ok(true);
            }
        }
        Ok(false)
    }

    /// Ctrl-Z, which in raw mode is a key: raises SIGTSTP, so that the stop is the one [`Session::follow_job_control`]
    /// makes of a SIGTSTP from outside (the terminal given back, taken again on SIGCONT), or nothing where SIGTSTP
    /// was ignored when the process started (no job control to continue it).
    pub fn suspend(&mut self) -> io::Result<()> {
        #[cfg(unix)]
        signal_hook::low_level::raise(signal_hook::consts::SIGTSTP)?;
        self.follow_job_control().map(drop)
    }
}

impl Drop for Session {
    fn drop(&mut self) {
        restore();
        // ratatui's Terminal, dropped with the cursor hidden, shows it and prints with eprintln! if that fails, which
        // panics when stderr is gone too (a terminal that hung up): the cursor is shown above if it can be, and a
        // terminal that cannot take it is forgotten rather than dropped (the session ends with the explorer).
        if let Some(mut terminal) = self.terminal.take()
            && terminal.show_cursor().is_err()
        {
            std::mem::forget(terminal);
        }
        if !thread::panicking() {
            reinstate(&self.previous_hook);
        }
    }
}

/// Puts back the panic hook that was there before the session.
fn reinstate(previous: &Arc<PanicHook>) {
    let previous = previous.clone();
    drop(panic::take_hook());
    panic::set_hook(Box::new(move |info| previous(info)));
}

/// Enters raw mode and the alternate screen and starts the mouse reports: what [`restore`] undoes.
fn enter() -> io::Result<()> {
    enable_raw_mode()?;
    execute!(stdout(), EnterAlternateScreen, EnableMouseCapture)
}

/// Stops the mouse reports, leaves raw mode and the alternate screen and shows the cursor; harmless when already done.
/// The one place that knows how to give the terminal back: a session's end, a panic, a stop and a signal all use it.
pub fn restore() {
    let _ = disable_raw_mode();
    let _ = execute!(
        stdout(),
        DisableMouseCapture,
        LeaveAlternateScreen,
        cursor::Show
    );
}

/// Starts the input thread: key presses, resizes and a [`TICK`] into `sender` until `stop` is set or the explorer
/// hangs up. A failure or a panic there ends the explorer with [`Message::InputFailed`].
pub fn spawn_input(sender: Sender<Message>, stop: Arc<AtomicBool>) -> io::Result<JoinHandle<()>> {
    thread::Builder::new()
        .name("beamsep-input".into())
        .spawn(move || {
            let failure = match catch_unwind(AssertUnwindSafe(|| read_input(&sender, &stop))) {
                Ok(Ok(())) => None,
                Ok(Err(e)) => Some(format!("reading the terminal failed: {e}")),
                Err(payload) => Some(format!(
                    "the input thread panicked: {}",
                    panic_message(payload.as_ref())
                )),
            };
            if let Some(message) = failure {
                let _ = sender.send(Message::InputFailed(message));
            }
        })
}

fn read_input(sender: &Sender<Message>, stop: &AtomicBool) -> io::Result<()> {
    let mut next_tick = Instant::now() + TICK;
    while !stop.load(Ordering::Relaxed) {
        let timeout = next_tick.saturating_duration_since(Instant::now());
        if event::poll(timeout)? {
            let message = match event::read()? {
                Event::Key(key) if key.kind != KeyEventKind::Release => Some(Message::Key(key)),
                Event::Resize(width, height) => Some(Message::Resize(width, height)),
                // Clicks and the wheel; moves and drags would only flood the channel.
                Event::Mouse(mouse)
                    if matches!(
                        mouse.kind,
                        MouseEventKind::Down(MouseButton::Left)
                            | MouseEventKind::ScrollUp
                            | MouseEventKind::ScrollDown
                    ) =>
                {
                    Some(Message::Mouse(mouse))
                }
                _ => None,
            };
            if let Some(message) = message
                && sender.send(message).is_err()
            {
                return Ok(());
            }
        }
        let now = Instant::now();
        if now >= next_tick {
            if sender.send(Message::Tick).is_err() {
                return Ok(());
            }
            next_tick += TICK;
            if next_tick <= now {
                next_tick = now + TICK;
            }
        }
    }
    Ok(())
}
