//! The location of the first event inside a step, on its dense output: the root of the least of the wheels'
//! event functions ([`super::event_functions`]).

use super::dynamics::Phase;
use super::event_functions::EventFunctions;
use super::event_loop::Simulation;
use crate::integrate::{Crossing, DenseOutput, find_crossing_with_ends};

/// Interior points per step at which the event functions are sampled besides the ends, so that a contact force or a
/// gap that dips through zero and back inside one step is still seen: where an event is near (in flight, or a
/// contact force below half the static weight at an end of the step) a dip at least a quarter of a step wide is found,
/// elsewhere one at least half a step wide (a step is about a tenth of the highest mode's period); a shorter graze can
/// be missed unless its sampled minimum comes near zero.
const EVENT_SAMPLES_NEAR: usize = 3;
const EVENT_SAMPLES_FAR: usize = 1;

impl Simulation<'_, '_> {
    /// The first event inside the step, if any, of any wheel: the root of the least of the wheels' event functions
    /// ([`EventFunctions::value`]), so the earliest wheel's. For a landing, the first instant at which the gap is at
    /// or below −tolerance (so that a gap starting at zero after separation is not taken for a landing) while closing,
    /// u̇ − ẇ ≤ 0.
    ///
    /// The landing's event function is max(gap + tolerance, RATE_WEIGHT · (u̇ − ẇ)), which is ≤ 0 exactly where both
    /// are. The gap alone is not enough: just after a separation the true gap opens like (t − t_s)³ (the force, and so
    /// the relative acceleration, is zero there), while the computed gap u − Ψq carries the integration error of u and
    /// of every q, bounded per component by atol + rtol·|y|, not by atol. Where rtol·|u| ≫ atol the computed gap can
    /// dip below −atol while the velocities say it opens; that was taken for a landing with a separating velocity, a
    /// negative impulse that pulled the beam up. Requiring a closing rate, from the same u̇ − ẇ the impulse is computed
    /// from, makes every landing's impulse ≥ 0 with no clamp. A mass that the error has put a hair inside the beam
    /// lands when its rate turns closing (a touch, with no impulse to speak of).
    ///
    /// The step's dense output is completed ([`DenseOutput::prepare`]) only here, where an event is possible.
    pub(super) fn locate_event<D: DenseOutput>(&mut self, step: &mut D) -> Option<f64> {
        let wheels = self.layout.wheels;
        let may_have_event = EventFunctions::may_have_event;
        if !(0..wheels).any(|k| may_have_event(&self.dynamics, k)) {
            return None;
        }
        step.prepare(&mut self.dynamics);
        let near = (0..wheels).any(|k| {
            may_have_event(&self.dynamics, k)
                && (self.dynamics.phases[k] == Phase::Flight
                    || self.start[k].force.min(self.end[k].force) < 0.5 * self.model.static_load(k))
        });
        let interior_samples = if near {
            EVENT_SAMPLES_NEAR
        } else {
            EVENT_SAMPLES_FAR
        };
        let functions = self.event_functions;
        let ends = (
            functions.least(&self.dynamics, &self.start),
            functions.least(&self.dynamics, &self.end),
        );
        let dynamics = &mut self.dynamics;
        find_crossing_with_ends(
            &*step,
            |t, y| {
                dynamics.evaluate(t, y);
                functions.least(dynamics, &dynamics.values)
            },
            ends,
            Crossing::Falling,
            interior_samples,
            functions.time_tolerance,
            &mut self.scratch,
            &mut self.y_event,
        )
    }
}
