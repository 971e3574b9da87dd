//! View 2: the unsprung mass's displacement u and the beam's deflection w under it against x/L (the paper's Fig. 3):
//! where u rises above w the oscillator is in flight.

use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};

use super::super::app::App;
use super::chart::{self, Curve, Plot, against_xi, glyph, legend, shown_runs, y_extent};
use super::number::{percent, quantity};
use super::{Theme, panel};

pub fn draw(frame: &mut Frame, area: Rect, app: &App, theme: &Theme) {
    let inner = panel(
        frame,
        area,
        Line::from(" 2 Unsprung mass u and beam w under it "),
        theme,
    );
    let runs = shown_runs(app);
    if runs.is_empty() {
        return chart::placeholder(frame, inner, app, theme);
    }
    let marker = app.marker();
    let mut entries = Vec::new();
    let mut curves = Vec::new();
    for (i, shown) in runs.into_iter().enumerate() {
        let (u_slot, w_slot) = (2 * i, 2 * i + 1);
        let run = &shown.run;
        let series = &run.series;
        // The gap u − w under the oscillator (m), positive in flight.
        let gap = series
            .u
            .iter()
            .zip(&series.w_load)
            .map(|(u, w)| u - w)
            .fold(0.0, f64::max);
        let flight: f64 = run.separations.iter().map(|s| s.xi_end - s.xi_start).sum();
        let label = vec![
            glyph(marker, u_slot, theme),
            Span::raw(" u  "),
            glyph(marker, w_slot, theme),
            Span::raw(format!(" w  {}", shown.label())),
        ];
        let readout = format!(
            "max gap {}, in flight over {} of x/L",
            quantity(gap, "m"),
            percent(flight)
        );
        entries.push((label, readout));
        // The comparison run under the run: each run's curves go in front of those pushed before.
        curves.splice(
            0..0,
            [
                Curve::line(against_xi(series, &series.w_load), w_slot).of(shown),
                Curve::line(against_xi(series, &series.u), u_slot).of(shown),
            ],
        );
    }
    let plot = Plot {
        header: legend(entries, inner.width),
        y_range: y_extent(&curves).unwrap_or((-1.0, 1.0)),
        curves,
        y_quantity: "u, w".to_string(),
        y_unit: "m",
    };
    chart::draw(frame, inner, plot, app, theme);
}
