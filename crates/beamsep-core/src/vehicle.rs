//! The vehicle part of each wheel as the modal stepper ([`crate::integrate::Modal`]) sees it: the mass that carries
//! the contact force and the sprung mass over it, with the slots of the state they occupy.

/// The vehicle part of one wheel: the mass that carries the contact force, and a sprung mass over it on a spring and
/// damper if there is one. Slots of the state that neither mass names are left as they are.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WheelVehicle {
    /// The mass that carries the contact force (kg) > 0: the unsprung mass m_u; or, for a one-mass sprung oscillator
    /// (m_u = 0), the sprung mass itself, with the spring and damper as its contact law.
    pub contact_mass: f64,
    /// Index of that mass's position in the state (its velocity next).
    pub contact_slot: usize,
    /// The sprung mass over the contact mass, if any.
    pub sprung: Option<SprungMass>,
    /// g (m/s²), pulling both masses down.
    pub gravity: f64,
}

/// A sprung mass m_s (kg) on a spring k (N/m) and damper c (N s/m) over a wheel's contact mass, its z at `slot` (ż
/// next).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SprungMass {
    pub mass: f64,
    pub stiffness: f64,
    pub damping: f64,
    pub slot: usize,
}

impl WheelVehicle {
    /// The wheel's static load (N), (m_s + m_c) g: the scale of its force.
    pub fn weight(&self) -> f64 {
        (self.contact_mass + self.sprung.map_or(0.0, |s| s.mass)) * self.gravity
    }
}
