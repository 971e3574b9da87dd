//! Memory is bounded by what is asked for: the binary runs as a child process and its peak resident set size is read
//! from the kernel when it is reaped (`wait4`'s `ru_maxrss`, Linux, in KiB), so the figure is the whole process's,
//! allocator, stack and binary included.
//!
//! A million samples of a 100-mode run once kept every modal coordinate per sample (10⁶ × 100 × 8 bytes = 800 MB, a
//! peak of 852 MB measured); the series alone is 7 numbers and a flag a sample (57 MB).

use std::io::Read;
use std::process::{Command, Stdio};

/// Runs the binary with `args`, its output thrown away, and returns its exit status and peak resident set (MB).
fn peak_memory_mb(args: &[&str]) -> (i32, f64) {
    let (code, peak, _) = peak_memory_and_output_mb(args);
    (code, peak)
}

/// Runs the binary with `args`, its output read and counted as it comes, and returns its exit status, peak resident
/// set and the size of what it wrote to stdout (both in MiB).
#[expect(
    clippy::zombie_processes,
    reason = "the child is reaped by wait4, which also reports its peak memory"
)]
fn peak_memory_and_output_mb(args: &[&str]) -> (i32, f64, f64) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_beamsep"))
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .expect("the binary starts");
    let mut stdout = child.stdout.take().expect("stdout is piped");
    let counter = std::thread::spawn(move || {
        let mut chunk = vec![0; 1 << 16];
        let mut total = 0_usize;
        loop {
            match stdout.read(&mut chunk) {
                Ok(0) => return total,
                Ok(n) => total += n,
                Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
                Err(e) => panic!("reading the child's output: {e}"),
            }
        }
    });
    let pid = child.id() as libc::pid_t;
    let mut status = 0;
    // SAFETY: an all-zero rusage is a valid value, and wait4 writes only into the two out-parameters given; the child
    // is reaped here, so its `Child` handle is never waited on again.
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    let reaped = unsafe { libc::wait4(pid, &mut status, 0, &mut usage) };
    assert_eq!(reaped, pid, "wait4: {}", std::io::Error::last_os_error());
    assert!(libc::WIFEXITED(status), "the child ended by a signal");
    let written = counter.join().expect("the counting thread") as f64 / (1024.0 * 1024.0);
    (
        libc::WEXITSTATUS(status),
        usage.ru_maxrss as f64 / 1024.0,
        written,
    )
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

/// The CSV table and the JSON document of a million samples are written as they are formatted, never held whole:
/// the peak stays below the series (8 numbers and a flag a sample at one wheel, 62 MiB) plus half the text written
/// (about 140 MiB of CSV, 220 MiB of JSON), where holding the text would need all of it on top of the series.
#[test]
fn a_million_samples_are_written_without_holding_the_text() {
    let series_mb = 1e6 * (8.0 * 8.0 + 1.0) / (1024.0 * 1024.0);
    for format in ["csv", "json"] {
        let args = ["run", "--samples", "1000000", "--format", format];
        let (code, peak, written) = peak_memory_and_output_mb(&args);
        assert_eq!(code, 0, "beamsep {}", args.join(" "));
        assert!(
            written > 100.0,
            "{format}: {written:.0} MiB written, the whole series expected"
        );
        assert!(
            peak < series_mb + written / 2.0,
            "{format}: peak resident set {peak:.0} MiB for a {series_mb:.0} MiB series and {written:.0} MiB of text"
        );
        assert!(
            peak > series_mb,
            "{format}: peak resident set {peak:.0} MiB is below the series' size"
        );
    }
}
