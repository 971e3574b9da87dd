//! The headless command line: run, sweep, render and list the same scenarios as the explorer, for scripts.

mod convergence;
mod explore;
mod figure;
mod info;
mod modes;
mod run;
mod sweep;

use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, bail};
use clap::{Args, Parser, Subcommand, ValueEnum};

use crate::view_section::{View, ViewName};
use beamsep_core::convergence::{CONVERGED_CHANGE, ConvergenceRow, mode_convergence};
use beamsep_core::input::{InputKind, read_text};
use beamsep_core::key_reference;
use beamsep_core::output;
use beamsep_core::present::labels::{UnitPrefix, layer_labels};
use beamsep_core::present::number::as_given;
use beamsep_core::scenario::{ContactLaw, Scenario, SetValue, Spacing, format_number};
use beamsep_core::schema;
use beamsep_core::simulation::{MAX_SAMPLES, Progress, RunOptions, simulate};
use beamsep_core::sweep::{Shard, SweepPlan, SweepProgress};

use convergence::{ConvergenceArgs, convergence};
use explore::{RenderArgs, TuiArgs, explore, render};
use figure::{PlotArgs, plot};
use info::{
    CompletionsArgs, KeysArgs, ManArgs, PresetsArgs, TrainCommand, completions, list_keys,
    list_presets, man_page, print_hslm,
};
use modes::{ModesArgs, modes};
use run::{RunArgs, run};
use sweep::{MergeArgs, SweepArgs, merge, sweep};

use crate::atomic_file::{AtomicFile, Existing, WriteError};
use crate::interrupt;
use crate::presets::{self, PresetSource};
use crate::tui::{self, ExplorerOptions, MarkerSet};

#[derive(Parser, Debug)]
#[command(
    name = "beamsep",
    version,
    about = "A beam under a moving oscillator that may lose contact and land again"
)]
#[command(
    long_about = "A beam under a moving oscillator that may lose contact and land again.\n\n\
    With no command, opens the terminal explorer: on the built-in default scenario, or on the one the explorer's \
    options name (`beamsep --preset fig05` is `beamsep tui --preset fig05`)."
)]
#[command(args_conflicts_with_subcommands = true)]
pub struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
    /// The explorer's options, for `beamsep` with no command.
    #[command(flatten)]
    explore: TuiArgs,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Open the terminal explorer (the default).
    Tui(TuiArgs),
    /// Run one scenario and write its events, series and summary.
    Run(RunArgs),
    /// Vary one numeric key (or two) and report each run's separation regions and summary.
    Sweep(SweepArgs),
    /// Join the parts of a sharded sweep (`sweep --shard I/N`) into the document of the whole sweep.
    Merge(MergeArgs),
    /// Print one frame of the explorer as plain text.
    Render(RenderArgs),
    /// Run the scenario at several mode counts and compare (the plastic impulse and force peaks depend on N).
    Convergence(ConvergenceArgs),
    /// List the presets built into the binary and those in a folder.
    Presets(PresetsArgs),
    /// Draw a view (or several, as panels), or a sweep's summaries, as an SVG figure for a paper.
    Plot(PlotArgs),
    /// List every key a preset may hold: unit, kind, default, range or choices, default sweep range.
    Keys(KeysArgs),
    /// Print the beam's natural frequencies in Hz, ascending (and with --shapes N its mode shapes).
    Modes(ModesArgs),
    /// Print the axle offsets of a standard train, for a preset's `train.offsets`.
    #[command(subcommand)]
    Train(TrainCommand),
    /// Print a shell completion script (see docs/guide.md for where each shell reads it).
    Completions(CompletionsArgs),
    /// Print a manual page (roff): beamsep(1) with the explorer's keys, or beamsep-COMMAND(1), e.g.
    /// `beamsep man run > ~/.local/share/man/man1/beamsep-run.1`.
    Man(ManArgs),
}

/// The scenario: a preset and edits of it.
#[derive(Args, Debug, Default)]
struct ScenarioArgs {
    /// A preset file (TOML, its .toml may be left out), or the name of a built-in preset (see `beamsep presets`),
    /// which comes first.
    #[arg(short, long, value_name = "FILE")]
    preset: Option<String>,
    /// Set one dotted key of the preset, e.g. --set oscillator.speed_kmh=260 (repeatable).
    #[arg(short, long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
}

impl ScenarioArgs {
    /// The preset with every `--set` applied, then validated once: the order of the assignments never matters. A
    /// value that does not even parse fails at once, naming its `--set`.
    fn scenario(&self) -> anyhow::Result<Scenario> {
        self.scenario_and_text().map(|(scenario, _, _)| scenario)
    }

    /// The scenario, the explorer's `[view]` settings (a `--set view.…` edits those), and the text of the preset it
    /// came from (None for the default scenario).
    fn scenario_and_text(&self) -> anyhow::Result<(Scenario, View, Option<String>)> {
        let (mut scenario, mut view, text) = match &self.preset {
            Some(spec) => {
                let loaded = presets::load_with_text(spec)?;
                (loaded.scenario, loaded.view, Some(loaded.text))
            }
            None => (Scenario::default(), View::default(), None),
        };
        for assignment in &self.set {
            let Some((key, value)) = assignment.split_once('=') else {
                bail!(
                    "--set {assignment}: expected KEY=VALUE, e.g. --set oscillator.speed_kmh=260"
                );
            };
            let key = key.trim();
            if key.starts_with("view.") {
                view.set(key, value)
            } else {
                scenario.assign(key, value)
            }
            .with_context(|| format!("--set {assignment}"))?;
            if key == "track.file" {
                presets::resolve_track_file(&mut scenario, Path::new(""));
            }
        }
        if let Err(error) = scenario.validate() {
            let named: Vec<String> = self
                .set
                .iter()
                .filter(|a| {
                    a.split_once('=')
                        .is_some_and(|(key, _)| error.fields().contains(&key.trim()))
                })
                .map(|a| format!("--set {a}"))
                .collect();
            return Err(match named.is_empty() {
                true => anyhow::Error::new(error),
                false => anyhow::Error::new(error).context(named.join(", ")),
            });
        }
        Ok((scenario, view, text))
    }
}

#[derive(Clone, Copy, Debug, PartialEq, ValueEnum)]
enum Format {
    Json,
    Csv,
}

/// Where a result goes.
#[derive(Args, Debug)]
struct OutputArgs {
    /// The output format (default: the --output file's extension, .json or .csv, else json).
    #[arg(long, value_enum)]
    format: Option<Format>,
    /// Write to this file instead of standard output ("-": standard output), never over an existing file without
    /// --force.
    #[arg(short, long, value_name = "FILE")]
    output: Option<PathBuf>,
    /// Allow --output to replace an existing file.
    #[arg(long)]
    force: bool,
}

/// A sample count from 2 to [`MAX_SAMPLES`], refused with the reason (memory) rather than run out of it.
fn parse_samples(text: &str) -> Result<usize, String> {
    let samples: usize = text
        .parse()
        .map_err(|_| format!("expected a whole number from 2 to {MAX_SAMPLES}"))?;
    if !(2..=MAX_SAMPLES).contains(&samples) {
        return Err(format!(
            "from 2 to {MAX_SAMPLES} samples: the series is held in memory, about 57 bytes a sample"
        ));
    }
    Ok(samples)
}

/// The views by name; clap lists them in the help and suggests the nearest for a misspelt one.
fn view_parser() -> impl clap::builder::TypedValueParser<Value = ViewName> {
    use clap::builder::TypedValueParser;
    clap::builder::PossibleValuesParser::new(ViewName::ALL.map(ViewName::name)).map(|name| {
        name.parse::<ViewName>()
            .expect("a possible value is a view's name")
    })
}

/// The glyph sets by name, listed in the help like [`view_parser`]'s views.
fn marker_parser() -> impl clap::builder::TypedValueParser<Value = MarkerSet> {
    use clap::builder::TypedValueParser;
    clap::builder::PossibleValuesParser::new(MarkerSet::ALL.map(MarkerSet::name)).map(|name| {
        name.parse::<MarkerSet>()
            .expect("a possible value is a glyph set's name")
    })
}

/// A folder a flag names, checked to exist when the command starts rather than when it is first used.
fn existing_folder(flag: &str, dir: &Path) -> anyhow::Result<()> {
    if dir.is_dir() {
        return Ok(());
    }
    bail!(
        "{flag} {}: {}",
        dir.display(),
        match dir.exists() {
            true => "not a folder",
            false => "no such folder",
        }
    )
}

/// The format the name of an `--output` file gives (`.json`, `.csv`), if any.
fn format_of_extension<F: ValueEnum>(output: Option<&Path>) -> Option<F> {
    let extension = output?.extension()?.to_str()?;
    F::from_str(extension, true).ok()
}

/// `--format` when given, else the one the `--output` file's extension names, else `default`; a `--format` that
/// contradicts the extension is refused rather than writing JSON into `x.csv`.
fn chosen_format<F: ValueEnum + PartialEq + Copy>(
    given: Option<F>,
    output: Option<&Path>,
    default: F,
) -> anyhow::Result<F> {
    let by_extension = format_of_extension::<F>(output);
    match (given, by_extension) {
        (Some(given), Some(named)) if given != named => bail!(
            "--format {} contradicts --output {}: give a matching extension or leave --format out",
            format_name(given),
            output
                .map(Path::display)
                .expect("an extension comes from --output")
        ),
        (Some(format), _) | (None, Some(format)) => Ok(format),
        (None, None) => Ok(default),
    }
}

fn format_name(format: impl ValueEnum) -> String {
    format
        .to_possible_value()
        .map_or_else(String::new, |v| v.get_name().to_string())
}

/// Parses the arguments, runs the command and turns any error into a message on stderr and a non-zero exit.
pub fn main() -> ExitCode {
    let args = scenario_flags_after_command(std::env::args_os().collect());
    let cli = Cli::try_parse_from(args).unwrap_or_else(|e| with_nearest_command(e).exit());
    let result = execute(cli);
    interrupt::end_if_interrupted();
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) if is_broken_pipe(&e) => ExitCode::SUCCESS,
        Err(e) => {
            // Not eprintln!, which panics when stderr is gone (the explorer's terminal hung up).
            let _ = writeln!(std::io::stderr(), "error: {e:#}");
            ExitCode::FAILURE
        }
    }
}

/// `beamsep --preset fig05 run` as `beamsep run --preset fig05`: the scenario's flags (`--preset`, `--set`, `-p`,
/// `-s`) given before a command that takes them are moved after it. Anything else is left for clap to parse or
/// refuse.
fn scenario_flags_after_command(args: Vec<std::ffi::OsString>) -> Vec<std::ffi::OsString> {
    let command = <Cli as clap::CommandFactory>::command();
    let takes_a_scenario = |name: &str| {
        command
            .find_subcommand(name)
            .is_some_and(|sub| sub.get_arguments().any(|a| a.get_id() == "preset"))
    };
    let scenario_flags: Vec<&clap::Arg> = command
        .get_arguments()
        .filter(|a| a.get_id() == "preset" || a.get_id() == "set")
        .collect();
    // How many words a leading flag takes: 2 for `--preset X`, 1 for `--preset=X` or `-pX`, None for another word.
    let flag_words = |word: &str| {
        scenario_flags.iter().find_map(|arg| {
            let long = arg.get_long().map(|l| format!("--{l}"));
            let short = arg.get_short().map(|s| format!("-{s}"));
            [long, short].into_iter().flatten().find_map(|flag| {
                match word.strip_prefix(flag.as_str()) {
                    Some("") => Some(2),
                    Some(rest) if rest.starts_with('=') || !flag.starts_with("--") => Some(1),
                    _ => None,
                }
            })
        })
    };
    let mut at = 1;
    while let Some(words) = args.get(at).and_then(|w| w.to_str()).and_then(flag_words) {
        at += words;
    }
    match args.get(at).and_then(|w| w.to_str()) {
        Some(name) if at > 1 && at < args.len() && takes_a_scenario(name) => {
            let mut moved = vec![args[0].clone(), args[at].clone()];
            moved.extend_from_slice(&args[1..at]);
            moved.extend_from_slice(&args[at + 1..]);
            moved
        }
        _ => args,
    }
}

/// An unknown command with the nearest commands by edit distance as its tip (`rn`: `run`), the one measure the other
/// "did you mean"s use; clap's own similarity would offer `render`.
fn with_nearest_command(mut error: clap::Error) -> clap::Error {
    use clap::error::{ContextKind, ContextValue, ErrorKind};
    let Some(ContextValue::String(typed)) = (error.kind() == ErrorKind::InvalidSubcommand)
        .then(|| error.get(ContextKind::InvalidSubcommand))
        .flatten()
    else {
        return error;
    };
    let command = <Cli as clap::CommandFactory>::command();
    let names = command.get_subcommands().map(clap::Command::get_name);
    let near: Vec<String> = beamsep_core::suggest::nearest(typed, names)
        .into_iter()
        .map(String::from)
        .collect();
    match near.is_empty() {
        true => error.remove(ContextKind::SuggestedSubcommand),
        false => error.insert(
            ContextKind::SuggestedSubcommand,
            ContextValue::Strings(near),
        ),
    };
    error
}

/// A reader that closed the pipe (`beamsep run | head`) has all it wants: that ends quietly.
fn is_broken_pipe(e: &anyhow::Error) -> bool {
    use std::io::ErrorKind::BrokenPipe;
    e.chain().any(|cause| {
        cause
            .downcast_ref::<std::io::Error>()
            .is_some_and(|io| io.kind() == BrokenPipe)
            || cause
                .downcast_ref::<output::OutputError>()
                .is_some_and(output::OutputError::is_broken_pipe)
            || cause
                .downcast_ref::<serde_json::Error>()
                .is_some_and(|j| j.io_error_kind() == Some(BrokenPipe))
    })
}

fn execute(cli: Cli) -> anyhow::Result<()> {
    let command = cli.command.unwrap_or(Command::Tui(cli.explore));
    // Every command stops cleanly on a signal, the explorer too (where Ctrl-C is a key in raw mode, so a signal comes
    // from outside: `kill`, a closed terminal).
    interrupt::install().context("cannot watch for Ctrl-C (SIGINT, SIGTERM, SIGHUP)")?;
    match command {
        Command::Tui(args) => explore(args),
        Command::Run(args) => run(args),
        Command::Sweep(args) => sweep(args),
        Command::Merge(args) => merge(args),
        Command::Render(args) => render(args),
        Command::Convergence(args) => convergence(args),
        Command::Presets(args) => list_presets(args),
        Command::Plot(args) => plot(args),
        Command::Keys(args) => list_keys(args),
        Command::Modes(args) => modes(args),
        Command::Train(TrainCommand::Hslm(args)) => print_hslm(args),
        Command::Completions(args) => completions(args),
        Command::Man(args) => man_page(args),
    }
}

/// A progress bar of `length` steps drawn by `template` on stderr, when stderr is a terminal (a script's log gets
/// none).
fn progress_bar(length: u64, template: &str) -> Option<indicatif::ProgressBar> {
    std::io::stderr().is_terminal().then(|| {
        let bar = indicatif::ProgressBar::new(length);
        bar.set_style(
            indicatif::ProgressStyle::with_template(template)
                .expect("the progress template is valid"),
        );
        bar
    })
}

/// A sweep saved as JSON (`--sweep FILE`), read and checked, with a warning when another version wrote it.
fn read_saved_sweep(path: &Path) -> anyhow::Result<output::SavedSweep> {
    let shown = path.display();
    let text =
        read_text(path, InputKind::SavedResult).with_context(|| format!("--sweep {shown}"))?;
    let saved = output::read_sweep_json(&text).with_context(|| format!("--sweep {shown}"))?;
    if saved.version != env!("CARGO_PKG_VERSION") {
        eprintln!(
            "warning: --sweep {shown}: written by beamsep {}, read by {}",
            saved.version,
            env!("CARGO_PKG_VERSION")
        );
    }
    Ok(saved)
}

/// What made an output: this program's version and the scenario as it ran.
fn provenance(scenario: &Scenario) -> output::Provenance<'_> {
    output::Provenance {
        version: env!("CARGO_PKG_VERSION"),
        scenario,
    }
}

impl OutputArgs {
    /// The format and where the result goes, checked before the work.
    fn open(&self) -> anyhow::Result<(Format, Destination)> {
        let format = chosen_format(self.format, self.output.as_deref(), Format::Json)?;
        Ok((
            format,
            Destination::open(self.output.as_deref(), self.force)?,
        ))
    }
}

/// Whether an `--output` names standard output: `-`, as for most programs that write a file.
fn is_stdout(output: &Path) -> bool {
    output.as_os_str() == "-"
}

/// Where a result goes: standard output, or the file of `--output`, made (as a temporary file beside it) before the
/// work, so that a folder that cannot be written or a file that exists (without --force) stops the command at once
/// rather than after a sweep. The file is written atomically: a failure or an interrupt never leaves half of it, and
/// an existing file is kept unless --force, even one created while the result was written.
enum Destination {
    Stdout,
    File { file: AtomicFile, path: PathBuf },
}

impl Destination {
    fn open(output: Option<&Path>, force: bool) -> anyhow::Result<Destination> {
        let Some(path) = output.filter(|path| !is_stdout(path)) else {
            return Ok(Destination::Stdout);
        };
        let existing = if force {
            Existing::Replace
        } else {
            Existing::Keep
        };
        match AtomicFile::create(path, existing) {
            Ok(file) => Ok(Destination::File {
                file,
                path: path.to_path_buf(),
            }),
            Err(e) => Err(output_error(path, e)),
        }
    }

    fn write(self, write: impl FnOnce(&mut dyn Write) -> anyhow::Result<()>) -> anyhow::Result<()> {
        match self {
            Destination::Stdout => {
                let mut out = std::io::BufWriter::new(std::io::stdout().lock());
                write(&mut out)?;
                Ok(out.flush()?)
            }
            Destination::File { file, path } => {
                file.write(write).map_err(|e| output_error(&path, e))
            }
        }
    }
}

/// An error of `--output`, naming the flag and the path.
fn output_error(path: &Path, e: WriteError<anyhow::Error>) -> anyhow::Error {
    let shown = path.display();
    match e {
        WriteError::Exists => {
            anyhow::anyhow!("--output {shown}: the file exists; pass --force to replace it")
        }
        WriteError::Write(e) => e.context(format!("--output {shown}")),
        WriteError::Io(e) => anyhow::Error::new(e).context(format!("--output {shown}")),
    }
}
