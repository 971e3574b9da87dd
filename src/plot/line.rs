//! The line charts against x/L of the oscillator: deflection under it, its unsprung mass with the beam under it,
//! and the contact force. The main run is drawn solid over its flights (shaded), the comparison run dashed.

use beamsep_core::simulation::Run;

use super::Runs;
use super::axis::scaled_unit;
use super::panel::{Curve, DASH, Key, LegendEntry, PALETTE, Panel, YAxis, flight_key};
use super::svg::Stroke;

/// One quantity a chart draws: its name and how to read it off a run (SI units).
struct Quantity {
    name: &'static str,
    values: fn(&Run) -> &[f64],
}

const X_TITLE: &str = "position of the oscillator x/L";

/// A chart of some quantities of the main run and the comparison run, scaled by `scale` (to mm, kN).
fn chart(
    runs: &Runs,
    title: String,
    y_title: String,
    quantities: &[Quantity],
    scale: f64,
    y_axis: YAxis,
) -> Panel {
    let mut curves = Vec::new();
    let mut legend = Vec::new();
    let shown = std::iter::once((&runs.main, runs.main_law.name(), false)).chain(
        runs.compare
            .as_ref()
            .map(|(law, run)| (run, law.name(), true)),
    );
    for (r, (run, law, comparison)) in shown.enumerate() {
        for (q, quantity) in quantities.iter().enumerate() {
            // One colour per quantity, the runs told apart by the dash; a single quantity takes a colour per run.
            let color = if quantities.len() == 1 {
                PALETTE[r]
            } else {
                PALETTE[q]
            };
            let stroke = Stroke {
                color,
                width: if comparison { 1.4 } else { 1.6 },
                dash: comparison.then_some(DASH),
            };
            let label = if comparison {
                format!("{}, {law} (comparison)", quantity.name)
            } else {
                format!("{}, {law}", quantity.name)
            };
            let points = run
                .series
                .xi
                .iter()
                .zip((quantity.values)(run))
                .map(|(&x, &v)| (x, v * scale))
                .collect();
            legend.push(LegendEntry {
                key: Key::Line(stroke),
                label: label.clone(),
            });
            curves.push(Curve {
                name: label,
                points,
                stroke,
            });
        }
    }
    // The comparison under the main run: the main run's curves are drawn last.
    let main_count = quantities.len();
    curves.rotate_left(main_count);
    let shaded: Vec<(f64, f64)> = runs
        .main
        .separations
        .iter()
        .map(|s| (s.xi_start, s.xi_end))
        .collect();
    if !shaded.is_empty() {
        legend.push(flight_key(format!(
            "in flight, {} ({} interval{})",
            runs.main_law.name(),
            shaded.len(),
            if shaded.len() == 1 { "" } else { "s" }
        )));
    }
    Panel {
        title,
        x_title: X_TITLE.to_string(),
        y_title,
        x_range: (0.0, 1.0),
        y_axis,
        shaded,
        bars: Vec::new(),
        curves,
        dots: Vec::new(),
        legend,
    }
}

/// The beam's deflection under the oscillator (mm).
pub fn deflection(runs: &Runs, title: String) -> Panel {
    let w = Quantity {
        name: "w under the oscillator",
        values: |run| &run.series.w_load,
    };
    chart(
        runs,
        title,
        "deflection w (mm)".to_string(),
        &[w],
        1e3,
        YAxis::Covering(None),
    )
}

/// The unsprung mass's displacement u and the beam's deflection w under it (mm): u above w is a flight.
pub fn trajectory(runs: &Runs, title: String) -> Panel {
    let quantities = [
        Quantity {
            name: "u unsprung mass",
            values: |run| &run.series.u,
        },
        Quantity {
            name: "w beam under it",
            values: |run| &run.series.w_load,
        },
    ];
    chart(
        runs,
        title,
        "displacement u, w (mm)".to_string(),
        &quantities,
        1e3,
        YAxis::Covering(None),
    )
}

/// The contact force (N or kN), zero in flight; the axis includes zero.
pub fn contact(runs: &Runs, title: String) -> Panel {
    let largest = std::iter::once(&runs.main)
        .chain(runs.compare.as_ref().map(|(_, run)| run))
        .flat_map(|run| run.series.contact_force.iter())
        .fold(0.0, |m: f64, f| m.max(f.abs()));
    let (unit, scale) = scaled_unit("N", largest);
    let force = Quantity {
        name: "contact force",
        values: |run| &run.series.contact_force,
    };
    chart(
        runs,
        title,
        format!("contact force ({unit})"),
        &[force],
        scale,
        YAxis::Covering(Some((0.0, 0.0))),
    )
}
