//! The paper's two-mass oscillator (docs/model.md "The oscillator and the load models"): a sprung mass m_s on a
//! spring k and damper c over an unsprung mass m_u, which is the contact point. Two degrees of freedom: z (the sprung
//! mass, slots 0 and 1) and u (the unsprung mass, slots 2 and 3). Without a sprung mass (m_s = 0) the z slots keep
//! their rate and carry nothing; without an unsprung mass (m_u = 0, bilateral contact only) the spring and damper
//! are the contact.

use super::{
    ContactMotion, ContactPoint, FreeFlight, ModalForm, MotionBound, SprungMass, Vehicle,
    WeakCoupling, WheelVehicle,
};
use crate::integrate::FreeOscillator;
use crate::scenario::GRAVITY;

/// The two-mass oscillator.
#[derive(Clone, Debug, PartialEq)]
pub struct TwoMass {
    /// m_s, m_u (kg), k (N/m), c (N s/m).
    sprung_mass: f64,
    unsprung_mass: f64,
    stiffness: f64,
    damping: f64,
    contacts: [ContactPoint; 1],
}

/// The z and u slots of the vehicle's state.
const Z: usize = 0;
const ZD: usize = 1;
const U: usize = 2;
const UD: usize = 3;

impl TwoMass {
    pub fn new(sprung_mass: f64, unsprung_mass: f64, stiffness: f64, damping: f64) -> Self {
        TwoMass {
            sprung_mass,
            unsprung_mass,
            stiffness,
            damping,
            contacts: [ContactPoint {
                offset: 0.0,
                dof: 1,
                mass: unsprung_mass,
            }],
        }
    }

    /// A moving mass m (kg): one mass that carries the contact force, with no sprung mass over it (its z slots
    /// carry nothing).
    pub fn moving_mass(mass: f64) -> Self {
        TwoMass::new(0.0, mass, 0.0, 0.0)
    }

    fn has_sprung_mass(&self) -> bool {
        self.sprung_mass > 0.0
    }
}

impl Vehicle for TwoMass {
    fn dofs(&self) -> usize {
        2
    }

    fn contacts(&self) -> &[ContactPoint] {
        &self.contacts
    }

    /// (m_s + m_u) g.
    fn static_load(&self, _contact: usize) -> f64 {
        (self.sprung_mass + self.unsprung_mass) * GRAVITY
    }

    /// k(z − u) + c(ż − u̇), 0 without a sprung mass.
    fn suspension_force(&self, state: &[f64], _contact: usize, u: f64, u_dot: f64) -> f64 {
        if !self.has_sprung_mass() {
            return 0.0;
        }
        self.stiffness * (state[Z] - u) + self.damping * (state[ZD] - u_dot)
    }

    fn rates(&self, state: &[f64], contacts: &[ContactMotion], rates: &mut [f64]) {
        let (u, u_dot) = match contacts[0] {
            ContactMotion::Held { u, u_dot } => (u, u_dot),
            ContactMotion::Free { .. } => (state[U], state[UD]),
        };
        let suspension = self.suspension_force(state, 0, u, u_dot);
        // m_s z̈ = −k(z − u) − c(ż − u̇) − m_s g (Eq. 2).
        rates[Z] = state[ZD];
        rates[ZD] = if self.has_sprung_mass() {
            -suspension / self.sprung_mass - GRAVITY
        } else {
            0.0
        };
        match contacts[0] {
            ContactMotion::Free { force } => {
                // m_u ü = f + k(z − u) + c(ż − u̇) − m_u g: in flight f = 0 (Eq. 10), with a Hertz contact
                // f = k_H δⁿ(1 + αδ̇).
                rates[U] = state[UD];
                rates[UD] = (force + suspension) / self.unsprung_mass - GRAVITY;
            }
            ContactMotion::Held { .. } => {
                rates[U] = 0.0;
                rates[UD] = 0.0;
            }
        }
    }

    /// The sprung mass at its static offset above the unsprung one, z = u − m_s g/k, ż = u̇.
    fn rest_state(&self, contacts: &[[f64; 2]], state: &mut [f64]) {
        let [u, u_dot] = contacts[0];
        state[U] = u;
        state[UD] = u_dot;
        if self.has_sprung_mass() {
            state[Z] = u - self.sprung_mass * GRAVITY / self.stiffness;
            state[ZD] = state[UD];
        }
    }

    /// Kinetic + spring + gravity, with u, u̇ from the state.
    fn energy(&self, state: &[f64]) -> f64 {
        let (z, zd, u, ud) = (state[Z], state[ZD], state[U], state[UD]);
        let mut e = 0.5 * self.unsprung_mass * ud * ud + self.unsprung_mass * GRAVITY * u;
        if self.has_sprung_mass() {
            e += 0.5 * self.sprung_mass * zd * zd
                + 0.5 * self.stiffness * (z - u).powi(2)
                + self.sprung_mass * GRAVITY * z;
        }
        e
    }

    fn carried_displacement(&self, state: &[f64], _contact: usize, u: f64) -> f64 {
        if self.has_sprung_mass() { state[Z] } else { u }
    }

    /// Each mass on its spring and damper, √(k/m) + c/m.
    fn rate_bound(&self) -> f64 {
        let (k, c) = (self.stiffness, self.damping);
        let rate = |m: f64| {
            if m > 0.0 { (k / m).sqrt() + c / m } else { 0.0 }
        };
        if self.has_sprung_mass() {
            rate(self.sprung_mass).max(rate(self.unsprung_mass))
        } else {
            0.0
        }
    }

    /// None without an unsprung mass, which never flies.
    fn free_flight(&self) -> Option<Box<dyn FreeFlight>> {
        if self.unsprung_mass <= 0.0 {
            return None;
        }
        let (m_s, m_u) = (self.sprung_mass, self.unsprung_mass);
        let relative = self.has_sprung_mass().then(|| {
            let reduced = m_s * m_u / (m_s + m_u);
            FreeOscillator::new(self.stiffness / reduced, self.damping / reduced)
        });
        Some(Box::new(TwoMassFlight {
            relative,
            sprung_mass: m_s,
            unsprung_mass: m_u,
        }))
    }

    /// Under a Hertz contact the unsprung mass carries it, with the sprung mass over it; without an unsprung mass the
    /// spring and damper are the contact, on the sprung mass. Otherwise (a rigid contact) there is no such form.
    fn modal_form(&self, hertz: bool) -> Option<ModalForm> {
        if hertz {
            let wheel = WheelVehicle {
                contact_mass: self.unsprung_mass,
                contact_slot: U,
                sprung: self.has_sprung_mass().then_some(SprungMass {
                    mass: self.sprung_mass,
                    stiffness: self.stiffness,
                    damping: self.damping,
                    slot: Z,
                }),
                gravity: GRAVITY,
            };
            return Some(ModalForm {
                coupling: WeakCoupling::ContactLaw,
                wheels: vec![wheel],
            });
        }
        // Validation allows only bilateral contact without an unsprung mass. The sprung mass carries the contact
        // force; the (frozen) u slots are left as they are.
        (self.unsprung_mass == 0.0 && self.has_sprung_mass()).then(|| ModalForm {
            coupling: WeakCoupling::Suspension {
                stiffness: self.stiffness,
                damping: self.damping,
            },
            wheels: vec![WheelVehicle {
                contact_mass: self.sprung_mass,
                contact_slot: Z,
                sprung: None,
                gravity: GRAVITY,
            }],
        })
    }
}

/// The oscillator's free motion in flight. The two masses' centre of mass falls freely, Z̈ = −g, and their relative
/// coordinate r = z − u is a free damped oscillator, μr̈ = −kr − cṙ with μ = m_s m_u/(m_s + m_u) (gravity cancels
/// from it); then z = Z + (m_u/M) r and u = Z − (m_s/M) r. Without a sprung mass the unsprung mass falls freely and
/// the z slot keeps its rate, as its right-hand side says.
#[derive(Clone, Debug)]
struct TwoMassFlight {
    /// None without a sprung mass.
    relative: Option<FreeOscillator>,
    sprung_mass: f64,
    unsprung_mass: f64,
}

impl FreeFlight for TwoMassFlight {
    fn propagate(&self, from: &[f64], t: f64, to: &mut [f64]) {
        let [z, zd, u, ud] = [from[Z], from[ZD], from[U], from[UD]];
        let fall = |x: f64, v: f64| (x + v * t - 0.5 * GRAVITY * t * t, v - GRAVITY * t);
        let block = match self.relative {
            None => {
                let (u, ud) = fall(u, ud);
                [z + zd * t, zd, u, ud]
            }
            Some(relative) => {
                let (m_s, m_u) = (self.sprung_mass, self.unsprung_mass);
                let total = m_s + m_u;
                let (centre, centre_rate) =
                    fall((m_s * z + m_u * u) / total, (m_s * zd + m_u * ud) / total);
                let (r, rd) = relative.propagate(z - u, zd - ud, t);
                [
                    centre + m_u / total * r,
                    centre_rate + m_u / total * rd,
                    centre - m_s / total * r,
                    centre_rate - m_s / total * rd,
                ]
            }
        };
        to[..4].copy_from_slice(&block);
    }

    /// Followed whole, u itself with c = g + (m_s/M)|r̈|max, a = 0; or the centre of mass Z with c = g and
    /// a = (m_s/M)|r|max, since u = Z − (m_s/M)r: the better one while the relative vibration is fast (a light
    /// unsprung mass under a heavy body). |r| and |r̈| are bounded by the relative oscillator's energy
    /// ([`FreeOscillator::energy_radius`]). Without a sprung mass only the first, with c = g.
    fn contact_bounds(&self, from: &[f64], _contact: usize) -> [MotionBound; 2] {
        let [z, zd, u, ud] = [from[Z], from[ZD], from[U], from[UD]];
        let whole = |curvature: f64| MotionBound {
            position: u,
            rate: ud,
            curvature,
            amplitude: 0.0,
        };
        match self.relative {
            None => [whole(GRAVITY); 2],
            Some(relative) => {
                let total = self.sprung_mass + self.unsprung_mass;
                let share = self.sprung_mass / total;
                let radius = relative.energy_radius(z - u, zd - ud);
                let centre = (self.sprung_mass * z + self.unsprung_mass * u) / total;
                let centre_rate = (self.sprung_mass * zd + self.unsprung_mass * ud) / total;
                let amplitude = share * radius / relative.omega_sq().sqrt();
                [
                    whole(GRAVITY + share * relative.acceleration_bound(radius)),
                    MotionBound {
                        position: centre,
                        rate: centre_rate,
                        curvature: GRAVITY,
                        amplitude,
                    },
                ]
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The paper's oscillator (m_s 5 750 kg, m_u 1 000 kg, k 1.595 MN/m), undamped or damped.
    fn paper(damping: f64) -> TwoMass {
        TwoMass::new(5750.0, 1000.0, 1.595e6, damping)
    }

    /// At rest over a held wheel the sprung mass does not accelerate, and the ground carries the whole weight:
    /// m_u g − k(z − u) = (m_s + m_u) g, the static load.
    #[test]
    fn the_rest_state_is_the_static_equilibrium() {
        let vehicle = paper(2e4);
        let mut state = [0.0; 4];
        vehicle.rest_state(&[[0.002, 0.0]], &mut state);
        let mut rates = [f64::NAN; 4];
        let held = ContactMotion::Held {
            u: 0.002,
            u_dot: 0.0,
        };
        vehicle.rates(&state, &[held], &mut rates);
        // z̈ = k(m_s g/k)/m_s − g: zero up to the rounding of the static offset.
        assert_eq!([rates[Z], rates[U], rates[UD]], [0.0; 3]);
        assert!(rates[ZD].abs() < 1e-12 * GRAVITY, "z̈ {}", rates[ZD]);
        let ground = 1000.0 * GRAVITY - vehicle.suspension_force(&state, 0, 0.002, 0.0);
        let load = vehicle.static_load(0);
        assert!((ground - load).abs() < 1e-9 * load, "{ground} vs {load}");
        assert!((load - 6750.0 * GRAVITY).abs() < 1e-9 * load);
    }

    /// In flight without damping the oscillator's energy is conserved along its closed-form motion; with damping it
    /// never grows. The energy is [`Vehicle::energy`], formed from the state alone.
    #[test]
    fn the_closed_form_flight_keeps_the_energy_without_damping() {
        let from = [0.01, 0.4, 0.03, -1.2];
        for damping in [0.0, 2e4] {
            let flight = paper(damping).free_flight().unwrap();
            let vehicle = paper(damping);
            let start = vehicle.energy(&from);
            let mut previous = start;
            for step in 1..=50 {
                let mut to = [0.0; 4];
                flight.propagate(&from, 0.002 * step as f64, &mut to);
                let energy = vehicle.energy(&to);
                if damping == 0.0 {
                    assert!(
                        (energy - start).abs() < 1e-9 * start.abs(),
                        "{energy} vs {start}"
                    );
                } else {
                    assert!(
                        energy <= previous + 1e-9 * start.abs(),
                        "{energy} after {previous}"
                    );
                }
                previous = energy;
            }
        }
    }

    /// The closed-form flight moves as the vehicle's own rates say: its derivative at the start, by central
    /// differences, is [`Vehicle::rates`] with the contact mass free and no contact force.
    #[test]
    fn the_closed_form_flight_starts_with_the_vehicles_rates() {
        let vehicle = paper(2e4);
        let flight = vehicle.free_flight().unwrap();
        let from = [0.01, 0.4, 0.03, -1.2];
        let mut rates = [0.0; 4];
        vehicle.rates(&from, &[ContactMotion::Free { force: 0.0 }], &mut rates);
        let h = 1e-6;
        let (mut ahead, mut further) = ([0.0; 4], [0.0; 4]);
        // The flight is propagated forwards only (t ≥ 0), so the derivative is one-sided, at second order.
        flight.propagate(&from, h, &mut ahead);
        flight.propagate(&from, 2.0 * h, &mut further);
        for i in 0..4 {
            let derivative = (4.0 * ahead[i] - further[i] - 3.0 * from[i]) / (2.0 * h);
            assert!(
                (derivative - rates[i]).abs() < 1e-5 * rates[i].abs().max(1.0),
                "slot {i}: {derivative} vs {}",
                rates[i]
            );
        }
    }
}
