//! An L-stable, stiffly accurate SDIRK method of order 4 with an embedded 3rd-order estimate (Hairer & Wanner,
//! *Solving ODEs II*, Sect. IV.6, Table 6.5: γ = 1/4, five stages), for systems whose right-hand side is affine in the
//! state over a step, f(t, y) = A(t) y + c(t): the rigid contact laws in any fixed set of phases (docs/model.md
//! "Integrating rigid contact at many modes").
//!
//! Why: in rigid contact the unsprung mass rides the beam, so the contact force holds every mode's acceleration and an
//! explicit step must stay under about 6/ω_N however slowly the load moves. An A-stable implicit method has no such
//! bound: its step follows what the tolerance asks of the solution. The stages are linear, (I − hγA) kᵢ = f(tᵢ, Yᵢ),
//! and A = D + (low rank): D the modes' own 2×2 blocks [[0, 1], [−ωₙ², −2ζωₙ]], the rest the contact coupling (one
//! column Ψ per wheel) and the vehicle. So each stage is solved by GMRES preconditioned with (I − hγD)⁻¹, in closed
//! form, which leaves the identity plus a matrix of small rank: GMRES ends in a handful of iterations whatever N is,
//! each one evaluation of f (the product A v as a difference of two evaluations, exact for an affine f). A step costs
//! O(N), and no matrix is ever formed.
//!
//! The continuous extension is the cubic Hermite interpolant of the step's ends (values and slopes), C¹ across steps.

use nalgebra::DVector;

use super::control::{self, Control, EmbeddedPair, RatioForm, StepControl, Trial, all_finite};
use super::{DenseOutput, IntegratorError, OdeSystem, Stats, Stepper, Tolerances};

/// The largest h·ωᵢ at which a mode is interpolated by the cubic Hermite polynomial ([`HermiteStep`]); above it the
/// step does not follow the mode's oscillation (the cubic is within 1 % of a resolved one to about h·ω = 1.5).
const RESOLVED_H_OMEGA: f64 = 2.0;

/// Stages of the method.
const STAGES: usize = 5;
/// The diagonal of the Butcher matrix.
const GAMMA: f64 = 0.25;
/// Nodes cᵢ.
const C: [f64; STAGES] = [0.25, 0.75, 11.0 / 20.0, 0.5, 1.0];
/// The strictly lower Butcher matrix (the diagonal is γ).
const A: [[f64; STAGES]; STAGES] = [
    [0.0; STAGES],
    [0.5, 0.0, 0.0, 0.0, 0.0],
    [17.0 / 50.0, -1.0 / 25.0, 0.0, 0.0, 0.0],
    [371.0 / 1360.0, -137.0 / 2720.0, 15.0 / 544.0, 0.0, 0.0],
    [25.0 / 24.0, -49.0 / 48.0, 125.0 / 16.0, -85.0 / 12.0, 0.0],
];
/// Weights of the 4th-order solution: the last row of A with γ (stiffly accurate: y₁ is the last stage's value).
const B: [f64; STAGES] = [25.0 / 24.0, -49.0 / 48.0, 125.0 / 16.0, -85.0 / 12.0, GAMMA];
/// Weights of the embedded 3rd-order solution.
const B_HAT: [f64; STAGES] = [59.0 / 48.0, -17.0 / 96.0, 225.0 / 32.0, -85.0 / 12.0, 0.0];

/// Step-size control (HNW II, Sect. IV.8): safety 0.9, h_new / h within [0.2, 5], and the exponent 1/(q + 1) for the
/// embedded order q = 3; no PI term, since an L-stable method has no edge of stability to oscillate at. The ratio is
/// in HNW II's product form, which this method's runs were measured with (`sdirk4.f` divides, rounding differently).
const CONTROL: Control = Control {
    name: "Sdirk4",
    safety: 0.9,
    fac_min: 0.2,
    fac_max: 5.0,
    exponent: 0.25,
    beta: 0.0,
    ratio: RatioForm::Product,
};
/// GMRES stops when the residual, in the error norm, is this fraction of the right-hand side's.
const LINEAR_TOLERANCE: f64 = 1e-12;
/// The largest Krylov space: far above what the low-rank coupling needs (a few per wheel), so reaching it means the
/// system is not of the structure this method is for; the step is then retried smaller.
const MAX_KRYLOV: usize = 60;

/// The stiff modal part of the state that preconditions the stage equations: modes i at slot i (displacement) and
/// n + i (velocity), q̈ᵢ = −ωᵢ² qᵢ − 2ζᵢωᵢ q̇ᵢ + (the rest). Other slots are preconditioned by the identity.
#[derive(Clone, Debug, Default)]
pub struct StiffModes {
    /// ωᵢ² (1/s²).
    pub omega_sq: Vec<f64>,
    /// 2ζᵢωᵢ (1/s).
    pub two_zeta_omega: Vec<f64>,
    /// A bound on the rate (1/s) of the slots after the modal part (the vehicle's), for the interpolant: a step longer
    /// than [`RESOLVED_H_OMEGA`] over it interpolates them linearly, as an unresolved mode's.
    pub others_rate: f64,
}

/// Work of the stage solves, counted since [`Sdirk4::new`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct LinearStats {
    /// Linear systems solved (one a stage).
    pub solves: usize,
    /// GMRES iterations over all of them (each one evaluation of f).
    pub iterations: usize,
}

/// The SDIRK4 stepper: `reset` at a state, then `step`; after an event, cut the step at the event's time, change the
/// state and `reset` there, as with [`super::Dop853`].
#[derive(Clone, Debug)]
pub struct Sdirk4 {
    control: StepControl,
    modes: StiffModes,
    y: DVector<f64>,
    /// f(t, y).
    f: DVector<f64>,
    k: [DVector<f64>; STAGES],
    /// A stage's known part Yᵢ − hγkᵢ = y + h Σ_{j<i} a_ij k_j, and f there.
    base: DVector<f64>,
    f_base: DVector<f64>,
    y_new: DVector<f64>,
    /// The error scale of each component at the step's start, atol + rtol |yᵢ|.
    scale: DVector<f64>,
    gmres: Gmres,
    dense: HermiteStep,
    linear: LinearStats,
}

impl Sdirk4 {
    /// A stepper for states of `dimension` components whose first 2N slots are the modes of `modes`.
    ///
    /// # Panics
    /// If `dimension` is zero or below 2N, or the tolerances are negative, non-finite, or both zero.
    pub fn new(dimension: usize, tolerances: Tolerances, modes: StiffModes) -> Self {
        assert!(
            dimension > 0 && dimension >= 2 * modes.omega_sq.len(),
            "Sdirk4 needs a state of at least one component, and room for its modes"
        );
        assert_eq!(modes.omega_sq.len(), modes.two_zeta_omega.len());
        let zeros = || DVector::zeros(dimension);
        Self {
            control: StepControl::new(CONTROL, tolerances),
            modes,
            y: zeros(),
            f: zeros(),
            k: std::array::from_fn(|_| zeros()),
            base: zeros(),
            f_base: zeros(),
            y_new: zeros(),
            scale: zeros(),
            gmres: Gmres::new(dimension),
            dense: HermiteStep::new(dimension),
            linear: LinearStats::default(),
        }
    }

    /// Caps every step at `max_step` (s).
    ///
    /// # Panics
    /// If `max_step` is not positive.
    pub fn with_max_step(mut self, max_step: f64) -> Self {
        self.control.set_max_step(max_step);
        self
    }

    /// Work of the stage solves so far.
    pub fn linear_stats(&self) -> LinearStats {
        self.linear
    }

    /// (Re)start at (t, y), evaluating f(t, y); keeps the last step size as the next guess if there was one.
    pub fn reset<S: OdeSystem>(&mut self, system: &mut S, t: f64, y: &DVector<f64>) {
        self.y.copy_from(y);
        system.rhs(t, &self.y, &mut self.f);
        self.control.stats.rhs_evaluations += 1;
        let start_is_finite = all_finite(&self.y) && all_finite(&self.f);
        if self.control.restart(t, start_is_finite) {
            let h = self.initial_step_guess();
            self.control.set_step_guess(h);
        }
    }

    /// HNW I's first guess, h = 0.01 ‖y‖/‖f‖ in the error norm (1e-6 s when either is tiny), within the maximum step.
    fn initial_step_guess(&mut self) -> f64 {
        self.set_scale();
        let d0 = weighted_rms(&self.y, &self.scale);
        let d1 = weighted_rms(&self.f, &self.scale);
        let h = if d0 < 1e-5 || d1 < 1e-5 {
            1e-6
        } else {
            0.01 * d0 / d1
        };
        h.min(self.control.max_step())
    }

    fn set_scale(&mut self) {
        let Tolerances { rtol, atol } = self.control.tolerances();
        for (s, y) in self.scale.iter_mut().zip(self.y.iter()) {
            *s = atol + rtol * y.abs();
        }
    }

    /// One accepted step, never past `t_max`; rejected trials are retried inside.
    ///
    /// # Panics
    /// If [`Sdirk4::reset`] was never called, or if `t_max` is not after the current time.
    pub fn step<S: OdeSystem>(
        &mut self,
        system: &mut S,
        t_max: f64,
    ) -> Result<&mut HermiteStep, IntegratorError> {
        self.set_scale();
        control::step(self, system, t_max)?;
        Ok(&mut self.dense)
    }

    /// Time of the current state (s).
    pub fn t(&self) -> f64 {
        self.control.t()
    }

    /// Current state, at [`Sdirk4::t`].
    pub fn y(&self) -> &DVector<f64> {
        &self.y
    }

    /// Work done since [`Sdirk4::new`]: every evaluation of f, the GMRES products included.
    pub fn stats(&self) -> Stats {
        self.control.stats
    }
}

impl EmbeddedPair for Sdirk4 {
    fn control(&mut self) -> &mut StepControl {
        &mut self.control
    }

    /// One trial step of size h from (t, y) into `y_new`, with the error estimate in the RMS norm (1 = the
    /// tolerance); [`Trial::Unsolved`] if a stage's linear system was not solved.
    fn trial<S: OdeSystem>(&mut self, system: &mut S, h: f64) -> Trial {
        let hg = h * GAMMA;
        let t = self.control.t();
        for i in 0..STAGES {
            self.base.copy_from(&self.y);
            for (j, &a) in A[i].iter().enumerate().take(i) {
                self.base.axpy(h * a, &self.k[j], 1.0);
            }
            let t_i = t + C[i] * h;
            system.rhs(t_i, &self.base, &mut self.f_base);
            self.control.stats.rhs_evaluations += 1;
            if !all_finite(&self.f_base) {
                return Trial::NonFinite;
            }
            let stage = StageOperator {
                t: t_i,
                hg,
                base: &self.base,
                f_base: &self.f_base,
                modes: &self.modes,
            };
            let Some(iterations) =
                self.gmres
                    .solve(system, &stage, &self.scale, &self.f_base, &mut self.k[i])
            else {
                return Trial::Unsolved;
            };
            self.control.stats.rhs_evaluations += iterations;
            self.linear.solves += 1;
            self.linear.iterations += iterations;
        }
        // y1 = y + h Σ bᵢkᵢ, and the error h Σ (bᵢ − b̂ᵢ) kᵢ, measured against atol + rtol max(|y0|, |y1|).
        self.y_new.copy_from(&self.y);
        self.base.fill(0.0);
        for i in 0..STAGES {
            self.y_new.axpy(h * B[i], &self.k[i], 1.0);
            self.base.axpy(h * (B[i] - B_HAT[i]), &self.k[i], 1.0);
        }
        let mut sum = 0.0;
        let (e, y0, y1) = (
            self.base.as_slice(),
            self.y.as_slice(),
            self.y_new.as_slice(),
        );
        for ((e, &y0), &y1) in e.iter().zip(y0).zip(y1) {
            sum += (e / self.control.scale(y0, y1)).powi(2);
        }
        let err = (sum / self.y.len() as f64).sqrt();
        if err.is_finite() && all_finite(&self.y_new) {
            Trial::Error(err)
        } else {
            Trial::NonFinite
        }
    }

    /// f at the new point, evaluated last (the event loop reads the system's values there): the interpolant's slope
    /// at t1 and the next step's f(t, y).
    fn complete<S: OdeSystem>(&mut self, system: &mut S, t_new: f64) -> bool {
        system.rhs(t_new, &self.y_new, &mut self.f_base);
        self.control.stats.rhs_evaluations += 1;
        all_finite(&self.f_base)
    }

    fn accept(&mut self, t_new: f64, _h: f64) {
        self.dense.store(
            self.control.t(),
            t_new,
            &self.y,
            &self.y_new,
            &self.f,
            &self.f_base,
            &self.modes.omega_sq,
            self.modes.others_rate,
        );
        std::mem::swap(&mut self.y, &mut self.y_new);
        std::mem::swap(&mut self.f, &mut self.f_base);
    }
}

impl Stepper for Sdirk4 {
    type Dense<'a> = &'a mut HermiteStep;

    fn reset<S: OdeSystem>(&mut self, system: &mut S, t: f64, y: &DVector<f64>) {
        Sdirk4::reset(self, system, t, y);
    }

    fn step<S: OdeSystem>(
        &mut self,
        system: &mut S,
        t_max: f64,
    ) -> Result<&mut HermiteStep, IntegratorError> {
        Sdirk4::step(self, system, t_max)
    }

    fn t(&self) -> f64 {
        Sdirk4::t(self)
    }

    fn y(&self) -> &DVector<f64> {
        Sdirk4::y(self)
    }

    fn stats(&self) -> Stats {
        Sdirk4::stats(self)
    }
}

/// The operator of one stage's equation, v ↦ (I − hγJ) v with J v = (f(t, base + σv) − f(t, base))/σ, and its
/// preconditioner (I − hγD)⁻¹.
struct StageOperator<'a> {
    t: f64,
    hg: f64,
    base: &'a DVector<f64>,
    f_base: &'a DVector<f64>,
    modes: &'a StiffModes,
}

impl StageOperator<'_> {
    /// out = (I − hγJ) v, using `point` as scratch. For an affine f the difference is exact whatever σ; σ is chosen so
    /// that σv is large against the base point (its rounding then costs only a relative ε of the product) but far from
    /// overflow.
    fn apply<S: OdeSystem>(
        &self,
        system: &mut S,
        v: &DVector<f64>,
        point: &mut DVector<f64>,
        out: &mut DVector<f64>,
    ) {
        let v_max = v.amax();
        if v_max == 0.0 {
            out.fill(0.0);
            return;
        }
        let sigma = 1e3 * self.base.amax().max(1.0) / v_max;
        point.copy_from(self.base);
        point.axpy(sigma, v, 1.0);
        system.rhs(self.t, point, out);
        // out = v − hγ (f(base + σv) − f(base))/σ
        let c = self.hg / sigma;
        let (fb, v) = (self.f_base.as_slice(), v.as_slice());
        for ((o, &fb), &vi) in out.as_mut_slice().iter_mut().zip(fb).zip(v) {
            *o = vi - c * (*o - fb);
        }
    }

    /// x = (I − hγD)⁻¹ v: each mode's 2×2 block [[1, −hγ], [hγω², 1 + hγ·2ζω]] inverted in closed form, the identity
    /// elsewhere.
    fn precondition(&self, v: &DVector<f64>, x: &mut DVector<f64>) {
        x.copy_from(v);
        let n = self.modes.omega_sq.len();
        let hg = self.hg;
        let (vq, rest) = v.as_slice().split_at(n);
        let (xq, xrest) = x.as_mut_slice().split_at_mut(n);
        let modes = self.modes.omega_sq.iter().zip(&self.modes.two_zeta_omega);
        for ((((xq, xqd), &a), &b), (&w2, &two_zeta_omega)) in xq
            .iter_mut()
            .zip(&mut xrest[..n])
            .zip(vq)
            .zip(&rest[..n])
            .zip(modes)
        {
            let d = 1.0 + hg * two_zeta_omega;
            let det = d + hg * hg * w2;
            *xq = (d * a + hg * b) / det;
            *xqd = (b - hg * w2 * a) / det;
        }
    }
}

/// Right-preconditioned GMRES without restarts (Saad & Schultz 1986), in the inner product weighted by the error
/// scale, so that its residual is measured as the step's error is. Every work vector is kept between solves.
#[derive(Clone, Debug)]
struct Gmres {
    basis: Vec<DVector<f64>>,
    /// The Hessenberg matrix by columns, column j holding j + 2 entries.
    hessenberg: Vec<Vec<f64>>,
    cos: Vec<f64>,
    sin: Vec<f64>,
    g: Vec<f64>,
    w: DVector<f64>,
    z: DVector<f64>,
    point: DVector<f64>,
    weights: DVector<f64>,
}

impl Gmres {
    fn new(dimension: usize) -> Self {
        Self {
            basis: Vec::new(),
            hessenberg: Vec::new(),
            cos: Vec::new(),
            sin: Vec::new(),
            g: Vec::new(),
            w: DVector::zeros(dimension),
            z: DVector::zeros(dimension),
            point: DVector::zeros(dimension),
            weights: DVector::zeros(dimension),
        }
    }

    fn dot(&self, a: &DVector<f64>, b: &DVector<f64>) -> f64 {
        // On slices, in four partial sums: the loop vectorises.
        let mut lanes = [0.0; 4];
        let (a, b, w) = (a.as_slice(), b.as_slice(), self.weights.as_slice());
        let chunks = a
            .chunks_exact(4)
            .zip(b.chunks_exact(4))
            .zip(w.chunks_exact(4));
        for ((a, b), w) in chunks {
            for l in 0..4 {
                lanes[l] += a[l] * b[l] * w[l];
            }
        }
        let tail = a.len() - a.len() % 4;
        let rest: f64 = (tail..a.len()).map(|i| a[i] * b[i] * w[i]).sum();
        (lanes[0] + lanes[1]) + (lanes[2] + lanes[3]) + rest
    }

    /// Solves the stage equation for `x` with right-hand side `rhs`, from x = 0. Returns the iterations (evaluations
    /// of f) it took, or None if it did not converge within [`MAX_KRYLOV`] or met a non-finite value.
    fn solve<S: OdeSystem>(
        &mut self,
        system: &mut S,
        op: &StageOperator<'_>,
        scale: &DVector<f64>,
        rhs: &DVector<f64>,
        x: &mut DVector<f64>,
    ) -> Option<usize> {
        for (w, s) in self.weights.iter_mut().zip(scale.iter()) {
            *w = 1.0 / (s * s);
        }
        let beta = self.dot(rhs, rhs).sqrt();
        x.fill(0.0);
        if beta == 0.0 {
            return Some(0);
        }
        if !beta.is_finite() {
            return None;
        }
        if self.basis.is_empty() {
            self.basis.push(DVector::zeros(rhs.len()));
        }
        self.basis[0].copy_from(rhs);
        self.basis[0] /= beta;
        self.g.clear();
        self.g.push(beta);
        self.cos.clear();
        self.sin.clear();
        let mut columns = 0;
        let mut converged = false;
        while columns < MAX_KRYLOV {
            let j = columns;
            op.precondition(&self.basis[j], &mut self.z);
            op.apply(system, &self.z, &mut self.point, &mut self.w);
            // Modified Gram–Schmidt against the basis so far.
            if self.hessenberg.len() <= j {
                self.hessenberg.push(Vec::with_capacity(j + 2));
            }
            let mut column = std::mem::take(&mut self.hessenberg[j]);
            column.clear();
            // The product's own size: the breakdown test below is relative to it, not to the right-hand side's (the
            // basis vectors are of unit norm, so the product is of the operator's size, far from β).
            let before = self.dot(&self.w, &self.w).sqrt();
            for i in 0..=j {
                let hij = self.dot(&self.w, &self.basis[i]);
                self.w.axpy(-hij, &self.basis[i], 1.0);
                column.push(hij);
            }
            let norm = self.dot(&self.w, &self.w).sqrt();
            column.push(norm);
            if !norm.is_finite() || column.iter().any(|h| !h.is_finite()) {
                self.hessenberg[j] = column;
                return None;
            }
            // The earlier rotations, then a new one that zeroes the subdiagonal entry.
            for i in 0..j {
                let (c, s) = (self.cos[i], self.sin[i]);
                let (a, b) = (column[i], column[i + 1]);
                column[i] = c * a + s * b;
                column[i + 1] = -s * a + c * b;
            }
            let (a, b) = (column[j], column[j + 1]);
            let r = a.hypot(b);
            let (c, s) = if r == 0.0 { (1.0, 0.0) } else { (a / r, b / r) };
            column[j] = r;
            column[j + 1] = 0.0;
            self.cos.push(c);
            self.sin.push(s);
            let gj = self.g[j];
            self.g[j] = c * gj;
            self.g.push(-s * gj);
            self.hessenberg[j] = column;
            columns += 1;
            // Converged, or the Krylov space is exhausted (the new direction is rounding of the product): then the
            // last residual is the least there is.
            if self.g[j + 1].abs() <= LINEAR_TOLERANCE * beta || norm <= 1e3 * f64::EPSILON * before
            {
                converged = true;
                break;
            }
            if self.basis.len() <= j + 1 {
                self.basis.push(DVector::zeros(rhs.len()));
            }
            self.basis[j + 1].copy_from(&self.w);
            self.basis[j + 1] /= norm;
        }
        if !converged {
            return None;
        }
        // Back substitution for the coefficients y of the basis, then x = M⁻¹ (V y).
        let mut coefficients = vec![0.0; columns];
        for i in (0..columns).rev() {
            let mut sum = self.g[i];
            for (l, c) in coefficients.iter().enumerate().skip(i + 1) {
                sum -= self.hessenberg[l][i] * c;
            }
            coefficients[i] = sum / self.hessenberg[i][i];
        }
        self.w.fill(0.0);
        for (v, &c) in self.basis.iter().zip(&coefficients) {
            self.w.axpy(c, v, 1.0);
        }
        op.precondition(&self.w, x);
        all_finite(x).then_some(columns)
    }
}

/// The interpolant of one accepted step on [t0, t1]: the cubic Hermite of y0 and y1 at the ends with slopes f0 and f1
/// (C¹ across steps, of order 3; HNW I, Sect. II.6), except for the modes the step leaves unresolved, h·ωᵢ >
/// [`RESOLVED_H_OMEGA`], whose qᵢ and q̇ᵢ are interpolated linearly. Their slopes are ωᵢ² times whatever small distance
/// they still have to their quasi-static value, which L-stability damps but does not zero; times h in the Hermite
/// polynomial that would put errors ωᵢ²h·δ into the step's interior, and the contact force multiplies them by ωᵢ² again
/// (a beam of EI = 10¹⁵ N m² with 400 modes showed −3.4 kN inside steps whose ends were at the weight).
#[derive(Clone, Debug)]
pub struct HermiteStep {
    t0: f64,
    t1: f64,
    h: f64,
    y0: DVector<f64>,
    /// y1 − y0, h f0, h f1.
    increment: DVector<f64>,
    slope0: DVector<f64>,
    slope1: DVector<f64>,
}

impl HermiteStep {
    fn new(dimension: usize) -> Self {
        Self {
            t0: 0.0,
            t1: 0.0,
            h: 0.0,
            y0: DVector::zeros(dimension),
            increment: DVector::zeros(dimension),
            slope0: DVector::zeros(dimension),
            slope1: DVector::zeros(dimension),
        }
    }

    #[allow(clippy::too_many_arguments)]
    fn store(
        &mut self,
        t0: f64,
        t1: f64,
        y0: &DVector<f64>,
        y1: &DVector<f64>,
        f0: &DVector<f64>,
        f1: &DVector<f64>,
        omega_sq: &[f64],
        others_rate: f64,
    ) {
        let h = t1 - t0;
        self.t0 = t0;
        self.t1 = t1;
        self.h = h;
        self.y0.copy_from(y0);
        for i in 0..y0.len() {
            self.increment[i] = y1[i] - y0[i];
            self.slope0[i] = h * f0[i];
            self.slope1[i] = h * f1[i];
        }
        // The modes come in increasing frequency; the state's modal part is [q, q̇] at [0, 2n).
        let limit = (RESOLVED_H_OMEGA / h).powi(2);
        let (n, first) = (omega_sq.len(), omega_sq.partition_point(|&w2| w2 <= limit));
        let others = if others_rate * h > RESOLVED_H_OMEGA {
            2 * n..y0.len()
        } else {
            0..0
        };
        for range in [first..n, n + first..2 * n, others] {
            for i in range {
                // The slopes of the straight line: the Hermite polynomial with them is the linear interpolant.
                self.slope0[i] = self.increment[i];
                self.slope1[i] = self.increment[i];
            }
        }
    }
}

impl DenseOutput for HermiteStep {
    fn t0(&self) -> f64 {
        self.t0
    }

    fn t1(&self) -> f64 {
        self.t1
    }

    fn interpolate(&self, t: f64, out: &mut DVector<f64>) {
        assert_eq!(
            out.len(),
            self.y0.len(),
            "interpolate needs a vector of the state dimension"
        );
        let theta = (t - self.t0) / self.h;
        // y0 + θΔ + θ(θ − 1)((1 − 2θ)Δ + (θ − 1) h f0 + θ h f1)
        let (a, b, c) = (
            theta * (theta - 1.0) * (1.0 - 2.0 * theta),
            theta * (theta - 1.0) * (theta - 1.0),
            theta * (theta - 1.0) * theta,
        );
        let ends = self.y0.as_slice().iter().zip(self.increment.as_slice());
        let slopes = self.slope0.as_slice().iter().zip(self.slope1.as_slice());
        for (value, ((&y0, &d), (&s0, &s1))) in out.as_mut_slice().iter_mut().zip(ends.zip(slopes))
        {
            *value = y0 + (theta + a) * d + b * s0 + c * s1;
        }
    }
}

fn weighted_rms(v: &DVector<f64>, scale: &DVector<f64>) -> f64 {
    let sum: f64 = v
        .iter()
        .zip(scale.iter())
        .map(|(v, s)| (v / s).powi(2))
        .sum();
    (sum / v.len() as f64).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrate::Dop853;
    use crate::integrate::testing::{state, tolerances};

    /// The full Butcher matrix, γ on the diagonal.
    fn full_a() -> [[f64; STAGES]; STAGES] {
        let mut a = A;
        for (i, row) in a.iter_mut().enumerate() {
            row[i] = GAMMA;
        }
        a
    }

    #[test]
    fn the_tableau_meets_the_order_conditions() {
        // Order 4 for b, 3 for b̂ (HNW I, Table II.2.2): Σb = 1, Σbc = 1/2, Σbc² = 1/3, Σb(Ac) = 1/6, Σbc³ = 1/4,
        // Σbc(Ac) = 1/8, Σb(Ac²) = 1/12, Σb(A(Ac)) = 1/24; and c = A·1.
        let a = full_a();
        let row_sums: Vec<f64> = a.iter().map(|r| r.iter().sum()).collect();
        for (c, s) in C.iter().zip(&row_sums) {
            assert!((c - s).abs() < 1e-15, "c = {c}, row sum {s}");
        }
        let mat = |v: &[f64]| -> Vec<f64> {
            a.iter()
                .map(|r| r.iter().zip(v).map(|(a, v)| a * v).sum())
                .collect()
        };
        let dot = |u: &[f64], v: &[f64]| -> f64 { u.iter().zip(v).map(|(a, b)| a * b).sum() };
        let c = C.to_vec();
        let c2: Vec<f64> = c.iter().map(|c| c * c).collect();
        let c3: Vec<f64> = c.iter().map(|c| c * c * c).collect();
        let ac = mat(&c);
        let ac2 = mat(&c2);
        let aac = mat(&ac);
        let c_ac: Vec<f64> = c.iter().zip(&ac).map(|(c, a)| c * a).collect();
        let ones = vec![1.0; STAGES];
        let third = [
            (dot(&B_HAT, &ones), 1.0),
            (dot(&B_HAT, &c), 0.5),
            (dot(&B_HAT, &c2), 1.0 / 3.0),
            (dot(&B_HAT, &ac), 1.0 / 6.0),
        ];
        let fourth = [
            (dot(&B, &ones), 1.0),
            (dot(&B, &c), 0.5),
            (dot(&B, &c2), 1.0 / 3.0),
            (dot(&B, &ac), 1.0 / 6.0),
            (dot(&B, &c3), 0.25),
            (dot(&B, &c_ac), 0.125),
            (dot(&B, &ac2), 1.0 / 12.0),
            (dot(&B, &aac), 1.0 / 24.0),
        ];
        for (i, (got, want)) in third.iter().chain(&fourth).enumerate() {
            assert!(
                (got - want).abs() < 1e-13,
                "condition {i}: {got} against {want}"
            );
        }
        // Stiffly accurate: b is the last row.
        assert_eq!(a[STAGES - 1], B);
    }

    /// R(z) = 1 + z bᵀ (I − zA)⁻¹ 1 for complex z, by forward substitution (A is lower triangular).
    fn stability(re: f64, im: f64) -> f64 {
        let a = full_a();
        let mut x = [(0.0, 0.0); STAGES];
        for i in 0..STAGES {
            // x_i = (1 + z Σ_{j<i} a_ij x_j) / (1 − z γ)
            let (mut sr, mut si) = (1.0, 0.0);
            for j in 0..i {
                let (xr, xi) = x[j];
                sr += a[i][j] * (re * xr - im * xi);
                si += a[i][j] * (re * xi + im * xr);
            }
            let (dr, di) = (1.0 - re * GAMMA, -im * GAMMA);
            let den = dr * dr + di * di;
            x[i] = ((sr * dr + si * di) / den, (si * dr - sr * di) / den);
        }
        let (mut rr, mut ri) = (1.0, 0.0);
        for (b, (xr, xi)) in B.iter().zip(x) {
            rr += b * (re * xr - im * xi);
            ri += b * (re * xi + im * xr);
        }
        rr.hypot(ri)
    }

    #[test]
    fn it_is_a_stable_on_the_imaginary_axis_and_l_stable() {
        for k in 0..=80 {
            let y = 10f64.powf(-2.0 + 0.1 * k as f64);
            let r = stability(0.0, y);
            assert!(r <= 1.0 + 1e-12, "|R(i·{y})| = {r}");
        }
        // Strong damping of unresolved modes: R(z) → 0 as z → ∞ on both axes.
        assert!(stability(-1e8, 0.0) < 1e-6);
        assert!(stability(0.0, 1e8) < 1e-6);
        assert!(stability(-1e4, 1e4) < 1e-3);
    }

    /// The forced oscillator y'' + ω0² y = F cos Ωt with its closed form from rest-free start (y = 1, y' = 0).
    struct Forced;

    impl OdeSystem for Forced {
        fn rhs(&mut self, t: f64, y: &DVector<f64>, dydt: &mut DVector<f64>) {
            dydt[0] = y[1];
            dydt[1] = 2.0 * (1.3 * t).cos() - 9.0 * y[0];
        }
    }

    fn forced_exact(t: f64) -> f64 {
        // A = F/(ω0² − Ω²); y = A cos Ωt + (1 − A) cos ω0 t.
        let amplitude = 2.0 / (9.0 - 1.69);
        amplitude * (1.3 * t).cos() + (1.0 - amplitude) * (3.0 * t).cos()
    }

    #[test]
    fn it_follows_a_forced_oscillator_to_its_tolerance_and_converges_at_fourth_order() {
        let modes = StiffModes {
            omega_sq: vec![9.0],
            two_zeta_omega: vec![0.0],
            others_rate: 0.0,
        };
        let mut errors = Vec::new();
        for tol in [1e-6, 1e-8, 1e-10] {
            let mut stepper = Sdirk4::new(2, tolerances(tol), modes.clone());
            stepper.reset(&mut Forced, 0.0, &state(&[1.0, 0.0]));
            let mut worst = 0.0_f64;
            let mut out = DVector::zeros(2);
            while stepper.t() < 10.0 {
                let step = stepper.step(&mut Forced, 10.0).unwrap();
                // The interpolant at the step's middle, and its ends.
                let mid = 0.5 * (step.t0() + step.t1());
                step.interpolate(mid, &mut out);
                let mid_error = (out[0] - forced_exact(mid)).abs();
                step.interpolate(step.t1(), &mut out);
                worst = worst.max((out[0] - forced_exact(step.t1())).abs());
                assert!(
                    mid_error < 100.0 * tol.sqrt().max(1e-4) * tol.sqrt(),
                    "{mid_error}"
                );
            }
            assert!(worst < 200.0 * tol, "tolerance {tol:e}: error {worst:e}");
            errors.push((worst, stepper.stats().accepted));
        }
        // The steps grow like tol^(−1/4) for a 4th-order method: from 1e-6 to 1e-10, about 10× more.
        let (steps_loose, steps_tight) = (errors[0].1 as f64, errors[2].1 as f64);
        let ratio = steps_tight / steps_loose;
        assert!((5.0..20.0).contains(&ratio), "steps {errors:?}");
    }

    /// Modes q̈ₙ = −ωₙ² qₙ − 2ζωₙ q̇ₙ − μΨₙ Σₘ Ψₘ q̈ₘ + Ψₙ g(t): a mass μ riding a point of the beam (the rigid
    /// contact's structure, a rank-one coupling through the accelerations), written explicitly with Sherman–Morrison.
    struct RidingMass {
        omega_sq: Vec<f64>,
        two_zeta_omega: Vec<f64>,
        psi: Vec<f64>,
        mu: f64,
    }

    impl RidingMass {
        fn new(modes: usize, omega_1: f64) -> Self {
            let omega_sq: Vec<f64> = (1..=modes)
                .map(|n| (omega_1 * (n * n) as f64).powi(2))
                .collect();
            let two_zeta_omega = omega_sq.iter().map(|w2| 2.0 * 0.01 * w2.sqrt()).collect();
            let psi = (1..=modes)
                .map(|n| (n as f64 * std::f64::consts::PI * 0.37).sin())
                .collect();
            Self {
                omega_sq,
                two_zeta_omega,
                psi,
                mu: 0.3,
            }
        }

        fn modes(&self) -> StiffModes {
            StiffModes {
                omega_sq: self.omega_sq.clone(),
                two_zeta_omega: self.two_zeta_omega.clone(),
                others_rate: 0.0,
            }
        }
    }

    impl OdeSystem for RidingMass {
        fn rhs(&mut self, t: f64, y: &DVector<f64>, dydt: &mut DVector<f64>) {
            let n = self.psi.len();
            // Free accelerations a0 = −Ω²q − 2ζΩq̇ + Ψ g; then q̈ = a0 − μΨ (Ψ·a0)/(1 + μΨ·Ψ).
            let g = -9.81 * (1.0 - (2.0 * t).cos());
            let mut dot = 0.0;
            let mut psi_sq = 0.0;
            for i in 0..n {
                let a0 =
                    -self.omega_sq[i] * y[i] - self.two_zeta_omega[i] * y[n + i] + self.psi[i] * g;
                dydt[i] = y[n + i];
                dydt[n + i] = a0;
                dot += self.psi[i] * a0;
                psi_sq += self.psi[i] * self.psi[i];
            }
            let load = self.mu * dot / (1.0 + self.mu * psi_sq);
            for i in 0..n {
                dydt[n + i] -= self.psi[i] * load;
            }
        }
    }

    #[test]
    fn a_riding_mass_agrees_with_dop853_in_few_gmres_iterations_and_far_fewer_steps() {
        // The load starts smoothly (g and ġ zero at t = 0), so only the lowest modes ring: the higher ones follow it
        // quasi-statically, which an explicit method must still step at |hω_N| of order 1.
        let modes = 24;
        let t_end = 1.0;
        let mut system = RidingMass::new(modes, 20.0);
        let y0 = DVector::zeros(2 * modes);
        let mut reference = Dop853::new(2 * modes, tolerances(1e-12));
        reference.reset(&mut system, 0.0, &y0);
        while reference.t() < t_end {
            reference.step(&mut system, t_end).unwrap();
        }
        let mut stepper = Sdirk4::new(2 * modes, tolerances(1e-8), system.modes());
        stepper.reset(&mut system, 0.0, &y0);
        while stepper.t() < t_end {
            stepper.step(&mut system, t_end).unwrap();
        }
        let exact = reference.y();
        let error = (stepper.y() - exact).rows(0, modes).amax() / exact.rows(0, modes).amax();
        let linear = stepper.linear_stats();
        let report = format!(
            "error {error:e}; {} steps against DOP853's {}; {} GMRES iterations in {} solves",
            stepper.stats().accepted,
            reference.stats().accepted,
            linear.iterations,
            linear.solves
        );
        assert!(error < 1e-5, "{report}");
        // The preconditioned operator is the identity plus rank one: GMRES ends in two iterations.
        assert!(linear.iterations <= 2 * linear.solves, "{report}");
        assert!(
            4 * stepper.stats().accepted < reference.stats().accepted,
            "{report}"
        );
    }
}
