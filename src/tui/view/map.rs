//! View 4: the separation-region map of a sweep (the paper's Fig. 8): x/L across, the swept value up, a cell marked
//! where the oscillator is in flight, one glyph per layer of the overlay (two contact laws, say) and `#` where several
//! layers fly. It fills as the sweep's runs finish, under a progress gauge.

use ratatui::Frame;
use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::Style;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Gauge, Paragraph, Wrap};

use beamsep_core::simulation::Interval;

use super::super::app::{Activity, App, SweepMap};
use super::super::form::{label_of, unit_of};
use super::super::glyphs::{LAYER_GLYPHS, OVERLAP_GLYPH};
use super::chart::{duration, figure};
use super::{Theme, panel};

pub fn draw(frame: &mut Frame, area: Rect, app: &App, theme: &Theme) {
    let sweep = &app.sweep;
    let title = format!(" 4 Separation map: {} against x/L ", label_of(&sweep.param));
    let inner = panel(frame, area, Line::from(title), theme);
    let legend = legend_lines(app, theme, inner.width);
    let [legend_area, progress_area, map_area] = Layout::vertical([
        Constraint::Length(legend.len() as u16),
        Constraint::Length(1),
        Constraint::Fill(1),
    ])
    .areas(inner);
    frame.render_widget(Paragraph::new(legend), legend_area);
    draw_progress(frame, progress_area, app, theme);
    let unit = unit_of(&sweep.param);
    let y_title = if unit.is_empty() {
        label_of(&sweep.param).to_string()
    } else {
        format!("{} ({unit})", label_of(&sweep.param))
    };
    draw_grid(frame.buffer_mut(), map_area, sweep, &y_title, app, theme);
}

/// The layers' glyphs and labels, packed into as few lines as the width allows.
fn legend_lines(app: &App, theme: &Theme, width: u16) -> Vec<Line<'static>> {
    let sweep = &app.sweep;
    let mut entries: Vec<Vec<Span<'static>>> = sweep
        .labels
        .iter()
        .enumerate()
        .map(|(i, label)| {
            vec![
                Span::styled(
                    LAYER_GLYPHS[i % LAYER_GLYPHS.len()].to_string(),
                    theme.curve(i),
                ),
                Span::raw(format!(" {label}")),
            ]
        })
        .collect();
    if sweep.labels.len() > 1 {
        let several = if sweep.labels.len() == 2 {
            "both"
        } else {
            "several"
        };
        entries.push(vec![
            Span::styled(OVERLAP_GLYPH.to_string(), theme.heading()),
            Span::raw(format!(" {several}")),
        ]);
    }
    if sweep.done < sweep.total() {
        entries.push(vec![
            Span::raw(app.marker().pending()),
            Span::raw(" not run yet"),
        ]);
    }
    let mut lines = Vec::new();
    let mut line: Vec<Span<'static>> = Vec::new();
    let mut used = 0;
    for entry in entries {
        let entry_width: usize = entry.iter().map(Span::width).sum();
        if used > 0 && used + 2 + entry_width > usize::from(width) {
            lines.push(Line::from(std::mem::take(&mut line)));
            used = 0;
        }
        if used > 0 {
            line.push(Span::raw("  "));
            used += 2;
        }
        used += entry_width;
        line.extend(entry);
    }
    lines.push(Line::from(line));
    lines
}

fn draw_progress(frame: &mut Frame, area: Rect, app: &App, theme: &Theme) {
    let sweep = &app.sweep;
    let (done, total) = (sweep.done, sweep.total());
    let failed = match sweep.failures {
        0 => String::new(),
        n => format!(", {n} failed"),
    };
    let text = match &sweep.activity {
        Activity::Running => {
            let left = sweep.time_left().map_or_else(String::new, |left| {
                format!(", about {} left", duration(left))
            });
            let ratio = if total == 0 {
                0.0
            } else {
                done as f64 / total as f64
            };
            let gauge = Gauge::default()
                .ratio(ratio.clamp(0.0, 1.0))
                .label(format!("{done}/{total} runs{left}{failed}"))
                .gauge_style(theme.curve(0))
                .use_unicode(!app.marker().is_ascii());
            frame.render_widget(gauge, area);
            return;
        }
        Activity::Cancelling => Span::raw(format!("cancelling at {done}/{total} runs…")),
        Activity::Cancelled => Span::raw(format!(
            "cancelled at {done}/{total} runs; r runs the sweep again"
        )),
        Activity::Failed(message) => Span::styled(format!("error: {message}"), theme.error()),
        Activity::Idle => {
            let separated = sweep
                .runs
                .iter()
                .flatten()
                .flatten()
                .filter(|r| !r.separations.is_empty())
                .count();
            Span::raw(format!(
                "{total} runs, {separated} with a separation{failed}, in {}",
                duration(sweep.elapsed)
            ))
        }
    };
    frame.render_widget(Paragraph::new(text).wrap(Wrap { trim: true }), area);
}

/// The map itself, with its axes: the swept value up the left, x/L along the bottom.
fn draw_grid(
    buf: &mut Buffer,
    area: Rect,
    sweep: &SweepMap,
    y_title: &str,
    app: &App,
    theme: &Theme,
) {
    let values = &sweep.values;
    if area.height < 4 || area.width < 12 || values.is_empty() {
        return;
    }
    let rows = usize::from(area.height - 3);
    // Row r (0 at the bottom) shows the values of indices first(r)..first(r + 1), at least one.
    let first = |r: usize| r * values.len() / rows;
    let range = |r: usize| first(r)..first(r + 1).max(first(r) + 1).min(values.len());
    // The axis runs from the first value (bottom row) to the last (top row).
    let label_rows = [rows - 1, (rows - 1) / 2, 0];
    let labelled = [values.len() - 1, first((rows - 1) / 2), 0];
    let labels: Vec<String> = labelled.iter().map(|&i| figure(values[i])).collect();
    let label_width = labels
        .iter()
        .map(|l| l.chars().count())
        .max()
        .unwrap_or(1)
        .max(3) as u16;
    let axis_x = area.x + label_width;
    let grid_x = axis_x + 1;
    let columns = usize::from(area.right().saturating_sub(grid_x));
    if columns == 0 {
        return;
    }
    let top = area.y + 1;
    buf.set_stringn(area.x, area.y, y_title, area.width.into(), theme.dim());
    let layers = sweep.runs.len();
    let pending = app.marker().pending();
    for r in 0..rows {
        let y = top + (rows - 1 - r) as u16;
        buf[(axis_x, y)].set_symbol("│").set_style(theme.dim());
        if let Some(i) = label_rows.iter().position(|&lr| lr == r) {
            let label = &labels[i];
            buf.set_string(axis_x - label.chars().count() as u16, y, label, theme.dim());
        }
        let indices = range(r);
        // The flights of each layer in this row, and whether any of its runs has finished.
        let flights: Vec<Vec<Interval>> = sweep
            .runs
            .iter()
            .map(|layer| {
                layer[indices.clone()]
                    .iter()
                    .flatten()
                    .flat_map(|run| run.separations.iter().copied())
                    .collect()
            })
            .collect();
        let finished = sweep
            .runs
            .iter()
            .any(|layer| layer[indices.clone()].iter().any(Option::is_some));
        for c in 0..columns {
            let (x0, x1) = (c as f64 / columns as f64, (c + 1) as f64 / columns as f64);
            let airborne: Vec<usize> = (0..layers)
                .filter(|&l| flights[l].iter().any(|f| f.xi_start < x1 && f.xi_end > x0))
                .collect();
            let cell = &mut buf[(grid_x + c as u16, y)];
            match airborne[..] {
                [] if !finished => cell.set_symbol(pending).set_style(theme.dim()),
                [] => cell.set_symbol(" ").set_style(Style::new()),
                [layer] => cell
                    .set_symbol(&LAYER_GLYPHS[layer % LAYER_GLYPHS.len()].to_string())
                    .set_style(theme.curve(layer)),
                _ => cell
                    .set_symbol(&OVERLAP_GLYPH.to_string())
                    .set_style(theme.heading()),
            };
        }
    }
    let axis_y = top + rows as u16;
    buf[(axis_x, axis_y)].set_symbol("└").set_style(theme.dim());
    for c in 0..columns {
        buf[(grid_x + c as u16, axis_y)]
            .set_symbol("─")
            .set_style(theme.dim());
    }
    let label_y = axis_y + 1;
    buf.set_string(area.x, label_y, "x/L", theme.dim());
    let ticks: &[(f64, &str)] = if columns >= 40 {
        &[
            (0.0, "0"),
            (0.25, "0.25"),
            (0.5, "0.5"),
            (0.75, "0.75"),
            (1.0, "1"),
        ]
    } else {
        &[(0.0, "0"), (0.5, "0.5"), (1.0, "1")]
    };
    for &(at, text) in ticks {
        let width = text.len();
        let centre = (at * (columns - 1) as f64).round() as usize;
        let start = centre
            .saturating_sub(width / 2)
            .min(columns - width.min(columns));
        buf.set_string(grid_x + start as u16, label_y, text, theme.dim());
    }
}
