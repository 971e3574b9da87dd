//! Separation-region maps: many runs of one scenario with one key varied (the paper's Figs. 8–11), optionally in
//! layers that set another key to a few values (two contact laws, two stiffnesses, four mass ratios).
//!
//! Runs go in parallel on all cores (rayon); each finished run is reported at once so a map can fill as it goes.

use std::sync::atomic::{AtomicBool, Ordering};

use rayon::prelude::*;
use serde::Serialize;

use crate::scenario::{Scenario, ScenarioError, SetValue};
use crate::schema;
use crate::simulation::{Interval, RunOptions, SimError, simulate};

/// One run of a sweep.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SweepRun {
    pub value: f64,
    pub separations: Vec<Interval>,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub warnings: Vec<String>,
    /// Set when the integrator failed for this value; the other runs stand.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
}

/// The runs of one overlay value (or of the scenario as it is, when there is no overlay).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SweepLayer {
    /// The overlay value, e.g. "plastic" or "200000"; None without an overlay.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub overlay_value: Option<String>,
    pub runs: Vec<SweepRun>,
}

/// A checked sweep: every scenario it will run has been built and validated.
#[derive(Clone, Debug)]
pub struct SweepPlan {
    pub param: String,
    pub overlay: Option<String>,
    pub values: Vec<f64>,
    /// One scenario per layer (the overlay applied), with the label of its overlay value.
    layers: Vec<(Option<String>, Scenario)>,
}

/// A finished run, as reported while the sweep goes on.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepProgress {
    pub layer: usize,
    pub index: usize,
    pub run: SweepRun,
}

impl SweepPlan {
    /// The sweep a scenario's own `[sweep]` section describes.
    pub fn from_scenario(scenario: &Scenario) -> Result<SweepPlan, ScenarioError> {
        let w = &scenario.sweep;
        let overlay =
            (!w.overlay.is_empty()).then_some((w.overlay.as_str(), w.overlay_values.as_slice()));
        SweepPlan::new(scenario, &w.param, &w.values(), overlay)
    }

    /// Builds and validates every scenario of the sweep (each value once), so that a bad value is reported before
    /// anything runs.
    pub fn new(
        base: &Scenario,
        param: &str,
        values: &[f64],
        overlay: Option<(&str, &[SetValue])>,
    ) -> Result<SweepPlan, ScenarioError> {
        if !schema::find(param).is_some_and(|k| k.sweepable) {
            return Err(ScenarioError::UnknownKey {
                key: param.into(),
                known: schema::sweepable()
                    .map(|k| k.key)
                    .collect::<Vec<_>>()
                    .join(", "),
            });
        }
        let layers = match overlay {
            None => vec![(None, base.clone())],
            Some((key, overlay_values)) => overlay_values
                .iter()
                .map(|value| {
                    let mut layer = base.clone();
                    let text = value.to_string();
                    layer.set(key, &text).map_err(|e| ScenarioError::BadValue {
                        key: "sweep.overlay_values".into(),
                        value: text.clone(),
                        reason: format!("not a value of sweep.overlay = {key}: {e}"),
                    })?;
                    Ok((Some(text), layer))
                })
                .collect::<Result<_, ScenarioError>>()?,
        };
        for (_, layer) in &layers {
            for &value in values {
                layer.clone().set_number(param, value)?;
            }
        }
        Ok(SweepPlan {
            param: param.into(),
            overlay: overlay.map(|(key, _)| key.to_string()),
            values: values.to_vec(),
            layers,
        })
    }

    pub fn layer_count(&self) -> usize {
        self.layers.len()
    }

    pub fn layer_labels(&self) -> Vec<Option<String>> {
        self.layers.iter().map(|(label, _)| label.clone()).collect()
    }

    pub fn run_count(&self) -> usize {
        self.layers.len() * self.values.len()
    }

    /// Runs everything in parallel. `progress` is called from the worker threads as each run finishes.
    pub fn run(
        &self,
        progress: &(dyn Fn(SweepProgress) + Sync),
        cancel: Option<&AtomicBool>,
    ) -> Result<Vec<SweepLayer>, SimError> {
        let jobs: Vec<(usize, usize)> = (0..self.layers.len())
            .flat_map(|layer| (0..self.values.len()).map(move |index| (layer, index)))
            .collect();
        let finished: Vec<SweepProgress> = jobs
            .par_iter()
            .map(|&(layer, index)| {
                if cancel.is_some_and(|c| c.load(Ordering::Relaxed)) {
                    return Err(SimError::Cancelled);
                }
                let run = self.run_one(layer, index, cancel)?;
                let done = SweepProgress { layer, index, run };
                progress(done.clone());
                Ok(done)
            })
            .collect::<Result<_, SimError>>()?;
        let mut layers: Vec<SweepLayer> = self
            .layers
            .iter()
            .map(|(label, _)| SweepLayer {
                overlay_value: label.clone(),
                runs: Vec::with_capacity(self.values.len()),
            })
            .collect();
        for done in finished {
            layers[done.layer].runs.push(done.run);
        }
        Ok(layers)
    }

    fn run_one(
        &self,
        layer: usize,
        index: usize,
        cancel: Option<&AtomicBool>,
    ) -> Result<SweepRun, SimError> {
        let value = self.values[index];
        let mut scenario = self.layers[layer].1.clone();
        // Validated when the plan was made.
        scenario.assign_number(&self.param, value)?;
        let options = RunOptions {
            samples: 0,
            cancel,
            ..RunOptions::default()
        };
        Ok(match simulate(&scenario, &options) {
            Ok(run) => SweepRun {
                value,
                separations: run.separations,
                warnings: run.warnings,
                error: None,
            },
            Err(SimError::Cancelled) => return Err(SimError::Cancelled),
            Err(e) => SweepRun {
                value,
                separations: Vec::new(),
                warnings: Vec::new(),
                error: Some(e.to_string()),
            },
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_bad_value_is_refused_before_anything_runs() {
        let base = Scenario::default();
        let err = SweepPlan::new(&base, "oscillator.speed_kmh", &[100.0, 0.0], None).unwrap_err();
        assert_eq!(err.field(), Some("oscillator.speed_kmh"));
        let err = SweepPlan::new(&base, "beam.supports", &[1.0], None).unwrap_err();
        assert!(matches!(err, ScenarioError::UnknownKey { .. }));
    }

    #[test]
    fn layers_and_runs_come_back_in_order() {
        let mut base = Scenario::default();
        base.beam.modes = 4;
        let plan = SweepPlan::new(
            &base,
            "oscillator.speed_kmh",
            &[150.0, 250.0, 350.0],
            Some((
                "contact.law",
                &[
                    SetValue::Text("plastic".into()),
                    SetValue::Text("bilateral".into()),
                ],
            )),
        )
        .unwrap();
        let count = std::sync::atomic::AtomicUsize::new(0);
        let layers = plan
            .run(
                &|_| {
                    count.fetch_add(1, Ordering::Relaxed);
                },
                None,
            )
            .unwrap();
        assert_eq!(count.into_inner(), 6);
        assert_eq!(layers.len(), 2);
        assert_eq!(layers[1].overlay_value.as_deref(), Some("bilateral"));
        let values: Vec<f64> = layers[0].runs.iter().map(|r| r.value).collect();
        assert_eq!(values, vec![150.0, 250.0, 350.0]);
        assert!(
            layers[1].runs.iter().all(|r| r.separations.is_empty()),
            "bilateral contact never separates"
        );
    }

    #[test]
    fn a_cancelled_sweep_says_so() {
        let plan = SweepPlan::from_scenario(&Scenario::default()).unwrap();
        let cancel = AtomicBool::new(true);
        assert_eq!(plan.run(&|_| {}, Some(&cancel)), Err(SimError::Cancelled));
    }
}
