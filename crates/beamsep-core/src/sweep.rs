//! Separation-region maps: many runs of one scenario with one key varied (the paper's Figs. 8–11), optionally in
//! layers that set another key to a few values (two contact laws, two stiffnesses, four mass ratios).
//!
//! Runs go in parallel on all cores (rayon); each finished run is reported at once so a map can fill as it goes.

use std::sync::atomic::{AtomicBool, Ordering};

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::scenario::{Scenario, ScenarioError, SetValue, format_number};
use crate::schema;
use crate::simulation::{Interval, RunOptions, SimError, Summary, simulate};
use crate::train_model::overlay_expansion;

/// One run of a sweep.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SweepRun {
    pub value: f64,
    /// False when the run stopped at a bound or failed: its separations and summary cover only part of the span
    /// (or nothing), which is not the same as no separation.
    pub complete: bool,
    pub separations: Vec<Interval>,
    /// The same extremes as `run`'s summary; None when the run failed.
    pub summary: Option<Summary>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub warnings: Vec<String>,
    /// Set when the integrator failed for this value; the other runs stand.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
}

/// The runs of one overlay value (or of the scenario as it is, when there is no overlay).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SweepLayer {
    /// The overlay value, e.g. "plastic" or "200000"; None without an overlay.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub overlay_value: Option<String>,
    /// The second swept key's value, in a 2-D sweep.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub value2: Option<f64>,
    pub runs: Vec<SweepRun>,
}

/// A checked sweep: every scenario it will run has been built and validated.
#[derive(Clone, Debug)]
pub struct SweepPlan {
    pub param: String,
    pub overlay: Option<String>,
    /// The second swept key of a 2-D sweep (whose layers are its values).
    pub param2: Option<String>,
    pub values: Vec<f64>,
    layers: Vec<Layer>,
}

/// One layer's scenario (the overlay value or the second key's value applied), with what names it.
#[derive(Clone, Debug)]
struct Layer {
    label: Option<String>,
    value2: Option<f64>,
    scenario: Scenario,
}

/// Which of N interleaved parts of a sweep to run: run `j` (layer-major) belongs to part `j % count + 1`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct Shard {
    /// From 1 to `count`.
    pub index: usize,
    pub count: usize,
}

impl Shard {
    pub fn holds(self, job: usize) -> bool {
        job % self.count == self.index - 1
    }
}

impl std::str::FromStr for Shard {
    type Err = String;

    /// `I/N` with 1 ≤ I ≤ N.
    fn from_str(text: &str) -> Result<Shard, String> {
        let parsed = text
            .split_once('/')
            .and_then(|(i, n)| Some((i.trim().parse().ok()?, n.trim().parse().ok()?)));
        match parsed {
            Some((index, count)) if (1..=count).contains(&index) => Ok(Shard { index, count }),
            _ => Err(format!(
                "'{text}': expected I/N with I from 1 to N, e.g. 3/8"
            )),
        }
    }
}

/// A finished run, as reported while the sweep goes on.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepProgress {
    pub layer: usize,
    pub index: usize,
    pub run: SweepRun,
}

/// A sweep's overlay values with [`ALL_HSLM`](crate::train_model::ALL_HSLM) replaced by the ten trains' names, when the overlay is `train.model`;
/// the values as they are for any other key.
pub fn expand_overlay_values(key: &str, values: &[SetValue]) -> Vec<SetValue> {
    values
        .iter()
        .flat_map(|value| match overlay_expansion(key, &value.to_string()) {
            Some(names) => names
                .iter()
                .map(|n| SetValue::Text(n.to_string()))
                .collect(),
            None => vec![value.clone()],
        })
        .collect()
}

/// The overlay's values with `hslm` spelt out as the ten HSLM-A trains ([`expand_overlay_values`]),
/// at most [`crate::scenario::MAX_OVERLAY_VALUES`] of them.
fn expanded_overlay(key: &str, values: &[SetValue]) -> Result<Vec<SetValue>, ScenarioError> {
    let expanded = expand_overlay_values(key, values);
    let most = crate::scenario::MAX_OVERLAY_VALUES;
    if expanded.len() > most {
        return Err(ScenarioError::BadValue {
            key: "sweep.overlay_values".into(),
            value: format!("{} values", expanded.len()),
            reason: format!("at most {most} layers ('hslm' counts as the ten HSLM-A trains)"),
        });
    }
    Ok(expanded)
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
            return Err(ScenarioError::not_sweepable(param));
        }
        let layers = match overlay {
            None => vec![Layer {
                label: None,
                value2: None,
                scenario: base.clone(),
            }],
            Some((key, overlay_values)) => expanded_overlay(key, overlay_values)?
                .iter()
                .map(|value| {
                    let mut layer = base.clone();
                    let text = value.to_string();
                    layer.set(key, &text).map_err(|e| ScenarioError::BadValue {
                        key: "sweep.overlay_values".into(),
                        value: text.clone(),
                        reason: format!("not a value of sweep.overlay = {key}: {e}"),
                    })?;
                    Ok(Layer {
                        label: Some(text),
                        value2: None,
                        scenario: layer,
                    })
                })
                .collect::<Result<_, ScenarioError>>()?,
        };
        SweepPlan {
            param: param.into(),
            overlay: overlay.map(|(key, _)| key.to_string()),
            param2: None,
            values: values.to_vec(),
            layers,
        }
        .checked()
    }

    /// Why none of the sweep's runs can separate (every layer's scenario says why, [`Scenario::why_no_separation`]):
    /// the first layer's reason; None when some layer may separate.
    pub fn why_no_separation(&self) -> Option<&'static str> {
        let mut reasons = self.layers.iter().map(|l| l.scenario.why_no_separation());
        let first = reasons.next().flatten()?;
        reasons.all(|r| r.is_some()).then_some(first)
    }

    /// A 2-D sweep: `param` over `values` in every layer, one layer for each of `param2`'s `values2`.
    pub fn grid(
        base: &Scenario,
        (param, values): (&str, &[f64]),
        (param2, values2): (&str, &[f64]),
    ) -> Result<SweepPlan, ScenarioError> {
        if !schema::find(param2).is_some_and(|k| k.sweepable) {
            return Err(ScenarioError::not_sweepable(param2));
        }
        if param2 == param {
            return Err(ScenarioError::BadValue {
                key: "param2".into(),
                value: param2.into(),
                reason: "the second swept key must be another key than the first".into(),
            });
        }
        let layers = values2
            .iter()
            .map(|&value2| {
                let mut scenario = base.clone();
                scenario.set_number(param2, value2)?;
                Ok(Layer {
                    label: Some(format_number(value2)),
                    value2: Some(value2),
                    scenario,
                })
            })
            .collect::<Result<_, ScenarioError>>()?;
        SweepPlan {
            param: param.into(),
            overlay: None,
            param2: Some(param2.into()),
            values: values.to_vec(),
            layers,
        }
        .checked()
    }

    /// The plan if every value of the swept key is valid in every layer.
    fn checked(self) -> Result<SweepPlan, ScenarioError> {
        if !schema::find(&self.param).is_some_and(|k| k.sweepable) {
            return Err(ScenarioError::not_sweepable(&self.param));
        }
        for layer in &self.layers {
            for &value in &self.values {
                layer.scenario.clone().set_number(&self.param, value)?;
            }
        }
        Ok(self)
    }

    pub fn layer_count(&self) -> usize {
        self.layers.len()
    }

    pub fn layer_labels(&self) -> Vec<Option<String>> {
        self.layers.iter().map(|l| l.label.clone()).collect()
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
        self.run_part(None, progress, cancel)
    }

    /// How many runs a part of the sweep holds (all of them without a shard).
    pub fn part_run_count(&self, shard: Option<Shard>) -> usize {
        (0..self.run_count())
            .filter(|&j| shard.is_none_or(|s| s.holds(j)))
            .count()
    }

    /// [`SweepPlan::run`] for one interleaved part of the runs (all of them for None): every layer is there, holding
    /// the part's runs in order.
    pub fn run_part(
        &self,
        shard: Option<Shard>,
        progress: &(dyn Fn(SweepProgress) + Sync),
        cancel: Option<&AtomicBool>,
    ) -> Result<Vec<SweepLayer>, SimError> {
        let per_layer = self.values.len();
        let jobs: Vec<(usize, usize)> = (0..self.run_count())
            .filter(|&j| shard.is_none_or(|s| s.holds(j)))
            .map(|j| (j / per_layer, j % per_layer))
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
            .map(|l| SweepLayer {
                overlay_value: l.label.clone().filter(|_| l.value2.is_none()),
                value2: l.value2,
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
        let mut scenario = self.layers[layer].scenario.clone();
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
                complete: run.complete,
                separations: run.separations,
                summary: Some(run.summary),
                warnings: run.warnings,
                error: None,
            },
            Err(SimError::Cancelled) => return Err(SimError::Cancelled),
            Err(e) => SweepRun {
                value,
                complete: false,
                separations: Vec::new(),
                summary: None,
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
        assert!(matches!(err, ScenarioError::NotSweepable { .. }), "{err}");
        let err = SweepPlan::new(&base, "beam.suports", &[1.0], None).unwrap_err();
        assert!(matches!(err, ScenarioError::UnknownKey { .. }), "{err}");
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

    #[test]
    fn the_shards_of_a_sweep_hold_every_run_once() {
        let plan = SweepPlan::from_scenario(&Scenario::default()).unwrap();
        let total = plan.run_count();
        for count in [1, 2, 3, 7, total + 2] {
            let shards: Vec<Shard> = (1..=count).map(|index| Shard { index, count }).collect();
            for job in 0..total {
                assert_eq!(shards.iter().filter(|s| s.holds(job)).count(), 1);
            }
            let held: usize = shards.iter().map(|&s| plan.part_run_count(Some(s))).sum();
            assert_eq!(held, total);
        }
        assert_eq!("2/5".parse(), Ok(Shard { index: 2, count: 5 }));
        for bad in ["0/5", "6/5", "5", "a/b", "1/0"] {
            assert!(bad.parse::<Shard>().is_err(), "{bad}");
        }
    }
}
