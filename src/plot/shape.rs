//! The beam's deflection along its length at a few instants of the traverse, each with the oscillator's unsprung
//! mass marked where it is; the comparison run's shapes at the same instants dashed.

use beamsep_core::simulation::Run;

use super::Runs;
use super::panel::{Curve, DASH, Dot, Key, LegendEntry, PALETTE, Panel, YAxis};
use super::svg::Stroke;

/// The oscillator's positions (x/L) at which the shape is drawn.
pub const INSTANTS: [f64; 4] = [0.2, 0.4, 0.6, 0.8];
/// Points along the beam per shape.
const POINTS: usize = 201;

/// The sample at which the oscillator is nearest to `xi`.
fn sample_at(run: &Run, xi: f64) -> Option<usize> {
    let xs = &run.series.xi;
    if xs.is_empty() {
        return None;
    }
    let after = xs.partition_point(|&x| x < xi).min(xs.len() - 1);
    let before = after.saturating_sub(1);
    Some(if (xs[before] - xi).abs() <= (xs[after] - xi).abs() {
        before
    } else {
        after
    })
}

pub fn shape(runs: &Runs, title: String) -> Panel {
    let mut curves = Vec::new();
    let mut dots = Vec::new();
    let mut legend = Vec::new();
    let mut on_top = Vec::new();
    for (i, &xi) in INSTANTS.iter().enumerate() {
        let color = PALETTE[i];
        let shown = std::iter::once((&runs.main, false))
            .chain(runs.compare.as_ref().map(|(_, run)| (run, true)));
        for (run, comparison) in shown {
            let Some(k) = sample_at(run, xi) else {
                continue;
            };
            let series = &run.series;
            let stroke = Stroke {
                color,
                width: if comparison { 1.3 } else { 1.6 },
                dash: comparison.then_some(DASH),
            };
            let state = if series.in_contact[k] {
                "in contact"
            } else {
                "in flight"
            };
            let name = format!(
                "t = {:.1} ms, oscillator at x/L {:.2}, {state}",
                series.t[k] * 1e3,
                series.xi[k]
            );
            let points = run
                .beam_shape(series.t[k], POINTS)
                .into_iter()
                .map(|(x, w)| (x, w * 1e3))
                .collect();
            let curve = Curve {
                name: if comparison {
                    format!("{name} (comparison)")
                } else {
                    name.clone()
                },
                points,
                stroke,
            };
            if comparison {
                curves.push(curve);
            } else {
                on_top.push(curve);
                dots.push(Dot {
                    at: (series.xi[k], series.u[k] * 1e3),
                    color,
                });
                legend.push(LegendEntry {
                    key: Key::Line(stroke),
                    label: name,
                });
            }
        }
    }
    curves.extend(on_top);
    legend.push(LegendEntry {
        key: Key::Dot("#ffffff"),
        label: "unsprung mass u".to_string(),
    });
    if let Some((law, _)) = &runs.compare {
        legend.push(LegendEntry {
            key: Key::Line(Stroke {
                color: "#000000",
                width: 1.3,
                dash: Some(DASH),
            }),
            label: format!("{law} (comparison); solid: {}", runs.main_law.name()),
        });
    }
    Panel {
        title,
        x_title: "position along the beam x/L".to_string(),
        y_title: "deflection w (mm)".to_string(),
        x_range: (0.0, 1.0),
        x_log: false,
        y_axis: YAxis::Covering(None),
        shaded: Vec::new(),
        bars: Vec::new(),
        curves,
        dots,
        marks: Vec::new(),
        legend,
    }
}
