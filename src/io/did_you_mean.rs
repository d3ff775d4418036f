//! "Did you mean …?" for a misspelt name: a robot, a config key, an option's value.

/// The candidate `given` most likely meant: one equal to it but for case, else the nearest by
/// edit distance where that is at most a third of `given`'s length, rounded up.
pub fn closest<'a>(given: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let candidates: Vec<&str> = candidates.into_iter().filter(|c| *c != given).collect();
    if let Some(c) = candidates.iter().find(|c| c.eq_ignore_ascii_case(given)) {
        return Some(c);
    }
    let limit = given.chars().count().div_ceil(3);
    candidates
        .into_iter()
        .map(|c| (edit_distance(&given.to_lowercase(), &c.to_lowercase()), c))
        .filter(|&(d, _)| d <= limit)
        .min_by_key(|&(d, _)| d)
        .map(|(_, c)| c)
}

/// `" (did you mean 'x'?)"` for the candidate [`closest`] finds, else nothing.
pub fn hint<'a>(given: &str, candidates: impl IntoIterator<Item = &'a str>) -> String {
    closest(given, candidates).map_or_else(String::new, |c| format!(" (did you mean '{c}'?)"))
}

/// A deserialiser's message with a [`hint`] added where it names an unknown field or variant
/// (serde's "unknown field `x`, expected one of `a`, `b`", or "expected `a` or `b`").
pub fn with_hint(message: &str) -> String {
    let Some(line) = message.lines().find(|l| l.contains("unknown field `") || l.contains("unknown variant `")) else {
        return message.to_owned();
    };
    let quoted: Vec<&str> = line.split('`').skip(1).step_by(2).collect();
    match quoted.split_first() {
        Some((given, candidates)) => format!("{}{}", message.trim_end(), hint(given, candidates.iter().copied())),
        None => message.to_owned(),
    }
}

/// Levenshtein distance (insertions, deletions and substitutions, one each).
fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut diagonal = row[0];
        row[0] = i + 1;
        for (j, &cb) in b.iter().enumerate() {
            let next = (diagonal + usize::from(ca != cb)).min(row[j] + 1).min(row[j + 1] + 1);
            diagonal = row[j + 1];
            row[j + 1] = next;
        }
    }
    row[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn case_and_small_typos_find_the_name_and_far_words_find_none() {
        let robots = ["panda", "jaco7", "jaco6", "ur5"];
        assert_eq!(closest("Panda", robots), Some("panda"));
        assert_eq!(closest("pnada", robots), Some("panda"), "a swap is two edits, within 5 / 3 rounded up");
        assert_eq!(closest("ur4", robots), Some("ur5"));
        assert_eq!(closest("kuka", robots), None);
        assert_eq!(closest("panda", robots), None, "the name itself needs no hint");
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        assert_eq!(hint("jaco", ["jaco7"]), " (did you mean 'jaco7'?)");
    }

    #[test]
    fn serde_messages_get_the_hint_of_their_unknown_name() {
        let field = "TOML parse error at line 3, column 1\n  |\n3 | lerning_rate = 0.1\n  | ^^^^^^^^^^^^\n\
                     unknown field `lerning_rate`, expected one of `n_envs`, `learning_rate`, `gamma`\n";
        assert!(with_hint(field).ends_with("`gamma` (did you mean 'learning_rate'?)"), "{}", with_hint(field));
        let variant = "unknown variant `Reach`, expected `reach` or `pose`";
        assert_eq!(with_hint(variant), format!("{variant} (did you mean 'reach'?)"));
        assert_eq!(with_hint("invalid type: string"), "invalid type: string");
    }
}
