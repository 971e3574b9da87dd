//! The command-line reference (docs/reference/cli.md) is the help clap prints: `beamsep help` and `beamsep help
//! COMMAND` for every command, between markers, so that a flag added, renamed or reworded cannot leave the document
//! behind. The reference is made in process (`beamsep::docgen`); this test also checks that the binary prints
//! exactly that.
//!
//! After an intended change of the flags: `cargo run --example regenerate-docs` writes it anew.

mod common;

use std::process::Command;

use beamsep::docgen;

fn help(args: &[&str]) -> String {
    let output = Command::new(env!("CARGO_BIN_EXE_beamsep"))
        .arg("help")
        .args(args)
        .env_remove("COLUMNS")
        .output()
        .expect("the binary starts");
    assert!(output.status.success(), "help {args:?}");
    String::from_utf8(output.stdout).expect("UTF-8")
}

#[test]
fn the_reference_is_what_the_binary_prints() {
    assert_eq!(docgen::help(&[]), help(&[]), "beamsep help");
    let commands = docgen::commands();
    assert!(commands.iter().any(|c| c == "run"), "{commands:?}");
    for name in &commands {
        assert_eq!(docgen::help(&[name]), help(&[name]), "beamsep help {name}");
    }
}

#[test]
fn command_line_reference_is_the_help_of_every_command() {
    common::doc_section_matches(&docgen::CLI_REFERENCE, &docgen::cli_reference());
}
