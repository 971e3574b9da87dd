//! The schema in the forms people and tools read: `beamsep keys` (text and JSON rows), the JSON Schema of the preset
//! format (for TOML editors), and the key table of docs/reference/keys.md. All are generated from
//! [`crate::schema::KEYS`].
//!
//! The JSON Schema is built from our own table rather than derived from the serde types (e.g. with `schemars`): the
//! types know the field types but not the ranges, choices of the swept key, units or descriptions, which live in the
//! table; deriving would give a second, weaker source to keep in step.

use serde_json::{Map, Value, json};

use crate::scenario::Scenario;
use crate::schema::{self, DefaultValue, Key, Kind, Unit};

/// A key's default as JSON; a derived key's follows from the other defaults.
fn default_json(key: &Key) -> Value {
    match key.default {
        DefaultValue::Number(x) => json!(x),
        DefaultValue::Count(n) => json!(n),
        DefaultValue::Bool(b) => json!(b),
        DefaultValue::Text(text) => json!(text),
        DefaultValue::List(items) => json!(items),
        DefaultValue::Numbers(items) => json!(items),
        DefaultValue::Derived => Scenario::default()
            .get(key.key)
            .map_or(Value::Null, |x| json!(x)),
    }
}

fn finite(x: f64) -> Value {
    if x.is_finite() { json!(x) } else { Value::Null }
}

fn unit_json(key: &Key) -> Value {
    match key.unit {
        Unit::Fixed("") | Unit::OfSweepParam => Value::Null,
        Unit::Fixed(unit) => json!(unit),
    }
}

/// One row of `beamsep keys --format json`: exactly the documented fields, absent facts as null.
pub fn key_json(key: &Key) -> Value {
    let range = key.range;
    let end = |x: Option<f64>| x.map_or(Value::Null, finite);
    let inclusive = |x: Option<(f64, bool)>| {
        x.filter(|(end, _)| end.is_finite())
            .map_or(Value::Null, |(_, inclusive)| json!(inclusive))
    };
    let choices = (key.kind == Kind::Choice).then(|| key.choice_names());
    json!({
        "key": key.key,
        "label": key.label,
        "unit": unit_json(key),
        "kind": key.kind.name(),
        "default": default_json(key),
        "min": end(range.map(|r| r.min)),
        "max": end(range.map(|r| r.max)),
        "min_inclusive": inclusive(range.map(|r| (r.min, r.min_inclusive))),
        "max_inclusive": inclusive(range.map(|r| (r.max, r.max_inclusive))),
        "choices": choices.map_or(Value::Null, |c| json!(c)),
        "description": key.description,
        "sweepable": key.sweepable,
        "sweep_from": key.sweep_range.map_or(Value::Null, |(from, _)| json!(from)),
        "sweep_to": key.sweep_range.map_or(Value::Null, |(_, to)| json!(to)),
        "sweep_spacing": if key.sweepable { json!(key.sweep_spacing.name()) } else { Value::Null },
    })
}

/// The one list of numbers that is not a train's offsets: it may be empty, and each entry is a length.
const SPANS_KEY: &str = "beam.spans";

/// Every key a preset may hold, as `beamsep keys --format json` prints them.
pub fn keys_json() -> Value {
    Value::Array(schema::KEYS.iter().map(key_json).collect())
}

/// The JSON Schema (draft 2020-12) of one key's value in a preset file.
fn value_schema(key: &Key) -> Value {
    let mut schema = Map::new();
    schema.insert("description".into(), json!(key.description));
    schema.insert("default".into(), default_json(key));
    match key.kind {
        Kind::Number | Kind::Count => {
            let kind = if key.kind == Kind::Count {
                "integer"
            } else {
                "number"
            };
            schema.insert("type".into(), json!(kind));
            if let Some(r) = key.range {
                if r.min.is_finite() {
                    let name = if r.min_inclusive {
                        "minimum"
                    } else {
                        "exclusiveMinimum"
                    };
                    schema.insert(name.into(), json!(r.min));
                }
                if r.max.is_finite() {
                    let name = if r.max_inclusive {
                        "maximum"
                    } else {
                        "exclusiveMaximum"
                    };
                    schema.insert(name.into(), json!(r.max));
                }
            }
        }
        Kind::Choice => {
            let mut names = key.choice_names();
            names.extend(key.aliases);
            schema.insert("type".into(), json!("string"));
            schema.insert("enum".into(), json!(names));
        }
        Kind::Bool => {
            schema.insert("type".into(), json!("boolean"));
        }
        Kind::List => {
            schema.insert("type".into(), json!("array"));
            schema.insert("items".into(), json!({"type": ["number", "string"]}));
            schema.insert(
                "maxItems".into(),
                json!(crate::scenario::MAX_OVERLAY_VALUES),
            );
        }
        Kind::Numbers if key.key == SPANS_KEY => {
            let r = key.range.expect("the spans have a range");
            schema.insert("type".into(), json!("array"));
            schema.insert(
                "items".into(),
                json!({"type": "number", "minimum": r.min, "maximum": r.max}),
            );
            schema.insert("maxItems".into(), json!(crate::schema::MAX_SPANS));
        }
        Kind::Numbers => {
            schema.insert("type".into(), json!("array"));
            schema.insert("items".into(), json!({"type": "number"}));
            schema.insert("minItems".into(), json!(1));
            schema.insert("maxItems".into(), json!(crate::schema::MAX_WHEELS));
        }
        Kind::Text | Kind::Path => {
            schema.insert("type".into(), json!("string"));
            if let Some(max) = key.max_chars {
                schema.insert("maxLength".into(), json!(max));
            }
        }
    }
    if let Unit::Fixed(unit) = key.unit
        && !unit.is_empty()
    {
        schema.insert(
            "description".into(),
            json!(format!("{} ({unit})", key.description)),
        );
    }
    Value::Object(schema)
}

/// The JSON Schema of the preset format: one object per section, no other keys, each value with its type, range or
/// choices, default and description. Derived keys are not in files and not in the schema.
pub fn json_schema() -> Value {
    let mut top = Map::new();
    for key in schema::KEYS.iter().filter(|k| !k.derived) {
        let value = value_schema(key);
        match key.section() {
            "" => {
                top.insert(key.key.into(), value);
            }
            section => {
                let table = top.entry(section).or_insert_with(|| {
                    json!({
                        "type": "object",
                        "additionalProperties": false,
                        "description": format!("[{section}]"),
                        "properties": {}
                    })
                });
                table["properties"][key.name()] = value;
            }
        }
    }
    json!({
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "title": "beamsep preset",
        "description": "A beamsep preset (TOML): the beam, the oscillator, the contact law, the solver, a sweep and the explorer's view. Generated by `beamsep keys --format json-schema`.",
        "type": "object",
        "additionalProperties": false,
        "properties": top
    })
}

/// What a key allows, in words: its range or its choices, and the rule where one applies.
fn allowed_text(key: &Key) -> String {
    match key.kind {
        Kind::Choice => {
            let names: Vec<String> = key
                .choice_names()
                .into_iter()
                .map(|n| {
                    if n.is_empty() {
                        "\"\" (none)".into()
                    } else {
                        format!("`{n}`")
                    }
                })
                .collect();
            match key.choices {
                schema::Choices::SweepableKeys => "a sweepable key".into(),
                schema::Choices::OverlayKeys => {
                    "empty, a choice of the physics or a sweepable key".into()
                }
                _ => names.join(", "),
            }
        }
        Kind::Bool => "`true`, `false`".into(),
        Kind::List => format!("1 to {} values", crate::scenario::MAX_OVERLAY_VALUES),
        Kind::Numbers if key.key == SPANS_KEY => format!(
            "none, or 1 to {} lengths, each {}",
            crate::schema::MAX_SPANS,
            key.range.map_or_else(String::new, |r| r.to_string())
        ),
        Kind::Numbers => format!(
            "1 to {} ascending numbers, the first 0",
            crate::schema::MAX_WHEELS
        ),
        Kind::Text | Kind::Path => key.max_chars.map_or_else(
            || "text".into(),
            |max| format!("text, at most {max} characters"),
        ),
        Kind::Number | Kind::Count => key.range.map_or_else(String::new, |r| r.to_string()),
    }
}

fn default_text(key: &Key) -> String {
    match default_json(key) {
        Value::String(s) if s.is_empty() => "\"\"".into(),
        Value::String(s) => s,
        Value::Array(items) => items
            .iter()
            .map(|v| v.as_str().map_or_else(|| v.to_string(), String::from))
            .collect::<Vec<_>>()
            .join(", "),
        Value::Number(n) => n
            .as_f64()
            .map_or_else(|| n.to_string(), crate::scenario::format_number),
        other => other.to_string(),
    }
}

fn sweep_text(key: &Key) -> String {
    let log = if key.sweep_spacing == crate::scenario::Spacing::Log {
        ", log"
    } else {
        ""
    };
    match key.sweep_range {
        Some((from, to)) => format!(
            "{} to {}{log}",
            crate::scenario::format_number(from),
            crate::scenario::format_number(to)
        ),
        None if key.sweepable => format!("give --from/--to{log}"),
        None => String::new(),
    }
}

fn unit_text(key: &Key) -> &'static str {
    match key.unit {
        Unit::Fixed(unit) => unit,
        Unit::OfSweepParam => "of sweep.param",
    }
}

/// `beamsep keys` as text: one line per key.
pub fn keys_text() -> String {
    let mut out = String::new();
    for key in schema::KEYS {
        let unit = unit_text(key);
        let unit = if unit.is_empty() {
            String::new()
        } else {
            format!(" ({unit})")
        };
        out.push_str(&format!(
            "{}{unit}  {}  default {}  allowed {}{}\n    {}\n",
            key.key,
            key.kind.name(),
            default_text(key),
            allowed_text(key),
            match sweep_text(key) {
                s if s.is_empty() => String::new(),
                s => format!("  sweep {s}"),
            },
            key.description
        ));
    }
    out
}

/// The key table of docs/reference/keys.md (Markdown), generated here; `tests/keys.rs` keeps the document in step.
pub fn markdown_table() -> String {
    let mut out = String::from(
        "| key | unit | kind | default | allowed | default sweep | description |\n|---|---|---|---|---|---|---|\n",
    );
    for key in schema::KEYS {
        out.push_str(&format!(
            "| `{}` | {} | {} | {} | {} | {} | {} |\n",
            key.key,
            unit_text(key),
            key.kind.name(),
            default_text(key),
            allowed_text(key),
            sweep_text(key),
            key.description
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_row_has_exactly_the_documented_fields() {
        let row = key_json(schema::find("oscillator.stiffness").unwrap());
        let mut fields: Vec<&str> = row
            .as_object()
            .unwrap()
            .keys()
            .map(String::as_str)
            .collect();
        fields.sort_unstable();
        let mut documented = [
            "key",
            "label",
            "unit",
            "kind",
            "default",
            "min",
            "max",
            "min_inclusive",
            "max_inclusive",
            "choices",
            "description",
            "sweepable",
            "sweep_from",
            "sweep_to",
            "sweep_spacing",
        ];
        documented.sort_unstable();
        assert_eq!(fields, documented);
        assert_eq!(row["sweep_from"], json!(1e4));
        assert_eq!(row["sweep_to"], json!(1e6));
        assert_eq!(row["sweep_spacing"], json!("log"));
        assert_eq!(row["unit"], json!("N/m"));
        let ratio = key_json(schema::find(schema::MASS_RATIO_KEY).unwrap());
        assert_eq!(ratio["default"], json!(0.4), "20 kg over 50 kg");
        assert_eq!(ratio["max"], Value::Null);
        assert_eq!(ratio["max_inclusive"], Value::Null);
    }
}
