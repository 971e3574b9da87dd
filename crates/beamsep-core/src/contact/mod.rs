//! What happens when the unsprung mass lands on the beam (docs/model.md "Landing laws"): the rigid laws' impact here,
//! the compliant Hertz (Hunt–Crossley) law in [`hertz`].
//!
//! The beam's point under the oscillator behaves, for an impulse, like a mass M = ρAL / ΣΨₙ² (the paper's Eq. 19).
//! With N modes M is finite; it shrinks as N grows (a point of an Euler–Bernoulli beam has no finite effective mass),
//! so the impulse of a plastic landing depends on the mode count. That is physics of the model, not a bug.

pub mod hertz;

pub use hertz::Hertz;

use crate::scenario::ContactLaw;

/// The outcome of a landing: the impulse the beam receives and whether the mass bounces off again.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Landing {
    /// p (N s) > 0 pushes the beam down and the mass up; 0 without impact.
    pub impulse: f64,
    /// The mass leaves again at once (restitution with a landing speed above the stick speed).
    pub bounces: bool,
}

/// The parameters of a landing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Impact {
    pub law: ContactLaw,
    /// e ∈ [0, 1], used by [`ContactLaw::Restitution`].
    pub restitution: f64,
    /// A landing whose relative speed is below this (m/s) sticks instead of bouncing, so bounces cannot go on forever.
    pub stick_speed: f64,
    /// m_u (kg).
    pub unsprung_mass: f64,
    /// 1/M = ΣΨₙ²/(ρAL) (1/kg) at the landing point, Eq. (19).
    pub inverse_point_mass: f64,
}

impl Impact {
    /// The landing for an unsprung-mass velocity `u_dot` and a beam velocity under it `w_dot` (total derivative,
    /// Ψq̇ + ẋΨ′q), both m/s, upward positive, with u_dot ≤ w_dot (the gap closing: the event loop lands only then).
    ///
    /// Plastic: p = (ẇ⁻ − u̇⁻)/(1/m_u + 1/M) (Eq. 18), so that u̇⁺ = ẇ⁺. Restitution: (1 + e) times that, so that
    /// u̇⁺ − ẇ⁺ = −e (u̇⁻ − ẇ⁻). Velocity matching: no impulse; the mass takes the beam's velocity.
    pub fn landing(&self, u_dot: f64, w_dot: f64) -> Landing {
        let closing = w_dot - u_dot;
        let plastic = closing / (1.0 / self.unsprung_mass + self.inverse_point_mass);
        match self.law {
            // A Hertz contact lands without impulse: the spring takes the approach speed up over time.
            ContactLaw::Bilateral | ContactLaw::VelocityMatching | ContactLaw::Hertz => Landing {
                impulse: 0.0,
                bounces: false,
            },
            ContactLaw::Plastic => Landing {
                impulse: plastic,
                bounces: false,
            },
            ContactLaw::Restitution => {
                let bounces = self.restitution > 0.0 && closing.abs() >= self.stick_speed;
                let factor = if bounces { 1.0 + self.restitution } else { 1.0 };
                Landing {
                    impulse: factor * plastic,
                    bounces,
                }
            }
        }
    }

    /// Kinetic energy (J) that a landing of the given law dissipates; for a plastic one ½ (u̇⁻ − ẇ⁻)²/(1/m_u + 1/M).
    pub fn energy_loss(&self, u_dot: f64, w_dot: f64) -> f64 {
        let reduced = 1.0 / (1.0 / self.unsprung_mass + self.inverse_point_mass);
        let before = (u_dot - w_dot).powi(2);
        let after = match self.landing(u_dot, w_dot) {
            Landing { bounces: true, .. } => (self.restitution * (u_dot - w_dot)).powi(2),
            _ => 0.0,
        };
        0.5 * reduced * (before - after)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn impact(law: ContactLaw, e: f64) -> Impact {
        Impact {
            law,
            restitution: e,
            stick_speed: 1e-3,
            unsprung_mass: 20.0,
            inverse_point_mass: 1.0 / 35.0,
        }
    }

    /// Two point masses m_u and M colliding: momentum is conserved and the relative velocity after is −e times before.
    #[test]
    fn impulse_conserves_momentum_and_sets_the_relative_velocity() {
        let (u, w) = (-1.3, 0.4);
        for (law, e) in [(ContactLaw::Plastic, 0.0), (ContactLaw::Restitution, 0.6)] {
            let i = impact(law, e);
            let p = i.landing(u, w).impulse;
            let m = 1.0 / i.inverse_point_mass;
            let (u1, w1) = (u + p / i.unsprung_mass, w - p / m);
            let momentum = |a: f64, b: f64| i.unsprung_mass * a + m * b;
            assert!((momentum(u, w) - momentum(u1, w1)).abs() < 1e-12);
            assert!(((u1 - w1) + e * (u - w)).abs() < 1e-12);
            let kinetic = |a: f64, b: f64| 0.5 * i.unsprung_mass * a * a + 0.5 * m * b * b;
            let lost = kinetic(u, w) - kinetic(u1, w1);
            assert!((lost - i.energy_loss(u, w)).abs() < 1e-12, "{lost}");
        }
    }

    #[test]
    fn slow_landings_stick() {
        let i = impact(ContactLaw::Restitution, 0.8);
        assert!(!i.landing(-1e-4, 0.0).bounces);
        assert!(i.landing(-1.0, 0.0).bounces);
        assert_eq!(
            impact(ContactLaw::VelocityMatching, 0.0)
                .landing(-1.0, 0.0)
                .impulse,
            0.0
        );
    }
}
