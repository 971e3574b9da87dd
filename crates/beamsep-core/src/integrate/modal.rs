//! Exact modal propagation with implicit point coupling, for a beam under point forces that are functions of the state
//! and not of its accelerations (weak coupling): compliant (Hertz) contacts, the spring and damper of a one-mass sprung
//! oscillator (m_u = 0) in contact, moving constant forces. A rigid contact with an unsprung mass is not of this kind:
//! its force holds q̈ (docs/model.md "The contact force").
//!
//! Each mode is a damped linear oscillator q̈ₙ + 2ζₙωₙq̇ₙ + ωₙ²qₙ = gₙ(t) driven by the contact forces through
//! gₙ = −Σₖ ψₙ(xₖ(t)) fₖ(t)/(ρAL), and each wheel's vehicle part (sprung and unsprung mass, spring and damper) is
//! linear given its contact force. Over a step of length H each gₙ and each fₖ is replaced by the quadratic through
//! its values at t₀, t₀ + H/2 and t₀ + H, and every oscillator is then advanced *exactly* with the φ-functions of its
//! 2×2 matrix ([`Oscillator::propagator`]). The forces at the two new nodes are unknown: every state at those nodes is
//! affine in them, so the compressions δₖ and their rates are too, and f = F(δ, δ̇) is solved there by Newton on a
//! 2K-vector for K wheels (the 3-point Lobatto collocation of the coupling: 4th order at the step's ends). Nothing
//! explicit touches ωₙ: the step is set by the contact and vehicle dynamics and by the load's passage over the mode
//! shapes, through the error control.
//!
//! Why implicit: with the force held explicitly, the modes that a long step makes quasi-static feed their static
//! compliance back into δ with loop gain k_lin Σ ψₙ²/(ρAL ωₙ²) over those modes, above 1 on the default beam for
//! steps of 1 ms or more (docs/model.md "Hertz contact").
//!
//! Step control is by step doubling: one step of H against two of H/2, whose difference over 2⁴ − 1 estimates the
//! error of the two half steps, which are kept. The dense output over an accepted step is the exact solution of the
//! two half steps' interpolated forcing at any instant, so events are located on it as on any Runge–Kutta step.

use nalgebra::DVector;

use super::{DenseOutput, IntegratorError, OdeSystem, Stats, Stepper, Tolerances};
use crate::vehicle::WheelVehicle;

/// What the stepper needs to know of the beam, the wheels and the contact law. The modal part of the state is
/// (q₀..q_{N−1}, q̇₀..q̇_{N−1}) at `[0, 2N)`.
pub trait ModalSystem {
    /// ωₙ² (1/s²), one per mode.
    fn omega_sq(&self) -> &[f64];
    /// 2ζₙωₙ (1/s), one per mode.
    fn two_zeta_omega(&self) -> &[f64];
    /// The modal mass ρAL (kg) of the normalisation ∫ψₙ² dx = L.
    fn modal_mass(&self) -> f64;
    /// The wheels, each with its vehicle part.
    fn wheels(&self) -> &[WheelVehicle];
    /// Called at every (re)start at t: the wheels' places hold from here to the next restart (a wheel entering or
    /// leaving the beam restarts the stepper). Sets `held[k]` for each wheel whose contact mass is held where it is
    /// until then (u fixed, its rate taken as 0; a sprung mass still moves on its spring over it), as on rigid
    /// level ground off the beam or for a moving force.
    fn restart(&mut self, t: f64, held: &mut [bool]);
    /// ψₙ and ψₙ′ (1/m) at the contact point of wheel `wheel` at time t (0 where the wheel is off the beam), and the
    /// height (m) and rate (m/s) of the running surface there beyond the beam's Σψₙqₙ: the track profile r and ẋr′.
    fn shapes(&mut self, wheel: usize, t: f64, psi: &mut [f64], dpsi: &mut [f64]) -> [f64; 2];
    /// ẋ (m/s) of wheel `wheel` at t.
    fn wheel_velocity(&self, wheel: usize, t: f64) -> f64;
    /// The contact force (N, compressive positive) at compression δ = w + r − u and rate δ̇ and its partial
    /// derivatives (∂f/∂δ, ∂f/∂δ̇).
    fn contact_force(&self, wheel: usize, compression: f64, rate: f64) -> (f64, f64, f64);
}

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
    /// The state after the propagator's σ from `y0` under p(s) = c[0] + c[1] s + c[2] s².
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
    fn lagrange(&self, h: f64) -> [[f64; 2]; 3] {
        let c = lagrange_monomials(h);
        std::array::from_fn(|j| self.apply([0.0, 0.0], c[j]))
    }
}

/// The monomial coefficients (c₀, c₁, c₂) of the quadratic through the values (1, 0, 0), (0, 1, 0), (0, 0, 1) at the
/// nodes 0, H/2, H.
fn lagrange_monomials(h: f64) -> [[f64; 3]; 3] {
    let h2 = h * h;
    [
        [1.0, -3.0 / h, 2.0 / h2],
        [0.0, 4.0 / h, -4.0 / h2],
        [0.0, -1.0 / h, 2.0 / h2],
    ]
}

/// (c₀, c₁, c₂) of the quadratic through values p₀, p_m, p₁ at 0, H/2, H.
fn monomials(h: f64, p: [f64; 3]) -> [f64; 3] {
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

/// The centre-of-mass and relative coordinates of a wheel's two masses, in which its vehicle part is two
/// independent oscillators: Z = (m_s z + m_c u)/(m_s + m_c) with Z̈ = f/(m_s + m_c) − g, and r = z − u with
/// r̈ + (c/m_r) ṙ + (k/m_r) r = −f/m_c, 1/m_r = 1/m_s + 1/m_c. Without a sprung mass Z = u and r is not used. With the
/// contact mass held, r̈ + (c/m_s) ṙ + (k/m_s) r = −g.
#[derive(Clone, Copy, Debug)]
struct WheelModes {
    total: f64,
    centre: Oscillator,
    relative: Oscillator,
    held_relative: Oscillator,
}

impl WheelModes {
    fn new(v: &WheelVehicle) -> Self {
        let (relative, held_relative) = match v.sprung {
            Some(s) => {
                let inverse_reduced = 1.0 / s.mass + 1.0 / v.contact_mass;
                (
                    Oscillator::new(s.stiffness * inverse_reduced, s.damping * inverse_reduced),
                    Oscillator::new(s.stiffness / s.mass, s.damping / s.mass),
                )
            }
            None => (Oscillator::new(0.0, 0.0), Oscillator::new(0.0, 0.0)),
        };
        WheelModes {
            total: v.contact_mass + v.sprung.map_or(0.0, |s| s.mass),
            centre: Oscillator::new(0.0, 0.0),
            relative,
            held_relative,
        }
    }
}

/// A wheel's masses at an instant: the contact mass's (u, u̇) and the sprung mass's (z, ż) if there is one.
#[derive(Clone, Copy, Debug)]
struct WheelState {
    contact: [f64; 2],
    sprung: Option<[f64; 2]>,
}

/// One piece of the solution: from (t0, y0) over h with the modal forcing gₙ(s) = Σ cₙⱼ sʲ and the wheel forces
/// fₖ(s) = Σ dₖⱼ sʲ (s = t − t0).
#[derive(Clone, Debug)]
struct Piece {
    t0: f64,
    h: f64,
    y0: DVector<f64>,
    modal: Vec<[f64; 3]>,
    wheel: Vec<[f64; 3]>,
    /// The forces at the piece's end (N).
    f1: Vec<f64>,
}

impl Piece {
    fn new(dimension: usize, modes: usize, wheels: usize) -> Self {
        Piece {
            t0: 0.0,
            h: 0.0,
            y0: DVector::zeros(dimension),
            modal: vec![[0.0; 3]; modes],
            wheel: vec![[0.0; 3]; wheels],
            f1: vec![0.0; wheels],
        }
    }
}

/// The oscillators and the wheels, fixed for a run, and which wheels are held, set at each restart.
#[derive(Clone, Debug)]
struct Plant {
    modes: Vec<Oscillator>,
    wheels: Vec<WheelVehicle>,
    wheel_modes: Vec<WheelModes>,
    /// Which wheels' contact masses are held, since the last restart ([`ModalSystem::restart`]).
    held: Vec<bool>,
    modal_mass: f64,
}

impl Plant {
    /// The state at t0 + σ of a piece, into `out`.
    fn evaluate(&self, piece: &Piece, sigma: f64, out: &mut DVector<f64>) {
        self.evaluate_with(piece, sigma, |i| self.modes[i].propagator(sigma), out);
    }

    /// [`Plant::evaluate`] with mode i's propagator over σ from `propagator(i)`.
    fn evaluate_with(
        &self,
        piece: &Piece,
        sigma: f64,
        propagator: impl Fn(usize) -> Propagator,
        out: &mut DVector<f64>,
    ) {
        let n = self.modes.len();
        out.copy_from(&piece.y0);
        for i in 0..n {
            let p = propagator(i);
            let y = p.apply([piece.y0[i], piece.y0[n + i]], piece.modal[i]);
            out[i] = y[0];
            out[n + i] = y[1];
        }
        for (k, v) in self.wheels.iter().enumerate() {
            let state = self.wheel_state(k, &piece.y0, piece.wheel[k], sigma);
            out[v.contact_slot] = state.contact[0];
            out[v.contact_slot + 1] = state.contact[1];
            if let (Some(s), Some(z)) = (v.sprung, state.sprung) {
                out[s.slot] = z[0];
                out[s.slot + 1] = z[1];
            }
        }
    }

    /// Wheel k's masses at σ from their state in `y0` under the force f(s) = Σ fⱼ sʲ.
    fn wheel_state(&self, k: usize, y0: &DVector<f64>, f: [f64; 3], sigma: f64) -> WheelState {
        let v = &self.wheels[k];
        let m = &self.wheel_modes[k];
        let c = v.contact_slot;
        let (u, ud) = (y0[c], y0[c + 1]);
        if self.held[k] {
            // The contact mass stays; a sprung mass swings over it, ż − u̇ = ż (Dynamics: u̇ = 0 where u is held).
            let sprung = v.sprung.map(|s| {
                let rel = m
                    .held_relative
                    .propagator(sigma)
                    .apply([y0[s.slot] - u, y0[s.slot + 1]], [-v.gravity, 0.0, 0.0]);
                [u + rel[0], rel[1]]
            });
            return WheelState {
                contact: [u, ud],
                sprung,
            };
        }
        let centre_force = [f[0] / m.total - v.gravity, f[1] / m.total, f[2] / m.total];
        match v.sprung {
            Some(s) => {
                let (ms, mc) = (s.mass, v.contact_mass);
                let (z, zd) = (y0[s.slot], y0[s.slot + 1]);
                let centre0 = [(ms * z + mc * u) / m.total, (ms * zd + mc * ud) / m.total];
                let centre = m.centre.propagator(sigma).apply(centre0, centre_force);
                let rel_force = [-f[0] / mc, -f[1] / mc, -f[2] / mc];
                let rel = m
                    .relative
                    .propagator(sigma)
                    .apply([z - u, zd - ud], rel_force);
                WheelState {
                    contact: [
                        centre[0] - ms / m.total * rel[0],
                        centre[1] - ms / m.total * rel[1],
                    ],
                    sprung: Some([
                        centre[0] + mc / m.total * rel[0],
                        centre[1] + mc / m.total * rel[1],
                    ]),
                }
            }
            None => WheelState {
                contact: m.centre.propagator(sigma).apply([u, ud], centre_force),
                sprung: None,
            },
        }
    }

    /// The response of wheel k's (u, u̇) at σ to a unit force at each Lagrange node of a piece of length h, from rest
    /// (none where the contact mass is held).
    fn wheel_lagrange(&self, k: usize, sigma: f64, h: f64) -> [[f64; 2]; 3] {
        if self.held[k] {
            return [[0.0; 2]; 3];
        }
        let v = &self.wheels[k];
        let m = &self.wheel_modes[k];
        let centre = m.centre.propagator(sigma).lagrange(h);
        match v.sprung {
            Some(s) => {
                let rel = m.relative.propagator(sigma).lagrange(h);
                let share = s.mass / m.total;
                std::array::from_fn(|j| {
                    [
                        centre[j][0] / m.total + share * rel[j][0] / v.contact_mass,
                        centre[j][1] / m.total + share * rel[j][1] / v.contact_mass,
                    ]
                })
            }
            None => std::array::from_fn(|j| [centre[j][0] / m.total, centre[j][1] / m.total]),
        }
    }
}

/// The most Newton iterations for the forces of one piece before the step is retried shorter.
const NEWTON_ITERATIONS: usize = 30;
/// Newton stops when no force changes by more than this fraction of the wheel's static load (m_s + m_u) g.
const NEWTON_TOLERANCE: f64 = 1e-12;
/// Step doubling: the half steps' error is their difference from the full step over 2⁴ − 1.
const RICHARDSON: f64 = 15.0;
const SAFETY: f64 = 0.9;
const MAX_GROWTH: f64 = 4.0;
const MIN_SHRINK: f64 = 0.2;

/// Work space of one piece's solve.
#[derive(Clone, Debug)]
struct Solve {
    /// ψ, ψ′ of every wheel at the piece's three nodes, wheel-major: [node][wheel] → N values.
    psi: [Vec<Vec<f64>>; 3],
    dpsi: [Vec<Vec<f64>>; 3],
    /// The running surface's height and rate under every wheel at the three nodes ([`ModalSystem::shapes`]).
    surface: [Vec<[f64; 2]>; 3],
    /// Each mode's state at the two new nodes from y0 and the known force at t0 only.
    free: [Vec<[f64; 2]>; 2],
    /// Each mode's Lagrange responses at the two new nodes: [node of evaluation][mode] → [forcing node][q, q̇].
    responses: [Vec<[[f64; 2]; 3]>; 2],
    /// δ and δ̇ as affine functions of the unknowns X = (f at the midpoint, f at the end) per wheel: value = free +
    /// matrix · X, rows (node, wheel).
    delta_free: Vec<f64>,
    rate_free: Vec<f64>,
    delta_matrix: Vec<f64>,
    rate_matrix: Vec<f64>,
    jacobian: Vec<f64>,
    x: Vec<f64>,
    residual: Vec<f64>,
    scratch: DVector<f64>,
}

/// Solves the dense system `a` (row-major, n × n) x = `b` in place by Gaussian elimination with partial pivoting;
/// false if it is singular.
fn solve_in_place(a: &mut [f64], b: &mut [f64], n: usize) -> bool {
    for col in 0..n {
        let pivot = (col..n)
            .max_by(|&i, &j| a[i * n + col].abs().total_cmp(&a[j * n + col].abs()))
            .expect("non-empty");
        if a[pivot * n + col] == 0.0 || !a[pivot * n + col].is_finite() {
            return false;
        }
        if pivot != col {
            for j in 0..n {
                a.swap(col * n + j, pivot * n + j);
            }
            b.swap(col, pivot);
        }
        for row in col + 1..n {
            let factor = a[row * n + col] / a[col * n + col];
            for j in col..n {
                a[row * n + j] -= factor * a[col * n + j];
            }
            b[row] -= factor * b[col];
        }
    }
    for row in (0..n).rev() {
        let mut s = b[row];
        for j in row + 1..n {
            s -= a[row * n + j] * b[j];
        }
        b[row] = s / a[row * n + row];
    }
    true
}

/// The stepper: exact modal propagation with the forces solved implicitly at the Lobatto nodes of each half step.
pub struct Modal<S: ModalSystem> {
    system: S,
    plant: Plant,
    tolerances: Tolerances,
    max_step: f64,
    t: f64,
    y: DVector<f64>,
    /// The contact forces at t (N).
    f: Vec<f64>,
    h: Option<f64>,
    stats: Stats,
    /// The accepted step: its two half steps; and the full step of the doubling, compared with them.
    halves: [Piece; 2],
    full: Piece,
    /// Each mode's propagators over a quarter, a half and the whole of the step being tried.
    propagators: Vec<[Propagator; 3]>,
    solve: Solve,
    y_full: DVector<f64>,
}

/// Where [`Modal::piece`] puts its result.
#[derive(Clone, Copy)]
enum Target {
    Full,
    Half(usize),
}

/// The dense output of one accepted step of [`Modal`]: its two half steps.
pub struct ModalDense<'a> {
    t1: f64,
    plant: &'a Plant,
    halves: &'a [Piece; 2],
}

impl DenseOutput for ModalDense<'_> {
    fn t0(&self) -> f64 {
        self.halves[0].t0
    }

    fn t1(&self) -> f64 {
        self.t1
    }

    fn interpolate(&self, t: f64, out: &mut DVector<f64>) {
        let piece = if t < self.halves[1].t0 {
            &self.halves[0]
        } else {
            &self.halves[1]
        };
        self.plant.evaluate(piece, t - piece.t0, out);
    }
}

impl<S: ModalSystem> Modal<S> {
    /// A stepper for `system` with state dimension `dimension`, steps at most `max_step` (s) long.
    pub fn new(system: S, dimension: usize, tolerances: Tolerances, max_step: f64) -> Self {
        let modes: Vec<Oscillator> = system
            .omega_sq()
            .iter()
            .zip(system.two_zeta_omega())
            .map(|(&a, &b)| Oscillator::new(a, b))
            .collect();
        let wheels = system.wheels().to_vec();
        let (n, k) = (modes.len(), wheels.len());
        let plant = Plant {
            wheel_modes: wheels.iter().map(WheelModes::new).collect(),
            held: vec![false; wheels.len()],
            modal_mass: system.modal_mass(),
            modes,
            wheels,
        };
        let nodes = || std::array::from_fn(|_| vec![vec![0.0; n]; k]);
        let unknowns = 2 * k;
        Modal {
            system,
            plant,
            tolerances,
            max_step,
            t: 0.0,
            y: DVector::zeros(dimension),
            f: vec![0.0; k],
            h: None,
            stats: Stats::default(),
            halves: std::array::from_fn(|_| Piece::new(dimension, n, k)),
            full: Piece::new(dimension, n, k),
            propagators: vec![
                [Propagator {
                    e: [[0.0; 2]; 2],
                    v: [[0.0; 2]; 3],
                }; 3];
                n
            ],
            solve: Solve {
                psi: nodes(),
                dpsi: nodes(),
                surface: std::array::from_fn(|_| vec![[0.0; 2]; k]),
                free: std::array::from_fn(|_| vec![[0.0; 2]; n]),
                responses: std::array::from_fn(|_| vec![[[0.0; 2]; 3]; n]),
                delta_free: vec![0.0; unknowns],
                rate_free: vec![0.0; unknowns],
                delta_matrix: vec![0.0; unknowns * unknowns],
                rate_matrix: vec![0.0; unknowns * unknowns],
                jacobian: vec![0.0; unknowns * unknowns],
                x: vec![0.0; unknowns],
                residual: vec![0.0; unknowns],
                scratch: DVector::zeros(dimension),
            },
            y_full: DVector::zeros(dimension),
        }
    }

    /// The system the stepper integrates.
    pub fn system(&self) -> &S {
        &self.system
    }

    /// (Re)starts at (t, y): the wheels' places are asked of the system ([`ModalSystem::restart`]), and the contact
    /// forces there follow from the state.
    pub fn restart(&mut self, t: f64, y: &DVector<f64>) {
        self.t = t;
        self.y.copy_from(y);
        self.system.restart(t, &mut self.plant.held);
        for k in 0..self.plant.wheels.len() {
            self.f[k] = self.force_at(k, t, y, 0).2;
        }
    }

    /// The compression and its rate of wheel k at (t, y), with ψ, ψ′ evaluated into node slot `node`; and the force.
    fn force_at(&mut self, k: usize, t: f64, y: &DVector<f64>, node: usize) -> (f64, f64, f64) {
        let n = self.plant.modes.len();
        let (psi, dpsi) = (&mut self.solve.psi[node][k], &mut self.solve.dpsi[node][k]);
        let [mut w, mut wd] = self.system.shapes(k, t, psi, dpsi);
        self.solve.surface[node][k] = [w, wd];
        let xd = self.system.wheel_velocity(k, t);
        for i in 0..n {
            w += psi[i] * y[i];
            wd += psi[i] * y[n + i] + xd * dpsi[i] * y[i];
        }
        let c = self.plant.wheels[k].contact_slot;
        let (delta, rate) = (w - y[c], wd - y[c + 1]);
        let f = self.system.contact_force(k, delta, rate).0;
        self.stats.rhs_evaluations += 1;
        (delta, rate, f)
    }

    /// One piece from (t0, y0) with forces f0 over h, into `piece`; false if Newton did not converge.
    fn piece(&mut self, t0: f64, y0: &DVector<f64>, f0: &[f64], h: f64, target: Target) -> bool {
        // The propagators over h/2 and h in the cache of h_step/4, h_step/2, h_step.
        let first = match target {
            Target::Full => 1,
            Target::Half(_) => 0,
        };
        let (n, kk) = (self.plant.modes.len(), self.plant.wheels.len());
        let m = kk * 2;
        let beam_mass = self.plant.modal_mass;
        let times = [t0, t0 + 0.5 * h, t0 + h];
        for (node, &t) in times.iter().enumerate() {
            for k in 0..kk {
                let (psi, dpsi) = (&mut self.solve.psi[node][k], &mut self.solve.dpsi[node][k]);
                self.solve.surface[node][k] = self.system.shapes(k, t, psi, dpsi);
            }
        }
        let lagrange = lagrange_monomials(h);
        // Each mode at the midpoint and the end: free response (y0 and the force at t0) and the Lagrange responses.
        for i in 0..n {
            let g0: f64 = (0..kk)
                .map(|k| -self.solve.psi[0][k][i] * f0[k] / beam_mass)
                .sum();
            for slot in 0..2 {
                let p = self.propagators[i][first + slot];
                let responses: [[f64; 2]; 3] =
                    std::array::from_fn(|j| p.apply([0.0, 0.0], lagrange[j]));
                let free = p.apply([y0[i], y0[n + i]], [0.0; 3]);
                self.solve.free[slot][i] = [
                    free[0] + g0 * responses[0][0],
                    free[1] + g0 * responses[0][1],
                ];
                self.solve.responses[slot][i] = responses;
            }
        }
        // δ, δ̇ at (node, wheel) as affine functions of X = (f_m[0..K], f_1[0..K]).
        self.solve.delta_matrix.fill(0.0);
        self.solve.rate_matrix.fill(0.0);
        for slot in 0..2 {
            let node = slot + 1;
            let t = times[node];
            let sigma = t - t0;
            for (k, &f0k) in f0.iter().enumerate() {
                let row = slot * kk + k;
                let xd = self.system.wheel_velocity(k, t);
                let (psi, dpsi) = (&self.solve.psi[node][k], &self.solve.dpsi[node][k]);
                let [mut w, mut wd] = self.solve.surface[node][k];
                for i in 0..n {
                    let [q, qd] = self.solve.free[slot][i];
                    w += psi[i] * q;
                    wd += psi[i] * qd + xd * dpsi[i] * q;
                }
                // The wheel's own (u, u̇) from y0 and f0 alone, then its response to the unknown forces.
                let c = monomials(h, [f0k, 0.0, 0.0]);
                let [u, ud] = self.plant.wheel_state(k, y0, c, sigma).contact;
                self.solve.delta_free[row] = w - u;
                self.solve.rate_free[row] = wd - ud;
                let own = self.plant.wheel_lagrange(k, sigma, h);
                for (unknown_slot, lagrange_node) in [(0, 1), (1, 2)] {
                    for j in 0..kk {
                        let col = unknown_slot * kk + j;
                        let psi_j = &self.solve.psi[lagrange_node][j];
                        let (mut dw, mut dwd) = (0.0, 0.0);
                        for i in 0..n {
                            let r = self.solve.responses[slot][i][lagrange_node];
                            let g = -psi_j[i] / beam_mass;
                            dw += psi[i] * r[0] * g;
                            dwd += (psi[i] * r[1] + xd * dpsi[i] * r[0]) * g;
                        }
                        if j == k {
                            dw -= own[lagrange_node][0];
                            dwd -= own[lagrange_node][1];
                        }
                        self.solve.delta_matrix[row * m + col] = dw;
                        self.solve.rate_matrix[row * m + col] = dwd;
                    }
                }
            }
        }
        // Newton on X − F(δ(X), δ̇(X)) = 0, from the forces at t0.
        self.solve.x[..kk].copy_from_slice(f0);
        self.solve.x[kk..].copy_from_slice(f0);
        let mut converged = false;
        for _ in 0..NEWTON_ITERATIONS {
            let s = &mut self.solve;
            for row in 0..m {
                let k = row % kk;
                let mut delta = s.delta_free[row];
                let mut rate = s.rate_free[row];
                for col in 0..m {
                    delta += s.delta_matrix[row * m + col] * s.x[col];
                    rate += s.rate_matrix[row * m + col] * s.x[col];
                }
                let (f, df_ddelta, df_drate) = self.system.contact_force(k, delta, rate);
                self.stats.rhs_evaluations += 1;
                s.residual[row] = f - s.x[row];
                for col in 0..m {
                    s.jacobian[row * m + col] = df_ddelta * s.delta_matrix[row * m + col]
                        + df_drate * s.rate_matrix[row * m + col]
                        - if row == col { 1.0 } else { 0.0 };
                }
            }
            // J ΔX = −R with J = ∂F/∂X − I, R = F − X: ΔX solves (I − ∂F/∂X) ΔX = R.
            for v in s.jacobian.iter_mut() {
                *v = -*v;
            }
            if !solve_in_place(&mut s.jacobian, &mut s.residual, m) {
                return false;
            }
            let mut worst = 0.0_f64;
            for row in 0..m {
                let k = row % kk;
                let load = self.plant.wheels[k].weight();
                s.x[row] += s.residual[row];
                worst = worst.max(s.residual[row].abs() / load);
            }
            if !worst.is_finite() {
                return false;
            }
            if worst <= NEWTON_TOLERANCE {
                converged = true;
                break;
            }
        }
        if !converged {
            return false;
        }
        let piece = match target {
            Target::Full => &mut self.full,
            Target::Half(j) => &mut self.halves[j],
        };
        piece.t0 = t0;
        piece.h = h;
        piece.y0.copy_from(y0);
        for i in 0..n {
            let g = |node: usize, f: &dyn Fn(usize) -> f64| -> f64 {
                (0..kk)
                    .map(|k| -self.solve.psi[node][k][i] * f(k) / beam_mass)
                    .sum()
            };
            let values = [
                g(0, &|k| f0[k]),
                g(1, &|k| self.solve.x[k]),
                g(2, &|k| self.solve.x[kk + k]),
            ];
            piece.modal[i] = monomials(h, values);
        }
        for (k, &f0k) in f0.iter().enumerate() {
            piece.wheel[k] = monomials(h, [f0k, self.solve.x[k], self.solve.x[kk + k]]);
            piece.f1[k] = self.solve.x[kk + k];
        }
        true
    }

    /// One accepted step, at most to `t_max`: the full step and its two halves, retried shorter until their
    /// difference meets the tolerances.
    fn advance(&mut self, t_max: f64) -> Result<(), IntegratorError> {
        let y0 = std::mem::replace(&mut self.y, DVector::zeros(0));
        let f0 = std::mem::take(&mut self.f);
        let result = self.advance_from(&y0, &f0, t_max);
        self.y = y0;
        self.f = f0;
        let end = result?;
        self.y.copy_from(&self.y_full);
        self.f.copy_from_slice(&self.halves[1].f1);
        self.t = end;
        Ok(())
    }

    /// Tries steps from (t, y0, f0) until one is accepted; leaves the accepted end state in `y_full` and returns the
    /// end time (t_max exactly for a step that reaches it).
    fn advance_from(
        &mut self,
        y0: &DVector<f64>,
        f0: &[f64],
        t_max: f64,
    ) -> Result<f64, IntegratorError> {
        let t0 = self.t;
        let mut h = self.h.unwrap_or(self.max_step).min(self.max_step);
        if t_max - t0 <= 16.0 * f64::EPSILON * t0.abs() {
            // Closer to t_max than rounding resolves (an event just before it): the state stays as it is.
            let remaining = (t_max - t0).max(0.0);
            for (j, half) in self.halves.iter_mut().enumerate() {
                half.t0 = t0 + 0.5 * remaining * j as f64;
                half.h = 0.5 * remaining;
                half.y0.copy_from(y0);
                half.modal.fill([0.0; 3]);
                for (k, w) in half.wheel.iter_mut().enumerate() {
                    *w = [f0[k], 0.0, 0.0];
                }
                half.f1.copy_from_slice(f0);
            }
            self.y_full.copy_from(y0);
            self.stats.accepted += 1;
            return Ok(t_max);
        }
        loop {
            let remaining = t_max - t0;
            let last = h >= remaining * (1.0 - 1e-12);
            if last {
                h = remaining;
            }
            if h <= 16.0 * f64::EPSILON * t0.abs().max(remaining) {
                return Err(IntegratorError::StepSizeUnderflow { t: t0, h });
            }
            for (osc, cache) in self.plant.modes.iter().zip(&mut self.propagators) {
                *cache = [0.25, 0.5, 1.0].map(|fraction| osc.propagator(fraction * h));
            }
            if !self.piece(t0, y0, f0, h, Target::Full)
                || !self.piece(t0, y0, f0, 0.5 * h, Target::Half(0))
            {
                self.stats.rejected += 1;
                h *= 0.25;
                continue;
            }
            let mut middle = std::mem::replace(&mut self.solve.scratch, DVector::zeros(0));
            let cache = &self.propagators;
            self.plant
                .evaluate_with(&self.halves[0], 0.5 * h, |i| cache[i][1], &mut middle);
            // The first half's end forces, lent to the second half's solve (which writes only the second half).
            let f_middle = std::mem::take(&mut self.halves[0].f1);
            let solved = self.piece(t0 + 0.5 * h, &middle, &f_middle, 0.5 * h, Target::Half(1));
            self.halves[0].f1 = f_middle;
            self.solve.scratch = middle;
            if !solved {
                self.stats.rejected += 1;
                h *= 0.25;
                continue;
            }
            // y_full holds the full step's end, then the two halves' end.
            let cache = &self.propagators;
            self.plant
                .evaluate_with(&self.full, h, |i| cache[i][2], &mut self.y_full);
            let mut end = std::mem::replace(&mut self.solve.scratch, DVector::zeros(0));
            self.plant
                .evaluate_with(&self.halves[1], 0.5 * h, |i| cache[i][1], &mut end);
            let tol = self.tolerances;
            let mut sum_sq = 0.0;
            for i in 0..end.len() {
                let scale = tol.atol + tol.rtol * y0[i].abs().max(end[i].abs());
                sum_sq += ((end[i] - self.y_full[i]) / (RICHARDSON * scale)).powi(2);
            }
            self.y_full.copy_from(&end);
            self.solve.scratch = end;
            let error = (sum_sq / self.y_full.len() as f64).sqrt();
            if !error.is_finite() {
                return Err(IntegratorError::NonFinite { t: t0 });
            }
            let factor = (SAFETY * error.powf(-0.2)).clamp(MIN_SHRINK, MAX_GROWTH);
            if error <= 1.0 {
                self.stats.accepted += 1;
                // The last step to t_max may be short: keep the step size it would have had.
                let next = h * factor;
                self.h = Some(if last {
                    next.max(self.h.unwrap_or(0.0))
                } else {
                    next
                });
                return Ok(if last { t_max } else { t0 + h });
            }
            self.stats.rejected += 1;
            h *= factor.min(1.0);
        }
    }
}

impl<S: ModalSystem> Stepper for Modal<S> {
    type Dense<'a>
        = ModalDense<'a>
    where
        Self: 'a;

    /// Restarts at (t, y); the ODE system is not used: the stepper integrates its own [`ModalSystem`].
    fn reset<O: OdeSystem>(&mut self, _system: &mut O, t: f64, y: &DVector<f64>) {
        self.restart(t, y);
    }

    fn step<O: OdeSystem>(
        &mut self,
        _system: &mut O,
        t_max: f64,
    ) -> Result<ModalDense<'_>, IntegratorError> {
        self.advance(t_max)?;
        Ok(ModalDense {
            t1: self.t,
            plant: &self.plant,
            halves: &self.halves,
        })
    }

    fn t(&self) -> f64 {
        self.t
    }

    fn y(&self) -> &DVector<f64> {
        &self.y
    }

    fn stats(&self) -> Stats {
        self.stats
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

    /// The Newton solve's linear algebra.
    #[test]
    fn gaussian_elimination_solves_with_pivoting() {
        let mut a = vec![0.0, 2.0, 1.0, 1.0, 1.0, 0.0, 3.0, 0.0, 1.0];
        let x = [1.0, -2.0, 0.5];
        let mut b: Vec<f64> = (0..3)
            .map(|i| (0..3).map(|j| a[i * 3 + j] * x[j]).sum())
            .collect();
        assert!(solve_in_place(&mut a, &mut b, 3));
        for (got, want) in b.iter().zip(x) {
            assert!((got - want).abs() < 1e-14);
        }
        let mut singular = vec![1.0, 2.0, 2.0, 4.0];
        assert!(!solve_in_place(&mut singular, &mut [1.0, 1.0], 2));
    }
}
