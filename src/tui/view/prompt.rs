//! The save prompt: the preset's name (prefilled with the current one) and the file it gives, then, for a file that
//! exists, the y/n question; a failed save says why (the old file is kept). And the question `q` asks when the
//! scenario has unsaved changes, and the one the picker asks before a preset replaces them.

use ratatui::Frame;
use ratatui::layout::{Position, Rect};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Paragraph, Wrap};

use super::super::app::{Picker, SavePrompt};
use super::super::glyphs::MarkerSet;
use super::super::keys::{Context, hint_line};
use super::{Theme, popup};

pub fn draw(frame: &mut Frame, area: Rect, prompt: &SavePrompt, marker: MarkerSet, theme: &Theme) {
    let context = if prompt.confirm_overwrite {
        Context::SaveConfirm
    } else {
        Context::SavePath
    };
    let footer = hint_line(&[context], marker);
    let inner = popup(
        frame,
        area,
        area.width.saturating_sub(4).min(72),
        8,
        Line::from(" Save preset "),
        Line::from(format!(" {footer} ")),
    );
    let room = usize::from(inner.width.saturating_sub(2)).max(1);
    let (shown, column) = prompt.name.window(room);
    let target = prompt.target().map_or_else(
        || "(no file: type a name)".to_string(),
        |p| p.display().to_string(),
    );
    let mut lines = if prompt.confirm_overwrite {
        vec![
            Line::from(format!("{target} exists.")),
            Line::from("Overwrite it? y: yes, n: no (choose another name)"),
        ]
    } else {
        vec![
            Line::from("Save the scenario as a preset named:"),
            Line::from(vec![
                Span::raw("["),
                Span::styled(format!("{shown:<room$}"), theme.editing()),
                Span::raw("]"),
            ]),
            Line::from(format!("to {target}")),
        ]
    };
    if let Some(error) = &prompt.error {
        lines.push(Line::styled(format!("error: {error}"), theme.error()));
    }
    frame.render_widget(Paragraph::new(lines).wrap(Wrap { trim: false }), inner);
    if !prompt.confirm_overwrite && inner.height > 1 {
        frame.set_cursor_position(Position::new(inner.x + 1 + column as u16, inner.y + 1));
    }
}

/// "unsaved changes — quit anyway? y/n".
pub fn draw_quit(frame: &mut Frame, area: Rect, marker: MarkerSet) {
    let footer = hint_line(&[Context::QuitConfirm], marker);
    let inner = popup(
        frame,
        area,
        area.width.saturating_sub(4).min(48),
        5,
        Line::from(" Quit "),
        Line::from(format!(" {footer} ")),
    );
    let lines = vec![
        Line::from(QUIT_QUESTION),
        Line::from("(w saves them as a preset)"),
    ];
    frame.render_widget(Paragraph::new(lines).wrap(Wrap { trim: false }), inner);
}

/// "unsaved changes — load NAME anyway? y/n", over the picker's selected preset.
pub fn draw_load(frame: &mut Frame, area: Rect, picker: &Picker, marker: MarkerSet) {
    let footer = hint_line(&[Context::LoadConfirm], marker);
    let inner = popup(
        frame,
        area,
        area.width.saturating_sub(4).min(56),
        5,
        Line::from(" Load "),
        Line::from(format!(" {footer} ")),
    );
    let name = picker.chosen().map_or("the preset", |e| e.name.as_str());
    let lines = vec![
        Line::from(format!("unsaved changes — load {name} anyway? y/n")),
        Line::from("(u undoes the load; w saves them as a preset)"),
    ];
    frame.render_widget(Paragraph::new(lines).wrap(Wrap { trim: false }), inner);
}

/// What `q` asks with unsaved changes.
pub const QUIT_QUESTION: &str = "unsaved changes — quit anyway? y/n";
