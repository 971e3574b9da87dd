//! Results for scripts: JSON documents and CSV tables of runs, sweeps and mode-convergence studies.
//!
//! Every output says what made it ([`Provenance`]): the program's version and the full resolved scenario, as a table
//! with the preset's own keys, so that it can be saved as a `.toml` and rerun to the same result. JSON documents carry
//! them as `"version"` and `"scenario"`; CSV tables begin with `#` comment lines: a version line, then the scenario's
//! TOML, each line prefixed `# ` (with the prefix removed they are a preset file).

use std::io::Write;

use serde::Serialize;

use crate::convergence::ConvergenceRow;
use crate::envelope::{FieldEnvelope, envelopes};
use crate::scenario::{Scenario, format_number};
use crate::simulation::{Run, Summary};
use crate::sweep::{Shard, SweepLayer, SweepPlan};

/// What made an output: the program version and the scenario exactly as it ran.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Provenance<'a> {
    /// The program version (the binary's `CARGO_PKG_VERSION`).
    pub version: &'a str,
    pub scenario: &'a Scenario,
}

impl Provenance<'_> {
    /// The `#` comment lines that open a CSV table: `# # beamsep VERSION`, then the scenario's TOML, each line
    /// prefixed `# ` (an empty line as a lone `#`), so that the lines with `# ` removed read back as a preset.
    fn write_csv_comments(&self, out: &mut impl Write) -> std::io::Result<()> {
        writeln!(out, "# # beamsep {}", self.version)?;
        for line in self.scenario.to_toml().lines() {
            if line.is_empty() {
                writeln!(out, "#")?;
            } else {
                writeln!(out, "# {line}")?;
            }
        }
        Ok(())
    }
}

/// Why a result could not be written.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// Transparent: the I/O error's text and its source are this one's, so a chain of causes says them once.
    #[error(transparent)]
    Io(#[from] std::io::Error),
    #[error(transparent)]
    Json(#[from] serde_json::Error),
    #[error("refusing to write a non-finite number ({what})")]
    NonFinite { what: String },
}

impl OutputError {
    /// The reader closed the pipe (`beamsep run | head`): not a failure worth a message.
    pub fn is_broken_pipe(&self) -> bool {
        use std::io::ErrorKind::BrokenPipe;
        match self {
            OutputError::Io(e) => e.kind() == BrokenPipe,
            OutputError::Json(e) => e.io_error_kind() == Some(BrokenPipe),
            OutputError::NonFinite { .. } => false,
        }
    }
}

#[derive(Serialize)]
struct RunDocument<'a> {
    #[serde(flatten)]
    provenance: &'a Provenance<'a>,
    /// The scenario's name, also at the top for a quick look.
    name: &'a str,
    #[serde(flatten)]
    run: &'a Run,
}

/// Writes the JSON document of one run (version, scenario, name, separations, events, series, summary, warnings),
/// pretty-printed and ended by a newline, straight to `out` (no document tree is built, so a long series costs no
/// second copy).
pub fn write_run_json(
    run: &Run,
    provenance: &Provenance,
    out: impl Write,
) -> Result<(), OutputError> {
    check_finite(run)?;
    let doc = RunDocument {
        provenance,
        name: &provenance.scenario.name,
        run,
    };
    write_json(&doc, out)
}

/// Writes `value` pretty-printed and ended by a newline. The serialiser's many small writes (a number, an indent)
/// go to a buffer of its own, so that `out` (often a `&mut dyn Write`) sees only 64 KiB chunks.
fn write_json(value: &impl Serialize, out: impl Write) -> Result<(), OutputError> {
    let mut buffered = std::io::BufWriter::with_capacity(1 << 16, out);
    let mut serializer = serde_json::Serializer::with_formatter(&mut buffered, Pretty::default());
    value.serialize(&mut serializer)?;
    writeln!(buffered)?;
    buffered.flush()?;
    Ok(())
}

/// Spaces for [`Pretty`]'s indents, after the separator and the newline that start an array value or an object key.
const SEPARATOR_AND_INDENT: &[u8; 2 + 2 * MAX_ONE_WRITE_DEPTH] = &{
    let mut bytes = [b' '; 2 + 2 * MAX_ONE_WRITE_DEPTH];
    bytes[0] = b',';
    bytes[1] = b'\n';
    bytes
};
/// The deepest nesting whose indent [`Pretty`] writes in one piece (deeper ones in several).
const MAX_ONE_WRITE_DEPTH: usize = 32;

/// `serde_json`'s `PrettyFormatter` (two spaces an indent level) byte for byte, with the separator, the newline and
/// the indent of a value written in one piece, not one write each and one a level: at every number of a series
/// those small writes cost more than the number itself.
#[derive(Default)]
struct Pretty {
    current_indent: usize,
    has_value: bool,
}

impl Pretty {
    /// `,` (unless `first`), a newline and the current indent.
    fn new_line<W: ?Sized + Write>(&self, writer: &mut W, first: bool) -> std::io::Result<()> {
        let start = usize::from(first);
        let depth = self.current_indent;
        if depth <= MAX_ONE_WRITE_DEPTH {
            return writer.write_all(&SEPARATOR_AND_INDENT[start..2 + 2 * depth]);
        }
        writer.write_all(&SEPARATOR_AND_INDENT[start..2])?;
        for _ in 0..depth {
            writer.write_all(b"  ")?;
        }
        Ok(())
    }

    fn close<W: ?Sized + Write>(&mut self, writer: &mut W, bracket: &[u8]) -> std::io::Result<()> {
        self.current_indent -= 1;
        if self.has_value {
            self.new_line(writer, true)?;
        }
        writer.write_all(bracket)
    }
}

impl serde_json::ser::Formatter for Pretty {
    fn begin_array<W: ?Sized + Write>(&mut self, writer: &mut W) -> std::io::Result<()> {
        self.current_indent += 1;
        self.has_value = false;
        writer.write_all(b"[")
    }

    fn end_array<W: ?Sized + Write>(&mut self, writer: &mut W) -> std::io::Result<()> {
        self.close(writer, b"]")
    }

    fn begin_array_value<W: ?Sized + Write>(
        &mut self,
        writer: &mut W,
        first: bool,
    ) -> std::io::Result<()> {
        self.new_line(writer, first)
    }

    fn end_array_value<W: ?Sized + Write>(&mut self, _writer: &mut W) -> std::io::Result<()> {
        self.has_value = true;
        Ok(())
    }

    fn begin_object<W: ?Sized + Write>(&mut self, writer: &mut W) -> std::io::Result<()> {
        self.current_indent += 1;
        self.has_value = false;
        writer.write_all(b"{")
    }

    fn end_object<W: ?Sized + Write>(&mut self, writer: &mut W) -> std::io::Result<()> {
        self.close(writer, b"}")
    }

    fn begin_object_key<W: ?Sized + Write>(
        &mut self,
        writer: &mut W,
        first: bool,
    ) -> std::io::Result<()> {
        self.new_line(writer, first)
    }

    fn begin_object_value<W: ?Sized + Write>(&mut self, writer: &mut W) -> std::io::Result<()> {
        writer.write_all(b": ")
    }

    fn end_object_value<W: ?Sized + Write>(&mut self, _writer: &mut W) -> std::io::Result<()> {
        self.has_value = true;
        Ok(())
    }
}

/// The columns of a run's CSV table before the wheels' (the lead wheel's, and the deck's at midspan).
pub const SERIES_COLUMNS: [&str; 9] = [
    "t",
    "xi",
    "w_load",
    "u",
    "z",
    "contact_force",
    "w_midspan",
    "a_midspan",
    "in_contact",
];

/// The per-wheel quantities of the CSV table of a run with several wheels: column `wheel{k}_{name}` for wheel k
/// (0-based, the lead wheel included).
pub const WHEEL_COLUMNS: [&str; 6] = ["xi", "w_load", "u", "z", "contact_force", "in_contact"];

/// The comment line after the provenance comments of a run's CSV table that says which integrator ran:
/// `# # integrator dop853`, followed by ` (flights in closed form)` when they were (`summary.closed_form_flights`).
fn integrator_comment(summary: &Summary) -> String {
    let flights = if summary.closed_form_flights {
        " (flights in closed form)"
    } else {
        ""
    };
    format!("# # integrator {}{flights}", summary.integrator)
}

/// The unit of a CSV column (SI; `1` for a dimensionless number, `0/1` for a flag, `count`, `name`): a series or
/// summary column by its name (a wheel's `wheelK_…` by what follows), a swept key by the schema's unit (`1` for a
/// number without one, `name` for a choice); "" for a column it does not know.
fn column_unit(name: &str) -> &'static str {
    let base = name
        .strip_prefix("wheel")
        .and_then(|rest| rest.split_once('_'))
        .filter(|(k, _)| !k.is_empty() && k.bytes().all(|b| b.is_ascii_digit()))
        .map_or(name, |(_, column)| column);
    match base {
        "t" | "t_start" | "t_end" => "s",
        "xi"
        | "xi_start"
        | "xi_end"
        | "first_xi_start"
        | "first_xi_end"
        | "dynamic_amplification" => "1",
        "w_load" | "u" | "z" | "w_midspan" | "min_w_load" | "max_abs_w_midspan"
        | "max_abs_w_beam" | "static_w_midspan" => "m",
        "a_midspan" | "max_abs_a_midspan" | "max_abs_a_beam" => "m/s²",
        "contact_force" | "max_contact_force" | "min_contact_force" => "N",
        "first_impulse" => "N s",
        "accel_cutoff" => "Hz",
        "in_contact" | "complete" | "closed_form_flights" => "0/1",
        "separation_count" | "steps" | "rhs_evaluations" | "modes" => "count",
        "integrator" => "name",
        key => crate::schema::find(key).map_or("", |k| match (k.kind, k.fixed_unit()) {
            (crate::schema::Kind::Choice | crate::schema::Kind::Bool, _) => "name",
            (_, "") => "1",
            (_, unit) => unit,
        }),
    }
}

/// The comment line just above a CSV table's header: `# # units: ` and each column's unit ([`column_unit`]), comma
/// separated in the header's order, so that a script can read it as a row and a person can read it as a legend.
fn units_comment(columns: &[String]) -> String {
    let units: Vec<&str> = columns.iter().map(|c| column_unit(c)).collect();
    format!("# # units: {}", units.join(","))
}

/// The series of one run as CSV, one row per sample, with a header, after the provenance comments and the
/// integrator's line ([`integrator_comment`]): `t, xi, w_load, u, z, contact_force, w_midspan, a_midspan, in_contact`
/// (the lead wheel's; a_midspan the filtered deck acceleration), then with several wheels [`WHEEL_COLUMNS`] for each wheel in turn, named `wheel0_xi`,
/// `wheel0_w_load`, …, `wheel1_xi`, …. Streamed: each row is formatted into one reused buffer and written on, so the
/// table never exists whole in memory.
pub fn write_run_csv(
    run: &Run,
    provenance: &Provenance,
    mut out: impl Write,
) -> Result<(), OutputError> {
    check_finite(run)?;
    provenance.write_csv_comments(&mut out)?;
    writeln!(out, "{}", integrator_comment(&run.summary))?;
    let s = &run.series;
    let mut columns: Vec<String> = SERIES_COLUMNS.map(String::from).to_vec();
    for k in 0..s.wheels.len() {
        columns.extend(WHEEL_COLUMNS.map(|name| format!("wheel{k}_{name}")));
    }
    writeln!(out, "{}", units_comment(&columns))?;
    let mut table = CsvTable::new(out);
    for name in &columns {
        table.text(name);
    }
    table.end_row()?;
    for i in 0..s.len() {
        for column in [
            &s.t,
            &s.xi,
            &s.w_load,
            &s.u,
            &s.z,
            &s.contact_force,
            &s.w_midspan,
            &s.a_midspan,
        ] {
            table.number(column[i]);
        }
        table.flag(s.in_contact[i]);
        for wheel in &s.wheels {
            for column in [
                &wheel.xi,
                &wheel.w_load,
                &wheel.u,
                &wheel.z,
                &wheel.contact_force,
            ] {
                table.number(column[i]);
            }
            table.flag(wheel.in_contact[i]);
        }
        table.end_row()?;
    }
    table.finish()?;
    Ok(())
}

#[derive(Serialize)]
struct SweepDocument<'a> {
    #[serde(flatten)]
    provenance: &'a Provenance<'a>,
    param: &'a str,
    #[serde(skip_serializing_if = "Option::is_none")]
    overlay: Option<&'a str>,
    #[serde(skip_serializing_if = "Option::is_none")]
    param2: Option<&'a str>,
    /// The runs of the first layer (the only one without an overlay or a second key).
    runs: &'a [crate::sweep::SweepRun],
    #[serde(skip_serializing_if = "Option::is_none")]
    layers: Option<&'a [SweepLayer]>,
    /// The governing value of each envelope field in each layer, and where ([`crate::envelope`]); only in the document
    /// of a whole sweep (`beamsep merge` adds it from the joined runs).
    #[serde(skip_serializing_if = "Option::is_none")]
    envelopes: Option<Vec<FieldEnvelope>>,
    /// Last, so that `beamsep merge` removes it and leaves the document of the whole sweep.
    #[serde(skip_serializing_if = "Option::is_none")]
    shard: Option<Shard>,
}

/// Writes `{"version", "scenario", "param": KEY, "runs": [{"value", "complete", "separations", "summary"}]}`, plus
/// `overlay` or `param2` and `layers` when the sweep has layers, then `envelopes` for a whole sweep (`[{"field",
/// "governs", "layers": [{"value", "at"} or null], "governing": {"layer", "label", "value", "at"} or null}]`), or
/// `shard` for one part of a sharded sweep.
pub fn write_sweep_json(
    plan: &SweepPlan,
    layers: &[SweepLayer],
    shard: Option<Shard>,
    provenance: &Provenance,
    out: impl Write,
) -> Result<(), OutputError> {
    let layered = plan.overlay.is_some() || plan.param2.is_some();
    let doc = SweepDocument {
        provenance,
        param: &plan.param,
        overlay: plan.overlay.as_deref(),
        param2: plan.param2.as_deref(),
        runs: layers.first().map_or(&[], |l| l.runs.as_slice()),
        layers: layered.then_some(layers),
        envelopes: shard.is_none().then(|| envelopes(layers)),
        shard,
    };
    write_json(&doc, out)
}

#[derive(Serialize)]
struct ConvergenceDocument<'a> {
    #[serde(flatten)]
    provenance: &'a Provenance<'a>,
    rows: &'a [ConvergenceRow],
}

/// Writes `{"version", "scenario", "rows": [...]}`, one row per mode count.
pub fn write_convergence_json(
    rows: &[ConvergenceRow],
    provenance: &Provenance,
    out: impl Write,
) -> Result<(), OutputError> {
    write_json(&ConvergenceDocument { provenance, rows }, out)
}

/// One row per separation interval (a run without separation has one row with empty interval fields), after the
/// provenance comments. The overlay (or second key's) column is there only when the sweep has one; `complete` is 1
/// or 0 (0: the run stopped at a bound or failed, so an empty interval does not mean no separation); the summary's
/// fields follow, on every row of the run (empty for a failed run). Streamed row by row like [`write_run_csv`].
pub fn write_sweep_csv(
    plan: &SweepPlan,
    layers: &[SweepLayer],
    provenance: &Provenance,
    mut out: impl Write,
) -> Result<(), OutputError> {
    provenance.write_csv_comments(&mut out)?;
    let summary_keys: Vec<String> = summary_cells(&Summary::default())
        .into_iter()
        .map(|(key, _)| key)
        .collect();
    let mut columns = vec![plan.param.clone()];
    columns.extend(plan.overlay.iter().chain(&plan.param2).cloned());
    columns.extend(["complete", "xi_start", "xi_end", "t_start", "t_end"].map(String::from));
    columns.extend(summary_keys.iter().cloned());
    writeln!(out, "{}", units_comment(&columns))?;
    let mut table = CsvTable::new(out);
    for name in &columns {
        table.text(name);
    }
    table.end_row()?;
    for layer in layers {
        for run in &layer.runs {
            let summary = run.summary.as_ref().map(summary_cells);
            let intervals = match run.separations.as_slice() {
                [] => vec![None],
                separations => separations.iter().map(Some).collect(),
            };
            for interval in intervals {
                table.number(run.value);
                if plan.overlay.is_some() {
                    table.text(layer.overlay_value.as_deref().unwrap_or_default());
                }
                if plan.param2.is_some() {
                    table.optional(layer.value2);
                }
                table.flag(run.complete);
                match interval {
                    Some(s) => {
                        for x in [s.xi_start, s.xi_end, s.t_start, s.t_end] {
                            table.number(x);
                        }
                    }
                    None => (0..4).for_each(|_| table.empty()),
                }
                match &summary {
                    Some(cells) => cells.iter().for_each(|(_, cell)| table.cell(cell)),
                    None => summary_keys.iter().for_each(|_| table.empty()),
                }
                table.end_row()?;
            }
        }
    }
    table.finish()?;
    Ok(())
}

/// A CSV cell of the summary: a number (written as [`write_number`] does) or text (an integer, `null`).
enum Cell {
    Number(f64),
    Text(String),
}

/// The summary's fields as (name, CSV cell), in the order of the JSON document, whatever fields it gains; the
/// per-wheel summaries (`wheels`, a list) are the JSON document's only. A name (the integrator) is written bare, a
/// flag as 1/0 like `complete`.
fn summary_cells(summary: &Summary) -> Vec<(String, Cell)> {
    use serde_json::Value;
    // A struct always serialises as an object.
    let fields = match serde_json::to_value(summary) {
        Ok(Value::Object(fields)) => fields,
        _ => serde_json::Map::new(),
    };
    fields
        .into_iter()
        .filter(|(_, value)| !value.is_array())
        .map(|(key, value)| {
            let cell = match (value.as_f64(), value) {
                (Some(x), value) if value.is_f64() => Cell::Number(x),
                (_, Value::String(text)) => Cell::Text(text),
                (_, Value::Bool(on)) => Cell::Text(if on { "1" } else { "0" }.to_string()),
                (_, other) => Cell::Text(other.to_string()),
            };
            (key, cell)
        })
        .collect()
}

/// One row per mode count, after the provenance comments; the interval and impulse fields are empty where there is
/// none.
pub fn write_convergence_csv(
    rows: &[ConvergenceRow],
    provenance: &Provenance,
    mut out: impl Write,
) -> Result<(), OutputError> {
    provenance.write_csv_comments(&mut out)?;
    let columns = [
        "modes",
        "first_xi_start",
        "first_xi_end",
        "separation_count",
        "min_w_load",
        "max_contact_force",
        "first_impulse",
        "steps",
        "complete",
        "integrator",
    ]
    .map(String::from);
    writeln!(out, "{}", units_comment(&columns))?;
    let mut table = CsvTable::new(out);
    for name in &columns {
        table.text(name);
    }
    table.end_row()?;
    for r in rows {
        table.count(r.modes);
        table.optional(r.first_separation.map(|i| i.xi_start));
        table.optional(r.first_separation.map(|i| i.xi_end));
        table.count(r.separation_count);
        table.number(r.min_w_load);
        table.number(r.max_contact_force);
        table.optional(r.first_impulse);
        table.count(r.steps);
        table.flag(r.complete);
        table.text(r.integrator.name());
        table.end_row()?;
    }
    table.finish()?;
    Ok(())
}

/// A CSV table written row by row: each row is formatted into one buffer, which goes to `out` whenever it holds
/// [`CsvTable::CHUNK`] bytes or more, so that a million-row table costs one buffer, not a `String` a cell. Cells are
/// separated by `,` and rows end with `\n`; text is quoted only when it holds a `,`, a `"` or a line break, with its
/// quotes doubled (RFC 4180, as the `csv` crate's writer quotes by default).
struct CsvTable<W: Write> {
    out: W,
    buffer: Vec<u8>,
    /// No cell yet in the current row.
    row_start: bool,
}

impl<W: Write> CsvTable<W> {
    /// The bytes gathered before they are written on: large enough that a buffered `out` passes them straight
    /// through.
    const CHUNK: usize = 1 << 16;

    fn new(out: W) -> Self {
        CsvTable {
            out,
            buffer: Vec::with_capacity(Self::CHUNK + 1024),
            row_start: true,
        }
    }

    fn separate(&mut self) {
        if !self.row_start {
            self.buffer.push(b',');
        }
        self.row_start = false;
    }

    fn number(&mut self, x: f64) {
        self.separate();
        write_number(&mut self.buffer, x);
    }

    fn optional(&mut self, x: Option<f64>) {
        match x {
            Some(x) => self.number(x),
            None => self.empty(),
        }
    }

    /// 1 or 0.
    fn flag(&mut self, on: bool) {
        self.separate();
        self.buffer.push(if on { b'1' } else { b'0' });
    }

    fn count(&mut self, n: usize) {
        self.separate();
        // Writing into a Vec cannot fail.
        let _ = write!(self.buffer, "{n}");
    }

    fn empty(&mut self) {
        self.separate();
    }

    fn text(&mut self, text: &str) {
        self.separate();
        if text
            .bytes()
            .any(|b| matches!(b, b',' | b'"' | b'\r' | b'\n'))
        {
            self.buffer.push(b'"');
            for b in text.bytes() {
                if b == b'"' {
                    self.buffer.push(b'"');
                }
                self.buffer.push(b);
            }
            self.buffer.push(b'"');
        } else {
            self.buffer.extend_from_slice(text.as_bytes());
        }
    }

    fn cell(&mut self, cell: &Cell) {
        match cell {
            Cell::Number(x) => self.number(*x),
            Cell::Text(text) => self.text(text),
        }
    }

    fn end_row(&mut self) -> std::io::Result<()> {
        self.buffer.push(b'\n');
        self.row_start = true;
        if self.buffer.len() >= Self::CHUNK {
            self.out.write_all(&self.buffer)?;
            self.buffer.clear();
        }
        Ok(())
    }

    fn finish(mut self) -> std::io::Result<()> {
        self.out.write_all(&self.buffer)?;
        self.out.flush()
    }
}

/// Appends the text [`format_number`] gives for `x` (the shortest text that reads back to the same `f64`, plain
/// between 0.001 and 10⁷ and in scientific notation outside: `1.5e-9`, not `0.0000000015`, which every CSV reader
/// parses), without the `String` and at about a third of `std::fmt`'s cost: the digits come from `ryu`, laid out as
/// `std::fmt` lays them out. Ryu and `std::fmt` both give the shortest digits that read back, and of those the
/// closest to `x`; they differ only on an exact tie between two closest, where Ryu rounds half to even. A tie needs
/// the exact decimal value of `x` to have at most 18 significant digits, so those `x` (odd mantissa times 2^e with
/// e > −27, e.g. every integer; below that the expansion of m·5^−e has at least 19 digits) go to `std::fmt` itself.
fn write_number(out: &mut Vec<u8>, x: f64) {
    if !x.is_finite() || x == 0.0 || may_tie(x) {
        // Writing into a Vec cannot fail.
        let _ = out.write_all(format_number(x).as_bytes());
        return;
    }
    let mut digits = ryu::Buffer::new();
    // Ryu writes `1.0`, `0.00012`, `12026.46` for 1e-5 ≤ |x| < 1e16 and `1.5e-9`, `1e16` (as std's `{:e}`) outside.
    let text = digits.format_finite(x).as_bytes();
    let magnitude = x.abs();
    if text.contains(&b'e') {
        out.extend_from_slice(text);
        return;
    }
    if (1e-3..1e7).contains(&magnitude) {
        out.extend_from_slice(text.strip_suffix(b".0").unwrap_or(text));
        return;
    }
    // Here 1e-5 ≤ |x| < 1e-3 or 1e7 ≤ |x| < 1e16: Ryu's plain text (always with a point) in scientific notation.
    let (sign, body) = match text {
        [b'-', body @ ..] => (&b"-"[..], body),
        body => (&b""[..], body),
    };
    let point = body.iter().position(|&b| b == b'.').unwrap_or(body.len());
    let (whole, fraction) = (&body[..point], body.get(point + 1..).unwrap_or_default());
    // The significant digits as a head and a tail to join, and the power of ten of the first.
    let (head, tail, exponent) = if magnitude < 1e-3 {
        // 0.000ddd: the digits after the zeros.
        let zeros = fraction.iter().take_while(|&&b| b == b'0').count();
        (&fraction[zeros..], &b""[..], -(zeros as i64 + 1))
    } else {
        // dddd.ff (dddd.0 for an integer): the trailing zeros dropped.
        match fraction {
            b"0" => (trim_trailing_zeros(whole), &b""[..], point as i64 - 1),
            fraction => (whole, fraction, point as i64 - 1),
        }
    };
    out.extend_from_slice(sign);
    out.push(head[0]);
    if head.len() > 1 || !tail.is_empty() {
        out.push(b'.');
        out.extend_from_slice(&head[1..]);
        out.extend_from_slice(tail);
    }
    out.push(b'e');
    if exponent < 0 {
        out.push(b'-');
    }
    // |exponent| is 4 or 5, or 7 to 15.
    let exponent = exponent.unsigned_abs();
    if exponent >= 10 {
        out.push(b'0' + (exponent / 10) as u8);
    }
    out.push(b'0' + (exponent % 10) as u8);
}

/// `digits` without its trailing zeros (one digit kept).
fn trim_trailing_zeros(digits: &[u8]) -> &[u8] {
    let kept = digits.iter().rposition(|&b| b != b'0').map_or(1, |i| i + 1);
    &digits[..kept]
}

/// Whether the exact decimal value of `x` (finite, not 0) may have 18 significant digits or fewer: x = m·2^e with m
/// odd and e > −27 (below, x = m·5^−e / 10^−e, whose digits m·5^−e number at least those of 5^27, 19).
fn may_tie(x: f64) -> bool {
    let bits = x.to_bits();
    let biased = ((bits >> 52) & 0x7ff) as i32;
    let fraction = bits & ((1 << 52) - 1);
    let (mantissa, exponent) = match biased {
        0 => (fraction, -1074),
        _ => (fraction | (1 << 52), biased - 1075),
    };
    exponent + mantissa.trailing_zeros() as i32 > -27
}

fn check_finite(run: &Run) -> Result<(), OutputError> {
    let s = &run.series;
    let columns = [
        ("t", &s.t),
        ("xi", &s.xi),
        ("w_load", &s.w_load),
        ("u", &s.u),
        ("z", &s.z),
        ("contact_force", &s.contact_force),
        ("w_midspan", &s.w_midspan),
        ("a_midspan", &s.a_midspan),
    ];
    for (name, column) in columns {
        if let Some(i) = column.iter().position(|x| !x.is_finite()) {
            return Err(OutputError::NonFinite {
                what: format!("series.{name}[{i}]"),
            });
        }
    }
    for (k, wheel) in s.wheels.iter().enumerate() {
        let columns = [
            ("xi", &wheel.xi),
            ("w_load", &wheel.w_load),
            ("u", &wheel.u),
            ("z", &wheel.z),
            ("contact_force", &wheel.contact_force),
        ];
        for (name, column) in columns {
            if let Some(i) = column.iter().position(|x| !x.is_finite()) {
                return Err(OutputError::NonFinite {
                    what: format!("series.wheels[{k}].{name}[{i}]"),
                });
            }
        }
    }
    for (k, wheel) in run.summary.wheels.iter().enumerate() {
        for (name, x) in [
            ("max_contact_force", wheel.max_contact_force),
            ("min_contact_force", wheel.min_contact_force),
            ("unloading_ratio", wheel.unloading_ratio),
            ("time_in_flight", Some(wheel.time_in_flight)),
            ("impulse_sum", Some(wheel.impulse_sum)),
            ("impulse_max", Some(wheel.impulse_max)),
        ] {
            if x.is_some_and(|x| !x.is_finite()) {
                return Err(OutputError::NonFinite {
                    what: format!("summary.wheels[{k}].{name}"),
                });
            }
        }
    }
    let m = &run.summary;
    for (name, x) in [
        ("max_contact_force", m.max_contact_force),
        ("min_contact_force", m.min_contact_force),
        ("min_w_load", m.min_w_load),
        ("max_abs_w_midspan", m.max_abs_w_midspan),
        ("max_abs_a_midspan", m.max_abs_a_midspan),
        ("max_abs_w_beam", m.max_abs_w_beam),
        ("max_abs_a_beam", m.max_abs_a_beam),
        ("dynamic_amplification", m.dynamic_amplification),
    ] {
        if !x.is_finite() {
            return Err(OutputError::NonFinite {
                what: format!("summary.{name}"),
            });
        }
    }
    Ok(())
}

/// Why the parts of a sharded sweep cannot be joined: names the part and what is wrong with it.
#[derive(Debug, thiserror::Error)]
pub enum MergeError {
    #[error("{origin}: {reason}")]
    Part { origin: String, reason: String },
    #[error("{0}")]
    Parts(String),
}

/// The keys of a sweep document that hold runs; everything else must be the same in every part.
const RUN_KEYS: [&str; 2] = ["runs", "layers"];

/// Joins the JSON documents `sweep --shard I/N` wrote, given as (origin, text), into the document of the whole
/// sweep, byte for byte what the sweep run unsharded writes: each part must come from the same scenario, version and
/// sweep, and the N parts must all be there, once each.
pub fn merge_sweep_parts(parts: &[(String, String)]) -> Result<String, MergeError> {
    let part_error = |origin: &str, reason: String| MergeError::Part {
        origin: origin.into(),
        reason,
    };
    let mut docs = Vec::with_capacity(parts.len());
    for (origin, text) in parts {
        let value: serde_json::Value = serde_json::from_str(text)
            .map_err(|e| part_error(origin, format!("not a JSON document: {e}")))?;
        let serde_json::Value::Object(mut doc) = value else {
            return Err(part_error(
                origin,
                "not a sweep document (an object)".into(),
            ));
        };
        let shard = doc
            .shift_remove("shard")
            .and_then(|s| serde_json::from_value::<ShardField>(s).ok())
            .ok_or_else(|| {
                part_error(
                    origin,
                    "no \"shard\": not written by sweep --shard I/N".into(),
                )
            })?;
        if !doc.contains_key("runs") || !doc.contains_key("param") {
            return Err(part_error(
                origin,
                "not a sweep document (no param or runs)".into(),
            ));
        }
        docs.push((origin.as_str(), shard, doc));
    }
    let (first_origin, count) = docs
        .first()
        .map(|(origin, shard, _)| (origin.to_string(), shard.count))
        .ok_or_else(|| MergeError::Parts("no parts to merge".into()))?;
    docs.sort_by_key(|(_, shard, _)| shard.index);
    for (origin, shard, doc) in &docs {
        if shard.count != count {
            return Err(part_error(
                origin,
                format!("part of {} shards, {first_origin} of {count}", shard.count),
            ));
        }
        let same = doc
            .iter()
            .filter(|(key, _)| !RUN_KEYS.contains(&key.as_str()))
            .eq(docs[0]
                .2
                .iter()
                .filter(|(key, _)| !RUN_KEYS.contains(&key.as_str())));
        if !same {
            return Err(part_error(
                origin,
                format!(
                    "another sweep than {}: the version, scenario or swept keys differ",
                    docs[0].0
                ),
            ));
        }
    }
    // Sorted by index: a part given twice (the same file, or two runs of one shard) sits next to itself.
    if let Some(pair) = docs
        .windows(2)
        .find(|pair| pair[0].1.index == pair[1].1.index)
    {
        return Err(MergeError::Parts(format!(
            "{} and {} are both part {}/{count}",
            pair[0].0, pair[1].0, pair[0].1.index
        )));
    }
    let indices: Vec<usize> = docs.iter().map(|(_, shard, _)| shard.index).collect();
    if indices != (1..=count).collect::<Vec<_>>() {
        let missing: Vec<String> = (1..=count)
            .filter(|i| !indices.contains(i))
            .map(|i| format!("{i}/{count}"))
            .collect();
        return Err(MergeError::Parts(format!(
            "parts missing: {}",
            missing.join(", ")
        )));
    }
    let layered = docs[0].2.contains_key("layers");
    // The runs of each part, layer by layer, in the order the part holds them.
    let mut queues: Vec<Vec<std::collections::VecDeque<serde_json::Value>>> = Vec::new();
    for (origin, _, doc) in &docs {
        let layers: Vec<serde_json::Value> = match layered {
            true => doc["layers"].as_array().cloned().unwrap_or_default(),
            false => vec![serde_json::json!({ "runs": doc["runs"].clone() })],
        };
        let runs = layers
            .into_iter()
            .map(|layer| match layer["runs"].as_array() {
                Some(runs) => Ok(runs.iter().cloned().collect()),
                None => Err(part_error(origin, "a layer without runs".into())),
            })
            .collect::<Result<Vec<_>, _>>()?;
        queues.push(runs);
    }
    let layer_count = queues[0].len();
    if queues.iter().any(|q| q.len() != layer_count) {
        return Err(MergeError::Parts(
            "the parts have different numbers of layers".into(),
        ));
    }
    let mut merged_layers = Vec::with_capacity(layer_count);
    for layer in 0..layer_count {
        let per_layer: usize = queues.iter().map(|q| q[layer].len()).sum();
        let mut runs = Vec::with_capacity(per_layer);
        for index in 0..per_layer {
            let job = layer * per_layer + index;
            let part = job % count;
            let run = queues[part][layer].pop_front().ok_or_else(|| {
                part_error(
                    docs[part].0,
                    format!("too few runs for run {} of layer {}", index + 1, layer + 1),
                )
            })?;
            runs.push(run);
        }
        merged_layers.push(runs);
    }
    let mut doc = docs.swap_remove(0).2;
    if let Some(first) = merged_layers.first() {
        doc["runs"] = serde_json::Value::Array(first.clone());
    }
    if layered && let Some(layers) = doc["layers"].as_array_mut() {
        for (layer, runs) in layers.iter_mut().zip(merged_layers) {
            layer["runs"] = serde_json::Value::Array(runs);
        }
    }
    let joined = joined_layers(&doc, layered)?;
    let envelopes =
        serde_json::to_value(envelopes(&joined)).map_err(|e| MergeError::Parts(e.to_string()))?;
    doc.insert("envelopes".to_string(), envelopes);
    let mut text =
        serde_json::to_string_pretty(&doc).map_err(|e| MergeError::Parts(e.to_string()))?;
    text.push('\n');
    Ok(text)
}

/// The layers of a joined sweep document, read back for its envelopes.
fn joined_layers(
    doc: &serde_json::Map<String, serde_json::Value>,
    layered: bool,
) -> Result<Vec<SweepLayer>, MergeError> {
    let read = |value: &serde_json::Value| {
        serde_json::from_value::<SweepLayer>(value.clone())
            .map_err(|e| MergeError::Parts(format!("a layer that is not one beamsep wrote: {e}")))
    };
    match (layered, doc.get("layers").and_then(|l| l.as_array())) {
        (true, Some(layers)) => layers.iter().map(read).collect(),
        _ => Ok(vec![read(
            &serde_json::json!({ "runs": doc["runs"].clone() }),
        )?]),
    }
}

#[derive(serde::Deserialize)]
struct ShardField {
    index: usize,
    count: usize,
}

/// A sweep read back from the JSON `beamsep sweep` (or `beamsep merge`) wrote: what made it, its keys, its values and
/// every layer's runs, to be drawn again without running it (`beamsep plot --sweep`).
#[derive(Clone, Debug)]
pub struct SavedSweep {
    /// The version of beamsep that wrote it.
    pub version: String,
    pub scenario: Scenario,
    pub param: String,
    pub overlay: Option<String>,
    pub param2: Option<String>,
    /// The swept values, the same in every layer.
    pub values: Vec<f64>,
    /// One layer without an overlay or a second key, else one for each of their values.
    pub layers: Vec<SweepLayer>,
}

/// Why a file is not a whole sweep document.
#[derive(Debug, thiserror::Error)]
pub enum ReadSweepError {
    #[error("not a sweep document (beamsep sweep --format json, or beamsep merge): {0}")]
    NotASweep(String),
    #[error(
        "part {index} of {count} of a sharded sweep (sweep --shard {index}/{count}): join the parts first, with \
         beamsep merge PART.json... --output SWEEP.json"
    )]
    Part { index: usize, count: usize },
    #[error("layer {layer} swept other values than the first layer: not a document beamsep wrote")]
    Layers { layer: usize },
}

#[derive(serde::Deserialize)]
struct SweepDocumentIn {
    version: String,
    scenario: Scenario,
    param: String,
    #[serde(default)]
    overlay: Option<String>,
    #[serde(default)]
    param2: Option<String>,
    runs: Vec<crate::sweep::SweepRun>,
    #[serde(default)]
    layers: Option<Vec<SweepLayer>>,
    #[serde(default)]
    shard: Option<ShardField>,
}

/// Reads a sweep document. A part of a sharded sweep is refused (the other parts' runs are missing), and so is a
/// document whose layers disagree on the swept values.
pub fn read_sweep_json(text: &str) -> Result<SavedSweep, ReadSweepError> {
    let doc: SweepDocumentIn =
        serde_json::from_str(text).map_err(|e| ReadSweepError::NotASweep(e.to_string()))?;
    if let Some(ShardField { index, count }) = doc.shard {
        return Err(ReadSweepError::Part { index, count });
    }
    let layers = doc.layers.unwrap_or_else(|| {
        vec![SweepLayer {
            overlay_value: None,
            value2: None,
            runs: doc.runs,
        }]
    });
    let values: Vec<f64> = layers
        .first()
        .map(|l| l.runs.iter().map(|r| r.value).collect())
        .unwrap_or_default();
    if values.is_empty() {
        return Err(ReadSweepError::NotASweep("it holds no runs".into()));
    }
    for (i, layer) in layers.iter().enumerate() {
        if !layer
            .runs
            .iter()
            .map(|r| r.value)
            .eq(values.iter().copied())
        {
            return Err(ReadSweepError::Layers { layer: i + 1 });
        }
    }
    Ok(SavedSweep {
        version: doc.version,
        scenario: doc.scenario,
        param: doc.param,
        overlay: doc.overlay,
        param2: doc.param2,
        values,
        layers,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The formatter against `serde_json`'s own pretty printer, on a document with empty and nested arrays and
    /// objects, numbers, strings, null, and nesting deeper than the indents written in one piece.
    #[test]
    fn pretty_writes_what_serde_json_pretty_writes() {
        let mut deep = serde_json::json!([1.5, {"a": []}]);
        for level in 0..(MAX_ONE_WRITE_DEPTH + 5) {
            deep = serde_json::json!({ "level": level, "inner": deep, "empty": {}, "list": [[], [0.1, -2e-300]] });
        }
        let documents = [
            serde_json::json!({}),
            serde_json::json!([]),
            serde_json::json!({"t": [0.0, 1e-7, 3.0], "name": "x \"y\"", "none": null, "flag": true}),
            deep,
        ];
        for document in documents {
            let mut ours = Vec::new();
            write_json(&document, &mut ours).unwrap();
            let theirs = serde_json::to_string_pretty(&document).unwrap() + "\n";
            assert_eq!(String::from_utf8(ours).unwrap(), theirs);
        }
    }

    fn number_text(x: f64) -> String {
        let mut text = Vec::new();
        write_number(&mut text, x);
        String::from_utf8(text).expect("ASCII")
    }

    #[test]
    fn csv_numbers_read_back_exactly_and_tiny_ones_in_scientific_notation() {
        for (x, text) in [
            (1.5e-9, "1.5e-9"),
            (-3.25e-6, "-3.25e-6"),
            (0.1 + 0.2, "0.30000000000000004"),
            (12026.463335195935, "12026.463335195935"),
            (0.0, "0"),
            (-0.0, "-0"),
            (2.5e9, "2.5e9"),
            (-1.9303611219666288e-4, "-1.9303611219666288e-4"),
            (0.001, "0.001"),
            (1e7, "1e7"),
            (12345678.9, "1.23456789e7"),
            (-4.4999999999999996e-5, "-4.4999999999999996e-5"),
            (1e16, "1e16"),
            (5e-324, "5e-324"),
        ] {
            assert_eq!(number_text(x), text);
            assert_eq!(text.parse::<f64>(), Ok(x));
        }
    }

    /// The fast writer against `std::fmt` (an independent implementation of shortest round-trip digits): random bit
    /// patterns, random values across 40 decades of either sign, and the decades' edges with their neighbours.
    #[test]
    fn numbers_are_written_as_std_fmt_writes_them() {
        // SplitMix64.
        let mut state = 0x9e37_79b9_7f4a_7c15_u64;
        let mut next = || {
            state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
            let mut z = state;
            z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
            z ^ (z >> 31)
        };
        let mut values = Vec::new();
        for _ in 0..100_000 {
            values.push(f64::from_bits(next()));
            let bits = next();
            let unit = (bits >> 11) as f64 / (1_u64 << 53) as f64;
            let x = unit * 10_f64.powi((bits % 40) as i32 - 20);
            values.extend([x, -x]);
        }
        for decade in -325..310 {
            for mantissa in [1.0, 1.5, 2.5, 9.999999999999999] {
                let x = mantissa * 10_f64.powi(decade);
                values.extend([x, x.next_up(), x.next_down(), -x]);
            }
        }
        values.extend([f64::MAX, f64::MIN_POSITIVE, f64::NAN, f64::INFINITY]);
        let mut mismatches = Vec::new();
        for x in values {
            if number_text(x) != format_number(x) {
                mismatches.push((x, number_text(x), format_number(x)));
            }
        }
        assert!(
            mismatches.is_empty(),
            "{:?}",
            &mismatches[..mismatches.len().min(5)]
        );
    }

    /// An exact tie between two closest 17-digit texts: Ryu rounds it half to even, `std::fmt` away from zero; the writer must
    /// take `std::fmt`'s (its exact value, 1308548795726862.25, has 18 digits).
    #[test]
    fn a_tie_is_written_as_std_fmt_breaks_it() {
        // 1308548795726862.25, exactly (a quarter is the spacing of doubles there).
        let x = 1_308_548_795_726_862.0 + 0.25;
        assert_eq!(ryu::Buffer::new().format(x), "1308548795726862.2");
        assert_eq!(format_number(x), "1.3085487957268623e15");
        assert_eq!(number_text(x), "1.3085487957268623e15");
    }

    /// Rows with awkward text come out as the `csv` crate's writer (RFC 4180 quoting) writes them.
    /// Every column a CSV table can have gets a unit: each summary field (so a field added to the summary without one
    /// fails here), each series and wheel column, a swept number, a dimensionless key and a choice.
    #[test]
    fn every_csv_column_has_a_unit() {
        for (key, _) in summary_cells(&Summary::default()) {
            assert_ne!(column_unit(&key), "", "summary.{key}");
        }
        for name in SERIES_COLUMNS.into_iter().chain(WHEEL_COLUMNS) {
            assert_ne!(column_unit(name), "", "{name}");
        }
        assert_eq!(column_unit("t"), "s");
        assert_eq!(column_unit("wheel12_contact_force"), "N");
        assert_eq!(column_unit("wheel0_in_contact"), "0/1");
        assert_eq!(column_unit("max_abs_a_midspan"), "m/s²");
        assert_eq!(column_unit("oscillator.speed_kmh"), "km/h");
        assert_eq!(column_unit("beam.length"), "m");
        assert_eq!(column_unit("oscillator.mass_ratio"), "1");
        assert_eq!(column_unit("contact.law"), "name");
        assert_eq!(column_unit("no_such_column"), "");
        let columns: Vec<String> = ["t", "xi", "in_contact"].map(String::from).to_vec();
        assert_eq!(units_comment(&columns), "# # units: s,1,0/1");
    }

    #[test]
    fn the_table_quotes_text_as_the_csv_crate_does() {
        let rows: [&[&str]; 4] = [
            &["a", "b,c", "say \"hi\""],
            &["", "line\nbreak", "carriage\rreturn"],
            &["plain", "", ""],
            &["\"", ",", "velocity-matching"],
        ];
        let mut reference = csv::Writer::from_writer(Vec::new());
        let mut ours = CsvTable::new(Vec::new());
        for row in rows {
            reference.write_record(row).unwrap();
            row.iter().for_each(|cell| ours.text(cell));
            ours.end_row().unwrap();
        }
        ours.out.write_all(&ours.buffer).unwrap();
        assert_eq!(
            String::from_utf8(ours.out).unwrap(),
            String::from_utf8(reference.into_inner().unwrap()).unwrap()
        );
    }

    /// A sweep written as JSON reads back to the same runs, values, keys and scenario (every number exactly: the
    /// writer's shortest digits parse to the same f64), and a shard part is refused with what to do.
    #[test]
    fn a_sweep_document_reads_back_to_what_was_written() {
        let mut scenario = Scenario::default();
        scenario.sweep.steps = 3;
        let plan = SweepPlan::from_scenario(&scenario).unwrap();
        let layers = plan.run(&|_| {}, None).unwrap();
        assert_eq!(layers.len(), 2, "the default sweep overlays two laws");
        let provenance = Provenance {
            version: "9.9.9",
            scenario: &scenario,
        };
        let mut text = Vec::new();
        write_sweep_json(&plan, &layers, None, &provenance, &mut text).unwrap();
        let saved = read_sweep_json(std::str::from_utf8(&text).unwrap()).unwrap();
        assert_eq!(saved.version, "9.9.9");
        assert_eq!(saved.scenario, scenario);
        assert_eq!(
            (saved.param.as_str(), saved.overlay.as_deref(), saved.param2),
            ("oscillator.speed_kmh", Some("contact.law"), None)
        );
        assert_eq!(saved.values, plan.values);
        assert_eq!(saved.layers, layers);

        let mut part = Vec::new();
        let shard = Some(Shard { index: 2, count: 3 });
        write_sweep_json(&plan, &layers, shard, &provenance, &mut part).unwrap();
        let err = read_sweep_json(std::str::from_utf8(&part).unwrap()).unwrap_err();
        assert!(
            err.to_string()
                .starts_with("part 2 of 3 of a sharded sweep")
                && err.to_string().contains("beamsep merge"),
            "{err}"
        );
        let err = read_sweep_json("{\"rows\": []}").unwrap_err();
        assert!(err.to_string().starts_with("not a sweep document"), "{err}");
    }
}
