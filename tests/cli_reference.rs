//! README's command-line reference is the help clap prints: `beamsep help` and `beamsep help COMMAND` for every
//! command, rendered between markers, so that a flag added, renamed or reworded cannot leave README behind.
//!
//! After an intended change of the flags: `BEAMSEP_UPDATE_README=1 cargo test --test cli_reference` rewrites it.

use std::path::PathBuf;
use std::process::Command;

use beamsep::cli::Cli;
use clap::CommandFactory;

const START: &str = "<!-- CLI REFERENCE START: written by tests/cli_reference.rs -->";
const END: &str = "<!-- CLI REFERENCE END -->";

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

/// The reference: the top-level help, then each command's, as fenced blocks under a heading each.
fn reference() -> String {
    let mut text = format!("\n\n```text\n$ beamsep help\n{}```\n", help(&[]));
    for command in Cli::command().get_subcommands() {
        let name = command.get_name();
        text.push_str(&format!(
            "\n#### beamsep {name}\n\n```text\n$ beamsep help {name}\n{}```\n",
            help(&[name])
        ));
    }
    text.push('\n');
    text
}

#[test]
fn readme_command_line_reference_is_the_help_of_every_command() {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("README.md");
    let readme = std::fs::read_to_string(&path).expect("README.md is readable");
    let (Some(start), Some(end)) = (readme.find(START), readme.find(END)) else {
        panic!("README.md has no command-line reference markers ({START} … {END})");
    };
    let expected = reference();
    if readme[start + START.len()..end] != expected {
        if std::env::var_os("BEAMSEP_UPDATE_README").is_some() {
            let updated = format!("{}{START}{expected}{}", &readme[..start], &readme[end..]);
            std::fs::write(&path, updated).expect("README.md is writable");
        } else {
            panic!(
                "README's command-line reference differs from the help; \
                 run `BEAMSEP_UPDATE_README=1 cargo test --test cli_reference` and review the diff"
            );
        }
    }
}
