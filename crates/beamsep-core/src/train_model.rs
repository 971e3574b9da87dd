//! `train.model`: a train by name. `custom` takes `train.offsets` and the oscillator's masses as given; `hslm-a1` …
//! `hslm-a10` take the axles and the axle load P of that HSLM-A train (EN 1991-2 Annex E, Table E.1; [`crate::hslm`]),
//! docs/model.md "Trains by name".
//!
//! What a named train derives, and what it leaves to the preset:
//! - the axle offsets are the train's: `train.offsets` may be left at its default `[0]` or repeat them, and any other
//!   list is refused (a named train never has one axle, so `[0]` cannot mean a train of its own);
//! - the axle load is P: every wheel's total mass m_s + m_u becomes P/g, split at the preset's ratio m_u/m_s (a moving
//!   force or mass reads only the total, so its force is P); everything else (k, c, the contact law, the speed) is the
//!   preset's.
//!
//! The run sees the train applied (`Scenario::with_train_applied`, in `scenario/train.rs`): a custom train with those
//! offsets and masses. This file names the trains and imports no scenario, so that the scenario's types can hold one.

use std::fmt;

use serde::{Deserialize, Serialize};

use crate::hslm::{HSLM_A, HslmTrain};

/// What `train.model` names: the preset's own axles, or one of the ten HSLM-A trains.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum TrainModel {
    /// `train.offsets` and the oscillator's masses as given.
    #[default]
    Custom,
    /// HSLM-A1 … A10: the index into [`HSLM_A`] (0 for A1).
    Hslm(usize),
}

/// The names of [`TrainModel::ALL`], in order.
const NAMES: [&str; 11] = [
    "custom", "hslm-a1", "hslm-a2", "hslm-a3", "hslm-a4", "hslm-a5", "hslm-a6", "hslm-a7",
    "hslm-a8", "hslm-a9", "hslm-a10",
];

/// The word that stands for all ten HSLM-A trains in a sweep's overlay values (`--overlay train.model
/// --overlay-values hslm`).
pub const ALL_HSLM: &str = "hslm";

impl TrainModel {
    pub const ALL: [TrainModel; 11] = [
        TrainModel::Custom,
        TrainModel::Hslm(0),
        TrainModel::Hslm(1),
        TrainModel::Hslm(2),
        TrainModel::Hslm(3),
        TrainModel::Hslm(4),
        TrainModel::Hslm(5),
        TrainModel::Hslm(6),
        TrainModel::Hslm(7),
        TrainModel::Hslm(8),
        TrainModel::Hslm(9),
    ];

    /// `custom`, `hslm-a1` … `hslm-a10`.
    pub fn name(self) -> &'static str {
        match self {
            TrainModel::Custom => NAMES[0],
            TrainModel::Hslm(i) => NAMES[1 + i],
        }
    }

    /// The HSLM-A train it names, None for `custom`.
    pub fn hslm(self) -> Option<HslmTrain> {
        match self {
            TrainModel::Custom => None,
            TrainModel::Hslm(i) => Some(HSLM_A[i]),
        }
    }
}

impl fmt::Display for TrainModel {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for TrainModel {
    type Err = String;

    /// A name of [`NAMES`], in any case; `A1` and `HSLM-A1` read as `hslm-a1`.
    fn from_str(text: &str) -> Result<Self, String> {
        let lower = text.trim().to_ascii_lowercase();
        if let Some(found) = TrainModel::ALL.into_iter().find(|m| m.name() == lower) {
            return Ok(found);
        }
        if let Some(train) = HslmTrain::find(&lower) {
            let index = HSLM_A.iter().position(|t| t.name == train.name);
            return Ok(TrainModel::Hslm(index.expect("a train of the table")));
        }
        let hint = crate::suggest::did_you_mean(&lower, NAMES)
            .map(|h| format!("; {h}"))
            .unwrap_or_default();
        let all = if lower == ALL_HSLM {
            format!(" ('{ALL_HSLM}' stands for all ten only in a sweep's overlay values)")
        } else {
            String::new()
        };
        Err(format!(
            "'{text}' is not one of {}{hint}{all}",
            NAMES.join(", ")
        ))
    }
}

impl Serialize for TrainModel {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.serialize_str(self.name())
    }
}

impl<'de> Deserialize<'de> for TrainModel {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let text = String::deserialize(deserializer)?;
        text.parse().map_err(serde::de::Error::custom)
    }
}

/// The names of `train.model`, for the schema.
pub fn names() -> Vec<&'static str> {
    NAMES.to_vec()
}

/// The values a sweep's overlay value stands for: the ten HSLM-A trains' names for [`ALL_HSLM`] as a value of
/// `train.model` (in any case), None for any other value or key.
pub fn overlay_expansion(key: &str, value: &str) -> Option<&'static [&'static str]> {
    (key == "train.model" && value.trim().eq_ignore_ascii_case(ALL_HSLM)).then_some(&NAMES[1..])
}
