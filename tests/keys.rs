//! The schema as users and tools see it: `beamsep keys` lists every preset key, the key table of
//! docs/reference/keys.md is the one the schema generates, and the JSON Schema of the preset format accepts every
//! built-in preset and refuses bad values, checked by an independent validator (`boon`).
//!
//! After an intended change of the schema: `cargo run --example regenerate-docs` writes the table anew.

mod common;

use std::process::Command;

use beamsep::docgen;
use beamsep::presets;
use beamsep_core::key_reference;

#[test]
fn key_table_matches_the_schema() {
    common::doc_section_matches(&docgen::KEYS, &docgen::keys_table());
}

#[test]
fn keys_json_lists_every_preset_key_with_the_documented_fields() {
    let output = Command::new(env!("CARGO_BIN_EXE_beamsep"))
        .args(["keys", "--format", "json"])
        .output()
        .expect("the binary starts");
    assert!(output.status.success());
    let rows: serde_json::Value = serde_json::from_slice(&output.stdout).expect("JSON");
    let rows = rows.as_array().expect("an array");
    let listed: Vec<&str> = rows.iter().map(|r| r["key"].as_str().unwrap()).collect();
    let every: Vec<&str> = beamsep_core::schema::KEYS.iter().map(|k| k.key).collect();
    assert_eq!(listed, every);
    for key in [
        "name",
        "description",
        "view.open",
        "view.playback_time",
        "oscillator.mass_ratio",
    ] {
        assert!(listed.contains(&key), "{key}");
    }
    let mut fields = [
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
    fields.sort_unstable();
    for row in rows {
        let mut have: Vec<&str> = row
            .as_object()
            .unwrap()
            .keys()
            .map(String::as_str)
            .collect();
        have.sort_unstable();
        assert_eq!(have, fields, "{row}");
    }
    let ratio = rows
        .iter()
        .find(|r| r["key"] == "oscillator.mass_ratio")
        .unwrap();
    assert!(
        ratio["description"]
            .as_str()
            .unwrap()
            .starts_with("Derived")
    );
}

/// The JSON Schema, compiled by boon.
fn compiled() -> (boon::Schemas, boon::SchemaIndex) {
    let mut schemas = boon::Schemas::new();
    let mut compiler = boon::Compiler::new();
    compiler
        .add_resource("beamsep-preset.json", key_reference::json_schema())
        .expect("the schema is JSON");
    let index = compiler
        .compile("beamsep-preset.json", &mut schemas)
        .unwrap_or_else(|e| panic!("the schema compiles: {e}"));
    (schemas, index)
}

fn preset_json(text: &str) -> serde_json::Value {
    toml::from_str(text).expect("a preset is TOML")
}

#[test]
fn every_built_in_preset_satisfies_the_json_schema() {
    let (schemas, index) = compiled();
    let built_in = presets::built_in();
    assert!(built_in.len() >= 11);
    for preset in built_in {
        let text = presets::built_in_text(&preset.name).unwrap();
        if let Err(e) = schemas.validate(&preset_json(text), index) {
            panic!("{}: {e}", preset.name);
        }
    }
}

#[test]
fn the_json_schema_refuses_what_the_reader_refuses() {
    let (schemas, index) = compiled();
    for text in [
        "[oscillator]\nspeed_kmh = -1.0\n",
        "[oscillator]\nspeed_kmh = \"fast\"\n",
        "[beam]\nlenght = 3.0\n",
        "[beam]\nmodes = 2.5\n",
        "[beam]\nmodes = 401\n",
        "[contact]\nlaw = \"glued\"\n",
        "[sweep]\nparam = \"beam.supports\"\n",
        "[view]\nplayback_time = -1.0\n",
        "colour = \"red\"\n",
    ] {
        assert!(
            schemas.validate(&preset_json(text), index).is_err(),
            "the schema accepts {text:?}"
        );
        assert!(
            beamsep::presets::parse(text, "p.toml").is_err(),
            "the reader accepts {text:?}"
        );
    }
    let alias = preset_json("[beam]\nsupports = \"simply-supported\"\n");
    assert!(schemas.validate(&alias, index).is_ok());
}
