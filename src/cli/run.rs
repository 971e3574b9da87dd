//! `beamsep run`: one scenario, its events, series and summary as JSON or CSV.

use super::*;

#[derive(Args, Debug)]
pub(super) struct RunArgs {
    #[command(flatten)]
    scenario: ScenarioArgs,
    /// Number of uniform time samples in the series, from 2 to 1000000 (the series is held in memory).
    #[arg(long, default_value_t = 1001, value_parser = parse_samples)]
    samples: usize,
    #[command(flatten)]
    output: OutputArgs,
}

pub(super) fn run(args: RunArgs) -> anyhow::Result<()> {
    let scenario = args.scenario.scenario()?;
    let (format, destination) = args.output.open()?;
    // On a terminal, a bar of the run's time reached (t / t_end: x/L for one wheel at constant speed and no
    // after_exit) with the time left; in thousandths, so that a 1 % report moves it.
    let bar = progress_bar(
        1000,
        "{bar:40} {msg} of the run, {elapsed} elapsed, ~{eta} left",
    );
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
