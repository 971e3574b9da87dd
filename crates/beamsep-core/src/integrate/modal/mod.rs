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

mod oscillator;

pub use oscillator::{Oscillator, Propagator};
use oscillator::{lagrange_monomials, monomials};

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
