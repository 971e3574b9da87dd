//! What the line charts share: paper-like axes (x/L from 0 to 1, a y axis with round ticks and its unit), one glyph
//! per curve with a legend that shows it, readouts, and the message shown before there is a run to draw.

use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::Style;
use ratatui::symbols::Marker;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Axis, Chart, Dataset, GraphType, Paragraph, Wrap};

use beamsep_core::simulation::Series;

use super::super::app::{Activity, App, ShownRun};
use super::super::glyphs::MarkerSet;
use super::Theme;

/// One curve: its points (x/L, y in the chart's unit) and its slot, which picks its style and, unless `marker` says
/// otherwise, its glyph.
pub struct Curve {
    pub points: Vec<(f64, f64)>,
    pub slot: usize,
    pub graph: GraphType,
    pub marker: Option<Marker>,
}

impl Curve {
    pub fn line(points: Vec<(f64, f64)>, slot: usize) -> Curve {
        Curve {
            points,
            slot,
            graph: GraphType::Line,
            marker: None,
        }
    }

    /// A curve drawn with a character of its own (interval marks, the oscillator's mass).
    pub fn marked(points: Vec<(f64, f64)>, slot: usize, graph: GraphType, marker: char) -> Curve {
        Curve {
            points,
            slot,
            graph,
            marker: Some(Marker::Custom(marker)),
        }
    }
}

/// Legend lines: each entry's label (glyphs and a name) with its readout beside it, or under it when both do not fit
/// in `width`.
pub fn legend(entries: Vec<(Vec<Span<'static>>, String)>, width: u16) -> Vec<Line<'static>> {
    let mut lines = Vec::new();
    for (mut label, readout) in entries {
        let label_width: usize = label.iter().map(Span::width).sum();
        if label_width + 2 + readout.chars().count() <= usize::from(width) {
            label.push(Span::raw(format!("  {readout}")));
            lines.push(Line::from(label));
        } else {
            lines.push(Line::from(label));
            lines.push(Line::from(format!("  {readout}")));
        }
    }
    lines
}

/// The runs a chart draws: the main run, then the comparison run when it is on.
pub fn shown_runs(app: &App) -> Vec<&ShownRun> {
    app.main.shown.iter().chain(app.compare_run()).collect()
}

/// A series against x/L, scaled (1000 for mm).
pub fn against_xi(series: &Series, values: &[f64], scale: f64) -> Vec<(f64, f64)> {
    series
        .xi
        .iter()
        .zip(values)
        .map(|(&xi, &v)| (xi, v * scale))
        .collect()
}

/// The smallest and largest y of some curves, or None when they have no point.
pub fn y_extent<'a>(curves: impl IntoIterator<Item = &'a Curve>) -> Option<(f64, f64)> {
    curves
        .into_iter()
        .flat_map(|c| c.points.iter().map(|p| p.1))
        .filter(|y| y.is_finite())
        .fold(None, |range, y| match range {
            None => Some((y, y)),
            Some((lo, hi)) => Some((f64::min(lo, y), f64::max(hi, y))),
        })
}

/// The (value, x/L) of the least or greatest of `values`.
pub fn extreme(series: &Series, values: &[f64], greatest: bool) -> Option<(f64, f64)> {
    let pick = |a: &(f64, f64), b: &(f64, f64)| {
        if greatest {
            a.0.total_cmp(&b.0)
        } else {
            b.0.total_cmp(&a.0)
        }
    };
    values
        .iter()
        .copied()
        .zip(series.xi.iter().copied())
        .max_by(pick)
}

/// The legend sample of curve `slot`, in its style.
pub fn glyph(marker: MarkerSet, slot: usize, theme: &Theme) -> Span<'static> {
    Span::styled(marker.curve(slot).sample, theme.curve(slot))
}

/// A run's legend label: its curve's glyph and its contact law.
pub fn law_label(
    marker: MarkerSet,
    slot: usize,
    law: impl std::fmt::Display,
    theme: &Theme,
) -> Vec<Span<'static>> {
    vec![glyph(marker, slot, theme), Span::raw(format!(" {law}"))]
}

/// A chart to draw: header lines (legend and readouts) over curves against x/L, drawn in order, the last on top (the
/// main run's).
pub struct Plot {
    pub header: Vec<Line<'static>>,
    pub curves: Vec<Curve>,
    /// The y axis's quantity and unit, e.g. "w (mm)".
    pub y_title: String,
    pub y_range: (f64, f64),
}

/// Draws the header lines at the top of `area`, then the chart in the rest.
pub fn draw(frame: &mut Frame, area: Rect, plot: Plot, app: &App, theme: &Theme) {
    let Plot {
        header,
        curves,
        y_title,
        y_range,
    } = plot;
    let [header_area, chart_area] =
        Layout::vertical([Constraint::Length(header.len() as u16), Constraint::Fill(1)])
            .areas(area);
    frame.render_widget(Paragraph::new(header), header_area);
    let (y_bounds, y_labels) = nice_axis(
        y_range.0,
        y_range.1,
        usize::from(chart_area.height / 2).clamp(3, 6),
    );
    let x_labels: &[&str] = if chart_area.width >= 50 {
        &["0", "0.25", "0.5", "0.75", "1"]
    } else {
        &["0", "0.5", "1"]
    };
    let marker = app.marker();
    let datasets = curves
        .iter()
        .map(|curve| {
            Dataset::default()
                .data(&curve.points)
                .marker(curve.marker.unwrap_or(marker.curve(curve.slot).marker))
                .graph_type(curve.graph)
                .style(theme.curve(curve.slot))
        })
        .collect();
    let chart = Chart::new(datasets)
        .x_axis(
            Axis::default()
                .title("x/L")
                .bounds([0.0, 1.0])
                .labels(x_labels.iter().copied())
                .style(theme.dim()),
        )
        .y_axis(
            Axis::default()
                .title(y_title)
                .bounds(y_bounds)
                .labels(y_labels)
                .style(theme.dim()),
        )
        .legend_position(None);
    frame.render_widget(chart, chart_area);
}

/// What the chart area says while there is no run to draw: running, cancelled or failed.
pub fn placeholder(frame: &mut Frame, area: Rect, app: &App, theme: &Theme) {
    let (text, style) = match &app.main.activity {
        Activity::Failed(message) => (format!("error: the run failed: {message}"), theme.error()),
        Activity::Cancelled => (
            "the run was cancelled; r runs it again".to_string(),
            Style::new(),
        ),
        _ => ("running the solver…".to_string(), theme.dim()),
    };
    frame.render_widget(
        Paragraph::new(Span::styled(text, style)).wrap(Wrap { trim: true }),
        area,
    );
}

/// Round bounds covering `lo..hi` and their labels, evenly spaced: of the steps that give 3 to `max_labels`
/// labels, the one that wastes the least of the chart.
pub fn nice_axis(lo: f64, hi: f64, max_labels: usize) -> ([f64; 2], Vec<String>) {
    let (mut lo, mut hi) = if lo.is_finite() && hi.is_finite() {
        (lo, hi)
    } else {
        (0.0, 1.0)
    };
    if hi - lo <= 1e-12 * hi.abs().max(lo.abs()).max(1e-300) {
        let pad = if hi == 0.0 { 1.0 } else { hi.abs() * 0.1 };
        lo -= pad;
        hi += pad;
    }
    let (first, last, step) = (3..=max_labels.max(3))
        .map(|labels| {
            let step = nice_step((hi - lo) / (labels - 1) as f64);
            ((lo / step).floor(), (hi / step).ceil(), step)
        })
        .min_by(|a, b| ((a.1 - a.0) * a.2).total_cmp(&((b.1 - b.0) * b.2)))
        .unwrap_or((0.0, 1.0, 1.0));
    let count = (last - first).round() as usize + 1;
    let labels = (0..count)
        .map(|i| tick_label((first + i as f64) * step, step))
        .collect();
    ([first * step, last * step], labels)
}

/// 1, 2, 2.5 or 5 times a power of ten, at least `raw`.
fn nice_step(raw: f64) -> f64 {
    let power = 10f64.powf(raw.log10().floor());
    [1.0, 2.0, 2.5, 5.0, 10.0]
        .into_iter()
        .map(|m| m * power)
        .find(|step| *step >= raw * (1.0 - 1e-9))
        .unwrap_or(10.0 * power)
}

/// A tick with as many decimals as its step needs.
fn tick_label(value: f64, step: f64) -> String {
    let decimals = (0..10).find(|d| {
        let scaled = step * 10f64.powi(*d);
        (scaled - scaled.round()).abs() < 1e-6 * scaled.max(1.0)
    });
    let text = format!("{value:.*}", decimals.unwrap_or(10) as usize);
    if text
        .trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        "0".to_string()
    } else {
        text
    }
}

/// A readout value with three significant figures.
pub fn figure(value: f64) -> String {
    if value == 0.0 || !value.is_finite() {
        return format!("{value}");
    }
    let magnitude = value.abs().log10().floor() as i32;
    let decimals = (2 - magnitude).clamp(0, 9) as usize;
    format!("{value:.decimals$}")
}

/// A duration for the status: milliseconds below a second, seconds above, two or three digits.
pub fn duration(d: std::time::Duration) -> String {
    let seconds = d.as_secs_f64();
    match seconds {
        s if s < 0.01 => format!("{:.1} ms", s * 1e3),
        s if s < 1.0 => format!("{:.0} ms", s * 1e3),
        s if s < 10.0 => format!("{s:.1} s"),
        s => format!("{s:.0} s"),
    }
}

/// The unit a force is best read in: (name, factor from N).
pub fn force_unit(max_abs: f64) -> (&'static str, f64) {
    if max_abs >= 1000.0 {
        ("kN", 1e-3)
    } else {
        ("N", 1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn axes_are_round_and_tight() {
        let (bounds, labels) = nice_axis(-3.94, 0.12, 6);
        assert_eq!(bounds, [-4.0, 1.0]);
        assert_eq!(labels, ["-4", "-3", "-2", "-1", "0", "1"]);
        let (bounds, labels) = nice_axis(-7.1, 4.9, 6);
        assert_eq!(bounds, [-7.5, 5.0]);
        assert_eq!(labels, ["-7.5", "-5.0", "-2.5", "0", "2.5", "5.0"]);
        let (bounds, labels) = nice_axis(0.0, 19.5, 3);
        assert_eq!(bounds, [0.0, 20.0]);
        assert_eq!(labels, ["0", "10", "20"]);
        let (bounds, _) = nice_axis(0.0, 0.0, 3);
        assert!(bounds[0] < 0.0 && bounds[1] > 0.0);
        let (bounds, _) = nice_axis(f64::NAN, 1.0, 3);
        assert_eq!(bounds, [0.0, 1.0]);
    }

    #[test]
    fn durations_are_short() {
        use std::time::Duration;
        assert_eq!(duration(Duration::from_micros(4321)), "4.3 ms");
        assert_eq!(duration(Duration::from_millis(12)), "12 ms");
        assert_eq!(duration(Duration::from_millis(2440)), "2.4 s");
        assert_eq!(duration(Duration::from_secs(75)), "75 s");
    }

    #[test]
    fn figures_have_three_significant_digits() {
        assert_eq!(figure(-3.9412), "-3.94");
        assert_eq!(figure(1523.4), "1523");
        assert_eq!(figure(0.012345), "0.0123");
        assert_eq!(figure(0.0), "0");
    }
}
