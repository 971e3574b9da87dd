//! The headless command line: run, sweep, render and list the same scenarios as the explorer, for scripts.

use std::io::{IsTerminal, Write};
use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, bail};
use clap::{Args, Parser, Subcommand, ValueEnum};

use beamsep_core::convergence::mode_convergence;
use beamsep_core::keys;
use beamsep_core::output;
use beamsep_core::scenario::{Scenario, SetValue, ViewName};
use beamsep_core::schema;
use beamsep_core::simulation::{RunOptions, simulate};
use beamsep_core::sweep::{SweepPlan, SweepProgress};

use crate::atomic_file::write_atomically;
use crate::presets;
use crate::tui::{self, ExplorerOptions, MarkerSet};

#[derive(Parser, Debug)]
#[command(
    name = "beamsep",
    version,
    about = "A beam under a moving oscillator that may lose contact and land again"
)]
#[command(
    long_about = "A beam under a moving oscillator that may lose contact and land again.\n\n\
    With no command, opens the terminal explorer on the built-in default scenario."
)]
pub struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Open the terminal explorer (the default).
    Tui(TuiArgs),
    /// Run one scenario and write its events, series and summary.
    Run(RunArgs),
    /// Vary one numeric key and report the separation regions of each run.
    Sweep(SweepArgs),
    /// Print one frame of the explorer as plain text.
    Render(RenderArgs),
    /// Run the scenario at several mode counts and compare (the plastic impulse and force peaks depend on N).
    Convergence(ConvergenceArgs),
    /// List the presets built into the binary and those in a folder.
    Presets(PresetsArgs),
    /// List every key a preset may hold: unit, kind, default, range or choices, default sweep range.
    Keys(KeysArgs),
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
        let mut scenario = match &self.preset {
            Some(spec) => presets::load(spec)?,
            None => Scenario::default(),
        };
        for assignment in &self.set {
            let Some((key, value)) = assignment.split_once('=') else {
                bail!(
                    "--set {assignment}: expected KEY=VALUE, e.g. --set oscillator.speed_kmh=260"
                );
            };
            scenario
                .assign(key.trim(), value)
                .with_context(|| format!("--set {assignment}"))?;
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
        Ok(scenario)
    }
}

#[derive(Args, Debug)]
struct TuiArgs {
    #[command(flatten)]
    scenario: ScenarioArgs,
    /// Open on this view instead of the preset's.
    #[arg(long, value_parser = parse_view)]
    view: Option<ViewName>,
    /// Plot glyphs; ASCII is chosen when the locale is not UTF-8.
    #[arg(long, value_parser = parse_marker)]
    marker: Option<MarkerSet>,
    /// Folder whose .toml files the preset picker lists, and where presets are saved.
    #[arg(long, value_name = "DIR", default_value = "presets")]
    presets_dir: PathBuf,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
enum Format {
    Json,
    Csv,
}

/// Where a result goes.
#[derive(Args, Debug)]
struct OutputArgs {
    #[arg(long, value_enum, default_value = "json")]
    format: Format,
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
    /// Number of uniform time samples in the series.
    #[arg(long, default_value_t = 1001, value_parser = clap::value_parser!(u32).range(2..=10_000_000))]
    samples: u32,
    #[command(flatten)]
    output: OutputArgs,
}

#[derive(Args, Debug)]
struct SweepArgs {
    #[command(flatten)]
    scenario: ScenarioArgs,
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
    /// Number of values from --from to --to.
    #[arg(long)]
    steps: Option<usize>,
    /// A second key whose values are overlaid as layers (default: none unless the preset has one; "" for none).
    #[arg(long, value_name = "KEY")]
    overlay: Option<String>,
    /// The overlay's values, comma separated, e.g. velocity-matching,plastic.
    #[arg(long, value_name = "A,B,...", value_delimiter = ',')]
    overlay_values: Vec<String>,
    #[command(flatten)]
    output: OutputArgs,
}

#[derive(Args, Debug)]
struct RenderArgs {
    #[command(flatten)]
    scenario: ScenarioArgs,
    /// deflection, trajectory, contact, map or shape (default: the preset's view.open).
    #[arg(long, value_parser = parse_view)]
    view: Option<ViewName>,
    #[arg(long, default_value_t = 80, value_parser = clap::value_parser!(u16).range(1..=1000))]
    width: u16,
    #[arg(long, default_value_t = 24, value_parser = clap::value_parser!(u16).range(1..=1000))]
    height: u16,
    #[arg(long, value_parser = parse_marker)]
    marker: Option<MarkerSet>,
}

#[derive(Args, Debug)]
struct ConvergenceArgs {
    #[command(flatten)]
    scenario: ScenarioArgs,
    /// The mode counts to compare.
    #[arg(long, value_delimiter = ',', default_values_t = [5, 10, 20, 40, 80])]
    modes: Vec<usize>,
    /// Write JSON instead of a table.
    #[arg(long)]
    json: bool,
}

#[derive(Args, Debug)]
struct PresetsArgs {
    /// Also list the .toml files of this folder.
    #[arg(long, value_name = "DIR", default_value = "presets")]
    dir: PathBuf,
}

fn parse_view(text: &str) -> Result<ViewName, String> {
    text.parse()
}

fn parse_marker(text: &str) -> Result<MarkerSet, String> {
    text.parse()
}

/// Parses the arguments, runs the command and turns any error into a message on stderr and a non-zero exit.
pub fn main() -> ExitCode {
    let cli = Cli::parse();
    match execute(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) if is_broken_pipe(&e) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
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
    match cli.command.unwrap_or(Command::Tui(TuiArgs {
        scenario: ScenarioArgs::default(),
        view: None,
        marker: None,
        presets_dir: PathBuf::from("presets"),
    })) {
        Command::Tui(args) => explore(args),
        Command::Run(args) => run(args),
        Command::Sweep(args) => sweep(args),
        Command::Render(args) => render(args),
        Command::Convergence(args) => convergence(args),
        Command::Presets(args) => list_presets(args),
        Command::Keys(args) => list_keys(args),
    }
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
    let mut scenario = args.scenario.scenario()?;
    if let Some(view) = args.view {
        scenario.view.open = view;
    }
    let preset_path = args
        .scenario
        .preset
        .as_ref()
        .map(PathBuf::from)
        .filter(|p| p.exists());
    tui::run_explorer(
        scenario,
        ExplorerOptions {
            marker: MarkerSet::resolve(args.marker),
            presets_dir: args.presets_dir,
            preset_path,
        },
    )
}

fn run(args: RunArgs) -> anyhow::Result<()> {
    let scenario = args.scenario.scenario()?;
    let result = simulate(
        &scenario,
        &RunOptions {
            samples: args.samples as usize,
            cancel: None,
        },
    )?;
    for warning in &result.warnings {
        eprintln!("warning: {warning}");
    }
    write_output(&args.output, |out, format| match format {
        Format::Json => {
            let mut doc = output::run_json(&result)?;
            doc["name"] = scenario.name.clone().into();
            serde_json::to_writer_pretty(&mut *out, &doc)?;
            writeln!(out)?;
            Ok(())
        }
        Format::Csv => Ok(output::write_run_csv(&result, out)?),
    })
}

fn sweep(args: SweepArgs) -> anyhow::Result<()> {
    let scenario = args.scenario.scenario()?;
    let mut spec = scenario.sweep.clone();
    if let Some(param) = args.param.as_ref().filter(|p| **p != spec.param) {
        // Another key than the preset's sweep: its own default range, never the preset's.
        spec.param.clone_from(param);
        let sweepable = schema::find(param).filter(|k| k.sweepable);
        match (args.from, args.to, sweepable.map(|k| k.sweep_range)) {
            (Some(from), Some(to), _) => (spec.from, spec.to) = (from, to),
            (from, to, Some(Some((default_from, default_to)))) => {
                (spec.from, spec.to) = (from.unwrap_or(default_from), to.unwrap_or(default_to));
            }
            (_, _, Some(None)) => {
                bail!("--param {param} has no default sweep range: give one with --from and --to")
            }
            // Not a sweepable key: the plan below refuses it, listing the sweepable keys.
            (_, _, None) => {}
        }
    } else {
        spec.from = args.from.unwrap_or(spec.from);
        spec.to = args.to.unwrap_or(spec.to);
    }
    spec.steps = args.steps.unwrap_or(spec.steps);
    if spec.steps == 0 {
        bail!("--steps must be at least 1");
    }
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
        None if args.param.is_some() => spec.overlay.clear(),
        None => {}
    }
    let overlay = (!spec.overlay.is_empty())
        .then_some((spec.overlay.as_str(), spec.overlay_values.as_slice()));
    let plan = SweepPlan::new(&scenario, &spec.param, &spec.values(), overlay)?;
    let bar = std::io::stderr().is_terminal().then(|| {
        let bar = indicatif::ProgressBar::new(plan.run_count() as u64);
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
    let layers = plan.run(&progress, None)?;
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }
    for (layer, run) in layers
        .iter()
        .flat_map(|l| l.runs.iter().map(move |r| (l, r)))
    {
        let label = layer
            .overlay_value
            .as_deref()
            .map(|v| format!(" ({v})"))
            .unwrap_or_default();
        if let Some(e) = &run.error {
            eprintln!("warning: {} = {}{label}: {e}", plan.param, run.value);
        }
        for w in &run.warnings {
            eprintln!("warning: {} = {}{label}: {w}", plan.param, run.value);
        }
    }
    write_output(&args.output, |out, format| match format {
        Format::Json => {
            serde_json::to_writer_pretty(&mut *out, &output::sweep_json(&plan, &layers)?)?;
            writeln!(out)?;
            Ok(())
        }
        Format::Csv => Ok(output::write_sweep_csv(&plan, &layers, out)?),
    })
}

fn render(args: RenderArgs) -> anyhow::Result<()> {
    let scenario = args.scenario.scenario()?;
    let view = args.view.unwrap_or(scenario.view.open);
    let frame = tui::render_frame(
        &scenario,
        view,
        args.width,
        args.height,
        MarkerSet::resolve(args.marker),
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
    let rows = mode_convergence(&scenario, &args.modes)?;
    let mut out = std::io::stdout().lock();
    if args.json {
        serde_json::to_writer_pretty(&mut out, &rows)?;
        writeln!(out)?;
        return Ok(());
    }
    writeln!(
        out,
        "{:>5}  {:>21}  {:>5}  {:>12}  {:>15}  {:>13}  {:>6}",
        "modes", "first flight x/L", "count", "min w (mm)", "max f_c (N)", "1st impulse", "steps"
    )?;
    for r in &rows {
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
            "{:>5}  {flight:>21}  {:>5}  {:>12.4}  {:>15.1}  {impulse:>13}  {:>6}{bound}",
            r.modes,
            r.separation_count,
            r.min_w_load * 1e3,
            r.max_contact_force,
            r.steps
        )?;
    }
    writeln!(
        out,
        "Deflections and the first separation converge with the mode count; the plastic impulse (1/M = ΣΨₙ²/ρAL)\n\
         and contact-force peaks near a support (m_u v² w″) do not: compare before trusting them."
    )?;
    Ok(())
}

fn list_presets(args: PresetsArgs) -> anyhow::Result<()> {
    let mut out = std::io::stdout().lock();
    writeln!(out, "Built in (--preset NAME):")?;
    for preset in presets::built_in() {
        writeln!(out, "  {:<10} {}", preset.name, preset.description)?;
    }
    let files = presets::list_dir(&args.dir);
    if !files.is_empty() {
        writeln!(out, "In {} (--preset PATH):", args.dir.display())?;
    }
    for (path, loaded) in files {
        let name = path.file_name().map_or_else(
            || path.display().to_string(),
            |n| n.to_string_lossy().into_owned(),
        );
        match loaded {
            Ok(s) => writeln!(out, "  {name:<15} {}", s.description)?,
            Err(e) => writeln!(out, "  {name:<15} (cannot be read: {e})")?,
        }
    }
    Ok(())
}

/// Writes a result to stdout, or atomically to a new file (a temporary file renamed into place, so a failure never
/// leaves half a file, and an existing file is kept unless --force).
fn write_output(
    args: &OutputArgs,
    write: impl FnOnce(&mut dyn Write, Format) -> anyhow::Result<()>,
) -> anyhow::Result<()> {
    let Some(path) = &args.output else {
        let mut out = std::io::BufWriter::new(std::io::stdout().lock());
        write(&mut out, args.format)?;
        out.flush()?;
        return Ok(());
    };
    if path.exists() && !args.force {
        bail!(
            "--output {}: the file exists; pass --force to replace it",
            path.display()
        );
    }
    write_atomically(path, |out| write(out, args.format))
        .with_context(|| format!("--output {}", path.display()))
}
