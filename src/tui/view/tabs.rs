//! The tab bar: the five views with their keys (the open one in brackets), and what the charts compare with.

use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};

use crate::view_section::ViewName;

use super::super::app::App;
use super::Theme;

pub fn draw(frame: &mut Frame, area: Rect, app: &App, theme: &Theme) {
    let tabs: Vec<Span<'static>> = ViewName::ALL
        .iter()
        .enumerate()
        .map(|(i, view)| {
            let text = format!("{} {}", i + 1, view.name());
            if *view == app.view() {
                Span::styled(format!("[{text}]"), theme.selected())
            } else {
                Span::raw(format!(" {text} "))
            }
        })
        .collect();
    let used: usize = tabs.iter().map(Span::width).sum();
    frame.render_widget(Line::from(tabs), area);
    let compare = if app.compare_active() {
        format!("vs {}", app.view.compare_law)
    } else {
        "no comparison".to_string()
    };
    let right = format!("{compare} | {}", app.scenario.name);
    let fits = [right, compare]
        .into_iter()
        .find(|text| used + 1 + text.chars().count() <= usize::from(area.width));
    if let Some(text) = fits {
        frame.render_widget(Line::from(text).right_aligned().style(theme.dim()), area);
    }
}
