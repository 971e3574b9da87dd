//! The save prompt: the path to write the preset to, then, for a file that exists, the y/n question; a failed save
//! says why (the old file is kept).

use ratatui::Frame;
use ratatui::layout::{Position, Rect};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Paragraph, Wrap};

use super::super::app::SavePrompt;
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
        7,
        Line::from(" Save preset "),
        Line::from(format!(" {footer} ")),
    );
    let room = usize::from(inner.width.saturating_sub(2)).max(1);
    let (shown, column) = prompt.path.window(room);
    let mut lines = if prompt.confirm_overwrite {
        vec![
            Line::from(format!("{} exists.", prompt.path.text())),
            Line::from("Overwrite it? y: yes, n: no (choose another path)"),
        ]
    } else {
        vec![
            Line::from("Write the scenario as a preset (TOML) to:"),
            Line::from(vec![
                Span::raw("["),
                Span::styled(format!("{shown:<room$}"), theme.editing()),
                Span::raw("]"),
            ]),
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
