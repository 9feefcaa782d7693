//! "Did you mean ...?": the closest candidate by edit distance, for misspelt keywords,
//! directions, units and enum words.

/// The candidate closest to `word` (optimal string alignment distance: insertions,
/// deletions, substitutions and adjacent transpositions), if it is close enough to be a
/// plausible typo: at most one edit per three characters, and at least one. Ties go to the
/// earlier candidate, so the answer is deterministic.
pub fn suggest<'a>(word: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let limit = word.chars().count().div_ceil(3).max(1);
    let mut best: Option<(usize, &str)> = None;
    for candidate in candidates {
        if candidate == word {
            continue;
        }
        // The distance is at least the difference in length: skip hopeless candidates
        // without the dynamic programme (byte lengths are character counts for ASCII).
        if word.is_ascii() && candidate.is_ascii() && word.len().abs_diff(candidate.len()) > limit {
            continue;
        }
        let d = distance(word, candidate);
        let better = match best {
            Some((b, _)) => d < b,
            None => true,
        };
        if d <= limit && better {
            best = Some((d, candidate));
        }
    }
    best.map(|(_, c)| c)
}

fn distance(a: &str, b: &str) -> usize {
    // Short ASCII words (every keyword, unit and direction) on the stack: this runs on the
    // happy path too (the unit-typo check after every number), so it must not allocate.
    const SHORT: usize = 24;
    if a.is_ascii() && b.is_ascii() && a.len() < SHORT && b.len() < SHORT {
        return osa(a.as_bytes(), b.as_bytes(), &mut [[0; SHORT]; 3]);
    }
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    let mut rows = vec![vec![0usize; b.len() + 1]; 3];
    let [prev2, prev, row] = rows.as_mut_slice() else {
        unreachable!("three rows")
    };
    osa_rows(&a, &b, prev2, prev, row)
}

/// The optimal string alignment distance of two short byte strings, rows on the stack.
fn osa(a: &[u8], b: &[u8], rows: &mut [[usize; 24]; 3]) -> usize {
    let [prev2, prev, row] = rows;
    osa_rows(
        a,
        b,
        &mut prev2[..=b.len()],
        &mut prev[..=b.len()],
        &mut row[..=b.len()],
    )
}

/// The dynamic programme over three rolling rows (i-2, i-1 and i), each `b.len() + 1` long.
fn osa_rows<'r, T: PartialEq>(
    a: &[T],
    b: &[T],
    mut prev2: &'r mut [usize],
    mut prev: &'r mut [usize],
    mut row: &'r mut [usize],
) -> usize {
    for (j, p) in prev.iter_mut().enumerate() {
        *p = j;
    }
    for i in 1..=a.len() {
        row[0] = i;
        for j in 1..=b.len() {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            let mut d = (prev[j] + 1).min(row[j - 1] + 1).min(prev[j - 1] + cost);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                d = d.min(prev2[j - 2] + 1);
            }
            row[j] = d;
        }
        std::mem::swap(&mut prev2, &mut prev);
        std::mem::swap(&mut prev, &mut row);
    }
    prev[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn close_words_are_suggested_and_far_ones_are_not() {
        let tasks = ["grasp", "ptg11", "ptg12", "ptg13", "ptg3", "release"];
        assert_eq!(suggest("ptf3", tasks), Some("ptg3"));
        assert_eq!(suggest("pgt13", tasks), Some("ptg13"));
        assert_eq!(suggest("ptg1", tasks), Some("ptg11"));
        assert_eq!(suggest("relaese", tasks), Some("release"));
        assert_eq!(suggest("grab", tasks), Some("grasp"));
        assert_eq!(suggest("banana", tasks), None);
        assert_eq!(suggest("km", ["m", "cm", "mm"]), Some("m"));
        assert_eq!(suggest("at", ["m", "cm", "mm"]), None);
        assert_eq!(distance("rigth", "right"), 1);
        // The allocating path (non-ASCII or long words) gives the same distances.
        assert_eq!(distance("rigthé", "righté"), 1);
        let long = "a_very_long_surface_name_indeed";
        assert_eq!(distance(long, &long.replace("surface", "surfcae")), 1);
        assert_eq!(distance("", "abc"), 3);
    }
}
