//! The compliant contact law: a Hertz spring between the unsprung mass and the beam, f = k_H δⁿ for a compression
//! δ = w − u > 0, optionally with Hunt–Crossley damping f = k_H δⁿ (1 + α δ̇), never negative (docs/model.md
//! "Hertz contact"). Unlike the rigid laws the unsprung mass keeps its own degree of freedom in contact, so the
//! force does not contain the beam's curvature under the load and converges as the mode count grows.

/// The parameters of a Hertz (Hunt–Crossley) contact.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hertz {
    /// k_H (N/m^n).
    pub stiffness: f64,
    /// n (1 is a linear spring, 1.5 the Hertz point contact).
    pub exponent: f64,
    /// Hunt–Crossley α (s/m); 0 is the undamped, elastic law.
    pub damping: f64,
}

impl Hertz {
    /// The contact force (N, compressive positive) at compression δ (m) compressing at δ̇ (m/s): k_H δⁿ (1 + α δ̇) for
    /// δ > 0, else 0; a damped contact that would pull (fast opening) gives 0, never a negative force.
    pub fn force(&self, compression: f64, compression_rate: f64) -> f64 {
        if compression <= 0.0 {
            return 0.0;
        }
        let elastic = self.stiffness * compression.powf(self.exponent);
        (elastic * (1.0 + self.damping * compression_rate)).max(0.0)
    }

    /// The compression (m) that carries a static load (N): δ₀ = (load / k_H)^(1/n).
    pub fn static_compression(&self, load: f64) -> f64 {
        (load / self.stiffness).powf(1.0 / self.exponent)
    }

    /// The stiffness of the linearised contact at a static load (N/m): df/dδ = n k_H δ₀ⁿ⁻¹ = n·load/δ₀.
    pub fn linearised_stiffness(&self, load: f64) -> f64 {
        self.exponent * load / self.static_compression(load)
    }
}

/// The coefficient of restitution of one Hunt–Crossley impact of a free mass on a rigid surface at approach speed v,
/// as a function of the product αv alone (docs/model.md "Hertz contact").
///
/// m δ̈ = −k_H δⁿ (1 + α δ̇) with δ(0) = 0, δ̇(0) = v. Written for the speed V = δ̇/v against P = δⁿ⁺¹, the equation
/// is d(V²/2)/dP = −(k_H/((n+1) m v²))·(1 + αv V): n, k_H and m only scale P, so e = −V at the return to P = 0 depends
/// on a = αv alone, and integrating V dV/(1 + aV) from V = 1 down to 0 and on to −e gives the implicit closed form
/// ln(1 − a e) + a e = ln(1 + a) − a, solved here by bisection on e ∈ [0, min(1, 1/a)). For small a, e ≈ 1 − 2a/3
/// (Hunt and Crossley's α = 3(1 − e)/(2v)).
pub fn effective_restitution(damping_times_speed: f64) -> f64 {
    let a = damping_times_speed;
    if a <= 0.0 {
        return 1.0;
    }
    let target = (1.0 + a).ln() - a;
    // ln(1 − a e) + a e falls from 0 at e = 0 to −∞ as e → 1/a: one root.
    let residual = |e: f64| (1.0 - a * e).ln() + a * e - target;
    let (mut lo, mut hi) = (0.0, (1.0 / a).min(1.0));
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if residual(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The Hunt–Crossley α (s/m) that gives restitution `e` ∈ (0, 1] at approach speed `speed` (m/s > 0): the inverse of
/// [`effective_restitution`].
pub fn damping_for_restitution(e: f64, speed: f64) -> f64 {
    if e >= 1.0 {
        return 0.0;
    }
    // effective_restitution falls monotonically in a; bracket the a that gives e, then bisect.
    let mut hi = 1.0;
    while effective_restitution(hi) > e && hi < 1e12 {
        hi *= 2.0;
    }
    let mut lo = 0.0;
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if effective_restitution(mid) > e {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi) / speed
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An independent answer: the dimensional impact m δ̈ = −k δⁿ(1 + αδ̇) integrated by classical Runge–Kutta with
    /// small fixed steps; e from the velocity where δ returns to zero (linear in the last step).
    fn integrated_restitution(mass: f64, law: &Hertz, speed: f64) -> f64 {
        let accel = |d: f64, dd: f64| -law.force(d, dd) / mass;
        let duration_scale = (mass / law.linearised_stiffness(mass * 9.81)).sqrt();
        let h = duration_scale * 1e-4;
        let (mut d, mut dd) = (0.0_f64, speed);
        loop {
            let (k1x, k1v) = (dd, accel(d, dd));
            let (k2x, k2v) = (
                dd + 0.5 * h * k1v,
                accel(d + 0.5 * h * k1x, dd + 0.5 * h * k1v),
            );
            let (k3x, k3v) = (
                dd + 0.5 * h * k2v,
                accel(d + 0.5 * h * k2x, dd + 0.5 * h * k2v),
            );
            let (k4x, k4v) = (dd + h * k3v, accel(d + h * k3x, dd + h * k3v));
            let d1 = d + h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
            let dd1 = dd + h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
            if d1 <= 0.0 && d > 0.0 {
                let s = d / (d - d1);
                return -(dd + s * (dd1 - dd)) / speed;
            }
            (d, dd) = (d1, dd1);
        }
    }

    #[test]
    fn static_compression_carries_the_load() {
        let law = Hertz {
            stiffness: 1e10,
            exponent: 1.5,
            damping: 0.0,
        };
        let load = 70.0 * 9.81;
        let d0 = law.static_compression(load);
        assert!((law.force(d0, 0.0) - load).abs() < 1e-9 * load);
        // Linearised stiffness against a central difference of the force.
        let h = 1e-6 * d0;
        let slope = (law.force(d0 + h, 0.0) - law.force(d0 - h, 0.0)) / (2.0 * h);
        assert!((slope / law.linearised_stiffness(load) - 1.0).abs() < 1e-6);
    }

    #[test]
    fn force_is_compressive_only() {
        let law = Hertz {
            stiffness: 1e10,
            exponent: 1.5,
            damping: 0.5,
        };
        assert_eq!(law.force(-1e-6, 0.0), 0.0);
        assert_eq!(law.force(0.0, 1.0), 0.0);
        // Opening fast enough that 1 + αδ̇ < 0: no pull.
        assert_eq!(law.force(1e-6, -3.0), 0.0);
        assert!(law.force(1e-6, 1.0) > law.force(1e-6, 0.0));
    }

    #[test]
    fn restitution_closed_form_matches_integrated_impacts() {
        for (n, k) in [(1.0, 1e7), (1.5, 1e10), (2.0, 1e13)] {
            for (alpha, v) in [(0.0, 1.0), (0.05, 0.2), (0.5, 0.8), (2.0, 1.5)] {
                let law = Hertz {
                    stiffness: k,
                    exponent: n,
                    damping: alpha,
                };
                let closed = effective_restitution(alpha * v);
                let integrated = integrated_restitution(20.0, &law, v);
                assert!(
                    (closed - integrated).abs() < 2e-4,
                    "n {n} αv {}: {closed} vs {integrated}",
                    alpha * v
                );
            }
        }
    }

    #[test]
    fn small_damping_gives_hunt_crossley() {
        for a in [1e-4, 1e-3, 1e-2] {
            let e = effective_restitution(a);
            // 1 − e = 2a/3 + O(a²).
            assert!(
                ((1.0 - e) / (2.0 * a / 3.0) - 1.0).abs() < 2.0 * a,
                "a {a}: e {e}"
            );
        }
        assert_eq!(effective_restitution(0.0), 1.0);
    }

    #[test]
    fn damping_for_restitution_inverts() {
        for e in [0.1, 0.5, 0.9, 0.99] {
            let alpha = damping_for_restitution(e, 0.7);
            assert!(
                (effective_restitution(alpha * 0.7) - e).abs() < 1e-9,
                "e {e}"
            );
        }
    }
}
