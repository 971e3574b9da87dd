//! The one axis ticker: ticks 1, 2 or 5 times a power of ten apart, either over round ends covering a range or inside
//! a range kept as it is; and, for values that span decades evenly in their logarithm (a log-spaced sweep of a
//! stiffness), ticks at 1, 2 and 5 times powers of ten on a logarithmic axis. The explorer's charts and map and the
//! figures of `beamsep plot` all take their steps here; each draws and labels them in its own medium.

/// The 1–2–5 steps from fine to coarse for an axis spanning `span`: from a thousandth of it to ten times it.
pub fn steps(span: f64) -> impl Iterator<Item = f64> {
    let span = if span.is_finite() && span > 0.0 {
        span
    } else {
        1.0
    };
    let first = (span / 1000.0).log10().floor() as i32;
    (first..first + 5).flat_map(|decade| [1.0, 2.0, 5.0].map(|m| m * 10f64.powi(decade)))
}

/// The decimals a tick label needs for ticks `step` apart (in the label's scale).
pub fn decimals(step: f64) -> usize {
    (0..10)
        .find(|&d| {
            let scaled = step * 10f64.powi(d as i32);
            (scaled - scaled.round()).abs() < 1e-6 * scaled.max(1.0)
        })
        .unwrap_or(10)
}

/// A finite range of positive width to put ticks on: ends in either order, a point widened by a tenth of its value
/// (by 1 around 0), and a range with an end that is not finite replaced by 0 to 1.
pub fn widened(lo: f64, hi: f64) -> (f64, f64) {
    if !lo.is_finite() || !hi.is_finite() {
        return (0.0, 1.0);
    }
    let (lo, hi) = (lo.min(hi), lo.max(hi));
    if hi - lo <= 1e-12 * hi.abs().max(lo.abs()).max(1e-300) {
        let pad = if hi == 0.0 { 1.0 } else { hi.abs() * 0.1 };
        (lo - pad, hi + pad)
    } else {
        (lo, hi)
    }
}

/// The multiples of `step` inside `lo..=hi` (a billionth of a step of slack at each end, for rounding), as the first
/// and last multiplier.
pub fn inside(lo: f64, hi: f64, step: f64) -> (i64, i64) {
    (
        (lo / step - 1e-9).ceil() as i64,
        (hi / step + 1e-9).floor() as i64,
    )
}

/// The round ends just outside `lo..hi` for ticks `step` apart, as multipliers of it.
pub fn outside(lo: f64, hi: f64, step: f64) -> (f64, f64) {
    ((lo / step).floor(), (hi / step).ceil())
}

/// The finest 1–2–5 step whose round ends covering `lo..hi` ([`outside`]) are at most `intervals` steps apart; the
/// whole span when none is.
pub fn covering_step(lo: f64, hi: f64, intervals: f64) -> f64 {
    steps(hi - lo)
        .find(|&step| {
            let (first, last) = outside(lo, hi, step);
            last - first <= intervals
        })
        .unwrap_or(hi - lo)
}

/// Whether `values` (three or more) are evenly spaced in their logarithm and not in themselves, as a log-spaced
/// sweep's are: such values are drawn on a logarithmic axis.
pub fn is_log_spaced(values: &[f64]) -> bool {
    if values.len() < 3 || values.iter().any(|&v| !(v > 0.0 && v.is_finite())) {
        return false;
    }
    let even = |steps: &mut dyn Iterator<Item = f64>| {
        let steps: Vec<f64> = steps.collect();
        let first = steps[0];
        steps
            .iter()
            .all(|s| (s - first).abs() <= 1e-6 * first.abs().max(f64::MIN_POSITIVE))
    };
    let ratios = &mut values.windows(2).map(|w| (w[1] / w[0]).ln());
    let differences = &mut values.windows(2).map(|w| w[1] - w[0]);
    even(ratios) && !even(differences)
}

/// Ticks inside `lo..=hi` (both > 0) on a logarithmic axis, at most `max_ticks` as a rule: every decade (1, 10,
/// 100, …), every second or fifth or tenth decade when there are too many, and 1, 2 and 5 times each power of ten when
/// the decades alone would give fewer than two. Empty for a range that is not positive.
pub fn log_ticks(lo: f64, hi: f64, max_ticks: usize) -> Vec<f64> {
    let (lo, hi) = (lo.min(hi), lo.max(hi));
    if !(lo > 0.0 && hi.is_finite()) {
        return Vec::new();
    }
    let (first, last) = (lo.log10().floor() as i32, hi.log10().ceil() as i32);
    let at = |mantissas: &[f64], every: i32| -> Vec<f64> {
        (first..=last)
            .filter(|d| d.rem_euclid(every) == 0)
            .flat_map(|d| mantissas.iter().map(move |m| m * 10f64.powi(d)))
            .filter(|&v| v >= lo * (1.0 - 1e-9) && v <= hi * (1.0 + 1e-9))
            .collect()
    };
    let decades = at(&[1.0], 1);
    if decades.len() < 2 {
        return at(&[1.0, 2.0, 5.0], 1);
    }
    [1, 2, 5, 10]
        .into_iter()
        .map(|every| at(&[1.0], every))
        .find(|ticks| ticks.len() <= max_ticks.max(2))
        .unwrap_or_else(|| at(&[1.0], 10))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_step_is_one_two_or_five_times_a_power_of_ten() {
        for span in [1e-9, 0.0123, 1.0, 7.3, 450.0, 9.9e5] {
            for step in steps(span) {
                let mantissa = step / 10f64.powf(step.log10().floor());
                assert!(
                    [1.0, 2.0, 5.0].iter().any(|m| (mantissa - m).abs() < 1e-9),
                    "{span}: {step}"
                );
            }
        }
    }

    #[test]
    fn the_covering_step_is_the_finest_that_fits() {
        // 0..19.5 in at most 4 intervals: 5 (0, 5, …, 20); 2 would take 10.
        assert_eq!(covering_step(0.0, 19.5, 4.0), 5.0);
        assert_eq!(covering_step(-3.94, 0.12, 5.0), 1.0);
        assert_eq!(outside(-3.94, 0.12, 1.0), (-4.0, 1.0));
    }

    #[test]
    fn inner_multiples_tolerate_rounding() {
        assert_eq!(inside(37.5, 402.5, 50.0), (1, 8));
        assert_eq!(inside(0.0, 0.3, 0.1), (0, 3));
    }

    #[test]
    fn decimals_follow_the_step() {
        assert_eq!(decimals(5.0), 0);
        assert_eq!(decimals(0.2), 1);
        assert_eq!(decimals(0.05), 2);
        assert_eq!(decimals(2e-4), 4);
    }

    #[test]
    fn degenerate_ranges_are_widened() {
        assert_eq!(widened(2.0, 2.0), (1.8, 2.2));
        assert_eq!(widened(0.0, 0.0), (-1.0, 1.0));
        assert_eq!(widened(f64::NAN, 1.0), (0.0, 1.0));
        assert_eq!(widened(3.0, 1.0), (1.0, 3.0));
    }

    #[test]
    fn log_spacing_is_told_from_linear_spacing() {
        let log: Vec<f64> = (0..20)
            .map(|i| 1e4 * 100f64.powf(i as f64 / 19.0))
            .collect();
        assert!(is_log_spaced(&log));
        let linear: Vec<f64> = (0..20).map(|i| 1e4 + 5e4 * i as f64).collect();
        assert!(!is_log_spaced(&linear));
        assert!(!is_log_spaced(&[1.0, 10.0]));
        assert!(!is_log_spaced(&[-1.0, -10.0, -100.0]));
    }

    #[test]
    fn log_ticks_are_decades_or_one_two_five() {
        assert_eq!(log_ticks(10.0, 1000.0, 8), [10.0, 100.0, 1000.0]);
        assert_eq!(log_ticks(1.0, 1e6, 4), [1.0, 100.0, 10000.0, 1e6]);
        assert_eq!(log_ticks(3.0, 40.0, 5), [5.0, 10.0, 20.0]);
        assert_eq!(log_ticks(1e-10, 1e-2, 5), [1e-10, 1e-8, 1e-6, 1e-4, 1e-2]);
        assert!(log_ticks(0.0, 1.0, 5).is_empty());
    }
}
