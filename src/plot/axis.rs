//! A figure's axes: ticks at round values from the one ticker ([`beamsep_core::present::axis`]), each label the value
//! it stands at with a true minus sign, and a linear or logarithmic map from values to pixels.

use beamsep_core::present::axis::{
    covering_step, decimals, inside, log_ticks, outside, steps, widened,
};
use beamsep_core::present::number::{Scale, plain, write};

/// A tick: its value and its label.
#[derive(Clone, Debug, PartialEq)]
pub struct Tick {
    pub value: f64,
    pub label: String,
}

/// An axis: the values at its two ends and its ticks, linear or logarithmic.
#[derive(Clone, Debug, PartialEq)]
pub struct Axis {
    pub lo: f64,
    pub hi: f64,
    pub step: f64,
    pub ticks: Vec<Tick>,
    pub log: bool,
}

impl Axis {
    /// An axis whose ends are the round ticks just outside `lo..hi`, with at most `max_ticks` ticks (at least 3).
    pub fn covering(lo: f64, hi: f64, max_ticks: usize) -> Axis {
        let (lo, hi) = widened(lo, hi);
        let step = covering_step(lo, hi, (max_ticks.max(3) - 1) as f64);
        let (first, last) = outside(lo, hi, step);
        Axis::with_ticks(first * step, last * step, step, first as i64..=last as i64)
    }

    /// An axis from `lo` to `hi` exactly, with round ticks inside it: at most `max_ticks` as a rule, but at least
    /// two (a range that 1–2–5 steps cannot split into two to `max_ticks` ticks takes the fewest above).
    pub fn within(lo: f64, hi: f64, max_ticks: usize) -> Axis {
        let (lo, hi) = widened(lo, hi);
        let max_ticks = max_ticks.max(2);
        let count = |step: f64| {
            let (first, last) = inside(lo, hi, step);
            (last - first + 1).max(0) as usize
        };
        let steps: Vec<f64> = steps(hi - lo).collect();
        let fits = steps
            .iter()
            .position(|&step| count(step) <= max_ticks)
            .unwrap_or(steps.len() - 1);
        let step = if count(steps[fits]) >= 2 || fits == 0 {
            steps[fits]
        } else {
            steps[fits - 1]
        };
        let (first, last) = inside(lo, hi, step);
        Axis::with_ticks(lo, hi, step, first..=last)
    }

    fn with_ticks(lo: f64, hi: f64, step: f64, multiples: std::ops::RangeInclusive<i64>) -> Axis {
        let ticks = multiples
            .map(|k| {
                let value = k as f64 * step;
                Tick {
                    value,
                    label: tick_label(value, step),
                }
            })
            .collect();
        Axis {
            lo,
            hi,
            step,
            ticks,
            log: false,
        }
    }

    /// A logarithmic axis from `lo` to `hi` (both > 0) exactly, with ticks at decades, or at 1, 2 and 5 times them
    /// ([`log_ticks`]); a range that is not positive gets a linear axis.
    pub fn log_within(lo: f64, hi: f64, max_ticks: usize) -> Axis {
        let ticks = log_ticks(lo, hi, max_ticks);
        if ticks.is_empty() {
            return Axis::within(lo, hi, max_ticks);
        }
        Axis {
            lo: lo.min(hi),
            hi: lo.max(hi),
            step: f64::NAN,
            ticks: ticks
                .into_iter()
                .map(|value| Tick {
                    value,
                    label: plain(value),
                })
                .collect(),
            log: true,
        }
    }

    /// The pixel of `value` on an axis drawn from `px_lo` (at `lo`) to `px_hi` (at `hi`).
    pub fn to_px(&self, value: f64, px_lo: f64, px_hi: f64) -> f64 {
        let share = if self.log {
            (value / self.lo).ln() / (self.hi / self.lo).ln()
        } else {
            (value - self.lo) / (self.hi - self.lo)
        };
        px_lo + share * (px_hi - px_lo)
    }
}

/// The band each of a sweep's evenly spaced values fills along its axis: from halfway to the value before to
/// halfway to the one after (halfway in the logarithm on a logarithmic axis), the ends as far out as the neighbouring
/// half-step, so that the cells of a map meet on either spacing; a lone value is given ± 5 % of it (± 0.5 around 0).
pub fn bands(values: &[f64], log: bool) -> Vec<(f64, f64)> {
    let to = |v: f64| if log { v.ln() } else { v };
    let from = |t: f64| if log { t.exp() } else { t };
    let t: Vec<f64> = values.iter().map(|&v| to(v)).collect();
    let n = t.len();
    match n {
        0 => Vec::new(),
        1 => {
            let pad = if values[0] == 0.0 {
                0.5
            } else {
                values[0].abs() * 0.05
            };
            vec![(values[0] - pad, values[0] + pad)]
        }
        _ => (0..n)
            .map(|i| {
                let before = match i {
                    0 => t[0] - (t[1] - t[0]) / 2.0,
                    _ => (t[i - 1] + t[i]) / 2.0,
                };
                let after = match i {
                    _ if i == n - 1 => t[i] + (t[i] - t[i - 1]) / 2.0,
                    _ => (t[i] + t[i + 1]) / 2.0,
                };
                (from(before), from(after))
            })
            .collect(),
    }
}

/// The band of `value`, one of `values` whose bands are `bands`.
pub fn band_of(values: &[f64], bands: &[(f64, f64)], value: f64) -> Option<(f64, f64)> {
    values
        .iter()
        .position(|&v| v == value)
        .and_then(|i| bands.get(i).copied())
}

/// Part `part` of `count` equal parts of a band, equal as drawn (in the logarithm on a logarithmic axis).
pub fn band_part(band: (f64, f64), part: usize, count: usize, log: bool) -> (f64, f64) {
    let at = |share: f64| {
        if log {
            band.0 * (band.1 / band.0).powf(share)
        } else {
            band.0 + (band.1 - band.0) * share
        }
    };
    let count = count.max(1) as f64;
    (at(part as f64 / count), at((part + 1) as f64 / count))
}

/// The least and greatest of some bands' ends ((0, 1) for none).
pub fn extent(bands: &[(f64, f64)]) -> (f64, f64) {
    let (lo, hi) = bands
        .iter()
        .flat_map(|&(a, b)| [a, b])
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if lo <= hi { (lo, hi) } else { (0.0, 1.0) }
}

/// A tick value with as many decimals as its step needs, a true minus sign, never "−0".
pub fn tick_label(value: f64, step: f64) -> String {
    let text = write(value, decimals(step), Scale::ONE, "");
    match text.strip_prefix('-') {
        Some(digits) => format!("\u{2212}{digits}"),
        None => text,
    }
}

/// A unit in newtons scaled to be read easily: (unit, factor from the SI value), kN from 10⁴ and MN from 10⁷ of the
/// largest magnitude shown. Other units are kept.
pub fn scaled_unit(unit: &str, largest: f64) -> (String, f64) {
    if !unit.starts_with('N') {
        return (unit.to_string(), 1.0);
    }
    if largest >= 1e7 {
        (format!("M{unit}"), 1e-6)
    } else if largest >= 1e4 {
        (format!("k{unit}"), 1e-3)
    } else {
        (unit.to_string(), 1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn labels(axis: &Axis) -> Vec<&str> {
        axis.ticks.iter().map(|t| t.label.as_str()).collect()
    }

    #[test]
    fn covering_axes_end_at_round_ticks() {
        let axis = Axis::covering(-3.94, 0.12, 6);
        assert_eq!((axis.lo, axis.hi), (-4.0, 1.0));
        assert_eq!(labels(&axis), ["−4", "−3", "−2", "−1", "0", "1"]);
        let axis = Axis::covering(0.0, 19.5, 6);
        assert_eq!((axis.lo, axis.hi), (0.0, 20.0));
        assert_eq!(labels(&axis), ["0", "5", "10", "15", "20"]);
        let axis = Axis::covering(0.0, 1.0, 6);
        assert_eq!(labels(&axis), ["0.0", "0.2", "0.4", "0.6", "0.8", "1.0"]);
    }

    #[test]
    fn inner_ticks_keep_the_ends() {
        let axis = Axis::within(37.5, 402.5, 8);
        assert_eq!((axis.lo, axis.hi), (37.5, 402.5));
        assert_eq!(
            labels(&axis),
            ["50", "100", "150", "200", "250", "300", "350", "400"]
        );
        let axis = Axis::within(0.0, 1.0, 3);
        assert_eq!(labels(&axis), ["0.0", "0.5", "1.0"]);
    }

    #[test]
    fn every_step_is_one_two_or_five_times_a_power_of_ten() {
        for (lo, hi) in [(0.0, 7.3), (-0.0123, 0.0456), (1e4, 9.9e5), (-250.0, 17.0)] {
            for max in 3..10 {
                for axis in [Axis::covering(lo, hi, max), Axis::within(lo, hi, max)] {
                    let mantissa = axis.step / 10f64.powf(axis.step.log10().floor());
                    assert!(
                        [1.0, 2.0, 5.0].iter().any(|m| (mantissa - m).abs() < 1e-9),
                        "{lo}..{hi}: step {}",
                        axis.step
                    );
                    // Successive steps differ by at most 2.5 times: the fallback above `max` has at most 6 ticks.
                    assert!(
                        axis.ticks.len() <= max.max(6),
                        "{lo}..{hi}: {:?}",
                        axis.ticks
                    );
                    assert!(axis.ticks.len() >= 2, "{lo}..{hi}: {:?}", axis.ticks);
                }
            }
        }
    }

    #[test]
    fn degenerate_ranges_still_give_an_axis() {
        let axis = Axis::covering(0.0, 0.0, 5);
        assert!(axis.lo < 0.0 && axis.hi > 0.0);
        let axis = Axis::covering(f64::NAN, 1.0, 5);
        assert_eq!((axis.lo, axis.hi), (0.0, 1.0));
    }

    #[test]
    fn log_axes_place_decades_evenly_and_bands_meet() {
        let axis = Axis::log_within(1e4, 1e6, 6);
        assert_eq!(labels(&axis), ["10000", "100000", "1e6"]);
        assert!((axis.to_px(1e5, 0.0, 100.0) - 50.0).abs() < 1e-9);
        let values: Vec<f64> = (0..5).map(|i| 10f64.powi(i)).collect();
        let bands = bands(&values, true);
        for pair in bands.windows(2) {
            assert!((pair[0].1 - pair[1].0).abs() < 1e-9 * pair[1].0);
        }
        assert!((bands[0].0 - 10f64.powf(-0.5)).abs() < 1e-12);
        assert!((bands[1].0 * bands[1].1 - 100.0).abs() < 1e-9);
        let linear = super::bands(&[10.0, 20.0, 30.0], false);
        assert_eq!(linear, [(5.0, 15.0), (15.0, 25.0), (25.0, 35.0)]);
    }

    #[test]
    fn forces_are_shown_in_kilonewtons_when_large() {
        assert_eq!(scaled_unit("N", 25_000.0), ("kN".to_string(), 1e-3));
        assert_eq!(scaled_unit("N", 700.0), ("N".to_string(), 1.0));
        assert_eq!(scaled_unit("N/m", 1e6), ("kN/m".to_string(), 1e-3));
        assert_eq!(scaled_unit("km/h", 1e6), ("km/h".to_string(), 1.0));
    }
}
