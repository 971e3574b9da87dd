//! The explorer under a signal from outside, as over SSH: `kill` (SIGTERM), SIGINT (in raw mode Ctrl-C is a key, so
//! it comes from outside), a SIGHUP sent, and the terminal itself closing (the kernel's SIGHUP). The real binary runs
//! on a pseudo-terminal of its own (its controlling terminal, 80×24); each test waits until it has drawn a frame on the
//! alternate screen, with a long run on a worker thread, then signals it and checks that it ended as its own quit
//! does (the terminal given back: alternate screen left, cursor shown, mouse reports stopped, raw mode off), left
//! nothing in its working directory and ended by the signal itself, so that a shell reports 128 + its number. Also:
//! `nohup`'s ignored SIGHUP stays ignored; SIGTSTP gives the terminal back until SIGCONT, which takes it again (as
//! after SIGSTOP); an explorer stuck writing to a terminal that does not read still ends by the signal.
//!
//! Every wait is bounded and fails with what was seen; nothing is timed.
#![cfg(unix)]

#[path = "common/scratch.rs"]
mod scratch;
use scratch::Scratch;

use std::os::fd::{AsRawFd, FromRawFd, OwnedFd};
use std::os::unix::process::{CommandExt, ExitStatusExt};
use std::process::{Child, Command, ExitStatus, Stdio};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex, PoisonError};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// Far longer than any step takes on a loaded machine; a test that waits this long has failed.
const PATIENCE: Duration = Duration::from_secs(60);

const ENTER_ALTERNATE_SCREEN: &[u8] = b"\x1b[?1049h";
const LEAVE_ALTERNATE_SCREEN: &[u8] = b"\x1b[?1049l";
const SHOW_CURSOR: &[u8] = b"\x1b[?25h";
/// The last of the mouse modes crossterm's DisableMouseCapture turns off (1000: clicks).
const STOP_MOUSE_CLICKS: &[u8] = b"\x1b[?1000l";

/// A run of minutes (120 modes at 8 km/h): a worker is busy with it when the signal comes.
const LONG_RUN: &[&str] = &[
    "tui",
    "--set",
    "beam.modes=120",
    "--set",
    "oscillator.speed_kmh=8",
];

/// Spawning is serialised: a pty's descriptors are made without close-on-exec, and another test's child must not
/// inherit one in between (it would keep the terminal open after the test closes it).
static SPAWNING: Mutex<()> = Mutex::new(());

/// The explorer on a pseudo-terminal: its process, the terminal's master side, and everything it wrote there.
struct Explorer {
    child: Child,
    master: Option<OwnedFd>,
    written: Arc<Mutex<Vec<u8>>>,
    /// Tells the reader to let go of the master side (it only borrows it).
    stop_reading: Arc<AtomicBool>,
    reader: Option<JoinHandle<()>>,
}

/// Whether the test reads what the explorer writes to the terminal.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Reading {
    On,
    /// Never: once the terminal's buffer is full, the explorer's next write blocks, as on a frozen SSH connection.
    Off,
}

/// Reads what the explorer writes to the terminal `master` into `sink`, until the terminal has no writer left (EIO on
/// Linux, end of file elsewhere) or `stop` is set. It polls, so that it can let go of the descriptor when told.
fn read_terminal(master: libc::c_int, sink: &Mutex<Vec<u8>>, stop: &AtomicBool) {
    let mut buffer = [0u8; 4096];
    while !stop.load(Ordering::Relaxed) {
        let mut ready = libc::pollfd {
            fd: master,
            events: libc::POLLIN,
            revents: 0,
        };
        // SAFETY: one pollfd, as given; the descriptor is open until this thread ends (see `stop_reading`).
        match unsafe { libc::poll(&mut ready, 1, 20) } {
            0 => continue,
            -1 if std::io::Error::last_os_error().kind() == std::io::ErrorKind::Interrupted => {
                continue;
            }
            -1 => return,
            _ => {}
        }
        // SAFETY: reads at most the buffer's length into it.
        let n = unsafe { libc::read(master, buffer.as_mut_ptr().cast(), buffer.len()) };
        let Ok(n @ 1..) = usize::try_from(n) else {
            return;
        };
        sink.lock()
            .unwrap_or_else(PoisonError::into_inner)
            .extend_from_slice(&buffer[..n]);
    }
}

fn check(result: libc::c_int, what: &str) {
    assert!(result != -1, "{what}: {}", std::io::Error::last_os_error());
}

impl Explorer {
    /// Starts `program` (the binary, or a shell that execs it) in `dir` on a new 80×24 pseudo-terminal, which becomes
    /// its controlling terminal in a session of its own, as a login over SSH has.
    fn start(dir: &Scratch, program: &mut Command) -> Explorer {
        Explorer::start_on(dir, program, (80, 24), Reading::On)
    }

    /// As [`Explorer::start`] on a terminal of `(columns, rows)`, read or not.
    fn start_on(
        dir: &Scratch,
        program: &mut Command,
        (columns, rows): (u16, u16),
        reading: Reading,
    ) -> Explorer {
        let _spawning = SPAWNING.lock().unwrap_or_else(PoisonError::into_inner);
        let (mut master, mut slave) = (-1, -1);
        let mut size = libc::winsize {
            ws_row: rows,
            ws_col: columns,
            ws_xpixel: 0,
            ws_ypixel: 0,
        };
        // SAFETY: openpty writes two descriptors into the ints given and reads the size (a pointer to mutable on some
        // systems); no name is asked for, nor modes.
        check(
            unsafe {
                libc::openpty(
                    &mut master,
                    &mut slave,
                    std::ptr::null_mut(),
                    std::ptr::null_mut(),
                    &raw mut size,
                )
            },
            "openpty",
        );
        // SAFETY: openpty succeeded: both are open descriptors that nothing else owns.
        let (master, slave) =
            unsafe { (OwnedFd::from_raw_fd(master), OwnedFd::from_raw_fd(slave)) };
        for fd in [&master, &slave] {
            // SAFETY: fcntl on an open descriptor.
            check(
                unsafe { libc::fcntl(fd.as_raw_fd(), libc::F_SETFD, libc::FD_CLOEXEC) },
                "fcntl",
            );
        }
        let stdio = || Stdio::from(slave.try_clone().unwrap());
        program
            .current_dir(dir.path())
            .env_remove("RUST_BACKTRACE")
            .env("TERM", "xterm-256color")
            .stdin(stdio())
            .stdout(stdio())
            .stderr(stdio());
        // SAFETY: only async-signal-safe calls between fork and exec.
        unsafe {
            program.pre_exec(|| {
                // A session of its own, with the terminal (its stdin) as the controlling terminal.
                if libc::setsid() == -1 || libc::ioctl(0, libc::TIOCSCTTY as _, 0) == -1 {
                    return Err(std::io::Error::last_os_error());
                }
                Ok(())
            });
        }
        let child = program.spawn().unwrap();
        // The child's copies are its own now; ours would keep the terminal open.
        drop(slave);
        program
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(Stdio::null());
        let written = Arc::new(Mutex::new(Vec::new()));
        let stop_reading = Arc::new(AtomicBool::new(false));
        let reader = (reading == Reading::On).then(|| {
            let (fd, sink, stop) = (master.as_raw_fd(), written.clone(), stop_reading.clone());
            std::thread::spawn(move || read_terminal(fd, &sink, &stop))
        });
        Explorer {
            child,
            master: Some(master),
            written,
            stop_reading,
            reader,
        }
    }

    fn written(&self) -> Vec<u8> {
        self.written
            .lock()
            .unwrap_or_else(PoisonError::into_inner)
            .clone()
    }

    /// Waits until the explorer is on the alternate screen and has drawn its first frame there (the view's tab).
    fn wait_for_first_frame(&mut self) {
        self.wait_for_frame_after(0);
    }

    /// Waits until the explorer, from byte `from` of what it wrote on, has entered the alternate screen and drawn a
    /// whole frame there (the view's tab is in it; a frame drawn over one already on the screen has only what
    /// changed).
    fn wait_for_frame_after(&mut self, from: usize) {
        let start = Instant::now();
        loop {
            let written = self.written().split_off(from);
            if let Some(at) = find(&written, ENTER_ALTERNATE_SCREEN)
                && find(&written[at..], b"deflection").is_some()
            {
                return;
            }
            if let Some(status) = self.child.try_wait().unwrap() {
                panic!(
                    "the explorer ended ({status}) before drawing; it wrote:\n{}",
                    String::from_utf8_lossy(&written)
                );
            }
            assert!(
                start.elapsed() < PATIENCE,
                "no frame on the alternate screen after {PATIENCE:?}; the explorer wrote:\n{}",
                String::from_utf8_lossy(&written)
            );
            std::thread::sleep(Duration::from_millis(10));
        }
    }

    fn send(&self, signal: libc::c_int) {
        let pid = libc::pid_t::try_from(self.child.id()).unwrap();
        // SAFETY: kill has no memory preconditions; the pid is our own child's.
        check(unsafe { libc::kill(pid, signal) }, "kill");
    }

    fn set_modes(&self, modes: &libc::termios) {
        let master = self.master.as_ref().expect("the terminal is open");
        // SAFETY: tcsetattr reads the modes given.
        check(
            unsafe { libc::tcsetattr(master.as_raw_fd(), libc::TCSANOW, modes) },
            "tcsetattr",
        );
    }

    /// Types `keys` at the terminal.
    fn type_keys(&self, keys: &[u8]) {
        let master = self.master.as_ref().expect("the terminal is open");
        // SAFETY: writes the bytes given from their buffer.
        let n = unsafe { libc::write(master.as_raw_fd(), keys.as_ptr().cast(), keys.len()) };
        assert_eq!(usize::try_from(n).ok(), Some(keys.len()), "typed");
    }

    /// Waits until the process's state (Linux's /proc/PID/stat: `T` stopped, `R` running, `S` sleeping, …)
    /// satisfies `done`.
    #[cfg(target_os = "linux")]
    fn wait_until(&self, what: &str, done: impl Fn(char) -> bool) {
        let start = Instant::now();
        loop {
            let stat = std::fs::read_to_string(format!("/proc/{}/stat", self.child.id())).unwrap();
            // The state follows the command's name, which is in parentheses.
            let state = stat
                .rsplit_once(')')
                .and_then(|(_, rest)| rest.trim_start().chars().next());
            if state.is_some_and(&done) {
                return;
            }
            assert!(
                start.elapsed() < PATIENCE,
                "the explorer not {what} after {PATIENCE:?} (state {state:?})"
            );
            std::thread::sleep(Duration::from_millis(10));
        }
    }

    /// Closes the terminal, as a terminal window or an SSH connection does when it goes away: the kernel hangs up
    /// the explorer's controlling terminal.
    fn hang_up(&mut self) {
        self.stop_reader();
        drop(self.master.take());
    }

    fn stop_reader(&mut self) {
        self.stop_reading.store(true, Ordering::Relaxed);
        if let Some(reader) = self.reader.take() {
            reader.join().unwrap();
        }
    }

    /// Waits for the explorer to end, killing it (and failing) if it does not within [`PATIENCE`], and then for the
    /// terminal to have no writer left; how it ended.
    fn wait_for_end(&mut self) -> ExitStatus {
        let start = Instant::now();
        let status = loop {
            if let Some(status) = self.child.try_wait().unwrap() {
                break status;
            }
            if start.elapsed() > PATIENCE {
                let _ = self.child.kill();
                let _ = self.child.wait();
                panic!(
                    "the explorer was still running {PATIENCE:?} after the signal; it wrote:\n{}",
                    String::from_utf8_lossy(&self.written())
                );
            }
            std::thread::sleep(Duration::from_millis(10));
        };
        if let Some(reader) = self.reader.take() {
            while !reader.is_finished() {
                assert!(
                    start.elapsed() < PATIENCE,
                    "the terminal still had a writer {PATIENCE:?} after the explorer ended"
                );
                std::thread::sleep(Duration::from_millis(10));
            }
            reader.join().unwrap();
        }
        status
    }

    /// The terminal's modes now (the master side shares them with the explorer's side).
    fn modes(&self) -> libc::termios {
        let master = self.master.as_ref().expect("the terminal is open");
        let mut modes = std::mem::MaybeUninit::<libc::termios>::uninit();
        // SAFETY: tcgetattr fills `modes` on success, which check asserts.
        check(
            unsafe { libc::tcgetattr(master.as_raw_fd(), modes.as_mut_ptr()) },
            "tcgetattr",
        );
        // SAFETY: filled, as tcgetattr succeeded.
        unsafe { modes.assume_init() }
    }
}

impl Drop for Explorer {
    fn drop(&mut self) {
        if self.child.try_wait().ok().flatten().is_none() {
            let _ = self.child.kill();
            let _ = self.child.wait();
        }
        // Before the master side is closed: the reader borrows it.
        self.stop_reading.store(true, Ordering::Relaxed);
        if let Some(reader) = self.reader.take() {
            let _ = reader.join();
        }
    }
}

fn find(haystack: &[u8], needle: &[u8]) -> Option<usize> {
    haystack.windows(needle.len()).position(|w| w == needle)
}

fn beamsep(args: &[&str]) -> Command {
    let mut command = Command::new(env!("CARGO_BIN_EXE_beamsep"));
    command.args(args);
    command
}

fn assert_ended_by(status: ExitStatus, signal: libc::c_int, written: &[u8]) {
    assert_eq!(
        status.signal(),
        Some(signal),
        "ended by the signal, not {status}; the explorer wrote:\n{}",
        String::from_utf8_lossy(written)
    );
}

/// Signals a running explorer and checks that it gave the terminal back and ended by the signal, leaving nothing.
fn signal_ends_the_explorer(name: &str, signal: libc::c_int, signal_name: &str) {
    let dir = Scratch::new("tui-signals", name);
    let mut explorer = Explorer::start(&dir, &mut beamsep(LONG_RUN));
    explorer.wait_for_first_frame();
    // Raw mode is on: no line editing, no echo.
    let raw = explorer.modes();
    assert_eq!(raw.c_lflag & (libc::ICANON | libc::ECHO), 0, "raw mode");
    let before = explorer.written().len();
    explorer.send(signal);
    let status = explorer.wait_for_end();
    let written = explorer.written();
    assert_ended_by(status, signal, &written);
    let after = &written[before..];
    let shown = String::from_utf8_lossy(after);
    for (sequence, what) in [
        (LEAVE_ALTERNATE_SCREEN, "left the alternate screen"),
        (SHOW_CURSOR, "showed the cursor"),
        (STOP_MOUSE_CLICKS, "stopped the mouse reports"),
    ] {
        assert!(
            find(after, sequence).is_some(),
            "the explorer {what} after the signal; it wrote then:\n{shown:?}"
        );
    }
    let modes = explorer.modes();
    assert_eq!(
        modes.c_lflag & (libc::ICANON | libc::ECHO),
        libc::ICANON | libc::ECHO,
        "raw mode is off: lines are edited and echoed again"
    );
    // Said on the main screen, once the terminal was given back.
    let left = find(after, LEAVE_ALTERNATE_SCREEN).unwrap();
    assert!(
        shown[left..].contains(&format!("interrupted by {signal_name}")),
        "the explorer said why it ended; it wrote after the signal:\n{shown:?}"
    );
    assert!(dir.names().is_empty(), "left behind: {:?}", dir.names());
}

#[test]
fn sigterm_ends_the_explorer_with_the_terminal_restored() {
    signal_ends_the_explorer("term", libc::SIGTERM, "SIGTERM");
}

#[test]
fn sighup_ends_the_explorer_with_the_terminal_restored() {
    signal_ends_the_explorer("hup", libc::SIGHUP, "SIGHUP");
}

/// In raw mode Ctrl-C is a key; a SIGINT sent from outside (`kill -INT`) ends the explorer as the others do.
#[test]
fn sigint_from_outside_ends_the_explorer_with_the_terminal_restored() {
    signal_ends_the_explorer("int", libc::SIGINT, "SIGINT");
}

/// The terminal closing under the explorer (an SSH connection dropped): the kernel sends SIGHUP, and the explorer
/// ends by it with nothing left behind, though it can no longer write to the terminal.
#[test]
fn the_terminal_closing_ends_the_explorer_by_sighup() {
    let dir = Scratch::new("tui-signals", "hangup");
    let mut explorer = Explorer::start(&dir, &mut beamsep(LONG_RUN));
    explorer.wait_for_first_frame();
    explorer.hang_up();
    let status = explorer.wait_for_end();
    assert_ended_by(status, libc::SIGHUP, &explorer.written());
    assert!(dir.names().is_empty(), "left behind: {:?}", dir.names());
}

/// Under `nohup` SIGHUP is ignored from the start and stays so: the explorer goes on drawing, and the SIGTERM after
/// it is what ends it.
#[test]
fn an_ignored_sighup_stays_ignored() {
    let dir = Scratch::new("tui-signals", "nohup");
    let mut shell = Command::new("sh");
    shell
        .arg("-c")
        .arg("trap '' HUP; exec \"$0\" \"$@\"")
        .arg(env!("CARGO_BIN_EXE_beamsep"))
        .args(LONG_RUN);
    let mut explorer = Explorer::start(&dir, &mut shell);
    explorer.wait_for_first_frame();
    explorer.send(libc::SIGHUP);
    explorer.send(libc::SIGTERM);
    let status = explorer.wait_for_end();
    let written = explorer.written();
    assert_ended_by(status, libc::SIGTERM, &written);
    assert!(
        !String::from_utf8_lossy(&written).contains("SIGHUP"),
        "SIGHUP was ignored"
    );
    assert!(dir.names().is_empty(), "left behind: {:?}", dir.names());
}

/// A SIGTSTP from outside (Ctrl-Z is a key in raw mode): the explorer gives the terminal back before it stops, as a
/// shell needs to take it; continued (SIGCONT, as `fg` sends), it takes the terminal again and goes on.
#[cfg(target_os = "linux")]
#[test]
fn sigtstp_gives_the_terminal_back_until_continued() {
    stops_with_the_terminal_given_back_until_continued("tstp", |explorer| {
        explorer.send(libc::SIGTSTP)
    });
}

/// Ctrl-Z typed (in raw mode a key, which the terminal does not turn into a signal) stops the explorer as a SIGTSTP
/// does: the terminal given back, and taken again on SIGCONT.
#[cfg(target_os = "linux")]
#[test]
fn ctrl_z_gives_the_terminal_back_until_continued() {
    stops_with_the_terminal_given_back_until_continued("ctrl-z", |explorer| {
        explorer.type_keys(b"\x1a")
    });
}

/// The explorer, sent into the background by `stop`, has given the terminal back (alternate screen left, cursor
/// shown, mouse reports off, raw mode off) by the time it stopped; continued, it takes the terminal again, draws a
/// whole frame and still answers (`q` quits it).
#[cfg(target_os = "linux")]
fn stops_with_the_terminal_given_back_until_continued(name: &str, stop: impl FnOnce(&Explorer)) {
    let dir = Scratch::new("tui-signals", name);
    let mut explorer = Explorer::start(&dir, &mut beamsep(LONG_RUN));
    explorer.wait_for_first_frame();
    let before = explorer.written().len();
    stop(&explorer);
    explorer.wait_until("stopped", |state| state == 'T');
    // Written before it stopped; read from the terminal a moment later.
    let start = Instant::now();
    let gave_back = |after: &[u8]| {
        [LEAVE_ALTERNATE_SCREEN, SHOW_CURSOR, STOP_MOUSE_CLICKS]
            .iter()
            .all(|sequence| find(after, sequence).is_some())
    };
    while !gave_back(&explorer.written()[before..]) {
        assert!(
            start.elapsed() < PATIENCE,
            "the explorer did not leave the alternate screen, show the cursor and stop the mouse reports before it \
             stopped; it wrote then:\n{:?}",
            String::from_utf8_lossy(&explorer.written()[before..])
        );
        std::thread::sleep(Duration::from_millis(10));
    }
    let modes = explorer.modes();
    assert_eq!(
        modes.c_lflag & (libc::ICANON | libc::ECHO),
        libc::ICANON | libc::ECHO,
        "raw mode is off while stopped"
    );
    let stopped = explorer.written().len();
    explorer.send(libc::SIGCONT);
    explorer.wait_until("running again", |state| state != 'T');
    explorer.wait_for_frame_after(stopped);
    assert_eq!(
        explorer.modes().c_lflag & (libc::ICANON | libc::ECHO),
        0,
        "raw mode again"
    );
    // And it still answers: `q` quits it as usual, with the terminal given back.
    explorer.type_keys(b"q");
    let status = explorer.wait_for_end();
    assert!(
        status.success(),
        "{status}; the explorer wrote:\n{}",
        String::from_utf8_lossy(&explorer.written()[stopped..])
    );
    assert!(dir.names().is_empty(), "left behind: {:?}", dir.names());
}

/// SIGSTOP cannot be caught, so the explorer stops with the terminal as it is, and a shell may then set its own modes
/// on it: continued, the explorer takes the terminal again (raw mode, the alternate screen, a whole frame).
#[cfg(target_os = "linux")]
#[test]
fn sigcont_after_sigstop_takes_the_terminal_again() {
    let dir = Scratch::new("tui-signals", "stop");
    let mut explorer = Explorer::start(&dir, &mut beamsep(LONG_RUN));
    explorer.wait_for_first_frame();
    explorer.send(libc::SIGSTOP);
    explorer.wait_until("stopped", |state| state == 'T');
    // As a shell taking the terminal back does: lines edited and echoed.
    let mut modes = explorer.modes();
    modes.c_lflag |= libc::ICANON | libc::ECHO;
    explorer.set_modes(&modes);
    let stopped = explorer.written().len();
    explorer.send(libc::SIGCONT);
    explorer.wait_for_frame_after(stopped);
    assert_eq!(
        explorer.modes().c_lflag & (libc::ICANON | libc::ECHO),
        0,
        "raw mode again"
    );
    explorer.type_keys(b"q");
    let status = explorer.wait_for_end();
    assert!(status.success(), "{status}");
}

/// A terminal that no longer reads (a frozen SSH connection): the explorer's UI thread blocks writing its first frame
/// (500×200 cells, more than the terminal buffers) and never sees the signal. After its grace the process ends by the
/// signal all the same, from another thread: raw mode off, nothing left behind.
#[cfg(target_os = "linux")]
#[test]
fn sigterm_ends_the_explorer_stuck_writing_to_a_terminal_that_does_not_read() {
    let dir = Scratch::new("tui-signals", "stuck");
    let mut explorer = Explorer::start_on(&dir, &mut beamsep(LONG_RUN), (500, 200), Reading::Off);
    // The UI (main) thread in write(1, …): /proc/PID/syscall has the call's number and its arguments.
    let start = Instant::now();
    let writing = |explorer: &Explorer| {
        let call = std::fs::read_to_string(format!("/proc/{}/syscall", explorer.child.id()))
            .unwrap_or_default();
        let mut fields = call.split_whitespace();
        fields.next() == Some(&libc::SYS_write.to_string()) && fields.next() == Some("0x1")
    };
    while !writing(&explorer) {
        assert!(
            explorer.child.try_wait().unwrap().is_none(),
            "the explorer ended"
        );
        assert!(
            start.elapsed() < PATIENCE,
            "the explorer not blocked writing after {PATIENCE:?}"
        );
        std::thread::sleep(Duration::from_millis(10));
    }
    assert_eq!(explorer.modes().c_lflag & libc::ICANON, 0, "raw mode");
    explorer.send(libc::SIGTERM);
    let status = explorer.wait_for_end();
    assert_ended_by(status, libc::SIGTERM, b"");
    assert_eq!(
        explorer.modes().c_lflag & (libc::ICANON | libc::ECHO),
        libc::ICANON | libc::ECHO,
        "raw mode is off"
    );
    assert!(dir.names().is_empty(), "left behind: {:?}", dir.names());
}
