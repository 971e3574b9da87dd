//! View 2: the unsprung mass's displacement u and the beam's deflection w under it against x/L (the paper's Fig. 3):
//! where u rises above w the oscillator is in flight. On a track profile w is the running surface w + r under the
//! wheel, and the profile r(x) itself is drawn under the curves as a dotted trace, "track r(x)".

use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};

use ratatui::widgets::GraphType;

use beamsep_core::simulation::Run;

use super::super::app::App;
use super::chart::{self, Curve, Plot, against_xi, glyph, legend, shown_runs, y_extent};
use super::number::{percent, quantity};
use super::{Theme, panel};

/// The points over which the legend finds the profile's largest |r|.
const PEAK_POINTS: usize = 2001;

/// A profile whose largest |r| is below this share of the u, w curves' range is drawn magnified by a power of ten.
const SMALL_PROFILE: f64 = 0.05;

/// The track profile r(x) of `run` (m) at `points` even x/L over `x_range` within the beam, or None on a level
/// track.
pub fn track_points(run: &Run, x_range: [f64; 2], points: usize) -> Option<Vec<(f64, f64)>> {
    if run.track_is_level() {
        return None;
    }
    let length = run.modes.length();
    let (from, to) = (x_range[0].max(0.0), x_range[1].min(1.0));
    let count = points.max(2);
    Some(
        (0..count)
            .map(|i| {
                let xi = from + (to - from) * i as f64 / (count - 1) as f64;
                (xi, run.track_height(xi * length))
            })
            .collect(),
    )
}

/// The power of ten (1, 10, 100, …) that magnifies a profile of largest |r| `peak` to between a twentieth and a
/// half of `span`, the range of the curves drawn with it; 1 when it is not that small. A power of ten keeps the
/// trace's values readable off the axis (r is the tick value over the factor).
pub fn magnification(peak: f64, span: f64) -> f64 {
    if !(peak > 0.0 && span.is_finite()) || peak >= SMALL_PROFILE * span {
        return 1.0;
    }
    10f64.powf((span / (2.0 * peak)).log10().floor())
}

pub fn draw(frame: &mut Frame, area: Rect, app: &App, theme: &Theme) {
    let runs = shown_runs(app);
    let main_track = runs.first().and_then(|shown| {
        track_points(
            &shown.run,
            app.x_range,
            (usize::from(area.width) * 2).clamp(16, 400),
        )
    });
    let title = if main_track.is_some() {
        " 2 Unsprung mass u and running surface w + r "
    } else {
        " 2 Unsprung mass u and beam w under it "
    };
    let inner = panel(frame, area, Line::from(title), theme);
    if runs.is_empty() {
        return chart::placeholder(frame, inner, app, theme);
    }
    let surface = if main_track.is_some() { "w + r" } else { "w" };
    // The profile's peak on a grid of its own, fine enough for a bump's crest whatever the chart's width.
    let peak = track_points(&runs[0].run, app.x_range, PEAK_POINTS).map_or(0.0, |fine| {
        fine.iter().fold(0.0, |m: f64, p| m.max(p.1.abs()))
    });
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
            Span::raw(format!(" {surface}  {}", shown.label())),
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
    if let Some(track) = main_track {
        let slot = curves.len();
        let (low, high) = y_extent(&curves).unwrap_or((0.0, 0.0));

        let factor = magnification(peak, high - low);
        let scaled = if factor > 1.0 {
            format!(" ×{factor}")
        } else {
            String::new()
        };
        let dot = if marker.is_ascii() { '.' } else { '·' };
        entries.push((
            vec![
                Span::styled(dot.to_string(), theme.curve(slot)),
                Span::raw(format!(" track r(x){scaled}")),
            ],
            format!("max |r| {}", quantity(peak, "m")),
        ));
        let points = track.into_iter().map(|(xi, r)| (xi, factor * r)).collect();
        curves.insert(0, Curve::marked(points, slot, GraphType::Line, dot));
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_small_profile_is_magnified_by_a_power_of_ten_into_view() {
        // Comparable to the curves: as it is.
        assert_eq!(magnification(5e-3, 6e-3), 1.0);
        assert_eq!(magnification(0.05, 1.0), 1.0);
        // 0.3 mm against 25 mm: ×10 brings it to 3 mm, between a twentieth and a half of the range.
        assert_eq!(magnification(0.3e-3, 25e-3), 10.0);
        for (peak, span) in [(0.3e-3, 25e-3), (1e-6, 1e-3), (0.049, 1.0), (2e-9, 1.0)] {
            let scaled = magnification(peak, span) * peak;
            assert!(
                (SMALL_PROFILE * span..=0.5 * span).contains(&scaled),
                "{peak} in {span}: {scaled}"
            );
        }
        assert_eq!(magnification(0.0, 1.0), 1.0);
        assert_eq!(magnification(1e-3, f64::NAN), 1.0);
    }
}
