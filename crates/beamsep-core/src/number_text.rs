//! Numbers written as data: the shortest text that reads back to the same value, as presets, the key table and range
//! messages write them (what a person would type).

/// A number as short as it reads back exactly: plain between 0.001 and 10⁷, with an exponent outside.
pub fn format_number(x: f64) -> String {
    if x == 0.0 || (1e-3..1e7).contains(&x.abs()) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}
