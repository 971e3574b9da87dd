//! View 5: the beam's shape along its length at one instant, with the oscillator drawn on it, played back over the
//! traverse (space plays and pauses, `,` `.` step, `<` `>` scrub). On a track profile the running surface w + r(x),
//! which the wheel rides on, is drawn dotted over the beam.

use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::GraphType;

use beamsep_core::simulation::Series;

use super::super::app::App;
use super::chart::{self, Curve, Plot, law_label, legend, shown_runs};
use super::number::{position, quantity};
use super::trajectory::track_points;
use super::{Theme, panel};

/// The sample of a uniform series nearest to time `t` (s).
pub fn nearest_sample(series: &Series, t: f64) -> usize {
    let after = series.t.partition_point(|&ts| ts < t);
    let before = after.saturating_sub(1);
    let closer = match series.t.get(after) {
        Some(&ts) if ts - t < t - series.t[before] => after,
        _ => before,
    };
    closer.min(series.len().saturating_sub(1))
}

pub fn draw(frame: &mut Frame, area: Rect, app: &App, theme: &Theme) {
    let inner = panel(
        frame,
        area,
        Line::from(" 5 Beam shape at one instant "),
        theme,
    );
    let runs = shown_runs(app);
    let Some(main) = runs.first().filter(|m| !m.run.series.is_empty()) else {
        return chart::placeholder(frame, inner, app, theme);
    };
    let marker = app.marker();
    let time = app.view.playback_time;
    let sample = nearest_sample(&main.run.series, time);
    let xi = main.run.series.xi[sample];
    let playing = match (app.playing, marker.is_ascii()) {
        (true, false) => "▶ playing",
        (true, true) => "> playing",
        (false, _) => "|| paused",
    };
    let mut header = vec![Line::from(format!(
        "t = {} of {}, x/L = {}  {playing}",
        quantity(main.run.series.t[sample], "s"),
        quantity(main.run.t_end, "s"),
        position(xi, 3)
    ))];

    // One y range for the whole traverse, so that the playback does not rescale: the extremes under the load, of
    // the unsprung mass and at midspan (m), with a margin for the shape elsewhere.
    let (mut low, mut high) = (0.0f64, 0.0f64);
    for shown in &runs {
        let series = &shown.run.series;
        for &w in series
            .w_load
            .iter()
            .chain(&series.u)
            .chain(&series.w_midspan)
        {
            low = low.min(w);
            high = high.max(w);
        }
    }
    let points = (usize::from(inner.width) * 2).clamp(16, 400);
    // The main run's track profile r at the beam's points (the shape's x/L), and room for the surface w + r.
    let track = track_points(&main.run, [0.0, 1.0], points);
    if let Some(track) = &track {
        let (r_low, r_high) = track
            .iter()
            .fold((0.0f64, 0.0f64), |(lo, hi), p| (lo.min(p.1), hi.max(p.1)));
        low += r_low;
        high += r_high;
    }
    let margin = 0.1 * (high - low).max(1e-9);
    let (low, high) = (low - margin, high + margin);
    let span = high - low;

    let mass = if marker.is_ascii() { 'o' } else { '●' };
    let dot = if marker.is_ascii() { '.' } else { '·' };
    let mut entries = Vec::new();
    // Curves are drawn in order, the last on top: the comparison run's first, the run's beam and mass last.
    let mut curves = Vec::new();
    let mut on_top = Vec::new();
    for (slot, shown) in runs.iter().enumerate() {
        let series = &shown.run.series;
        let k = nearest_sample(series, time);
        let beam = shown.run.beam_shape(series.t[k], points);
        let (u, w) = (series.u[k], series.w_load[k]);
        // The running surface w + r of the main run, over the beam (the points share the beam's x/L).
        let surface = track.as_ref().filter(|_| slot == 0).map(|track| {
            let points = beam
                .iter()
                .zip(track)
                .map(|(b, r)| (b.0, b.1 + r.1))
                .collect();
            Curve::marked(points, runs.len(), GraphType::Line, dot)
        });
        let group = [
            Curve::line(beam, slot).of(shown),
            Curve::marked(vec![(series.xi[k], u)], slot, GraphType::Scatter, mass).of(shown),
        ];
        if slot == 0 {
            on_top.extend(surface);
            on_top.extend(group);
        } else {
            curves.extend(group);
        }
        let contact = if series.in_contact[k] {
            "in contact"
        } else {
            "in flight"
        };
        entries.push((
            law_label(marker, slot, shown.label(), theme),
            format!(
                "{} {}, u {}, {contact}",
                if track.is_some() { "w + r" } else { "w" },
                quantity(w, "m"),
                quantity(u, "m")
            ),
        ));
    }
    if track.is_some() {
        entries.push((
            vec![
                Span::styled(dot.to_string(), theme.curve(runs.len())),
                Span::raw(" running surface w + r(x)"),
            ],
            String::new(),
        ));
    }
    header.extend(legend(entries, inner.width));

    // The oscillator above its unsprung mass: the suspension as a strut, the sprung mass as a box (not to scale).
    let u = main.run.series.u[sample];
    let (box_low, box_high, half_width) = (high + 0.25 * span, high + 0.45 * span, 0.03);
    curves.push(Curve::line(vec![(xi, u), (xi, box_low)], 0));
    curves.push(Curve::line(
        vec![
            (xi - half_width, box_low),
            (xi + half_width, box_low),
            (xi + half_width, box_high),
            (xi - half_width, box_high),
            (xi - half_width, box_low),
        ],
        0,
    ));
    curves.extend(on_top);
    let plot = Plot {
        header,
        curves,
        y_quantity: "w".to_string(),
        y_unit: "m",
        y_range: (low, high + 0.45 * span),
    };
    chart::draw(frame, inner, plot, app, theme);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_nearest_sample_is_found() {
        let series = Series {
            t: vec![0.0, 0.1, 0.2, 0.3],
            ..Series::default()
        };
        assert_eq!(nearest_sample(&series, 0.0), 0);
        assert_eq!(nearest_sample(&series, 0.14), 1);
        assert_eq!(nearest_sample(&series, 0.16), 2);
        assert_eq!(nearest_sample(&series, 9.0), 3);
        assert_eq!(nearest_sample(&series, -1.0), 0);
    }
}
