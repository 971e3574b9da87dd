//! Ctrl-C (SIGINT) and SIGTERM during a command that writes `--output`, sent to the built binary as a terminal or a
//! job scheduler would: the command stops at once, leaves no temporary file, keeps an existing target byte for byte,
//! says so on stderr, and ends by the signal, so that the shell reports 128 + its number (130, 143).
//!
//! The temporary file `.beamsep-*.tmp` is made before the work starts; each test waits until it exists (the binary
//! then watches for signals and is computing), so no test depends on a fixed sleep.
#![cfg(unix)]

#[path = "common/binary.rs"]
mod binary;
#[path = "common/scratch.rs"]
mod scratch;
use scratch::Scratch;

use std::os::unix::process::{CommandExt, ExitStatusExt};
use std::path::Path;
use std::process::{Child, Command, ExitStatus, Stdio};
use std::time::{Duration, Instant};

/// Far longer than any step takes on a loaded machine; a test that waits this long has failed.
const PATIENCE: Duration = Duration::from_secs(120);

/// A sweep that takes minutes unless stopped: 5000 runs at 40 modes.
const LONG_SWEEP: &[&str] = &[
    "sweep",
    "--param",
    "oscillator.speed_kmh",
    "--from",
    "100",
    "--to",
    "400",
    "--steps",
    "5000",
    "--set",
    "beam.modes=40",
];

/// The binary in `dir`, its message read from standard error.
fn beamsep(dir: &Path) -> Command {
    let mut command = binary::beamsep(dir);
    command
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped());
    command
}

fn is_temporary(name: &str) -> bool {
    name.starts_with(".beamsep-") && name.ends_with(".tmp")
}

/// Waits until the command has made its temporary file in `dir`; fails if it ends first.
fn wait_for_temporary(child: &mut Child, dir: &Scratch) {
    let start = Instant::now();
    while !dir.names().iter().any(|n| is_temporary(n)) {
        if let Some(status) = child.try_wait().unwrap() {
            panic!("the command ended ({status}) before making its temporary file");
        }
        assert!(
            start.elapsed() < PATIENCE,
            "no temporary file after {PATIENCE:?}"
        );
        std::thread::sleep(Duration::from_millis(5));
    }
}

/// Sends `signal` to a child (or, negated, to its process group).
fn send(pid: libc::pid_t, signal: libc::c_int) {
    // SAFETY: kill has no memory preconditions; the pid is our own child's or its group's.
    assert_eq!(unsafe { libc::kill(pid, signal) }, 0, "kill");
}

fn pid(child: &Child) -> libc::pid_t {
    libc::pid_t::try_from(child.id()).expect("a pid fits a pid_t")
}

/// Waits for the child to end, killing it (and failing) if it does not within [`PATIENCE`]; its status and stderr.
fn wait_for_end(mut child: Child) -> (ExitStatus, String) {
    let start = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if start.elapsed() > PATIENCE {
            let _ = child.kill();
            let _ = child.wait();
            panic!("the command was still running {PATIENCE:?} after the signal");
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    let output = child.wait_with_output().unwrap();
    (
        output.status,
        String::from_utf8_lossy(&output.stderr).into_owned(),
    )
}

/// How soon after the first signal a command ends, whatever loop it is in: a run or a sweep sees the cancel flag at
/// its next step, any other loop is ended after `interrupt::CANCEL_GRACE` (half a second).
const PROMPT: Duration = Duration::from_secs(1);

/// Starts `args` in `dir`, waits for its temporary file, sends `signal` and returns how it ended; fails if it took
/// longer than [`PROMPT`] to end.
fn interrupt(dir: &Scratch, args: &[&str], signal: libc::c_int) -> (ExitStatus, String) {
    let mut child = beamsep(dir.path()).args(args).spawn().unwrap();
    wait_for_temporary(&mut child, dir);
    let sent = Instant::now();
    send(pid(&child), signal);
    let ended = wait_for_end(child);
    let took = sent.elapsed();
    assert!(
        took < PROMPT,
        "ended {took:?} after the signal, not within {PROMPT:?}; stderr: {}",
        ended.1
    );
    ended
}

/// Ended by `signal` itself, as the shell's `$?` = 128 + its number shows.
fn assert_ended_by(status: ExitStatus, signal: libc::c_int, stderr: &str) {
    assert_eq!(
        status.signal(),
        Some(signal),
        "ended by the signal, not {status}; stderr: {stderr}"
    );
    assert_eq!(stderr.lines().count(), 1, "one line on stderr:\n{stderr}");
}

/// The one line on stderr says the existing target was kept, and it was: no temporary file beside it, the same bytes.
fn assert_kept(dir: &Scratch, stderr: &str, signal: &str, name: &str, old: &[u8]) {
    assert_eq!(
        stderr.trim_end(),
        format!("interrupted by {signal}: nothing written, {name} is as it was")
    );
    assert_eq!(dir.names(), [name], "no temporary file left");
    assert_eq!(std::fs::read(dir.path().join(name)).unwrap(), old);
}

/// The one line on stderr says nothing was written to `name`, and nothing was: the folder holds only `left`.
fn assert_wrote_nothing(dir: &Scratch, stderr: &str, signal: &str, name: &str, left: &[&str]) {
    assert_eq!(
        stderr.trim_end(),
        format!("interrupted by {signal}: nothing written to {name}")
    );
    assert_eq!(dir.names(), left, "no temporary file left");
}

#[test]
fn ctrl_c_during_a_sweep_keeps_the_existing_output_and_leaves_no_temporary_file() {
    let dir = Scratch::new("interrupt", "sweep-int");
    let old = b"{\"an earlier\": \"result\"}\n\xff not even UTF-8\n";
    std::fs::write(dir.path().join("map.json"), old).unwrap();
    let args = [LONG_SWEEP, &["--output", "map.json", "--force"]].concat();
    let (status, stderr) = interrupt(&dir, &args, libc::SIGINT);
    assert_ended_by(status, libc::SIGINT, &stderr);
    assert_kept(&dir, &stderr, "SIGINT", "map.json", old);
}

#[test]
fn sigterm_during_a_sweep_writes_nothing() {
    let dir = Scratch::new("interrupt", "sweep-term");
    let args = [LONG_SWEEP, &["--output", "map.csv"]].concat();
    let (status, stderr) = interrupt(&dir, &args, libc::SIGTERM);
    assert_ended_by(status, libc::SIGTERM, &stderr);
    assert_wrote_nothing(&dir, &stderr, "SIGTERM", "map.csv", &[]);
}

/// One long run (120 modes at 8 km/h) stops through the core's cancel flag, as a sweep does.
#[test]
fn ctrl_c_during_a_long_run_keeps_the_existing_output() {
    let dir = Scratch::new("interrupt", "run-int");
    std::fs::write(dir.path().join("run.csv"), "old\n").unwrap();
    let args = [
        "run",
        "--set",
        "beam.modes=120",
        "--set",
        "oscillator.speed_kmh=8",
        "--output",
        "run.csv",
        "--force",
    ];
    let (status, stderr) = interrupt(&dir, &args, libc::SIGINT);
    assert_ended_by(status, libc::SIGINT, &stderr);
    assert_kept(&dir, &stderr, "SIGINT", "run.csv", b"old\n");
}

/// A train whose last wheel is 10⁵ spans behind its lead (the most allowed): its static deflection is found at once
/// (the search visits only positions with a wheel on the span), and its run, hours of beam time, stops at the signal.
#[test]
fn sigterm_during_the_run_of_the_longest_train_writes_nothing() {
    let dir = Scratch::new("interrupt", "long-train");
    let args = [
        "run",
        "--set",
        "train.offsets=[0, 450000]",
        "--output",
        "run.json",
    ];
    let (status, stderr) = interrupt(&dir, &args, libc::SIGTERM);
    assert_ended_by(status, libc::SIGTERM, &stderr);
    assert_wrote_nothing(&dir, &stderr, "SIGTERM", "run.json", &[]);
}

/// A track profile of a million rows (36 MB): the signal comes while it is read or, once read, while the run
/// steps; either way the command ends within [`PROMPT`] and writes nothing.
#[test]
fn sigterm_while_a_large_track_profile_is_read_writes_nothing() {
    use std::io::Write;
    let dir = Scratch::new("interrupt", "large-track");
    let rows = 1_000_000;
    let mut csv = std::io::BufWriter::new(std::fs::File::create(dir.path().join("r.csv")).unwrap());
    writeln!(csv, "x,r").unwrap();
    for i in 0..=rows {
        // x from -1 m to 9 m covers the default beam and the approach; r = 0.1 mm sin(x), far inside the limits.
        let x = -1.0 + 10.0 * i as f64 / rows as f64;
        writeln!(csv, "{x},{}", 1e-4 * x.sin()).unwrap();
    }
    csv.into_inner().unwrap().sync_all().unwrap();
    let args = [
        "run",
        "--set",
        "track.profile=file",
        "--set",
        "track.file=r.csv",
        "--set",
        "beam.modes=120",
        "--set",
        "oscillator.speed_kmh=8",
        "--output",
        "run.json",
    ];
    let (status, stderr) = interrupt(&dir, &args, libc::SIGTERM);
    assert_ended_by(status, libc::SIGTERM, &stderr);
    assert_wrote_nothing(&dir, &stderr, "SIGTERM", "run.json", &["r.csv"]);
}

/// While a large output is being written (a million samples, about 160 MB of CSV, seconds of writing): the signal's
/// thread removes the temporary file under the writer and ends the process before the rename.
#[test]
fn ctrl_c_while_the_output_is_written_keeps_the_existing_output() {
    let dir = Scratch::new("interrupt", "writing");
    std::fs::write(dir.path().join("run.csv"), "old\n").unwrap();
    let args = [
        "run",
        "--samples",
        "1000000",
        "--output",
        "run.csv",
        "--force",
    ];
    let mut child = beamsep(dir.path()).args(args).spawn().unwrap();
    wait_for_temporary(&mut child, &dir);
    let start = Instant::now();
    let written = |dir: &Scratch| {
        dir.names()
            .iter()
            .filter(|n| is_temporary(n))
            .filter_map(|n| std::fs::metadata(dir.path().join(n)).ok())
            .map(|m| m.len())
            .sum::<u64>()
    };
    while written(&dir) == 0 {
        assert!(child.try_wait().unwrap().is_none(), "the run ended early");
        assert!(
            start.elapsed() < PATIENCE,
            "nothing written in {PATIENCE:?}"
        );
        std::thread::sleep(Duration::from_millis(2));
    }
    send(pid(&child), libc::SIGINT);
    let (status, stderr) = wait_for_end(child);
    assert_ended_by(status, libc::SIGINT, &stderr);
    assert_kept(&dir, &stderr, "SIGINT", "run.csv", b"old\n");
}

/// `convergence` has no cancel flag: the signal's thread removes the temporary file and ends the process itself.
#[test]
fn sigterm_during_a_convergence_study_removes_its_temporary_file() {
    let dir = Scratch::new("interrupt", "convergence-term");
    let args = [
        "convergence",
        "--set",
        "oscillator.speed_kmh=8",
        "--modes",
        "100,120",
        "--output",
        "modes.json",
    ];
    let (status, stderr) = interrupt(&dir, &args, libc::SIGTERM);
    assert_ended_by(status, libc::SIGTERM, &stderr);
    assert_wrote_nothing(&dir, &stderr, "SIGTERM", "modes.json", &[]);
}

/// A signal the process started with ignored stays ignored (`nohup`, a shell's background job): here SIGINT is
/// ignored, so the SIGTERM sent after it is the one that ends the sweep.
#[test]
fn an_ignored_signal_stays_ignored() {
    let dir = Scratch::new("interrupt", "ignored");
    let mut child = Command::new("sh");
    child
        .arg("-c")
        .arg("trap '' INT; exec \"$0\" \"$@\"")
        .arg(env!("CARGO_BIN_EXE_beamsep"))
        .args(LONG_SWEEP)
        .args(["--output", "map.json"])
        .current_dir(dir.path())
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped());
    let mut child = child.spawn().unwrap();
    wait_for_temporary(&mut child, &dir);
    send(pid(&child), libc::SIGINT);
    send(pid(&child), libc::SIGTERM);
    let (status, stderr) = wait_for_end(child);
    assert_ended_by(status, libc::SIGTERM, &stderr);
    assert_wrote_nothing(&dir, &stderr, "SIGTERM", "map.json", &[]);
}

/// Ctrl-C at a terminal reaches the whole foreground process group: a shell loop running the command stops with it
/// (bash does, because the command ended by SIGINT rather than exiting with 130), and prints nothing more.
#[test]
fn ctrl_c_stops_a_shell_loop_running_the_command() {
    let dir = Scratch::new("interrupt", "loop");
    let script = "for n in 1 2; do \"$0\" \"$@\" --output map-$n.json; echo \"after $n\" >&2; done";
    let mut child = Command::new("bash");
    child
        .arg("-c")
        .arg(script)
        .arg(env!("CARGO_BIN_EXE_beamsep"))
        .args(LONG_SWEEP)
        .current_dir(dir.path())
        .process_group(0)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped());
    let mut child = child.spawn().unwrap();
    wait_for_temporary(&mut child, &dir);
    // As the terminal sends it: to the process group, the shell included.
    send(-pid(&child), libc::SIGINT);
    let (status, stderr) = wait_for_end(child);
    assert_ended_by(status, libc::SIGINT, &stderr);
    assert_eq!(
        stderr.trim_end(),
        "interrupted by SIGINT: nothing written to map-1.json"
    );
    assert!(dir.names().is_empty(), "{:?}", dir.names());
}

/// The CPU time the process has used, from /proc/PID/stat (utime + stime, in clock ticks).
#[cfg(target_os = "linux")]
fn cpu_ticks(pid: libc::pid_t) -> Option<u64> {
    let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).ok()?;
    // The fields after the command's name, which is in parentheses: state is the 3rd field, utime the 14th.
    let fields: Vec<&str> = stat.rsplit_once(')')?.1.split_whitespace().collect();
    Some(fields.get(11)?.parse::<u64>().ok()? + fields.get(12)?.parse::<u64>().ok()?)
}

/// Deep in the sweep (a second of CPU time spent, far more than reading the scenario takes), the signal reaches
/// the runs through the core's cancel flag: the sweep returns, clears up and ends itself.
#[cfg(target_os = "linux")]
#[test]
fn ctrl_c_deep_in_a_sweep_stops_its_runs() {
    let dir = Scratch::new("interrupt", "deep");
    let args = [LONG_SWEEP, &["--output", "map.json"]].concat();
    let mut child = beamsep(dir.path()).args(&args).spawn().unwrap();
    wait_for_temporary(&mut child, &dir);
    wait_for_a_cpu_second(&mut child);
    send(pid(&child), libc::SIGINT);
    let (status, stderr) = wait_for_end(child);
    assert_ended_by(status, libc::SIGINT, &stderr);
    assert_wrote_nothing(&dir, &stderr, "SIGINT", "map.json", &[]);
}

/// Waits until the child has spent a second of CPU time (deep in its work, far more than reading the scenario takes);
/// returns when the wait began.
#[cfg(target_os = "linux")]
fn wait_for_a_cpu_second(child: &mut Child) -> Instant {
    // SAFETY: sysconf has no preconditions.
    let ticks_per_second = u64::try_from(unsafe { libc::sysconf(libc::_SC_CLK_TCK) }).unwrap();
    let start = Instant::now();
    while cpu_ticks(pid(child)).unwrap() < ticks_per_second {
        assert!(child.try_wait().unwrap().is_none(), "the sweep ended early");
        assert!(
            start.elapsed() < PATIENCE,
            "no CPU time spent in {PATIENCE:?}"
        );
        std::thread::sleep(Duration::from_millis(10));
    }
    start
}

/// The state of a process (`T` stopped, `R` running, …), from /proc/PID/stat.
#[cfg(target_os = "linux")]
fn process_state(pid: libc::pid_t) -> Option<char> {
    let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).ok()?;
    stat.rsplit_once(')')?.1.trim_start().chars().next()
}

/// A second signal while the command winds down after the first: the signals' thread ends the process itself,
/// without waiting for the main thread, by the first signal. Both signals reach the sweep deep in its runs (so the
/// main thread is in its cancellable part) while it is stopped, so that the signals' thread takes them together
/// (SIGINT, the lower number, first) before the main thread has seen the cancel flag; whichever thread ends the
/// process, it ends by SIGINT with the existing output kept and no temporary file.
#[cfg(target_os = "linux")]
#[test]
fn a_second_signal_ends_the_process_by_the_first() {
    let dir = Scratch::new("interrupt", "second");
    let old = b"the previous map\n";
    std::fs::write(dir.path().join("map.json"), old).unwrap();
    let args = [LONG_SWEEP, &["--output", "map.json", "--force"]].concat();
    let mut child = beamsep(dir.path()).args(&args).spawn().unwrap();
    wait_for_temporary(&mut child, &dir);
    let start = wait_for_a_cpu_second(&mut child);
    send(pid(&child), libc::SIGSTOP);
    while process_state(pid(&child)) != Some('T') {
        assert!(start.elapsed() < PATIENCE, "not stopped in {PATIENCE:?}");
        std::thread::sleep(Duration::from_millis(2));
    }
    send(pid(&child), libc::SIGINT);
    send(pid(&child), libc::SIGTERM);
    send(pid(&child), libc::SIGCONT);
    let (status, stderr) = wait_for_end(child);
    assert_ended_by(status, libc::SIGINT, &stderr);
    assert_kept(&dir, &stderr, "SIGINT", "map.json", old);
}
