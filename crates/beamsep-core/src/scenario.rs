//! A scenario: the beam, the oscillator, the contact law and the solver settings, as read from a preset (TOML) and
//! edited with dotted keys (`--set oscillator.speed_kmh=260`). Validated once here, so the solver never sees a
//! negative mass.

use std::fmt;

use serde::{Deserialize, Serialize};

use crate::modes::Supports;

/// Standard gravity (m/s²), docs/model.md "Conventions".
pub const GRAVITY: f64 = 9.81;

/// A derived key accepted by [`Scenario::set`] and by sweeps: the ratio m_u/m_s at constant total mass m_s + m_u.
pub const MASS_RATIO_KEY: &str = "oscillator.mass_ratio";

/// What crosses the beam.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum LoadModel {
    /// Sprung mass m_s on a spring k and damper c over an unsprung mass m_u that touches the beam.
    #[default]
    TwoMass,
    /// One rigid mass m_s + m_u in contact with the beam; it may separate.
    MovingMass,
    /// A constant force (m_s + m_u) g with no inertia; it never separates.
    MovingForce,
}

impl LoadModel {
    pub const ALL: [LoadModel; 3] = [
        LoadModel::TwoMass,
        LoadModel::MovingMass,
        LoadModel::MovingForce,
    ];

    pub fn name(self) -> &'static str {
        match self {
            LoadModel::TwoMass => "two-mass",
            LoadModel::MovingMass => "moving-mass",
            LoadModel::MovingForce => "moving-force",
        }
    }
}

/// How the unsprung mass and the beam stay together, part and land again (docs/model.md "Landing laws").
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum ContactLaw {
    /// Contact always held; the contact force may go negative (the classical papers).
    Bilateral,
    /// Separation allowed; on landing the mass takes the beam's displacement and velocity, no impact (Lee 1996).
    VelocityMatching,
    /// Separation allowed; landing is a perfectly plastic impact (the paper's Eq. 18).
    #[default]
    Plastic,
    /// Separation allowed; landing reverses the relative velocity times `contact.restitution`.
    Restitution,
}

impl ContactLaw {
    pub const ALL: [ContactLaw; 4] = [
        ContactLaw::Bilateral,
        ContactLaw::VelocityMatching,
        ContactLaw::Plastic,
        ContactLaw::Restitution,
    ];

    pub fn name(self) -> &'static str {
        match self {
            ContactLaw::Bilateral => "bilateral",
            ContactLaw::VelocityMatching => "velocity-matching",
            ContactLaw::Plastic => "plastic",
            ContactLaw::Restitution => "restitution",
        }
    }

    /// Whether the law lets the oscillator leave the beam.
    pub fn allows_separation(self) -> bool {
        self != ContactLaw::Bilateral
    }
}

/// The chart a preset opens on (the explorer's views, keys 1–5).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum ViewName {
    #[default]
    Deflection,
    Trajectory,
    Contact,
    Map,
    Shape,
}

impl ViewName {
    pub const ALL: [ViewName; 5] = [
        ViewName::Deflection,
        ViewName::Trajectory,
        ViewName::Contact,
        ViewName::Map,
        ViewName::Shape,
    ];

    pub fn name(self) -> &'static str {
        match self {
            ViewName::Deflection => "deflection",
            ViewName::Trajectory => "trajectory",
            ViewName::Contact => "contact",
            ViewName::Map => "map",
            ViewName::Shape => "shape",
        }
    }
}

macro_rules! named_enum_traits {
    ($($ty:ty),*) => {$(
        impl fmt::Display for $ty {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str(self.name())
            }
        }

        impl std::str::FromStr for $ty {
            type Err = String;

            fn from_str(text: &str) -> Result<Self, String> {
                Self::ALL.into_iter().find(|v| v.name() == text).ok_or_else(|| {
                    let names: Vec<&str> = Self::ALL.iter().map(|v| v.name()).collect();
                    format!("'{text}' is not one of {}", names.join(", "))
                })
            }
        }
    )*};
}
named_enum_traits!(LoadModel, ContactLaw, ViewName);

/// `[beam]`: a uniform Euler–Bernoulli beam.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Beam {
    pub supports: Supports,
    /// L (m).
    pub length: f64,
    /// EI (N m²).
    pub flexural_rigidity: f64,
    /// ρA (kg/m).
    pub mass_per_length: f64,
    /// Number of modes N in the expansion.
    pub modes: usize,
    /// Modal damping ratio ζ, the same for every mode (the paper: 0).
    pub damping_ratio: f64,
}

impl Default for Beam {
    fn default() -> Self {
        Beam {
            supports: Supports::PinnedPinned,
            length: 4.5,
            flexural_rigidity: 63_000.0,
            mass_per_length: 20.245,
            modes: 10,
            damping_ratio: 0.0,
        }
    }
}

/// `[oscillator]`: what crosses the beam and how fast.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Oscillator {
    pub model: LoadModel,
    /// m_s (kg).
    pub sprung_mass: f64,
    /// m_u (kg).
    pub unsprung_mass: f64,
    /// k (N/m).
    pub stiffness: f64,
    /// c (N s/m).
    pub damping: f64,
    /// Speed at the entry (km/h).
    pub speed_kmh: f64,
    /// Constant acceleration along the beam (m/s²), negative for braking.
    pub acceleration: f64,
}

impl Default for Oscillator {
    fn default() -> Self {
        Oscillator {
            model: LoadModel::TwoMass,
            sprung_mass: 50.0,
            unsprung_mass: 20.0,
            stiffness: 10_000.0,
            damping: 200.0,
            speed_kmh: 360.0,
            acceleration: 0.0,
        }
    }
}

/// `[contact]`: the contact law.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Contact {
    pub law: ContactLaw,
    /// Coefficient of restitution e ∈ [0, 1] for `law = "restitution"`.
    pub restitution: f64,
    /// Stick rule (m/s): a landing slower than this sticks instead of bouncing.
    pub stick_speed: f64,
}

impl Default for Contact {
    fn default() -> Self {
        Contact {
            law: ContactLaw::Plastic,
            restitution: 0.5,
            stick_speed: 0.01,
        }
    }
}

/// `[solver]`: integrator tolerances and the bounds that stop a run that would not end.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Solver {
    /// Relative tolerance of the Runge–Kutta error control.
    pub rtol: f64,
    /// Absolute tolerance (m for displacements, m/s for velocities).
    pub atol: f64,
    /// Width (s) to which separation and reattachment instants are located.
    pub event_tolerance: f64,
    /// The most separation + reattachment events one run may have before it stops with a warning.
    pub max_events: usize,
    /// The most integrator steps one run may take before it stops with a warning.
    pub max_steps: usize,
}

impl Default for Solver {
    fn default() -> Self {
        Solver {
            rtol: 1e-6,
            atol: 1e-8,
            event_tolerance: 1e-10,
            max_events: 200,
            max_steps: 2_000_000,
        }
    }
}

/// A value of an overlay: a number or a name (`10000`, `"plastic"`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum SetValue {
    Number(f64),
    Text(String),
}

impl fmt::Display for SetValue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SetValue::Number(x) => write!(f, "{x}"),
            SetValue::Text(s) => f.write_str(s),
        }
    }
}

/// `[sweep]`: the separation-region map. One numeric key is varied from `from` to `to` in `steps` values; each value of
/// `overlay` (another key) gives one layer of the map.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Sweep {
    pub param: String,
    pub from: f64,
    pub to: f64,
    pub steps: usize,
    /// A key whose values are overlaid on the map; empty for none.
    pub overlay: String,
    pub overlay_values: Vec<SetValue>,
}

impl Default for Sweep {
    fn default() -> Self {
        Sweep {
            param: "oscillator.speed_kmh".into(),
            from: 100.0,
            to: 400.0,
            steps: 61,
            overlay: "contact.law".into(),
            overlay_values: vec![
                SetValue::Text("velocity-matching".into()),
                SetValue::Text("plastic".into()),
            ],
        }
    }
}

impl Sweep {
    /// The swept values, evenly spaced from `from` to `to`.
    pub fn values(&self) -> Vec<f64> {
        match self.steps {
            0 => Vec::new(),
            1 => vec![self.from],
            n => (0..n)
                .map(|i| self.from + (self.to - self.from) * i as f64 / (n - 1) as f64)
                .collect(),
        }
    }
}

/// `[view]`: what the explorer shows when the preset opens.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct View {
    pub open: ViewName,
    /// Draw a comparison run with `compare_law` on the same charts.
    pub compare: bool,
    pub compare_law: ContactLaw,
    /// Playback instant of the shape view (s from entry).
    pub playback_time: f64,
}

impl Default for View {
    fn default() -> Self {
        View {
            open: ViewName::Trajectory,
            compare: true,
            compare_law: ContactLaw::VelocityMatching,
            playback_time: 0.0,
        }
    }
}

/// A whole preset. The defaults are the paper's case (Section 4.1) at 360 km/h.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Scenario {
    pub name: String,
    /// One line saying what the preset shows.
    pub description: String,
    pub beam: Beam,
    pub oscillator: Oscillator,
    pub contact: Contact,
    pub solver: Solver,
    pub sweep: Sweep,
    pub view: View,
}

impl Default for Scenario {
    fn default() -> Self {
        Scenario {
            name: "default".into(),
            description: "Paper's oscillator on the simply supported beam at 360 km/h, plastic impact vs velocity matching"
                .into(),
            beam: Beam::default(),
            oscillator: Oscillator::default(),
            contact: Contact::default(),
            solver: Solver::default(),
            sweep: Sweep::default(),
            view: View::default(),
        }
    }
}

/// Everything that can be wrong with a scenario, said so that a person can fix it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ScenarioError {
    #[error("{origin}:{line}:{column}: {message}")]
    Syntax {
        origin: String,
        line: usize,
        column: usize,
        message: String,
    },
    #[error("{origin}: {message}")]
    Read { origin: String, message: String },
    /// A value of a preset file outside its range, with where the key stands in the file.
    #[error("{origin}:{line}:{column}: {inner}")]
    InFile {
        origin: String,
        line: usize,
        column: usize,
        inner: Box<ScenarioError>,
    },
    #[error("unknown key '{key}'; known keys: {known}")]
    UnknownKey { key: String, known: String },
    #[error("{key} = '{value}': {reason}")]
    BadValue {
        key: String,
        value: String,
        reason: String,
    },
    #[error("{field} = {value}: {allowed}")]
    OutOfRange {
        field: String,
        value: String,
        allowed: String,
    },
}

impl ScenarioError {
    fn range(field: &str, value: impl fmt::Display, allowed: impl Into<String>) -> Self {
        ScenarioError::OutOfRange {
            field: field.into(),
            value: value.to_string(),
            allowed: allowed.into(),
        }
    }

    /// The dotted key the error is about, where there is one (the explorer marks that field).
    pub fn field(&self) -> Option<&str> {
        match self {
            ScenarioError::UnknownKey { key, .. } | ScenarioError::BadValue { key, .. } => {
                Some(key)
            }
            ScenarioError::OutOfRange { field, .. } => Some(field),
            ScenarioError::InFile { inner, .. } => inner.field(),
            _ => None,
        }
    }
}

/// Line and column of `section.key = …` in a preset's text: the first line assigning `key` after the `[section]`
/// header (or before any header for a top-level key).
fn locate_key(text: &str, dotted: &str) -> Option<(usize, usize)> {
    let (section, key) = dotted.rsplit_once('.').unwrap_or(("", dotted));
    let mut current = String::new();
    for (number, line) in text.lines().enumerate() {
        let trimmed = line.trim_start();
        if let Some(header) = trimmed.strip_prefix('[') {
            current = header.split(']').next().unwrap_or("").trim().to_string();
            continue;
        }
        let assigns = trimmed
            .strip_prefix(key)
            .is_some_and(|rest| rest.trim_start().starts_with('='));
        if current == section && assigns {
            return Some((number + 1, line.len() - trimmed.len() + 1));
        }
    }
    None
}

/// Line and column (both from 1) of a byte offset in a text.
fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}

impl Scenario {
    /// Reads a preset. `origin` names it in messages (a path, or "built-in preset x"). Unknown keys are refused;
    /// the result is validated.
    pub fn from_toml(text: &str, origin: &str) -> Result<Scenario, ScenarioError> {
        let scenario: Scenario = toml::from_str(text).map_err(|e| {
            let (line, column) = e
                .span()
                .map_or((1, 1), |span| line_column(text, span.start));
            ScenarioError::Syntax {
                origin: origin.into(),
                line,
                column,
                message: e.message().trim().to_string(),
            }
        })?;
        scenario.validate().map_err(|e| {
            // Point at the key in the file; a key left at its default (a rule between two keys) points at line 1.
            let (line, column) = e
                .field()
                .and_then(|key| locate_key(text, key))
                .unwrap_or((1, 1));
            ScenarioError::InFile {
                origin: origin.into(),
                line,
                column,
                inner: Box::new(e),
            }
        })?;
        Ok(scenario)
    }

    /// The preset as TOML that [`Scenario::from_toml`] reads back to the same scenario.
    pub fn to_toml(&self) -> String {
        toml::to_string(self)
            .expect("a scenario always serialises: it holds only numbers, strings and tables")
    }

    /// Every dotted key a scenario has, in file order (plus the derived [`MASS_RATIO_KEY`]).
    pub fn keys() -> Vec<String> {
        key_table().iter().map(|(key, _)| key.clone()).collect()
    }

    /// Whether `key` names a number of the scenario (a key that sweeps and [`Scenario::get`] accept).
    pub fn is_numeric_key(key: &str) -> bool {
        key_table().iter().any(|(k, numeric)| k == key && *numeric)
    }

    /// Sets one dotted key from text, as `--set KEY=VALUE` and the explorer's forms do. The value is parsed as the
    /// key's type; the changed scenario is validated and `self` is left unchanged on any error.
    pub fn set(&mut self, key: &str, value: &str) -> Result<(), ScenarioError> {
        let value = value.trim();
        if key == MASS_RATIO_KEY {
            let ratio = parse_number(key, value)?;
            let mut changed = self.clone();
            changed.set_mass_ratio(ratio)?;
            changed.validate()?;
            *self = changed;
            return Ok(());
        }
        let mut root =
            toml::Value::try_from(&*self).expect("a scenario always converts to a TOML value");
        let unknown = || ScenarioError::UnknownKey {
            key: key.into(),
            known: Scenario::keys().join(", "),
        };
        let slot = key
            .split('.')
            .try_fold(&mut root, |node, part| node.get_mut(part))
            .ok_or_else(unknown)?;
        *slot = match slot {
            toml::Value::Table(_) => return Err(unknown()),
            toml::Value::Float(_) => toml::Value::Float(parse_number(key, value)?),
            toml::Value::Integer(_) => {
                let n: i64 = value.parse().map_err(|_| ScenarioError::BadValue {
                    key: key.into(),
                    value: value.into(),
                    reason: "expected a whole number".into(),
                })?;
                toml::Value::Integer(n)
            }
            toml::Value::Boolean(_) => {
                let b = match value {
                    "true" | "on" | "yes" => true,
                    "false" | "off" | "no" => false,
                    _ => {
                        return Err(ScenarioError::BadValue {
                            key: key.into(),
                            value: value.into(),
                            reason: "expected true or false".into(),
                        });
                    }
                };
                toml::Value::Boolean(b)
            }
            toml::Value::Array(_) => {
                let items = value
                    .trim_start_matches('[')
                    .trim_end_matches(']')
                    .split(',')
                    .map(str::trim)
                    .filter(|s| !s.is_empty())
                    .map(|s| {
                        let s = s.trim_matches('"');
                        s.parse::<f64>()
                            .map_or_else(|_| toml::Value::String(s.into()), toml::Value::Float)
                    })
                    .collect();
                toml::Value::Array(items)
            }
            _ => toml::Value::String(value.trim_matches('"').into()),
        };
        let changed: Scenario =
            root.try_into()
                .map_err(|e: toml::de::Error| ScenarioError::BadValue {
                    key: key.into(),
                    value: value.into(),
                    reason: e.message().trim().to_string(),
                })?;
        changed.validate()?;
        *self = changed;
        Ok(())
    }

    /// The numeric value of a dotted key (for sweeps and readouts), or None for a key that is not a number.
    pub fn get(&self, key: &str) -> Option<f64> {
        if key == MASS_RATIO_KEY {
            return Some(self.oscillator.unsprung_mass / self.oscillator.sprung_mass);
        }
        let root = toml::Value::try_from(self).ok()?;
        let leaf = key
            .split('.')
            .try_fold(&root, |node, part| node.get(part))?;
        match leaf {
            toml::Value::Float(x) => Some(*x),
            toml::Value::Integer(n) => Some(*n as f64),
            _ => None,
        }
    }

    /// m_u/m_s = ratio with m_s + m_u unchanged (the paper's Fig. 10).
    fn set_mass_ratio(&mut self, ratio: f64) -> Result<(), ScenarioError> {
        if !(ratio.is_finite() && ratio >= 0.0) {
            return Err(ScenarioError::range(
                MASS_RATIO_KEY,
                ratio,
                "must be a finite number >= 0 (m_u/m_s)",
            ));
        }
        let total = self.oscillator.sprung_mass + self.oscillator.unsprung_mass;
        self.oscillator.sprung_mass = total / (1.0 + ratio);
        self.oscillator.unsprung_mass = total - self.oscillator.sprung_mass;
        Ok(())
    }

    /// Speed at entry (m/s).
    pub fn speed(&self) -> f64 {
        self.oscillator.speed_kmh / 3.6
    }

    /// Checks every field against its allowed range (README lists them). The first problem found is returned.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        let b = &self.beam;
        positive("beam.length", b.length, 1e-3, 1e4, "m")?;
        positive(
            "beam.flexural_rigidity",
            b.flexural_rigidity,
            1e-6,
            1e15,
            "N m²",
        )?;
        positive("beam.mass_per_length", b.mass_per_length, 1e-6, 1e9, "kg/m")?;
        whole("beam.modes", b.modes, 1, MAX_MODES)?;
        within("beam.damping_ratio", b.damping_ratio, 0.0, 0.99, "")?;

        let o = &self.oscillator;
        within("oscillator.unsprung_mass", o.unsprung_mass, 0.0, 1e7, "kg")?;
        within("oscillator.damping", o.damping, 0.0, 1e9, "N s/m")?;
        positive("oscillator.speed_kmh", o.speed_kmh, 1e-3, 1e5, "km/h")?;
        within("oscillator.acceleration", o.acceleration, -1e4, 1e4, "m/s²")?;
        match o.model {
            LoadModel::TwoMass => {
                positive("oscillator.sprung_mass", o.sprung_mass, 1e-6, 1e7, "kg")?;
                positive("oscillator.stiffness", o.stiffness, 1e-3, 1e12, "N/m")?;
                if o.unsprung_mass == 0.0 && self.contact.law.allows_separation() {
                    return Err(ScenarioError::range(
                        "contact.law",
                        self.contact.law,
                        "with oscillator.unsprung_mass = 0 (a one-mass sprung oscillator) only 'bilateral' is \
                         possible: separation and impact need an unsprung mass > 0",
                    ));
                }
            }
            LoadModel::MovingMass | LoadModel::MovingForce => {
                within("oscillator.sprung_mass", o.sprung_mass, 0.0, 1e7, "kg")?;
                within("oscillator.stiffness", o.stiffness, 0.0, 1e12, "N/m")?;
                if o.sprung_mass + o.unsprung_mass <= 0.0 {
                    return Err(ScenarioError::range(
                        "oscillator.unsprung_mass",
                        o.unsprung_mass,
                        "the total mass oscillator.sprung_mass + oscillator.unsprung_mass must be > 0",
                    ));
                }
            }
        }
        let v = self.speed();
        if v * v + 2.0 * o.acceleration * b.length <= 0.0 {
            return Err(ScenarioError::range(
                "oscillator.acceleration",
                o.acceleration,
                format!(
                    "braking this hard stops the oscillator before the exit: it needs acceleration > {:.4} m/s² \
                     at {} km/h on a {} m beam",
                    -v * v / (2.0 * b.length),
                    o.speed_kmh,
                    b.length
                ),
            ));
        }

        let c = &self.contact;
        within("contact.restitution", c.restitution, 0.0, 1.0, "")?;
        positive("contact.stick_speed", c.stick_speed, 1e-9, 1e3, "m/s")?;

        let s = &self.solver;
        positive("solver.rtol", s.rtol, 1e-13, 1e-2, "")?;
        positive("solver.atol", s.atol, 1e-16, 1e-2, "")?;
        positive(
            "solver.event_tolerance",
            s.event_tolerance,
            1e-15,
            1e-3,
            "s",
        )?;
        whole("solver.max_events", s.max_events, 1, 100_000)?;
        whole("solver.max_steps", s.max_steps, 1, 100_000_000)?;

        let w = &self.sweep;
        if !Scenario::is_numeric_key(&w.param) {
            return Err(ScenarioError::range(
                "sweep.param",
                format!("'{}'", w.param),
                "must be a numeric key of the scenario, e.g. oscillator.speed_kmh, oscillator.stiffness, \
                 oscillator.mass_ratio",
            ));
        }
        if !(w.from.is_finite() && w.to.is_finite()) {
            return Err(ScenarioError::range(
                "sweep.from",
                w.from,
                "sweep.from and sweep.to must be finite numbers",
            ));
        }
        whole("sweep.steps", w.steps, 1, 10_000)?;
        if !w.overlay.is_empty() {
            if w.overlay == w.param || !key_table().iter().any(|(k, _)| *k == w.overlay) {
                return Err(ScenarioError::range(
                    "sweep.overlay",
                    format!("'{}'", w.overlay),
                    "must be empty or a key of the scenario other than sweep.param, e.g. contact.law",
                ));
            }
            if w.overlay_values.is_empty() || w.overlay_values.len() > 8 {
                return Err(ScenarioError::range(
                    "sweep.overlay_values",
                    w.overlay_values.len(),
                    "must list from 1 to 8 values of sweep.overlay",
                ));
            }
        }
        if !(self.view.playback_time.is_finite() && self.view.playback_time >= 0.0) {
            return Err(ScenarioError::range(
                "view.playback_time",
                self.view.playback_time,
                "must be a finite number >= 0 (s)",
            ));
        }
        Ok(())
    }
}

/// The most modes a scenario may ask for.
pub const MAX_MODES: usize = 400;

/// Every dotted key in file order, and whether it holds a number; built once (validation runs on every `set`).
fn key_table() -> &'static [(String, bool)] {
    static TABLE: std::sync::OnceLock<Vec<(String, bool)>> = std::sync::OnceLock::new();
    TABLE.get_or_init(|| {
        let mut keys = Vec::new();
        if let Ok(toml::Value::Table(table)) = toml::Value::try_from(Scenario::default()) {
            collect_keys(&table, "", &mut keys);
        }
        keys.push((MASS_RATIO_KEY.into(), true));
        keys
    })
}

fn collect_keys(table: &toml::Table, prefix: &str, keys: &mut Vec<(String, bool)>) {
    for (name, value) in table {
        let key = if prefix.is_empty() {
            name.clone()
        } else {
            format!("{prefix}.{name}")
        };
        match value {
            toml::Value::Table(inner) => collect_keys(inner, &key, keys),
            toml::Value::Float(_) | toml::Value::Integer(_) => keys.push((key, true)),
            _ => keys.push((key, false)),
        }
    }
}

fn parse_number(key: &str, value: &str) -> Result<f64, ScenarioError> {
    match value.parse::<f64>() {
        Ok(x) if x.is_finite() => Ok(x),
        _ => Err(ScenarioError::BadValue {
            key: key.into(),
            value: value.into(),
            reason: "expected a finite number".into(),
        }),
    }
}

fn unit_suffix(unit: &str) -> String {
    if unit.is_empty() {
        String::new()
    } else {
        format!(" {unit}")
    }
}

/// `value` must lie in (min_exclusive_floor.., max]: strictly positive, at least `min` and at most `max`.
fn positive(field: &str, value: f64, min: f64, max: f64, unit: &str) -> Result<(), ScenarioError> {
    if value.is_finite() && value >= min && value <= max {
        Ok(())
    } else {
        Err(ScenarioError::range(
            field,
            value,
            format!("must be > 0, from {min:e} to {max:e}{}", unit_suffix(unit)),
        ))
    }
}

/// A count `value` must lie in [min, max].
fn whole(field: &str, value: usize, min: usize, max: usize) -> Result<(), ScenarioError> {
    if (min..=max).contains(&value) {
        Ok(())
    } else {
        Err(ScenarioError::range(
            field,
            value,
            format!("must be a whole number from {min} to {max}"),
        ))
    }
}

/// `value` must lie in [min, max].
fn within(field: &str, value: f64, min: f64, max: f64, unit: &str) -> Result<(), ScenarioError> {
    if value.is_finite() && value >= min && value <= max {
        Ok(())
    } else {
        Err(ScenarioError::range(
            field,
            value,
            format!("must be from {min} to {max}{}", unit_suffix(unit)),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_round_trips_through_toml() {
        let s = Scenario::default();
        let back = Scenario::from_toml(&s.to_toml(), "test").unwrap();
        assert_eq!(s, back);
    }

    #[test]
    fn empty_file_is_the_default_scenario() {
        assert_eq!(
            Scenario::from_toml("", "empty").unwrap(),
            Scenario::default()
        );
    }

    #[test]
    fn unknown_key_is_refused_with_its_position() {
        let err = Scenario::from_toml("[beam]\nlength = 4.5\nlenght = 3\n", "x.toml").unwrap_err();
        match err {
            ScenarioError::Syntax {
                line,
                column,
                message,
                ..
            } => {
                assert_eq!((line, column), (3, 1));
                assert!(message.contains("lenght"), "{message}");
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn syntax_error_has_line_and_column() {
        let err = Scenario::from_toml("[beam]\nlength = = 4\n", "bad.toml").unwrap_err();
        let text = err.to_string();
        assert!(text.starts_with("bad.toml:2:"), "{text}");
    }

    #[test]
    fn wrong_type_in_file_is_an_error() {
        let err =
            Scenario::from_toml("[oscillator]\nspeed_kmh = \"fast\"\n", "f.toml").unwrap_err();
        assert!(
            matches!(err, ScenarioError::Syntax { line: 2, .. }),
            "{err}"
        );
    }

    #[test]
    fn range_error_in_a_file_names_the_file_line_and_field() {
        let text = "name = \"x\"\n[oscillator]\nspeed_kmh = 100\n  sprung_mass = -50\n";
        let err = Scenario::from_toml(text, "bad.toml").unwrap_err();
        assert_eq!(err.field(), Some("oscillator.sprung_mass"));
        assert!(
            err.to_string()
                .starts_with("bad.toml:4:3: oscillator.sprung_mass = -50"),
            "{err}"
        );
    }

    #[test]
    fn simply_supported_alias() {
        let s = Scenario::from_toml("[beam]\nsupports = \"simply-supported\"\n", "a").unwrap();
        assert_eq!(s.beam.supports, Supports::PinnedPinned);
    }

    #[test]
    fn set_parses_by_type_and_validates() {
        let mut s = Scenario::default();
        s.set("oscillator.speed_kmh", "260").unwrap();
        assert_eq!(s.oscillator.speed_kmh, 260.0);
        s.set("beam.supports", "fixed-free").unwrap();
        assert_eq!(s.beam.supports, Supports::FixedFree);
        s.set("beam.modes", "20").unwrap();
        assert_eq!(s.beam.modes, 20);
        s.set("view.compare", "false").unwrap();
        assert!(!s.view.compare);
        s.set("sweep.overlay_values", "10000, 200000").unwrap();
        assert_eq!(
            s.sweep.overlay_values,
            vec![SetValue::Number(1e4), SetValue::Number(2e5)]
        );

        let before = s.clone();
        for (key, value) in [
            ("oscillator.speed_kmh", "fast"),
            ("oscillator.speed_kmh", "0"),
            ("oscillator.sprung_mass", "-1"),
            ("beam.modes", "0"),
            ("beam.modes", "2.5"),
            ("beam.length", "nan"),
            ("beam.supports", "glued"),
            ("beam.lenght", "3"),
            ("beam", "3"),
            ("contact.restitution", "1.5"),
        ] {
            let err = s.set(key, value).unwrap_err();
            assert_eq!(err.field(), Some(key), "{err}");
            assert_eq!(
                s, before,
                "a refused --set {key}={value} must leave the scenario unchanged"
            );
        }
    }

    #[test]
    fn mass_ratio_keeps_total_mass() {
        let mut s = Scenario::default();
        s.set(MASS_RATIO_KEY, "1").unwrap();
        assert!((s.oscillator.sprung_mass - 35.0).abs() < 1e-12);
        assert!((s.oscillator.unsprung_mass - 35.0).abs() < 1e-12);
        assert!((s.get(MASS_RATIO_KEY).unwrap() - 1.0).abs() < 1e-12);
    }

    #[test]
    fn one_mass_oscillator_needs_bilateral_contact() {
        let mut s = Scenario::default();
        let err = s.set("oscillator.unsprung_mass", "0").unwrap_err();
        assert_eq!(err.field(), Some("contact.law"));
        s.set("contact.law", "bilateral").unwrap();
        s.set("oscillator.unsprung_mass", "0").unwrap();
    }

    #[test]
    fn braking_that_stops_on_the_beam_is_refused() {
        let mut s = Scenario::default();
        s.set("oscillator.speed_kmh", "10").unwrap();
        let err = s.set("oscillator.acceleration", "-100").unwrap_err();
        assert_eq!(err.field(), Some("oscillator.acceleration"));
    }

    #[test]
    fn sweep_values_span_the_range() {
        let w = Sweep {
            from: 100.0,
            to: 400.0,
            steps: 4,
            ..Sweep::default()
        };
        assert_eq!(w.values(), vec![100.0, 200.0, 300.0, 400.0]);
    }
}
