//! The `?` overlay: every binding of the key table, by context, in one or two columns, scrollable.

use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::text::Line;
use ratatui::widgets::Paragraph;

use super::super::app::App;
use super::super::keys::{BINDINGS, Context, hint_line};
use super::{Theme, popup, truncate};

/// The order of the help's sections.
const SECTIONS: [Context; 13] = [
    Context::Form,
    Context::Edit,
    Context::Typing,
    Context::Views,
    Context::Chart,
    Context::Shape,
    Context::General,
    Context::Always,
    Context::Help,
    Context::Picker,
    Context::SavePath,
    Context::SaveConfirm,
    Context::QuitConfirm,
];

/// The help's sections: a heading per context, then its keys and what they do.
fn sections(app: &App, theme: &Theme) -> Vec<Vec<Line<'static>>> {
    let marker = app.marker();
    let key_width = BINDINGS
        .iter()
        .map(|b| b.keys_text(marker).chars().count())
        .max()
        .unwrap_or(0);
    SECTIONS
        .iter()
        .map(|&context| {
            let mut lines = vec![Line::styled(context.title(), theme.heading())];
            for binding in BINDINGS.iter().filter(|b| b.context == context) {
                lines.push(Line::from(format!(
                    "  {:<key_width$}  {}",
                    binding.keys_text(marker),
                    binding.help
                )));
            }
            lines
        })
        .collect()
}

/// Splits the sections between `count` columns of about equal length, never a section across two.
fn columns(sections: Vec<Vec<Line<'static>>>, count: usize) -> Vec<Vec<Line<'static>>> {
    let total: usize = sections.iter().map(Vec::len).sum();
    let target = total.div_ceil(count.max(1));
    let mut columns: Vec<Vec<Line<'static>>> = vec![Vec::new()];
    for section in sections {
        let filled = columns.len();
        match columns.last_mut() {
            Some(current)
                if current.is_empty()
                    || current.len() + section.len() <= target
                    || filled >= count =>
            {
                current.extend(section)
            }
            _ => columns.push(section),
        }
    }
    columns
}

pub fn draw(frame: &mut Frame, area: Rect, app: &App, scroll: u16, theme: &Theme) {
    let footer = hint_line(&[Context::Help], app.marker());
    let inner = popup(
        frame,
        area,
        area.width.saturating_sub(4).min(120),
        area.height.saturating_sub(2),
        Line::from(" Keys "),
        Line::from(format!(" {footer} ")),
    );
    let count: u16 = if inner.width >= 76 { 2 } else { 1 };
    let columns = columns(sections(app, theme), count.into());
    let rows = columns.iter().map(Vec::len).max().unwrap_or(0);
    let scroll = usize::from(scroll).min(rows.saturating_sub(usize::from(inner.height)));
    let column_width = inner.width / count;
    for (c, column) in columns.into_iter().enumerate() {
        let shown: Vec<Line<'static>> = column
            .into_iter()
            .skip(scroll)
            .map(|line| {
                let text: String = line.spans.iter().map(|s| s.content.as_ref()).collect();
                Line::styled(
                    truncate(&text, usize::from(column_width.saturating_sub(1))),
                    line.style,
                )
            })
            .collect();
        let rect = Rect::new(
            inner.x + c as u16 * column_width,
            inner.y,
            column_width,
            inner.height,
        );
        frame.render_widget(Paragraph::new(shown), rect);
    }
}
