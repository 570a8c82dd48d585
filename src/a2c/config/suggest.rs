//! Did-you-mean: the valid name a user most likely meant, for the error
//! messages of keys, choices and presets.

/// `; did you mean "x"?` when a valid name is close to `typed`, else nothing.
pub(super) fn suggestion<'a>(typed: &str, valid: impl Iterator<Item = &'a str>) -> String {
    nearest(typed, valid)
        .map(|name| format!("; did you mean \"{name}\"?"))
        .unwrap_or_default()
}

/// The valid name a user most likely meant. Case and `-` are ignored (the
/// command line writes `gae-lambda`, JS habits give `gaeLambda`); a name that
/// contains what was typed wins (`lambda` → `gae_lambda`), otherwise the
/// nearest by edit distance, if that distance is small for the name's length.
fn nearest<'a>(typed: &str, valid: impl Iterator<Item = &'a str>) -> Option<&'a str> {
    let typed = typed.to_lowercase().replace('-', "_");
    let typed_len = typed.chars().count();
    let limit = (typed_len / 3).max(2);
    let mut containing = None;
    let mut closest: Option<(usize, &str)> = None;
    for name in valid {
        if containing.is_none() && typed.len() >= 3 && name.contains(typed.as_str()) {
            containing = Some(name);
        }
        // The distance is at least the difference in length; skipping names
        // too far off keeps a huge typed key from costing len × len.
        if typed_len.abs_diff(name.chars().count()) > limit {
            continue;
        }
        let d = edit_distance(&typed, name);
        if closest.is_none_or(|(best, _)| d < best) {
            closest = Some((d, name));
        }
    }
    containing.or(closest.filter(|&(d, _)| d <= limit).map(|(_, name)| name))
}

/// Optimal-string-alignment distance: insertions, deletions, substitutions
/// and swaps of neighbours each cost 1 (`gae_lamda` → `gae_lambda` is 1).
fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    let width = b.len() + 1;
    let mut d: Vec<usize> = vec![0; (a.len() + 1) * width];
    for i in 0..=a.len() {
        for j in 0..=b.len() {
            d[i * width + j] = if i == 0 || j == 0 {
                i + j
            } else {
                let cost = usize::from(a[i - 1] != b[j - 1]);
                let mut best = (d[(i - 1) * width + j] + 1)
                    .min(d[i * width + j - 1] + 1)
                    .min(d[(i - 1) * width + j - 1] + cost);
                if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                    best = best.min(d[(i - 2) * width + j - 2] + 1);
                }
                best
            };
        }
    }
    d[a.len() * width + b.len()]
}

/// `one of "a", "b", "c"`: the valid names in an error message.
pub(super) fn one_of(names: &[&str]) -> String {
    let quoted: Vec<String> = names.iter().map(|n| format!("\"{n}\"")).collect();
    format!("one of {}", quoted.join(", "))
}
