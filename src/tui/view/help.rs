//! The `?` overlay: every binding of the key table, by context, in two columns where the width allows: at 80×24 the
//! main screen's keys fit without scrolling (pairs such as ↑/↓ share a line); the popups' own keys follow when there
//! is room (their footers name them too), and the help scrolls when there is not.

use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::text::Line;
use ratatui::widgets::Paragraph;

use super::super::app::App;
use super::super::glyphs::MarkerSet;
use super::super::keys::{BINDINGS, Binding, Context, hint_line};
use super::{Theme, popup, truncate};

/// The help's sections in order: a heading and the contexts it lists. The main screen's come first.
const SECTIONS: [(&str, &[Context]); 13] = [
    ("Form", &[Context::Form]),
    ("Editing a field", &[Context::Edit]),
    ("Typing", &[Context::Typing]),
    ("Views", &[Context::Views]),
    ("Chart (focused)", &[Context::Chart]),
    ("Shape view", &[Context::Shape]),
    ("Explorer", &[Context::General, Context::Always]),
    ("Help", &[Context::Help]),
    ("Preset picker", &[Context::Picker]),
    ("Saving a preset", &[Context::SavePath]),
    ("Overwrite?", &[Context::SaveConfirm]),
    ("Quit with unsaved changes?", &[Context::QuitConfirm]),
    ("Load over unsaved changes?", &[Context::LoadConfirm]),
];

/// How many of [`SECTIONS`] are the main screen's (the rest are the popups').
pub const MAIN_SCREEN_SECTIONS: usize = 7;

/// The contexts of the main screen's sections, in order.
pub fn main_screen_contexts() -> impl Iterator<Item = Context> {
    SECTIONS[..MAIN_SCREEN_SECTIONS]
        .iter()
        .flat_map(|(_, contexts)| contexts.iter().copied())
}

/// One line of the help per binding, or per pair of bindings: the keys, and what they do.
pub fn rows(context: Context, marker: MarkerSet) -> Vec<(String, &'static str)> {
    let bindings: Vec<&Binding> = BINDINGS.iter().filter(|b| b.context == context).collect();
    let mut rows = Vec::new();
    let mut i = 0;
    while i < bindings.len() {
        let binding = bindings[i];
        match (binding.paired, bindings.get(i + 1)) {
            (Some(text), Some(next)) => {
                rows.push((
                    format!("{} {}", binding.keys_text(marker), next.keys_text(marker)),
                    text,
                ));
                i += 2;
            }
            _ => {
                rows.push((binding.keys_text(marker), binding.help));
                i += 1;
            }
        }
    }
    rows
}

/// The explorer's keys as a Markdown table (docs/reference/explorer-keys.md): a row per line of the help (a pair of
/// keys shares one), section by section, keys named as the help names them on a UTF-8 terminal.
/// `tests/tui_snapshots.rs` keeps the document in step with it.
pub fn markdown_table() -> String {
    let mut table = String::from("| where | keys | what they do |\n|---|---|---|\n");
    for (title, contexts) in SECTIONS {
        for context in contexts.iter() {
            for (keys, help) in rows(*context, MarkerSet::Braille) {
                let keys = keys.replace('|', "\\|");
                table.push_str(&format!("| {title} | `{keys}` | {help} |\n"));
            }
        }
    }
    table
}

/// The help's sections: a heading, then a line per row, keys aligned in a column `key_width` wide.
fn sections(app: &App, theme: &Theme) -> Vec<Vec<Line<'static>>> {
    let marker = app.marker();
    let all: Vec<Vec<(String, &str)>> = SECTIONS
        .iter()
        .map(|(_, contexts)| contexts.iter().flat_map(|&c| rows(c, marker)).collect())
        .collect();
    let key_width = all
        .iter()
        .flatten()
        .map(|(keys, _)| keys.chars().count())
        .max()
        .unwrap_or(0);
    SECTIONS
        .iter()
        .zip(all)
        .map(|((title, _), rows)| {
            let mut lines = vec![Line::styled(*title, theme.heading())];
            lines.extend(
                rows.into_iter()
                    .map(|(keys, help)| Line::from(format!("{keys:<key_width$} {help}"))),
            );
            lines
        })
        .collect()
}

/// Lays the sections out in `count` columns of `height` lines, in order, a section going on in the next column
/// when it does not fit (never leaving a heading alone at the bottom of a column); the lines past the last column
/// are left for scrolling.
fn columns(
    sections: Vec<Vec<Line<'static>>>,
    count: usize,
    height: usize,
) -> Vec<Vec<Line<'static>>> {
    let count = count.max(1);
    let height = height.max(2);
    let mut columns: Vec<Vec<Line<'static>>> = vec![Vec::new()];
    for section in sections {
        for (n, line) in section.into_iter().enumerate() {
            let current = columns.last_mut().expect("one column at least");
            let heading_at_bottom = n == 0 && current.len() + 1 == height;
            if (current.len() >= height || heading_at_bottom) && columns.len() < count {
                columns.push(Vec::new());
            }
            columns.last_mut().expect("one column").push(line);
        }
    }
    columns
}

pub fn draw(frame: &mut Frame, area: Rect, app: &App, scroll: u16, theme: &Theme) {
    let footer = hint_line(&[Context::Help], app.marker());
    let inner = popup(
        frame,
        area,
        if area.width < 100 {
            area.width
        } else {
            area.width.saturating_sub(4).min(120)
        },
        area.height,
        Line::from(" Keys "),
        Line::from(format!(" {footer} ")),
    );
    let count: u16 = if inner.width >= 70 { 2 } else { 1 };
    let columns = columns(
        sections(app, theme),
        count.into(),
        usize::from(inner.height),
    );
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
