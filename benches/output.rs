//! The whole process and its output (`beamsep run`, the default scenario as JSON with 1001 samples; numbers in
//! docs/performance.md, "The whole process"): the release binary spawned as a user runs it, its output
//! thrown away, beside its start-up alone (`--version`) and the run without the series (`--samples 2`); and the JSON
//! and CSV writers alone on a 1001-sample run, into a sink.
//!
//! `cargo bench --bench output`

use std::process::{Command, Stdio};
use std::sync::LazyLock;

use beamsep_core::output::{Provenance, write_run_csv, write_run_json};
use beamsep_core::scenario::Scenario;
use beamsep_core::simulation::{Run, RunOptions, simulate};

fn main() {
    divan::main();
}

const COMMANDS: [&str; 4] = ["--version", "run --samples 2", "run", "run --format csv"];

/// One whole process: spawn, parse, solve, write to /dev/null, exit.
#[divan::bench(args = COMMANDS, sample_count = 200)]
fn whole_process(command: &str) {
    let status = Command::new(env!("CARGO_BIN_EXE_beamsep"))
        .args(command.split(' '))
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .expect("the binary starts");
    assert!(status.success(), "beamsep {command}");
}

static SCENARIO: LazyLock<Scenario> = LazyLock::new(Scenario::default);

static RUN: LazyLock<Run> = LazyLock::new(|| {
    let options = RunOptions {
        samples: 1001,
        ..RunOptions::default()
    };
    simulate(&SCENARIO, &options).expect("the default scenario runs")
});

fn provenance() -> Provenance<'static> {
    Provenance {
        version: env!("CARGO_PKG_VERSION"),
        scenario: &SCENARIO,
    }
}

#[divan::bench(sample_count = 200)]
fn json_1001_samples() {
    write_run_json(&RUN, &provenance(), std::io::sink()).expect("a sink takes everything");
}

#[divan::bench(sample_count = 200)]
fn csv_1001_samples() {
    write_run_csv(&RUN, &provenance(), std::io::sink()).expect("a sink takes everything");
}
