//! A landing's impulses by the contact law (docs/model.md "Landing laws" and "Trains"): one wheel alone by the closed
//! form, several (or one with others held in rigid contact) by the K×K system (I + μG) p = b solved through nalgebra's
//! Cholesky ([`super::dynamics::solve_coupled`]), with the held wheels that would be pulled released, and the event
//! bound kept.

use nalgebra::DVector;

use super::dynamics::Place;
use super::event_loop::Simulation;
use super::run::EventKind;
use crate::contact::Impact;
use crate::scenario::ContactLaw;

impl Simulation<'_, '_> {
    /// The wheels of `landing` (in flight, gap closed) land at t by the contact law (docs/model.md "Landing laws" and
    /// "Trains").
    ///
    /// Velocity matching: each takes the beam's displacement and velocity, no impulse. Plastic and restitution: the
    /// impulses p of the landing wheels and of every wheel held in rigid contact solve (I + μG) p = b with
    /// b = −m_u (1 + e) (u̇ − ẇ)⁻ for a landing wheel (e = 0 plastic, or a landing slower than the stick speed) and
    /// b = 0 for a held one (its relative velocity stays 0): after them the landing wheel's relative velocity is −e
    /// times what it was. A held wheel whose impulse comes out negative would be pulled onto the beam: it is released
    /// instead (it separates, with its velocity before the landing), the most negative first, and the rest solved
    /// again, unless it would leave slower than `contact.stick_speed`: then it stays held, with its small pulling
    /// impulse (without that rule two wheels close together release each other at every landing, and their landings
    /// chatter forever). One wheel landing alone has the closed form (Eq. 18) of [`Impact::landing`].
    ///
    /// A wheel landing on a slab meets rigid ground (ΨΨᵀ = 0, an infinite point mass): its impulse is the closed form
    /// with 1/M = 0, p = m_u (1 + e)(ẇ − u̇)⁻ with ẇ the slab surface's rate ẋ r′, and it touches no other wheel.
    pub(super) fn land(&mut self, t: f64, y: &mut DVector<f64>, landing: &[usize]) {
        let (on_beam, on_slab): (Vec<usize>, Vec<usize>) = landing
            .iter()
            .partition(|&&k| self.dynamics.places[k] == Place::OnBeam);
        for k in on_slab {
            self.land_on(t, y, &[k]);
        }
        if !on_beam.is_empty() {
            self.land_on(t, y, &on_beam);
        }
    }

    /// Stops the run at a landing whose releases would pass `solver.max_events` (docs/model.md "Trains": the event
    /// bound).
    fn stop_at_releases(&mut self, t: f64, landing: &[usize], released: usize) {
        let left = self.max_events.saturating_sub(self.phase_events);
        let why = format!(
            "the event bound solver.max_events = {} would be passed by the landing of wheel {} there, which releases \
             {released} held wheel{} ({} events, {left} left; raise solver.max_events)",
            self.max_events,
            landing
                .iter()
                .map(|k| k.to_string())
                .collect::<Vec<_>>()
                .join(", "),
            if released == 1 { "" } else { "s" },
            released + landing.len(),
        );
        self.stop(t, why);
    }

    /// [`Simulation::land`] of wheels all on the beam, or of one wheel on a slab.
    fn land_on(&mut self, t: f64, y: &mut DVector<f64>, landing: &[usize]) {
        let l = self.layout;
        let m = self.model;
        let train = &m.train;
        if m.law == ContactLaw::VelocityMatching {
            for &k in landing {
                let s = self.dynamics.sums[k];
                y[train.u(k)] = s.w;
                y[train.u_dot(k)] = s.w_dot;
                self.end_flight(t, k);
                self.push_event(EventKind::Reattachment, t, k, Some(0.0));
            }
            return;
        }
        // Each wheel's mass against the beam's point under it, 1/M = ΣΨₙ²/(ρAL).
        let impact = |k: usize, inverse_point_mass: f64| Impact {
            law: m.law,
            restitution: m.restitution,
            stick_speed: m.stick_speed,
            unsprung_mass: train.contact(k).mass,
            inverse_point_mass,
        };
        let bounces: Vec<bool> = landing
            .iter()
            .map(|&k| {
                let s = self.dynamics.sums[k];
                impact(k, s.psi_sq / m.beam_mass)
                    .landing(y[train.u_dot(k)], s.w_dot)
                    .bounces
            })
            .collect();
        let on_beam = self.dynamics.places[landing[0]] == Place::OnBeam;
        let mut held: Vec<usize> = (0..l.wheels)
            .filter(|&k| {
                on_beam && self.dynamics.places[k] == Place::OnBeam && self.dynamics.rigidly_held(k)
            })
            .collect();
        if let ([k], []) = (landing, held.as_slice()) {
            // The closed form, as one wheel always had it (q̇⁺ = q̇⁻ − p Ψᵀ/(ρAL), u̇⁺ = u̇⁻ + p/m_u, Eq. 14, 16).
            let s = self.dynamics.sums[*k];
            let p = impact(*k, s.psi_sq / m.beam_mass)
                .landing(y[train.u_dot(*k)], s.w_dot)
                .impulse;
            self.finish_landing(t, y, landing, &bounces, &[], &[p]);
            return;
        }
        let mut impulses = self.landing_impulses(y, landing, &bounces, &held);
        let mut released = Vec::new();
        loop {
            let pulled = (landing.len()..impulses.len())
                .filter(|&r| impulses[r] < 0.0)
                .min_by(|&a, &b| impulses[a].total_cmp(&impulses[b]));
            let Some(r) = pulled else { break };
            let k = held[r - landing.len()];
            let without: Vec<usize> = held.iter().copied().filter(|&j| j != k).collect();
            let trial = self.landing_impulses(y, landing, &bounces, &without);
            // Released, wheel k keeps its velocity while the beam under it moves by −Σ_i G_ki p_i/(ρAL).
            let psi_k = self.dynamics.psi(k);
            let lift: f64 = landing
                .iter()
                .chain(&without)
                .zip(&trial)
                .map(|(&i, &p)| {
                    let g: f64 = psi_k
                        .iter()
                        .zip(self.dynamics.psi(i))
                        .map(|(a, b)| a * b)
                        .sum();
                    g * p / m.beam_mass
                })
                .sum();
            if lift < m.stick_speed {
                // It would leave slower than the stick speed: it stays held (so that releases and landings of
                // neighbouring wheels cannot chatter forever), and its small pulling impulse keeps it on the beam.
                break;
            }
            released.push(k);
            held = without;
            impulses = trial;
        }
        // Every release is a separation: with too few events left for them and the landing, the run stops before
        // the landing rather than hold a wheel that would be pulled.
        if self.phase_events + released.len() + landing.len() > self.max_events
            && !released.is_empty()
        {
            self.stop_at_releases(t, landing, released.len());
            return;
        }
        for k in released {
            self.separate(t, y, k);
        }
        self.finish_landing(t, y, landing, &bounces, &held, &impulses);
    }

    /// The impulses of a landing (see [`Simulation::land`]) of the wheels `landing` with the wheels `held` held, in
    /// that order.
    fn landing_impulses(
        &mut self,
        y: &DVector<f64>,
        landing: &[usize],
        bounces: &[bool],
        held: &[usize],
    ) -> Vec<f64> {
        let m = self.model;
        let scratch = &mut self.impulses;
        scratch.wheels.clear();
        scratch.values.clear();
        for (&k, &bounce) in landing.iter().zip(bounces) {
            let e = if bounce { m.restitution } else { 0.0 };
            let relative = y[m.train.u_dot(k)] - self.dynamics.sums[k].w_dot;
            scratch.wheels.push(k);
            scratch
                .values
                .push(-m.train.contact(k).mass * (1.0 + e) * relative);
        }
        scratch.wheels.extend_from_slice(held);
        scratch.values.extend(held.iter().map(|_| 0.0));
        if !self
            .dynamics
            .solve_for(&scratch.wheels, &mut scratch.values)
        {
            // A non-finite state: the impulses are not numbers, and the integrator reports the failure.
            scratch.values.fill(f64::NAN);
        }
        scratch.values.clone()
    }

    /// Applies a landing's impulses (landing wheels first, then the held ones) and records the landing wheels'
    /// events, then each held wheel's impulse as a `held-impulse` event (docs/model.md "Trains").
    fn finish_landing(
        &mut self,
        t: f64,
        y: &mut DVector<f64>,
        landing: &[usize],
        bounces: &[bool],
        held: &[usize],
        impulses: &[f64],
    ) {
        let train = &self.model.train;
        for (r, &k) in landing.iter().chain(held).enumerate() {
            self.dynamics.apply_impulse(y, k, impulses[r]);
        }
        for (r, (&k, &bounce)) in landing.iter().zip(bounces).enumerate() {
            let p = impulses[r];
            let (vehicle, c, state) = train.at_mut(k, y.as_mut_slice());
            vehicle.apply_impulse(state, c, p);
            let kind = if bounce {
                // The mass leaves from the beam's surface with the reversed relative velocity.
                y[train.u(k)] = self.dynamics.sums[k].w;
                EventKind::Bounce
            } else {
                self.end_flight(t, k);
                EventKind::Reattachment
            };
            self.push_event(kind, t, k, Some(p));
        }
        for (r, &k) in held.iter().enumerate() {
            self.push_event(
                EventKind::HeldImpulse,
                t,
                k,
                Some(impulses[landing.len() + r]),
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::DVector;

    use super::*;
    use crate::scenario::{GRAVITY, Scenario};
    use crate::simulation::dynamics::Phase;
    use crate::simulation::model::Model;
    use crate::simulation::{RunOptions, simulate};

    /// A plastic landing (Eq. 18): the impulse balances the unsprung mass's and the beam's modal momenta,
    /// u̇ = ẇ after it, and the kinetic energy lost is ½(u̇⁻ − ẇ⁻)²/(1/m_u + 1/M) (docs/model.md "Energy balance").
    #[test]
    fn plastic_landing_conserves_momentum_and_loses_the_predicted_energy() {
        let scenario = Scenario::default();
        let model = Model::new(&scenario).unwrap();
        let options = RunOptions::default();
        let mut sim = Simulation::new(&model, &scenario, &options);
        sim.dynamics.phases[0] = Phase::Flight;
        let l = sim.layout;
        let t = 0.02;
        // Beam undeflected but moving (q = 0), so ẇ = Ψq̇ and all kinetic energy is in the listed terms.
        let mut y = DVector::zeros(l.dimension());
        for i in 0..l.n {
            y[l.qd(i)] = 0.04 / (i + 1) as f64;
        }
        let before = sim.dynamics.sums(t, &y);
        y[l.u(0)] = before.w;
        y[l.ud(0)] = before.w_dot - 1.5;
        // The spring at its static compression, pressing the unsprung mass down.
        y[l.z(0)] =
            before.w - scenario.oscillator.sprung_mass * GRAVITY / scenario.oscillator.stiffness;
        let psi = sim.dynamics.psi(0).to_vec();
        let y_before = y.clone();
        sim.dynamics.evaluate(t, &y);
        sim.land(t, &mut y, &[0]);

        let event = sim.run.events[0];
        assert_eq!(event.kind, EventKind::Reattachment);
        let p = event.impulse.unwrap();
        let m_u = model.train.contact(0).mass;
        let beam_mass = model.beam_mass;
        // Momentum: m_u Δu̇ = p and ρAL Δq̇ₙ = −p ψₙ for every mode.
        assert!((m_u * (y[l.ud(0)] - y_before[l.ud(0)]) - p).abs() < 1e-12);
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
        assert!((y[l.ud(0)] - after.w_dot).abs() < 1e-12);
        // Energy: ½ρAL Σq̇² + ½m_u u̇².
        let kinetic = |y: &DVector<f64>| {
            0.5 * beam_mass * (0..l.n).map(|i| y[l.qd(i)].powi(2)).sum::<f64>()
                + 0.5 * m_u * y[l.ud(0)].powi(2)
        };
        let inverse_point_mass = before.psi_sq / beam_mass;
        let predicted = 0.5 * 1.5f64.powi(2) / (1.0 / m_u + inverse_point_mass);
        let lost = kinetic(&y_before) - kinetic(&y);
        assert!(
            (lost - predicted).abs() < 1e-9 * predicted,
            "lost {lost}, predicted {predicted}"
        );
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

    /// A train of three wheels, all on the beam at t, the lead one (0) in flight and about to land, the others in
    /// rigid contact: the lead wheel at 0.25 L, the others at `held` (x/L).
    fn landing_among_held_wheels(held: [f64; 2]) -> (Model, Scenario, f64, DVector<f64>) {
        let mut scenario = Scenario::default();
        let length = scenario.beam.length;
        // The wheel furthest along leads; the offsets are the others' distances behind it.
        let mut positions = [0.25, held[0], held[1]];
        positions.sort_by(|a, b| b.total_cmp(a));
        let lead = positions[0];
        scenario.train.offsets = positions.iter().map(|&xi| (lead - xi) * length).collect();
        let model = Model::new(&scenario).unwrap();
        let t = lead * length / scenario.speed();
        let l = model.layout();
        let mut y = model.initial_state();
        for i in 0..l.n {
            let n = (i + 1) as f64;
            y[l.q(i)] = -2e-3 / (n * n);
            y[l.qd(i)] = 0.04 / n;
        }
        (model, scenario, t, y)
    }

    /// Momentum balance of a landing with other wheels held on the beam: the impulses p_i of the landing wheel and of
    /// the held ones change the beam's modal momenta by ρAL Δq̇ₙ = −Σ p_i ψₙ(x_i) and each unsprung mass's by
    /// m_u Δu̇_i = p_i (a held mass moves with the beam: Δẇ_i = p_i/m_u); after it the landing wheel moves with the
    /// beam (plastic) and every held one still does. Wheels at x/L 0.25 (landing), 0.75 and 0.6: with 10 modes
    /// G(0.25, 0.75) < 0, so the landing lifts the beam under the 0.75 wheel and its impulse is positive; here both held
    /// impulses come out positive and both stay held.
    #[test]
    fn a_landing_with_wheels_held_balances_momentum() {
        let (model, scenario, t, mut y) = landing_among_held_wheels([0.75, 0.6]);
        let options = RunOptions::default();
        let mut sim = Simulation::new(&model, &scenario, &options);
        sim.dynamics.places = vec![Place::OnBeam; 3];
        sim.dynamics.phases = vec![Phase::Contact; 3];
        let landing = sim_wheel_of(&sim, 0.25, t);
        sim.dynamics.phases[landing] = Phase::Flight;
        let l = sim.layout;
        sim.dynamics.evaluate(t, &y);
        let before: Vec<(f64, f64)> = (0..3)
            .map(|k| (sim.dynamics.sums[k].w, sim.dynamics.sums[k].w_dot))
            .collect();
        y[l.u(landing)] = before[landing].0;
        y[l.ud(landing)] = before[landing].1 - 1.5;
        let psi: Vec<Vec<f64>> = (0..3).map(|k| sim.dynamics.psi(k).to_vec()).collect();
        let y_before = y.clone();
        sim.dynamics.evaluate(t, &y);
        sim.land(t, &mut y, &[landing]);
        // The landing, then each held wheel's impulse as a `held-impulse` event; checked against the held masses'
        // velocity balance below.
        assert_eq!(sim.run.events.len(), 3, "{:?}", sim.run.events);
        let event = sim.run.events[0];
        assert_eq!(
            (event.kind, event.wheel),
            (EventKind::Reattachment, landing)
        );
        sim.dynamics.evaluate(t, &y);
        let after: Vec<f64> = (0..3).map(|k| sim.dynamics.sums[k].w_dot).collect();
        let m_u = model.train.contact(0).mass;
        let mut impulses = [0.0; 3];
        for k in 0..3 {
            impulses[k] = if k == landing {
                event.impulse.unwrap()
            } else {
                assert_eq!(
                    sim.dynamics.phases[k],
                    Phase::Contact,
                    "wheel {k} stays held"
                );
                let recorded = sim.run.events[1..]
                    .iter()
                    .find(|e| e.wheel == k)
                    .expect("a held-impulse event");
                assert_eq!(recorded.kind, EventKind::HeldImpulse);
                let balance = m_u * (after[k] - before[k].1);
                assert!(
                    (recorded.impulse.unwrap() - balance).abs() < 1e-12,
                    "wheel {k}: recorded {:?}, momentum balance {balance}",
                    recorded.impulse
                );
                balance
            };
        }
        assert!(impulses.iter().all(|&p| p > 0.0), "{impulses:?}");
        // Held impulses do not count against solver.max_events.
        assert_eq!(sim.phase_events, 1);
        assert!(
            (m_u * (y[l.ud(landing)] - y_before[l.ud(landing)]) - impulses[landing]).abs() < 1e-12
        );
        for i in 0..l.n {
            let modal = model.beam_mass * (y[l.qd(i)] - y_before[l.qd(i)]);
            let expected: f64 = -(0..3).map(|k| impulses[k] * psi[k][i]).sum::<f64>();
            assert!(
                (modal - expected).abs() < 1e-10 * impulses[landing],
                "mode {i}: {modal} vs {expected}"
            );
        }
        assert!((y[l.ud(landing)] - after[landing]).abs() < 1e-12);
    }

    /// The wheel whose offset puts it at x/L = xi at t.
    fn sim_wheel_of(sim: &Simulation, xi: f64, t: f64) -> usize {
        (0..3)
            .min_by(|&a, &b| {
                let d = |k| (sim.model.wheel_travel(k, t) / sim.model.length - xi).abs();
                d(a).total_cmp(&d(b))
            })
            .unwrap()
    }

    /// A held wheel near the landing one (x/L 0.3, G > 0) would be pulled down with the beam: its impulse comes out
    /// negative, so it is released (it separates with its velocity from before the landing, no impulse), and the
    /// landing is solved again without it; the other held wheel (0.75) stays.
    #[test]
    fn a_held_wheel_that_would_be_pulled_is_released() {
        let (model, scenario, t, mut y) = landing_among_held_wheels([0.75, 0.3]);
        let options = RunOptions::default();
        let mut sim = Simulation::new(&model, &scenario, &options);
        sim.dynamics.places = vec![Place::OnBeam; 3];
        sim.dynamics.phases = vec![Phase::Contact; 3];
        let (landing, near, far) = (
            sim_wheel_of(&sim, 0.25, t),
            sim_wheel_of(&sim, 0.3, t),
            sim_wheel_of(&sim, 0.75, t),
        );
        sim.dynamics.phases[landing] = Phase::Flight;
        let l = sim.layout;
        sim.dynamics.evaluate(t, &y);
        let near_before = sim.dynamics.sums[near];
        y[l.u(landing)] = sim.dynamics.sums[landing].w;
        y[l.ud(landing)] = sim.dynamics.sums[landing].w_dot - 1.5;
        sim.dynamics.evaluate(t, &y);
        sim.land(t, &mut y, &[landing]);
        let kinds: Vec<(EventKind, usize)> =
            sim.run.events.iter().map(|e| (e.kind, e.wheel)).collect();
        assert_eq!(
            kinds,
            [
                (EventKind::Separation, near),
                (EventKind::Reattachment, landing),
                (EventKind::HeldImpulse, far)
            ]
        );
        assert_eq!(sim.dynamics.phases[near], Phase::Flight);
        assert_eq!(sim.dynamics.phases[far], Phase::Contact);
        assert_eq!(
            sim.run.events.last().map(|e| (e.kind, e.wheel)),
            Some((EventKind::HeldImpulse, far))
        );
        assert_eq!(y[l.ud(near)], near_before.w_dot);
        // Released, its gap opens: the beam under it now moves down faster than it does.
        sim.dynamics.evaluate(t, &y);
        assert!(sim.dynamics.values[near].gap_rate > 0.0);
        assert_eq!(sim.run.separations.len(), 1);
    }

    /// A landing that releases a held wheel takes two events (the release's separation and the landing): with one
    /// event left the run stops there, before the landing (no wheel is held that would be pulled, and no event is
    /// recorded past the bound), and says why; with two left it lands.
    #[test]
    fn releases_at_a_landing_cannot_pass_the_event_bound() {
        for (max_events, applied) in [(1, false), (2, true)] {
            let (model, scenario, t, mut y) = landing_among_held_wheels([0.75, 0.3]);
            let options = RunOptions::default();
            let mut sim = Simulation::new(&model, &scenario, &options);
            sim.max_events = max_events;
            sim.dynamics.places = vec![Place::OnBeam; 3];
            sim.dynamics.phases = vec![Phase::Contact; 3];
            let (landing, near) = (sim_wheel_of(&sim, 0.25, t), sim_wheel_of(&sim, 0.3, t));
            sim.dynamics.phases[landing] = Phase::Flight;
            let l = sim.layout;
            sim.dynamics.evaluate(t, &y);
            y[l.u(landing)] = sim.dynamics.sums[landing].w;
            y[l.ud(landing)] = sim.dynamics.sums[landing].w_dot - 1.5;
            sim.dynamics.evaluate(t, &y);
            let y_before = y.clone();
            sim.land(t, &mut y, &[landing]);
            assert_eq!(sim.run.complete, applied, "{:?}", sim.run.warnings);
            if applied {
                assert_eq!(sim.phase_events, 2);
                continue;
            }
            assert!(sim.run.events.is_empty(), "{:?}", sim.run.events);
            assert_eq!(y, y_before);
            assert_eq!(sim.dynamics.phases[near], Phase::Contact);
            let warning = &sim.run.warnings[0];
            assert!(
                warning.starts_with(&format!(
                    "the event bound solver.max_events = 1 would be passed by the landing of wheel {landing} there, \
                     which releases 1 held wheel (2 events, 1 left; raise solver.max_events) at t = "
                )),
                "{warning}"
            );
        }
    }

    /// A landing of one wheel and the separation of another at the same instant: the separation first (the wheel
    /// carries no force, so it takes no impulse and is not held), then the landing with no wheel held, so the beam's
    /// momentum changes by the landing wheel's impulse alone.
    #[test]
    fn a_separation_and_a_landing_at_one_instant_separate_first() {
        let (model, scenario, t, mut y) = landing_among_held_wheels([0.75, 0.6]);
        let options = RunOptions::default();
        let mut sim = Simulation::new(&model, &scenario, &options);
        sim.dynamics.places = vec![Place::OnBeam; 3];
        sim.dynamics.phases = vec![Phase::Contact; 3];
        let (landing, leaving, other) = (
            sim_wheel_of(&sim, 0.25, t),
            sim_wheel_of(&sim, 0.75, t),
            sim_wheel_of(&sim, 0.6, t),
        );
        // Only two wheels on the beam: the third waits on the approach.
        sim.dynamics.places[other] = Place::Approach;
        sim.dynamics.phases[landing] = Phase::Flight;
        let l = sim.layout;
        sim.dynamics.evaluate(t, &y);
        // Lands: 1 µm into the beam, closing at 1.5 m/s.
        y[l.u(landing)] = sim.dynamics.sums[landing].w - 1e-6;
        y[l.ud(landing)] = sim.dynamics.sums[landing].w_dot - 1.5;
        // Separates: its spring stretched 1 m upward pulls the unsprung mass off (force < 0).
        y[l.z(leaving)] = sim.dynamics.sums[leaving].w + 1.0;
        sim.dynamics.evaluate(t, &y);
        assert!(sim.dynamics.values[leaving].force < 0.0);
        let psi = sim.dynamics.psi(landing).to_vec();
        let y_before = y.clone();
        sim.apply_events(t, &mut y);
        let kinds: Vec<(EventKind, usize)> =
            sim.run.events.iter().map(|e| (e.kind, e.wheel)).collect();
        assert_eq!(
            kinds,
            [
                (EventKind::Separation, leaving),
                (EventKind::Reattachment, landing)
            ]
        );
        let p = sim.run.events[1].impulse.unwrap();
        assert!(p > 0.0);
        for i in 0..l.n {
            let modal = model.beam_mass * (y[l.qd(i)] - y_before[l.qd(i)]);
            assert!((modal + p * psi[i]).abs() < 1e-12, "mode {i}");
        }
        // The lone landing is the closed form (Eq. 18): p = (ẇ − u̇)/(1/m_u + ΣΨ²/ρAL).
        let psi_sq: f64 = psi.iter().map(|x| x * x).sum();
        let closed = 1.5 / (1.0 / model.train.contact(0).mass + psi_sq / model.beam_mass);
        assert!((p - closed).abs() < 1e-12 * closed, "{p} vs {closed}");
    }

    /// The stick rule of a held wheel: a landing so slow (1 mm/s) that the held neighbour would leave slower than
    /// contact.stick_speed keeps it held, with a small pulling impulse, and momentum still balances.
    #[test]
    fn a_held_wheel_barely_lifted_stays_held() {
        let (model, scenario, t, mut y) = landing_among_held_wheels([0.75, 0.3]);
        let options = RunOptions::default();
        let mut sim = Simulation::new(&model, &scenario, &options);
        sim.dynamics.places = vec![Place::OnBeam; 3];
        sim.dynamics.phases = vec![Phase::Contact; 3];
        let (landing, near) = (sim_wheel_of(&sim, 0.25, t), sim_wheel_of(&sim, 0.3, t));
        sim.dynamics.phases[landing] = Phase::Flight;
        let l = sim.layout;
        sim.dynamics.evaluate(t, &y);
        let near_before = sim.dynamics.sums[near].w_dot;
        y[l.u(landing)] = sim.dynamics.sums[landing].w;
        y[l.ud(landing)] = sim.dynamics.sums[landing].w_dot - 1e-3;
        sim.dynamics.evaluate(t, &y);
        sim.land(t, &mut y, &[landing]);
        // The landing and the two held wheels' impulses.
        assert_eq!(sim.run.events.len(), 3, "{:?}", sim.run.events);
        assert_eq!(sim.dynamics.phases[near], Phase::Contact);
        sim.dynamics.evaluate(t, &y);
        // Held, it moves with the beam, whose velocity under it the landing changed by p_near/m_u < 0.
        let p_near = model.train.contact(0).mass * (sim.dynamics.sums[near].w_dot - near_before);
        assert!(
            p_near < 0.0 && p_near > -model.train.contact(0).mass * model.stick_speed,
            "{p_near}"
        );
        let recorded = sim.run.events.iter().find(|e| e.wheel == near).unwrap();
        assert_eq!(recorded.kind, EventKind::HeldImpulse);
        assert!(
            (recorded.impulse.unwrap() - p_near).abs() < 1e-12,
            "{recorded:?} vs {p_near}"
        );
    }
}
