//! The built binary as the tests run it: in a folder of the test's (so that relative paths and the default `presets`
//! folder are that folder's), without the caller's `RUST_BACKTRACE`, so that a message reads as a user sees it.
//! Shared by the test files that run the binary; each includes it with `#[path = "common/binary.rs"] mod binary;` and
//! uses what it needs of it.
#![allow(dead_code)]

use std::path::Path;
use std::process::{Command, Output};

/// The binary, to be run in `dir`.
pub fn beamsep(dir: &Path) -> Command {
    let mut command = Command::new(env!("CARGO_BIN_EXE_beamsep"));
    command.current_dir(dir).env_remove("RUST_BACKTRACE");
    command
}

/// The binary run in `dir` with `args`, to its end.
pub fn run_beamsep(dir: &Path, args: &[&str]) -> Output {
    beamsep(dir).args(args).output().expect("the binary starts")
}

/// What the run wrote to standard error.
pub fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}
