//! Recording a run's series and modal snapshots at uniform instants, on each step's dense output.

use nalgebra::DVector;

use super::dynamics::Phase;
use super::event_loop::Simulation;
use super::model::Layout;
use super::run::{ModalSnapshots, Series};
use super::{RunOptions, uniform_time};
use crate::integrate::DenseOutput;

/// The most series samples at which the beam-wide maxima (`summary.max_abs_w_beam`, `max_abs_a_beam`) are looked
/// for, evenly spread over the run; each looks over a grid of 4N + 1 points of the beam (docs/model.md, "Where the
/// maxima are").
const BEAM_MAXIMA_SAMPLES: usize = 1001;

/// The series and the modal snapshots taken so far, and the instants of the next ones.
pub(super) struct Recorder {
    t_end: f64,
    /// How many samples and snapshots the run takes ([`RunOptions::samples`], [`RunOptions::modal_samples`]).
    samples: usize,
    snapshots: usize,
    /// Index of the next series sample and of the next modal snapshot to take.
    next_sample: usize,
    next_snapshot: usize,
    pub(super) series: Series,
    pub(super) modal: ModalSnapshots,
}

/// One wheel's values at a series sample.
struct WheelSample {
    xi: f64,
    w_load: f64,
    u: f64,
    z: f64,
    force: f64,
    in_contact: bool,
}

impl Recorder {
    /// A recorder of the samples `options` asks for over [0, t_end], of `wheels` wheels and `modes` modes.
    pub(super) fn new(options: &RunOptions, t_end: f64, wheels: usize, modes: usize) -> Recorder {
        Recorder {
            t_end,
            samples: options.samples,
            snapshots: options.modal_samples,
            next_sample: 0,
            next_snapshot: 0,
            series: Series::with_capacity(options.samples, if wheels > 1 { wheels } else { 0 }),
            modal: ModalSnapshots {
                t: Vec::with_capacity(options.modal_samples),
                q: Vec::with_capacity(options.modal_samples * modes),
            },
        }
    }

    /// The time of the next series sample if it is at or before `until`.
    fn sample_due(&self, until: f64) -> Option<f64> {
        Self::due(self.next_sample, self.samples, self.t_end, until)
    }

    /// The time of the next modal snapshot if it is at or before `until`.
    fn snapshot_due(&self, until: f64) -> Option<f64> {
        Self::due(self.next_snapshot, self.snapshots, self.t_end, until)
    }

    fn due(next: usize, count: usize, t_end: f64, until: f64) -> Option<f64> {
        if next >= count {
            return None;
        }
        let t = uniform_time(next, count, t_end);
        (t <= until).then_some(t)
    }

    /// Whether the sample about to be taken is one at which the beam-wide maxima are looked for: no more than
    /// [`BEAM_MAXIMA_SAMPLES`], evenly spread (each costs a grid of 4N + 1 points over the beam).
    fn beam_maxima_due(&self) -> bool {
        let every = self.samples.div_ceil(BEAM_MAXIMA_SAMPLES).max(1);
        self.next_sample.is_multiple_of(every)
    }

    /// Keeps the modal coordinates of the state y as the next snapshot, at t.
    fn push_snapshot(&mut self, t: f64, layout: Layout, y: &DVector<f64>) {
        self.modal.t.push(t);
        self.modal.q.extend((0..layout.n).map(|i| y[layout.q(i)]));
        self.next_snapshot += 1;
    }

    /// Starts the next sample, at t: the beam's values.
    fn push_beam(&mut self, t: f64, w_midspan: f64, a_midspan: f64) {
        self.series.t.push(t);
        self.series.w_midspan.push(w_midspan);
        self.series.a_midspan.push(a_midspan);
    }

    /// Wheel k's values at the sample: the lead wheel's into the flat keys, and with several wheels each wheel's.
    fn push_wheel(&mut self, k: usize, v: WheelSample) {
        let series = &mut self.series;
        if k == 0 {
            series.xi.push(v.xi);
            series.w_load.push(v.w_load);
            series.u.push(v.u);
            series.z.push(v.z);
            series.contact_force.push(v.force);
            series.in_contact.push(v.in_contact);
        }
        if let Some(wheel) = series.wheels.get_mut(k) {
            wheel.xi.push(v.xi);
            wheel.w_load.push(v.w_load);
            wheel.u.push(v.u);
            wheel.z.push(v.z);
            wheel.contact_force.push(v.force);
            wheel.in_contact.push(v.in_contact);
        }
    }

    /// Ends the sample.
    fn finish_sample(&mut self) {
        self.next_sample += 1;
    }
}

impl Simulation<'_, '_> {
    /// Records the uniform samples and modal snapshots that fall in the step up to `until`, completing the step's
    /// dense output only if one does.
    pub(super) fn sample_until<D: DenseOutput>(&mut self, step: &mut D, until: f64) {
        if self.recorder.sample_due(until).is_none() && self.recorder.snapshot_due(until).is_none()
        {
            return;
        }
        step.prepare(&mut self.dynamics);
        let mut y = std::mem::replace(&mut self.scratch, DVector::zeros(0));
        while let Some(ts) = self.recorder.sample_due(until) {
            step.interpolate(ts.max(step.t0()), &mut y);
            self.record(ts, &y);
        }
        while let Some(ts) = self.recorder.snapshot_due(until) {
            step.interpolate(ts.max(step.t0()), &mut y);
            self.recorder.push_snapshot(ts, self.layout, &y);
        }
        self.scratch = y;
    }

    /// Adds one sample (the next uniform time) to the series: the lead wheel's flat keys, and with several wheels
    /// each wheel's.
    fn record(&mut self, t: f64, y: &DVector<f64>) {
        let l = self.layout;
        self.dynamics.evaluate(t, y);
        let midspan = self.observe(y);
        let acceleration = self.deck.fresh_acceleration(&self.dynamics, t, y);
        self.recorder.push_beam(t, midspan, acceleration);
        if self.recorder.beam_maxima_due() {
            // The acceleration's modal accelerations are the ones of the midspan value just taken.
            self.deck.observe_beam(
                &self.model.modes,
                &y.as_slice()[..l.n],
                self.extremes.w_midspan(),
                self.extremes.a_midspan(),
            );
        }
        for k in 0..l.wheels {
            let v = self.dynamics.values[k];
            let (u, force) = if self.dynamics.rests_off_beam(k) {
                (y[l.u(k)], self.model.ground_force(y, k))
            } else {
                (v.w + v.gap, v.force)
            };
            let z = if self.model.has_sprung_mass() {
                y[l.z(k)]
            } else {
                u
            };
            let sample = WheelSample {
                xi: self.dynamics.wheel_xi(k, t),
                w_load: v.w,
                u,
                z,
                force,
                in_contact: self.dynamics.phases[k] == Phase::Contact,
            };
            self.recorder.push_wheel(k, sample);
        }
        self.recorder.finish_sample();
    }
}

#[cfg(test)]
mod tests {
    use crate::scenario::Scenario;
    use crate::simulation::{RunOptions, simulate};

    /// The whole beam's shape at a kept instant agrees with the series at midspan, which is summed from the modal
    /// coordinates by another path (the midspan shapes computed once), and the run keeps none unless asked.
    #[test]
    fn modal_snapshots_are_kept_only_when_asked_and_match_the_series() {
        let scenario = Scenario::default();
        let none = simulate(&scenario, &RunOptions::default()).unwrap();
        assert!(none.modal.t.is_empty() && none.beam_shape(0.01, 3).is_empty());

        let options = RunOptions {
            samples: 101,
            modal_samples: 101,
            ..RunOptions::default()
        };
        let run = simulate(&scenario, &options).unwrap();
        assert_eq!(run.modal.t, run.series.t);
        assert_eq!(run.modal.q.len(), 101 * scenario.beam.modes);
        for (k, &t) in run.series.t.iter().enumerate() {
            let shape = run.beam_shape(t, 3);
            assert_eq!(shape[1].0, 0.5);
            let w = shape[1].1;
            let expected = run.series.w_midspan[k];
            assert!(
                (w - expected).abs() <= 1e-12 * run.summary.max_abs_w_midspan,
                "t = {t}: {w} vs {expected}"
            );
            // Pinned-pinned: no deflection at the supports.
            assert!(shape[0].1.abs() < 1e-15 && shape[2].1.abs() < 1e-12 * w.abs().max(1e-9));
        }
        // Between two kept instants the shape lies between theirs (linear interpolation of q).
        let mid = 0.5 * (run.modal.t[40] + run.modal.t[41]);
        let (a, b) = (run.series.w_midspan[40], run.series.w_midspan[41]);
        let w = run.beam_shape(mid, 3)[1].1;
        assert!((w - 0.5 * (a + b)).abs() <= 1e-12 * run.summary.max_abs_w_midspan);
    }
}
