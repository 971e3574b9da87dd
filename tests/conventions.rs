//! The command line's conventions (issue 13 item 4): completions and a manual page from clap, one `--format` with
//! the `--output` extension deciding, list flags in both spellings, help text on every flag, clear refusals.

#[path = "common/binary.rs"]
mod binary;
#[path = "common/scratch.rs"]
mod scratch;
use binary::run_beamsep;
use scratch::Scratch;

use std::process::Output;

use beamsep::cli::Cli;
use clap::CommandFactory;

fn stdout(output: &Output) -> String {
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    String::from_utf8(output.stdout.clone()).expect("UTF-8")
}

/// The one line on stderr of a refused command.
fn refusal(output: &Output) -> String {
    assert_eq!(output.status.code(), Some(1), "refused");
    assert!(output.stdout.is_empty());
    String::from_utf8_lossy(&output.stderr)
        .trim_end()
        .to_string()
}

#[test]
fn completions_are_generated_for_each_shell() {
    let dir = std::env::temp_dir();
    // What each shell's script must hold to complete the subcommands: its own syntax, and the command names.
    for (shell, marker) in [
        ("bash", "complete -F _beamsep"),
        ("zsh", "#compdef beamsep"),
        ("fish", "complete -c beamsep"),
        ("powershell", "Register-ArgumentCompleter"),
    ] {
        let script = stdout(&run_beamsep(&dir, &["completions", shell]));
        assert!(script.contains(marker), "{shell}: no {marker:?}");
        for command in ["run", "sweep", "convergence", "completions"] {
            assert!(script.contains(command), "{shell}: no {command}");
        }
    }
    let refused = run_beamsep(&dir, &["completions", "tcsh"]);
    assert!(!refused.status.success());
    assert!(String::from_utf8_lossy(&refused.stderr).contains("[possible values: bash,"));
}

#[test]
fn the_manual_page_is_roff_with_every_command() {
    let page = stdout(&run_beamsep(&std::env::temp_dir(), &["man"]));
    assert!(page.starts_with(".ie \\n(.g .ds Aq"), "{}", &page[..80]);
    assert!(page.contains(".TH beamsep 1"));
    for command in ["run", "sweep", "merge", "plot", "man"] {
        assert!(
            page.contains(&format!("beamsep\\-{command}(1)")),
            "{command}"
        );
    }
    // The explorer's keys, from its key table.
    assert!(page.contains(".SH \"EXPLORER KEYS\""), "{page}");
    assert!(page.contains("\\fBq\\fR"), "the quit key: {page}");
}

/// Every page beamsep(1) points to exists: `beamsep man COMMAND` is beamsep-COMMAND(1), with every flag of the
/// command (issue 24 item 18).
#[test]
fn every_command_has_its_manual_page() {
    let dir = std::env::temp_dir();
    for sub in Cli::command().get_subcommands() {
        let name = sub.get_name();
        let page = stdout(&run_beamsep(&dir, &["man", name]));
        assert!(
            page.contains(&format!(".TH beamsep-{name} 1")),
            "{name}: {}",
            &page[..page.len().min(200)]
        );
        let shown = sub.get_arguments().filter(|a| !a.is_hide_set());
        for arg in shown.filter_map(clap::Arg::get_long) {
            let roff = format!("\\-\\-{}", arg.replace('-', "\\-"));
            assert!(page.contains(&roff), "beamsep-{name}(1) lacks --{arg}");
        }
    }
    let refused = refusal(&run_beamsep(&dir, &["man", "rn"]));
    assert!(
        refused.contains("'rn' is not a command of beamsep; did you mean 'run'?"),
        "{refused}"
    );
}

/// Every flag of every command says what it does; a `--help` with a bare flag name fails this test.
#[test]
fn every_flag_has_help_text() {
    fn walk(command: &clap::Command, path: &str, missing: &mut Vec<String>) {
        for arg in command.get_arguments() {
            let own = arg.get_id() != "help" && arg.get_id() != "version";
            if own && !arg.is_hide_set() && arg.get_help().is_none() {
                missing.push(format!("{path} --{}", arg.get_id()));
            }
        }
        for sub in command.get_subcommands() {
            walk(sub, &format!("{path} {}", sub.get_name()), missing);
        }
    }
    let mut missing = Vec::new();
    walk(&Cli::command(), "beamsep", &mut missing);
    assert!(missing.is_empty(), "no help text: {missing:?}");
    Cli::command().debug_assert();
}

#[test]
fn a_list_flag_takes_commas_or_spaces_alike() {
    let dir = std::env::temp_dir();
    let fast = ["--set", "oscillator.speed_kmh=200", "--format", "csv"];
    let commas = stdout(&run_beamsep(
        &dir,
        &[&["convergence", "--modes", "4,6"][..], &fast[..]].concat(),
    ));
    let spaces = stdout(&run_beamsep(
        &dir,
        &[&["convergence", "--modes", "4", "6"][..], &fast[..]].concat(),
    ));
    assert_eq!(commas, spaces);
    let rows: Vec<&str> = commas.lines().filter(|l| !l.starts_with('#')).collect();
    assert_eq!(rows.len(), 3, "a header and two mode counts: {rows:?}");
    assert!(rows[1].starts_with("4,") && rows[2].starts_with("6,"));
}

#[test]
fn the_output_extension_decides_the_format_and_a_contradiction_is_refused() {
    let scratch = Scratch::new("conv", "extension");
    let dir = scratch.path();
    let quick = ["--set", "beam.modes=4", "--samples", "3"];
    let ran = run_beamsep(
        dir,
        &[&["run", "--output", "r.csv"][..], &quick[..]].concat(),
    );
    stdout(&ran);
    let csv = std::fs::read_to_string(dir.join("r.csv")).unwrap();
    assert!(csv.starts_with("# # beamsep "));
    assert!(csv.contains("\nt,xi,w_load,u,z,contact_force,w_midspan,a_midspan,in_contact\n"));

    let message = refusal(&run_beamsep(
        dir,
        &[
            &["run", "--output", "s.csv", "--format", "json"][..],
            &quick[..],
        ]
        .concat(),
    ));
    assert_eq!(
        message,
        "error: --format json contradicts --output s.csv: give a matching extension or leave --format out"
    );
    assert!(!dir.join("s.csv").exists());

    // Convergence has the same flag, text by default, and the old --json still works.
    let modes = ["--modes", "4", "--set", "oscillator.speed_kmh=200"];
    let text = stdout(&run_beamsep(
        dir,
        &[&["convergence"][..], &modes[..]].concat(),
    ));
    assert!(text.starts_with("modes  "), "{text}");
    let json = stdout(&run_beamsep(
        dir,
        &[&["convergence", "--json"][..], &modes[..]].concat(),
    ));
    let formatted = stdout(&run_beamsep(
        dir,
        &[&["convergence", "--format", "json"][..], &modes[..]].concat(),
    ));
    assert_eq!(json, formatted);
    let doc: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(doc["rows"][0]["modes"], 4);
    stdout(&run_beamsep(
        dir,
        &[&["convergence", "--output", "c.csv"][..], &modes[..]].concat(),
    ));
    let csv = std::fs::read_to_string(dir.join("c.csv")).unwrap();
    assert!(
        csv.contains("\nmodes,first_xi_start,first_xi_end,"),
        "{csv}"
    );
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_missing_presets_folder_and_a_frame_below_the_minimum_are_refused() {
    let dir = std::env::temp_dir();
    assert_eq!(
        refusal(&run_beamsep(&dir, &["presets", "--dir", "no/such/folder"])),
        "error: --dir no/such/folder: no such folder"
    );
    // The explorer's folder is checked when it starts, not at the first save (issue 24 item 19).
    assert_eq!(
        refusal(&run_beamsep(
            &dir,
            &["tui", "--presets-dir", "no/such/folder"]
        )),
        "error: --presets-dir no/such/folder: no such folder"
    );
    assert_eq!(
        refusal(&run_beamsep(&dir, &["render", "--width", "59"])),
        "error: --width 59 --height 24: a frame needs at least 60 columns and 16 rows"
    );
    // At the minimum the frame is drawn, with as many lines as rows.
    let frame = stdout(&run_beamsep(
        &dir,
        &[
            "render",
            "--width",
            "60",
            "--height",
            "16",
            "--set",
            "beam.modes=4",
        ],
    ));
    assert_eq!(frame.lines().count(), 16);
}

#[test]
fn a_misspelt_view_or_marker_gets_the_valid_ones() {
    let dir = std::env::temp_dir();
    let output = run_beamsep(&dir, &["render", "--view", "shap"]);
    let message = String::from_utf8_lossy(&output.stderr);
    assert!(
        message.contains("invalid value 'shap' for '--view <VIEW>'"),
        "{message}"
    );
    assert!(
        message.contains("a similar value exists: 'shape'"),
        "{message}"
    );
    let output = run_beamsep(&dir, &["render", "--marker", "brail"]);
    let message = String::from_utf8_lossy(&output.stderr);
    assert!(
        message.contains("a similar value exists: 'braille'"),
        "{message}"
    );
    assert!(message.contains("[possible values: braille, halfblock, ascii]"));
}

/// clap prints a flag's default itself (`[default: 5]`): a help text that says it too says it twice (issue 24 item 19).
#[test]
fn no_help_says_its_default_twice() {
    let command = Cli::command();
    for sub in command.get_subcommands() {
        for arg in sub.get_arguments() {
            let help = arg.get_help().map(ToString::to_string).unwrap_or_default();
            assert!(
                arg.get_default_values().is_empty() || !help.contains("(default: "),
                "beamsep {} --{}: {help}",
                sub.get_name(),
                arg.get_id()
            );
        }
    }
}

/// Without a terminal the explorer refuses, saying what to use instead, and writes nothing to standard output (no
/// escape codes into a file or a pipe; issue 24 item 19).
#[test]
fn the_explorer_without_a_terminal_refuses_and_writes_nothing() {
    let scratch = Scratch::new("conv", "no-terminal");
    let dir = scratch.path();
    for args in [&["tui"][..], &[], &["--preset", "fig05"]] {
        let message = refusal(&run_beamsep(dir, args));
        assert_eq!(
            message,
            "error: the explorer needs a terminal, and standard output is not one: for a script, `beamsep run`, \
             `sweep` or `render` write text",
            "beamsep {args:?}"
        );
    }
}

/// `-p`, `-s` and `-o` are `--preset`, `--set` and `--output`, and `--output -` is standard output, not a file named
/// "-" (issue 24 item 18).
#[test]
fn short_flags_and_a_dash_for_standard_output() {
    let scratch = Scratch::new("conv", "short-flags");
    let dir = scratch.path();
    let long = stdout(&run_beamsep(
        dir,
        &[
            "run",
            "--preset",
            "fig05",
            "--set",
            "beam.modes=3",
            "--samples",
            "3",
        ],
    ));
    let short = stdout(&run_beamsep(
        dir,
        &[
            "run",
            "-p",
            "fig05",
            "-s",
            "beam.modes=3",
            "--samples",
            "3",
            "-o",
            "-",
        ],
    ));
    assert_eq!(short, long);
    assert!(long.starts_with('{') && long.contains("\"name\": \"fig05\""));
    let svg = stdout(&run_beamsep(
        dir,
        &["plot", "-s", "beam.modes=3", "--output", "-"],
    ));
    assert!(svg.starts_with("<svg") || svg.starts_with("<?xml"), "{svg}");
    assert_eq!(
        std::fs::read_dir(dir).unwrap().count(),
        0,
        "no file named -"
    );
    let _ = std::fs::remove_dir_all(dir);
}

/// A misspelt command gets the nearest by edit distance, as misspelt keys and presets do: `rn` is `run`, not `render`
/// (issue 24 item 19).
#[test]
fn a_misspelt_command_gets_the_nearest() {
    let dir = std::env::temp_dir();
    for (typed, nearest) in [("rn", "'run'"), ("swep", "'sweep'"), ("rendr", "'render'")] {
        let output = run_beamsep(&dir, &[typed]);
        let message = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(2), "{message}");
        assert!(
            message.contains(&format!("unrecognized subcommand '{typed}'"))
                && message.contains(&format!("a similar subcommand exists: {nearest}\n")),
            "{message}"
        );
    }
}
