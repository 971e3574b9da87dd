//! Writes the generated parts of the documentation anew: the command-line reference, the preset keys, the explorer's
//! keys, the gallery and the SVG figures (see `beamsep::docgen`). Review the diff, and the pictures, before committing.
//!
//! `cargo run --example regenerate-docs` writes what differs; with `--check` it writes nothing and fails, naming the
//! files, when any differs (what the tests check).

use std::path::Path;
use std::process::ExitCode;

fn main() -> ExitCode {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let check = match std::env::args().nth(1).as_deref() {
        None => false,
        Some("--check") => true,
        Some(other) => {
            eprintln!("error: unknown argument '{other}'; usage: regenerate-docs [--check]");
            return ExitCode::from(2);
        }
    };
    let result = if check {
        beamsep::docgen::stale_files(root)
    } else {
        beamsep::docgen::regenerate(root)
    };
    match result {
        Ok(files) if files.is_empty() => {
            println!("the generated documentation is up to date");
            ExitCode::SUCCESS
        }
        Ok(files) => {
            let verb = if check { "differs" } else { "written" };
            for file in &files {
                let shown = file.strip_prefix(root).unwrap_or(file);
                println!("{verb}: {}", shown.display());
            }
            if check {
                eprintln!("run `{}` and review the diff", beamsep::docgen::REGENERATE);
                ExitCode::FAILURE
            } else {
                ExitCode::SUCCESS
            }
        }
        Err(error) => {
            eprintln!("error: {error}");
            ExitCode::FAILURE
        }
    }
}
