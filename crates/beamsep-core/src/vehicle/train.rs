//! A train: vehicles at offsets behind the lead one, their slots one after another in the state after the beam's
//! modal part, and their contact points ("wheels") numbered along the train.

use std::ops::Range;
use std::sync::Arc;

use super::Vehicle;

/// One contact point of the train: a wheel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrainContact {
    /// The vehicle it belongs to, and its index among that vehicle's contact points.
    pub vehicle: usize,
    pub index: usize,
    /// Its distance behind the train's lead wheel (m).
    pub offset: f64,
    /// The state slot of its mass's displacement (its velocity next).
    pub slot: usize,
    /// [`super::ContactPoint::mass`] (kg), [`Vehicle::static_load`] (N) and [`Vehicle::prescribed_force`].
    pub mass: f64,
    pub static_load: f64,
    pub prescribed_force: Option<f64>,
}

/// The vehicles of a run, each at its offset (m) behind the first.
#[derive(Clone, Debug)]
pub struct Train {
    vehicles: Vec<Arc<dyn Vehicle>>,
    /// Each vehicle's slots of the state.
    slots: Vec<Range<usize>>,
    /// Each vehicle's contact points in `contacts`.
    contact_ranges: Vec<Range<usize>>,
    contacts: Vec<TrainContact>,
}

impl Train {
    /// `vehicles` at their offsets (m, ascending from 0), their slots from `first_slot` of the state on.
    pub fn new(vehicles: Vec<(Arc<dyn Vehicle>, f64)>, first_slot: usize) -> Train {
        let mut train = Train {
            vehicles: Vec::with_capacity(vehicles.len()),
            slots: Vec::with_capacity(vehicles.len()),
            contact_ranges: Vec::with_capacity(vehicles.len()),
            contacts: Vec::new(),
        };
        let mut slot = first_slot;
        for (v, (vehicle, offset)) in vehicles.into_iter().enumerate() {
            let first_contact = train.contacts.len();
            for (index, point) in vehicle.contacts().iter().enumerate() {
                train.contacts.push(TrainContact {
                    vehicle: v,
                    index,
                    offset: offset + point.offset,
                    slot: slot + 2 * point.dof,
                    mass: point.mass,
                    static_load: vehicle.static_load(index),
                    prescribed_force: vehicle.prescribed_force(),
                });
            }
            train
                .contact_ranges
                .push(first_contact..train.contacts.len());
            let end = slot + 2 * vehicle.dofs();
            train.slots.push(slot..end);
            slot = end;
            train.vehicles.push(vehicle);
        }
        train
    }

    /// The number of vehicles.
    pub fn vehicles(&self) -> usize {
        self.vehicles.len()
    }

    /// Vehicle v.
    pub fn vehicle(&self, v: usize) -> &dyn Vehicle {
        &*self.vehicles[v]
    }

    /// Vehicle v's slots of the state.
    pub fn slots(&self, v: usize) -> Range<usize> {
        self.slots[v].clone()
    }

    /// Vehicle v's contact points, as wheel numbers.
    pub fn contacts_of(&self, v: usize) -> Range<usize> {
        self.contact_ranges[v].clone()
    }

    /// The end of the last vehicle's slots: the state's dimension.
    pub fn end_slot(&self) -> usize {
        self.slots.last().map_or(0, |s| s.end)
    }

    /// Every contact point (wheel), in order along the train.
    pub fn contacts(&self) -> &[TrainContact] {
        &self.contacts
    }

    /// Wheel k.
    pub fn contact(&self, k: usize) -> &TrainContact {
        &self.contacts[k]
    }

    /// The slots of wheel k's mass: its displacement and its velocity.
    pub fn u(&self, k: usize) -> usize {
        self.contacts[k].slot
    }

    pub fn u_dot(&self, k: usize) -> usize {
        self.contacts[k].slot + 1
    }

    /// Wheel k's vehicle, its index there, and that vehicle's part of the state `y`.
    pub fn at<'a>(&'a self, k: usize, y: &'a [f64]) -> (&'a dyn Vehicle, usize, &'a [f64]) {
        let c = &self.contacts[k];
        (
            &*self.vehicles[c.vehicle],
            c.index,
            &y[self.slots[c.vehicle].clone()],
        )
    }

    /// Wheel k's vehicle, its index there, and that vehicle's part of the state `y` to change.
    pub fn at_mut<'a>(
        &'a self,
        k: usize,
        y: &'a mut [f64],
    ) -> (&'a dyn Vehicle, usize, &'a mut [f64]) {
        let c = &self.contacts[k];
        (
            &*self.vehicles[c.vehicle],
            c.index,
            &mut y[self.slots[c.vehicle].clone()],
        )
    }

    /// The force (N) the suspension puts on wheel k's mass at (u, u̇) ([`Vehicle::suspension_force`]).
    pub fn suspension_force(&self, y: &[f64], k: usize, u: f64, u_dot: f64) -> f64 {
        let (vehicle, c, state) = self.at(k, y);
        vehicle.suspension_force(state, c, u, u_dot)
    }

    /// A bound on every vehicle's own rates (1/s) ([`Vehicle::rate_bound`]).
    pub fn rate_bound(&self) -> f64 {
        self.vehicles
            .iter()
            .map(|v| v.rate_bound())
            .fold(0.0, f64::max)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::GRAVITY;
    use crate::vehicle::{MovingForce, TwoMass};

    /// Vehicles of two degrees of freedom each (four slots) laid out one after another from the first slot, each
    /// wheel's mass at its vehicle's third slot, at its vehicle's offset, with its vehicle's load.
    #[test]
    fn a_train_lays_its_vehicles_out_one_after_another() {
        let oscillator: Arc<dyn Vehicle> = Arc::new(TwoMass::new(5750.0, 1000.0, 1.595e6, 0.0));
        let force: Arc<dyn Vehicle> = Arc::new(MovingForce::new(1e5));
        let train = Train::new(
            vec![(oscillator.clone(), 0.0), (force, 2.5), (oscillator, 7.0)],
            20,
        );
        assert_eq!(train.vehicles(), 3);
        assert_eq!(train.end_slot(), 32);
        for v in 0..3 {
            assert_eq!(train.slots(v), 20 + 4 * v..24 + 4 * v);
            assert_eq!(train.contacts_of(v), v..v + 1);
        }
        let offsets: Vec<f64> = train.contacts().iter().map(|c| c.offset).collect();
        assert_eq!(offsets, [0.0, 2.5, 7.0]);
        let slots: Vec<usize> = (0..3).map(|k| train.u(k)).collect();
        assert_eq!(slots, [22, 26, 30]);
        assert_eq!(train.u_dot(1), 27);
        assert_eq!(train.contact(1).prescribed_force, Some(1e5));
        assert_eq!(train.contact(2).prescribed_force, None);
        assert_eq!(train.contact(2).static_load, 6750.0 * GRAVITY);
        assert_eq!(train.contact(2).mass, 1000.0);
    }
}
