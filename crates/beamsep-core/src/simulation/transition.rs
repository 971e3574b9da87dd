//! The phase and place transitions of the wheels: the events due at an instant (separations, landings, leaving again
//! at once, a Hertz contact's phase switches), each wheel's entry onto the beam and exit from it, and the events and
//! flight intervals they record. The impulses of a landing are in [`super::landing`].

use nalgebra::DVector;

use super::dynamics::{Phase, Place};
use super::event_functions::EventFunctions;
use super::event_loop::Simulation;
use super::run::{Event, EventKind, Interval};
use super::schedule::Transition;
use crate::scenario::ContactLaw;

/// The slope jump (dimensionless) below which a wheel entering the beam is taken to meet a surface as fast as the one
/// it leaves: the rates are v·w′ at the end, and at a clamped end w′ = 0, where the modal sum leaves a round-off of
/// about 10⁻¹⁷ m/s that a comparison with `==` took for a jump (a flight and an impact at an entry under load).
const ENTRY_SLOPE_TOLERANCE: f64 = 1e-12;

/// Whether the surface's rate jumps from `before` (the approach slab, or the wheel's own) to `after` (the beam's end)
/// as a wheel moving at `speed` (m/s) enters: by more than [`ENTRY_SLOPE_TOLERANCE`] of its speed, or of the rates
/// themselves where they are larger.
fn rate_jumps(before: f64, after: f64, speed: f64) -> bool {
    let scale = speed.abs().max(before.abs()).max(after.abs());
    (after - before).abs() > ENTRY_SLOPE_TOLERANCE * scale
}

impl Simulation<'_, '_> {
    /// Applies the events due at t to the state (every wheel's values evaluated at (t, y)). A wheel's event is due
    /// when its event function is at or below zero there (the one whose root was found, and any other that crossed
    /// within the same located instant). In this order:
    /// 1. the wheels in rigid contact that are due separate (they carry no force, so no impulse);
    /// 2. the wheels in flight that are due land together, by the contact law, with every wheel still in rigid
    ///    contact held on the beam ([`Simulation::land`]);
    /// 3. any wheel in rigid contact whose force is now ≤ 0 leaves at once, the most pulling first, the forces solved
    ///    again after each (docs/model.md "Leaving again at once, and the event bound"), while events are left.
    pub(super) fn apply_events(&mut self, t: f64, y: &mut DVector<f64>) {
        let wheels = self.layout.wheels;
        let due: Vec<usize> = {
            let (dynamics, functions) = (&self.dynamics, self.event_functions);
            let values = &dynamics.values;
            let value = |k: usize| functions.value(dynamics, k, &values[k]);
            let candidates = (0..wheels).filter(|&k| EventFunctions::may_have_event(dynamics, k));
            let mut due: Vec<usize> = candidates.clone().filter(|&k| value(k) <= 0.0).collect();
            if due.is_empty() {
                // The root located to its tolerance on the near side: the wheel whose function is least there.
                due.extend(candidates.min_by(|&a, &b| value(a).total_cmp(&value(b))));
            }
            due
        };
        if self.model.hertz.is_some() {
            for k in due {
                self.switch_compliant_phase(t, k);
            }
            return;
        }
        let (separating, landing): (Vec<usize>, Vec<usize>) = due
            .into_iter()
            .partition(|&k| self.dynamics.phases[k] == Phase::Contact);
        for k in separating {
            self.separate(t, y, k);
        }
        if !landing.is_empty() {
            self.land(t, y, &landing);
            if !self.run.complete {
                // The event bound stopped the run at the landing.
                return;
            }
        }
        self.leave_while_pulling(t, y);
    }

    /// Wheel k separates at t: position and velocity are continuous (paper Section 3), u = w, u̇ = ẇ.
    pub(super) fn separate(&mut self, t: f64, y: &mut DVector<f64>, k: usize) {
        let train = &self.model.train;
        let s = self.dynamics.sums[k];
        y[train.u(k)] = s.w;
        y[train.u_dot(k)] = s.w_dot;
        self.start_flight(t, k);
    }

    /// Step 3 of [`Simulation::apply_events`]: wheels in rigid contact with a force ≤ 0 leave, one at a time.
    pub(super) fn leave_while_pulling(&mut self, t: f64, y: &mut DVector<f64>) {
        if !self.model.law.allows_separation() {
            return;
        }
        while self.phase_events < self.max_events {
            self.dynamics.evaluate(t, y);
            let pulling = (0..self.layout.wheels)
                .filter(|&k| self.dynamics.rigidly_held(k) && self.dynamics.values[k].force <= 0.0)
                .min_by(|&a, &b| {
                    self.dynamics.values[a]
                        .force
                        .total_cmp(&self.dynamics.values[b].force)
                });
            match pulling {
                Some(k) => self.separate(t, y, k),
                None => break,
            }
        }
        self.dynamics.evaluate(t, y);
    }

    /// Records an event of wheel k at t; all but a `held-impulse` count against `solver.max_events`.
    pub(super) fn push_event(
        &mut self,
        kind: EventKind,
        t: f64,
        wheel: usize,
        impulse: Option<f64>,
    ) {
        if kind != EventKind::HeldImpulse {
            self.phase_events += 1;
        }
        let xi = self.dynamics.wheel_xi(wheel, t);
        self.run.events.push(Event {
            kind,
            wheel,
            t,
            xi,
            impulse,
        });
    }

    /// Wheel k separates at t: the flight phase starts, with its event and an interval open to its exit.
    fn start_flight(&mut self, t: f64, k: usize) {
        self.dynamics.phases[k] = Phase::Flight;
        self.push_event(EventKind::Separation, t, k, None);
        self.open_flight(t, k);
    }

    /// Opens wheel k's flight interval at t, to its exit (on the exit slab: to the end of the run).
    fn open_flight(&mut self, t: f64, k: usize) {
        let xi = self.dynamics.wheel_xi(k, t);
        let (xi_end, t_end) = if self.dynamics.places[k] == Place::Left {
            (self.dynamics.wheel_xi(k, self.t_end), self.t_end)
        } else {
            (1.0, self.model.exit_time_of(k).min(self.t_end))
        };
        self.open[k] = Some(self.run.separations.len());
        self.run.separations.push(Interval {
            wheel: k,
            xi_start: xi,
            xi_end,
            t_start: t,
            t_end,
        });
    }

    /// Wheel k lands and stays at t: contact again, and its open flight interval ends there.
    pub(super) fn end_flight(&mut self, t: f64, k: usize) {
        self.dynamics.phases[k] = Phase::Contact;
        if let Some(open) = self.open[k].take() {
            let xi = self.dynamics.wheel_xi(k, t);
            let interval = &mut self.run.separations[open];
            interval.xi_end = xi;
            interval.t_end = t;
        }
    }

    /// A Hertz contact's event at t: the state is continuous (u is free in both phases), so only the phase, the event
    /// list and the flight intervals change; a landing has no impulse (docs/model.md "Hertz contact").
    fn switch_compliant_phase(&mut self, t: f64, k: usize) {
        match self.dynamics.phases[k] {
            Phase::Contact => self.start_flight(t, k),
            Phase::Flight => {
                self.end_flight(t, k);
                self.push_event(EventKind::Reattachment, t, k, Some(0.0));
            }
        }
    }

    /// A wheel enters or leaves the beam at t (docs/model.md "Trains" and "The slabs").
    ///
    /// Entry: the wheel comes off the approach slab onto the beam's end, where w = 0 but the beam may be sloped and
    /// moving: the surface's rate jumps by ẋw′(0) (the profile r is continuous across the entry). With a Hertz contact
    /// or a moving force it is on the beam at once, its state and phase unchanged. With a rigid contact a wheel in
    /// flight flies on; one in contact, if the beam's surface runs away below it (its rate below the wheel's) enters
    /// in flight (a separation at x/L = 0) under the laws that allow one; if it comes up at it the entry is a landing
    /// by the contact law (with the other wheels held); bilateral contact takes the beam's velocity without an impulse.
    /// Exit: the wheel goes on the exit slab, no longer loading the beam: a rigid-law wheel (or a Hertz one on a level
    /// track) is set on the slab's surface there, u = r (plus the Hertz static level), u̇ = ẋr′, in contact, as by
    /// velocity matching (a flight open then ends at the exit, and no event is recorded); it may leave the slab
    /// afterwards. A Hertz wheel over a profile keeps its state, its compression now taken against the slab.
    pub(super) fn transition(&mut self, t: f64, y: &mut DVector<f64>, tr: Transition) {
        let k = tr.wheel;
        let m = self.model;
        let (u, u_dot) = (m.train.u(k), m.train.u_dot(k));
        let rigid = m.hertz.is_none() && m.train.contact(k).prescribed_force.is_none();
        match tr.to {
            Place::Left => {
                self.dynamics.places[k] = Place::Left;
                if m.hertz.is_some() && !self.dynamics.rests_off_beam(k) {
                    if let Some(open) = self.open[k] {
                        let xi_end = self.dynamics.wheel_xi(k, self.t_end);
                        let interval = &mut self.run.separations[open];
                        interval.t_end = self.t_end;
                        interval.xi_end = xi_end;
                    }
                    return;
                }
                self.dynamics.phases[k] = Phase::Contact;
                self.open[k] = None;
                self.dynamics.evaluate(t, y);
                let s = self.dynamics.sums[k];
                y[u] = s.w + m.ground_level(k);
                y[u_dot] = s.w_dot;
                if rigid {
                    self.leave_while_pulling(t, y);
                }
            }
            Place::OnBeam => {
                // The wheel's rate on the approach slab: the surface's if it rides it, else its own.
                self.dynamics.evaluate(t, y);
                let before = if self.dynamics.rigidly_held(k) {
                    self.dynamics.sums[k].w_dot
                } else {
                    y[u_dot]
                };
                self.dynamics.places[k] = Place::OnBeam;
                if !rigid || self.dynamics.phases[k] == Phase::Flight {
                    return;
                }
                if m.law == ContactLaw::Bilateral {
                    return;
                }
                self.dynamics.evaluate(t, y);
                let s = self.dynamics.sums[k];
                if !rate_jumps(before, s.w_dot, m.velocity(t)) {
                    return;
                }
                y[u] = s.w;
                y[u_dot] = before;
                if s.w_dot < before {
                    self.start_flight(t, k);
                    return;
                }
                self.dynamics.phases[k] = Phase::Flight;
                self.land(t, y, &[k]);
                if !self.run.complete {
                    return;
                }
                if self.dynamics.phases[k] == Phase::Flight {
                    // It bounced off the beam's end.
                    self.open_flight(t, k);
                }
                self.leave_while_pulling(t, y);
            }
            Place::Approach => {}
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::scenario::{ContactLaw, Scenario};
    use crate::simulation::{RunOptions, simulate};

    /// A bilateral run never separates, and its contact force may go negative where a unilateral one would lift off.
    #[test]
    fn bilateral_contact_holds_through_negative_force() {
        let mut s = Scenario::default();
        s.contact.law = ContactLaw::Bilateral;
        let r = simulate(&s, &RunOptions::default()).unwrap();
        assert!(r.events.is_empty() && r.separations.is_empty());
        assert!(r.summary.min_contact_force < 0.0, "{:?}", r.summary);
    }
}
