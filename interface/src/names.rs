//! Names a user typed that a model lacks: the "did you mean" hint for a likely typo and the
//! one message for an unknown name, shared by the model-file loader (`model_spec`), the
//! command line, the runtime's lookups by name and the parameters of generated modules.

/// The closest of `candidates` to `word`, if it is close enough to be a likely typo.
pub fn closest<'a>(word: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let mut best: Option<(usize, &str)> = None;
    for candidate in candidates {
        let distance = edit_distance(word, candidate);
        let limit = (word.chars().count().max(candidate.chars().count()) / 3).max(1);
        if distance <= limit && best.is_none_or(|(d, _)| distance < d) {
            best = Some((distance, candidate));
        }
    }
    best.map(|(_, candidate)| candidate)
}

/// Levenshtein distance over characters (case-insensitive), for "did you mean" hints.
fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.to_lowercase().chars().collect();
    let b: Vec<char> = b.to_lowercase().chars().collect();
    let mut previous: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.iter().enumerate() {
        let mut current = vec![i + 1];
        for (j, cb) in b.iter().enumerate() {
            let substitution = previous[j] + usize::from(ca != cb);
            current.push(substitution.min(previous[j + 1] + 1).min(current[j] + 1));
        }
        previous = current;
    }
    previous[b.len()]
}

/// "did you mean `x`?" for the closest candidate, if any.
fn did_you_mean<'a>(word: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<String> {
    closest(word, candidates).map(|c| format!("did you mean `{c}`?"))
}

/// The start of a hint for a name that is not among `candidates`: "did you mean `x`? " when
/// one is close, else nothing, so that the list of the known names can follow.
pub fn suggestion<'a>(word: &str, candidates: impl IntoIterator<Item = &'a str>) -> String {
    did_you_mean(word, candidates).map(|s| format!("{s} ")).unwrap_or_default()
}

/// "`name` is not a `kind` of this model; did you mean `x`? the `kind`s are: a, b": the
/// message for a name given outside a model file (a flag, a scenario) that the model lacks.
pub fn unknown_name(name: &str, kind: &str, known: &[&str]) -> String {
    let plural = format!("{kind}s");
    let article = if kind.starts_with(['a', 'e', 'i', 'o', 'u']) { "an" } else { "a" };
    format!(
        "`{name}` is not {article} {kind} of this model; {}{}",
        suggestion(name, known.iter().copied()),
        known_names(&plural, known, &format!("it has no {plural}"))
    )
}

/// "the `what` are: a, b" or, with none, `none`.
pub fn known_names(what: &str, names: &[&str], none: &str) -> String {
    if names.is_empty() {
        none.to_string()
    } else {
        format!("the {what} are: {}", names.join(", "))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn typo_suggestions_are_close_and_only_close() {
        assert_eq!(closest("inertai", ["mass", "inertia", "com"]), Some("inertia"));
        assert_eq!(closest("colour", ["mass", "inertia"]), None);
    }

    #[test]
    fn the_unknown_name_message_suggests_and_lists() {
        assert_eq!(
            unknown_name("phi4", "coordinate", &["phi1", "phi2"]),
            "`phi4` is not a coordinate of this model; did you mean `phi1`? the coordinates \
             are: phi1, phi2"
        );
        assert_eq!(
            unknown_name("x", "spring", &[]),
            "`x` is not a spring of this model; it has no springs"
        );
    }
}
