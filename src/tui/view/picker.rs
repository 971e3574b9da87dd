//! The preset picker: the presets built into the binary, then the files of the presets folder (one that does not load
//! says why), the selected one marked `›`.

use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::text::Line;
use ratatui::widgets::Paragraph;

use crate::presets::PresetSource;

use super::super::app::Picker;
use super::super::glyphs::MarkerSet;
use super::super::keys::{Context, hint_line};
use super::{Theme, popup, truncate};

pub fn draw(frame: &mut Frame, area: Rect, picker: &Picker, marker: MarkerSet, theme: &Theme) {
    let footer = hint_line(&[Context::Picker], marker);
    let height = (picker.entries.len() as u16).saturating_add(2).max(3);
    let inner = popup(
        frame,
        area,
        area.width.saturating_sub(4).min(100),
        height.min(area.height.saturating_sub(2)),
        Line::from(" Presets "),
        Line::from(format!(" {footer} ")),
    );
    let width = usize::from(inner.width);
    let name_width = picker
        .entries
        .iter()
        .map(|e| e.name.chars().count())
        .max()
        .unwrap_or(0)
        .min(24);
    let lines: Vec<Line<'static>> = picker
        .entries
        .iter()
        .enumerate()
        .map(|(i, entry)| {
            let mark = if i == picker.selected { "›" } else { " " };
            let origin = match entry.source {
                PresetSource::BuiltIn => "built-in",
                PresetSource::File(_) => "file",
            };
            let about = match &entry.problem {
                Some(problem) => format!("! {problem}"),
                None => entry.description.clone(),
            };
            let name = truncate(&entry.name, name_width);
            let text = truncate(
                &format!("{mark} {name:<name_width$}  {origin:<8}  {about}"),
                width,
            );
            let style = match (i == picker.selected, entry.problem.is_some()) {
                (true, _) => theme.selected(),
                (false, true) => theme.error(),
                (false, false) => Default::default(),
            };
            Line::styled(text, style)
        })
        .collect();
    let rows = usize::from(inner.height);
    let offset = (picker.selected + 1).saturating_sub(rows);
    if lines.is_empty() {
        frame.render_widget(Paragraph::new("no presets"), inner);
    } else {
        frame.render_widget(Paragraph::new(lines).scroll((offset as u16, 0)), inner);
    }
}
