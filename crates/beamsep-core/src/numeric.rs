//! Searches on a function of one variable: golden-section maximisation, and the refinement of a bracketed root. The
//! event location ([`crate::integrate::events`]) uses both, the simulation's extremes the first.

/// 1/φ = (√5 − 1)/2: each golden-section step keeps this fraction of the bracket.
pub const INVERSE_GOLDEN_RATIO: f64 = 0.618_033_988_749_895;

/// The two interior points of a golden-section search's last bracket, each with f there: `lower` = (c, f(c)) and
/// `upper` = (d, f(d)), c < d.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GoldenSection {
    pub lower: (f64, f64),
    pub upper: (f64, f64),
}

impl GoldenSection {
    /// The interior point with the larger value: the lower one on a tie, the upper one if either value is NaN.
    pub fn best(&self) -> (f64, f64) {
        if self.lower.1 >= self.upper.1 {
            self.lower
        } else {
            self.upper
        }
    }
}

/// Golden-section search for a maximum of f on [a, b] (J. Kiefer, Proc. AMS 4 (1953) 502–506): f at two interior
/// points, then `iterations` steps, each dropping the part beyond the lower value and evaluating f once; the bracket
/// shrinks to 0.618^iterations of b − a. A tie (or a NaN) drops the part below c. With `enough`, it stops as soon as
/// either interior value reaches it.
pub fn golden_section_max(
    mut f: impl FnMut(f64) -> f64,
    (mut a, mut b): (f64, f64),
    iterations: usize,
    enough: Option<f64>,
) -> GoldenSection {
    const RATIO: f64 = INVERSE_GOLDEN_RATIO;
    let (mut c, mut d) = (b - RATIO * (b - a), a + RATIO * (b - a));
    let (mut fc, mut fd) = (f(c), f(d));
    for _ in 0..iterations {
        if enough.is_some_and(|enough| fc.max(fd) >= enough) {
            break;
        }
        if fc > fd {
            (b, d, fd) = (d, c, fc);
            c = b - RATIO * (b - a);
            fc = f(c);
        } else {
            (a, c, fc) = (c, d, fd);
            d = a + RATIO * (b - a);
            fd = f(d);
        }
    }
    GoldenSection {
        lower: (c, fc),
        upper: (d, fd),
    }
}

/// Which end of the bracket survived the last Illinois update.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Kept {
    Left,
    Right,
}

/// Shrinks the bracket (left, g(left) > 0), (right, g(right) ≤ 0) of a root of g until it is at most `tolerance` wide,
/// and returns its right end: g there is at zero or beyond it. `tolerance` must be positive and above the ulps of the
/// bracket's ends, or the loop may not end.
///
/// The method is the Illinois variant of regula falsi (Dowell & Jarratt, BIT 11 (1971) 168–174), with two
/// safeguards. A trial point closer than half the tolerance to an end is moved to half the tolerance from it, as
/// the root finding of SUNDIALS' CVODE does (Hindmarsh et al., ACM TOMS 31 (2005) 363–396): regula falsi pins the
/// root from one side only, and this puts the next point across it, so the bracket closes from both sides. And a
/// bisection is taken whenever two iterations have not halved the bracket, which bounds the work by about three
/// times that of bisection. A smooth g is located in about four iterations.
pub fn refine_root(
    mut g: impl FnMut(f64) -> f64,
    (mut left, mut g_left): (f64, f64),
    (mut right, mut g_right): (f64, f64),
    tolerance: f64,
) -> f64 {
    let mut widths_before = [f64::INFINITY; 2];
    let mut last_kept = None;
    while right - left > tolerance {
        let width = right - left;
        let mut t = if width > 0.5 * widths_before[0] {
            0.5 * (left + right)
        } else {
            // Regula falsi; g_left > 0 >= g_right, so the point lies in (left, right].
            let t = left + width * g_left / (g_left - g_right);
            t.max(left + 0.5 * tolerance).min(right - 0.5 * tolerance)
        };
        // Rounding in a bracket of a few ulps, or a NaN g, could put the point on an end.
        if t <= left || t >= right {
            t = 0.5 * (left + right);
        }
        widths_before = [widths_before[1], width];

        let g_t = g(t);
        if g_t > 0.0 {
            left = t;
            g_left = g_t;
            // Illinois: an end kept twice in a row has its value halved, so the next point moves towards it.
            if last_kept == Some(Kept::Right) {
                g_right *= 0.5;
            }
            last_kept = Some(Kept::Right);
        } else {
            right = t;
            g_right = g_t;
            if last_kept == Some(Kept::Left) {
                g_left *= 0.5;
            }
            last_kept = Some(Kept::Left);
        }
    }
    right
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    #[test]
    fn golden_section_finds_the_vertex_of_a_parabola() {
        let mut evaluations = 0;
        let found = golden_section_max(
            |x| {
                evaluations += 1;
                -(x - 0.3_f64).powi(2)
            },
            (0.0, 1.0),
            60,
            None,
        );
        assert_eq!(evaluations, 62, "two to start, one an iteration");
        let (x, value) = found.best();
        // 0.618⁶⁰ ≈ 3e-13 of the bracket, but near a vertex f is flat to √ε ≈ 1.5e-8 in x.
        assert!((x - 0.3).abs() < 1e-7, "x = {x}");
        assert_eq!(value, -(x - 0.3_f64).powi(2));
        assert!(found.lower.0 < found.upper.0);
    }

    #[test]
    fn golden_section_keeps_the_bracket_of_the_larger_value() {
        // sin on [0, 3] peaks at π/2; each step's bracket still holds it, so the last points straddle it closely.
        let found = golden_section_max(f64::sin, (0.0, 3.0), 40, None);
        let width = 3.0 * INVERSE_GOLDEN_RATIO.powi(40);
        assert!(found.lower.0 <= FRAC_PI_2 + width && found.upper.0 >= FRAC_PI_2 - width);
        assert!((found.best().0 - FRAC_PI_2).abs() < 1e-7);
    }

    #[test]
    fn golden_section_stops_once_a_value_is_enough() {
        let mut evaluations = 0;
        let found = golden_section_max(
            |x| {
                evaluations += 1;
                -(x - 0.5_f64).abs()
            },
            (0.0, 1.0),
            60,
            Some(-0.1),
        );
        assert!(found.best().1 >= -0.1);
        assert!(evaluations < 10, "{evaluations} evaluations");
    }

    #[test]
    fn the_root_of_cosine_is_bracketed_from_the_right() {
        let mut evaluations = 0;
        let tolerance = 1e-12;
        let t = refine_root(
            |t| {
                evaluations += 1;
                t.cos()
            },
            (1.0, 1.0_f64.cos()),
            (2.0, 2.0_f64.cos()),
            tolerance,
        );
        assert!(t >= FRAC_PI_2 && t - FRAC_PI_2 <= tolerance, "t = {t}");
        // Bisection from a bracket of 1 to 1e-12 takes 40 halvings.
        assert!(evaluations <= 12, "{evaluations} evaluations");
    }

    #[test]
    fn a_step_function_is_located_by_the_bisection_safeguard() {
        // Regula falsi alone would creep towards the jump from one side; the safeguard halves the bracket.
        let jump = 0.123_456_789;
        let g = |t: f64| if t < jump { 1.0 } else { -1e6 };
        let t = refine_root(g, (0.0, 1.0), (1.0, -1e6), 1e-9);
        assert!(t >= jump && t - jump <= 1e-9, "t = {t}");
    }
}
