//! The serde types of a preset: what the user wrote, section by section. Their defaults come from the schema.

use std::fmt;

use serde::{Deserialize, Serialize};

use crate::beam::Supports;

/// Standard gravity (m/s²), docs/model.md "Conventions".
pub const GRAVITY: f64 = 9.81;

/// What crosses the beam.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum LoadModel {
    /// Sprung mass m_s on a spring k and damper c over an unsprung mass m_u that touches the beam.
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
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ContactLaw {
    /// Contact always held; the contact force may go negative (the classical papers).
    Bilateral,
    /// Separation allowed; on landing the mass takes the beam's displacement and velocity, no impact (Lee 1996).
    VelocityMatching,
    /// Separation allowed; landing is a perfectly plastic impact (the paper's Eq. 18).
    Plastic,
    /// Separation allowed; landing reverses the relative velocity times `contact.restitution`.
    Restitution,
    /// A compliant contact: a Hertz spring k_H δⁿ (with Hunt–Crossley damping) between the unsprung mass and the beam.
    Hertz,
}

impl ContactLaw {
    pub const ALL: [ContactLaw; 5] = [
        ContactLaw::Bilateral,
        ContactLaw::VelocityMatching,
        ContactLaw::Plastic,
        ContactLaw::Restitution,
        ContactLaw::Hertz,
    ];

    pub fn name(self) -> &'static str {
        match self {
            ContactLaw::Bilateral => "bilateral",
            ContactLaw::VelocityMatching => "velocity-matching",
            ContactLaw::Plastic => "plastic",
            ContactLaw::Restitution => "restitution",
            ContactLaw::Hertz => "hertz",
        }
    }

    /// Whether the law lets the oscillator leave the beam.
    pub fn allows_separation(self) -> bool {
        self != ContactLaw::Bilateral
    }
}

/// Which integrator takes the smooth phases (docs/model.md, "The integrators, and what `auto` picks"; the accuracy
/// table in docs/validation.md).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SolverMethod {
    /// The cheapest at equal accuracy, as measured: modal for the weakly coupled loads from the mode counts where it is
    /// faster, DOP853 for the others.
    Auto,
    /// Dormand & Prince's 8(5,3) pair (Hairer's DOP853), stable to |hω| ≈ 6 on an undamped mode.
    Dop853,
    /// Dormand & Prince's 5(4) pair (Hairer's DOPRI5), kept as the cross-check.
    Dopri5,
    /// Exact modal propagation with the contact forces solved implicitly, for the weakly coupled loads (a Hertz
    /// contact, a one-mass sprung oscillator, a moving force); what auto picks for them at high mode counts.
    Modal,
    /// An L-stable 4th-order SDIRK whose linear stages are solved by GMRES, for the rigid laws (and the other loads
    /// whose equations are linear) at many modes: its step follows the solution, not ω_N.
    Sdirk4,
}

impl SolverMethod {
    pub const ALL: [SolverMethod; 5] = [
        SolverMethod::Auto,
        SolverMethod::Dop853,
        SolverMethod::Dopri5,
        SolverMethod::Modal,
        SolverMethod::Sdirk4,
    ];

    pub fn name(self) -> &'static str {
        match self {
            SolverMethod::Auto => "auto",
            SolverMethod::Dop853 => "dop853",
            SolverMethod::Dopri5 => "dopri5",
            SolverMethod::Modal => "modal",
            SolverMethod::Sdirk4 => "sdirk4",
        }
    }
}

/// How a sweep spaces its values from `from` to `to` (docs/reference/cli.md, `--spacing`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Spacing {
    /// The swept key's default spacing in the schema: log for the stiffnesses and tolerances, which span decades.
    Auto,
    /// Evenly spaced values.
    Linear,
    /// Evenly spaced logarithms, from·(to/from)^(i/(n−1)); from and to must be > 0.
    Log,
}

impl Spacing {
    pub const ALL: [Spacing; 3] = [Spacing::Auto, Spacing::Linear, Spacing::Log];

    pub fn name(self) -> &'static str {
        match self {
            Spacing::Auto => "auto",
            Spacing::Linear => "linear",
            Spacing::Log => "log",
        }
    }
}

/// The shape of the running surface, `track.profile` (docs/guide.md, "Track profiles").
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TrackProfile {
    /// Level: r = 0 everywhere.
    None,
    /// r = a sin(2πx/λ).
    Harmonic,
    /// One cosine bump (or dip) of height a and length ℓ starting at x₀.
    Bump,
    /// A sum of cosines with random phases drawn from the PSD of `track.class`.
    Random,
    /// A CSV of x, r (m), interpolated with a natural cubic spline.
    File,
}

impl TrackProfile {
    pub const ALL: [TrackProfile; 5] = [
        TrackProfile::None,
        TrackProfile::Harmonic,
        TrackProfile::Bump,
        TrackProfile::Random,
        TrackProfile::File,
    ];

    pub fn name(self) -> &'static str {
        match self {
            TrackProfile::None => "none",
            TrackProfile::Harmonic => "harmonic",
            TrackProfile::Bump => "bump",
            TrackProfile::Random => "random",
            TrackProfile::File => "file",
        }
    }
}

/// The one-sided PSD a random profile is drawn from, `track.class`: an ISO 8608 road class or a railway spectrum
/// (the formulas and their sources are in [`crate::track::spectrum`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum TrackClass {
    #[serde(rename = "A")]
    IsoA,
    #[serde(rename = "B")]
    IsoB,
    #[serde(rename = "C")]
    IsoC,
    #[serde(rename = "D")]
    IsoD,
    #[serde(rename = "E")]
    IsoE,
    #[serde(rename = "F")]
    IsoF,
    #[serde(rename = "G")]
    IsoG,
    #[serde(rename = "H")]
    IsoH,
    #[serde(rename = "fra-1")]
    Fra1,
    #[serde(rename = "fra-2")]
    Fra2,
    #[serde(rename = "fra-3")]
    Fra3,
    #[serde(rename = "fra-4")]
    Fra4,
    #[serde(rename = "fra-5")]
    Fra5,
    #[serde(rename = "fra-6")]
    Fra6,
    #[serde(rename = "german-low")]
    GermanLow,
    #[serde(rename = "german-high")]
    GermanHigh,
}

impl TrackClass {
    pub const ALL: [TrackClass; 16] = [
        TrackClass::IsoA,
        TrackClass::IsoB,
        TrackClass::IsoC,
        TrackClass::IsoD,
        TrackClass::IsoE,
        TrackClass::IsoF,
        TrackClass::IsoG,
        TrackClass::IsoH,
        TrackClass::Fra1,
        TrackClass::Fra2,
        TrackClass::Fra3,
        TrackClass::Fra4,
        TrackClass::Fra5,
        TrackClass::Fra6,
        TrackClass::GermanLow,
        TrackClass::GermanHigh,
    ];

    pub fn name(self) -> &'static str {
        match self {
            TrackClass::IsoA => "A",
            TrackClass::IsoB => "B",
            TrackClass::IsoC => "C",
            TrackClass::IsoD => "D",
            TrackClass::IsoE => "E",
            TrackClass::IsoF => "F",
            TrackClass::IsoG => "G",
            TrackClass::IsoH => "H",
            TrackClass::Fra1 => "fra-1",
            TrackClass::Fra2 => "fra-2",
            TrackClass::Fra3 => "fra-3",
            TrackClass::Fra4 => "fra-4",
            TrackClass::Fra5 => "fra-5",
            TrackClass::Fra6 => "fra-6",
            TrackClass::GermanLow => "german-low",
            TrackClass::GermanHigh => "german-high",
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
                    let hint = crate::suggest::did_you_mean(text, names.iter().copied())
                        .map(|h| format!("; {h}"))
                        .unwrap_or_default();
                    format!("'{text}' is not one of {}{hint}", names.join(", "))
                })
            }
        }
    )*};
}
named_enum_traits!(
    LoadModel,
    ContactLaw,
    SolverMethod,
    Spacing,
    TrackProfile,
    TrackClass
);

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
    /// Cut-off frequency (Hz) of the deck acceleration; 0 for the rule of EN 1990 A2.4.4.2.1 ([`crate::design`]).
    pub accel_cutoff: f64,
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

/// `[train]`: the wheels that cross the beam, each a copy of `[oscillator]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Train {
    /// Distance of each wheel behind the lead wheel (m): the first 0, strictly ascending.
    pub offsets: Vec<f64>,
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
    /// k_H (N/m^n) for `law = "hertz"`.
    pub stiffness: f64,
    /// n for `law = "hertz"` (1: a linear spring, 1.5: Hertz).
    pub exponent: f64,
    /// Hunt–Crossley α (s/m) for `law = "hertz"`.
    pub damping: f64,
}

/// `[track]`: the height r(x) of the running surface above the beam's axis, x from the beam's entry (negative on the
/// approach slab). Which keys a profile reads is said by each key's description in the schema.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Track {
    pub profile: TrackProfile,
    /// a (m): the harmonic's amplitude, the bump's crest height (negative for a dip).
    pub amplitude: f64,
    /// λ (m) of the harmonic profile.
    pub wavelength: f64,
    /// x₀ (m): where the bump starts, from the beam's entry.
    pub position: f64,
    /// ℓ (m): the bump's length.
    pub length: f64,
    /// The PSD of a random profile.
    pub class: TrackClass,
    /// The seed of a random profile's phases.
    pub seed: usize,
    /// The shortest wavelength (m) of a random profile.
    pub wavelength_min: f64,
    /// The longest wavelength (m) of a random profile.
    pub wavelength_max: f64,
    /// The CSV of a file profile (x, r in m); a relative path is taken from the working directory.
    pub file: String,
}

/// `[solver]`: integrator tolerances and the bounds that stop a run that would not end.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Solver {
    /// The Runge–Kutta pair.
    pub method: SolverMethod,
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
    /// Free vibration after the last wheel's exit (s).
    pub after_exit: f64,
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
    /// How the values are spaced; `auto` takes the swept key's default.
    pub spacing: Spacing,
    /// A key whose values are overlaid on the map; empty for none.
    pub overlay: String,
    pub overlay_values: Vec<SetValue>,
}

impl Sweep {
    /// The spacing the sweep uses: its own, or for `auto` the swept key's default in the schema (linear for a key
    /// the schema does not know, which validation refuses anyway).
    pub fn spacing_used(&self) -> Spacing {
        match self.spacing {
            Spacing::Auto => {
                crate::schema::find(&self.param).map_or(Spacing::Linear, |k| k.sweep_spacing)
            }
            spacing => spacing,
        }
    }

    /// The swept values from `from` to `to`, both included: evenly spaced, or evenly spaced in the logarithm. A
    /// whole-number key (`beam.modes`) takes each value rounded to the nearest whole number, a value met twice once:
    /// `beam.modes` from 1 to 400 in 3 steps is 1, 201, 400; from 10 to 160 in 5 log-spaced steps 10, 20, 40, 80, 160
    /// (where the logarithms' rounding gives 19.999…); from 1 to 10 in 61 steps the 10 counts.
    pub fn values(&self) -> Vec<f64> {
        let mut values = self.spaced();
        if crate::schema::find(&self.param).is_some_and(|k| k.kind == crate::schema::Kind::Count) {
            values.iter_mut().for_each(|x| *x = x.round());
            values.dedup();
        }
        values
    }

    fn spaced(&self) -> Vec<f64> {
        let (from, to) = (self.from, self.to);
        match (self.steps, self.spacing_used()) {
            (0, _) => Vec::new(),
            (1, _) => vec![from],
            (n, Spacing::Log) => (0..n)
                .map(|i| {
                    if i == n - 1 {
                        to
                    } else {
                        from * (to / from).powf(i as f64 / (n - 1) as f64)
                    }
                })
                .collect(),
            (n, _) => (0..n)
                .map(|i| from + (to - from) * i as f64 / (n - 1) as f64)
                .collect(),
        }
    }

    /// A log-spaced sweep needs `from` and `to` > 0.
    pub fn check_spacing(&self) -> Result<(), super::ScenarioError> {
        if self.spacing_used() != Spacing::Log || (self.from > 0.0 && self.to > 0.0) {
            return Ok(());
        }
        let spacing = match self.spacing {
            Spacing::Auto => format!("auto (log for {})", self.param),
            spacing => spacing.to_string(),
        };
        Err(super::ScenarioError::conflict(
            &[
                ("sweep.spacing", spacing),
                ("sweep.from", self.from.to_string()),
                ("sweep.to", self.to.to_string()),
            ],
            "a log-spaced sweep needs sweep.from and sweep.to > 0 (--from, --to); for a range that includes 0 or \
             less, use sweep.spacing = \"linear\" (--spacing linear)",
        ))
    }
}

/// A whole preset but its `[view]` section, which the explorer reads and writes itself. The defaults are the paper's
/// case (Section 4.1) at 360 km/h.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Scenario {
    pub name: String,
    /// One line saying what the preset shows.
    pub description: String,
    pub beam: Beam,
    pub oscillator: Oscillator,
    pub train: Train,
    pub contact: Contact,
    pub track: Track,
    pub solver: Solver,
    pub sweep: Sweep,
}

macro_rules! defaults_from_the_schema {
    ($($ty:ident: $section:ident),*) => {$(
        impl Default for $ty {
            fn default() -> Self {
                Scenario::default().$section
            }
        }
    )*};
}
defaults_from_the_schema!(Beam: beam, Oscillator: oscillator, Train: train, Contact: contact, Track: track, Solver: solver, Sweep: sweep);

impl Default for Scenario {
    /// Every key at its schema default: the paper's case (Section 4.1) at 360 km/h.
    fn default() -> Self {
        let mut scenario = Scenario::unset();
        for key in crate::schema::KEYS {
            scenario.assign_default(key);
        }
        scenario
    }
}

impl Scenario {
    /// A scenario whose every field is about to be overwritten by its schema default ([`Scenario::default`]); a field
    /// the schema missed would keep these values, which the test `every_stored_key_is_in_the_schema` catches.
    fn unset() -> Scenario {
        Scenario {
            name: String::new(),
            description: String::new(),
            beam: Beam {
                supports: Supports::PinnedPinned,
                length: 0.0,
                flexural_rigidity: 0.0,
                mass_per_length: 0.0,
                modes: 0,
                damping_ratio: 0.0,
                accel_cutoff: 0.0,
            },
            oscillator: Oscillator {
                model: LoadModel::TwoMass,
                sprung_mass: 0.0,
                unsprung_mass: 0.0,
                stiffness: 0.0,
                damping: 0.0,
                speed_kmh: 0.0,
                acceleration: 0.0,
            },
            train: Train {
                offsets: Vec::new(),
            },
            contact: Contact {
                law: ContactLaw::Plastic,
                restitution: 0.0,
                stick_speed: 0.0,
                stiffness: 0.0,
                exponent: 0.0,
                damping: 0.0,
            },
            track: Track {
                profile: TrackProfile::None,
                amplitude: 0.0,
                wavelength: 0.0,
                position: 0.0,
                length: 0.0,
                class: TrackClass::IsoA,
                seed: 0,
                wavelength_min: 0.0,
                wavelength_max: 0.0,
                file: String::new(),
            },
            solver: Solver {
                method: SolverMethod::Auto,
                rtol: 0.0,
                atol: 0.0,
                event_tolerance: 0.0,
                max_events: 0,
                max_steps: 0,
                after_exit: 0.0,
            },
            sweep: Sweep {
                param: String::new(),
                from: 0.0,
                to: 0.0,
                steps: 0,
                spacing: Spacing::Auto,
                overlay: String::new(),
                overlay_values: Vec::new(),
            },
        }
    }
}
