//! `beamsep tui` (the explorer, the default command) and `beamsep render` (one of its frames as text).

use super::*;

#[derive(Args, Debug)]
pub(super) struct TuiArgs {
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

#[derive(Args, Debug)]
pub(super) struct RenderArgs {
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

pub(super) fn explore(args: TuiArgs) -> anyhow::Result<()> {
    if let Some(dir) = &args.presets_dir {
        existing_folder("--presets-dir", dir)?;
    }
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
    // The explorer draws on standard output: into a file or a pipe it would write only escape codes.
    if !std::io::stdout().is_terminal() {
        bail!(
            "the explorer needs a terminal, and standard output is not one: for a script, `beamsep run`, `sweep` or \
             `render` write text"
        );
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

/// The explorer's scenario and view for a saved sweep: the file's scenario, validated as a preset is, opening on the
/// map; with the file's name, which the map shows.
pub(super) fn saved_sweep_scenario(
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

pub(super) fn render(args: RenderArgs) -> anyhow::Result<()> {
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn explorer_options_without_a_command_open_the_explorer() {
        let cli = Cli::try_parse_from(["beamsep", "--preset", "fig05", "--view", "map"]).unwrap();
        assert!(cli.command.is_none());
        assert_eq!(cli.explore.scenario.preset.as_deref(), Some("fig05"));
        assert_eq!(cli.explore.view, Some(ViewName::Map));
        // The explorer's other options belong before no command, not before another one.
        assert!(Cli::try_parse_from(["beamsep", "--view", "map", "run"]).is_err());
    }

    /// The scenario's flags before a command are that command's (issue 24 item 18).
    #[test]
    fn the_scenario_before_a_command_is_the_commands() {
        let moved = |args: &[&str]| -> Vec<String> {
            let args = args.iter().map(std::ffi::OsString::from).collect();
            super::super::scenario_flags_after_command(args)
                .into_iter()
                .map(|a| a.into_string().unwrap())
                .collect()
        };
        assert_eq!(
            moved(&[
                "beamsep",
                "--preset",
                "fig05",
                "-s",
                "beam.modes=3",
                "run",
                "--samples",
                "5"
            ]),
            [
                "beamsep",
                "run",
                "--preset",
                "fig05",
                "-s",
                "beam.modes=3",
                "--samples",
                "5"
            ]
        );
        assert_eq!(
            moved(&["beamsep", "-pfig05", "--set=beam.modes=3", "sweep"]),
            ["beamsep", "sweep", "-pfig05", "--set=beam.modes=3"]
        );
        // The explorer's own options, a command without a scenario, and no command at all are left as they are.
        for args in [
            &["beamsep", "--preset", "fig05", "--view", "map"][..],
            &["beamsep", "--preset", "fig05", "keys"],
            &["beamsep", "--preset", "fig05"],
            &["beamsep", "run", "--preset", "fig05"],
        ] {
            assert_eq!(moved(args), args);
        }
        let cli = Cli::try_parse_from(moved(&["beamsep", "-p", "fig05", "run"])).unwrap();
        assert!(matches!(cli.command, Some(Command::Run(_))));
    }
}
