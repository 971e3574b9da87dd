//! `beamsep convergence`: the same run at several mode counts, compared.

use super::*;

#[derive(Clone, Copy, Debug, PartialEq, ValueEnum)]
pub(super) enum ConvergenceFormat {
    /// A table for people, with a note on what converges.
    Text,
    Json,
    Csv,
}

#[derive(Args, Debug)]
pub(super) struct ConvergenceArgs {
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
    /// Write to this file instead of standard output ("-": standard output), never over an existing file without
    /// --force.
    #[arg(short, long, value_name = "FILE")]
    output: Option<PathBuf>,
    /// Allow --output to replace an existing file.
    #[arg(long)]
    force: bool,
}

pub(super) fn convergence(args: ConvergenceArgs) -> anyhow::Result<()> {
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
pub(super) fn write_convergence_table(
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
