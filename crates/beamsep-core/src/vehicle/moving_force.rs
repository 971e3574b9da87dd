//! A moving constant force P (docs/model.md "The oscillator and the load models"): the load presses the beam with P
//! whatever the motion, so no contact law acts and nothing moves. It keeps the wheel's four slots (z, ż, u, u̇), at
//! rest, so that its runs have the state the other loads have.

use super::{
    ContactMotion, ContactPoint, FreeFlight, ModalForm, Vehicle, WeakCoupling, WheelVehicle,
};
use crate::scenario::GRAVITY;

/// The moving force.
#[derive(Clone, Debug, PartialEq)]
pub struct MovingForce {
    /// P (N).
    force: f64,
    contacts: [ContactPoint; 1],
}

impl MovingForce {
    pub fn new(force: f64) -> Self {
        MovingForce {
            force,
            // No mass: nothing lands.
            contacts: [ContactPoint {
                offset: 0.0,
                dof: 1,
                mass: 0.0,
            }],
        }
    }
}

impl Vehicle for MovingForce {
    fn dofs(&self) -> usize {
        2
    }

    fn contacts(&self) -> &[ContactPoint] {
        &self.contacts
    }

    fn prescribed_force(&self) -> Option<f64> {
        Some(self.force)
    }

    fn static_load(&self, _contact: usize) -> f64 {
        self.force
    }

    fn suspension_force(&self, _state: &[f64], _contact: usize, _u: f64, _u_dot: f64) -> f64 {
        0.0
    }

    /// At rest: the z slot keeps its rate (0), the u slots are held.
    fn rates(&self, state: &[f64], _contacts: &[ContactMotion], rates: &mut [f64]) {
        rates[0] = state[1];
        rates[1..4].fill(0.0);
    }

    fn rest_state(&self, contacts: &[[f64; 2]], state: &mut [f64]) {
        state[2..4].copy_from_slice(&contacts[0]);
    }

    fn energy(&self, _state: &[f64]) -> f64 {
        0.0
    }

    fn carried_displacement(&self, _state: &[f64], _contact: usize, u: f64) -> f64 {
        u
    }

    fn rate_bound(&self) -> f64 {
        0.0
    }

    /// A moving force never flies.
    fn free_flight(&self) -> Option<Box<dyn FreeFlight>> {
        None
    }

    /// Nothing moves (the wheel is held): the mass only scales the force, P/g.
    fn modal_form(&self, _hertz: bool) -> Option<ModalForm> {
        Some(ModalForm {
            coupling: WeakCoupling::Force(self.force),
            wheels: vec![WheelVehicle {
                contact_mass: self.force / GRAVITY,
                contact_slot: 2,
                sprung: None,
                gravity: GRAVITY,
            }],
        })
    }
}
