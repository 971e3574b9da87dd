//! View 2: the unsprung mass's displacement u and the beam's deflection w under it against x/L (the paper's Fig. 3):
//! where u rises above w the oscillator is in flight. For a train, one wheel (against its own x/L) or all of them,
//! each marked with its number (`W` cycles).

use ratatui::Frame;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};

use super::super::app::{App, ShownRun, WheelChoice};
use super::chart::{self, Curve, Plot, against_xi, glyph, legend, shown_runs, y_extent};
use super::number::{percent, quantity};
use super::wheels::{self, Trace};
use super::{Theme, panel, truncate};

pub fn draw(frame: &mut Frame, area: Rect, app: &App, theme: &Theme) {
    let train = app.wheel_count();
    let choice = app.wheel.describe(train);
    let title = if choice.is_empty() {
        " 2 Unsprung mass u and beam w under it ".to_string()
    } else {
        format!(" 2 Unsprung mass u and beam w under it: {choice} (W) ")
    };
    let inner = panel(frame, area, Line::from(title), theme);
    let runs = shown_runs(app);
    if runs.is_empty() {
        return chart::placeholder(frame, inner, app, theme);
    }
    let plot = match app.wheel {
        WheelChoice::All if train > 1 => all_wheels(&runs, inner.width, app, theme),
        WheelChoice::All => one_wheel(&runs, 0, inner.width, app, theme),
        WheelChoice::One(k) => one_wheel(&runs, k, inner.width, app, theme),
    };
    chart::draw(frame, inner, plot, app, theme);
}

/// The largest gap u − w under a wheel (m), positive in flight.
fn max_gap(trace: &Trace) -> f64 {
    trace
        .u
        .iter()
        .zip(trace.w_load)
        .map(|(u, w)| u - w)
        .fold(0.0, f64::max)
}

/// Wheel `k` of every run drawn: its u and the w under it, a glyph each.
fn one_wheel(runs: &[&ShownRun], k: usize, width: u16, app: &App, theme: &Theme) -> Plot {
    let marker = app.marker();
    let mut entries = Vec::new();
    let mut curves = Vec::new();
    for (i, shown) in runs.iter().enumerate() {
        let (u_slot, w_slot) = (2 * i, 2 * i + 1);
        let run = &shown.run;
        let label = vec![
            glyph(marker, u_slot, theme),
            Span::raw(" u  "),
            glyph(marker, w_slot, theme),
            Span::raw(format!(" w  {}", shown.label())),
        ];
        let Some(trace) = wheels::trace(run, k) else {
            entries.push((label, format!("has no wheel {}", k + 1)));
            continue;
        };
        let mut readout = format!(
            "max gap {}, in flight over {} of x/L",
            quantity(max_gap(&trace), "m"),
            percent(wheels::flight_share(run, k))
        );
        if wheels::count(run) > 1 {
            let flights = wheels::flights(run, k).count();
            readout.push_str(&format!(", {flights} flight{}", plural(flights)));
        }
        entries.push((label, readout));
        // The comparison run under the run: each run's curves go in front of those pushed before.
        curves.splice(
            0..0,
            [
                Curve::line(against_xi(trace.xi, trace.w_load), w_slot).of(shown),
                Curve::line(against_xi(trace.xi, trace.u), u_slot).of(shown),
            ],
        );
    }
    Plot {
        header: legend(entries, width),
        y_range: y_extent(&curves).unwrap_or((-1.0, 1.0)),
        curves,
        y_quantity: "u, w".to_string(),
        y_unit: "m",
    }
}

/// Every wheel of the main run, each against its own x/L: w under it in the fine glyph, u in its number, both in the
/// wheel's colour.
fn all_wheels(runs: &[&ShownRun], width: u16, app: &App, theme: &Theme) -> Plot {
    let main = runs[0];
    let run = &main.run;
    let train = wheels::count(run);
    let fine = app.marker().curve(0);
    let mut w_curves = Vec::new();
    let mut u_curves = Vec::new();
    let mut label = vec![Span::raw("wheels")];
    let mut flights = Vec::new();
    for k in 0..train {
        let Some(trace) = wheels::trace(run, k) else {
            continue;
        };
        w_curves.push(
            Curve {
                marker: Some(fine.marker),
                ..Curve::line(against_xi(trace.xi, trace.w_load), k)
            }
            .of(main),
        );
        u_curves.push(
            Curve {
                marker: Some(ratatui::symbols::Marker::Custom(wheels::mark(k))),
                ..Curve::line(against_xi(trace.xi, trace.u), k)
            }
            .of(main),
        );
        label.push(Span::raw(" "));
        label.push(Span::styled(wheels::mark(k).to_string(), theme.curve(k)));
        let count = wheels::flights(run, k).count();
        flights.push(format!(
            "{} {count} ({})",
            wheels::mark(k),
            percent(wheels::flight_share(run, k))
        ));
    }
    let repeat = if wheels::marks_repeat(train) {
        ", marks repeat from wheel 36"
    } else {
        ""
    };
    let mut header = vec![
        Line::from(label),
        Line::from(truncate(
            &format!(
                "u drawn with the wheel's number{repeat}, {} w under it  {}",
                fine.sample,
                main.label()
            ),
            usize::from(width),
        )),
        Line::from(truncate(
            &format!("flights (share of x/L) per wheel: {}", flights.join("  ")),
            usize::from(width),
        )),
    ];
    if runs.len() > 1 {
        header.push(Line::styled(
            "the comparison and pinned runs are drawn for one wheel (W)",
            theme.dim(),
        ));
    }
    let mut curves = w_curves;
    curves.extend(u_curves);
    Plot {
        header,
        y_range: y_extent(&curves).unwrap_or((-1.0, 1.0)),
        curves,
        y_quantity: "u, w".to_string(),
        y_unit: "m",
    }
}

fn plural(n: usize) -> &'static str {
    if n == 1 { "" } else { "s" }
}
