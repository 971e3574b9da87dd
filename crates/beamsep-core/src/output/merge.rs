//! Sharded sweeps joined into one document, and sweep documents read back.

use crate::envelope::envelopes;
use crate::scenario::Scenario;
use crate::sweep::SweepLayer;

/// Why the parts of a sharded sweep cannot be joined: names the part and what is wrong with it.
#[derive(Debug, thiserror::Error)]
pub enum MergeError {
    #[error("{origin}: {reason}")]
    Part { origin: String, reason: String },
    #[error("{0}")]
    Parts(String),
}

/// The keys of a sweep document that hold runs; everything else must be the same in every part.
const RUN_KEYS: [&str; 2] = ["runs", "layers"];

/// Joins the JSON documents `sweep --shard I/N` wrote, given as (origin, text), into the document of the whole
/// sweep, byte for byte what the sweep run unsharded writes: each part must come from the same scenario, version and
/// sweep, and the N parts must all be there, once each.
pub fn merge_sweep_parts(parts: &[(String, String)]) -> Result<String, MergeError> {
    let part_error = |origin: &str, reason: String| MergeError::Part {
        origin: origin.into(),
        reason,
    };
    let mut docs = Vec::with_capacity(parts.len());
    for (origin, text) in parts {
        let value: serde_json::Value = serde_json::from_str(text)
            .map_err(|e| part_error(origin, format!("not a JSON document: {e}")))?;
        let serde_json::Value::Object(mut doc) = value else {
            return Err(part_error(
                origin,
                "not a sweep document (an object)".into(),
            ));
        };
        let shard = doc
            .shift_remove("shard")
            .and_then(|s| serde_json::from_value::<ShardField>(s).ok())
            .ok_or_else(|| {
                part_error(
                    origin,
                    "no \"shard\": not written by sweep --shard I/N".into(),
                )
            })?;
        if !doc.contains_key("runs") || !doc.contains_key("param") {
            return Err(part_error(
                origin,
                "not a sweep document (no param or runs)".into(),
            ));
        }
        docs.push((origin.as_str(), shard, doc));
    }
    let (first_origin, count) = docs
        .first()
        .map(|(origin, shard, _)| (origin.to_string(), shard.count))
        .ok_or_else(|| MergeError::Parts("no parts to merge".into()))?;
    docs.sort_by_key(|(_, shard, _)| shard.index);
    for (origin, shard, doc) in &docs {
        if shard.count != count {
            return Err(part_error(
                origin,
                format!("part of {} shards, {first_origin} of {count}", shard.count),
            ));
        }
        let same = doc
            .iter()
            .filter(|(key, _)| !RUN_KEYS.contains(&key.as_str()))
            .eq(docs[0]
                .2
                .iter()
                .filter(|(key, _)| !RUN_KEYS.contains(&key.as_str())));
        if !same {
            return Err(part_error(
                origin,
                format!(
                    "another sweep than {}: the version, scenario or swept keys differ",
                    docs[0].0
                ),
            ));
        }
    }
    // Sorted by index: a part given twice (the same file, or two runs of one shard) sits next to itself.
    if let Some(pair) = docs
        .windows(2)
        .find(|pair| pair[0].1.index == pair[1].1.index)
    {
        return Err(MergeError::Parts(format!(
            "{} and {} are both part {}/{count}",
            pair[0].0, pair[1].0, pair[0].1.index
        )));
    }
    let indices: Vec<usize> = docs.iter().map(|(_, shard, _)| shard.index).collect();
    if indices != (1..=count).collect::<Vec<_>>() {
        let missing: Vec<String> = (1..=count)
            .filter(|i| !indices.contains(i))
            .map(|i| format!("{i}/{count}"))
            .collect();
        return Err(MergeError::Parts(format!(
            "parts missing: {}",
            missing.join(", ")
        )));
    }
    let layered = docs[0].2.contains_key("layers");
    // The runs of each part, layer by layer, in the order the part holds them.
    let mut queues: Vec<Vec<std::collections::VecDeque<serde_json::Value>>> = Vec::new();
    for (origin, _, doc) in &docs {
        let layers: Vec<serde_json::Value> = match layered {
            true => doc["layers"].as_array().cloned().unwrap_or_default(),
            false => vec![serde_json::json!({ "runs": doc["runs"].clone() })],
        };
        let runs = layers
            .into_iter()
            .map(|layer| match layer["runs"].as_array() {
                Some(runs) => Ok(runs.iter().cloned().collect()),
                None => Err(part_error(origin, "a layer without runs".into())),
            })
            .collect::<Result<Vec<_>, _>>()?;
        queues.push(runs);
    }
    let layer_count = queues[0].len();
    if queues.iter().any(|q| q.len() != layer_count) {
        return Err(MergeError::Parts(
            "the parts have different numbers of layers".into(),
        ));
    }
    let mut merged_layers = Vec::with_capacity(layer_count);
    for layer in 0..layer_count {
        let per_layer: usize = queues.iter().map(|q| q[layer].len()).sum();
        let mut runs = Vec::with_capacity(per_layer);
        for index in 0..per_layer {
            let job = layer * per_layer + index;
            let part = job % count;
            let run = queues[part][layer].pop_front().ok_or_else(|| {
                part_error(
                    docs[part].0,
                    format!("too few runs for run {} of layer {}", index + 1, layer + 1),
                )
            })?;
            runs.push(run);
        }
        merged_layers.push(runs);
    }
    let mut doc = docs.swap_remove(0).2;
    if let Some(first) = merged_layers.first() {
        doc["runs"] = serde_json::Value::Array(first.clone());
    }
    if layered && let Some(layers) = doc["layers"].as_array_mut() {
        for (layer, runs) in layers.iter_mut().zip(merged_layers) {
            layer["runs"] = serde_json::Value::Array(runs);
        }
    }
    let joined = joined_layers(&doc, layered)?;
    let envelopes =
        serde_json::to_value(envelopes(&joined)).map_err(|e| MergeError::Parts(e.to_string()))?;
    doc.insert("envelopes".to_string(), envelopes);
    let mut text =
        serde_json::to_string_pretty(&doc).map_err(|e| MergeError::Parts(e.to_string()))?;
    text.push('\n');
    Ok(text)
}

/// The layers of a joined sweep document, read back for its envelopes.
fn joined_layers(
    doc: &serde_json::Map<String, serde_json::Value>,
    layered: bool,
) -> Result<Vec<SweepLayer>, MergeError> {
    let read = |value: &serde_json::Value| {
        serde_json::from_value::<SweepLayer>(value.clone())
            .map_err(|e| MergeError::Parts(format!("a layer that is not one beamsep wrote: {e}")))
    };
    match (layered, doc.get("layers").and_then(|l| l.as_array())) {
        (true, Some(layers)) => layers.iter().map(read).collect(),
        _ => Ok(vec![read(
            &serde_json::json!({ "runs": doc["runs"].clone() }),
        )?]),
    }
}

#[derive(serde::Deserialize)]
struct ShardField {
    index: usize,
    count: usize,
}

/// A sweep read back from the JSON `beamsep sweep` (or `beamsep merge`) wrote: what made it, its keys, its values and
/// every layer's runs, to be drawn again without running it (`beamsep plot --sweep`).
#[derive(Clone, Debug)]
pub struct SavedSweep {
    /// The version of beamsep that wrote it.
    pub version: String,
    pub scenario: Scenario,
    pub param: String,
    pub overlay: Option<String>,
    pub param2: Option<String>,
    /// The swept values, the same in every layer.
    pub values: Vec<f64>,
    /// One layer without an overlay or a second key, else one for each of their values.
    pub layers: Vec<SweepLayer>,
}

/// Why a file is not a whole sweep document.
#[derive(Debug, thiserror::Error)]
pub enum ReadSweepError {
    #[error("not a sweep document (beamsep sweep --format json, or beamsep merge): {0}")]
    NotASweep(String),
    #[error(
        "part {index} of {count} of a sharded sweep (sweep --shard {index}/{count}): join the parts first, with \
         beamsep merge PART.json... --output SWEEP.json"
    )]
    Part { index: usize, count: usize },
    #[error("layer {layer} swept other values than the first layer: not a document beamsep wrote")]
    Layers { layer: usize },
}

#[derive(serde::Deserialize)]
struct SweepDocumentIn {
    version: String,
    scenario: Scenario,
    param: String,
    #[serde(default)]
    overlay: Option<String>,
    #[serde(default)]
    param2: Option<String>,
    runs: Vec<crate::sweep::SweepRun>,
    #[serde(default)]
    layers: Option<Vec<SweepLayer>>,
    #[serde(default)]
    shard: Option<ShardField>,
}

/// Reads a sweep document. A part of a sharded sweep is refused (the other parts' runs are missing), and so is a
/// document whose layers disagree on the swept values.
pub fn read_sweep_json(text: &str) -> Result<SavedSweep, ReadSweepError> {
    let doc: SweepDocumentIn =
        serde_json::from_str(text).map_err(|e| ReadSweepError::NotASweep(e.to_string()))?;
    if let Some(ShardField { index, count }) = doc.shard {
        return Err(ReadSweepError::Part { index, count });
    }
    let layers = doc.layers.unwrap_or_else(|| {
        vec![SweepLayer {
            overlay_value: None,
            value2: None,
            runs: doc.runs,
        }]
    });
    let values: Vec<f64> = layers
        .first()
        .map(|l| l.runs.iter().map(|r| r.value).collect())
        .unwrap_or_default();
    if values.is_empty() {
        return Err(ReadSweepError::NotASweep("it holds no runs".into()));
    }
    for (i, layer) in layers.iter().enumerate() {
        if !layer
            .runs
            .iter()
            .map(|r| r.value)
            .eq(values.iter().copied())
        {
            return Err(ReadSweepError::Layers { layer: i + 1 });
        }
    }
    Ok(SavedSweep {
        version: doc.version,
        scenario: doc.scenario,
        param: doc.param,
        overlay: doc.overlay,
        param2: doc.param2,
        values,
        layers,
    })
}

#[cfg(test)]
mod tests {
    use super::super::{Provenance, write_sweep_json};
    use super::*;
    use crate::sweep::{Shard, SweepPlan};

    /// A sweep written as JSON reads back to the same runs, values, keys and scenario (every number exactly: the
    /// writer's shortest digits parse to the same f64), and a shard part is refused with what to do.
    #[test]
    fn a_sweep_document_reads_back_to_what_was_written() {
        let mut scenario = Scenario::default();
        scenario.sweep.steps = 3;
        let plan = SweepPlan::from_scenario(&scenario).unwrap();
        let layers = plan.run(&|_| {}, None).unwrap();
        assert_eq!(layers.len(), 2, "the default sweep overlays two laws");
        let provenance = Provenance {
            version: "9.9.9",
            scenario: &scenario,
        };
        let mut text = Vec::new();
        write_sweep_json(&plan, &layers, None, &provenance, &mut text).unwrap();
        let saved = read_sweep_json(std::str::from_utf8(&text).unwrap()).unwrap();
        assert_eq!(saved.version, "9.9.9");
        assert_eq!(saved.scenario, scenario);
        assert_eq!(
            (saved.param.as_str(), saved.overlay.as_deref(), saved.param2),
            ("oscillator.speed_kmh", Some("contact.law"), None)
        );
        assert_eq!(saved.values, plan.values);
        assert_eq!(saved.layers, layers);

        let mut part = Vec::new();
        let shard = Some(Shard { index: 2, count: 3 });
        write_sweep_json(&plan, &layers, shard, &provenance, &mut part).unwrap();
        let err = read_sweep_json(std::str::from_utf8(&part).unwrap()).unwrap_err();
        assert!(
            err.to_string()
                .starts_with("part 2 of 3 of a sharded sweep")
                && err.to_string().contains("beamsep merge"),
            "{err}"
        );
        let err = read_sweep_json("{\"rows\": []}").unwrap_err();
        assert!(err.to_string().starts_with("not a sweep document"), "{err}");
    }
}
