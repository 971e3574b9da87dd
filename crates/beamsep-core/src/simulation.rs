//! One traverse of the beam: contact and flight phases integrated by modal superposition, with separation and
//! reattachment located as events on the integrator's dense output (docs/model.md).
//!
//! The state vector is y = (q, q̇, z, ż, u, u̇) with N modal coordinates. In contact u and u̇ are not free (u = Ψq) and
//! their slots are frozen; in flight all of it evolves.

use std::sync::atomic::{AtomicBool, Ordering};

use nalgebra::DVector;
use serde::Serialize;

use crate::contact::Impact;
use crate::integrator::{
    Crossing, DenseStep, Dopri5, IntegratorError, OdeSystem, Stats, Tolerances,
    find_crossing_with_ends,
};
use crate::modes::ModeShapes;
use crate::scenario::{ContactLaw, GRAVITY, LoadModel, Scenario, ScenarioError};

/// Settings of one run that are not part of the physics.
#[derive(Clone, Copy, Debug)]
pub struct RunOptions<'a> {
    /// Number of uniform time samples in the series (0 for none: sweeps need only the events).
    pub samples: usize,
    /// Checked every step; when set the run ends with [`SimError::Cancelled`].
    pub cancel: Option<&'a AtomicBool>,
}

impl Default for RunOptions<'_> {
    fn default() -> Self {
        RunOptions {
            samples: 1001,
            cancel: None,
        }
    }
}

/// Why a run gave no result.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    #[error(transparent)]
    Invalid(#[from] ScenarioError),
    #[error("the run was cancelled")]
    Cancelled,
    #[error("the integrator failed at x/L = {xi:.4}: {source}")]
    Integrator { xi: f64, source: IntegratorError },
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum EventKind {
    /// The contact force fell to zero: the oscillator leaves the beam.
    Separation,
    /// The gap closed and the oscillator stays on the beam.
    Reattachment,
    /// The gap closed and the oscillator bounced off again at once (restitution).
    Bounce,
}

#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Event {
    pub kind: EventKind,
    /// s from entry.
    pub t: f64,
    /// x/L of the oscillator.
    pub xi: f64,
    /// N s; present for landings (0 without impact).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub impulse: Option<f64>,
}

/// An interval in flight. One still open at the exit ends at xi_end = 1.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Interval {
    pub xi_start: f64,
    pub xi_end: f64,
    pub t_start: f64,
    pub t_end: f64,
}

/// Uniform samples in time over the traverse (upward displacements positive, compressive force positive).
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Series {
    pub t: Vec<f64>,
    pub xi: Vec<f64>,
    /// Beam deflection under the oscillator (m).
    pub w_load: Vec<f64>,
    /// Unsprung mass displacement (m).
    pub u: Vec<f64>,
    /// Sprung mass displacement (m).
    pub z: Vec<f64>,
    /// Contact force (N), 0 in flight.
    pub contact_force: Vec<f64>,
    /// Beam deflection at midspan (m).
    pub w_midspan: Vec<f64>,
    pub in_contact: Vec<bool>,
    /// Modal coordinates q (m), `modes` values per sample, for drawing the beam's shape.
    #[serde(skip)]
    pub modal: Vec<f64>,
}

impl Series {
    pub fn len(&self) -> usize {
        self.t.len()
    }

    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }
}

/// Extremes over every sample and every step end of the run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Summary {
    /// N.
    pub max_contact_force: f64,
    /// N; below zero only with the bilateral law (where a unilateral contact would have separated).
    pub min_contact_force: f64,
    /// m.
    pub min_w_load: f64,
    /// m.
    pub max_abs_w_midspan: f64,
    pub separation_count: usize,
    pub steps: usize,
    pub rhs_evaluations: usize,
}

/// The result of one traverse.
#[derive(Clone, Debug, Serialize)]
pub struct Run {
    /// Time to reach the exit (s), or where a bound stopped the run.
    pub t_end: f64,
    /// False when a bound (events, steps) stopped the run before the exit; `warnings` says which.
    pub complete: bool,
    pub separations: Vec<Interval>,
    pub events: Vec<Event>,
    pub series: Series,
    pub summary: Summary,
    pub warnings: Vec<String>,
    #[serde(skip)]
    pub modes: ModeShapes,
}

impl Run {
    /// The beam's deflection w(x) (m) at `points` evenly spaced x/L from 0 to 1, at sample `sample` of the series.
    pub fn beam_shape(&self, sample: usize, points: usize) -> Vec<(f64, f64)> {
        let n = self.modes.count();
        let Some(q) = self.series.modal.get(sample * n..(sample + 1) * n) else {
            return Vec::new();
        };
        let mut psi = vec![0.0; n];
        (0..points)
            .map(|i| {
                let xi = if points > 1 {
                    i as f64 / (points - 1) as f64
                } else {
                    0.0
                };
                self.modes.values(xi * self.modes.length(), &mut psi);
                (xi, dot(&psi, q))
            })
            .collect()
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Phase {
    Contact,
    Flight,
}

/// The physical model, in SI units, built once from a validated scenario.
#[derive(Clone, Debug)]
pub struct Model {
    modes: ModeShapes,
    /// ωₙ² (1/s²).
    omega_sq: Vec<f64>,
    /// 2ζωₙ (1/s).
    two_zeta_omega: Vec<f64>,
    /// ρAL (kg).
    beam_mass: f64,
    length: f64,
    /// m_s, m_u (kg), k (N/m), c (N s/m) of the oscillator as integrated; a moving mass has m_s = k = c = 0.
    sprung_mass: f64,
    unsprung_mass: f64,
    stiffness: f64,
    damping: f64,
    /// Some(P) for a moving constant force (N).
    constant_force: Option<f64>,
    speed: f64,
    acceleration: f64,
    law: ContactLaw,
    restitution: f64,
    stick_speed: f64,
}

/// State slots.
#[derive(Clone, Copy, Debug)]
struct Layout {
    n: usize,
}

impl Layout {
    fn q(self, i: usize) -> usize {
        i
    }
    fn qd(self, i: usize) -> usize {
        self.n + i
    }
    fn z(self) -> usize {
        2 * self.n
    }
    fn zd(self) -> usize {
        2 * self.n + 1
    }
    fn u(self) -> usize {
        2 * self.n + 2
    }
    fn ud(self) -> usize {
        2 * self.n + 3
    }
    fn dimension(self) -> usize {
        2 * self.n + 4
    }
}

/// Ψ, Ψ′, Ψ″ at one point, and the beam's kinematics under the oscillator for a state.
struct Kinematics {
    psi: Vec<f64>,
    dpsi: Vec<f64>,
    ddpsi: Vec<f64>,
}

/// Sums over modes that the equations need, at one point and state.
#[derive(Clone, Copy, Debug, Default)]
struct PointSums {
    /// w = Ψq (m).
    w: f64,
    /// ẇ = Ψq̇ + ẋΨ′q (m/s), the total derivative under the moving point.
    w_dot: f64,
    /// ΨΨᵀ.
    psi_sq: f64,
    /// Ψ(Ω²q + 2ζΩq̇) − 2ẋΨ′q̇ − ẋ²Ψ″q − ẍΨ′q: minus the beam's acceleration under the point without the contact force.
    free_accel_deficit: f64,
}

impl Model {
    pub fn new(scenario: &Scenario) -> Result<Model, ScenarioError> {
        scenario.validate()?;
        let b = &scenario.beam;
        let o = &scenario.oscillator;
        let modes = ModeShapes::new(b.supports, b.length, b.modes);
        let omega = modes.angular_frequencies(b.flexural_rigidity, b.mass_per_length);
        let total = o.sprung_mass + o.unsprung_mass;
        let (sprung_mass, unsprung_mass, stiffness, damping, constant_force) = match o.model {
            LoadModel::TwoMass => (o.sprung_mass, o.unsprung_mass, o.stiffness, o.damping, None),
            LoadModel::MovingMass => (0.0, total, 0.0, 0.0, None),
            LoadModel::MovingForce => (0.0, 0.0, 0.0, 0.0, Some(total * GRAVITY)),
        };
        Ok(Model {
            omega_sq: omega.iter().map(|w| w * w).collect(),
            two_zeta_omega: omega.iter().map(|w| 2.0 * b.damping_ratio * w).collect(),
            modes,
            beam_mass: b.mass_per_length * b.length,
            length: b.length,
            sprung_mass,
            unsprung_mass,
            stiffness,
            damping,
            constant_force,
            speed: scenario.speed(),
            acceleration: o.acceleration,
            law: if constant_force.is_some() {
                ContactLaw::Bilateral
            } else {
                scenario.contact.law
            },
            restitution: scenario.contact.restitution,
            stick_speed: scenario.contact.stick_speed,
        })
    }

    /// x(t) = v t + a t²/2 (m).
    fn position(&self, t: f64) -> f64 {
        (self.speed * t + 0.5 * self.acceleration * t * t).clamp(0.0, self.length)
    }

    /// ẋ(t) (m/s).
    fn velocity(&self, t: f64) -> f64 {
        self.speed + self.acceleration * t
    }

    /// The time at which the oscillator reaches x = L, in the cancellation-free form of the quadratic's root.
    pub fn exit_time(&self) -> f64 {
        let v = self.speed;
        2.0 * self.length / (v + (v * v + 2.0 * self.acceleration * self.length).sqrt())
    }

    /// The static load (m_s + m_u) g (N).
    fn weight(&self) -> f64 {
        (self.sprung_mass + self.unsprung_mass) * GRAVITY
    }

    fn has_sprung_mass(&self) -> bool {
        self.sprung_mass > 0.0
    }

    /// Initial state: beam at rest, oscillator in static equilibrium at the entry (u = 0, z = −m_s g/k).
    fn initial_state(&self) -> DVector<f64> {
        let layout = Layout {
            n: self.modes.count(),
        };
        let mut y = DVector::zeros(layout.dimension());
        if self.has_sprung_mass() {
            y[layout.z()] = -self.sprung_mass * GRAVITY / self.stiffness;
        }
        y
    }

    fn sums(&self, t: f64, y: &DVector<f64>, k: &mut Kinematics) -> PointSums {
        let n = self.modes.count();
        self.modes
            .evaluate(self.position(t), &mut k.psi, &mut k.dpsi, &mut k.ddpsi);
        let xd = self.velocity(t);
        let xdd = self.acceleration;
        let (q, rest) = y.as_slice().split_at(n);
        let qd = &rest[..n];
        let mut s = PointSums::default();
        let modal = q
            .iter()
            .zip(qd)
            .zip(&self.omega_sq)
            .zip(&self.two_zeta_omega);
        let shapes = k.psi.iter().zip(&k.dpsi).zip(&k.ddpsi);
        for ((((&q, &qd), &omega_sq), &two_zeta_omega), ((&p, &dp), &ddp)) in modal.zip(shapes) {
            s.w += p * q;
            s.w_dot += p * qd + xd * dp * q;
            s.psi_sq += p * p;
            s.free_accel_deficit += p * (omega_sq * q + two_zeta_omega * qd)
                - dp * (2.0 * xd * qd + xdd * q)
                - xd * xd * ddp * q;
        }
        s
    }

    /// Spring + damper force on the unsprung mass (N), k(z − u) + c(ż − u̇), upward positive.
    fn suspension_force(&self, y: &DVector<f64>, u: f64, u_dot: f64) -> f64 {
        let layout = Layout {
            n: self.modes.count(),
        };
        if !self.has_sprung_mass() {
            return 0.0;
        }
        self.stiffness * (y[layout.z()] - u) + self.damping * (y[layout.zd()] - u_dot)
    }

    /// The contact force in closed form, O(N) (docs/model.md "The contact force"): f_c = [m_u(−Ψ(Ω²q + 2ζΩq̇) + 2ẋΨ′q̇ + ẋ²Ψ″q
    /// + ẍΨ′q) − k(z − u) − c(ż − u̇) + m_u g] / (1 + μΨΨᵀ), the paper's Eq. (5)–(6) with Sherman–Morrison by hand.
    fn contact_force_from(&self, y: &DVector<f64>, s: &PointSums) -> f64 {
        if let Some(force) = self.constant_force {
            return force;
        }
        let mu = self.unsprung_mass / self.beam_mass;
        let numerator = -self.unsprung_mass * s.free_accel_deficit
            - self.suspension_force(y, s.w, s.w_dot)
            + self.unsprung_mass * GRAVITY;
        numerator / (1.0 + mu * s.psi_sq)
    }

    /// Beam energy ½ρAL Σ(q̇² + ω²q²) (J), with modal mass ρAL.
    pub fn beam_energy(&self, y: &DVector<f64>) -> f64 {
        let layout = Layout {
            n: self.modes.count(),
        };
        0.5 * self.beam_mass
            * (0..layout.n)
                .map(|i| y[layout.qd(i)].powi(2) + self.omega_sq[i] * y[layout.q(i)].powi(2))
                .sum::<f64>()
    }

    /// Oscillator energy in flight (J): kinetic + spring + gravity, with u, u̇ from the state.
    pub fn oscillator_energy(&self, y: &DVector<f64>) -> f64 {
        let l = Layout {
            n: self.modes.count(),
        };
        let (z, zd, u, ud) = (y[l.z()], y[l.zd()], y[l.u()], y[l.ud()]);
        let mut e = 0.5 * self.unsprung_mass * ud * ud + self.unsprung_mass * GRAVITY * u;
        if self.has_sprung_mass() {
            e += 0.5 * self.sprung_mass * zd * zd
                + 0.5 * self.stiffness * (z - u).powi(2)
                + self.sprung_mass * GRAVITY * z;
        }
        e
    }
}

/// The right-hand side for one phase.
struct Dynamics<'m> {
    model: &'m Model,
    phase: Phase,
    kin: Kinematics,
    /// The values at the last right-hand side evaluated: after an accepted step that is the FSAL stage, at exactly
    /// (t1, y1), so the step's end costs no extra evaluation.
    last: PointValues,
}

/// What the event functions and the extremes need at one state.
#[derive(Clone, Copy, Debug, Default)]
struct PointValues {
    t: f64,
    /// Beam deflection under the oscillator (m).
    w: f64,
    /// Contact force (N), 0 in flight.
    force: f64,
    /// u − w (m), 0 in contact.
    gap: f64,
}

impl<'m> Dynamics<'m> {
    fn new(model: &'m Model) -> Self {
        let n = model.modes.count();
        Dynamics {
            model,
            phase: Phase::Contact,
            kin: Kinematics {
                psi: vec![0.0; n],
                dpsi: vec![0.0; n],
                ddpsi: vec![0.0; n],
            },
            last: PointValues::default(),
        }
    }

    fn sums(&mut self, t: f64, y: &DVector<f64>) -> PointSums {
        self.model.sums(t, y, &mut self.kin)
    }

    fn contact_force(&mut self, t: f64, y: &DVector<f64>) -> f64 {
        let s = self.sums(t, y);
        self.model.contact_force_from(y, &s)
    }

    /// The values of the current phase at (t, y).
    fn values(&mut self, t: f64, y: &DVector<f64>) -> PointValues {
        let s = self.sums(t, y);
        self.values_from(t, y, &s)
    }

    fn values_from(&self, t: f64, y: &DVector<f64>, s: &PointSums) -> PointValues {
        let (force, gap) = match self.phase {
            Phase::Contact => (self.model.contact_force_from(y, s), 0.0),
            Phase::Flight => (
                0.0,
                y[Layout {
                    n: self.model.modes.count(),
                }
                .u()]
                    - s.w,
            ),
        };
        PointValues {
            t,
            w: s.w,
            force,
            gap,
        }
    }

    /// The values at the end of the step just taken, from its last stage when that was evaluated there.
    fn step_end(&mut self, step: &DenseStep, scratch: &mut DVector<f64>) -> PointValues {
        let t1 = step.t1();
        if (self.last.t - t1).abs() <= 4.0 * f64::EPSILON * t1.abs() {
            PointValues { t: t1, ..self.last }
        } else {
            step.interpolate(t1, scratch);
            self.values(t1, scratch)
        }
    }
}

impl OdeSystem for Dynamics<'_> {
    fn rhs(&mut self, t: f64, y: &DVector<f64>, dydt: &mut DVector<f64>) {
        let m = self.model;
        let l = Layout { n: m.modes.count() };
        let s = self.sums(t, y);
        self.last = self.values_from(t, y, &s);
        let force = self.last.force;
        let (u, u_dot) = match self.phase {
            Phase::Contact => (s.w, s.w_dot),
            Phase::Flight => (y[l.u()], y[l.ud()]),
        };
        // q̈ = −Ω²q − 2ζΩq̇ − Ψᵀ f_c/(ρAL) (docs/model.md "The oscillator and the load models").
        let load = force / m.beam_mass;
        for i in 0..l.n {
            dydt[l.q(i)] = y[l.qd(i)];
            dydt[l.qd(i)] = -m.omega_sq[i] * y[l.q(i)]
                - m.two_zeta_omega[i] * y[l.qd(i)]
                - self.kin.psi[i] * load;
        }
        let suspension = m.suspension_force(y, u, u_dot);
        // m_s z̈ = −k(z − u) − c(ż − u̇) − m_s g (Eq. 2).
        dydt[l.z()] = y[l.zd()];
        dydt[l.zd()] = if m.has_sprung_mass() {
            -suspension / m.sprung_mass - GRAVITY
        } else {
            0.0
        };
        match self.phase {
            Phase::Contact => {
                dydt[l.u()] = 0.0;
                dydt[l.ud()] = 0.0;
            }
            // m_u ü = k(z − u) + c(ż − u̇) − m_u g in flight (Eq. 10).
            Phase::Flight => {
                dydt[l.u()] = y[l.ud()];
                dydt[l.ud()] = suspension / m.unsprung_mass - GRAVITY;
            }
        }
    }
}

/// Interior points per step at which the event functions are sampled besides the ends, so that a contact force or a
/// gap that dips through zero and back inside one step is still seen: where an event is near (in flight, or a
/// contact force below half the static weight at an end of the step) a dip at least a quarter of a step wide is found,
/// elsewhere one at least half a step wide (a step is about a tenth of the highest mode's period); a shorter graze can
/// be missed unless its sampled minimum comes near zero.
const EVENT_SAMPLES_NEAR: usize = 3;

/// The fewest integrator steps a traverse takes (the step is capped at 1/MIN_STEPS of the traverse time).
const MIN_STEPS: f64 = 64.0;
const EVENT_SAMPLES_FAR: usize = 1;

/// Runs one traverse of the scenario.
pub fn simulate(scenario: &Scenario, options: &RunOptions) -> Result<Run, SimError> {
    let model = Model::new(scenario)?;
    Simulation::new(&model, scenario, options).run()
}

/// The event loop of one run.
struct Simulation<'m, 'o> {
    model: &'m Model,
    layout: Layout,
    options: &'o RunOptions<'o>,
    dynamics: Dynamics<'m>,
    t_end: f64,
    event_tolerance: f64,
    gap_tolerance: f64,
    max_events: usize,
    max_steps: usize,
    tolerances: Tolerances,
    psi_midspan: Vec<f64>,
    sample_times: Vec<f64>,
    next_sample: usize,
    run: Run,
    scratch: DVector<f64>,
    y_event: DVector<f64>,
}

impl<'m, 'o> Simulation<'m, 'o> {
    fn new(model: &'m Model, scenario: &Scenario, options: &'o RunOptions<'o>) -> Self {
        let layout = Layout {
            n: model.modes.count(),
        };
        let t_end = model.exit_time();
        let mut psi_midspan = vec![0.0; layout.n];
        model.modes.values(0.5 * model.length, &mut psi_midspan);
        let samples = options.samples;
        let sample_times = (0..samples)
            .map(|i| {
                if samples > 1 {
                    // The fraction first, so that the last sample is t_end exactly and is not lost to rounding.
                    t_end * (i as f64 / (samples - 1) as f64)
                } else {
                    0.0
                }
            })
            .collect();
        let mut warnings = Vec::new();
        if model.constant_force.is_some() && scenario.contact.law != ContactLaw::Bilateral {
            warnings.push(format!(
                "a moving force never separates: contact.law = {} is not used",
                scenario.contact.law
            ));
        }
        Simulation {
            model,
            layout,
            options,
            dynamics: Dynamics::new(model),
            t_end,
            event_tolerance: scenario.solver.event_tolerance,
            gap_tolerance: scenario.solver.atol,
            max_events: scenario.solver.max_events,
            max_steps: scenario.solver.max_steps,
            tolerances: Tolerances {
                rtol: scenario.solver.rtol,
                atol: scenario.solver.atol,
            },
            psi_midspan,
            sample_times,
            next_sample: 0,
            run: Run {
                t_end,
                complete: true,
                separations: Vec::new(),
                events: Vec::new(),
                series: Series::default(),
                summary: Summary {
                    max_contact_force: f64::NEG_INFINITY,
                    min_contact_force: f64::INFINITY,
                    min_w_load: f64::INFINITY,
                    ..Summary::default()
                },
                warnings,
                modes: model.modes.clone(),
            },
            scratch: DVector::zeros(layout.dimension()),
            y_event: DVector::zeros(layout.dimension()),
        }
    }

    fn xi(&self, t: f64) -> f64 {
        self.model.position(t) / self.model.length
    }

    fn run(mut self) -> Result<Run, SimError> {
        let mut y = self.model.initial_state();
        let mut t = 0.0;
        // At least MIN_STEPS steps per traverse, so that event sampling never spans a large part of it (a first
        // step guessed from a quiet start can be long).
        let mut integrator = Dopri5::new(self.layout.dimension(), self.tolerances)
            .with_max_step(self.t_end / MIN_STEPS);
        integrator.reset(&mut self.dynamics, t, &y);
        let mut start = self.dynamics.values(t, &y);
        self.observe(&y, &start);
        while t < self.t_end {
            if self
                .options
                .cancel
                .is_some_and(|c| c.load(Ordering::Relaxed))
            {
                return Err(SimError::Cancelled);
            }
            if integrator.stats().accepted >= self.max_steps {
                let why = format!(
                    "the step bound solver.max_steps = {} was reached",
                    self.max_steps
                );
                self.stop(t, why);
                break;
            }
            let step = integrator
                .step(&mut self.dynamics, self.t_end)
                .map_err(|source| SimError::Integrator {
                    xi: self.xi(t),
                    source,
                })?;
            let end = self.dynamics.step_end(step, &mut self.scratch);
            let Some(t_event) = self.locate_event(step, &start, &end) else {
                let t1 = step.t1();
                self.sample_until(step, t1);
                t = t1;
                y.copy_from(integrator.y());
                self.observe(&y, &end);
                start = end;
                continue;
            };
            self.sample_until(step, t_event);
            t = t_event;
            y.copy_from(&self.y_event);
            let before = self.dynamics.values(t, &y);
            self.observe(&y, &before);
            if self.run.events.len() >= self.max_events {
                self.stop(t, self.event_bound());
                break;
            }
            self.switch_phase(t, &mut y);
            // A landing whose contact force already pulls would leave again at once; with no event left, stop
            // rather than hold a pulling contact.
            if self.run.events.len() >= self.max_events
                && self.dynamics.phase == Phase::Contact
                && self.model.law.allows_separation()
                && self.dynamics.contact_force(t, &y) <= 0.0
            {
                self.stop(t, self.event_bound());
                break;
            }
            integrator.reset(&mut self.dynamics, t, &y);
            start = self.dynamics.values(t, &y);
            self.observe(&y, &start);
        }
        Ok(self.finish(t, integrator.stats()))
    }

    /// What a warning says when the event bound acts.
    fn event_bound(&self) -> String {
        format!(
            "the event bound solver.max_events = {} was reached",
            self.max_events
        )
    }

    /// Stops the run early at t with a warning (a bound acted).
    fn stop(&mut self, t: f64, why: String) {
        self.run.complete = false;
        self.run.t_end = t;
        self.run.warnings.push(format!(
            "{why} at t = {t:.6} s, x/L = {:.4}; the run stopped there",
            self.xi(t)
        ));
    }

    /// The first event inside the step, if any: the contact force falling through zero in contact, the gap closing
    /// (falling through −tolerance, so that a gap starting at zero after separation is not taken for a landing) in flight.
    fn locate_event(
        &mut self,
        step: &DenseStep,
        start: &PointValues,
        end: &PointValues,
    ) -> Option<f64> {
        let phase = self.dynamics.phase;
        if phase == Phase::Contact && !self.model.law.allows_separation() {
            return None;
        }
        let gap_tolerance = self.gap_tolerance;
        let event_value = |v: &PointValues| match phase {
            Phase::Contact => v.force,
            Phase::Flight => v.gap + gap_tolerance,
        };
        let near = phase == Phase::Flight || start.force.min(end.force) < 0.5 * self.model.weight();
        let interior_samples = if near {
            EVENT_SAMPLES_NEAR
        } else {
            EVENT_SAMPLES_FAR
        };
        let dynamics = &mut self.dynamics;
        find_crossing_with_ends(
            step,
            |t, y| event_value(&dynamics.values(t, y)),
            (event_value(start), event_value(end)),
            Crossing::Falling,
            interior_samples,
            self.event_tolerance,
            &mut self.scratch,
            &mut self.y_event,
        )
    }

    /// Applies the event at t to the state: separation starts a flight, a landing applies the contact law.
    fn switch_phase(&mut self, t: f64, y: &mut DVector<f64>) {
        let l = self.layout;
        let xi = self.xi(t);
        match self.dynamics.phase {
            Phase::Contact => {
                // Position and velocity are continuous at separation (paper Section 3).
                let s = self.dynamics.sums(t, y);
                y[l.u()] = s.w;
                y[l.ud()] = s.w_dot;
                self.dynamics.phase = Phase::Flight;
                self.run.events.push(Event {
                    kind: EventKind::Separation,
                    t,
                    xi,
                    impulse: None,
                });
                self.run.separations.push(Interval {
                    xi_start: xi,
                    xi_end: 1.0,
                    t_start: t,
                    t_end: self.t_end,
                });
            }
            Phase::Flight => {
                let s = self.dynamics.sums(t, y);
                let impact = Impact {
                    law: self.model.law,
                    restitution: self.model.restitution,
                    stick_speed: self.model.stick_speed,
                    unsprung_mass: self.model.unsprung_mass,
                    inverse_point_mass: s.psi_sq / self.model.beam_mass,
                };
                let landing = impact.landing(y[l.ud()], s.w_dot);
                // q̇⁺ = q̇⁻ − p Ψᵀ/(ρAL), u̇⁺ = u̇⁻ + p/m_u (Eq. 14, 16).
                let p = landing.impulse;
                for i in 0..l.n {
                    y[l.qd(i)] -= p * self.dynamics.kin.psi[i] / self.model.beam_mass;
                }
                y[l.ud()] += p / self.model.unsprung_mass;
                let kind = if landing.bounces {
                    // The mass leaves from the beam's surface with the reversed relative velocity.
                    y[l.u()] = s.w;
                    EventKind::Bounce
                } else {
                    self.dynamics.phase = Phase::Contact;
                    if let Some(open) = self.run.separations.last_mut() {
                        open.xi_end = xi;
                        open.t_end = t;
                    }
                    EventKind::Reattachment
                };
                self.run.events.push(Event {
                    kind,
                    t,
                    xi,
                    impulse: Some(p),
                });
                // After a landing the contact force may already be ≤ 0: then the oscillator leaves again at once
                // (docs/model.md "Leaving again at once, and the event bound"), counted against solver.max_events.
                if kind == EventKind::Reattachment
                    && self.dynamics.contact_force(t, y) <= 0.0
                    && self.run.events.len() < self.max_events
                {
                    self.switch_phase(t, y);
                }
            }
        }
    }

    /// Records the uniform samples that fall in the step up to `until`.
    fn sample_until(&mut self, step: &DenseStep, until: f64) {
        while let Some(&ts) = self.sample_times.get(self.next_sample) {
            if ts > until {
                break;
            }
            let mut y = std::mem::replace(&mut self.scratch, DVector::zeros(0));
            step.interpolate(ts.max(step.t0()), &mut y);
            self.record(ts, &y);
            self.scratch = y;
        }
    }

    /// Adds one sample (the next uniform time) to the series.
    fn record(&mut self, t: f64, y: &DVector<f64>) {
        let l = self.layout;
        let values = self.dynamics.values(t, y);
        let midspan = self.observe(y, &values);
        let u = values.w + values.gap;
        let series = &mut self.run.series;
        series.t.push(t);
        series.xi.push(self.model.position(t) / self.model.length);
        series.w_load.push(values.w);
        series.u.push(u);
        series.z.push(if self.model.has_sprung_mass() {
            y[l.z()]
        } else {
            u
        });
        series.contact_force.push(values.force);
        series.w_midspan.push(midspan);
        series
            .in_contact
            .push(self.dynamics.phase == Phase::Contact);
        series.modal.extend((0..l.n).map(|i| y[l.q(i)]));
        self.next_sample += 1;
    }

    /// Updates the extremes with a state and its values; returns the deflection at midspan (m).
    fn observe(&mut self, y: &DVector<f64>, values: &PointValues) -> f64 {
        let l = self.layout;
        let midspan: f64 = (0..l.n).map(|i| self.psi_midspan[i] * y[l.q(i)]).sum();
        let summary = &mut self.run.summary;
        summary.max_contact_force = summary.max_contact_force.max(values.force);
        summary.min_contact_force = summary.min_contact_force.min(values.force);
        summary.min_w_load = summary.min_w_load.min(values.w);
        summary.max_abs_w_midspan = summary.max_abs_w_midspan.max(midspan.abs());
        midspan
    }

    fn finish(mut self, t: f64, stats: Stats) -> Run {
        if self.run.complete {
            self.run.t_end = t;
        }
        let (t_stop, xi_stop) = (self.run.t_end, self.xi(self.run.t_end));
        for open in &mut self.run.separations {
            if open.t_end > t_stop {
                open.t_end = t_stop;
                open.xi_end = xi_stop;
            }
        }
        let summary = &mut self.run.summary;
        summary.separation_count = self.run.separations.len();
        summary.steps = stats.accepted;
        summary.rhs_evaluations = stats.rhs_evaluations;
        self.run
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn undamped_paper_case() -> Scenario {
        let mut s = Scenario::default();
        s.oscillator.damping = 0.0;
        s.solver.rtol = 1e-10;
        s.solver.atol = 1e-13;
        s
    }

    /// A flight state at x/L ≈ 0.4: the beam vibrating in its first modes, the unsprung mass 1 cm above it.
    fn flight_state(model: &Model) -> DVector<f64> {
        let l = Layout {
            n: model.modes.count(),
        };
        let mut y = DVector::zeros(l.dimension());
        for i in 0..l.n {
            let n = (i + 1) as f64;
            y[l.q(i)] = -2e-3 / (n * n);
            y[l.qd(i)] = 0.05 / n;
        }
        y[l.u()] = 0.01;
        y[l.ud()] = -0.3;
        y[l.z()] = 0.01 - 0.03;
        y[l.zd()] = 0.1;
        y
    }

    /// In flight without damping the beam's modal energy and the oscillator's energy are each conserved
    /// (docs/model.md "Energy balance"): they do not exchange energy while apart.
    #[test]
    fn energies_are_conserved_separately_in_flight() {
        let scenario = undamped_paper_case();
        let model = Model::new(&scenario).unwrap();
        let mut dynamics = Dynamics::new(&model);
        dynamics.phase = Phase::Flight;
        let y0 = flight_state(&model);
        let t0 = 0.018;
        let (beam0, osc0) = (model.beam_energy(&y0), model.oscillator_energy(&y0));
        let mut integrator = Dopri5::new(
            y0.len(),
            Tolerances {
                rtol: 1e-10,
                atol: 1e-13,
            },
        );
        integrator.reset(&mut dynamics, t0, &y0);
        while integrator.t() < t0 + 0.02 {
            integrator.step(&mut dynamics, t0 + 0.02).unwrap();
        }
        let y1 = integrator.y();
        let beam_drift = (model.beam_energy(y1) - beam0).abs() / beam0;
        let osc_drift = (model.oscillator_energy(y1) - osc0).abs() / osc0.abs();
        assert!(beam_drift < 1e-8, "beam energy drifted by {beam_drift:e}");
        assert!(
            osc_drift < 1e-8,
            "oscillator energy drifted by {osc_drift:e}"
        );
        // The check can fail: with contact the two energies do exchange.
        dynamics.phase = Phase::Contact;
        let mut y = y0.clone();
        let l = Layout {
            n: model.modes.count(),
        };
        y[l.u()] = 0.0;
        integrator.reset(&mut dynamics, t0, &y);
        while integrator.t() < t0 + 0.02 {
            integrator.step(&mut dynamics, t0 + 0.02).unwrap();
        }
        assert!(
            (model.beam_energy(integrator.y()) - model.beam_energy(&y)).abs()
                / model.beam_energy(&y)
                > 1e-3
        );
    }

    /// A plastic landing (Eq. 18): the impulse balances the unsprung mass's and the beam's modal momenta,
    /// u̇ = ẇ after it, and the kinetic energy lost is ½(u̇⁻ − ẇ⁻)²/(1/m_u + 1/M) (docs/model.md "Energy balance").
    #[test]
    fn plastic_landing_conserves_momentum_and_loses_the_predicted_energy() {
        let scenario = Scenario::default();
        let model = Model::new(&scenario).unwrap();
        let options = RunOptions::default();
        let mut sim = Simulation::new(&model, &scenario, &options);
        sim.dynamics.phase = Phase::Flight;
        let l = sim.layout;
        let t = 0.02;
        // Beam undeflected but moving (q = 0), so ẇ = Ψq̇ and all kinetic energy is in the listed terms.
        let mut y = DVector::zeros(l.dimension());
        for i in 0..l.n {
            y[l.qd(i)] = 0.04 / (i + 1) as f64;
        }
        let before = sim.dynamics.sums(t, &y);
        y[l.u()] = before.w;
        y[l.ud()] = before.w_dot - 1.5;
        // The spring at its static compression, pressing the unsprung mass down.
        y[l.z()] = before.w - model.sprung_mass * GRAVITY / model.stiffness;
        let psi = sim.dynamics.kin.psi.clone();
        let y_before = y.clone();
        sim.switch_phase(t, &mut y);

        let event = sim.run.events[0];
        assert_eq!(event.kind, EventKind::Reattachment);
        let p = event.impulse.unwrap();
        let m_u = model.unsprung_mass;
        let beam_mass = model.beam_mass;
        // Momentum: m_u Δu̇ = p and ρAL Δq̇ₙ = −p ψₙ for every mode.
        assert!((m_u * (y[l.ud()] - y_before[l.ud()]) - p).abs() < 1e-12);
        for i in 0..l.n {
            let modal = beam_mass * (y[l.qd(i)] - y_before[l.qd(i)]);
            assert!(
                (modal + p * psi[i]).abs() < 1e-12,
                "mode {i}: {modal} vs {}",
                -p * psi[i]
            );
        }
        // Velocities match after the impact.
        let after = sim.dynamics.sums(t, &y);
        assert!((y[l.ud()] - after.w_dot).abs() < 1e-12);
        // Energy: ½ρAL Σq̇² + ½m_u u̇².
        let kinetic = |y: &DVector<f64>| {
            0.5 * beam_mass * (0..l.n).map(|i| y[l.qd(i)].powi(2)).sum::<f64>()
                + 0.5 * m_u * y[l.ud()].powi(2)
        };
        let inverse_point_mass = before.psi_sq / beam_mass;
        let predicted = 0.5 * 1.5f64.powi(2) / (1.0 / m_u + inverse_point_mass);
        let lost = kinetic(&y_before) - kinetic(&y);
        assert!(
            (lost - predicted).abs() < 1e-9 * predicted,
            "lost {lost}, predicted {predicted}"
        );
    }

    /// The plastic impulse shrinks as the mode count grows: 1/M = ΣΨₙ²/(ρAL) has no finite limit (docs/model.md "Pitfalls").
    #[test]
    fn point_mass_of_the_beam_shrinks_with_the_mode_count() {
        let point_mass = |modes: usize| {
            let mut s = Scenario::default();
            s.beam.modes = modes;
            let model = Model::new(&s).unwrap();
            let mut psi = vec![0.0; modes];
            model.modes.values(0.37 * model.length, &mut psi);
            model.beam_mass / psi.iter().map(|p| p * p).sum::<f64>()
        };
        let (m10, m40, m160) = (point_mass(10), point_mass(40), point_mass(160));
        assert!(m10 > m40 && m40 > m160, "{m10} {m40} {m160}");
        // ΣΨₙ² ≈ N for √2 sin shapes at a generic point, so M ≈ ρAL/N.
        assert!((m160 * 160.0 / (20.245 * 4.5) - 1.0).abs() < 0.05);
    }

    /// A bilateral run never separates, and its contact force may go negative where a unilateral one would lift off.
    #[test]
    fn bilateral_contact_holds_through_negative_force() {
        let mut s = Scenario::default();
        s.contact.law = ContactLaw::Bilateral;
        let r = simulate(&s, &RunOptions::default()).unwrap();
        assert!(r.events.is_empty() && r.separations.is_empty());
        assert!(r.summary.min_contact_force < 0.0, "{:?}", r.summary);
    }

    /// Restitution bounces, and the stick rule ends the bouncing: the run completes within the event bound.
    #[test]
    fn restitution_bounces_then_sticks() {
        let mut s = Scenario::default();
        s.contact.law = ContactLaw::Restitution;
        s.contact.restitution = 0.7;
        let r = simulate(&s, &RunOptions::default()).unwrap();
        assert!(r.complete, "{:?}", r.warnings);
        assert!(
            r.events.iter().any(|e| e.kind == EventKind::Bounce),
            "{:?}",
            r.events
        );
    }

    /// A braking oscillator takes longer than L/v to cross.
    #[test]
    fn braking_lengthens_the_traverse() {
        let mut s = Scenario::default();
        s.oscillator.acceleration = -500.0;
        let model = Model::new(&s).unwrap();
        let v = s.speed();
        let t = model.exit_time();
        assert!((v * t - 250.0 * t * t - 4.5).abs() < 1e-12);
        assert!(t > 4.5 / v);
    }

    /// The event bound stops a run and says so.
    #[test]
    fn the_event_bound_stops_the_run_with_a_warning() {
        let mut s = Scenario::default();
        s.solver.max_events = 1;
        let r = simulate(&s, &RunOptions::default()).unwrap();
        assert!(!r.complete);
        assert_eq!(r.events.len(), 1);
        assert!(
            r.warnings[0].contains("solver.max_events"),
            "{:?}",
            r.warnings
        );
    }

    #[test]
    fn cancellation_is_reported() {
        let cancel = AtomicBool::new(true);
        let options = RunOptions {
            samples: 10,
            cancel: Some(&cancel),
        };
        assert!(matches!(
            simulate(&Scenario::default(), &options),
            Err(SimError::Cancelled)
        ));
    }
}
