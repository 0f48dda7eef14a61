//! "Did you mean" hints for names that refer to nothing, shared by every front end.

/// Levenshtein distance between two names, in characters.
#[must_use]
pub fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut cur = vec![i + 1; b.len() + 1];
        for (j, cb) in b.iter().enumerate() {
            let sub = prev[j] + usize::from(ca != *cb);
            cur[j + 1] = sub.min(prev[j + 1] + 1).min(cur[j] + 1);
        }
        prev = cur;
    }
    prev[b.len()]
}

/// The closest candidate within a third of the name's length (at least one edit); among equally
/// close ones the one sharing the longest prefix with the name (typos sit late in a name more
/// often than early), then the alphabetically first, so the hint does not depend on the
/// candidates' order.
#[must_use]
pub fn closest<'a>(name: &str, candidates: impl Iterator<Item = &'a str>) -> Option<&'a str> {
    let limit = (name.chars().count() / 3).max(1);
    let shared = |c: &str| name.chars().zip(c.chars()).take_while(|(a, b)| a == b).count();
    candidates
        .map(|c| (edit_distance(name, c), std::cmp::Reverse(shared(c)), c))
        .filter(|(d, _, _)| *d <= limit)
        .min()
        .map(|(_, _, c)| c)
}

/// `" (did you mean `x`?)"` for the [`closest`] candidate, or empty.
#[must_use]
pub fn suggest<'a>(name: &str, candidates: impl Iterator<Item = &'a str>) -> String {
    closest(name, candidates)
        .map(|c| format!(" (did you mean `{c}`?)"))
        .unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distances_by_hand() {
        assert_eq!(edit_distance("", ""), 0);
        assert_eq!(edit_distance("head", "haed"), 2);
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        assert_eq!(edit_distance("frameA", "frame_A"), 1);
    }

    #[test]
    fn hints() {
        assert_eq!(
            suggest("frameA", ["frame_A", "other"].into_iter()),
            " (did you mean `frame_A`?)"
        );
        assert_eq!(suggest("x", ["other"].into_iter()), "");
        // A tie goes to the alphabetically first candidate, whatever the order.
        assert_eq!(closest("ab", ["ax", "ay"].into_iter()), Some("ax"));
        assert_eq!(closest("ab", ["ay", "ax"].into_iter()), Some("ax"));
        // Equally close: the longest shared prefix first, then alphabetical.
        assert_eq!(closest("fb", ["b", "fa"].into_iter()), Some("fa"));
        assert_eq!(closest("kk", ["kr", "k"].into_iter()), Some("k"));
    }
}
