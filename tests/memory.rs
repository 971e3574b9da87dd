//! Memory is bounded by what is asked for: the binary runs as a child process and its peak resident set size is read
//! from the kernel when it is reaped (`wait4`'s `ru_maxrss`, Linux, in KiB), so the figure is the whole process's,
//! allocator, stack and binary included.
//!
//! A million samples of a 100-mode run once kept every modal coordinate per sample (10⁶ × 100 × 8 bytes = 800 MB, a
//! peak of 852 MB measured); the series alone is 7 numbers and a flag a sample (57 MB).

use std::process::{Command, Stdio};

/// Runs the binary with `args`, its output thrown away, and returns its exit status and peak resident set (MB).
#[expect(
    clippy::zombie_processes,
    reason = "the child is reaped by wait4, which also reports its peak memory"
)]
fn peak_memory_mb(args: &[&str]) -> (i32, f64) {
    let child = Command::new(env!("CARGO_BIN_EXE_beamsep"))
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("the binary starts");
    let pid = child.id() as libc::pid_t;
    let mut status = 0;
    // SAFETY: an all-zero rusage is a valid value, and wait4 writes only into the two out-parameters given; the child
    // is reaped here, so its `Child` handle is never waited on again.
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    let reaped = unsafe { libc::wait4(pid, &mut status, 0, &mut usage) };
    assert_eq!(reaped, pid, "wait4: {}", std::io::Error::last_os_error());
    assert!(libc::WIFEXITED(status), "the child ended by a signal");
    (libc::WEXITSTATUS(status), usage.ru_maxrss as f64 / 1024.0)
}

#[test]
fn a_million_samples_of_a_hundred_modes_stay_under_300_mb() {
    let args = [
        "run",
        "--samples",
        "1000000",
        "--set",
        "beam.modes=100",
        "--format",
        "csv",
    ];
    let (code, peak) = peak_memory_mb(&args);
    assert_eq!(code, 0, "beamsep {}", args.join(" "));
    assert!(peak < 300.0, "peak resident set {peak:.0} MB");
    // The measurement can fail: the series itself must be resident while it is written (57 MB).
    assert!(
        peak > 57.0,
        "peak resident set {peak:.0} MB is below the series' size"
    );
}
