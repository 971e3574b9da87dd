//! The headless command line: run, sweep, render and list the same scenarios as the explorer, for scripts.

use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, bail};
use clap::{Args, Parser, Subcommand, ValueEnum};

use crate::view_section::{View, ViewName};
use beamsep_core::convergence::{CONVERGED_CHANGE, ConvergenceRow, mode_convergence};
use beamsep_core::input::{InputKind, read_text};
use beamsep_core::keys;
use beamsep_core::output;
use beamsep_core::present::labels::{UnitPrefix, layer_labels};
use beamsep_core::present::number::as_given;
use beamsep_core::scenario::{ContactLaw, Scenario, SetValue, Spacing, format_number};
use beamsep_core::schema;
use beamsep_core::simulation::{MAX_SAMPLES, Progress, RunOptions, simulate};
use beamsep_core::sweep::{Shard, SweepPlan, SweepProgress};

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
    /// Print the axle offsets of a standard train, for a preset's `train.offsets`.
    #[command(subcommand)]
    Train(TrainCommand),
    /// Print a shell completion script (see docs/guide.md for where each shell reads it).
    Completions(CompletionsArgs),
    /// Print the manual page (roff), e.g. `beamsep man > ~/.local/share/man/man1/beamsep.1`.
    Man,
}

#[derive(Subcommand, Debug)]
enum TrainCommand {
    /// The Eurocode high-speed load model HSLM-A1 … A10 (EN 1991-2 Annex E, Table E.1): its axle offsets as a
    /// `[train]` section, with its coaches and axle load in a comment.
    Hslm(HslmArgs),
}

#[derive(Clone, Copy, Debug, ValueEnum)]
enum OffsetsFormat {
    /// A `[train]` section to append to a preset.
    Toml,
    /// One `train.offsets=[…]` assignment, for `--set`.
    Set,
}

#[derive(Args, Debug)]
struct HslmArgs {
    /// The train: A1 to A10 (HSLM-A1 and lower case are accepted too).
    #[arg(value_name = "TRAIN")]
    name: String,
    /// A `[train]` section, or the value of one `--set`.
    #[arg(long, value_enum, default_value = "toml")]
    format: OffsetsFormat,
}

#[derive(Args, Debug)]
struct CompletionsArgs {
    /// The shell to complete for.
    #[arg(value_enum)]
    shell: clap_complete::Shell,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
enum KeysFormat {
    Text,
    Json,
    /// A JSON Schema of the preset format, for TOML editors (Taplo, Even Better TOML).
    JsonSchema,
}

#[derive(Args, Debug)]
struct KeysArgs {
    /// A table for people, the keys as JSON, or a JSON Schema of the preset format.
    #[arg(long, value_enum, default_value = "text")]
    format: KeysFormat,
}

/// The scenario: a preset and edits of it.
#[derive(Args, Debug, Default)]
struct ScenarioArgs {
    /// A preset file (TOML), or the name of a built-in preset (see `beamsep presets`).
    #[arg(long, value_name = "FILE")]
    preset: Option<String>,
    /// Set one dotted key of the preset, e.g. --set oscillator.speed_kmh=260 (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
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

#[derive(Args, Debug)]
struct TuiArgs {
    #[command(flatten)]
    scenario: ScenarioArgs,
    /// Open on this view instead of the preset's.
    #[arg(long, value_parser = view_parser())]
    view: Option<ViewName>,
    /// Plot glyphs (default: braille, or ascii when the locale is not UTF-8).
    #[arg(long, value_parser = marker_parser())]
    marker: Option<MarkerSet>,
    /// A folder whose .toml files the preset picker lists (besides the current directory's), and where presets are
    /// saved instead of the current directory.
    #[arg(long, value_name = "DIR")]
    presets_dir: Option<PathBuf>,
    /// Open on the map of the sweep saved in this file (the JSON of `beamsep sweep` or `beamsep merge`), without
    /// running it; the scenario is the file's, and an edit runs the sweep anew.
    #[arg(long, value_name = "SWEEP.json", conflicts_with_all = ["preset", "set"])]
    sweep: Option<PathBuf>,
}

#[derive(Clone, Copy, Debug, PartialEq, ValueEnum)]
enum Format {
    Json,
    Csv,
}

#[derive(Clone, Copy, Debug, PartialEq, ValueEnum)]
enum ConvergenceFormat {
    /// A table for people, with a note on what converges.
    Text,
    Json,
    Csv,
}

/// Where a result goes.
#[derive(Args, Debug)]
struct OutputArgs {
    /// The output format (default: the --output file's extension, .json or .csv, else json).
    #[arg(long, value_enum)]
    format: Option<Format>,
    /// Write to this file instead of standard output (never over an existing file without --force).
    #[arg(long, value_name = "FILE")]
    output: Option<PathBuf>,
    /// Allow --output to replace an existing file.
    #[arg(long)]
    force: bool,
}

#[derive(Args, Debug)]
struct RunArgs {
    #[command(flatten)]
    scenario: ScenarioArgs,
    /// Number of uniform time samples in the series, from 2 to 1000000 (the series is held in memory).
    #[arg(long, default_value_t = 1001, value_parser = parse_samples)]
    samples: usize,
    #[command(flatten)]
    output: OutputArgs,
}

#[derive(Args, Debug)]
struct SweepArgs {
    #[command(flatten)]
    scenario: ScenarioArgs,
    #[command(flatten)]
    range: SweepRangeArgs,
    /// Run only the I-th of N interleaved parts of the sweep (I from 1 to N), as JSON for `beamsep merge`.
    #[arg(long, value_name = "I/N")]
    shard: Option<Shard>,
    #[command(flatten)]
    output: OutputArgs,
}

/// What a sweep varies: the key and its values, and the layers (an overlay key, or a second swept key).
#[derive(Args, Debug, Default)]
struct SweepRangeArgs {
    /// The numeric key to vary (default: the preset's sweep.param), e.g. oscillator.speed_kmh, oscillator.stiffness,
    /// oscillator.mass_ratio (m_u/m_s at the same total mass); `beamsep keys` lists the sweepable keys.
    #[arg(long, value_name = "KEY")]
    param: Option<String>,
    /// First value (default: the preset's sweep.from for its own sweep.param, else the key's default sweep range).
    #[arg(long, allow_negative_numbers = true)]
    from: Option<f64>,
    /// Last value (default as for --from).
    #[arg(long, allow_negative_numbers = true)]
    to: Option<f64>,
    /// Number of values from --from to --to, both included (default: the preset's sweep.steps); a whole-number key
    /// (beam.modes) runs each value rounded, a count met twice once
    #[arg(long)]
    steps: Option<usize>,
    /// How the values are spaced: linear, log (evenly in the logarithm; --from and --to > 0), or auto, the key's
    /// default (log for stiffnesses and tolerances; `beamsep keys`). Default: the preset's sweep.spacing for its own
    /// sweep.param, else auto. The output's scenario records the spacing used.
    #[arg(long, value_name = "SPACING")]
    spacing: Option<Spacing>,
    /// A second key whose values are overlaid as layers (default: none unless the preset has one; "" for none).
    #[arg(long, value_name = "KEY")]
    overlay: Option<String>,
    /// The overlay's values, comma or space separated: velocity-matching,plastic or velocity-matching plastic.
    #[arg(long, value_name = "A,B,...", value_delimiter = ',', num_args = 1..)]
    overlay_values: Vec<String>,
    /// A second numeric key to sweep, for a 2-D sweep: every value of --param at every value of --param2 (not with
    /// --overlay).
    #[arg(long, value_name = "KEY", conflicts_with = "overlay")]
    param2: Option<String>,
    /// First value of --param2 (default: the key's default sweep range).
    #[arg(long, allow_negative_numbers = true, requires = "param2")]
    from2: Option<f64>,
    /// Last value of --param2 (default: the key's default sweep range).
    #[arg(long, allow_negative_numbers = true, requires = "param2")]
    to2: Option<f64>,
    /// Number of values of --param2, spaced as its key's default (default: 5).
    #[arg(long, requires = "param2", default_value_t = 5)]
    steps2: usize,
}

impl SweepRangeArgs {
    /// Whether any flag of the sweep was given (else the preset's `[sweep]` is the sweep).
    fn is_given(&self) -> bool {
        self.param.is_some()
            || self.from.is_some()
            || self.to.is_some()
            || self.steps.is_some()
            || self.spacing.is_some()
            || self.overlay.is_some()
            || !self.overlay_values.is_empty()
            || self.param2.is_some()
    }
}

#[derive(Args, Debug)]
struct MergeArgs {
    /// The JSON parts `sweep --shard I/N` wrote, in any order.
    #[arg(value_name = "PART.json", required = true)]
    parts: Vec<PathBuf>,
    /// Write to this file instead of standard output (never over an existing file without --force).
    #[arg(long, value_name = "FILE")]
    output: Option<PathBuf>,
    /// Allow --output to replace an existing file.
    #[arg(long)]
    force: bool,
}

#[derive(Args, Debug)]
struct RenderArgs {
    #[command(flatten)]
    scenario: ScenarioArgs,
    /// The view to draw (default: the preset's view.open).
    #[arg(long, value_parser = view_parser())]
    view: Option<ViewName>,
    /// Frame width in columns (at least the explorer's minimum, 60).
    #[arg(long, default_value_t = 80, value_parser = clap::value_parser!(u16).range(1..=1000))]
    width: u16,
    /// Frame height in rows (at least the explorer's minimum, 16).
    #[arg(long, default_value_t = 24, value_parser = clap::value_parser!(u16).range(1..=1000))]
    height: u16,
    /// Plot glyphs (default: braille, or ascii when the locale is not UTF-8).
    #[arg(long, value_parser = marker_parser())]
    marker: Option<MarkerSet>,
    /// Draw the map of the sweep saved in this file (the JSON of `beamsep sweep` or `beamsep merge`), without
    /// running it; the scenario is the file's, the view the map unless --view says another.
    #[arg(long, value_name = "SWEEP.json", conflicts_with_all = ["preset", "set"])]
    sweep: Option<PathBuf>,
}

#[derive(Args, Debug)]
struct ConvergenceArgs {
    #[command(flatten)]
    scenario: ScenarioArgs,
    /// The mode counts to compare, comma or space separated: 5,10,20 or 5 10 20.
    #[arg(long, value_delimiter = ',', num_args = 1.., default_values_t = [5, 10, 20, 40, 80])]
    modes: Vec<usize>,
    /// The output format (default: the --output file's extension, .json or .csv, else text).
    #[arg(long, value_enum)]
    format: Option<ConvergenceFormat>,
    /// The same as --format json (kept for older scripts).
    #[arg(long, hide = true, conflicts_with = "format")]
    json: bool,
    /// Write to this file instead of standard output (never over an existing file without --force).
    #[arg(long, value_name = "FILE")]
    output: Option<PathBuf>,
    /// Allow --output to replace an existing file.
    #[arg(long)]
    force: bool,
}

#[derive(Args, Debug)]
struct PresetsArgs {
    /// Also list the .toml files of this folder, which must exist (the current directory's are always listed).
    #[arg(long, value_name = "DIR")]
    dir: Option<PathBuf>,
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

/// What `plot` draws: a view of the explorer, or a sweep's summaries.
#[derive(Clone, Copy, Debug, PartialEq)]
enum PlotView {
    Scenario(ViewName),
    SweepSummary,
    SweepMap,
}

/// The explorer's views and the sweep-summary views by name, listed in the help.
fn plot_view_parser() -> impl clap::builder::TypedValueParser<Value = PlotView> {
    use clap::builder::TypedValueParser;
    let names = ViewName::ALL
        .map(ViewName::name)
        .into_iter()
        .chain(["sweep-summary", "sweep-map"]);
    clap::builder::PossibleValuesParser::new(names).map(|name| match name.as_str() {
        "sweep-summary" => PlotView::SweepSummary,
        "sweep-map" => PlotView::SweepMap,
        view => PlotView::Scenario(view.parse().expect("a possible value is a view's name")),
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
    let cli = Cli::parse();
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
        Command::Train(TrainCommand::Hslm(args)) => print_hslm(args),
        Command::Completions(args) => completions(args),
        Command::Man => man_page(),
    }
}

fn print_hslm(args: HslmArgs) -> anyhow::Result<()> {
    use beamsep_core::hslm::{HSLM_A, HslmTrain};
    use beamsep_core::scenario::GRAVITY;
    let Some(train) = HslmTrain::find(&args.name) else {
        let names: Vec<&str> = HSLM_A.iter().map(|t| t.name).collect();
        bail!(
            "'{}' is not an HSLM-A train: expected one of {}",
            args.name,
            names.join(", ")
        );
    };
    let offsets: Vec<String> = train
        .axle_offsets()
        .iter()
        .map(|x| format_number(*x))
        .collect();
    let list = format!("[{}]", offsets.join(", "));
    let mut out = std::io::stdout().lock();
    match args.format {
        OffsetsFormat::Set => writeln!(out, "train.offsets={list}")?,
        OffsetsFormat::Toml => {
            let kn = train.axle_load / 1e3;
            writeln!(
                out,
                "# HSLM-{} (EN 1991-2 Annex E, Table E.1): N = {} intermediate coaches of D = {} m, bogie axle spacing \
                 d = {} m,\n# P = {kn} kN on each of {} axles over {} m. Every offset is a copy of [oscillator]: P is \
                 (m_s + m_u) g,\n# i.e. m_s + m_u = {} kg.\n[train]\noffsets = {list}",
                train.name,
                train.coaches,
                format_number(train.coach_length),
                format_number(train.bogie_axle_spacing),
                train.axle_count(),
                format_number(train.length()),
                format_number((train.axle_load / GRAVITY * 10.0).round() / 10.0),
            )?
        }
    }
    out.flush()?;
    Ok(())
}

fn completions(args: CompletionsArgs) -> anyhow::Result<()> {
    let mut command = <Cli as clap::CommandFactory>::command();
    let mut out = std::io::stdout().lock();
    clap_complete::generate(args.shell, &mut command, "beamsep", &mut out);
    out.flush()?;
    Ok(())
}

fn man_page() -> anyhow::Result<()> {
    let command = <Cli as clap::CommandFactory>::command();
    let mut out = std::io::stdout().lock();
    clap_mangen::Man::new(command).render(&mut out)?;
    out.flush()?;
    Ok(())
}

fn list_keys(args: KeysArgs) -> anyhow::Result<()> {
    let mut out = std::io::stdout().lock();
    match args.format {
        KeysFormat::Text => out.write_all(keys::keys_text().as_bytes())?,
        KeysFormat::Json => {
            serde_json::to_writer_pretty(&mut out, &keys::keys_json())?;
            writeln!(out)?;
        }
        KeysFormat::JsonSchema => {
            serde_json::to_writer_pretty(&mut out, &keys::json_schema())?;
            writeln!(out)?;
        }
    }
    Ok(())
}

fn explore(args: TuiArgs) -> anyhow::Result<()> {
    let (scenario, mut view, original, saved_sweep) = match &args.sweep {
        Some(path) => {
            let (scenario, view, saved) = saved_sweep_scenario(path)?;
            (scenario, view, None, Some(saved))
        }
        None => {
            let (scenario, view, original) = args.scenario.scenario_and_text()?;
            (scenario, view, original, None)
        }
    };
    if let Some(open) = args.view {
        view.open = open;
    }
    tui::run_explorer(
        scenario,
        view,
        ExplorerOptions {
            marker: MarkerSet::resolve(args.marker),
            presets_dir: args.presets_dir,
            original,
            saved_sweep,
        },
    )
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

/// The explorer's scenario and view for a saved sweep: the file's scenario, validated as a preset is, opening on the
/// map; with the file's name, which the map shows.
fn saved_sweep_scenario(
    path: &Path,
) -> anyhow::Result<(Scenario, View, (String, output::SavedSweep))> {
    let saved = read_saved_sweep(path)?;
    let scenario = saved.scenario.clone();
    scenario
        .validate()
        .with_context(|| format!("--sweep {}: its scenario", path.display()))?;
    tui::update::check_saved_sweep(&scenario, &saved)
        .map_err(|e| anyhow::anyhow!("--sweep {}: {e}", path.display()))?;
    let view = View {
        open: ViewName::Map,
        ..View::default()
    };
    let name = path.file_name().map_or_else(
        || path.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    );
    Ok((scenario, view, (name, saved)))
}

fn run(args: RunArgs) -> anyhow::Result<()> {
    let scenario = args.scenario.scenario()?;
    let (format, destination) = args.output.open()?;
    // On a terminal, a bar of the run's time reached (t / t_end: x/L for one wheel at constant speed and no
    // after_exit) with the time left; in thousandths, so that a 1 % report moves it.
    let bar = std::io::stderr().is_terminal().then(|| {
        let bar = indicatif::ProgressBar::new(1000);
        bar.set_style(
            indicatif::ProgressStyle::with_template(
                "{bar:40} {msg} of the run, {elapsed} elapsed, ~{eta} left",
            )
            .expect("the progress template is valid"),
        );
        bar
    });
    let report = |xi: f64| {
        if let Some(bar) = &bar {
            bar.set_position((xi * 1000.0).round() as u64);
            bar.set_message(format!("{:.0} %", 100.0 * xi));
        }
    };
    let result = interrupt::cancellable(|cancel| {
        simulate(
            &scenario,
            &RunOptions {
                samples: args.samples,
                cancel: Some(cancel),
                progress: bar.is_some().then_some(Progress(&report)),
                ..RunOptions::default()
            },
        )
    });
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }
    let result = result?;
    for warning in &result.warnings {
        eprintln!("warning: {warning}");
    }
    let provenance = provenance(&scenario);
    destination.write(|out| match format {
        Format::Json => Ok(output::write_run_json(&result, &provenance, out)?),
        Format::Csv => Ok(output::write_run_csv(&result, &provenance, out)?),
    })
}

fn sweep(args: SweepArgs) -> anyhow::Result<()> {
    let scenario = args.scenario.scenario()?;
    let (swept, plan) = sweep_plan(scenario, &args.range)?;
    let (format, destination) = args.output.open()?;
    if args.shard.is_some() && format != Format::Json {
        bail!("--shard writes JSON parts for `beamsep merge`: leave out --format csv");
    }
    let bar = std::io::stderr().is_terminal().then(|| {
        let bar = indicatif::ProgressBar::new(plan.part_run_count(args.shard) as u64);
        bar.set_style(
            indicatif::ProgressStyle::with_template(
                "{bar:40} {pos}/{len} runs, {elapsed} elapsed, ~{eta} left",
            )
            .expect("the progress template is valid"),
        );
        bar
    });
    let progress = |_: SweepProgress| {
        if let Some(bar) = &bar {
            bar.inc(1);
        }
    };
    let layers =
        interrupt::cancellable(|cancel| plan.run_part(args.shard, &progress, Some(cancel)));
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }
    let layers = layers?;
    warn_of_failed_runs(&plan.param, plan.param2.as_deref(), &layers);
    let provenance = provenance(&swept);
    let shard = args.shard;
    destination.write(|out| match format {
        Format::Json => Ok(output::write_sweep_json(
            &plan,
            &layers,
            shard,
            &provenance,
            out,
        )?),
        Format::Csv => Ok(output::write_sweep_csv(&plan, &layers, &provenance, out)?),
    })
}

/// A warning on stderr for each run that failed or warned, naming its value and layer.
fn warn_of_failed_runs(
    param: &str,
    param2: Option<&str>,
    layers: &[beamsep_core::sweep::SweepLayer],
) {
    for (layer, run) in layers
        .iter()
        .flat_map(|l| l.runs.iter().map(move |r| (l, r)))
    {
        let label = match (&layer.overlay_value, layer.value2, param2) {
            (Some(value), _, _) => format!(" ({value})"),
            (None, Some(value2), Some(param2)) => format!(" ({param2} = {})", as_given(value2)),
            _ => String::new(),
        };
        let value = as_given(run.value);
        if let Some(e) = &run.error {
            eprintln!("warning: {param} = {value}{label}: {e}");
        }
        for w in &run.warnings {
            eprintln!("warning: {param} = {value}{label}: {w}");
        }
    }
}

/// The range of a swept key: the flags where given; for another key than the preset's own sweep its default sweep
/// range, never the preset's.
fn key_range(
    key: &str,
    (from, to): (Option<f64>, Option<f64>),
    flags: &str,
) -> anyhow::Result<(f64, f64)> {
    let sweepable = schema::find(key).filter(|k| k.sweepable);
    match (from, to, sweepable.map(|k| k.sweep_range)) {
        (Some(from), Some(to), _) => Ok((from, to)),
        (from, to, Some(Some((default_from, default_to)))) => {
            Ok((from.unwrap_or(default_from), to.unwrap_or(default_to)))
        }
        (_, _, Some(None)) => {
            bail!("{key} has no default sweep range: give one with {flags}")
        }
        // Not a sweepable key: the plan refuses it, listing the sweepable keys.
        (_, _, None) => Ok((0.0, 0.0)),
    }
}

/// The sweep the flags describe over the scenario's own `[sweep]`, checked: the scenario as swept (its `[sweep]`
/// section is the sweep that ran, so an output reruns as a preset) and the plan.
fn sweep_plan(scenario: Scenario, args: &SweepRangeArgs) -> anyhow::Result<(Scenario, SweepPlan)> {
    let mut spec = scenario.sweep.clone();
    if let Some(param) = args.param.as_ref().filter(|p| **p != spec.param) {
        spec.param.clone_from(param);
        (spec.from, spec.to) = key_range(param, (args.from, args.to), "--from and --to")
            .with_context(|| format!("--param {param}"))?;
        spec.spacing = Spacing::Auto;
    } else {
        spec.from = args.from.unwrap_or(spec.from);
        spec.to = args.to.unwrap_or(spec.to);
    }
    spec.steps = args.steps.unwrap_or(spec.steps);
    if spec.steps == 0 {
        bail!("--steps must be at least 1");
    }
    spec.spacing = args.spacing.unwrap_or(spec.spacing);
    spec.check_spacing()?;
    spec.spacing = spec.spacing_used();
    match &args.overlay {
        Some(key) => {
            spec.overlay.clone_from(key);
            spec.overlay_values = args
                .overlay_values
                .iter()
                .map(|v| SetValue::Text(v.clone()))
                .collect();
            if !key.is_empty() && spec.overlay_values.is_empty() {
                bail!(
                    "--overlay {key} needs --overlay-values, e.g. --overlay-values velocity-matching,plastic"
                );
            }
        }
        None if !args.overlay_values.is_empty() => bail!("--overlay-values needs --overlay KEY"),
        // A sweep named on the command line has no overlay unless it asks for one.
        None if args.param.is_some() || args.param2.is_some() => spec.overlay.clear(),
        None => {}
    }
    let plan = match &args.param2 {
        Some(param2) => {
            if args.steps2 == 0 {
                bail!("--steps2 must be at least 1");
            }
            let (from2, to2) = key_range(param2, (args.from2, args.to2), "--from2 and --to2")
                .with_context(|| format!("--param2 {param2}"))?;
            let second = beamsep_core::scenario::Sweep {
                param: param2.clone(),
                from: from2,
                to: to2,
                steps: args.steps2,
                spacing: Spacing::Auto,
                ..spec.clone()
            };
            second
                .check_spacing()
                .with_context(|| format!("--param2 {param2} (spaced as its key's default)"))?;
            SweepPlan::grid(
                &scenario,
                (&spec.param, &spec.values()),
                (param2, &second.values()),
            )
            .with_context(|| format!("--param2 {param2}"))?
        }
        None => {
            let overlay = (!spec.overlay.is_empty())
                .then_some((spec.overlay.as_str(), spec.overlay_values.as_slice()));
            SweepPlan::new(&scenario, &spec.param, &spec.values(), overlay)?
        }
    };
    let swept = Scenario {
        sweep: spec,
        ..scenario
    };
    Ok((swept, plan))
}

fn merge(args: MergeArgs) -> anyhow::Result<()> {
    let parts = args
        .parts
        .iter()
        .map(|path| {
            let text = read_text(path, InputKind::SavedResult)
                .with_context(|| format!("{}", path.display()))?;
            Ok((path.display().to_string(), text))
        })
        .collect::<anyhow::Result<Vec<_>>>()?;
    let merged = output::merge_sweep_parts(&parts)?;
    Destination::open(args.output.as_deref(), args.force)?
        .write(|out| Ok(out.write_all(merged.as_bytes())?))
}

fn render(args: RenderArgs) -> anyhow::Result<()> {
    use tui::view::{MIN_HEIGHT, MIN_WIDTH};
    if args.width < MIN_WIDTH || args.height < MIN_HEIGHT {
        bail!(
            "--width {} --height {}: a frame needs at least {MIN_WIDTH} columns and {MIN_HEIGHT} rows",
            args.width,
            args.height
        );
    }
    let (scenario, mut view, saved) = match &args.sweep {
        Some(path) => {
            let (scenario, view, saved) = saved_sweep_scenario(path)?;
            (scenario, view, Some(saved))
        }
        None => {
            let (scenario, view, _) = args.scenario.scenario_and_text()?;
            (scenario, view, None)
        }
    };
    if let Some(open) = args.view {
        view.open = open;
    }
    let frame = tui::render_frame_with_sweep(
        &scenario,
        &view,
        args.width,
        args.height,
        MarkerSet::resolve(args.marker),
        saved,
    )?;
    let mut out = std::io::stdout().lock();
    out.write_all(frame.as_bytes())?;
    if !frame.ends_with('\n') {
        out.write_all(b"\n")?;
    }
    out.flush()?;
    Ok(())
}

fn convergence(args: ConvergenceArgs) -> anyhow::Result<()> {
    let scenario = args.scenario.scenario()?;
    for &modes in &args.modes {
        let mut s = scenario.clone();
        s.set("beam.modes", &modes.to_string())
            .with_context(|| format!("--modes {modes}"))?;
    }
    let given = args.format.or(args.json.then_some(ConvergenceFormat::Json));
    let format = chosen_format(given, args.output.as_deref(), ConvergenceFormat::Text)?;
    let destination = Destination::open(args.output.as_deref(), args.force)?;
    let rows = mode_convergence(&scenario, &args.modes)?;
    let provenance = provenance(&scenario);
    let write = |out: &mut dyn Write| match format {
        ConvergenceFormat::Json => Ok(output::write_convergence_json(&rows, &provenance, out)?),
        ConvergenceFormat::Csv => Ok(output::write_convergence_csv(&rows, &provenance, out)?),
        ConvergenceFormat::Text => write_convergence_table(&rows, scenario.contact.law, out),
    };
    destination.write(write)
}

/// The convergence rows as a table for people, and what they mean.
fn write_convergence_table(
    rows: &[ConvergenceRow],
    law: ContactLaw,
    out: &mut dyn Write,
) -> anyhow::Result<()> {
    writeln!(
        out,
        "{:>5}  {:>21}  {:>5}  {:>12}  {:>15}  {:>13}  {:>6}  integrator",
        "modes", "first flight x/L", "count", "min w (mm)", "max f_c (N)", "1st impulse", "steps"
    )?;
    for r in rows {
        let flight = r.first_separation.map_or("none".to_string(), |i| {
            format!("{:.4} - {:.4}", i.xi_start, i.xi_end)
        });
        let impulse = r
            .first_impulse
            .map_or("-".to_string(), |p| format!("{p:.4} N s"));
        let bound = if r.complete {
            ""
        } else {
            "  (stopped at a bound)"
        };
        writeln!(
            out,
            "{:>5}  {flight:>21}  {:>5}  {:>12.4}  {:>15.1}  {impulse:>13}  {:>6}  {}{bound}",
            r.modes,
            r.separation_count,
            r.min_w_load * 1e3,
            r.max_contact_force,
            r.steps,
            r.integrator.name()
        )?;
    }
    if let (Some(last), Some(before)) = (rows.last(), rows.len().checked_sub(2).map(|i| &rows[i]))
        && let Some(c) = &last.change
    {
        // The relative change of each column from the mode count before, flagged (*) above 1 %.
        let cell = |change: f64| {
            let flag = if change > CONVERGED_CHANGE { "*" } else { " " };
            format!("{:.2} %{flag}", 100.0 * change)
        };
        let flight = format!(
            "{} {}",
            cell(c.first_separation_start),
            cell(c.first_separation_end)
        );
        writeln!(
            out,
            "{:>5}  {flight:>21}  {:>5}  {:>12}  {:>15}  {:>13}",
            format!("{}→{}", before.modes, last.modes),
            cell(c.separation_count),
            cell(c.min_w_load),
            cell(c.max_contact_force),
            cell(c.first_impulse),
        )?;
        if c.unconverged.is_empty() {
            writeln!(
                out,
                "Converged: every quantity changed by at most 1 % from {} to {} modes.",
                before.modes, last.modes
            )?;
        } else {
            writeln!(
                out,
                "Not converged (*: changed by more than 1 % from {} to {} modes): {}.",
                before.modes,
                last.modes,
                c.unconverged.join(", ")
            )?;
        }
    }
    // The rigid laws' pitfall (docs/model.md "Pitfalls"); a Hertz contact has no impulse and converges.
    if law != ContactLaw::Hertz {
        writeln!(
            out,
            "Deflections and the first separation converge with the mode count; with rigid contact the plastic \
             impulse (1/M = ΣΨₙ²/ρAL)\nand contact-force peaks near a support (m_u v² w″) do not: compare before \
             trusting them, or use contact.law = hertz."
        )?;
    }
    Ok(())
}

fn list_presets(args: PresetsArgs) -> anyhow::Result<()> {
    if let Some(dir) = &args.dir
        && !dir.is_dir()
    {
        bail!(
            "--dir {}: {}",
            dir.display(),
            match dir.exists() {
                true => "not a folder",
                false => "no such folder",
            }
        );
    }
    let mut out = std::io::stdout().lock();
    for group in presets::catalog(args.dir.as_deref()) {
        let Some(dir) = &group.dir else {
            writeln!(out, "Built in (--preset NAME):")?;
            for entry in &group.entries {
                writeln!(out, "  {:<10} {}", entry.name, entry.description)?;
            }
            continue;
        };
        if dir.as_os_str() == "." {
            writeln!(out, "In the current directory (--preset PATH):")?;
        } else {
            writeln!(out, "In {} (--preset PATH):", dir.display())?;
        }
        if group.entries.is_empty() {
            writeln!(out, "  (nothing besides the built-in presets)")?;
        }
        for entry in &group.entries {
            let PresetSource::File(path) = &entry.source else {
                continue;
            };
            let name = path.file_name().map_or_else(
                || path.display().to_string(),
                |n| n.to_string_lossy().into_owned(),
            );
            match &entry.problem {
                None => writeln!(out, "  {name:<15} {}", entry.description)?,
                Some(e) => writeln!(out, "  {name:<15} (cannot be read: {e})")?,
            }
        }
    }
    Ok(())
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
        let Some(path) = output else {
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

#[derive(Args, Debug)]
struct PlotArgs {
    #[command(flatten)]
    scenario: ScenarioArgs,
    /// The views to draw; several, comma or space separated, are stacked as panels (default: the paper's layout for
    /// a figure preset, else the preset's view.open). sweep-summary draws --field against the swept value, a line
    /// per layer; sweep-map draws a 2-D sweep (--param2) as a map of --field; each is drawn alone.
    #[arg(long, value_parser = plot_view_parser(), value_delimiter = ',', num_args = 1.., value_name = "VIEW[,VIEW...]")]
    view: Vec<PlotView>,
    /// The summary field sweep-summary and sweep-map draw, e.g. summary.min_w_load.
    #[arg(
        long,
        value_name = "summary.FIELD",
        default_value = "summary.max_contact_force"
    )]
    field: String,
    /// The sweep of the map, sweep-summary and sweep-map views (default: the preset's [sweep]).
    #[command(flatten)]
    range: SweepRangeArgs,
    /// The SVG file to write (never over an existing file without --force).
    #[arg(long, value_name = "FILE.svg")]
    output: PathBuf,
    /// Allow --output to replace an existing file.
    #[arg(long)]
    force: bool,
    /// Width in pixels.
    #[arg(long, default_value_t = crate::plot::WIDTH,
          value_parser = clap::value_parser!(u32).range(i64::from(crate::plot::MIN_WIDTH)..=20_000))]
    width: u32,
    /// Height in pixels (default: 440 per panel).
    #[arg(long, value_parser = clap::value_parser!(u32).range(i64::from(crate::plot::MIN_PANEL_HEIGHT)..=20_000))]
    height: Option<u32>,
    /// Draw the sweep saved in this file (the JSON of `beamsep sweep`, or of `beamsep merge` for a sharded one)
    /// instead of running it: the map, sweep-summary or sweep-map view (default: sweep-map for a 2-D sweep, else the
    /// map). The file's scenario is the figure's, so the flags that would change it are refused with it.
    #[arg(long, value_name = "SWEEP.json", conflicts_with_all = [
        "preset", "set", "param", "from", "to", "steps", "spacing", "overlay", "overlay_values", "param2", "from2",
        "to2",
    ])]
    sweep: Option<PathBuf>,
}

fn plot(args: PlotArgs) -> anyhow::Result<()> {
    use crate::plot;
    let extension = args.output.extension().and_then(|e| e.to_str());
    if !extension.is_some_and(|e| e.eq_ignore_ascii_case("svg")) {
        bail!(
            "--output {}: figures are written as SVG; name the file FILE.svg (convert to PNG or PDF with e.g. \
             rsvg-convert or Inkscape)",
            args.output.display()
        );
    }
    let destination = Destination::open(Some(&args.output), args.force)?;
    if let Some(path) = &args.sweep {
        let svg = saved_sweep_figure(path, &args)?;
        return destination.write(|out| Ok(out.write_all(svg.as_bytes())?));
    }
    let (mut scenario, view, _) = args.scenario.scenario_and_text()?;
    // The preset's description says what it shows; edits change that, and the title says which were made.
    if !args.scenario.set.is_empty() {
        let edits = args.scenario.set.join(", ");
        scenario.description = match scenario.description.as_str() {
            "" => format!("{}, with {edits}", scenario.name),
            text => format!("{text}; with {edits}"),
        };
    }
    let sweep_view = args
        .view
        .iter()
        .copied()
        .find(|v| !matches!(v, PlotView::Scenario(_)));
    if let Some(sweep) = sweep_view {
        if args.view.len() > 1 {
            bail!(
                "--view: sweep-summary and sweep-map are drawn alone, not as a panel of other views"
            );
        }
        let svg = sweep_figure(scenario, &args, sweep)?;
        return destination.write(|out| Ok(out.write_all(svg.as_bytes())?));
    }
    // The map view draws the sweep the flags describe, as `sweep` runs it.
    if args.range.is_given() {
        if args.range.param2.is_some() {
            bail!("--param2: a 2-D sweep is drawn by --view sweep-map");
        }
        scenario = sweep_plan(scenario, &args.range)?.0;
    }
    let views: Vec<ViewName> = match args.view.is_empty() {
        true => plot::default_views(&scenario, &view),
        false => args
            .view
            .iter()
            .filter_map(|v| match v {
                PlotView::Scenario(view) => Some(*view),
                _ => None,
            })
            .collect(),
    };
    let panels = views.len() as u32;
    let height = args.height.unwrap_or(plot::PANEL_HEIGHT * panels);
    if height < plot::MIN_PANEL_HEIGHT * panels {
        bail!(
            "--height {height}: {panels} panels need at least {} px",
            plot::MIN_PANEL_HEIGHT * panels
        );
    }
    let data = plot::compute(&scenario, &view, &views)?;
    for warning in data.warnings() {
        eprintln!("warning: {warning}");
    }
    let svg = plot::render(&scenario, &views, &data, args.width, height)?;
    destination.write(|out| Ok(out.write_all(svg.as_bytes())?))
}

/// The SVG of `plot --view sweep-summary` or `sweep-map`: the sweep the flags describe, run, and its summary field
/// drawn.
fn sweep_figure(scenario: Scenario, args: &PlotArgs, view: PlotView) -> anyhow::Result<String> {
    let field = crate::plot::summary::field_name(&args.field)?;
    if view == PlotView::SweepMap && args.range.param2.is_none() {
        bail!("--view sweep-map draws a 2-D sweep: give its second key with --param2");
    }
    let (swept, plan) = sweep_plan(scenario, &args.range)?;
    let layers = interrupt::cancellable(|cancel| plan.run(&|_| {}, Some(cancel)))?;
    warn_of_failed_runs(&plan.param, plan.param2.as_deref(), &layers);
    let sweep = Swept {
        scenario: swept,
        param: plan.param.clone(),
        param2: plan.param2.clone(),
        overlay: plan.overlay.is_some(),
        values: plan.values.clone(),
        layers,
    };
    Ok(summary_figure(sweep, args, view, &field))
}

/// A finished sweep, run here or read back from its JSON, as its figures need it.
struct Swept {
    /// The scenario with the `[sweep]` section that ran.
    scenario: Scenario,
    param: String,
    param2: Option<String>,
    overlay: bool,
    values: Vec<f64>,
    layers: Vec<beamsep_core::sweep::SweepLayer>,
}

impl Swept {
    /// The layers' names in the legend: the second key's values, the overlay's, or none.
    fn labels(&self) -> Vec<String> {
        match (&self.param2, self.overlay) {
            (Some(param2), _) => self
                .layers
                .iter()
                .map(|l| {
                    format!(
                        "{} {}",
                        beamsep_core::present::labels::label_of(param2),
                        l.value2.map(format_number).unwrap_or_default()
                    )
                })
                .collect(),
            (None, true) => layer_labels(&self.scenario, UnitPrefix::None),
            (None, false) => vec![String::new()],
        }
    }
}

/// A sweep's summary field drawn: against the swept value, a line per layer, or as a map of a 2-D sweep.
fn summary_figure(sweep: Swept, args: &PlotArgs, view: PlotView, field: &str) -> String {
    use crate::plot::{self, map::SweepData, summary};
    let labels = sweep.labels();
    let values2: Vec<f64> = sweep.layers.iter().filter_map(|l| l.value2).collect();
    let title = match sweep.scenario.description.as_str() {
        "" => format!("{} against {}", args.field, sweep.param),
        text => format!("{text}: {} against {}", args.field, sweep.param),
    };
    let data = SweepData {
        param: sweep.param,
        values: sweep.values,
        layers: sweep.layers,
        labels,
    };
    let panel = match (&sweep.param2, view) {
        (Some(param2), PlotView::SweepMap) => {
            summary::map(&data, param2, &values2, field, args.field.clone())
        }
        _ => summary::lines(&data, field, args.field.clone()),
    };
    let height = args.height.unwrap_or(plot::PANEL_HEIGHT);
    plot::render_panels(&title, &[panel], args.width, height)
}

/// `plot --sweep FILE`: the figure of a sweep saved as JSON, drawn as `plot` draws the sweep when it runs it.
fn saved_sweep_figure(path: &Path, args: &PlotArgs) -> anyhow::Result<String> {
    use crate::plot::{self, FigureData, map::SweepData};
    let shown = path.display();
    let saved = read_saved_sweep(path)?;
    let view = match args.view.as_slice() {
        [] if saved.param2.is_some() => PlotView::SweepMap,
        [] => PlotView::Scenario(ViewName::Map),
        [view] => *view,
        _ => bail!("--sweep: a saved sweep is drawn as one view, map, sweep-summary or sweep-map"),
    };
    match (view, saved.param2.is_some()) {
        (PlotView::Scenario(ViewName::Map), true) => {
            bail!("--sweep {shown}: a 2-D sweep is drawn by --view sweep-map or sweep-summary")
        }
        (PlotView::SweepMap, false) => bail!(
            "--sweep {shown}: --view sweep-map draws a 2-D sweep (sweep --param2); this one sweeps {} alone",
            saved.param
        ),
        (PlotView::Scenario(ViewName::Map), false)
        | (PlotView::SweepMap | PlotView::SweepSummary, _) => {}
        (PlotView::Scenario(other), _) => bail!(
            "--sweep {shown}: a saved sweep holds each run's separations and summary, not its series: draw it \
             with --view map, sweep-summary or sweep-map (the {other} view needs a run: beamsep plot --view {other})"
        ),
    }
    warn_of_failed_runs(&saved.param, saved.param2.as_deref(), &saved.layers);
    let sweep = Swept {
        overlay: saved.overlay.is_some(),
        scenario: saved.scenario,
        param: saved.param,
        param2: saved.param2,
        values: saved.values,
        layers: saved.layers,
    };
    if view != PlotView::Scenario(ViewName::Map) {
        let field = plot::summary::field_name(&args.field)?;
        return Ok(summary_figure(sweep, args, view, &field));
    }
    let data = FigureData {
        runs: None,
        sweep: Some(SweepData {
            labels: layer_labels(&sweep.scenario, UnitPrefix::None),
            param: sweep.param,
            values: sweep.values,
            layers: sweep.layers,
        }),
    };
    let height = args.height.unwrap_or(plot::PANEL_HEIGHT);
    plot::render(&sweep.scenario, &[ViewName::Map], &data, args.width, height)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn explorer_options_without_a_command_open_the_explorer() {
        let cli = Cli::try_parse_from(["beamsep", "--preset", "fig05", "--view", "map"]).unwrap();
        assert!(cli.command.is_none());
        assert_eq!(cli.explore.scenario.preset.as_deref(), Some("fig05"));
        assert_eq!(cli.explore.view, Some(ViewName::Map));
        // The explorer's options belong before no command, not before another one.
        assert!(Cli::try_parse_from(["beamsep", "--preset", "fig05", "run"]).is_err());
    }
}
