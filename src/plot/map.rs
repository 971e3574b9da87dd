//! The separation-region map of a sweep (the paper's Figs. 8–11): x/L of the oscillator across, the swept value up,
//! each run's flight intervals as bars in its row, one colour per layer. Two layers share a panel, side by side
//! within a row so that where both fly each still shows; more are drawn as small multiples, a panel per layer (as
//! the paper draws Fig. 10's four mass ratios), since four interleaved in a row cannot be read.

use beamsep_core::present::labels::{axis_title, unit_of};
use beamsep_core::sweep::SweepLayer;

use beamsep_core::present::axis::is_log_spaced;

use super::axis::{band_of, band_part, bands, extent, scaled_unit};
use super::panel::{Bar, Bars, Key, LegendEntry, PALETTE, Panel, YAxis};

/// A finished sweep: its key, its values, its layers and what to call them.
pub struct SweepData {
    pub param: String,
    pub values: Vec<f64>,
    pub layers: Vec<SweepLayer>,
    pub labels: Vec<String>,
}

/// The most layers one panel shows; a sweep of more gets a panel per layer.
pub const LAYERS_PER_PANEL: usize = 2;

/// The panels of the map: one titled `title` for up to [`LAYERS_PER_PANEL`] layers, else one per layer, titled with
/// its layer's label alone (the figure's title and the axes say the rest, and a half-width panel has no room for it).
pub fn maps(sweep: &SweepData, title: String) -> Vec<Panel> {
    let layers = sweep.layers.len();
    if layers <= LAYERS_PER_PANEL {
        return vec![map(sweep, &(0..layers).collect::<Vec<_>>(), title)];
    }
    (0..layers)
        .map(|l| {
            let label = sweep.labels.get(l).cloned().unwrap_or_default();
            map(sweep, &[l], label)
        })
        .collect()
}

/// The map of the layers `shown` (indices into the sweep's), each in its own colour.
fn map(sweep: &SweepData, shown: &[usize], title: String) -> Panel {
    let largest = sweep.values.iter().fold(0.0, |m: f64, v| m.max(v.abs()));
    let (unit, scale) = scaled_unit(unit_of(&sweep.param), largest);
    let log = is_log_spaced(&sweep.values);
    let scaled: Vec<f64> = sweep.values.iter().map(|v| v * scale).collect();
    let rows = bands(&scaled, log);
    let layer_count = shown.len().max(1);
    let mut bars = Vec::new();
    let mut legend = Vec::new();
    let mut failed = 0;
    for (part, &l) in shown.iter().enumerate() {
        let layer = &sweep.layers[l];
        let color = PALETTE[l % PALETTE.len()];
        let name = sweep
            .labels
            .get(l)
            .cloned()
            .unwrap_or_else(|| format!("layer {}", l + 1));
        let mut layer_bars = Vec::new();
        for run in &layer.runs {
            failed += usize::from(run.error.is_some());
            let Some(row) = band_of(&sweep.values, &rows, run.value) else {
                continue;
            };
            let y = band_part(row, part, layer_count, log);
            layer_bars.extend(run.separations.iter().map(|s| Bar {
                x: (s.xi_start, s.xi_end),
                y,
            }));
        }
        legend.push(LegendEntry {
            key: Key::Swatch(color, 0.85),
            label: name.clone(),
        });
        bars.push(Bars {
            name,
            color,
            bars: layer_bars,
        });
    }
    if failed > 0 {
        legend.push(LegendEntry {
            key: Key::Swatch("#ffffff", 1.0),
            label: format!("{failed} run(s) failed: their rows are empty"),
        });
    }
    let (lo, hi) = extent(&rows);
    Panel {
        title,
        x_title: "position of the oscillator x/L".to_string(),
        y_title: axis_title(&sweep.param, &unit),
        x_range: (0.0, 1.0),
        x_log: false,
        y_axis: if log {
            YAxis::Log(lo, hi)
        } else {
            YAxis::Exact(lo, hi)
        },
        shaded: Vec::new(),
        bars,
        curves: Vec::new(),
        dots: Vec::new(),
        marks: Vec::new(),
        legend,
    }
}
