//! The event loop of one run: steps the train's dynamics, locates each wheel's separation and landing on each step's
//! dense output, applies the contact law at a landing (with the other wheels in contact held on the beam), steps to
//! each wheel's entry and exit exactly, samples the series and keeps the extremes, within the event and step bounds.

use std::sync::atomic::Ordering;
use std::time::Instant;

use nalgebra::DVector;

use super::dynamics::{Dynamics, Layout, Model, Phase, Place, PointValues};
use super::flight::{FlightEnd, FlightStep, LandingFinder, RATE_WEIGHT};
use super::{
    Event, EventKind, Integrator, Interval, ModalSnapshots, PROGRESS_INTERVAL, PROGRESS_STEP,
    Progress, Run, RunOptions, Series, SimError, Summary, WheelSummary, uniform_time,
};
use crate::beam::ModalBasis;
use crate::contact::Impact;
use crate::design::{self, BeamGrid, DeckAcceleration};
use crate::integrate::{
    Crossing, DenseOutput, Dop853, Dopri5, Sdirk4, Stats, Stepper, StiffModes, Tolerances,
    find_crossing_with_ends,
};
use crate::numeric::golden_section_max;
use crate::scenario::{ContactLaw, Scenario, SolverMethod};

/// Interior points per step at which the event functions are sampled besides the ends, so that a contact force or a
/// gap that dips through zero and back inside one step is still seen: where an event is near (in flight, or a
/// contact force below half the static weight at an end of the step) a dip at least a quarter of a step wide is found,
/// elsewhere one at least half a step wide (a step is about a tenth of the highest mode's period); a shorter graze can
/// be missed unless its sampled minimum comes near zero.
const EVENT_SAMPLES_NEAR: usize = 3;
const EVENT_SAMPLES_FAR: usize = 1;

/// Interior points per step (or part of a step up to an event) at which the summary's extremes are sampled on the
/// dense output besides its ends; an interior sampled extreme that may beat the run's so far is then refined by a
/// golden-section search, so that the extremes depend neither on the series' samples nor on where the steps end.
const EXTREME_SAMPLES: usize = 4;
/// Where an extreme sampled at an end of the interval is probed, as a fraction of the sampling interval from that end:
/// a larger value there means the function peaks just inside.
const END_PROBE: f64 = 1e-3;
/// Golden-section steps of that refinement: they shrink the bracket (two sampling intervals) by 0.618²⁴ ≈ 1e-5, so a
/// smooth extreme is off by about 1e-10 of the function's curvature across the bracket.
const EXTREME_ITERATIONS: usize = 24;

/// The largest h·ω_N a DOP853 step may take. Its stability region reaches |hω| ≈ 6 on the imaginary axis, but near
/// that edge the error estimate no longer controls the highest modes, whose errors the contact force multiplies by
/// ω² (spurious events and a wrong peak force at many modes and low speed). 4 keeps the step at two thirds of the
/// edge, where accuracy rather than stability sets it (docs/performance.md, "The DOP853 step cap").
const DOP853_MAX_H_OMEGA: f64 = 4.0;

/// `auto` integrates a rigid contact with SDIRK4 instead of DOP853 when DOP853 would need at least this many steps at
/// its cap h·ω_N = [`DOP853_MAX_H_OMEGA`] over the run. A SDIRK4 step costs about five DOP853 steps, and its step
/// follows the solution rather than ω_N, so it pays where DOP853 is held at its cap for a long run (many modes at low
/// speed); the measured cross-over lies below this count (docs/performance.md, "Low speed and many modes: SDIRK4").
/// Where the landings ring every mode (high speed) SDIRK4 takes more steps than DOP853, and the capped count stays far
/// below this.
const AUTO_SDIRK4_MIN_CAPPED_STEPS: f64 = 80_000.0;

/// The largest h·Ω_N an SDIRK4 step may take, Ω_N = Nπv/L the rate at which the load's force on the highest mode
/// turns as it crosses that mode's half-waves. The modes above the step's reach follow the load quasi-statically, and
/// the contact force holds their sum Ψ(Ω²q) ≈ μΨΨᵀ f, so their small relative errors, which the state's tolerance does
/// not see (qₙ is far below atol), reach the force; with stage order 1 they grow like (h·Ω_N)². 0.05 keeps a nearly
/// rigid beam's force at the weight while costing little where the step is set by the solution (docs/model.md,
/// "Integrating rigid contact at many modes").
const SDIRK4_MAX_H_PASSAGE: f64 = 0.05;

/// A bound on the vehicle's own rate (1/s): each mass on its spring and damper, √(k/m) + c/m (a bound on the modulus of
/// its eigenvalues), for SDIRK4's interpolant ([`StiffModes::others_rate`]): a micro mass on a stiff spring rings far
/// above the beam (1 kg on 10¹² N/m: 10⁶ rad/s, with the beam's mode at 10⁻³ rad/s), and a step across it must not
/// interpolate those slots with their slopes.
fn vehicle_rate(model: &Model) -> f64 {
    let (k, c) = (model.stiffness, model.damping);
    let rate = |m: f64| {
        if m > 0.0 && model.constant_force.is_none() {
            (k / m).sqrt() + c / m
        } else {
            0.0
        }
    };
    if model.has_sprung_mass() {
        rate(model.sprung_mass).max(rate(model.unsprung_mass))
    } else {
        0.0
    }
}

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

/// The most series samples at which the beam-wide maxima (`summary.max_abs_w_beam`, `max_abs_a_beam`) are looked
/// for, evenly spread over the run; each looks over a grid of 4N + 1 points of the beam (docs/model.md, "Where the
/// maxima are").
const BEAM_MAXIMA_SAMPLES: usize = 1001;

/// The fewest integrator steps a traverse takes (the step is capped at 1/MIN_STEPS of the run's time).
const MIN_STEPS: f64 = 64.0;

/// A known instant at which a wheel enters (Place::OnBeam) or leaves (Place::Left) the beam.
#[derive(Clone, Copy, Debug)]
struct Transition {
    t: f64,
    wheel: usize,
    to: Place,
}

/// The event loop of one run.
pub(super) struct Simulation<'m, 'o> {
    model: &'m Model,
    layout: Layout,
    options: &'o RunOptions<'o>,
    dynamics: Dynamics<'m>,
    t_end: f64,
    event_tolerance: f64,
    gap_tolerance: f64,
    max_events: usize,
    max_steps: usize,
    method: SolverMethod,
    tolerances: Tolerances,
    /// ψₙ at the beam's output point, where the series' `w_midspan` and `a_midspan` are taken.
    psi_midspan: Vec<f64>,
    /// The deck acceleration filtered to the modes below the cut-off (docs/model.md, "Deck acceleration").
    deck: DeckAcceleration,
    /// Scratch: each wheel's position (m) and the force it presses the beam with (N), 0 off the beam, for `deck`.
    deck_positions: Vec<f64>,
    deck_forces: Vec<f64>,
    /// The search grid of the beam-wide deflection maximum, made at the first sample that needs it.
    beam_grid: Option<BeamGrid>,
    /// The largest |w| and filtered |a| over the whole beam at the series samples (m, m/s²).
    beam_w_max: f64,
    beam_a_max: f64,
    /// The largest static midspan deflection as the train crawls over the beam (m), the DAF's denominator.
    static_w_midspan: f64,
    /// Index of the next series sample and of the next modal snapshot to take.
    next_sample: usize,
    next_snapshot: usize,
    run: Run,
    scratch: DVector<f64>,
    y_event: DVector<f64>,
    /// Entries and exits after t = 0, in time order, and the next one due.
    transitions: Vec<Transition>,
    next_transition: usize,
    /// Every wheel's values at the start and at the end of the current step.
    start: Vec<PointValues>,
    end: Vec<PointValues>,
    /// Each wheel's open flight interval (an index into the run's separations).
    open: Vec<Option<usize>>,
    /// The extremes, signed so that larger is more extreme ([`Simulation::extreme_values`]): per wheel F, −F, −w_load
    /// (K entries each), then |w_midspan|.
    extremes: Vec<f64>,
    /// Scratch of the extremes' sampling ((EXTREME_SAMPLES + 2) × extremes) and of one evaluation.
    extreme_samples: Vec<f64>,
    extreme_now: Vec<f64>,
    /// The events that count against `solver.max_events`: separations, landings and bounces (not the `held-impulse`
    /// records of a landing).
    phase_events: usize,
    /// Scratch of a landing's impulses: the wheels in the system and their right-hand sides.
    impulse_wheels: Vec<usize>,
    impulse_values: Vec<f64>,
    /// Some under `solver.method = "auto"` for a rigid law that separates, with one wheel on a level track: its
    /// flights on the beam are then solved in closed form ([`Simulation::fly`]); `dop853` and `dopri5` integrate
    /// them, as cross-checks (docs/model.md "Closed-form flight").
    exact_flight: Option<LandingFinder<'m>>,
    /// Set when a landing search gave up ([`FlightEnd::Undecided`]): the integrator takes the rest of that flight.
    integrate_flight: bool,
    /// The longest piece of a closed-form flight whose extremes are sampled together: a DOP853 step's bound.
    flight_piece: f64,
}

impl<'m, 'o> Simulation<'m, 'o> {
    pub(super) fn new(model: &'m Model, scenario: &Scenario, options: &'o RunOptions<'o>) -> Self {
        let layout = model.layout();
        let wheels = layout.wheels;
        let t_end = model.end_time();
        let mut psi_midspan = vec![0.0; layout.n];
        model
            .modes
            .values(model.modes.output_point(), &mut psi_midspan);
        let omega_max = model.omega_sq.last().map_or(0.0, |w2| w2.sqrt());
        // The finder's gap is u − w of the state's first wheel block, with no running surface r(x).
        let closed_form_flight = scenario.solver.method == SolverMethod::Auto
            && model.hertz.is_none()
            && model.constant_force.is_none()
            && model.law.allows_separation()
            && wheels == 1
            && matches!(model.profile, crate::track::Profile::Level);
        let mut warnings = Vec::new();
        let b = &scenario.beam;
        let cutoff = design::acceleration_cutoff(b.accel_cutoff, &model.modes);
        let deck = DeckAcceleration::new(&model.modes, cutoff, b.damping_ratio, b.mass_per_length);
        if !deck.covers_cutoff() {
            let needed = design::modes_reaching_cutoff(&model.modes, cutoff).map_or_else(
                || format!("not even {} modes reach it", crate::schema::MAX_MODES),
                |n| format!("beam.modes = {n} reaches it"),
            );
            warnings.push(format!(
                "beam.modes = {} reaches only {:.1} Hz, below the deck-acceleration cut-off {cutoff:.1} Hz: the \
                 filtered acceleration a_midspan sums every mode and may still change with more modes; {needed}",
                layout.n,
                omega_max / (2.0 * std::f64::consts::PI),
            ));
        }
        if model.constant_force.is_some() && scenario.contact.law != ContactLaw::Bilateral {
            warnings.push(format!(
                "a moving force never separates: contact.law = {} is not used",
                scenario.contact.law
            ));
        }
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
        let extremes = 3 * wheels + 2;
        let mut extreme_start = vec![f64::NEG_INFINITY; extremes];
        extreme_start[3 * wheels] = 0.0;
        extreme_start[3 * wheels + 1] = 0.0;
        let series = Series::with_capacity(options.samples, if wheels > 1 { wheels } else { 0 });
        Simulation {
            model,
            layout,
            options,
            dynamics: Dynamics::new(model),
            t_end,
            event_tolerance: scenario.solver.event_tolerance,
            gap_tolerance: scenario.solver.atol,
            max_events: scenario.solver.max_events,
            max_steps: scenario.solver.max_steps,
            method: scenario.solver.method,
            tolerances: Tolerances {
                rtol: scenario.solver.rtol,
                atol: scenario.solver.atol,
            },
            psi_midspan,
            deck,
            beam_grid: None,
            deck_positions: vec![0.0; wheels],
            deck_forces: vec![0.0; wheels],
            beam_w_max: 0.0,
            beam_a_max: 0.0,
            static_w_midspan: design::static_deflection_of_train(
                &model.modes,
                model.static_load(),
                &scenario.train.offsets,
            ),
            next_sample: 0,
            next_snapshot: 0,
            run: Run {
                t_end,
                complete: true,
                separations: Vec::new(),
                events: Vec::new(),
                series,
                summary: Summary {
                    closed_form_flights: closed_form_flight,
                    ..Summary::default()
                },
                warnings,
                modes: model.modes.clone(),
                modal: ModalSnapshots {
                    t: Vec::with_capacity(options.modal_samples),
                    q: Vec::with_capacity(options.modal_samples * layout.n),
                },
                profile: model.profile.clone(),
                profile_origin: model.profile_origin,
            },
            scratch: DVector::zeros(layout.dimension()),
            y_event: DVector::zeros(layout.dimension()),
            transitions,
            next_transition: 0,
            start: vec![PointValues::default(); wheels],
            end: vec![PointValues::default(); wheels],
            open: vec![None; wheels],
            extremes: extreme_start,
            extreme_samples: vec![0.0; (EXTREME_SAMPLES + 2) * extremes],
            extreme_now: vec![0.0; extremes],
            phase_events: 0,
            impulse_wheels: Vec::with_capacity(wheels),
            impulse_values: Vec::with_capacity(wheels),
            exact_flight: closed_form_flight.then(|| {
                LandingFinder::new(model, scenario.solver.atol, scenario.solver.event_tolerance)
            }),
            integrate_flight: false,
            flight_piece: (t_end / MIN_STEPS).min(DOP853_MAX_H_OMEGA / omega_max),
        }
    }

    /// x/L of the lead wheel, on the beam.
    fn xi(&self, t: f64) -> f64 {
        self.model.position(t) / self.model.length
    }

    /// x/L of wheel k: clamped to the beam while it is on it, else where it is on the ground (below 0 before its
    /// entry, above 1 after its exit).
    fn wheel_xi(&self, k: usize, t: f64) -> f64 {
        let x = self.model.wheel_travel(k, t);
        let x = match self.dynamics.places[k] {
            Place::OnBeam => x.clamp(0.0, self.model.length),
            _ => x,
        };
        x / self.model.length
    }

    /// Runs the traverse with the stepper `solver.method` names.
    /// The integrator that ran is recorded in the summary ([`Integrator`]).
    pub(super) fn run(mut self) -> Result<Run, SimError> {
        let dimension = self.layout.dimension();
        // At least MIN_STEPS steps per run, so that event sampling never spans a large part of it (a first step
        // guessed from a quiet start can be long).
        let (max_step, tolerances) = (self.t_end / MIN_STEPS, self.tolerances);
        // A Hertz contact: exact modal propagation (docs/model.md "Hertz contact": how it is integrated).
        if let Some(stepper) =
            super::modal_adapter::stepper(self.model, self.method, tolerances, max_step)
        {
            self.run.summary.integrator = Integrator::Modal;
            return self.run_with(stepper);
        }
        let method = match self.method {
            SolverMethod::Auto if self.stiff_in_contact() => SolverMethod::Sdirk4,
            method => method,
        };
        match method {
            SolverMethod::Auto | SolverMethod::Dop853 | SolverMethod::Modal => {
                self.run.summary.integrator = Integrator::Dop853;
                let omega_max = self.model.omega_sq.last().map_or(0.0, |w2| w2.sqrt());
                let max_step = max_step.min(DOP853_MAX_H_OMEGA / omega_max);
                self.run_with(Dop853::new(dimension, tolerances).with_max_step(max_step))
            }
            SolverMethod::Dopri5 => {
                self.run.summary.integrator = Integrator::Dopri5;
                self.run_with(Dopri5::new(dimension, tolerances).with_max_step(max_step))
            }
            SolverMethod::Sdirk4 => {
                self.run.summary.integrator = Integrator::Sdirk4;
                let modes = StiffModes {
                    omega_sq: self.model.omega_sq.clone(),
                    two_zeta_omega: self.model.two_zeta_omega.clone(),
                    others_rate: vehicle_rate(self.model),
                };
                // The load's passage over the highest mode's shape: its force on mode N turns at Ω_N = Nπv/L.
                let n = self.model.omega_sq.len() as f64;
                let last_exit = self.model.exit_time_of(self.layout.wheels - 1);
                let fastest =
                    (self.model.velocity(0.0).abs()).max(self.model.velocity(last_exit).abs());
                let passage =
                    SDIRK4_MAX_H_PASSAGE * self.model.length / (n * std::f64::consts::PI * fastest);
                let max_step = max_step.min(passage);
                self.run_with(Sdirk4::new(dimension, tolerances, modes).with_max_step(max_step))
            }
        }
    }

    /// Whether `auto` takes SDIRK4: equations linear in the state (any law but Hertz, whose runs go to the modal
    /// stepper or stay with DOP853; the weakly coupled loads from their switch count have already gone to the modal
    /// stepper) whose run would take DOP853 at least [`AUTO_SDIRK4_MIN_CAPPED_STEPS`] steps at its stability cap.
    fn stiff_in_contact(&self) -> bool {
        // The beam's modes only: SDIRK4's preconditioner is theirs, and a vehicle stiffer than the beam is DOP853's.
        let omega_max = self.model.omega_sq.last().map_or(0.0, |w2| w2.sqrt());
        self.model.hertz.is_none()
            && self.t_end * omega_max / DOP853_MAX_H_OMEGA >= AUTO_SDIRK4_MIN_CAPPED_STEPS
    }

    /// Starts the integrator afresh at (t, y) (the run's start, a transition, an event, a flight handed back to the
    /// integrator): the contact forces there become the next step's start values, and the state's extremes are
    /// observed.
    fn restart<M: Stepper>(&mut self, integrator: &mut M, t: f64, y: &DVector<f64>) {
        integrator.reset(&mut self.dynamics, t, y);
        self.dynamics.evaluate(t, y);
        self.start.copy_from_slice(&self.dynamics.values);
        self.observe(y);
        self.observe_acceleration(t, y);
    }

    fn run_with<M: Stepper>(mut self, mut integrator: M) -> Result<Run, SimError> {
        let mut y = self.model.initial_state();
        let mut t = 0.0;
        self.restart(&mut integrator, t, &y);
        let mut reported = (0.0, Instant::now());
        while t < self.t_end {
            if let Some(Progress(report)) = self.options.progress {
                let done = t / self.t_end;
                if done - reported.0 >= PROGRESS_STEP
                    || (done > reported.0 && reported.1.elapsed() >= PROGRESS_INTERVAL)
                {
                    report(done);
                    reported = (done, Instant::now());
                }
            }
            if self
                .options
                .cancel
                .is_some_and(|c| c.load(Ordering::Relaxed))
            {
                return Err(SimError::Cancelled);
            }
            if integrator.stats().accepted >= self.max_steps {
                let why = format!(
                    "the step bound solver.max_steps = {} was reached",
                    self.max_steps
                );
                self.stop(t, why);
                break;
            }
            // Wheels entering or leaving the beam now: the right-hand side changes there, so the integrator restarts.
            if self
                .transitions
                .get(self.next_transition)
                .is_some_and(|tr| tr.t <= t)
            {
                while let Some(&tr) = self.transitions.get(self.next_transition)
                    && tr.t <= t
                {
                    self.next_transition += 1;
                    self.transition(t, &mut y, tr);
                }
                if !self.run.complete || self.pulling_without_events_left(t, &y) {
                    break;
                }
                self.restart(&mut integrator, t, &y);
                continue;
            }
            let t_bound = self
                .transitions
                .get(self.next_transition)
                .map_or(self.t_end, |tr| tr.t.min(self.t_end));
            let closed_form = self.exact_flight.is_some()
                && self.dynamics.phases[0] == Phase::Flight
                && self.dynamics.places[0] == Place::OnBeam
                && !self.integrate_flight;
            // The step's view borrows the integrator: everything that reads the dense output happens in this scope.
            let (t_step_end, event) = if closed_form {
                match self.fly(t, &y, t_bound) {
                    (end, FlightEnd::Landing(t_landing)) => (end, Some(t_landing)),
                    (end, FlightEnd::Exit) => (end, None),
                    (end, FlightEnd::Undecided(_)) => {
                        // The search gave up: the integrator flies on from where it stopped.
                        t = end;
                        y.copy_from(&self.y_event);
                        self.integrate_flight = true;
                        self.restart(&mut integrator, t, &y);
                        continue;
                    }
                }
            } else {
                let mut step = integrator
                    .step(&mut self.dynamics, t_bound)
                    .map_err(|error| SimError::Integrator {
                        xi: self.xi(t),
                        error,
                    })?;
                self.dynamics.step_end(&mut step, &mut self.scratch);
                self.end.copy_from_slice(&self.dynamics.values);
                let event = self.locate_event(&mut step);
                let until = event.unwrap_or(step.t1());
                step.prepare(&mut self.dynamics);
                self.refine_extremes(&step, until);
                self.sample_until(&mut step, until);
                (step.t1(), event)
            };
            let Some(t_event) = event else {
                t = t_step_end;
                if closed_form {
                    y.copy_from(&self.y_event);
                    self.dynamics.evaluate(t, &y);
                    self.end.copy_from_slice(&self.dynamics.values);
                } else {
                    y.copy_from(integrator.y());
                    self.dynamics.values.copy_from_slice(&self.end);
                }
                self.observe(&y);
                self.observe_acceleration(t, &y);
                std::mem::swap(&mut self.start, &mut self.end);
                continue;
            };
            t = t_event;
            y.copy_from(&self.y_event);
            self.dynamics.evaluate(t, &y);
            self.observe(&y);
            self.observe_acceleration(t, &y);
            if self.phase_events >= self.max_events {
                self.stop(t, self.event_bound());
                break;
            }
            self.apply_events(t, &mut y);
            self.integrate_flight = false;
            // A landing that would release more held wheels than events are left stopped the run.
            if !self.run.complete || self.pulling_without_events_left(t, &y) {
                break;
            }
            self.restart(&mut integrator, t, &y);
        }
        if let Some(Progress(report)) = self.options.progress {
            report(t / self.t_end);
        }
        Ok(self.finish(t, integrator.stats()))
    }

    /// The one wheel's flight from (t, y) in closed form ([`LandingFinder::first_landing`]), to the landing or to
    /// `t_max` (its exit, or the end of the run): the series and the extremes are taken from the exact solution in
    /// pieces no longer than a DOP853 step, as from an integrator's steps. Returns the time where the search ended and
    /// how; the state there is left in `y_event`.
    fn fly(&mut self, t: f64, y: &DVector<f64>, t_max: f64) -> (f64, FlightEnd) {
        let Some(mut finder) = self.exact_flight.take() else {
            unreachable!("fly is called only with the closed-form flight on")
        };
        let outcome = finder.first_landing(t, y, t_max);
        let until = match outcome {
            FlightEnd::Landing(t) | FlightEnd::Undecided(t) => t,
            FlightEnd::Exit => t_max,
        };
        self.y_event.copy_from(&finder.state);
        let pieces = ((until - t) / self.flight_piece).ceil().max(1.0) as usize;
        let mut t0 = t;
        for k in 1..=pieces {
            let t1 = if k == pieces {
                until
            } else {
                t + (until - t) * (k as f64 / pieces as f64)
            };
            let mut step = FlightStep {
                motion: &finder.motion,
                t_start: t,
                y_start: y,
                t0,
                t1,
            };
            self.refine_extremes(&step, t1);
            self.sample_until(&mut step, t1);
            t0 = t1;
        }
        self.exact_flight = Some(finder);
        (until, outcome)
    }

    /// A wheel in rigid contact whose force already pulls would leave again at once; with no event left, the run
    /// stops rather than hold a pulling contact (and says so).
    fn pulling_without_events_left(&mut self, t: f64, y: &DVector<f64>) -> bool {
        if self.phase_events < self.max_events || !self.model.law.allows_separation() {
            return false;
        }
        self.dynamics.evaluate(t, y);
        let pulling = (0..self.layout.wheels)
            .any(|k| self.dynamics.rigidly_held(k) && self.dynamics.values[k].force <= 0.0);
        if pulling {
            self.stop(t, self.event_bound());
        }
        pulling
    }

    /// What a warning says when the event bound acts.
    fn event_bound(&self) -> String {
        format!(
            "the event bound solver.max_events = {} was reached",
            self.max_events
        )
    }

    /// Stops the run early at t with a warning (a bound acted).
    fn stop(&mut self, t: f64, why: String) {
        self.run.complete = false;
        self.run.t_end = t;
        self.run.warnings.push(format!(
            "{why} at t = {t:.6} s, x/L = {:.4}; the run stopped there",
            self.xi(t)
        ));
    }

    /// Whether wheel k can have an event now: on the beam or riding a slab, and in flight or under a law that lets it
    /// separate.
    fn may_have_event(&self, k: usize) -> bool {
        !self.dynamics.rests_off_beam(k)
            && (self.dynamics.phases[k] == Phase::Flight || self.model.law.allows_separation())
    }

    /// Wheel k's event function: the contact force in rigid contact; in flight max(gap + tolerance, RATE_WEIGHT ·
    /// (u̇ − ẇ)); with a Hertz contact the compression δ = −gap in contact and the gap in flight. Each falls through
    /// zero at the wheel's event.
    fn event_value(&self, k: usize, v: &PointValues) -> f64 {
        match (self.dynamics.phases[k], self.model.hertz.is_some()) {
            (Phase::Contact, true) => -v.gap,
            (Phase::Flight, true) => v.gap,
            (Phase::Contact, false) => v.force,
            (Phase::Flight, false) => (v.gap + self.gap_tolerance).max(RATE_WEIGHT * v.gap_rate),
        }
    }

    /// The least event function over the wheels that may have an event (+∞ if none may).
    fn least_event_value(&self, values: &[PointValues]) -> f64 {
        (0..self.layout.wheels)
            .filter(|&k| self.may_have_event(k))
            .map(|k| self.event_value(k, &values[k]))
            .fold(f64::INFINITY, f64::min)
    }

    /// The first event inside the step, if any, of any wheel: the root of the least of the wheels' event functions
    /// ([`Simulation::event_value`]), so the earliest wheel's. For a landing, the first instant at which the gap is at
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
    fn locate_event<D: DenseOutput>(&mut self, step: &mut D) -> Option<f64> {
        let wheels = self.layout.wheels;
        if !(0..wheels).any(|k| self.may_have_event(k)) {
            return None;
        }
        step.prepare(&mut self.dynamics);
        let near = (0..wheels).any(|k| {
            self.may_have_event(k)
                && (self.dynamics.phases[k] == Phase::Flight
                    || self.start[k].force.min(self.end[k].force) < 0.5 * self.model.weight())
        });
        let interior_samples = if near {
            EVENT_SAMPLES_NEAR
        } else {
            EVENT_SAMPLES_FAR
        };
        let ends = (
            self.least_event_value(&self.start),
            self.least_event_value(&self.end),
        );
        let mut scratch = std::mem::replace(&mut self.scratch, DVector::zeros(0));
        let mut y_event = std::mem::replace(&mut self.y_event, DVector::zeros(0));
        let tolerance = self.event_tolerance;
        let found = find_crossing_with_ends(
            &*step,
            |t, y| {
                self.dynamics.evaluate(t, y);
                self.least_event_value(&self.dynamics.values)
            },
            ends,
            Crossing::Falling,
            interior_samples,
            tolerance,
            &mut scratch,
            &mut y_event,
        );
        self.scratch = scratch;
        self.y_event = y_event;
        found
    }

    /// Applies the events due at t to the state (every wheel's values evaluated at (t, y)). A wheel's event is due
    /// when its event function is at or below zero there (the one whose root was found, and any other that crossed
    /// within the same located instant). In this order:
    /// 1. the wheels in rigid contact that are due separate (they carry no force, so no impulse);
    /// 2. the wheels in flight that are due land together, by the contact law, with every wheel still in rigid
    ///    contact held on the beam ([`Simulation::land`]);
    /// 3. any wheel in rigid contact whose force is now ≤ 0 leaves at once, the most pulling first, the forces solved
    ///    again after each (docs/model.md "Leaving again at once, and the event bound"), while events are left.
    fn apply_events(&mut self, t: f64, y: &mut DVector<f64>) {
        let wheels = self.layout.wheels;
        let due: Vec<usize> = {
            let values = &self.dynamics.values;
            let candidates = (0..wheels).filter(|&k| self.may_have_event(k));
            let mut due: Vec<usize> = candidates
                .clone()
                .filter(|&k| self.event_value(k, &values[k]) <= 0.0)
                .collect();
            if due.is_empty() {
                // The root located to its tolerance on the near side: the wheel whose function is least there.
                due.extend(candidates.min_by(|&a, &b| {
                    self.event_value(a, &values[a])
                        .total_cmp(&self.event_value(b, &values[b]))
                }));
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
    fn separate(&mut self, t: f64, y: &mut DVector<f64>, k: usize) {
        let l = self.layout;
        let s = self.dynamics.sums[k];
        y[l.u(k)] = s.w;
        y[l.ud(k)] = s.w_dot;
        self.start_flight(t, k);
    }

    /// Step 3 of [`Simulation::apply_events`]: wheels in rigid contact with a force ≤ 0 leave, one at a time.
    fn leave_while_pulling(&mut self, t: f64, y: &mut DVector<f64>) {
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

    /// The wheels of `landing` (in flight, gap closed) land at t by the contact law (docs/model.md "Landing laws" and
    /// "Trains").
    ///
    /// Velocity matching: each takes the beam's displacement and velocity, no impulse. Plastic and restitution: the
    /// impulses p of the landing wheels and of every wheel held in rigid contact solve (I + μG) p = b with
    /// b = −m_u (1 + e) (u̇ − ẇ)⁻ for a landing wheel (e = 0 plastic, or a landing slower than the stick speed) and
    /// b = 0 for a held one (its relative velocity stays 0): after them the landing wheel's relative velocity is −e
    /// times what it was. A held wheel whose impulse comes out negative would be pulled onto the beam: it is released
    /// instead (it separates, with its velocity before the landing), the most negative first, and the rest solved
    /// again, unless it would leave slower than `contact.stick_speed`: then it stays held, with its small pulling
    /// impulse (without that rule two wheels close together release each other at every landing, and their landings
    /// chatter forever). One wheel landing alone has the closed form (Eq. 18) of [`Impact::landing`].
    ///
    /// A wheel landing on a slab meets rigid ground (ΨΨᵀ = 0, an infinite point mass): its impulse is the closed form
    /// with 1/M = 0, p = m_u (1 + e)(ẇ − u̇)⁻ with ẇ the slab surface's rate ẋ r′, and it touches no other wheel.
    fn land(&mut self, t: f64, y: &mut DVector<f64>, landing: &[usize]) {
        let (on_beam, on_slab): (Vec<usize>, Vec<usize>) = landing
            .iter()
            .partition(|&&k| self.dynamics.places[k] == Place::OnBeam);
        for k in on_slab {
            self.land_on(t, y, &[k]);
        }
        if !on_beam.is_empty() {
            self.land_on(t, y, &on_beam);
        }
    }

    /// Stops the run at a landing whose releases would pass `solver.max_events` (docs/model.md "Trains": the event
    /// bound).
    fn stop_at_releases(&mut self, t: f64, landing: &[usize], released: usize) {
        let left = self.max_events.saturating_sub(self.phase_events);
        let why = format!(
            "the event bound solver.max_events = {} would be passed by the landing of wheel {} there, which releases \
             {released} held wheel{} ({} events, {left} left; raise solver.max_events)",
            self.max_events,
            landing
                .iter()
                .map(|k| k.to_string())
                .collect::<Vec<_>>()
                .join(", "),
            if released == 1 { "" } else { "s" },
            released + landing.len(),
        );
        self.stop(t, why);
    }

    /// [`Simulation::land`] of wheels all on the beam, or of one wheel on a slab.
    fn land_on(&mut self, t: f64, y: &mut DVector<f64>, landing: &[usize]) {
        let l = self.layout;
        let m = self.model;
        if m.law == ContactLaw::VelocityMatching {
            for &k in landing {
                let s = self.dynamics.sums[k];
                y[l.u(k)] = s.w;
                y[l.ud(k)] = s.w_dot;
                self.end_flight(t, k);
                self.push_event(EventKind::Reattachment, t, k, Some(0.0));
            }
            return;
        }
        let impact = |inverse_point_mass: f64| Impact {
            law: m.law,
            restitution: m.restitution,
            stick_speed: m.stick_speed,
            unsprung_mass: m.unsprung_mass,
            inverse_point_mass,
        };
        let bounces: Vec<bool> = landing
            .iter()
            .map(|&k| {
                let s = self.dynamics.sums[k];
                impact(s.psi_sq / m.beam_mass)
                    .landing(y[l.ud(k)], s.w_dot)
                    .bounces
            })
            .collect();
        let on_beam = self.dynamics.places[landing[0]] == Place::OnBeam;
        let mut held: Vec<usize> = (0..l.wheels)
            .filter(|&k| {
                on_beam && self.dynamics.places[k] == Place::OnBeam && self.dynamics.rigidly_held(k)
            })
            .collect();
        if let ([k], []) = (landing, held.as_slice()) {
            // The closed form, as one wheel always had it (q̇⁺ = q̇⁻ − p Ψᵀ/(ρAL), u̇⁺ = u̇⁻ + p/m_u, Eq. 14, 16).
            let s = self.dynamics.sums[*k];
            let p = impact(s.psi_sq / m.beam_mass)
                .landing(y[l.ud(*k)], s.w_dot)
                .impulse;
            self.finish_landing(t, y, landing, &bounces, &[], &[p]);
            return;
        }
        let mut impulses = self.landing_impulses(y, landing, &bounces, &held);
        let mut released = Vec::new();
        loop {
            let pulled = (landing.len()..impulses.len())
                .filter(|&r| impulses[r] < 0.0)
                .min_by(|&a, &b| impulses[a].total_cmp(&impulses[b]));
            let Some(r) = pulled else { break };
            let k = held[r - landing.len()];
            let without: Vec<usize> = held.iter().copied().filter(|&j| j != k).collect();
            let trial = self.landing_impulses(y, landing, &bounces, &without);
            // Released, wheel k keeps its velocity while the beam under it moves by −Σ_i G_ki p_i/(ρAL).
            let psi_k = self.dynamics.psi(k);
            let lift: f64 = landing
                .iter()
                .chain(&without)
                .zip(&trial)
                .map(|(&i, &p)| {
                    let g: f64 = psi_k
                        .iter()
                        .zip(self.dynamics.psi(i))
                        .map(|(a, b)| a * b)
                        .sum();
                    g * p / m.beam_mass
                })
                .sum();
            if lift < m.stick_speed {
                // It would leave slower than the stick speed: it stays held (so that releases and landings of
                // neighbouring wheels cannot chatter forever), and its small pulling impulse keeps it on the beam.
                break;
            }
            released.push(k);
            held = without;
            impulses = trial;
        }
        // Every release is a separation: with too few events left for them and the landing, the run stops before
        // the landing rather than hold a wheel that would be pulled.
        if self.phase_events + released.len() + landing.len() > self.max_events
            && !released.is_empty()
        {
            self.stop_at_releases(t, landing, released.len());
            return;
        }
        for k in released {
            self.separate(t, y, k);
        }
        self.finish_landing(t, y, landing, &bounces, &held, &impulses);
    }

    /// The impulses of a landing (see [`Simulation::land`]) of the wheels `landing` with the wheels `held` held, in
    /// that order.
    fn landing_impulses(
        &mut self,
        y: &DVector<f64>,
        landing: &[usize],
        bounces: &[bool],
        held: &[usize],
    ) -> Vec<f64> {
        let l = self.layout;
        let m = self.model;
        self.impulse_wheels.clear();
        self.impulse_values.clear();
        for (&k, &bounce) in landing.iter().zip(bounces) {
            let e = if bounce { m.restitution } else { 0.0 };
            let relative = y[l.ud(k)] - self.dynamics.sums[k].w_dot;
            self.impulse_wheels.push(k);
            self.impulse_values
                .push(-m.unsprung_mass * (1.0 + e) * relative);
        }
        self.impulse_wheels.extend_from_slice(held);
        self.impulse_values.extend(held.iter().map(|_| 0.0));
        let mut values = std::mem::take(&mut self.impulse_values);
        let wheels = std::mem::take(&mut self.impulse_wheels);
        if !self.dynamics.solve_for(&wheels, &mut values) {
            // A non-finite state: the impulses are not numbers, and the integrator reports the failure.
            values.fill(f64::NAN);
        }
        let impulses = values.clone();
        self.impulse_values = values;
        self.impulse_wheels = wheels;
        impulses
    }

    /// Applies a landing's impulses (landing wheels first, then the held ones) and records the landing wheels'
    /// events, then each held wheel's impulse as a `held-impulse` event (docs/model.md "Trains").
    fn finish_landing(
        &mut self,
        t: f64,
        y: &mut DVector<f64>,
        landing: &[usize],
        bounces: &[bool],
        held: &[usize],
        impulses: &[f64],
    ) {
        let l = self.layout;
        let m = self.model;
        for (r, &k) in landing.iter().chain(held).enumerate() {
            self.dynamics.apply_impulse(y, k, impulses[r]);
        }
        for (r, (&k, &bounce)) in landing.iter().zip(bounces).enumerate() {
            let p = impulses[r];
            y[l.ud(k)] += p / m.unsprung_mass;
            let kind = if bounce {
                // The mass leaves from the beam's surface with the reversed relative velocity.
                y[l.u(k)] = self.dynamics.sums[k].w;
                EventKind::Bounce
            } else {
                self.end_flight(t, k);
                EventKind::Reattachment
            };
            self.push_event(kind, t, k, Some(p));
        }
        for (r, &k) in held.iter().enumerate() {
            self.push_event(
                EventKind::HeldImpulse,
                t,
                k,
                Some(impulses[landing.len() + r]),
            );
        }
    }

    fn push_event(&mut self, kind: EventKind, t: f64, wheel: usize, impulse: Option<f64>) {
        if kind != EventKind::HeldImpulse {
            self.phase_events += 1;
        }
        let xi = self.wheel_xi(wheel, t);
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
        let xi = self.wheel_xi(k, t);
        let (xi_end, t_end) = if self.dynamics.places[k] == Place::Left {
            (self.wheel_xi(k, self.t_end), self.t_end)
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
    fn end_flight(&mut self, t: f64, k: usize) {
        self.dynamics.phases[k] = Phase::Contact;
        if let Some(open) = self.open[k].take() {
            let xi = self.wheel_xi(k, t);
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
    fn transition(&mut self, t: f64, y: &mut DVector<f64>, tr: Transition) {
        let l = self.layout;
        let k = tr.wheel;
        let m = self.model;
        let rigid = m.hertz.is_none() && m.constant_force.is_none();
        match tr.to {
            Place::Left => {
                self.dynamics.places[k] = Place::Left;
                if m.hertz.is_some() && !self.dynamics.rests_off_beam(k) {
                    if let Some(open) = self.open[k] {
                        let xi_end = self.wheel_xi(k, self.t_end);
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
                y[l.u(k)] = s.w + m.ground_level();
                y[l.ud(k)] = s.w_dot;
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
                    y[l.ud(k)]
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
                y[l.u(k)] = s.w;
                y[l.ud(k)] = before;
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

    /// Records the uniform samples and modal snapshots that fall in the step up to `until`, completing the step's
    /// dense output only if one does.
    fn sample_until<D: DenseOutput>(&mut self, step: &mut D, until: f64) {
        let (samples, snapshots) = (self.options.samples, self.options.modal_samples);
        let due = |next: usize, count: usize| {
            next < count && uniform_time(next, count, self.t_end) <= until
        };
        if !due(self.next_sample, samples) && !due(self.next_snapshot, snapshots) {
            return;
        }
        step.prepare(&mut self.dynamics);
        let mut y = std::mem::replace(&mut self.scratch, DVector::zeros(0));
        while self.next_sample < samples {
            let ts = uniform_time(self.next_sample, samples, self.t_end);
            if ts > until {
                break;
            }
            step.interpolate(ts.max(step.t0()), &mut y);
            self.record(ts, &y);
        }
        while self.next_snapshot < snapshots {
            let ts = uniform_time(self.next_snapshot, snapshots, self.t_end);
            if ts > until {
                break;
            }
            step.interpolate(ts.max(step.t0()), &mut y);
            let l = self.layout;
            self.run.modal.t.push(ts);
            self.run.modal.q.extend((0..l.n).map(|i| y[l.q(i)]));
            self.next_snapshot += 1;
        }
        self.scratch = y;
    }

    /// Adds one sample (the next uniform time) to the series: the lead wheel's flat keys, and with several wheels
    /// each wheel's.
    fn record(&mut self, t: f64, y: &DVector<f64>) {
        let l = self.layout;
        self.dynamics.evaluate(t, y);
        let midspan = self.observe(y);
        let acceleration = self.fresh_deck_acceleration(t, y);
        self.run.series.t.push(t);
        self.run.series.w_midspan.push(midspan);
        self.run.series.a_midspan.push(acceleration);
        // The beam-wide maxima at no more than BEAM_MAXIMA_SAMPLES samples, evenly spread: each costs a grid of 4N + 1
        // points over the beam.
        let every = self.options.samples.div_ceil(BEAM_MAXIMA_SAMPLES).max(1);
        if !self.next_sample.is_multiple_of(every) {
            self.finish_record(t, y);
            return;
        }
        // The summary takes the larger of each beam-wide maximum and its midspan extreme (`finish`), so a sample
        // whose bound stays under both running values cannot change it and is not searched. The acceleration's
        // modal accelerations are the ones of the midspan value just taken.
        let slot = 3 * l.wheels;
        let a_floor = self.beam_a_max.max(self.extremes[slot + 1]);
        if let Some((_, a_beam)) = self.deck.last_max_over_beam(a_floor) {
            self.beam_a_max = self.beam_a_max.max(a_beam);
        }
        let modes = &self.model.modes;
        let grid = self.beam_grid.get_or_insert_with(|| BeamGrid::new(modes));
        let q = &y.as_slice()[..l.n];
        if !grid.below(q, self.beam_w_max.max(self.extremes[slot])) {
            let (_, w_beam) = grid.max(q);
            self.beam_w_max = self.beam_w_max.max(w_beam);
        }
        self.finish_record(t, y);
    }

    /// The wheels' part of [`Simulation::record`], and the count of samples taken.
    fn finish_record(&mut self, t: f64, y: &DVector<f64>) {
        let l = self.layout;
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
            let xi = self.wheel_xi(k, t);
            let in_contact = self.dynamics.phases[k] == Phase::Contact;
            let series = &mut self.run.series;
            if k == 0 {
                series.xi.push(xi);
                series.w_load.push(v.w);
                series.u.push(u);
                series.z.push(z);
                series.contact_force.push(force);
                series.in_contact.push(in_contact);
            }
            if let Some(wheel) = series.wheels.get_mut(k) {
                wheel.xi.push(xi);
                wheel.w_load.push(v.w);
                wheel.u.push(u);
                wheel.z.push(z);
                wheel.contact_force.push(force);
                wheel.in_contact.push(in_contact);
            }
        }
        self.next_sample += 1;
    }

    /// Looks for the summary's extremes inside [t0, until] of a prepared step ([`EXTREME_SAMPLES`]): an interior
    /// sampled extreme v with neighbours v₋, v₊ is refined when v + max(v − v₋, v − v₊) could beat the extreme so far.
    /// That margin is safe for a function close to a parabola over the two intervals: its peak exceeds the largest of
    /// three equally spaced samples by at most a quarter of the larger difference.
    fn refine_extremes<D: DenseOutput>(&mut self, step: &D, until: f64) {
        let t0 = step.t0();
        if until <= t0 {
            return;
        }
        let count = self.extremes.len();
        let mut y = std::mem::replace(&mut self.scratch, DVector::zeros(0));
        let mut samples = std::mem::take(&mut self.extreme_samples);
        let points = EXTREME_SAMPLES + 2;
        let time = |k: usize| t0 + (until - t0) * (k as f64 / (points - 1) as f64);
        for (k, sample) in samples.chunks_exact_mut(count).enumerate() {
            self.extreme_values(step, time(k), &mut y);
            sample.copy_from_slice(&self.extreme_now);
        }
        let at = |k: usize, which: usize| samples[k * count + which];
        for which in 0..count {
            let (k, v) = (0..points)
                .map(|k| at(k, which))
                .enumerate()
                .max_by(|a, b| a.1.total_cmp(&b.1))
                .expect("at least two samples");
            if v == f64::NEG_INFINITY {
                // The wheel was off the beam.
                continue;
            }
            // The bracket around the sampled extreme; at an end of the interval, that end and its neighbour, searched
            // only if the function still rises into the interval there (else the extreme is the end itself).
            let at_end = k == 0 || k == points - 1;
            let (left, right) = match k {
                0 => (0, 1),
                _ if at_end => (k - 1, k),
                _ => (k - 1, k + 1),
            };
            let margin = (v - at(left, which)).max(v - at(right, which));
            if v + margin <= self.extremes[which] {
                continue;
            }
            // |w_midspan| needs the modal coordinates only: not the contact forces nor the deck acceleration that
            // `extreme_values` evaluates for the other extremes (the same sum, so the same value).
            let midspan_only = which == 3 * self.layout.wheels;
            let mut value_at = |this: &mut Self, t: f64| {
                if midspan_only {
                    step.interpolate(t, &mut y);
                    return this.midspan_deflection(&y).abs();
                }
                this.extreme_values(step, t, &mut y);
                this.extreme_now[which]
            };
            if at_end {
                let inner = if k == 0 { right } else { left };
                let probe = time(k) + END_PROBE * (time(inner) - time(k));
                if value_at(self, probe) <= v {
                    continue;
                }
            }
            let bracket = (time(left), time(right));
            let found =
                golden_section_max(|t| value_at(self, t), bracket, EXTREME_ITERATIONS, None);
            self.extremes[which] =
                self.extremes[which].max(v.max(found.lower.1).max(found.upper.1));
        }
        self.extreme_samples = samples;
        self.scratch = y;
    }

    /// The summary's extremes at t on the step's dense output, into `extreme_now`, each signed so that larger is more
    /// extreme: per wheel F, −F, −w_load (−∞ for a wheel off the beam), then |w_midspan|.
    fn extreme_values<D: DenseOutput>(&mut self, step: &D, t: f64, y: &mut DVector<f64>) {
        step.interpolate(t, y);
        self.dynamics.evaluate(t, y);
        let l = self.layout;
        let wheels = l.wheels;
        for k in 0..wheels {
            let (f, w) = if self.dynamics.places[k] == Place::OnBeam {
                let v = self.dynamics.values[k];
                (v.force, v.w)
            } else {
                (f64::NAN, f64::NAN)
            };
            let off = |x: f64| if x.is_nan() { f64::NEG_INFINITY } else { x };
            self.extreme_now[k] = off(f);
            self.extreme_now[wheels + k] = off(-f);
            self.extreme_now[2 * wheels + k] = off(-w);
        }
        self.extreme_now[3 * wheels] = self.midspan_deflection(y).abs();
        self.extreme_now[3 * wheels + 1] = self.fresh_deck_acceleration(t, y).abs();
    }

    /// The filtered midspan acceleration (m/s²) at a state whose values `dynamics` holds; fills `deck_positions` and
    /// `deck_forces` with the wheels' positions and the forces they press the beam with (0 off the beam or in flight).
    fn deck_acceleration(&mut self, t: f64, y: &DVector<f64>) -> f64 {
        self.fill_deck_loads(t);
        let n = self.layout.n;
        self.deck.at_output_point(
            &y.as_slice()[..2 * n],
            &self.deck_positions,
            &self.deck_forces,
        )
    }

    /// [`Simulation::deck_acceleration`] just after `dynamics` was evaluated at (t, y): the shapes at the wheels on
    /// the beam are the ones that evaluation took at the same positions, not evaluated again.
    fn fresh_deck_acceleration(&mut self, t: f64, y: &DVector<f64>) -> f64 {
        self.fill_deck_loads(t);
        let n = self.layout.n;
        let dynamics = &self.dynamics;
        self.deck.at_output_point_with(
            &y.as_slice()[..2 * n],
            &self.deck_positions,
            &self.deck_forces,
            |k| (dynamics.places[k] == Place::OnBeam).then(|| dynamics.psi(k)),
        )
    }

    /// The wheels' positions and the forces they press the beam with, into `deck_positions` and `deck_forces`.
    fn fill_deck_loads(&mut self, t: f64) {
        for k in 0..self.layout.wheels {
            let on_beam = self.dynamics.places[k] == Place::OnBeam;
            self.deck_positions[k] = self.model.wheel_travel(k, t).clamp(0.0, self.model.length);
            self.deck_forces[k] = if on_beam {
                self.dynamics.values[k].force
            } else {
                0.0
            };
        }
    }

    /// Updates the extremes with a state whose values `dynamics` holds; returns the deflection at midspan (m).
    fn observe(&mut self, y: &DVector<f64>) -> f64 {
        let l = self.layout;
        let wheels = l.wheels;
        for k in 0..wheels {
            if self.dynamics.places[k] != Place::OnBeam {
                continue;
            }
            let v = self.dynamics.values[k];
            let e = &mut self.extremes;
            e[k] = e[k].max(v.force);
            e[wheels + k] = e[wheels + k].max(-v.force);
            e[2 * wheels + k] = e[2 * wheels + k].max(-v.w);
        }
        let midspan = self.midspan_deflection(y);
        self.extremes[3 * wheels] = self.extremes[3 * wheels].max(midspan.abs());
        midspan
    }

    /// The deflection at the beam's output point (m) of a state: the series' `w_midspan`.
    fn midspan_deflection(&self, y: &DVector<f64>) -> f64 {
        let l = self.layout;
        (0..l.n).map(|i| self.psi_midspan[i] * y[l.q(i)]).sum()
    }

    /// Like [`Simulation::observe`] for the filtered midspan acceleration, at a step end or an event.
    fn observe_acceleration(&mut self, t: f64, y: &DVector<f64>) {
        let a = self.deck_acceleration(t, y).abs();
        let slot = 3 * self.layout.wheels + 1;
        self.extremes[slot] = self.extremes[slot].max(a);
    }

    fn finish(mut self, t: f64, stats: Stats) -> Run {
        if self.run.complete {
            self.run.t_end = t;
        }
        let t_stop = self.run.t_end;
        for k in 0..self.layout.wheels {
            if let Some(open) = self.open[k] {
                let xi_stop = self.wheel_xi(k, t_stop);
                let interval = &mut self.run.separations[open];
                if interval.t_end > t_stop {
                    interval.t_end = t_stop;
                    interval.xi_end = xi_stop;
                }
            }
        }
        let wheels = self.layout.wheels;
        let e = &self.extremes;
        let finite = |x: f64| x.is_finite().then_some(x);
        let weight = self.model.static_load();
        let per_wheel: Vec<WheelSummary> = (0..wheels)
            .map(|k| {
                let max = finite(e[k]);
                // + 0.0 turns the −0 of a force that fell to exactly zero into 0.
                let min = finite(-e[wheels + k] + 0.0);
                let flights = self.run.separations.iter().filter(|s| s.wheel == k);
                let impulses = self
                    .run
                    .events
                    .iter()
                    .filter(|ev| ev.wheel == k && ev.kind != EventKind::HeldImpulse)
                    .filter_map(|ev| ev.impulse);
                // Sums from +0, so that a wheel that never flew has 0, not the −0 of an empty f64 sum.
                let total = |values: &mut dyn Iterator<Item = f64>| values.fold(0.0, |a, b| a + b);
                WheelSummary {
                    max_contact_force: max,
                    min_contact_force: min,
                    unloading_ratio: min.map(|f| f / weight),
                    time_in_flight: total(&mut flights.clone().map(|s| s.t_end - s.t_start)),
                    impulse_sum: total(&mut impulses.clone()),
                    impulse_max: impulses.fold(0.0, f64::max),
                    separation_count: flights.count(),
                }
            })
            .collect();
        let most = |range: std::ops::Range<usize>| {
            e[range].iter().copied().fold(f64::NEG_INFINITY, f64::max)
        };
        let summary = &mut self.run.summary;
        summary.max_contact_force = most(0..wheels);
        summary.min_contact_force = -most(wheels..2 * wheels) + 0.0;
        summary.min_w_load = -most(2 * wheels..3 * wheels) + 0.0;
        summary.max_abs_w_midspan = e[3 * wheels];
        summary.max_abs_a_midspan = e[3 * wheels + 1];
        summary.max_abs_w_beam = self.beam_w_max.max(summary.max_abs_w_midspan);
        summary.max_abs_a_beam = self.beam_a_max.max(summary.max_abs_a_midspan);
        summary.accel_cutoff = self.deck.cutoff_hz();
        summary.static_w_midspan = self.static_w_midspan;
        summary.dynamic_amplification =
            design::dynamic_amplification(summary.max_abs_w_midspan, summary.static_w_midspan);
        summary.separation_count = self.run.separations.len();
        summary.steps = stats.accepted;
        summary.rhs_evaluations = stats.rhs_evaluations;
        summary.wheels = per_wheel;
        self.run
    }
}
#[cfg(test)]
mod tests {
    use std::sync::atomic::AtomicBool;

    use super::*;
    use crate::scenario::GRAVITY;
    use crate::simulation::{MAX_SAMPLES, simulate};

    /// A plastic landing (Eq. 18): the impulse balances the unsprung mass's and the beam's modal momenta,
    /// u̇ = ẇ after it, and the kinetic energy lost is ½(u̇⁻ − ẇ⁻)²/(1/m_u + 1/M) (docs/model.md "Energy balance").
    #[test]
    fn plastic_landing_conserves_momentum_and_loses_the_predicted_energy() {
        let scenario = Scenario::default();
        let model = Model::new(&scenario).unwrap();
        let options = RunOptions::default();
        let mut sim = Simulation::new(&model, &scenario, &options);
        sim.dynamics.phases[0] = Phase::Flight;
        let l = sim.layout;
        let t = 0.02;
        // Beam undeflected but moving (q = 0), so ẇ = Ψq̇ and all kinetic energy is in the listed terms.
        let mut y = DVector::zeros(l.dimension());
        for i in 0..l.n {
            y[l.qd(i)] = 0.04 / (i + 1) as f64;
        }
        let before = sim.dynamics.sums(t, &y);
        y[l.u(0)] = before.w;
        y[l.ud(0)] = before.w_dot - 1.5;
        // The spring at its static compression, pressing the unsprung mass down.
        y[l.z(0)] = before.w - model.sprung_mass * GRAVITY / model.stiffness;
        let psi = sim.dynamics.psi(0).to_vec();
        let y_before = y.clone();
        sim.dynamics.evaluate(t, &y);
        sim.land(t, &mut y, &[0]);

        let event = sim.run.events[0];
        assert_eq!(event.kind, EventKind::Reattachment);
        let p = event.impulse.unwrap();
        let m_u = model.unsprung_mass;
        let beam_mass = model.beam_mass;
        // Momentum: m_u Δu̇ = p and ρAL Δq̇ₙ = −p ψₙ for every mode.
        assert!((m_u * (y[l.ud(0)] - y_before[l.ud(0)]) - p).abs() < 1e-12);
        for i in 0..l.n {
            let modal = beam_mass * (y[l.qd(i)] - y_before[l.qd(i)]);
            assert!(
                (modal + p * psi[i]).abs() < 1e-12,
                "mode {i}: {modal} vs {}",
                -p * psi[i]
            );
        }
        // Velocities match after the impact.
        let after = sim.dynamics.sums(t, &y);
        assert!((y[l.ud(0)] - after.w_dot).abs() < 1e-12);
        // Energy: ½ρAL Σq̇² + ½m_u u̇².
        let kinetic = |y: &DVector<f64>| {
            0.5 * beam_mass * (0..l.n).map(|i| y[l.qd(i)].powi(2)).sum::<f64>()
                + 0.5 * m_u * y[l.ud(0)].powi(2)
        };
        let inverse_point_mass = before.psi_sq / beam_mass;
        let predicted = 0.5 * 1.5f64.powi(2) / (1.0 / m_u + inverse_point_mass);
        let lost = kinetic(&y_before) - kinetic(&y);
        assert!(
            (lost - predicted).abs() < 1e-9 * predicted,
            "lost {lost}, predicted {predicted}"
        );
    }

    /// A bilateral run never separates, and its contact force may go negative where a unilateral one would lift off.
    #[test]
    fn bilateral_contact_holds_through_negative_force() {
        let mut s = Scenario::default();
        s.contact.law = ContactLaw::Bilateral;
        let r = simulate(&s, &RunOptions::default()).unwrap();
        assert!(r.events.is_empty() && r.separations.is_empty());
        assert!(r.summary.min_contact_force < 0.0, "{:?}", r.summary);
    }

    /// Restitution bounces, and the stick rule ends the bouncing: the run completes within the event bound.
    #[test]
    fn restitution_bounces_then_sticks() {
        let mut s = Scenario::default();
        s.contact.law = ContactLaw::Restitution;
        s.contact.restitution = 0.7;
        let r = simulate(&s, &RunOptions::default()).unwrap();
        assert!(r.complete, "{:?}", r.warnings);
        assert!(
            r.events.iter().any(|e| e.kind == EventKind::Bounce),
            "{:?}",
            r.events
        );
    }

    /// The event bound stops a run and says so.
    #[test]
    fn the_event_bound_stops_the_run_with_a_warning() {
        let mut s = Scenario::default();
        s.solver.max_events = 1;
        let r = simulate(&s, &RunOptions::default()).unwrap();
        assert!(!r.complete);
        assert_eq!(r.events.len(), 1);
        assert!(
            r.warnings[0].contains("solver.max_events"),
            "{:?}",
            r.warnings
        );
    }

    /// Progress rises from near 0 to the exit in steps of at least PROGRESS_STEP (or after PROGRESS_INTERVAL), and
    /// its last report is the exit.
    #[test]
    fn progress_reaches_the_exit() {
        let reports = std::sync::Mutex::new(Vec::new());
        let record = |xi: f64| reports.lock().unwrap().push(xi);
        let options = RunOptions {
            samples: 0,
            progress: Some(Progress(&record)),
            ..RunOptions::default()
        };
        simulate(&Scenario::default(), &options).unwrap();
        let reports = reports.into_inner().unwrap();
        assert!(reports.len() >= 2, "{reports:?}");
        assert!(reports.windows(2).all(|w| w[1] >= w[0]), "{reports:?}");
        assert!(
            reports[0] < 0.1 && *reports.last().unwrap() == 1.0,
            "{reports:?}"
        );
        assert!(reports.len() <= 101 + 1, "{} reports", reports.len());
    }

    #[test]
    fn cancellation_is_reported() {
        let cancel = AtomicBool::new(true);
        let options = RunOptions {
            samples: 10,
            cancel: Some(&cancel),
            ..RunOptions::default()
        };
        assert!(matches!(
            simulate(&Scenario::default(), &options),
            Err(SimError::Cancelled)
        ));
    }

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

    /// The summary's extremes are found on the dense output, so 2 samples give the same extremes as 100001 (which
    /// sample the same steps' interpolants every 45 ns at 360 km/h), to the golden-section search's 1e-10 or so, with
    /// and without impacts, with the flights in closed form (`auto`) and with DOPRI5 too.
    #[test]
    fn extremes_do_not_depend_on_the_samples() {
        for (law, method) in [
            (ContactLaw::Plastic, SolverMethod::Auto),
            (ContactLaw::Plastic, SolverMethod::Dop853),
            (ContactLaw::Bilateral, SolverMethod::Dop853),
            (ContactLaw::Plastic, SolverMethod::Dopri5),
        ] {
            let mut s = Scenario::default();
            s.contact.law = law;
            s.solver.method = method;
            let summary = |samples| {
                let options = RunOptions {
                    samples,
                    ..RunOptions::default()
                };
                simulate(&s, &options).unwrap().summary
            };
            let (few, many) = (summary(2), summary(100_001));
            assert_eq!(few.steps, many.steps);
            let close = |a: f64, b: f64| (a - b).abs() <= 1e-8 * b.abs();
            assert!(
                close(few.max_contact_force, many.max_contact_force)
                    && close(few.min_contact_force, many.min_contact_force)
                    && close(few.min_w_load, many.min_w_load)
                    && close(few.max_abs_w_midspan, many.max_abs_w_midspan),
                "{law} {method}: {few:?} vs {many:?}"
            );
        }
    }

    /// At 5 km/h the contact force is nearly the static weight and converged in the mode count: 40 modes give the
    /// 20 modes' peak to 0.1 %. Without DOP853_MAX_H_OMEGA the 40-mode peak was 779 N against 695 N, the highest
    /// modes' error at the edge of stability multiplied by ω².
    #[test]
    fn dop853_keeps_the_highest_modes_accurate_at_low_speed() {
        let peak = |modes| {
            let mut s = Scenario::default();
            s.beam.modes = modes;
            s.oscillator.speed_kmh = 5.0;
            s.solver.method = SolverMethod::Dop853;
            let options = RunOptions {
                samples: 0,
                ..RunOptions::default()
            };
            let run = simulate(&s, &options).unwrap();
            assert!(run.events.is_empty(), "{modes} modes: {:?}", run.events);
            run.summary.max_contact_force
        };
        let (twenty, forty) = (peak(20), peak(40));
        assert!(
            (forty - twenty).abs() <= 1e-3 * twenty,
            "{forty} N at 40 modes, {twenty} N at 20"
        );
    }

    /// The default scenario's flights in closed form agree with DOP853 integrating them (same events to two event
    /// tolerances, 2.2e-9 of the traverse each; extremes to 1e-6), and so does a run whose landing searches give up
    /// after 3 gap evaluations and hand each flight to the integrator part way ([`FlightEnd::Undecided`]).
    #[test]
    fn closed_form_flight_agrees_with_integrated_flight_and_hands_over() {
        let run = |method, budget: Option<usize>| {
            let mut scenario = Scenario::default();
            scenario.solver.method = method;
            let model = Model::new(&scenario).unwrap();
            let options = RunOptions::default();
            let mut sim = Simulation::new(&model, &scenario, &options);
            assert_eq!(sim.exact_flight.is_some(), method == SolverMethod::Auto);
            if let Some(budget) = budget {
                sim.exact_flight.as_mut().unwrap().max_evaluations = budget;
            }
            sim.run().unwrap()
        };
        let integrated = run(SolverMethod::Dop853, None);
        let s = Scenario::default();
        let xi_tolerance = 2.0 * s.solver.event_tolerance * s.speed() / s.beam.length;
        assert_eq!(integrated.events.len(), 3, "{:?}", integrated.events);
        for closed in [
            run(SolverMethod::Auto, None),
            run(SolverMethod::Auto, Some(3)),
        ] {
            assert_eq!(closed.events.len(), integrated.events.len());
            for (a, b) in closed.events.iter().zip(&integrated.events) {
                assert_eq!(a.kind, b.kind);
                assert!((a.xi - b.xi).abs() <= xi_tolerance, "{a:?} vs {b:?}");
            }
            let (a, b) = (&closed.summary, &integrated.summary);
            for (x, y) in [
                (a.max_contact_force, b.max_contact_force),
                (a.min_w_load, b.min_w_load),
                (a.max_abs_w_midspan, b.max_abs_w_midspan),
            ] {
                assert!((x - y).abs() <= 1e-6 * y.abs(), "{a:?} vs {b:?}");
            }
            // The series in flight, from the closed form or the integrator, agrees with the integrated one's.
            for k in 0..closed.series.len() {
                let (u, v) = (closed.series.u[k], integrated.series.u[k]);
                assert!((u - v).abs() <= 1e-9, "sample {k}: u {u} vs {v}");
            }
        }
    }

    /// The closed form is used only where its gap is the model's: one wheel on a level track under a rigid law that
    /// separates, with `auto`; a train, a track profile, the Hertz law or the bilateral law integrate every flight.
    #[test]
    fn the_closed_form_flight_is_used_only_for_one_wheel_on_a_level_track() {
        let uses = |edit: &dyn Fn(&mut Scenario)| {
            let mut scenario = Scenario::default();
            edit(&mut scenario);
            let model = Model::new(&scenario).unwrap();
            let options = RunOptions::default();
            Simulation::new(&model, &scenario, &options)
                .exact_flight
                .is_some()
        };
        assert!(uses(&|_| {}));
        assert!(!uses(&|s| s.solver.method = SolverMethod::Dop853));
        assert!(!uses(&|s| s.contact.law = ContactLaw::Bilateral));
        assert!(!uses(&|s| s.contact.law = ContactLaw::Hertz));
        assert!(!uses(&|s| s.train.offsets = vec![0.0, 5.0]));
        assert!(!uses(&|s| {
            s.track.profile = crate::scenario::TrackProfile::Harmonic;
        }));
    }

    #[test]
    fn more_samples_than_the_maximum_are_refused() {
        for (samples, modal_samples, what) in [
            (MAX_SAMPLES + 1, 0, "samples"),
            (10, MAX_SAMPLES + 1, "modal_samples"),
        ] {
            let options = RunOptions {
                samples,
                modal_samples,
                ..RunOptions::default()
            };
            let error = simulate(&Scenario::default(), &options).unwrap_err();
            assert_eq!(
                error.to_string(),
                format!(
                    "{what} = {}: at most 1000000 samples a run",
                    MAX_SAMPLES + 1
                )
            );
        }
    }

    /// Found by the property tests: a 1 mg unsprung mass under 10⁷ kg on a soft cantilever, at a loose rtol. 3.7 ns
    /// after the separation the computed gap was −2e-10 m, far below −atol = −1.6e-12 m, while u̇ − ẇ = +5e-3 m/s
    /// (opening): the gap alone took that for a landing, with an impulse of −5.1e-9 N s. With the closing rate
    /// required there is no such landing, and every impulse is ≥ 0 unclamped.
    #[test]
    fn a_gap_error_just_after_separation_is_not_a_landing() {
        let mut s = Scenario::default();
        s.beam.supports = crate::beam::Supports::FixedFree;
        s.beam.length = 0.093_614_000_186_187_4;
        s.beam.flexural_rigidity = 1.0;
        s.beam.mass_per_length = 277_785.721_080_571_9;
        s.beam.modes = 4;
        s.oscillator.sprung_mass = 1e7;
        s.oscillator.unsprung_mass = 1e-6;
        s.oscillator.stiffness = 38_593.885_254_699_766;
        s.oscillator.damping = 0.0;
        s.oscillator.speed_kmh = 0.165_306_020_234_131_07;
        s.contact.restitution = 0.0;
        s.contact.stick_speed = 1e-9;
        s.solver.rtol = 0.001_689_677_099_595_839_3;
        s.solver.atol = 1.593_879_951_411_894e-12;
        s.solver.event_tolerance = 7.302_495_429_225e-9;
        s.solver.max_events = 2;
        s.solver.max_steps = 65;
        let run = simulate(&s, &RunOptions::default()).unwrap();
        let separation = run.events[0];
        assert_eq!(separation.kind, EventKind::Separation);
        for landing in &run.events[1..] {
            assert!(landing.impulse.unwrap() >= 0.0, "{:?}", run.events);
            assert!(landing.t - separation.t > 1e-6, "{:?}", run.events);
        }
    }

    /// A train of three wheels, all on the beam at t, the lead one (0) in flight and about to land, the others in
    /// rigid contact: the lead wheel at 0.25 L, the others at `held` (x/L).
    fn landing_among_held_wheels(held: [f64; 2]) -> (Model, Scenario, f64, DVector<f64>) {
        let mut scenario = Scenario::default();
        let length = scenario.beam.length;
        // The wheel furthest along leads; the offsets are the others' distances behind it.
        let mut positions = [0.25, held[0], held[1]];
        positions.sort_by(|a, b| b.total_cmp(a));
        let lead = positions[0];
        scenario.train.offsets = positions.iter().map(|&xi| (lead - xi) * length).collect();
        let model = Model::new(&scenario).unwrap();
        let t = lead * length / scenario.speed();
        let l = model.layout();
        let mut y = model.initial_state();
        for i in 0..l.n {
            let n = (i + 1) as f64;
            y[l.q(i)] = -2e-3 / (n * n);
            y[l.qd(i)] = 0.04 / n;
        }
        (model, scenario, t, y)
    }

    /// Momentum balance of a landing with other wheels held on the beam: the impulses p_i of the landing wheel and of
    /// the held ones change the beam's modal momenta by ρAL Δq̇ₙ = −Σ p_i ψₙ(x_i) and each unsprung mass's by
    /// m_u Δu̇_i = p_i (a held mass moves with the beam: Δẇ_i = p_i/m_u); after it the landing wheel moves with the
    /// beam (plastic) and every held one still does. Wheels at x/L 0.25 (landing), 0.75 and 0.6: with 10 modes
    /// G(0.25, 0.75) < 0, so the landing lifts the beam under the 0.75 wheel and its impulse is positive; here both held
    /// impulses come out positive and both stay held.
    #[test]
    fn a_landing_with_wheels_held_balances_momentum() {
        let (model, scenario, t, mut y) = landing_among_held_wheels([0.75, 0.6]);
        let options = RunOptions::default();
        let mut sim = Simulation::new(&model, &scenario, &options);
        sim.dynamics.places = vec![Place::OnBeam; 3];
        sim.dynamics.phases = vec![Phase::Contact; 3];
        let landing = sim_wheel_of(&sim, 0.25, t);
        sim.dynamics.phases[landing] = Phase::Flight;
        let l = sim.layout;
        sim.dynamics.evaluate(t, &y);
        let before: Vec<(f64, f64)> = (0..3)
            .map(|k| (sim.dynamics.sums[k].w, sim.dynamics.sums[k].w_dot))
            .collect();
        y[l.u(landing)] = before[landing].0;
        y[l.ud(landing)] = before[landing].1 - 1.5;
        let psi: Vec<Vec<f64>> = (0..3).map(|k| sim.dynamics.psi(k).to_vec()).collect();
        let y_before = y.clone();
        sim.dynamics.evaluate(t, &y);
        sim.land(t, &mut y, &[landing]);
        // The landing, then each held wheel's impulse as a `held-impulse` event; checked against the held masses'
        // velocity balance below.
        assert_eq!(sim.run.events.len(), 3, "{:?}", sim.run.events);
        let event = sim.run.events[0];
        assert_eq!(
            (event.kind, event.wheel),
            (EventKind::Reattachment, landing)
        );
        sim.dynamics.evaluate(t, &y);
        let after: Vec<f64> = (0..3).map(|k| sim.dynamics.sums[k].w_dot).collect();
        let m_u = model.unsprung_mass;
        let mut impulses = [0.0; 3];
        for k in 0..3 {
            impulses[k] = if k == landing {
                event.impulse.unwrap()
            } else {
                assert_eq!(
                    sim.dynamics.phases[k],
                    Phase::Contact,
                    "wheel {k} stays held"
                );
                let recorded = sim.run.events[1..]
                    .iter()
                    .find(|e| e.wheel == k)
                    .expect("a held-impulse event");
                assert_eq!(recorded.kind, EventKind::HeldImpulse);
                let balance = m_u * (after[k] - before[k].1);
                assert!(
                    (recorded.impulse.unwrap() - balance).abs() < 1e-12,
                    "wheel {k}: recorded {:?}, momentum balance {balance}",
                    recorded.impulse
                );
                balance
            };
        }
        assert!(impulses.iter().all(|&p| p > 0.0), "{impulses:?}");
        // Held impulses do not count against solver.max_events.
        assert_eq!(sim.phase_events, 1);
        assert!(
            (m_u * (y[l.ud(landing)] - y_before[l.ud(landing)]) - impulses[landing]).abs() < 1e-12
        );
        for i in 0..l.n {
            let modal = model.beam_mass * (y[l.qd(i)] - y_before[l.qd(i)]);
            let expected: f64 = -(0..3).map(|k| impulses[k] * psi[k][i]).sum::<f64>();
            assert!(
                (modal - expected).abs() < 1e-10 * impulses[landing],
                "mode {i}: {modal} vs {expected}"
            );
        }
        assert!((y[l.ud(landing)] - after[landing]).abs() < 1e-12);
    }

    /// The wheel whose offset puts it at x/L = xi at t.
    fn sim_wheel_of(sim: &Simulation, xi: f64, t: f64) -> usize {
        (0..3)
            .min_by(|&a, &b| {
                let d = |k| (sim.model.wheel_travel(k, t) / sim.model.length - xi).abs();
                d(a).total_cmp(&d(b))
            })
            .unwrap()
    }

    /// A held wheel near the landing one (x/L 0.3, G > 0) would be pulled down with the beam: its impulse comes out
    /// negative, so it is released (it separates with its velocity from before the landing, no impulse), and the
    /// landing is solved again without it; the other held wheel (0.75) stays.
    #[test]
    fn a_held_wheel_that_would_be_pulled_is_released() {
        let (model, scenario, t, mut y) = landing_among_held_wheels([0.75, 0.3]);
        let options = RunOptions::default();
        let mut sim = Simulation::new(&model, &scenario, &options);
        sim.dynamics.places = vec![Place::OnBeam; 3];
        sim.dynamics.phases = vec![Phase::Contact; 3];
        let (landing, near, far) = (
            sim_wheel_of(&sim, 0.25, t),
            sim_wheel_of(&sim, 0.3, t),
            sim_wheel_of(&sim, 0.75, t),
        );
        sim.dynamics.phases[landing] = Phase::Flight;
        let l = sim.layout;
        sim.dynamics.evaluate(t, &y);
        let near_before = sim.dynamics.sums[near];
        y[l.u(landing)] = sim.dynamics.sums[landing].w;
        y[l.ud(landing)] = sim.dynamics.sums[landing].w_dot - 1.5;
        sim.dynamics.evaluate(t, &y);
        sim.land(t, &mut y, &[landing]);
        let kinds: Vec<(EventKind, usize)> =
            sim.run.events.iter().map(|e| (e.kind, e.wheel)).collect();
        assert_eq!(
            kinds,
            [
                (EventKind::Separation, near),
                (EventKind::Reattachment, landing),
                (EventKind::HeldImpulse, far)
            ]
        );
        assert_eq!(sim.dynamics.phases[near], Phase::Flight);
        assert_eq!(sim.dynamics.phases[far], Phase::Contact);
        assert_eq!(
            sim.run.events.last().map(|e| (e.kind, e.wheel)),
            Some((EventKind::HeldImpulse, far))
        );
        assert_eq!(y[l.ud(near)], near_before.w_dot);
        // Released, its gap opens: the beam under it now moves down faster than it does.
        sim.dynamics.evaluate(t, &y);
        assert!(sim.dynamics.values[near].gap_rate > 0.0);
        assert_eq!(sim.run.separations.len(), 1);
    }

    /// A landing that releases a held wheel takes two events (the release's separation and the landing): with one
    /// event left the run stops there, before the landing (no wheel is held that would be pulled, and no event is
    /// recorded past the bound), and says why; with two left it lands.
    #[test]
    fn releases_at_a_landing_cannot_pass_the_event_bound() {
        for (max_events, applied) in [(1, false), (2, true)] {
            let (model, scenario, t, mut y) = landing_among_held_wheels([0.75, 0.3]);
            let options = RunOptions::default();
            let mut sim = Simulation::new(&model, &scenario, &options);
            sim.max_events = max_events;
            sim.dynamics.places = vec![Place::OnBeam; 3];
            sim.dynamics.phases = vec![Phase::Contact; 3];
            let (landing, near) = (sim_wheel_of(&sim, 0.25, t), sim_wheel_of(&sim, 0.3, t));
            sim.dynamics.phases[landing] = Phase::Flight;
            let l = sim.layout;
            sim.dynamics.evaluate(t, &y);
            y[l.u(landing)] = sim.dynamics.sums[landing].w;
            y[l.ud(landing)] = sim.dynamics.sums[landing].w_dot - 1.5;
            sim.dynamics.evaluate(t, &y);
            let y_before = y.clone();
            sim.land(t, &mut y, &[landing]);
            assert_eq!(sim.run.complete, applied, "{:?}", sim.run.warnings);
            if applied {
                assert_eq!(sim.phase_events, 2);
                continue;
            }
            assert!(sim.run.events.is_empty(), "{:?}", sim.run.events);
            assert_eq!(y, y_before);
            assert_eq!(sim.dynamics.phases[near], Phase::Contact);
            let warning = &sim.run.warnings[0];
            assert!(
                warning.starts_with(&format!(
                    "the event bound solver.max_events = 1 would be passed by the landing of wheel {landing} there, \
                     which releases 1 held wheel (2 events, 1 left; raise solver.max_events) at t = "
                )),
                "{warning}"
            );
        }
    }

    /// A landing of one wheel and the separation of another at the same instant: the separation first (the wheel
    /// carries no force, so it takes no impulse and is not held), then the landing with no wheel held, so the beam's
    /// momentum changes by the landing wheel's impulse alone.
    #[test]
    fn a_separation_and_a_landing_at_one_instant_separate_first() {
        let (model, scenario, t, mut y) = landing_among_held_wheels([0.75, 0.6]);
        let options = RunOptions::default();
        let mut sim = Simulation::new(&model, &scenario, &options);
        sim.dynamics.places = vec![Place::OnBeam; 3];
        sim.dynamics.phases = vec![Phase::Contact; 3];
        let (landing, leaving, other) = (
            sim_wheel_of(&sim, 0.25, t),
            sim_wheel_of(&sim, 0.75, t),
            sim_wheel_of(&sim, 0.6, t),
        );
        // Only two wheels on the beam: the third waits on the approach.
        sim.dynamics.places[other] = Place::Approach;
        sim.dynamics.phases[landing] = Phase::Flight;
        let l = sim.layout;
        sim.dynamics.evaluate(t, &y);
        // Lands: 1 µm into the beam, closing at 1.5 m/s.
        y[l.u(landing)] = sim.dynamics.sums[landing].w - 1e-6;
        y[l.ud(landing)] = sim.dynamics.sums[landing].w_dot - 1.5;
        // Separates: its spring stretched 1 m upward pulls the unsprung mass off (force < 0).
        y[l.z(leaving)] = sim.dynamics.sums[leaving].w + 1.0;
        sim.dynamics.evaluate(t, &y);
        assert!(sim.dynamics.values[leaving].force < 0.0);
        let psi = sim.dynamics.psi(landing).to_vec();
        let y_before = y.clone();
        sim.apply_events(t, &mut y);
        let kinds: Vec<(EventKind, usize)> =
            sim.run.events.iter().map(|e| (e.kind, e.wheel)).collect();
        assert_eq!(
            kinds,
            [
                (EventKind::Separation, leaving),
                (EventKind::Reattachment, landing)
            ]
        );
        let p = sim.run.events[1].impulse.unwrap();
        assert!(p > 0.0);
        for i in 0..l.n {
            let modal = model.beam_mass * (y[l.qd(i)] - y_before[l.qd(i)]);
            assert!((modal + p * psi[i]).abs() < 1e-12, "mode {i}");
        }
        // The lone landing is the closed form (Eq. 18): p = (ẇ − u̇)/(1/m_u + ΣΨ²/ρAL).
        let psi_sq: f64 = psi.iter().map(|x| x * x).sum();
        let closed = 1.5 / (1.0 / model.unsprung_mass + psi_sq / model.beam_mass);
        assert!((p - closed).abs() < 1e-12 * closed, "{p} vs {closed}");
    }

    /// The stick rule of a held wheel: a landing so slow (1 mm/s) that the held neighbour would leave slower than
    /// contact.stick_speed keeps it held, with a small pulling impulse, and momentum still balances.
    #[test]
    fn a_held_wheel_barely_lifted_stays_held() {
        let (model, scenario, t, mut y) = landing_among_held_wheels([0.75, 0.3]);
        let options = RunOptions::default();
        let mut sim = Simulation::new(&model, &scenario, &options);
        sim.dynamics.places = vec![Place::OnBeam; 3];
        sim.dynamics.phases = vec![Phase::Contact; 3];
        let (landing, near) = (sim_wheel_of(&sim, 0.25, t), sim_wheel_of(&sim, 0.3, t));
        sim.dynamics.phases[landing] = Phase::Flight;
        let l = sim.layout;
        sim.dynamics.evaluate(t, &y);
        let near_before = sim.dynamics.sums[near].w_dot;
        y[l.u(landing)] = sim.dynamics.sums[landing].w;
        y[l.ud(landing)] = sim.dynamics.sums[landing].w_dot - 1e-3;
        sim.dynamics.evaluate(t, &y);
        sim.land(t, &mut y, &[landing]);
        // The landing and the two held wheels' impulses.
        assert_eq!(sim.run.events.len(), 3, "{:?}", sim.run.events);
        assert_eq!(sim.dynamics.phases[near], Phase::Contact);
        sim.dynamics.evaluate(t, &y);
        // Held, it moves with the beam, whose velocity under it the landing changed by p_near/m_u < 0.
        let p_near = model.unsprung_mass * (sim.dynamics.sums[near].w_dot - near_before);
        assert!(
            p_near < 0.0 && p_near > -model.unsprung_mass * model.stick_speed,
            "{p_near}"
        );
        let recorded = sim.run.events.iter().find(|e| e.wheel == near).unwrap();
        assert_eq!(recorded.kind, EventKind::HeldImpulse);
        assert!(
            (recorded.impulse.unwrap() - p_near).abs() < 1e-12,
            "{recorded:?} vs {p_near}"
        );
    }
}
