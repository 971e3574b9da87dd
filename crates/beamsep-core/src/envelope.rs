//! The envelopes of a sweep: for each summary field a bridge check reads (the peak deck acceleration, the peak
//! deflection, the dynamic amplification, the least unloading ratio), the governing value of every layer and where in
//! the swept range it occurred, and the governing layer of them all (docs/guide.md "Envelopes"). A sweep's JSON
//! carries them as `envelopes`; `beamsep plot --view sweep-summary` marks the governing point.

use serde::{Deserialize, Serialize};

use crate::simulation::Summary;
use crate::sweep::SweepLayer;

/// Which extreme of a field governs: the largest (a peak) or the least (the unloading ratio).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Governs {
    Largest,
    Least,
}

impl Governs {
    /// Whether `candidate` governs over `held`; a tie keeps the value found first.
    fn over(self, candidate: f64, held: f64) -> bool {
        match self {
            Governs::Largest => candidate > held,
            Governs::Least => candidate < held,
        }
    }
}

/// A summary field an envelope follows.
#[derive(Clone, Copy, Debug)]
pub struct EnvelopeField {
    /// Its name in `summary` (`min_unloading_ratio` is the least of the wheels' `unloading_ratio`).
    pub name: &'static str,
    pub governs: Governs,
    /// Its value in a run's summary; None where it is not a number.
    pub read: fn(&Summary) -> Option<f64>,
}

fn finite(x: f64) -> Option<f64> {
    x.is_finite().then_some(x)
}

/// The least unloading ratio of a run's wheels.
fn least_unloading_ratio(summary: &Summary) -> Option<f64> {
    summary
        .wheels
        .iter()
        .filter_map(|w| w.unloading_ratio.and_then(finite))
        .reduce(f64::min)
}

/// The fields of the envelopes, in the order the JSON lists them.
pub const FIELDS: [EnvelopeField; 4] = [
    EnvelopeField {
        name: "max_abs_a_midspan",
        governs: Governs::Largest,
        read: |s| finite(s.max_abs_a_midspan),
    },
    EnvelopeField {
        name: "max_abs_w_midspan",
        governs: Governs::Largest,
        read: |s| finite(s.max_abs_w_midspan),
    },
    EnvelopeField {
        name: "dynamic_amplification",
        governs: Governs::Largest,
        read: |s| finite(s.dynamic_amplification),
    },
    EnvelopeField {
        name: "min_unloading_ratio",
        governs: Governs::Least,
        read: least_unloading_ratio,
    },
];

/// The field of [`FIELDS`] named `name`.
pub fn field(name: &str) -> Option<EnvelopeField> {
    FIELDS.into_iter().find(|f| f.name == name)
}

/// A governing value and the swept value of the run it came from.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Extreme {
    pub value: f64,
    /// The swept key's value of that run.
    pub at: f64,
}

/// The governing value of all layers, with its layer (0 for the first, in the order of `layers`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Governing {
    pub layer: usize,
    /// The layer's overlay value (or second key's value); None without layers.
    #[serde(default)]
    pub label: Option<String>,
    pub value: f64,
    pub at: f64,
}

/// One field's envelope over a sweep.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FieldEnvelope {
    pub field: String,
    pub governs: Governs,
    /// Each layer's governing value, in layer order; None for a layer where no run has the field.
    pub layers: Vec<Option<Extreme>>,
    /// The governing value over all layers; None where no run has the field.
    pub governing: Option<Governing>,
}

/// The governing value of `field` over a layer's runs, and where; runs that failed, stopped at a bound (their
/// summary covers only part of the passage) or lack the field are passed over, as the sweep-summary figure leaves them
/// out.
pub fn layer_extreme(layer: &SweepLayer, field: EnvelopeField) -> Option<Extreme> {
    let mut best: Option<Extreme> = None;
    for run in &layer.runs {
        let Some(value) = run
            .summary
            .as_ref()
            .filter(|_| run.complete)
            .and_then(field.read)
        else {
            continue;
        };
        if best.is_none_or(|b| field.governs.over(value, b.value)) {
            best = Some(Extreme {
                value,
                at: run.value,
            });
        }
    }
    best
}

fn label(layer: &SweepLayer) -> Option<String> {
    layer
        .overlay_value
        .clone()
        .or_else(|| layer.value2.map(crate::number_text::format_number))
}

/// Every field's envelope over the layers of a sweep.
pub fn envelopes(layers: &[SweepLayer]) -> Vec<FieldEnvelope> {
    FIELDS
        .into_iter()
        .map(|field| {
            let extremes: Vec<Option<Extreme>> =
                layers.iter().map(|l| layer_extreme(l, field)).collect();
            let mut governing: Option<Governing> = None;
            for (i, extreme) in extremes.iter().enumerate() {
                let Some(e) = extreme else { continue };
                if governing
                    .as_ref()
                    .is_none_or(|g| field.governs.over(e.value, g.value))
                {
                    governing = Some(Governing {
                        layer: i,
                        label: label(&layers[i]),
                        value: e.value,
                        at: e.at,
                    });
                }
            }
            FieldEnvelope {
                field: field.name.to_string(),
                governs: field.governs,
                layers: extremes,
                governing,
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::simulation::WheelSummary;
    use crate::sweep::SweepRun;

    fn run(value: f64, a: f64, ratio: Option<f64>) -> SweepRun {
        SweepRun {
            value,
            complete: true,
            separations: Vec::new(),
            summary: Some(Summary {
                max_abs_a_midspan: a,
                max_abs_w_midspan: f64::NAN,
                wheels: vec![
                    WheelSummary {
                        unloading_ratio: ratio,
                        ..Default::default()
                    },
                    WheelSummary {
                        unloading_ratio: Some(0.9),
                        ..Default::default()
                    },
                ],
                ..Default::default()
            }),
            warnings: Vec::new(),
            error: None,
        }
    }

    #[test]
    fn the_governing_value_is_the_extreme_of_the_runs_and_names_its_layer_and_value() {
        let failed = SweepRun {
            summary: None,
            ..run(0.0, 0.0, None)
        };
        let layers = [
            SweepLayer {
                overlay_value: Some("hslm-a1".into()),
                value2: None,
                runs: vec![
                    run(100.0, 2.0, Some(0.5)),
                    run(200.0, 4.0, Some(0.7)),
                    failed,
                ],
            },
            SweepLayer {
                overlay_value: Some("hslm-a2".into()),
                value2: None,
                runs: vec![
                    run(100.0, 4.5, Some(0.6)),
                    run(200.0, 4.5, Some(0.2)),
                    SweepRun {
                        complete: false,
                        ..run(300.0, 9.0, Some(0.0))
                    },
                ],
            },
        ];
        let all = envelopes(&layers);
        assert_eq!(all.len(), 4);
        let a = &all[0];
        assert_eq!(a.field, "max_abs_a_midspan");
        assert_eq!(
            a.layers,
            [
                Some(Extreme {
                    value: 4.0,
                    at: 200.0
                }),
                Some(Extreme {
                    value: 4.5,
                    at: 100.0
                })
            ],
            "a tie keeps the first; the incomplete run's 9 is left out"
        );
        assert_eq!(
            a.governing,
            Some(Governing {
                layer: 1,
                label: Some("hslm-a2".into()),
                value: 4.5,
                at: 100.0
            })
        );
        // No run has a number: no envelope, no governing value.
        assert_eq!(all[1].layers, [None, None]);
        assert_eq!(all[1].governing, None);
        // The least unloading ratio governs, over the wheels and the runs.
        let u = &all[3];
        assert_eq!(u.governs, Governs::Least);
        assert_eq!(
            u.governing.as_ref().map(|g| (g.layer, g.value, g.at)),
            Some((1, 0.2, 200.0))
        );
        assert_eq!(
            u.layers[0],
            Some(Extreme {
                value: 0.5,
                at: 100.0
            })
        );
    }
}
