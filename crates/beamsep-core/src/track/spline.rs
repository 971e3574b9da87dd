//! File profiles: a CSV of `x, r` (m) interpolated with a natural cubic spline, which gives r′ and r″ (the contact
//! force needs both) continuous everywhere.
//!
//! Written here rather than taken from a crate: `splines` (maintained, 5.0) interpolates each section on its own
//! (Catmull–Rom, Hermite, Bézier) and samples values only, with no global C² spline and no derivatives; `cubic_spline`
//! and `bspline` sample points only and are no longer updated. A natural spline is one tridiagonal solve. The natural end
//! condition (r″ = 0 at both ends) suits a profile that starts and ends on level track; away from the ends the spline
//! is fourth-order accurate in r, third in r′ and second in r″ (the tests measure these orders).

use std::path::Path;

use super::{Coverage, Height, TrackError};
use crate::input::{InputKind, read_text};
use crate::present::number::as_given;

/// The fewest points of a file profile.
pub const MIN_POINTS: usize = 4;

/// A natural cubic spline through (x_i, y_i), x strictly increasing.
#[derive(Clone, Debug, PartialEq)]
pub struct CubicSpline {
    x: Vec<f64>,
    y: Vec<f64>,
    /// The second derivatives M_i at the knots (M_0 = M_{n−1} = 0).
    m: Vec<f64>,
}

impl CubicSpline {
    /// The natural spline through the points; the caller guarantees at least [`MIN_POINTS`] finite points with x
    /// strictly increasing ([`FileProfile::read`] checks a file for this).
    pub fn natural(x: Vec<f64>, y: Vec<f64>) -> CubicSpline {
        let n = x.len();
        assert!(
            n >= MIN_POINTS && y.len() == n,
            "a spline needs 4 or more (x, y)"
        );
        // The continuity of y′ at the inner knots (de Boor, A Practical Guide to Splines, ch. IV):
        // h_{i−1} M_{i−1} + 2(h_{i−1} + h_i) M_i + h_i M_{i+1} = 6 (Δ_i − Δ_{i−1}), Δ_i = (y_{i+1} − y_i)/h_i, solved by
        // the Thomas algorithm (the system is strictly diagonally dominant, so no pivoting is needed).
        let h: Vec<f64> = x.windows(2).map(|w| w[1] - w[0]).collect();
        let slope: Vec<f64> = (0..n - 1).map(|i| (y[i + 1] - y[i]) / h[i]).collect();
        let inner = n - 2;
        let mut diagonal = vec![0.0; inner];
        let mut rhs = vec![0.0; inner];
        for j in 0..inner {
            let i = j + 1;
            diagonal[j] = 2.0 * (h[i - 1] + h[i]);
            rhs[j] = 6.0 * (slope[i] - slope[i - 1]);
        }
        // Forward elimination: row j has sub-diagonal h[j] (j ≥ 1) and super-diagonal h[j + 1].
        for j in 1..inner {
            let factor = h[j] / diagonal[j - 1];
            diagonal[j] -= factor * h[j];
            rhs[j] -= factor * rhs[j - 1];
        }
        let mut m = vec![0.0; n];
        for j in (0..inner).rev() {
            let above = if j + 1 < inner {
                h[j + 1] * m[j + 2]
            } else {
                0.0
            };
            m[j + 1] = (rhs[j] - above) / diagonal[j];
        }
        CubicSpline { x, y, m }
    }

    /// The knots' x.
    pub fn knots(&self) -> &[f64] {
        &self.x
    }

    /// y, y′, y″ at x; outside the knots, the end interval's cubic continued.
    pub fn at(&self, x: f64) -> Height {
        let n = self.x.len();
        let i = self.x.partition_point(|&k| k <= x).clamp(1, n - 1) - 1;
        let h = self.x[i + 1] - self.x[i];
        let a = (self.x[i + 1] - x) / h;
        let b = (x - self.x[i]) / h;
        let (m0, m1) = (self.m[i], self.m[i + 1]);
        Height {
            r: a * self.y[i]
                + b * self.y[i + 1]
                + ((a * a * a - a) * m0 + (b * b * b - b) * m1) * h * h / 6.0,
            slope: (self.y[i + 1] - self.y[i]) / h - (3.0 * a * a - 1.0) * h * m0 / 6.0
                + (3.0 * b * b - 1.0) * h * m1 / 6.0,
            curvature: a * m0 + b * m1,
        }
    }
}

/// The 1-based lines of the rows of a text, found from the byte offsets the CSV reader gives each row, which only
/// grow: the cursor counts the newlines between one row and the next, so each byte is passed once and reading is
/// linear in the file's length.
struct Lines<'t> {
    text: &'t [u8],
    /// The byte the cursor stands at, the start of the last row found.
    offset: usize,
    /// The line of `offset`.
    line: usize,
}

impl<'t> Lines<'t> {
    fn new(text: &'t str) -> Lines<'t> {
        Lines {
            text: text.as_bytes(),
            offset: 0,
            line: 1,
        }
    }

    /// The line of the row the reader's `offset` points at. The reader's offset may point at the empty and comment
    /// lines it skipped before the row (as the reader does: an empty line, or one whose first byte is `#`), so those
    /// are passed over.
    fn of_row(&mut self, offset: u64) -> usize {
        let target = usize::try_from(offset)
            .unwrap_or(usize::MAX)
            .clamp(self.offset, self.text.len());
        self.pass(target);
        loop {
            let rest = &self.text[self.offset..];
            let skipped = match rest.first() {
                Some(b'\n' | b'\r') => 1,
                Some(b'#') => rest
                    .iter()
                    .position(|&b| b == b'\n')
                    .map_or(rest.len(), |end| end + 1),
                _ => break,
            };
            self.pass(self.offset + skipped);
        }
        self.line
    }

    fn pass(&mut self, target: usize) {
        let passed = &self.text[self.offset..target];
        self.line += passed.iter().filter(|&&b| b == b'\n').count();
        self.offset = target;
    }
}

/// The amplitude (m) and wavelength (m) of the steepest harmonic profile the schema allows: the largest
/// `track.amplitude`, the shortest `track.wavelength`.
fn steepest_harmonic() -> (f64, f64) {
    let range = |key: &str| {
        crate::schema::find(key)
            .and_then(|k| k.range)
            .expect("the schema gives the track's keys a range")
    };
    (range("track.amplitude").max, range("track.wavelength").min)
}

/// The largest |r| (m), |r′| and |r″| (1/m) of a file profile: those of the steepest harmonic profile the schema
/// allows, r = a, r′ = 2πa/λ, r″ = a(2π/λ)² ([`steepest_harmonic`]), so that a file describes no surface steeper or
/// more curved than the built-in profiles can (a bump's slope πa/ℓ and curvature 2π²a/ℓ² stay below these over the
/// same ranges).
pub fn surface_limits() -> Height {
    let (amplitude, wavelength) = steepest_harmonic();
    let wavenumber = 2.0 * std::f64::consts::PI / wavelength;
    Height {
        r: amplitude,
        slope: amplitude * wavenumber,
        curvature: amplitude * wavenumber * wavenumber,
    }
}

/// A profile read from a CSV, with the line of each point for messages.
#[derive(Clone, Debug, PartialEq)]
pub struct FileProfile {
    origin: String,
    lines: Vec<usize>,
    spline: CubicSpline,
}

impl FileProfile {
    /// Reads `path`: two columns `x, r` in m (an optional header line, `#` comments, blank lines skipped), x strictly
    /// increasing, every value finite, at least [`MIN_POINTS`] points, covering `coverage`. Each error names the file
    /// and, where it is one row's fault, its line.
    pub fn read(path: &str, coverage: Coverage) -> Result<FileProfile, TrackError> {
        let text = read_text(Path::new(path), InputKind::TrackProfile)
            .map_err(|e| TrackError::new(path, None, format!("cannot read the profile: {e}")))?;
        FileProfile::parse(&text, path, coverage)
    }

    /// Parses the text of a profile CSV; `origin` names it in messages.
    pub fn parse(text: &str, origin: &str, coverage: Coverage) -> Result<FileProfile, TrackError> {
        let mut reader = csv::ReaderBuilder::new()
            .has_headers(false)
            .flexible(true)
            .trim(csv::Trim::All)
            .comment(Some(b'#'))
            .from_reader(text.as_bytes());
        let (mut xs, mut rs, mut lines) = (Vec::new(), Vec::new(), Vec::new());
        let mut cursor = Lines::new(text);
        for (index, record) in reader.records().enumerate() {
            let record = record.map_err(|e| {
                let line = e.position().map(|p| cursor.of_row(p.byte()));
                TrackError::new(origin, line, format!("not a CSV row: {e}"))
            })?;
            // The line from the record's byte offset, past the empty and comment lines the reader skipped before it.
            let line = record
                .position()
                .map_or(index + 1, |p| cursor.of_row(p.byte()));
            let error = |message: String| TrackError::new(origin, Some(line), message);
            if record.len() != 2 {
                return Err(error(format!(
                    "{} fields; a row is two numbers, x and r (m)",
                    record.len()
                )));
            }
            let number = |name: &str, text: &str| -> Result<Option<f64>, TrackError> {
                match text.parse::<f64>() {
                    Ok(v) if v.is_finite() => Ok(Some(v)),
                    Ok(v) => Err(error(format!(
                        "{name} = {}: every value must be a finite number",
                        as_given(v)
                    ))),
                    Err(_) => Ok(None),
                }
            };
            match (number("x", &record[0])?, number("r", &record[1])?) {
                (Some(x), Some(r)) => {
                    if let (Some(&previous), Some(&previous_line)) = (xs.last(), lines.last())
                        && x <= previous
                    {
                        return Err(error(format!(
                            "x = {} m does not follow x = {} m (line {previous_line}): x must increase",
                            as_given(x),
                            as_given(previous)
                        )));
                    }
                    xs.push(x);
                    rs.push(r);
                    lines.push(line);
                }
                // A first row of names is a header.
                (None, None) if index == 0 => {}
                (None, _) => return Err(error(format!("x = '{}' is not a number", &record[0]))),
                (_, None) => return Err(error(format!("r = '{}' is not a number", &record[1]))),
            }
        }
        if xs.len() < MIN_POINTS {
            return Err(TrackError::new(
                origin,
                None,
                format!(
                    "{} points; a cubic spline needs at least {MIN_POINTS}",
                    xs.len()
                ),
            ));
        }
        let (first, last) = (xs[0], xs[xs.len() - 1]);
        if first > coverage.from || last < coverage.to {
            return Err(TrackError::new(
                origin,
                None,
                format!(
                    "covers x from {} to {} m, but the run covers {} to {} m (the approach slab the rear wheel \
                     starts on, the beam, and the exit slab as far as the lead wheel goes): extend the file",
                    as_given(first),
                    as_given(last),
                    as_given(coverage.from),
                    as_given(coverage.to)
                ),
            ));
        }
        let profile = FileProfile {
            origin: origin.into(),
            lines,
            spline: CubicSpline::natural(xs, rs),
        };
        profile.check_surface()?;
        Ok(profile)
    }

    /// Checks r, r′ and r″ against [`surface_limits`], naming the row where a bound is passed: r at every row first
    /// (a wild r makes the spline's r′ and r″ wild at the rows around it), then r″ at the rows (r″ is linear between
    /// two, so its extremes are there) and r′ at the rows and where r″ changes sign between two (the extremes of r′
    /// between them, named by the nearer row), the furthest beyond its bound named.
    fn check_surface(&self) -> Result<(), TrackError> {
        let limits = surface_limits();
        let (amplitude, wavelength) = steepest_harmonic();
        let spline = &self.spline;
        let beyond = |row: usize, message: String| {
            Err(TrackError::new(
                &self.origin,
                Some(self.lines[row]),
                message,
            ))
        };
        if let Some(i) = spline.y.iter().position(|r| r.abs() > limits.r) {
            return beyond(
                i,
                format!(
                    "r = {} m: the surface may lie at most {} m above or below the beam's axis (the range of \
                     track.amplitude)",
                    as_given(spline.y[i]),
                    as_given(limits.r)
                ),
            );
        }
        // The point where r′ or r″ is furthest beyond its bound, as (excess, row, x, r″ rather than r′, value):
        // where the points jump, not where the spline's ringing from the jump first passes the bound.
        let mut worst: Option<(f64, usize, f64, bool, f64)> = None;
        let mut weigh = |row: usize, x: f64, curved: bool, value: f64| {
            let limit = if curved {
                limits.curvature
            } else {
                limits.slope
            };
            let excess = if value.is_finite() {
                value.abs() / limit
            } else {
                f64::INFINITY
            };
            if excess > 1.0 && worst.is_none_or(|w| excess > w.0) {
                worst = Some((excess, row, x, curved, value));
            }
        };
        for (i, &x) in spline.x.iter().enumerate() {
            let curvature = spline.m[i];
            weigh(i, x, true, curvature);
            weigh(i, x, false, spline.at(x).slope);
            if let (Some(&next_x), Some(&next_m)) = (spline.x.get(i + 1), spline.m.get(i + 1))
                && curvature * next_m < 0.0
            {
                let b = curvature / (curvature - next_m);
                let x = x + b * (next_x - x);
                weigh(
                    if b < 0.5 { i } else { i + 1 },
                    x,
                    false,
                    spline.at(x).slope,
                );
            }
        }
        let Some((_, row, x, curved, value)) = worst else {
            return Ok(());
        };
        let (name, unit, limit, steepest) = if curved {
            ("curvature r″", " 1/m", limits.curvature, "most curved")
        } else {
            ("slope r′", "", limits.slope, "steepest")
        };
        if !value.is_finite() {
            // The spline's arithmetic overflowed: the points about that row lie too far apart to join.
            let from = spline.x[row.saturating_sub(1)];
            let to = spline.x[(row + 1).min(spline.x.len() - 1)];
            return beyond(
                row,
                format!(
                    "the spline's {name} at x = {} m is not a finite number: the points from x = {} to {} m lie                      too far apart to join",
                    as_given(x),
                    as_given(from),
                    as_given(to)
                ),
            );
        }
        beyond(
            row,
            format!(
                "the spline's {name} = {}{unit} at x = {} m is beyond ±{}{unit}, that of the {steepest} harmonic \
                 profile (a = {} m, λ = {} m): the points jump too far for their spacing",
                as_given(value),
                as_given(x),
                as_given(limit),
                as_given(amplitude),
                as_given(wavelength)
            ),
        )
    }

    /// r, r′, r″ at x.
    pub fn at(&self, x: f64) -> Height {
        self.spline.at(x)
    }

    /// See [`super::Profile::check_resolution`].
    pub fn check_resolution(&self, speed: f64, f_max: f64) -> Result<(), TrackError> {
        let limit = speed / (2.0 * f_max);
        let knots = self.spline.knots();
        let (widest, gap) = knots
            .windows(2)
            .enumerate()
            .map(|(i, w)| (i + 1, w[1] - w[0]))
            .fold(
                (1, 0.0),
                |best, next| if next.1 > best.1 { next } else { best },
            );
        if gap > limit {
            return Err(TrackError::new(
                &self.origin,
                Some(self.lines[widest]),
                format!(
                    "{} m from the point before (line {}) is wider than v/(2 f_max) = {} m at {} m/s with the \
                     highest mode at {} Hz: the file is too coarse for this speed (sample it finer, or use fewer \
                     modes)",
                    as_given(gap),
                    self.lines[widest - 1],
                    as_given(limit),
                    as_given(speed),
                    as_given(f_max)
                ),
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use std::f64::consts::PI;

    use super::*;

    const COVER: Coverage = Coverage { from: 0.0, to: 3.0 };

    /// The largest errors of r, r′, r″ of the spline of r = a sin(2πx/λ) sampled every λ/`per_wavelength` on [0, 2λ]
    /// (where r″ = 0 at both ends, the natural end condition), against the closed forms on a fine grid.
    fn sine_errors(per_wavelength: usize) -> [f64; 3] {
        let (a, lambda) = (0.01, 1.5);
        let k = 2.0 * PI / lambda;
        let points = 2 * per_wavelength + 1;
        let x: Vec<f64> = (0..points)
            .map(|i| 2.0 * lambda * i as f64 / (points - 1) as f64)
            .collect();
        let y = x.iter().map(|&x| a * (k * x).sin()).collect();
        let spline = CubicSpline::natural(x, y);
        let mut errors = [0.0f64; 3];
        for i in 0..=4000 {
            let x = 2.0 * lambda * i as f64 / 4000.0;
            let got = spline.at(x);
            let (s, c) = (k * x).sin_cos();
            errors[0] = errors[0].max((got.r - a * s).abs() / a);
            errors[1] = errors[1].max((got.slope - a * k * c).abs() / (a * k));
            errors[2] = errors[2].max((got.curvature + a * k * k * s).abs() / (a * k * k));
        }
        errors
    }

    /// The spline reproduces a sampled sine's r, r′, r″ (errors relative to a, a k, a k²): at 16 points a wavelength
    /// to 1e-4, 2e-3 and 2.5e-2, and each error falls at its order (4, 3, 2) when the spacing halves.
    #[test]
    fn the_spline_of_a_sampled_sine_converges_at_orders_four_three_two() {
        let coarse = sine_errors(16);
        let fine = sine_errors(32);
        assert!(
            coarse[0] < 1e-4 && coarse[1] < 2e-3 && coarse[2] < 2.5e-2,
            "{coarse:?}"
        );
        for (derivative, expected) in [(0, 4.0), (1, 3.0), (2, 2.0)] {
            let order = (coarse[derivative] / fine[derivative]).log2();
            assert!(
                (order - expected).abs() < 0.3,
                "r^({derivative}): order {order}, errors {coarse:?} → {fine:?}"
            );
        }
    }

    /// The tridiagonal solve makes y′ continuous at every inner knot (what its equations require), the spline passes
    /// through the points, and a straight line is reproduced exactly (it is a natural spline).
    #[test]
    fn the_solve_gives_a_smooth_interpolant_and_a_line_exactly() {
        let x = vec![0.0, 0.3, 1.1, 1.2, 2.0, 3.5, 3.6];
        let y: Vec<f64> = vec![0.0, 0.002, -0.001, 0.0015, 0.003, -0.002, 0.0];
        let spline = CubicSpline::natural(x.clone(), y.clone());
        for (i, (&xi, &yi)) in x.iter().zip(&y).enumerate() {
            assert!((spline.at(xi).r - yi).abs() < 1e-15, "knot {i}");
            if i > 0 && i + 1 < x.len() {
                let (left, right) = (spline.at(xi - 1e-9), spline.at(xi + 1e-9));
                assert!(
                    (left.slope - right.slope).abs() < 1e-8,
                    "y′ jumps at knot {i}"
                );
                assert!(
                    (left.curvature - right.curvature).abs() < 1e-6,
                    "y″ jumps at knot {i}"
                );
            }
        }
        assert_eq!(spline.at(0.0).curvature, 0.0);
        assert_eq!(spline.at(3.6).curvature, 0.0);
        let line = CubicSpline::natural(x.clone(), x.iter().map(|x| 3.0 * x - 1.0).collect());
        for x in [0.05, 0.7, 1.15, 2.9, 3.55] {
            let h = line.at(x);
            assert!((h.r - (3.0 * x - 1.0)).abs() < 1e-13);
            assert!(
                (h.slope - 3.0).abs() < 1e-12 && h.curvature.abs() < 1e-12,
                "{h:?}"
            );
        }
    }

    fn parse(text: &str) -> Result<FileProfile, TrackError> {
        FileProfile::parse(text, "dip.csv", COVER)
    }

    #[test]
    fn a_file_with_a_header_and_comments_reads() {
        let text = "# a dip\nx, r\n0, 0\n1, -0.001\n2, -0.001\n\n# level again\n3, 0\n";
        let profile = parse(text).unwrap();
        assert!((profile.at(1.0).r + 0.001).abs() < 1e-15);
        assert_eq!(profile.lines, [3, 4, 5, 8]);
    }

    #[test]
    fn file_errors_name_the_file_and_line() {
        let cases = [
            (
                "0,0\n1,0\n0.5,0\n2,0\n3,0\n",
                "dip.csv:3: x = 0.5 m does not follow x = 1 m (line 2)",
            ),
            (
                "0,0\n1,0\n1,0\n2,0\n3,0\n",
                "dip.csv:3: x = 1 m does not follow x = 1 m (line 2)",
            ),
            (
                "0,0\n1,NaN\n2,0\n3,0\n",
                "dip.csv:2: r = NaN: every value must be a finite number",
            ),
            (
                "0,0\n1,0,5\n2,0\n3,0\n",
                "dip.csv:2: 3 fields; a row is two numbers",
            ),
            (
                "0,0\n1,0\n2\n3,0\n",
                "dip.csv:3: 1 fields; a row is two numbers",
            ),
            (
                "0,0\n1,0\nx2,0\n3,0\n",
                "dip.csv:3: x = 'x2' is not a number",
            ),
            (
                "0,0\n1,0\n2,low\n3,0\n",
                "dip.csv:3: r = 'low' is not a number",
            ),
            (
                "0,0\n1,0\n3,0\n",
                "dip.csv: 3 points; a cubic spline needs at least 4",
            ),
            (
                "0,0\n1,0\n2,0\n2.5,0\n",
                "dip.csv: covers x from 0 to 2.5 m, but the run covers 0 to 3 m",
            ),
        ];
        for (text, expected) in cases {
            let err = parse(text).unwrap_err();
            assert!(err.to_string().starts_with(expected), "{text:?}: {err}");
        }
        let err = FileProfile::read("no/such/profile.csv", COVER).unwrap_err();
        assert!(
            err.to_string()
                .starts_with("no/such/profile.csv: cannot read the profile"),
            "{err}"
        );
    }

    /// The spacing rule v/(2 f_max): 0.5 m points pass at 100 m/s with a 50 Hz top mode (limit 1 m), and fail at
    /// 20 m/s (limit 0.2 m), naming the line of the widest gap.
    #[test]
    fn a_file_too_coarse_for_the_speed_is_refused_at_its_widest_gap() {
        let profile = parse("0,0\n0.5,0\n1,0\n1.6,0\n2,0\n2.5,0\n3,0\n").unwrap();
        profile.check_resolution(100.0, 50.0).unwrap();
        let err = profile.check_resolution(20.0, 50.0).unwrap_err();
        assert!(err.to_string().starts_with("dip.csv:4: 0.6"), "{err}");
        assert!(
            err.to_string().contains("(line 3)") && err.to_string().contains("too coarse"),
            "{err}"
        );
    }

    /// The cursor gives each row its line past the empty lines (LF or CRLF) and `#` lines before it, from the
    /// offsets where the reader starts each record; a line of spaces is a row (the reader reads it as one).
    #[test]
    fn rows_get_their_lines_past_empty_and_comment_lines() {
        let text = "x, r\n0,0\n\n\r\n# note\n#\n1,0\n  \n2,0";
        let mut reader = csv::ReaderBuilder::new()
            .has_headers(false)
            .flexible(true)
            .comment(Some(b'#'))
            .from_reader(text.as_bytes());
        let mut cursor = Lines::new(text);
        let lines: Vec<usize> = reader
            .records()
            .map(|r| cursor.of_row(r.unwrap().position().unwrap().byte()))
            .collect();
        assert_eq!(lines, [1, 2, 7, 8, 9]);
    }

    /// A million rows with a comment every thousand read with the right line for each (the last row's line counts
    /// every comment before it). Counting each row's line from the start of the text instead took minutes for this
    /// file; the time of reading it is measured by `cargo bench -p beamsep-core --bench track`.
    #[test]
    fn a_million_rows_are_read_with_their_lines() {
        let rows = 1_000_000;
        let mut text = String::with_capacity(24 * rows);
        for i in 0..rows {
            if i % 1000 == 999 {
                text.push_str("# a comment\n");
            }
            text.push_str(&format!("{},{}\n", i as f64 * 1e-3, 0.0));
        }
        let cover = Coverage {
            from: 0.0,
            to: 999.0,
        };
        let profile = FileProfile::parse(&text, "long.csv", cover).unwrap();
        assert_eq!(profile.lines.len(), rows);
        assert_eq!(profile.lines[rows - 1], rows + rows / 1000);
        assert_eq!(profile.lines[999], 1001);
    }

    /// The bounds are those of the steepest harmonic profile the schema allows (a = 1 m, λ = 1 mm):
    /// r = 1 m, r′ = 2π/10⁻³ = 6283.2, r″ = (2π/10⁻³)² = 3.948e7 1/m.
    #[test]
    fn the_surface_bounds_are_the_steepest_harmonic_profiles() {
        let limits = surface_limits();
        assert_eq!(limits.r, 1.0);
        assert!((limits.slope - 6283.185307179586).abs() < 1e-9);
        assert!((limits.curvature - 39478417.60435743).abs() < 1e-4);
    }

    /// r beyond ±1 m is refused at its row (a row of 1e300 made the integrator fail at the first step); a step of
    /// 0.5 m over 1 mm (r′ about 500, nowhere near 6283) passes, and the same step over 1 µm is refused for its slope
    /// (5·10⁵ between rows 2 and 3, named by row 2, the nearer), a spike of 1 mm over rows 1 µm apart for its
    /// curvature (−3·10⁹ 1/m at its crest, row 3).
    #[test]
    fn a_file_surface_beyond_the_schemas_is_refused_at_its_row() {
        let err = parse("0,0\n1,0\n1.5,1e300\n2,0\n3,0\n").unwrap_err();
        assert!(
            err.to_string()
                .starts_with("dip.csv:3: r = 1e300 m: the surface may lie at most 1 m"),
            "{err}"
        );
        let err = parse("0,0\n1,-1.5\n2,0\n3,0\n").unwrap_err();
        assert!(
            err.to_string().starts_with("dip.csv:2: r = -1.5 m"),
            "{err}"
        );
        parse("0,0\n1,1\n2,-1\n3,0\n").unwrap();
        parse("0,0\n1,0\n1.001,0.5\n2,0.5\n3,0.5\n").unwrap();
        let err = parse("0,0\n1,0\n1.000001,0.5\n2,0.5\n3,0.5\n").unwrap_err();
        assert!(err.to_string().contains("slope r′ ="), "{err}");
        assert!(err.to_string().starts_with("dip.csv:2: "), "{err}");
        let err = parse("0,0\n1,0\n1.000001,0.001\n1.000002,0\n2,0\n3,0\n").unwrap_err();
        assert!(err.to_string().contains("curvature r″ ="), "{err}");
        assert!(err.to_string().starts_with("dip.csv:3: "), "{err}");
    }

    /// Points so far apart that the spline's arithmetic overflows give a message that says so and names them, never
    /// a NaN as a value.
    #[test]
    fn points_too_far_apart_to_join_are_named_not_shown_as_nan() {
        let err = parse(
            "0,0
1,0
2,0
3,0
1e308,0
",
        )
        .unwrap_err()
        .to_string();
        assert!(
            err.contains("is not a finite number: the points from x = ")
                && err.contains("1e308 m lie"),
            "{err}"
        );
        assert!(!err.contains("NaN") && !err.contains("inf"), "{err}");
    }
}
