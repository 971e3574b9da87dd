//! The commands that describe rather than compute: `keys`, `presets`, `train`, `completions`, `man`.

use super::*;

#[derive(Subcommand, Debug)]
pub(super) enum TrainCommand {
    /// The Eurocode high-speed load model HSLM-A1 … A10 (EN 1991-2 Annex E, Table E.1): its axle offsets as a
    /// `[train]` section, with its coaches and axle load in a comment.
    Hslm(HslmArgs),
}

#[derive(Clone, Copy, Debug, ValueEnum)]
pub(super) enum OffsetsFormat {
    /// A `[train]` section to append to a preset.
    Toml,
    /// One `train.offsets=[…]` assignment, for `--set`.
    Set,
}

#[derive(Args, Debug)]
pub(super) struct HslmArgs {
    /// The train: A1 to A10 (HSLM-A1 and lower case are accepted too).
    #[arg(value_name = "TRAIN")]
    name: String,
    /// A `[train]` section, or the value of one `--set`.
    #[arg(long, value_enum, default_value = "toml")]
    format: OffsetsFormat,
}

#[derive(Args, Debug)]
pub(super) struct CompletionsArgs {
    /// The shell to complete for.
    #[arg(value_enum)]
    shell: clap_complete::Shell,
}

#[derive(Clone, Copy, Debug, ValueEnum)]
pub(super) enum KeysFormat {
    Text,
    Json,
    /// A JSON Schema of the preset format, for TOML editors (Taplo, Even Better TOML).
    JsonSchema,
}

#[derive(Args, Debug)]
pub(super) struct KeysArgs {
    /// A table for people, the keys as JSON, or a JSON Schema of the preset format.
    #[arg(long, value_enum, default_value = "text")]
    format: KeysFormat,
}

#[derive(Args, Debug)]
pub(super) struct PresetsArgs {
    /// Also list the .toml files of this folder, which must exist (the current directory's are always listed).
    #[arg(long, value_name = "DIR")]
    dir: Option<PathBuf>,
}

pub(super) fn print_hslm(args: HslmArgs) -> anyhow::Result<()> {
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

pub(super) fn completions(args: CompletionsArgs) -> anyhow::Result<()> {
    let mut command = <Cli as clap::CommandFactory>::command();
    let mut out = std::io::stdout().lock();
    clap_complete::generate(args.shell, &mut command, "beamsep", &mut out);
    out.flush()?;
    Ok(())
}

#[derive(Args, Debug)]
pub(super) struct ManArgs {
    /// The command whose page to print, beamsep-COMMAND(1), as beamsep(1) names them (default: beamsep(1) itself).
    #[arg(value_name = "COMMAND")]
    command: Option<String>,
}

pub(super) fn man_page(args: ManArgs) -> anyhow::Result<()> {
    let mut command = <Cli as clap::CommandFactory>::command().disable_help_subcommand(true);
    // Building names each command as its page does (beamsep-run) and completes its arguments.
    command.build();
    let page = match &args.command {
        None => command,
        Some(name) => {
            let names: Vec<&str> = command
                .get_subcommands()
                .map(clap::Command::get_name)
                .collect();
            let Some(sub) = command.find_subcommand(name) else {
                let hint = beamsep_core::suggest::did_you_mean(name, names.iter().copied())
                    .map(|h| format!("{h} "))
                    .unwrap_or_default();
                bail!(
                    "'{name}' is not a command of beamsep; {hint}the commands: {}",
                    names.join(", ")
                );
            };
            sub.clone()
        }
    };
    let explorer = args.command.as_deref().is_none_or(|name| name == "tui");
    let mut out = std::io::stdout().lock();
    clap_mangen::Man::new(page)
        .source(format!("beamsep {}", env!("CARGO_PKG_VERSION")))
        .render(&mut out)?;
    if explorer {
        out.write_all(explorer_keys_roff().as_bytes())?;
    }
    out.flush()?;
    Ok(())
}

/// The explorer's keys as a section of a manual page, from the key table its bindings and `?` help use: a heading
/// per part of the explorer, then each key (ASCII names) and what it does.
fn explorer_keys_roff() -> String {
    use clap_mangen::roff::{Roff, bold, roman};
    use tui::keys::BINDINGS;
    let mut roff = Roff::new();
    roff.control("SH", ["EXPLORER KEYS"]);
    let mut contexts = Vec::new();
    for binding in BINDINGS {
        if !contexts.contains(&binding.context) {
            contexts.push(binding.context);
        }
    }
    for context in contexts {
        roff.control("SS", [context.title()]);
        for (keys, help) in tui::view::help_rows(context, MarkerSet::Ascii) {
            roff.control("TP", [])
                .text([bold(keys)])
                .text([roman(help)]);
        }
    }
    roff.to_roff()
}

pub(super) fn list_keys(args: KeysArgs) -> anyhow::Result<()> {
    let mut out = std::io::stdout().lock();
    match args.format {
        KeysFormat::Text => out.write_all(key_reference::keys_text().as_bytes())?,
        KeysFormat::Json => {
            serde_json::to_writer_pretty(&mut out, &key_reference::keys_json())?;
            writeln!(out)?;
        }
        KeysFormat::JsonSchema => {
            serde_json::to_writer_pretty(&mut out, &key_reference::json_schema())?;
            writeln!(out)?;
        }
    }
    Ok(())
}

pub(super) fn list_presets(args: PresetsArgs) -> anyhow::Result<()> {
    if let Some(dir) = &args.dir {
        existing_folder("--dir", dir)?;
    }
    let mut out = std::io::stdout().lock();
    for group in presets::catalog(args.dir.as_deref()) {
        let Some(dir) = &group.dir else {
            writeln!(out, "Built in (--preset NAME):")?;
            // The descriptions start in one column, after the longest name.
            let width = (group.entries.iter())
                .map(|e| e.name.chars().count())
                .max()
                .unwrap_or_default();
            for entry in &group.entries {
                let name = &entry.name;
                writeln!(out, "  {name:<width$} {}", entry.description)?;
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
