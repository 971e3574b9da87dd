//! The model as a [`ModalSystem`] for the exact modal stepper ([`crate::integrate::modal`]), used for the weakly
//! coupled loads, whose force on the beam is a function of the state and not of its accelerations, when
//! `solver.method` is `modal`, or `auto` where it is the faster (docs/model.md "Hertz contact": how it is integrated):
//! - a Hertz contact: f = k_H δⁿ(1 + αδ̇) with δ = w + r − u, any number of wheels, any track profile;
//! - a one-mass sprung oscillator (m_u = 0, in bilateral contact): the spring and damper are the contact,
//!   f = k(w + r − z) + c(ẇ + ṙ − ż), and the sprung mass is the mass that carries it;
//! - a moving constant force: f = P, no vehicle to move.
//!
//! A moving mass in rigid contact is not weakly coupled (its force holds the beam's acceleration under it), nor is a
//! two-mass oscillator in rigid contact: DOP853 takes those.
//!
//! The wheels are seen through the [`Model`]: each wheel's place follows from its entry and exit times, and the running
//! surface under a wheel on the beam is what [`Model::point_sums`] puts there (w + r − r₀, ẇ + ẋr′) for an undeflected
//! beam. Off the beam a wheel is on the rigid slabs as the Model has it ([`ModalModel::off_beam`], the one place that
//! says so here).

use nalgebra::DVector;

use super::model::Model;
use crate::contact::Hertz;
use crate::integrate::{Modal, ModalSystem, Tolerances};
use crate::scenario::SolverMethod;
use crate::vehicle::{WeakCoupling, WheelVehicle};

/// What couples a wheel to the beam, for the weakly coupled loads.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Coupling {
    /// The Hertz (Hunt–Crossley) law on the compression w + r − u.
    Hertz(Hertz),
    /// A one-mass sprung oscillator in bilateral contact: the spring k (N/m) and damper c (N s/m) on w + r − z.
    Suspension { stiffness: f64, damping: f64 },
    /// A moving constant force P (N).
    Force(f64),
}

/// The model seen by the modal stepper.
pub(super) struct ModalModel<'m> {
    model: &'m Model,
    coupling: Coupling,
    wheels: Vec<WheelVehicle>,
    /// Whether each wheel is on the beam, since the last restart.
    on_beam: Vec<bool>,
    /// ψ″, which [`Model::point_sums`] fills and the stepper does not need.
    ddpsi: Vec<f64>,
    /// The state of a beam at rest, under which [`Model::point_sums`] gives the running surface alone.
    rest: DVector<f64>,
}

/// The fewest modes at which `auto` picks the modal stepper over DOP853, per load: where the modal stepper, whose step
/// follows the contact rather than ω_N, becomes the faster (benches/solver.rs; the measurements are in
/// docs/performance.md, "Hertz contact and the other weakly coupled loads"). Below these counts DOP853's step is set by
/// the tolerances anyway and its dense output is the cheaper; a train costs the modal stepper more a step (the forces
/// of all its wheels are solved together), so it pays from more modes.
const AUTO_MIN_MODES_HERTZ: usize = 40;
const AUTO_MIN_MODES_HERTZ_TRAIN: usize = 60;
const AUTO_MIN_MODES_WEAK: usize = 30;

impl Coupling {
    /// The coupling of the model's train and each wheel as the stepper propagates it, asked of each vehicle
    /// ([`crate::vehicle::Vehicle::modal_form`]): None if a vehicle has no such form, or if they are coupled unlike.
    fn of(model: &Model) -> Option<(Coupling, Vec<WheelVehicle>)> {
        let train = &model.train;
        let mut coupling = None;
        let mut wheels = Vec::with_capacity(train.contacts().len());
        for v in 0..train.vehicles() {
            let form = train.vehicle(v).modal_form(model.hertz.is_some())?;
            let this = match form.coupling {
                WeakCoupling::Force(force) => Coupling::Force(force),
                WeakCoupling::ContactLaw => Coupling::Hertz(model.hertz?),
                WeakCoupling::Suspension { stiffness, damping } => {
                    Coupling::Suspension { stiffness, damping }
                }
            };
            if coupling.is_some_and(|c| c != this) {
                return None;
            }
            coupling = Some(this);
            let first = train.slots(v).start;
            wheels.extend(form.wheels.into_iter().map(|w| w.shifted(first)));
        }
        Some((coupling?, wheels))
    }

    /// The fewest modes from which `auto` picks the modal stepper, for `wheels` wheels.
    fn auto_min_modes(self, wheels: usize) -> usize {
        match self {
            Coupling::Hertz(_) if wheels > 1 => AUTO_MIN_MODES_HERTZ_TRAIN,
            Coupling::Hertz(_) => AUTO_MIN_MODES_HERTZ,
            Coupling::Suspension { .. } | Coupling::Force(_) => AUTO_MIN_MODES_WEAK,
        }
    }
}

/// The modal stepper for the model, if `method` asks for it: `modal`, or `auto` for a weakly coupled load from the
/// mode count where it is faster than DOP853. Validation refuses `modal` for the other loads.
pub(super) fn stepper<'m>(
    model: &'m Model,
    method: SolverMethod,
    tolerances: Tolerances,
    max_step: f64,
) -> Option<Modal<ModalModel<'m>>> {
    let (coupling, wheels) = Coupling::of(model)?;
    let layout = model.layout();
    let wanted = match method {
        SolverMethod::Modal => true,
        SolverMethod::Auto => layout.n >= coupling.auto_min_modes(layout.wheels),
        _ => false,
    };
    if !wanted {
        return None;
    }
    let system = ModalModel {
        model,
        coupling,
        wheels,
        on_beam: vec![false; layout.wheels],
        ddpsi: vec![0.0; layout.n],
        rest: DVector::zeros(layout.dimension()),
    };
    Some(Modal::new(system, layout.dimension(), tolerances, max_step))
}

impl ModalModel<'_> {
    /// Whether wheel k is on the beam at t, as the event loop places it: from its entry (the lead wheel from t = 0)
    /// until its exit, both stepped to exactly.
    fn places_on_beam(&self, k: usize, t: f64) -> bool {
        let m = self.model;
        t >= m.entry_time_of(k) && t < m.exit_time_of(k)
    }

    /// A wheel off the beam as the Model treats it (`Dynamics::rhs`, docs/model.md "The slabs"): on a level track it
    /// rests on rigid level ground, the running surface at height 0 (a wheel's u there is [`Model::ground_level`], 0
    /// without a Hertz contact), its unsprung mass held at its level under a Hertz contact; a one-mass sprung
    /// oscillator's sprung mass rides the ground on its spring (its u slot, 0, is the ground), which is its contact law
    /// with ψ = 0. On a track profile the slab carries the running surface r(x) − r₀ ([`Model::slab_sums`]) and every
    /// wheel rides it by its contact law, held by none. A moving force is always held. Returns (held, [surface, rate]).
    fn off_beam(&self, wheel: usize, t: f64) -> (bool, [f64; 2]) {
        let m = self.model;
        if let Coupling::Force(_) = self.coupling {
            return (true, [0.0, 0.0]);
        }
        if m.profile.is_level() {
            let held = matches!(self.coupling, Coupling::Hertz(_));
            return (held, [0.0, 0.0]);
        }
        let s = m.slab_sums(t, m.wheel_travel(wheel, t));
        (false, [s.w, s.w_dot])
    }
}

impl ModalSystem for ModalModel<'_> {
    fn omega_sq(&self) -> &[f64] {
        &self.model.omega_sq
    }

    fn two_zeta_omega(&self) -> &[f64] {
        &self.model.two_zeta_omega
    }

    fn modal_mass(&self) -> f64 {
        self.model.beam_mass
    }

    fn wheels(&self) -> &[WheelVehicle] {
        &self.wheels
    }

    fn restart(&mut self, t: f64, held: &mut [bool]) {
        for (k, held) in held.iter_mut().enumerate() {
            let on_beam = self.places_on_beam(k, t);
            self.on_beam[k] = on_beam;
            *held = match self.coupling {
                // A moving force has no vehicle to move.
                Coupling::Force(_) => true,
                _ if on_beam => false,
                _ => self.off_beam(k, t).0,
            };
        }
    }

    fn shapes(&mut self, wheel: usize, t: f64, psi: &mut [f64], dpsi: &mut [f64]) -> [f64; 2] {
        if !self.on_beam[wheel] {
            psi.fill(0.0);
            dpsi.fill(0.0);
            return self.off_beam(wheel, t).1;
        }
        let m = self.model;
        let x = m.wheel_travel(wheel, t).clamp(0.0, m.length);
        let s = m.point_sums(t, x, &self.rest, psi, dpsi, &mut self.ddpsi);
        [s.w, s.w_dot]
    }

    fn wheel_velocity(&self, _wheel: usize, t: f64) -> f64 {
        self.model.velocity(t)
    }

    /// Hertz: f = k_H δⁿ (1 + α δ̇) for δ > 0 where that is positive, else 0 ([`Hertz::force`]); the one-mass sprung
    /// oscillator: f = kδ + cδ̇ of either sign (bilateral); a moving force: P. With the slopes.
    fn contact_force(&self, _wheel: usize, compression: f64, rate: f64) -> (f64, f64, f64) {
        match self.coupling {
            Coupling::Hertz(h) => {
                let force = h.force(compression, rate);
                if force <= 0.0 {
                    return (0.0, 0.0, 0.0);
                }
                let elastic = h.stiffness * compression.powf(h.exponent);
                let d_elastic = h.exponent * elastic / compression;
                (
                    force,
                    d_elastic * (1.0 + h.damping * rate),
                    elastic * h.damping,
                )
            }
            Coupling::Suspension { stiffness, damping } => {
                (stiffness * compression + damping * rate, stiffness, damping)
            }
            Coupling::Force(force) => (force, 0.0, 0.0),
        }
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::DVector;

    use super::*;
    use crate::beam::ModalBasis;
    use crate::integrate::{DenseOutput, Stepper};
    use crate::scenario::{ContactLaw, Scenario};
    use crate::simulation::dynamics::Dynamics;

    /// The balance of `dynamics.rs`'s `undamped_hertz_energy_balances_the_drive_work`, kept by the modal stepper: an
    /// undamped Hertz run (k_H = 1e10 N/m^1.5, 360 km/h, in contact and in flight) conserves beam + oscillator +
    /// contact energy k_H δⁿ⁺¹/(n + 1) up to the drive's work ∫ f ẋ w′ dt through the slope, integrated here by
    /// three-point Gauss–Legendre on eight parts of every step's dense output. The stepper crosses δ = 0 without the
    /// event loop, on its error control alone (the force is C¹ there for n = 1.5). Measured: off by 6.2e-9 J at most
    /// against a beam energy of up to 27 J and a drive work of 65 J (DOPRI5 at the same tolerances: 2.6e-9 J).
    #[test]
    fn undamped_hertz_energy_balances_the_drive_work() {
        let mut scenario = Scenario::default();
        scenario.oscillator.damping = 0.0;
        scenario.contact.law = ContactLaw::Hertz;
        scenario.contact.stiffness = 1e10;
        let m = Model::new(&scenario).unwrap();
        let l = m.layout();
        let mut dynamics = Dynamics::new(&m);
        let tolerances = Tolerances {
            rtol: 1e-11,
            atol: 1e-14,
        };
        let mut stepper =
            stepper(&m, SolverMethod::Modal, tolerances, m.exit_time() / 64.0).expect("hertz");
        let (mut psi, mut dpsi, mut ddpsi) = (vec![0.0; l.n], vec![0.0; l.n], vec![0.0; l.n]);
        let mut slope_power = |t: f64, y: &DVector<f64>, dynamics: &mut Dynamics| {
            let force = dynamics.values(t, y).force;
            m.modes
                .evaluate(m.position(t), &mut psi, &mut dpsi, &mut ddpsi);
            let slope: f64 = (0..l.n).map(|i| dpsi[i] * y[l.q(i)]).sum();
            force * m.velocity(t) * slope
        };
        let energy = |t: f64, y: &DVector<f64>, dynamics: &mut Dynamics| {
            let w = dynamics.values(t, y).w;
            m.beam_energy(y) + m.oscillator_energy(y) + m.contact_energy(w, y)
        };
        let y0 = m.initial_state();
        let e0 = energy(0.0, &y0, &mut dynamics);
        stepper.reset(&mut dynamics, 0.0, &y0);
        let (mut work, mut worst, mut largest, mut flew) = (0.0, 0.0_f64, 0.0_f64, false);
        let mut y = y0.clone();
        let nodes = [
            (0.5 - 0.5 * (0.6f64).sqrt(), 5.0 / 18.0),
            (0.5, 8.0 / 18.0),
            (0.5 + 0.5 * (0.6f64).sqrt(), 5.0 / 18.0),
        ];
        const PARTS: usize = 8;
        while stepper.t() < m.exit_time() {
            let step = stepper.step(&mut dynamics, m.exit_time()).unwrap();
            let (t0, t1) = (step.t0(), step.t1());
            let part = (t1 - t0) / PARTS as f64;
            for p in 0..PARTS {
                for (node, weight) in nodes {
                    let t = t0 + (p as f64 + node) * part;
                    step.interpolate(t, &mut y);
                    work += weight * part * slope_power(t, &y, &mut dynamics);
                }
            }
            let y1 = stepper.y().clone();
            flew |= dynamics.values(t1, &y1).gap > 0.0;
            largest = largest.max(m.beam_energy(&y1));
            worst = worst.max((energy(t1, &y1, &mut dynamics) - e0 - work).abs());
        }
        assert!(flew, "the run should separate");
        assert!(
            work.abs() > 1.0 * largest,
            "work {work}, beam energy {largest}"
        );
        eprintln!(
            "energy balance off by {worst:e} J at most, beam energy up to {largest} J, work {work} J"
        );
        assert!(
            worst < 1e-8 * largest,
            "energy balance off by {worst:e} J (beam energy {largest:e} J)"
        );
    }
}
