//! How keys, values and the layers of a sweep are named on legends and axes, for every place that shows them (the
//! figures; the explorer's map is to use it too).

use beamsep_core::scenario::{Scenario, SetValue};

use crate::tui::form::{self, FieldKind, Unit};

/// A number with up to three significant figures and no trailing zeros: 1.33, 0.75, 200000, 2.5.
pub fn short_number(value: f64) -> String {
    if value == 0.0 || !value.is_finite() {
        return format!("{value}");
    }
    let magnitude = value.abs().log10().floor() as i32;
    let decimals = (2 - magnitude).clamp(0, 12) as usize;
    let text = format!("{value:.decimals$}");
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        text
    }
}

/// A key's label and unit as an axis title: "speed (km/h)", "m_u/m_s".
pub fn axis_title(key: &str, unit: &str) -> String {
    let label = form::label_of(key);
    if unit.is_empty() {
        label.to_string()
    } else {
        format!("{label} ({unit})")
    }
}

/// The label of each layer of the scenario's sweep: an overlay value named by its field and unit
/// ("stiffness k 200000 N/m", "m_u/m_s 1.33"), a text value as it is ("plastic"), or the scenario's law when there is
/// no overlay.
pub fn layer_labels(scenario: &Scenario) -> Vec<String> {
    let sweep = &scenario.sweep;
    if sweep.overlay.is_empty() {
        return vec![scenario.contact.law.name().to_string()];
    }
    let field = form::field_of(&sweep.overlay).filter(|f| matches!(f.kind, FieldKind::Number));
    sweep
        .overlay_values
        .iter()
        .map(|value| match (field, value) {
            (Some(f), SetValue::Number(x)) => match f.unit {
                Unit::Fixed(unit) if !unit.is_empty() => {
                    format!("{} {} {unit}", f.label, short_number(*x))
                }
                _ => format!("{} {}", f.label, short_number(*x)),
            },
            _ => value.to_string(),
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_short() {
        assert_eq!(short_number(1.0 / 0.75), "1.33");
        assert_eq!(short_number(0.75), "0.75");
        assert_eq!(short_number(2.5), "2.5");
        assert_eq!(short_number(200000.0), "200000");
        assert_eq!(short_number(-0.0123456), "-0.0123");
    }

    #[test]
    fn layers_are_named_by_field_and_unit() {
        let mut scenario = Scenario::default();
        scenario
            .set("sweep.overlay", "oscillator.stiffness")
            .unwrap();
        scenario
            .set("sweep.overlay_values", "10000, 200000")
            .unwrap();
        assert_eq!(
            layer_labels(&scenario),
            ["stiffness k 10000 N/m", "stiffness k 200000 N/m"]
        );
        scenario.set("sweep.overlay", "").unwrap();
        assert_eq!(layer_labels(&scenario), [scenario.contact.law.name()]);
    }
}
