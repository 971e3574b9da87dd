//! One traverse of the beam: contact and flight phases integrated by modal superposition, with separation and
//! reattachment located as events on the integrator's dense output (PHYSICS.md, all sections).
//!
//! The state vector is y = (q, q̇, z, ż, u, u̇) with N modal coordinates. In contact u and u̇ are not free (u = Ψq) and
//! their slots are frozen; in flight all of it evolves.
//!
//! - [`run`]: what a run returns ([`Run`], [`Series`], [`Summary`], [`Event`], [`Interval`]);
//! - [`dynamics`]: the equations of motion of each phase ([`Model`], the contact force in closed form);
//! - [`event_loop`]: the loop that steps, locates events, switches phases and samples the series.

use std::sync::atomic::AtomicBool;

use crate::integrate::IntegratorError;
use crate::scenario::{Scenario, ScenarioError};

mod dynamics;
mod event_loop;
mod run;

pub use dynamics::Model;
pub use run::{Event, EventKind, Interval, Run, Series, Summary};

use event_loop::Simulation;

/// Settings of one run that are not part of the physics.
#[derive(Clone, Copy, Debug)]
pub struct RunOptions<'a> {
    /// Number of uniform time samples in the series (0 for none: sweeps need only the events).
    pub samples: usize,
    /// Checked every step; when set the run ends with [`SimError::Cancelled`].
    pub cancel: Option<&'a AtomicBool>,
}

impl Default for RunOptions<'_> {
    fn default() -> Self {
        RunOptions {
            samples: 1001,
            cancel: None,
        }
    }
}

/// Why a run gave no result.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    #[error(transparent)]
    Invalid(#[from] ScenarioError),
    #[error("the run was cancelled")]
    Cancelled,
    #[error("the integrator failed at x/L = {xi:.4}: {source}")]
    Integrator { xi: f64, source: IntegratorError },
}

/// Runs one traverse of the scenario.
pub fn simulate(scenario: &Scenario, options: &RunOptions) -> Result<Run, SimError> {
    let model = Model::new(scenario)?;
    Simulation::new(&model, scenario, options).run()
}
