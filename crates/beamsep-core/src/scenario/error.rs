//! What can be wrong with a scenario, and where in a preset's text it stands.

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
    /// `known` is the comma-separated list of the keys allowed there.
    #[error("unknown key '{key}'{}", unknown_key_hint(.key, .known))]
    UnknownKey { key: String, known: String },
    /// A key that exists but cannot be swept (a choice, a count such as the seed); `sweepable` lists those that can.
    #[error(
        "{key} cannot be swept: it is not one of the numeric keys a sweep varies; sweepable keys: {sweepable}"
    )]
    NotSweepable { key: String, sweepable: String },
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
    /// A rule between keys is broken: every key involved, with its value (the first is the one the rule is about).
    #[error("{}: {reason}", settings(.keys, .values))]
    Conflict {
        keys: Vec<String>,
        values: Vec<String>,
        reason: String,
    },
}

/// The keys a list holds beyond which only the nearest are named, not all.
const LIST_AT_MOST: usize = 12;

/// `; did you mean 'beam.length'?` when a known key is near; the known keys as well when they are few, or when none
/// is near (so the message always says what is allowed).
fn unknown_key_hint(key: &str, known: &str) -> String {
    let names: Vec<&str> = known.split(", ").filter(|n| !n.is_empty()).collect();
    match crate::suggest::did_you_mean(key, names.iter().copied()) {
        Some(hint) if names.len() > LIST_AT_MOST => format!("; {hint}"),
        Some(hint) => format!("; {hint} known keys: {known}"),
        None => format!("; known keys: {known}"),
    }
}

/// `a = 1 with b = x and c = y`.
fn settings(keys: &[String], values: &[String]) -> String {
    let mut text = String::new();
    for (i, (key, value)) in keys.iter().zip(values).enumerate() {
        let joint = match i {
            0 => "",
            1 => " with ",
            _ => " and ",
        };
        text.push_str(&format!("{joint}{key} = {value}"));
    }
    text
}

impl ScenarioError {
    /// A TOML reading error of `text`, at the line and column it points to (1:1 when it has none), with `message`.
    pub fn syntax(
        text: &str,
        origin: &str,
        error: &toml::de::Error,
        message: String,
    ) -> ScenarioError {
        ScenarioError::syntax_at(
            text,
            origin,
            error.span().map_or(0, |span| span.start),
            message,
        )
    }

    /// A reading error of `text` at its byte `offset`, with `message`.
    pub(crate) fn syntax_at(
        text: &str,
        origin: &str,
        offset: usize,
        message: String,
    ) -> ScenarioError {
        let (line, column) = line_column(text, offset);
        ScenarioError::Syntax {
            origin: origin.into(),
            line,
            column,
            message,
        }
    }

    /// `value` is text, written as the user gave it ([`crate::present::number::as_given`] for a number).
    pub(crate) fn range(field: &str, value: impl Into<String>, allowed: impl Into<String>) -> Self {
        ScenarioError::OutOfRange {
            field: field.into(),
            value: value.into(),
            allowed: allowed.into(),
        }
    }

    /// The error for a key that cannot be swept, listing those that can: an unknown key with the nearest known one,
    /// a key that exists (`beam.supports`) said to be one that is not swept.
    pub fn not_sweepable(key: &str) -> Self {
        let sweepable = crate::schema::sweepable()
            .map(|k| k.key)
            .collect::<Vec<_>>()
            .join(", ");
        match crate::schema::find(key) {
            Some(_) => ScenarioError::NotSweepable {
                key: key.into(),
                sweepable,
            },
            None => ScenarioError::UnknownKey {
                key: key.into(),
                known: sweepable,
            },
        }
    }

    /// A broken rule between the keys of `settings` (key, value), the first being the one the rule is about.
    pub(crate) fn conflict(settings: &[(&str, String)], reason: impl Into<String>) -> Self {
        ScenarioError::Conflict {
            keys: settings.iter().map(|(k, _)| k.to_string()).collect(),
            values: settings.iter().map(|(_, v)| v.clone()).collect(),
            reason: reason.into(),
        }
    }

    /// The dotted key the error is about, where there is one (the explorer marks that field); for a rule between
    /// keys, the first of [`ScenarioError::fields`].
    pub fn field(&self) -> Option<&str> {
        self.fields().into_iter().next()
    }

    /// Every dotted key the error involves: one for a bad value, all of them for a rule between keys.
    pub fn fields(&self) -> Vec<&str> {
        match self {
            ScenarioError::UnknownKey { key, .. }
            | ScenarioError::NotSweepable { key, .. }
            | ScenarioError::BadValue { key, .. } => {
                vec![key]
            }
            ScenarioError::OutOfRange { field, .. } => vec![field],
            ScenarioError::Conflict { keys, .. } => keys.iter().map(String::as_str).collect(),
            ScenarioError::InFile { inner, .. } => inner.fields(),
            ScenarioError::Syntax { .. } | ScenarioError::Read { .. } => Vec::new(),
        }
    }

    /// What is allowed, without the key and value (the explorer shows it beside the field `key`); an error about
    /// other keys is said whole.
    pub fn reason_for(&self, key: &str) -> String {
        match self {
            ScenarioError::BadValue { key: k, reason, .. } if k == key => reason.clone(),
            ScenarioError::OutOfRange { field, allowed, .. } if field == key => allowed.clone(),
            ScenarioError::Conflict {
                keys,
                values,
                reason,
            } if keys.first().is_some_and(|k| k == key) => {
                let others: Vec<String> = keys[1..]
                    .iter()
                    .zip(&values[1..])
                    .map(|(k, v)| format!("{k} = {v}"))
                    .collect();
                format!("{reason} (with {})", others.join(" and "))
            }
            other => other.to_string(),
        }
    }
}

/// Line and column of `section.key = …` in a preset's text: the first line assigning `key` after the `[section]`
/// header (or before any header for a top-level key).
pub fn locate_key(text: &str, dotted: &str) -> Option<(usize, usize)> {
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
