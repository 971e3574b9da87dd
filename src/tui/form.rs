//! The parameter form: every field of a scenario, grouped as in a preset (Beam, Oscillator, Contact, Solver, Sweep,
//! View), each with its unit, and the cursor, edit buffer and error of the form panel.

use beamsep_core::modes::Supports;
use beamsep_core::scenario::{ContactLaw, LoadModel, MASS_RATIO_KEY, Scenario, ScenarioError};
use beamsep_core::sweep::numeric_keys;

use super::line_edit::LineEdit;

/// A section of the form, one per section of a preset.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Group {
    Beam,
    Oscillator,
    Contact,
    Solver,
    Sweep,
    View,
}

impl Group {
    pub fn title(self) -> &'static str {
        match self {
            Group::Beam => "Beam",
            Group::Oscillator => "Oscillator",
            Group::Contact => "Contact",
            Group::Solver => "Solver",
            Group::Sweep => "Sweep",
            Group::View => "View",
        }
    }
}

/// What a field holds, which decides how it is shown and whether ← → cycle it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FieldKind {
    /// A number typed in.
    Number,
    /// Text typed in (a list of overlay values).
    Text,
    /// One of a few names, cycled with ← → or typed.
    Choice(Choices),
}

/// Where the names of a choice field come from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Choices {
    Supports,
    LoadModel,
    ContactLaw,
    /// On or off.
    Toggle,
    /// The numeric keys a sweep can vary.
    SweepParam,
    /// No overlay, a named key, or a numeric key other than the swept one.
    OverlayKey,
}

/// The unit a field is shown with.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Unit {
    Fixed(&'static str),
    /// The unit of the swept key (the sweep's from and to).
    OfSweepParam,
}

/// One field of the form: the dotted key it edits (as `--set` takes it), a short label and its unit.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Field {
    pub group: Group,
    pub key: &'static str,
    pub label: &'static str,
    pub unit: Unit,
    pub kind: FieldKind,
}

const fn field(
    group: Group,
    key: &'static str,
    label: &'static str,
    unit: &'static str,
    kind: FieldKind,
) -> Field {
    Field {
        group,
        key,
        label,
        unit: Unit::Fixed(unit),
        kind,
    }
}

use FieldKind::{Choice, Number, Text};
use Group::{Beam, Contact, Oscillator, Solver, Sweep, View};

/// Every field, in the order of a preset file.
pub const FIELDS: &[Field] = &[
    field(
        Beam,
        "beam.supports",
        "supports",
        "",
        Choice(Choices::Supports),
    ),
    field(Beam, "beam.length", "length L", "m", Number),
    field(Beam, "beam.flexural_rigidity", "EI", "N m²", Number),
    field(Beam, "beam.mass_per_length", "ρA", "kg/m", Number),
    field(Beam, "beam.modes", "modes N", "", Number),
    field(Beam, "beam.damping_ratio", "damping ζ", "", Number),
    field(
        Oscillator,
        "oscillator.model",
        "model",
        "",
        Choice(Choices::LoadModel),
    ),
    field(
        Oscillator,
        "oscillator.sprung_mass",
        "sprung m_s",
        "kg",
        Number,
    ),
    field(
        Oscillator,
        "oscillator.unsprung_mass",
        "unsprung m_u",
        "kg",
        Number,
    ),
    field(Oscillator, MASS_RATIO_KEY, "m_u/m_s", "", Number),
    field(
        Oscillator,
        "oscillator.stiffness",
        "stiffness k",
        "N/m",
        Number,
    ),
    field(
        Oscillator,
        "oscillator.damping",
        "damping c",
        "N s/m",
        Number,
    ),
    field(Oscillator, "oscillator.speed_kmh", "speed", "km/h", Number),
    field(
        Oscillator,
        "oscillator.acceleration",
        "accel",
        "m/s²",
        Number,
    ),
    field(
        Contact,
        "contact.law",
        "law",
        "",
        Choice(Choices::ContactLaw),
    ),
    field(Contact, "contact.restitution", "restitution", "", Number),
    field(Contact, "contact.stick_speed", "stick speed", "m/s", Number),
    field(Solver, "solver.rtol", "rtol", "", Number),
    field(Solver, "solver.atol", "atol", "m", Number),
    field(Solver, "solver.event_tolerance", "event tol", "s", Number),
    field(Solver, "solver.max_events", "max events", "", Number),
    field(Solver, "solver.max_steps", "max steps", "", Number),
    field(
        Sweep,
        "sweep.param",
        "param",
        "",
        Choice(Choices::SweepParam),
    ),
    Field {
        group: Sweep,
        key: "sweep.from",
        label: "from",
        unit: Unit::OfSweepParam,
        kind: Number,
    },
    Field {
        group: Sweep,
        key: "sweep.to",
        label: "to",
        unit: Unit::OfSweepParam,
        kind: Number,
    },
    field(Sweep, "sweep.steps", "steps", "", Number),
    field(
        Sweep,
        "sweep.overlay",
        "overlay",
        "",
        Choice(Choices::OverlayKey),
    ),
    field(Sweep, "sweep.overlay_values", "values", "", Text),
    field(View, "view.compare", "compare", "", Choice(Choices::Toggle)),
    field(
        View,
        "view.compare_law",
        "against",
        "",
        Choice(Choices::ContactLaw),
    ),
];

/// The field that edits `key`, if any.
pub fn field_of(key: &str) -> Option<&'static Field> {
    FIELDS.iter().find(|f| f.key == key)
}

/// The label of a key as the form shows it (a key without a field is shown whole).
pub fn label_of(key: &str) -> &str {
    field_of(key).map_or(key, |f| f.label)
}

/// The unit of a numeric key, "" for none.
pub fn unit_of(key: &str) -> &'static str {
    match field_of(key).map(|f| f.unit) {
        Some(Unit::Fixed(unit)) => unit,
        _ => "",
    }
}

impl Field {
    pub fn unit(&self, scenario: &Scenario) -> &'static str {
        match self.unit {
            Unit::Fixed(unit) => unit,
            Unit::OfSweepParam => unit_of(&scenario.sweep.param),
        }
    }

    /// The texts this field can take, in cycling order; None for a field that is only typed.
    pub fn choices(&self, scenario: &Scenario) -> Option<Vec<String>> {
        let FieldKind::Choice(choices) = self.kind else {
            return None;
        };
        let names = |names: Vec<&str>| names.into_iter().map(String::from).collect();
        Some(match choices {
            Choices::Supports => names(Supports::ALL.iter().map(|s| s.name()).collect()),
            Choices::LoadModel => names(LoadModel::ALL.iter().map(|m| m.name()).collect()),
            Choices::ContactLaw => names(ContactLaw::ALL.iter().map(|l| l.name()).collect()),
            Choices::Toggle => names(vec!["true", "false"]),
            Choices::SweepParam => numeric_keys(),
            Choices::OverlayKey => {
                let mut keys = names(vec!["", "contact.law", "oscillator.model", "beam.supports"]);
                keys.extend(
                    numeric_keys()
                        .into_iter()
                        .filter(|k| *k != scenario.sweep.param),
                );
                keys
            }
        })
    }

    /// How a field's raw text (as `Scenario::set` takes it) is shown: keys by their label, toggles as on/off.
    pub fn display(&self, raw: &str) -> String {
        match self.kind {
            FieldKind::Choice(Choices::Toggle) => {
                if raw == "true" { "on" } else { "off" }.to_string()
            }
            FieldKind::Choice(Choices::SweepParam) => label_of(raw).to_string(),
            FieldKind::Choice(Choices::OverlayKey) if raw.is_empty() => "none".to_string(),
            FieldKind::Choice(Choices::OverlayKey) => label_of(raw).to_string(),
            _ => raw.to_string(),
        }
    }

    /// Sets the next (or previous) choice; the scenario is unchanged on an error.
    pub fn cycle(
        &self,
        scenario: &mut Scenario,
        raw: &str,
        forward: bool,
    ) -> Result<(), ScenarioError> {
        let Some(choices) = self.choices(scenario).filter(|c| !c.is_empty()) else {
            return Ok(());
        };
        let n = choices.len();
        let next = match choices.iter().position(|c| c == raw) {
            Some(i) if forward => (i + 1) % n,
            Some(i) => (i + n - 1) % n,
            None => 0,
        };
        scenario.set(self.key, &choices[next])
    }
}

/// The text of every field of the form, in [`FIELDS`] order, as `Scenario::set` reads it back.
pub fn field_texts(scenario: &Scenario) -> Vec<String> {
    let root = toml::Value::try_from(scenario).ok();
    FIELDS
        .iter()
        .map(|field| {
            if field.key == MASS_RATIO_KEY {
                return scenario
                    .get(MASS_RATIO_KEY)
                    .map(format_number)
                    .unwrap_or_default();
            }
            let leaf = root.as_ref().and_then(|root| {
                field
                    .key
                    .split('.')
                    .try_fold(root, |node, part| node.get(part))
            });
            leaf.map(value_text).unwrap_or_default()
        })
        .collect()
}

fn value_text(value: &toml::Value) -> String {
    match value {
        toml::Value::Float(x) => format_number(*x),
        toml::Value::Integer(n) => n.to_string(),
        toml::Value::Boolean(b) => b.to_string(),
        toml::Value::String(s) => s.clone(),
        toml::Value::Array(items) => items.iter().map(value_text).collect::<Vec<_>>().join(", "),
        other => other.to_string(),
    }
}

/// A number as short as it reads back exactly: plain between 0.001 and 10⁷, with an exponent outside.
pub fn format_number(x: f64) -> String {
    if x == 0.0 || (1e-3..1e7).contains(&x.abs()) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

/// The part of an error to show beside the field it is about (the field's key and value are already in view); an
/// error about another field is shown whole.
pub fn reason(error: &ScenarioError, key: &str) -> String {
    match error {
        ScenarioError::BadValue { key: k, reason, .. } if k == key => reason.clone(),
        ScenarioError::OutOfRange { field, allowed, .. } if field == key => allowed.clone(),
        other => other.to_string(),
    }
}

/// The reason a value was refused, kept beside its field until the field is left or a value is accepted.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FieldError {
    pub key: &'static str,
    pub message: String,
}

/// The form panel's state.
#[derive(Clone, Debug, PartialEq)]
pub struct Form {
    /// Index into [`FIELDS`] of the selected field.
    pub cursor: usize,
    /// The text being typed into the selected field, while editing.
    pub editing: Option<LineEdit>,
    pub error: Option<FieldError>,
    /// The current text of every field ([`field_texts`]), kept in step with the scenario.
    pub values: Vec<String>,
}

impl Form {
    pub fn new(scenario: &Scenario) -> Form {
        Form {
            cursor: 0,
            editing: None,
            error: None,
            values: field_texts(scenario),
        }
    }

    pub fn field(&self) -> &'static Field {
        &FIELDS[self.cursor]
    }

    /// The selected field's current text.
    pub fn value(&self) -> &str {
        &self.values[self.cursor]
    }

    pub fn refresh(&mut self, scenario: &Scenario) {
        self.values = field_texts(scenario);
    }

    /// Moves the cursor to field `index` (clamped); leaving a field drops its error.
    pub fn select(&mut self, index: usize) {
        let index = index.min(FIELDS.len() - 1);
        if index != self.cursor {
            self.cursor = index;
            self.error = None;
        }
    }

    pub fn select_by(&mut self, delta: isize) {
        self.select(self.cursor.saturating_add_signed(delta));
    }

    /// Moves to the first field of the next (or previous) group; back from inside a group goes to its first field.
    pub fn select_group(&mut self, forward: bool) {
        let group = self.field().group;
        let target = if forward {
            FIELDS
                .iter()
                .skip(self.cursor)
                .position(|f| f.group != group)
                .map(|i| self.cursor + i)
        } else {
            let start = FIELDS.iter().position(|f| f.group == group).unwrap_or(0);
            if start < self.cursor {
                Some(start)
            } else {
                let previous = FIELDS[..start].last().map(|f| f.group);
                FIELDS.iter().position(|f| Some(f.group) == previous)
            }
        };
        if let Some(index) = target {
            self.select(index);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The keys of a scenario the form leaves to other controls: the name and description (the preset's), the open view
    /// (keys 1–5) and the playback instant (the shape view's playback keys).
    const NOT_IN_FORM: [&str; 4] = ["name", "description", "view.open", "view.playback_time"];

    #[test]
    fn every_key_of_a_scenario_has_a_field() {
        for key in Scenario::keys() {
            assert!(
                field_of(&key).is_some() || NOT_IN_FORM.contains(&key.as_str()),
                "{key} is neither in the form nor left to other controls"
            );
        }
        for field in FIELDS {
            assert!(
                Scenario::keys().iter().any(|k| k == field.key),
                "{} is not a key",
                field.key
            );
        }
    }

    #[test]
    fn labels_are_unique() {
        let mut labels: Vec<&str> = FIELDS.iter().map(|f| f.label).collect();
        labels.sort();
        labels.dedup();
        assert_eq!(labels.len(), FIELDS.len());
    }

    #[test]
    fn texts_read_back_to_the_same_scenario() {
        let scenario = Scenario::default();
        let texts = field_texts(&scenario);
        let mut copy = scenario.clone();
        for (field, text) in FIELDS.iter().zip(&texts) {
            copy.set(field.key, text)
                .unwrap_or_else(|e| panic!("{}={text}: {e}", field.key));
        }
        assert_eq!(copy, scenario);
        assert_eq!(texts[2], "63000");
        assert!(
            texts[17].contains('e'),
            "a tolerance is shown with an exponent: {}",
            texts[17]
        );
        assert_eq!(texts[27], "velocity-matching, plastic");
    }

    #[test]
    fn choices_cycle_both_ways() {
        let mut scenario = Scenario::default();
        let law = field_of("contact.law").unwrap();
        law.cycle(&mut scenario, "plastic", true).unwrap();
        assert_eq!(scenario.contact.law, ContactLaw::Restitution);
        law.cycle(&mut scenario, "bilateral", false).unwrap();
        assert_eq!(scenario.contact.law, ContactLaw::Restitution);
        let compare = field_of("view.compare").unwrap();
        compare.cycle(&mut scenario, "true", true).unwrap();
        assert!(!scenario.view.compare);
    }

    #[test]
    fn groups_are_reached_forward_and_back() {
        let mut form = Form::new(&Scenario::default());
        form.select_group(true);
        assert_eq!(form.field().group, Group::Oscillator);
        form.select_by(2);
        form.select_group(false);
        assert_eq!(form.field().key, "oscillator.model");
        form.select_group(false);
        assert_eq!(form.cursor, 0);
    }

    #[test]
    fn numbers_are_short_and_exact() {
        assert_eq!(format_number(63000.0), "63000");
        assert_eq!(format_number(1e-10), "1e-10");
        assert_eq!(format_number(2e7), "2e7");
        assert_eq!(format_number(0.0), "0");
        assert_eq!(format_number(-0.5), "-0.5");
    }
}
