//! The known instants at which the wheels enter and leave the beam, in time order: where the event loop's steps must
//! end. What happens at them is in [`super::transition`].

use super::dynamics::Place;
use super::model::Model;

/// A known instant at which a wheel enters (Place::OnBeam) or leaves (Place::Left) the beam.
#[derive(Clone, Copy, Debug)]
pub(super) struct Transition {
    pub(super) t: f64,
    pub(super) wheel: usize,
    pub(super) to: Place,
}

/// The entries and exits after t = 0, in time order, and the next one due.
pub(super) struct Schedule {
    transitions: Vec<Transition>,
    next: usize,
}

impl Schedule {
    /// Every wheel's entry (but the lead wheel's, on the beam at t = 0) and exit before `t_end`.
    pub(super) fn new(model: &Model, t_end: f64) -> Schedule {
        let wheels = model.layout().wheels;
        let mut transitions: Vec<Transition> = (0..wheels)
            .flat_map(|k| {
                let entry = (k > 0).then(|| Transition {
                    t: model.entry_time_of(k),
                    wheel: k,
                    to: Place::OnBeam,
                });
                let exit = Transition {
                    t: model.exit_time_of(k),
                    wheel: k,
                    to: Place::Left,
                };
                entry.into_iter().chain([exit])
            })
            .filter(|tr| tr.t < t_end)
            .collect();
        // In time order; at one instant the exits first, so that a wheel never shares the beam with one that has left.
        transitions.sort_by(|a, b| {
            a.t.total_cmp(&b.t)
                .then((a.to == Place::OnBeam).cmp(&(b.to == Place::OnBeam)))
        });
        Schedule {
            transitions,
            next: 0,
        }
    }

    /// Whether a transition is due at t (at or before it).
    pub(super) fn is_due(&self, t: f64) -> bool {
        self.transitions.get(self.next).is_some_and(|tr| tr.t <= t)
    }

    /// The next transition if it is due at t, taken off the schedule.
    pub(super) fn take_due(&mut self, t: f64) -> Option<Transition> {
        let tr = *self.transitions.get(self.next)?;
        (tr.t <= t).then(|| {
            self.next += 1;
            tr
        })
    }

    /// Where the next step must end: at the next transition, or at `t_end`.
    pub(super) fn bound(&self, t_end: f64) -> f64 {
        self.transitions
            .get(self.next)
            .map_or(t_end, |tr| tr.t.min(t_end))
    }
}
