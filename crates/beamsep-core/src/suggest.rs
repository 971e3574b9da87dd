//! "Did you mean": the valid names nearest a misspelt one, for error messages (an unknown key, a choice, a preset).

/// The candidates nearest `typed` in Damerau–Levenshtein distance (a swap of two neighbours counts once), at most
/// three, all at the least distance found; none when even the nearest needs more than a third of `typed` changed
/// (at least one edit is always allowed).
pub fn nearest<'a>(typed: &str, candidates: impl IntoIterator<Item = &'a str>) -> Vec<&'a str> {
    let allowed = (typed.chars().count() / 3).max(1);
    let mut scored: Vec<(usize, &str)> = candidates
        .into_iter()
        .filter(|c| !c.is_empty() && *c != typed)
        .map(|c| (strsim::damerau_levenshtein(typed, c), c))
        .filter(|(distance, _)| *distance <= allowed)
        .collect();
    let Some(best) = scored.iter().map(|(d, _)| *d).min() else {
        return Vec::new();
    };
    scored.retain(|(d, _)| *d == best);
    scored.truncate(3);
    scored.into_iter().map(|(_, c)| c).collect()
}

/// `did you mean 'a'?` or `did you mean 'a' or 'b'?`, or None when no candidate is near.
pub fn did_you_mean<'a>(
    typed: &str,
    candidates: impl IntoIterator<Item = &'a str>,
) -> Option<String> {
    let near = nearest(typed, candidates);
    let quoted: Vec<String> = near.iter().map(|c| format!("'{c}'")).collect();
    match quoted.as_slice() {
        [] => None,
        [one] => Some(format!("did you mean {one}?")),
        [rest @ .., last] => Some(format!("did you mean {} or {last}?", rest.join(", "))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_transposition_a_missing_letter_and_a_wrong_letter_are_each_one_edit() {
        let keys = ["beam.length", "beam.modes", "beam.supports"];
        assert_eq!(nearest("beam.lenght", keys), ["beam.length"]);
        let presets = ["default", "fig03a", "fig04", "fig05", "fig06"];
        assert_eq!(nearest("fig5", presets), ["fig05"]);
        assert_eq!(
            nearest("plastik", ["plastic", "velocity-matching"]),
            ["plastic"]
        );
    }

    #[test]
    fn nothing_is_suggested_for_a_name_far_from_every_candidate() {
        assert_eq!(did_you_mean("zzz", ["plastic", "bilateral"]), None);
        assert_eq!(nearest("beam.length", ["beam.length"]), Vec::<&str>::new());
    }

    #[test]
    fn ties_are_all_offered() {
        assert_eq!(
            did_you_mean("fig0", ["fig04", "fig05", "default"]).as_deref(),
            Some("did you mean 'fig04' or 'fig05'?")
        );
    }
}
