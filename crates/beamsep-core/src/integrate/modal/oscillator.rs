//! The exact propagation of one damped linear oscillator over a step under quadratic forcing: its φ-functions,
//! and the quadratics through a step's three nodes.

/// The damped linear oscillator ẍ + b ẋ + a x = p(t), as the 2×2 system y′ = A y + (0, p) with A = [[0, 1], [−a, −b]].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Oscillator {
    /// a = ω² (1/s²) ≥ 0.
    a: f64,
    /// b = 2ζω (1/s) ≥ 0.
    b: f64,
    /// √a + b: σ times it bounds |σA| in the scaled coordinates (x, ẋ/ω).
    size_rate: f64,
    /// The smallest |λ| of A, about: √a underdamped, a/b overdamped.
    slowest: f64,
    /// ν = √|b²/4 − a|, and 1/ν (0 when ν = 0).
    nu: f64,
    inverse_nu: f64,
    /// 1/a and b/a (0 when a = 0, where the closed form is not used).
    inverse_a: f64,
    b_over_a: f64,
}

type Mat2 = [[f64; 2]; 2];

/// A function of a 2×2 matrix Z, written α I + β Z (Cayley–Hamilton: Z² = tr Z − det I, so every power series in Z
/// is of this form), for the four functions φ₀ = exp, φ₁, φ₂, φ₃ of one Z.
#[derive(Clone, Copy, Debug)]
struct Phis {
    alpha: [f64; 4],
    beta: [f64; 4],
}

/// (α₁ I + β₁ Z)(α₂ I + β₂ Z) for a Z of trace `tr` and determinant `det`.
fn product(x: (f64, f64), y: (f64, f64), tr: f64, det: f64) -> (f64, f64) {
    (
        x.0 * y.0 - x.1 * y.1 * det,
        x.0 * y.1 + x.1 * y.0 + x.1 * y.1 * tr,
    )
}

/// The exact map of an [`Oscillator`] over a time σ: y(σ) = E y(0) + c₀ v₁ + c₁ v₂ + c₂ v₃ for the forcing
/// p(s) = c₀ + c₁ s + c₂ s², with E = e^{σA} and v_j = (j − 1)! σʲ φ_j(σA) e₂ (the response to sʲ⁻¹ from rest).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Propagator {
    pub e: Mat2,
    pub v: [[f64; 2]; 3],
}

impl Propagator {
    /// The state after the propagator's σ from `y0` under p(s) = `c[0] + c[1] s + c[2] s²`.
    pub fn apply(&self, y0: [f64; 2], c: [f64; 3]) -> [f64; 2] {
        let mut y = [
            self.e[0][0] * y0[0] + self.e[0][1] * y0[1],
            self.e[1][0] * y0[0] + self.e[1][1] * y0[1],
        ];
        for (v, c) in self.v.iter().zip(c) {
            y[0] += c * v[0];
            y[1] += c * v[1];
        }
        y
    }

    /// The response from rest to the forcing of the three Lagrange nodes 0, H/2, H of a step of length H (the
    /// quadratic that is 1 at one node and 0 at the others), in that order.
    pub(super) fn lagrange(&self, h: f64) -> [[f64; 2]; 3] {
        let c = lagrange_monomials(h);
        std::array::from_fn(|j| self.apply([0.0, 0.0], c[j]))
    }
}

/// The monomial coefficients (c₀, c₁, c₂) of the quadratic through the values (1, 0, 0), (0, 1, 0), (0, 0, 1) at the
/// nodes 0, H/2, H.
pub(super) fn lagrange_monomials(h: f64) -> [[f64; 3]; 3] {
    let h2 = h * h;
    [
        [1.0, -3.0 / h, 2.0 / h2],
        [0.0, 4.0 / h, -4.0 / h2],
        [0.0, -1.0 / h, 2.0 / h2],
    ]
}

/// (c₀, c₁, c₂) of the quadratic through values p₀, p_m, p₁ at 0, H/2, H.
pub(super) fn monomials(h: f64, p: [f64; 3]) -> [f64; 3] {
    [
        p[0],
        (-3.0 * p[0] + 4.0 * p[1] - p[2]) / h,
        2.0 * (p[0] - 2.0 * p[1] + p[2]) / (h * h),
    ]
}

/// |σA| below which the φ-functions are summed as Taylor series (at most 0.5¹⁴/17! ≈ 2e-19 left out), and |σλ| above
/// which they are computed from e^{σA} in closed form.
const SERIES_RADIUS: f64 = 0.5;
const MAX_SERIES_TERMS: usize = 14;
/// 1/k! for k = 0..=MAX_SERIES_TERMS + 3.
const INVERSE_FACTORIALS: [f64; MAX_SERIES_TERMS + 4] = {
    let mut table = [1.0; MAX_SERIES_TERMS + 4];
    let mut k = 1;
    while k < table.len() {
        table[k] = table[k - 1] / k as f64;
        k += 1;
    }
    table
};

impl Oscillator {
    /// The oscillator ẍ + b ẋ + a x = p(t), a ≥ 0, b ≥ 0.
    pub fn new(a: f64, b: f64) -> Self {
        let nu = (0.25 * b * b - a).abs().sqrt();
        let (inverse_a, b_over_a) = if a > 0.0 {
            (1.0 / a, b / a)
        } else {
            (0.0, 0.0)
        };
        Oscillator {
            a,
            b,
            size_rate: a.sqrt() + b,
            slowest: if b * b > 4.0 * a { a / b } else { a.sqrt() },
            nu,
            inverse_nu: if nu > 0.0 { 1.0 / nu } else { 0.0 },
            inverse_a,
            b_over_a,
        }
    }

    /// The exact map over σ ≥ 0 ([`Propagator`]).
    ///
    /// Where |σλ| is small for every eigenvalue λ (a bound σ(√a + b) < 1/2 on σA in the scaled coordinates
    /// (x, ẋ/ω)) the φ-functions are Taylor series; where it is large for every eigenvalue, e^{σA} in closed form
    /// and φ_{j+1} = (σA)⁻¹(φ_j − I/j!), which then loses little to cancellation; in between (a damped oscillator,
    /// most of all an overdamped one whose slow eigenvalue is small) the series at σA/2ˢ doubled s times,
    /// φ_k(2Z) = 2⁻ᵏ (e^Z φ_k(Z) + Σ_{j=1..k} φ_j(Z)/(k − j)!).
    pub fn propagator(&self, sigma: f64) -> Propagator {
        let (a, b) = (self.a, self.b);
        let size = sigma * self.size_rate;
        let phi = if size < SERIES_RADIUS {
            self.series(sigma)
        } else if sigma * self.slowest >= SERIES_RADIUS {
            self.closed_form(sigma)
        } else {
            let doublings = (size / SERIES_RADIUS).log2().ceil() as i32;
            let mut small = sigma / 2f64.powi(doublings);
            let mut phi = self.series(small);
            for _ in 0..doublings {
                phi = double(&phi, -b * small, a * small * small);
                small *= 2.0;
            }
            phi
        };
        // Z = σA = [[0, σ], [−aσ, −bσ]]: α I + β Z has first column... and second column (βσ, α − βbσ).
        let column = |j: usize| {
            let (alpha, beta) = (phi.alpha[j], phi.beta[j]);
            [beta * sigma, alpha - beta * b * sigma]
        };
        let e = {
            let (alpha, beta) = (phi.alpha[0], phi.beta[0]);
            [
                [alpha, beta * sigma],
                [-a * sigma * beta, alpha - beta * b * sigma],
            ]
        };
        let scaled = |j: usize, factor: f64| {
            let c = column(j);
            [factor * c[0], factor * c[1]]
        };
        Propagator {
            e,
            v: [
                scaled(1, sigma),
                scaled(2, sigma * sigma),
                scaled(3, 2.0 * sigma * sigma * sigma),
            ],
        }
    }

    /// φ₀..φ₃(σA) by Horner's rule on φ₃'s series Σ Zⁱ/(i + 3)!, with as many terms as bring the first omitted one
    /// below 1e-18 of φ₃ (at least two, so that the nilpotent σA of a free mass is summed exactly), then
    /// φ_j = Z φ_{j+1} + I/j!.
    fn series(&self, sigma: f64) -> Phis {
        let (tr, det) = (-self.b * sigma, self.a * sigma * sigma);
        let size = sigma * self.size_rate;
        let (mut terms, mut bound) = (
            2,
            size * size * INVERSE_FACTORIALS[5] / INVERSE_FACTORIALS[3],
        );
        while bound > 1e-18 && terms < MAX_SERIES_TERMS {
            terms += 1;
            bound *= size * INVERSE_FACTORIALS[terms + 3] / INVERSE_FACTORIALS[terms + 2];
        }
        // Z (α I + β Z) + c I = (c − β det) I + (α + β tr) Z.
        let times_z_plus = |(alpha, beta): (f64, f64), c: f64| (c - beta * det, alpha + beta * tr);
        let mut phi3 = (INVERSE_FACTORIALS[terms + 3], 0.0);
        for i in (3..terms + 3).rev() {
            phi3 = times_z_plus(phi3, INVERSE_FACTORIALS[i]);
        }
        let phi2 = times_z_plus(phi3, 0.5);
        let phi1 = times_z_plus(phi2, 1.0);
        let phi0 = times_z_plus(phi1, 1.0);
        Phis {
            alpha: [phi0.0, phi1.0, phi2.0, phi3.0],
            beta: [phi0.1, phi1.1, phi2.1, phi3.1],
        }
    }

    /// e^{σA} from its eigenvalues −b/2 ± ν, written without overflow or cancellation, and φ₁..φ₃ from
    /// (σA)⁻¹ = (tr I − σA)/det.
    fn closed_form(&self, sigma: f64) -> Phis {
        let (a, b, nu) = (self.a, self.b, self.nu);
        let mu = -0.5 * b;
        // e^{σA} = c I + s (A − μ I), c = e^{μσ} cos(νσ) and s = e^{μσ} sin(νσ)/ν (cosh, sinh when overdamped).
        let (c, s) = if 0.25 * b * b < a {
            let decay = if b == 0.0 { 1.0 } else { (mu * sigma).exp() };
            let (sin, cos) = (nu * sigma).sin_cos();
            (decay * cos, decay * sin * self.inverse_nu)
        } else if nu > 0.0 {
            let slow = ((mu + nu) * sigma).exp();
            let ratio = (-2.0 * nu * sigma).exp();
            (
                0.5 * slow * (1.0 + ratio),
                -0.5 * slow * (-2.0 * nu * sigma).exp_m1() * self.inverse_nu,
            )
        } else {
            let decay = (mu * sigma).exp();
            (decay, decay * sigma)
        };
        let inverse_sigma = 1.0 / sigma;
        let mut phi = Phis {
            alpha: [c - s * mu, 0.0, 0.0, 0.0],
            beta: [s * inverse_sigma, 0.0, 0.0, 0.0],
        };
        // Z⁻¹((α − 1/j!) I + β Z) = (α − 1/j!)(tr I − Z)/det + β I, tr/det = −(b/a)/σ, 1/det = (1/a)/σ².
        let (tr_over_det, inverse_det) = (
            -self.b_over_a * inverse_sigma,
            self.inverse_a * inverse_sigma * inverse_sigma,
        );
        for (j, inverse_factorial) in [1.0, 1.0, 0.5].into_iter().enumerate() {
            let shifted = phi.alpha[j] - inverse_factorial;
            phi.alpha[j + 1] = shifted * tr_over_det + phi.beta[j];
            phi.beta[j + 1] = -shifted * inverse_det;
        }
        phi
    }
}

/// φ₀..φ₃(2Z) from φ₀..φ₃(Z), Z of trace `tr` and determinant `det`; the result written in terms of 2Z.
fn double(phi: &Phis, tr: f64, det: f64) -> Phis {
    let f = |j: usize| (phi.alpha[j], phi.beta[j]);
    let add = |x: (f64, f64), y: (f64, f64)| (x.0 + y.0, x.1 + y.1);
    let times = |x: (f64, f64), c: f64| (c * x.0, c * x.1);
    let e = f(0);
    let d0 = product(e, e, tr, det);
    let d1 = times(add(product(e, f(1), tr, det), f(1)), 0.5);
    let d2 = times(add(add(product(e, f(2), tr, det), f(1)), f(2)), 0.25);
    let d3 = times(
        add(
            add(product(e, f(3), tr, det), times(f(1), 0.5)),
            add(f(2), f(3)),
        ),
        0.125,
    );
    // α I + β Z = α I + (β/2)(2Z).
    Phis {
        alpha: [d0.0, d1.0, d2.0, d3.0],
        beta: [0.5 * d0.1, 0.5 * d1.1, 0.5 * d2.1, 0.5 * d3.1],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The closed-form solution of ẍ + bẋ + ax = c₀ + c₁t + c₂t² from (x₀, ẋ₀), derived independently: the quadratic
    /// particular solution P(t) = A + Bt + Ct² (aC = c₂, aB + 2bC = c₁, aA + bB + 2C = c₀) plus the homogeneous
    /// solution from the eigenvalues λ = −b/2 ± √(b²/4 − a), under- or overdamped. Also the size of P's terms, which
    /// cancel against the homogeneous part for short t: the closed form's own rounding error is about 1e-16 of it.
    fn closed_form(a: f64, b: f64, y0: [f64; 2], c: [f64; 3], t: f64) -> ([f64; 2], f64) {
        let cc = c[2] / a;
        let bb = (c[1] - 2.0 * b * cc) / a;
        let aa = (c[0] - b * bb - 2.0 * cc) / a;
        let (x0, v0) = (y0[0] - aa, y0[1] - bb);
        let disc = 0.25 * b * b - a;
        let (x, v) = if disc < 0.0 {
            let (mu, nu) = (-0.5 * b, (-disc).sqrt());
            let (p, q) = (x0, (v0 - mu * x0) / nu);
            let (sin, cos) = (nu * t).sin_cos();
            let decay = (mu * t).exp();
            let x = decay * (p * cos + q * sin);
            let v = mu * x + decay * nu * (-p * sin + q * cos);
            (x, v)
        } else {
            let (l1, l2) = (-0.5 * b + disc.sqrt(), -0.5 * b - disc.sqrt());
            let p = (v0 - l2 * x0) / (l1 - l2);
            let q = x0 - p;
            let (e1, e2) = ((l1 * t).exp(), (l2 * t).exp());
            (p * e1 + q * e2, p * l1 * e1 + q * l2 * e2)
        };
        let terms = aa.abs() + (bb * t).abs() + (cc * t * t).abs();
        ([x + aa + bb * t + cc * t * t, v + bb + 2.0 * cc * t], terms)
    }

    /// A single damped mode under linear and quadratic forcing against its closed form, over steps that take each
    /// path of [`Oscillator::propagator`] (series, doubling, closed form): undamped, damped and overdamped, σω from
    /// 1e-3 to 300. The forcing is scaled so that the response is of order 1; agreement to 1e-12 of it (plus the
    /// reference's own cancellation at short steps).
    #[test]
    fn a_damped_mode_under_polynomial_forcing_matches_its_closed_form() {
        let omega: f64 = 700.0;
        for zeta in [0.0, 0.05, 0.6, 3.0] {
            let osc = Oscillator::new(omega * omega, 2.0 * zeta * omega);
            for sigma_omega in [1e-3, 0.1, 0.45, 0.7, 2.0, 30.0, 300.0] {
                let sigma = sigma_omega / omega;
                let p = osc.propagator(sigma);
                let a = osc.a;
                for c in [
                    [a, 0.0, 0.0],
                    [0.3 * a, -0.8 * a / sigma, 0.0],
                    [0.2 * a, 0.5 * a / sigma, -0.7 * a / (sigma * sigma)],
                ] {
                    let y0 = [0.4, -0.9 * omega];
                    let got = p.apply(y0, c);
                    let (expected, terms) = closed_form(a, osc.b, y0, c, sigma);
                    let error =
                        ((got[0] - expected[0]).abs()).max((got[1] - expected[1]).abs() / omega);
                    let size = expected[0].abs().max(expected[1].abs() / omega).max(1.0);
                    assert!(
                        error < 1e-12 * size + 1e-15 * terms,
                        "ζ {zeta}, σω {sigma_omega}, c {c:?}: {got:?} vs {expected:?}"
                    );
                }
            }
        }
    }

    /// A free mass (a = b = 0) under quadratic forcing: x = x₀ + v₀t + c₀t²/2 + c₁t³/6 + c₂t⁴/12, exactly.
    #[test]
    fn a_free_mass_is_propagated_exactly() {
        let osc = Oscillator::new(0.0, 0.0);
        for t in [1e-4, 0.3, 20.0] {
            let (x0, v0, c) = (0.2, -1.5, [-9.81, 3.0, -0.5]);
            let y = osc.propagator(t).apply([x0, v0], c);
            let x =
                x0 + v0 * t + c[0] * t * t / 2.0 + c[1] * t.powi(3) / 6.0 + c[2] * t.powi(4) / 12.0;
            let v = v0 + c[0] * t + c[1] * t * t / 2.0 + c[2] * t.powi(3) / 3.0;
            assert!(
                (y[0] - x).abs() <= 1e-14 * x.abs().max(1.0),
                "{t}: {y:?} vs {x}"
            );
            assert!(
                (y[1] - v).abs() <= 1e-14 * v.abs().max(1.0),
                "{t}: {y:?} vs {v}"
            );
        }
    }
}
