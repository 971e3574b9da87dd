//! Event location: the first crossing of an event function (a contact force, a gap) inside one accepted step, found
//! on the step's dense output by sampling, a graze search for dips between samples, and a safeguarded regula falsi.

use nalgebra::DVector;

use super::DenseOutput;
use crate::numeric::{golden_section_max, refine_root};

/// Which way an event function must cross zero to count.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Crossing {
    /// From strictly positive to zero or below (a contact force reaching zero).
    Falling,
    /// From strictly negative to zero or above.
    Rising,
}

/// The first crossing of g in the given direction inside the step: g must be strictly > 0 (Falling) / < 0 (Rising)
/// at the left end of a bracket and <= 0 / >= 0 at the right. g is evaluated at t0, at `interior_samples` equally
/// spaced interior points and at t1 (to catch a crossing that goes down and back up within one step), the first
/// bracket is refined on the dense output by a safeguarded regula falsi ([`refine_root`]) until the bracket is
/// shorter than `time_tolerance` (s). Returns the event time (the right end of the final bracket, so
/// g(t_event) is on the far side of zero or at it) and writes the state there into `y_event`. `scratch` is a work
/// vector of the state dimension.
///
/// Requiring g strictly on the near side at the left end means that a restart exactly at an event (g = 0 at t0)
/// does not find the same event again.
///
/// A smooth g is located in about four iterations after the sampling. `time_tolerance` is raised to a few ulps of t
/// when smaller, so that the refinement ends.
pub fn find_crossing<D: DenseOutput + ?Sized>(
    step: &D,
    mut g: impl FnMut(f64, &DVector<f64>) -> f64,
    crossing: Crossing,
    interior_samples: usize,
    time_tolerance: f64,
    scratch: &mut DVector<f64>,
    y_event: &mut DVector<f64>,
) -> Option<f64> {
    step.interpolate(step.t0(), scratch);
    let g0 = g(step.t0(), scratch);
    step.interpolate(step.t1(), scratch);
    let g1 = g(step.t1(), scratch);
    find_crossing_with_ends(
        step,
        g,
        (g0, g1),
        crossing,
        interior_samples,
        time_tolerance,
        scratch,
        y_event,
    )
}

/// The most sampling intervals per step [`find_crossing_with_ends`] uses.
const MAX_SAMPLE_INTERVALS: usize = 16;

/// Sampled values that stay positive can still hide a dip through zero between them: a contact force grazing zero
/// for a few microseconds. When the smallest sample is a local minimum close to zero (below a quarter of the largest
/// |g| sampled), a golden-section search of the two intervals around it looks for the dip's bottom; a bottom at or
/// below zero gives the bracket (the sample on its left, the bottom).
fn graze(
    samples: &[(f64, f64)],
    g: &mut impl FnMut(f64) -> f64,
) -> Option<((f64, f64), (f64, f64))> {
    let (k, &(_, lowest)) = samples
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.1.total_cmp(&b.1.1))?;
    let largest = samples.iter().map(|s| s.1.abs()).fold(0.0, f64::max);
    if !(lowest > 0.0 && lowest < 0.25 * largest) {
        return None;
    }
    let around = (
        samples[k.saturating_sub(1)].0,
        samples[(k + 1).min(samples.len() - 1)].0,
    );
    // The bottom is the maximum of −g; the search can stop once −g reaches 0.
    let (bottom, minus_g) =
        golden_section_max(|t| -g(t), around, GRAZE_ITERATIONS, Some(0.0)).best();
    let g_bottom = -minus_g;
    if g_bottom > 0.0 {
        return None;
    }
    let left = samples.iter().rev().find(|s| s.0 < bottom && s.1 > 0.0)?;
    Some((*left, (bottom, g_bottom)))
}

/// Golden-section steps of [`graze`]: they shrink the searched span to 0.618¹⁶ ≈ 5e-4 of two sampling intervals.
const GRAZE_ITERATIONS: usize = 16;

/// [`find_crossing`] for a caller that already knows g at both ends of the step (the end of the previous step, and
/// the step's last stage, which the FSAL property evaluates at exactly (t1, y1)): saves two evaluations per step.
#[allow(clippy::too_many_arguments)]
pub fn find_crossing_with_ends<D: DenseOutput + ?Sized>(
    step: &D,
    mut g: impl FnMut(f64, &DVector<f64>) -> f64,
    (g_start, g_end): (f64, f64),
    crossing: Crossing,
    interior_samples: usize,
    time_tolerance: f64,
    scratch: &mut DVector<f64>,
    y_event: &mut DVector<f64>,
) -> Option<f64> {
    // Signed so that the near side is positive for either direction.
    let sign = match crossing {
        Crossing::Falling => 1.0,
        Crossing::Rising => -1.0,
    };
    let mut signed_g = |t: f64| {
        step.interpolate(t, scratch);
        sign * g(t, scratch)
    };

    let (t0, t1) = (step.t0(), step.t1());
    let intervals = (interior_samples + 1).min(MAX_SAMPLE_INTERVALS);
    let mut samples = [(0.0, 0.0); MAX_SAMPLE_INTERVALS + 1];
    samples[0] = (t0, sign * g_start);
    let mut bracket = None;
    for i in 1..=intervals {
        samples[i] = if i == intervals {
            (t1, sign * g_end)
        } else {
            let t = t0 + (t1 - t0) * (i as f64 / intervals as f64);
            (t, signed_g(t))
        };
        if samples[i - 1].1 > 0.0 && samples[i].1 <= 0.0 {
            bracket = Some((samples[i - 1], samples[i]));
            break;
        }
    }
    let bracket = bracket.or_else(|| graze(&samples[..=intervals], &mut signed_g))?;

    let tolerance = time_tolerance.max(4.0 * f64::EPSILON * t0.abs().max(t1.abs()));
    let right = refine_root(&mut signed_g, bracket.0, bracket.1, tolerance);
    step.interpolate(right, y_event);
    Some(right)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrate::Dopri5;
    use crate::integrate::testing::{Ball, Decay, Harmonic, state, tolerances};
    use proptest::prelude::*;
    use std::f64::consts::FRAC_PI_2;

    /// Steps cos t (the harmonic oscillator with ω = 1) from 0 and returns the first crossing of g in the given
    /// direction with its state, located to `time_tolerance`.
    fn first_crossing_of_cosine(
        g: impl Fn(f64, &DVector<f64>) -> f64,
        crossing: Crossing,
        t_end: f64,
    ) -> Option<(f64, DVector<f64>)> {
        let mut system = Harmonic { omega: 1.0 };
        let mut solver = Dopri5::new(2, tolerances(1e-12));
        solver.reset(&mut system, 0.0, &state(&[1.0, 0.0]));
        let (mut scratch, mut y_event) = (DVector::zeros(2), DVector::zeros(2));
        while solver.t() < t_end {
            let step = solver.step(&mut system, t_end).unwrap();
            if let Some(t) = find_crossing(step, &g, crossing, 4, 1e-12, &mut scratch, &mut y_event)
            {
                return Some((t, y_event));
            }
        }
        None
    }

    #[test]
    fn falling_crossing_of_cosine_is_at_half_pi() {
        let (t, y) =
            first_crossing_of_cosine(|_, y| y[0], Crossing::Falling, 10.0).expect("cos t falls");
        assert!((t - FRAC_PI_2).abs() < 1e-10, "t = {t}");
        assert!(y[0] <= 0.0, "the event state is on the far side of zero");
        assert!(
            (y[1] + 1.0).abs() < 1e-10,
            "velocity −sin(π/2) = −1, got {}",
            y[1]
        );
    }

    #[test]
    fn rising_crossing_of_cosine_is_at_three_half_pi() {
        // The falling zero at π/2 comes first and must be passed over.
        let (t, y) =
            first_crossing_of_cosine(|_, y| y[0], Crossing::Rising, 10.0).expect("cos t rises");
        assert!((t - 3.0 * FRAC_PI_2).abs() < 1e-10, "t = {t}");
        assert!(y[0] >= 0.0);
    }

    #[test]
    fn no_event_while_g_stays_positive() {
        let found = first_crossing_of_cosine(|_, y| y[0] + 1.5, Crossing::Falling, 20.0);
        assert_eq!(found, None);
    }

    #[test]
    fn dip_inside_one_step_is_caught_by_interior_samples() {
        let mut solver = Dopri5::new(1, tolerances(1e-6));
        solver.reset(&mut Decay, 0.0, &state(&[1.0]));
        let step = solver.step(&mut Decay, 10.0).unwrap();
        let (t0, h) = (step.t0(), step.t1() - step.t0());
        // Positive at both ends of the step, negative on (centre − half_width, centre + half_width).
        let (centre, half_width) = (t0 + 0.37 * h, 0.05 * h);
        let dip = |t: f64, _: &DVector<f64>| (t - centre).powi(2) - half_width.powi(2);
        let (mut scratch, mut y_event) = (DVector::zeros(1), DVector::zeros(1));
        let tolerance = 1e-9 * h;

        let unsampled = find_crossing(
            step,
            dip,
            Crossing::Falling,
            0,
            tolerance,
            &mut scratch,
            &mut y_event,
        );
        assert_eq!(unsampled, None, "the ends alone cannot see the dip");

        let t = find_crossing(
            step,
            dip,
            Crossing::Falling,
            20,
            tolerance,
            &mut scratch,
            &mut y_event,
        )
        .expect("samples every h/21 < 2 · half_width see the dip");
        let expected = centre - half_width;
        assert!(
            t >= expected && t - expected <= tolerance,
            "t = {t}, expected {expected}"
        );
        let mut at_t = DVector::zeros(1);
        step.interpolate(t, &mut at_t);
        assert_eq!(y_event, at_t);
    }

    #[test]
    fn bouncing_ball_impact_times_match_closed_form() {
        let (gravity, height, restitution) = (9.81, 1.0, 0.8_f64);
        let mut ball = Ball { gravity };
        let mut solver = Dopri5::new(2, tolerances(1e-10));
        solver.reset(&mut ball, 0.0, &state(&[height, 0.0]));
        let (mut scratch, mut y_event) = (DVector::zeros(2), DVector::zeros(2));
        let first_fall = (2.0 * height / gravity).sqrt();
        let t_end = 5.0;
        let mut impacts = Vec::new();
        while impacts.len() < 6 {
            let step = solver.step(&mut ball, t_end).unwrap();
            if let Some(t) = find_crossing(
                step,
                |_, y| y[0],
                Crossing::Falling,
                8,
                1e-12,
                &mut scratch,
                &mut y_event,
            ) {
                let k = impacts.len() as i32;
                // Impact speed after k bounces: e^k g t1.
                let speed = restitution.powi(k) * gravity * first_fall;
                assert!(
                    (y_event[1] + speed).abs() < 1e-8,
                    "impact {k}: v = {}",
                    y_event[1]
                );
                impacts.push(t);
                y_event[1] *= -restitution;
                solver.reset(&mut ball, t, &y_event);
            }
        }
        for (k, &t) in impacts.iter().enumerate() {
            // t_k = t1 (1 + 2 (e + e² + … + e^k)): each flight after a bounce lasts 2 e^k t1.
            let flights: f64 = (1..=k as i32).map(|j| restitution.powi(j)).sum();
            let expected = first_fall * (1.0 + 2.0 * flights);
            assert!((t - expected).abs() < 1e-9, "impact {k}: {t} vs {expected}");
        }
    }

    proptest! {
        /// For a linear g with its root r anywhere in the step, the located time is the right end of a bracket of
        /// r no longer than the tolerance: r ≤ t_event ≤ r + tolerance.
        #[test]
        fn located_time_brackets_the_root_from_the_right(
            fraction in 0.001_f64..0.999,
            slope in prop_oneof![-1e3_f64..-1e-3, 1e-3_f64..1e3],
            curvature in -1.0_f64..1.0,
            samples in 0_usize..6,
        ) {
            let mut solver = Dopri5::new(1, tolerances(1e-6));
            solver.reset(&mut Decay, 0.0, &state(&[1.0]));
            let step = solver.step(&mut Decay, 10.0).unwrap();
            let root = step.t0() + fraction * (step.t1() - step.t0());
            // g = slope · (root − t) · (1 + curvature² (t − root)²) has the single root `root`.
            let g = |t: f64, _: &DVector<f64>| slope * (root - t) * (1.0 + (curvature * (t - root)).powi(2));
            let crossing = if slope > 0.0 { Crossing::Falling } else { Crossing::Rising };
            let tolerance = 1e-10;
            let (mut scratch, mut y_event) = (DVector::zeros(1), DVector::zeros(1));
            let t = find_crossing(step, g, crossing, samples, tolerance, &mut scratch, &mut y_event);
            let t = t.expect("the root lies inside the step");
            prop_assert!(t >= root && t - root <= tolerance, "t = {}, root = {}", t, root);
            let opposite = if slope > 0.0 { Crossing::Rising } else { Crossing::Falling };
            prop_assert_eq!(
                find_crossing(step, g, opposite, samples, tolerance, &mut scratch, &mut y_event),
                None
            );
        }
    }
}
