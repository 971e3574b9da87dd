//! View 3: the contact force against x/L, zero in flight, with the flight intervals marked under the curves.

use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::text::Line;
use ratatui::widgets::GraphType;

use super::super::app::App;
use super::chart::{
    self, Curve, Plot, against_xi, extreme, law_label, legend, shown_runs, y_extent,
};
use super::number::{position, quantity};
use super::{Theme, panel};

/// The characters that mark the flight intervals of the run and of the comparison run.
const FLIGHT_MARKS: [char; 3] = ['=', '~', '-'];

pub fn draw(frame: &mut Frame, area: Rect, app: &App, theme: &Theme) {
    let inner = panel(frame, area, Line::from(" 3 Contact force "), theme);
    let runs = shown_runs(app);
    if runs.is_empty() {
        return chart::placeholder(frame, inner, app, theme);
    }
    let mut entries = Vec::new();
    let mut curves: Vec<Curve> = Vec::new();
    for (slot, shown) in runs.iter().enumerate() {
        let series = &shown.run.series;
        let mut readout = match extreme(series, &series.contact_force, true) {
            Some((high, at)) => format!("max {} at x/L {}", quantity(high, "N"), position(at, 2)),
            None => "no samples".to_string(),
        };
        // Only the bilateral law pulls: a negative minimum is where a unilateral contact would have let go.
        if let Some((low, at)) =
            extreme(series, &series.contact_force, false).filter(|(low, _)| *low < 0.0)
        {
            readout.push_str(&format!(
                ", min {} at {}",
                quantity(low, "N"),
                position(at, 2)
            ));
        }
        let flights = shown.run.separations.len();
        if flights > 0 {
            let plural = if flights == 1 { "" } else { "s" };
            readout.push_str(&format!(
                ", {flights} flight{plural} ({})",
                FLIGHT_MARKS[slot]
            ));
        }
        entries.push((law_label(app.marker(), slot, shown.label(), theme), readout));
        curves.insert(
            0,
            Curve::line(against_xi(series, &series.contact_force), slot).of(shown),
        );
    }
    let (low, high) = y_extent(&curves).unwrap_or((0.0, 1.0));
    let (low, high) = (low.min(0.0), high.max(0.0));
    let span = (high - low).max(f64::MIN_POSITIVE);
    for (slot, shown) in runs.iter().enumerate() {
        // The marks lie just under the lowest force, one row apart.
        let y = low - span * 0.06 * (slot + 1) as f64;
        for flight in &shown.run.separations {
            let points = vec![(flight.xi_start, y), (flight.xi_end, y)];
            curves.push(Curve::marked(points, slot, GraphType::Line, FLIGHT_MARKS[slot]).of(shown));
        }
    }
    let plot = Plot {
        header: legend(entries, inner.width),
        y_range: (low - span * 0.06 * runs.len() as f64, high),
        curves,
        y_quantity: "contact force".to_string(),
        y_unit: "N",
    };
    chart::draw(frame, inner, plot, app, theme);
}
