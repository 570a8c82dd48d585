//! The measured outcomes that the page's and the README's words cite, as
//! `make bench` last wrote them to `bench/claims.json`: each bench binary
//! writes its own section, and a text names a claim as `{section.name}`, so
//! no outcome is typed by hand. A text is filled when it is shown.
use serde_json::{Map, Value};
use std::sync::OnceLock;

/// The table as the build found it.
const CLAIMS_JSON: &str = include_str!("../bench/claims.json");

/// Every claim by its full name, `section.name`.
pub fn claims() -> &'static Map<String, Value> {
    static CLAIMS: OnceLock<Map<String, Value>> = OnceLock::new();
    CLAIMS.get_or_init(|| {
        let table: Map<String, Value> = serde_json::from_str(CLAIMS_JSON).expect("bench/claims.json is an object (tests/all/claims.rs)");
        flatten(&table)
    })
}

/// The table's sections `{section: {name: value}}` as one map of `section.name`.
pub fn flatten(table: &Map<String, Value>) -> Map<String, Value> {
    let mut flat = Map::new();
    for (section, entries) in table {
        for (name, value) in entries.as_object().into_iter().flatten() {
            flat.insert(format!("{section}.{name}"), value.clone());
        }
    }
    flat
}

/// The page's copy of the table, as www/src/figure/claims.js holds it: each
/// claim's [`claim_text`] by its full name, so the page fills its texts with
/// the words the learner would.
pub fn page_module(table: &Map<String, Value>) -> String {
    let texts: Map<String, Value> =
        flatten(table).into_iter().filter_map(|(name, value)| Some((name, claim_text(value.as_f64()?).into()))).collect();
    let json = serde_json::to_string_pretty(&Value::Object(texts)).expect("strings serialise");
    format!(
        "// Written by `make bench` from bench/claims.json (src/claims.rs): the measured\n\
         // outcomes the page's texts cite as {{section.name}}, as the texts read them.\n\
         export const CLAIMS = {json};\n"
    )
}

/// How a claim reads in a text, to about three significant digits: a whole
/// number, or any from 100 up, with thousands separators (45,384), one from 10
/// with one decimal (15.3), a smaller one with two (0.83).
pub fn claim_text(value: f64) -> String {
    if value.fract() == 0.0 || value.abs() >= 100.0 {
        crate::bench::thousands(value)
    } else if value.abs() >= 10.0 {
        format!("{value:.1}")
    } else {
        format!("{value:.2}")
    }
}

/// `text` with each `{section.name}` replaced by that claim's [`claim_text`];
/// a name the table lacks is left as it is, for [`unknown_claims`] to report.
pub fn fill(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut from = 0;
    for (span, name) in placeholders(text) {
        out.push_str(&text[from..span.start]);
        match claims().get(name).and_then(Value::as_f64) {
            Some(value) => out.push_str(&claim_text(value)),
            None => out.push_str(&text[span.clone()]),
        }
        from = span.end;
    }
    out.push_str(&text[from..]);
    out
}

/// Every string inside `value` [`fill`]ed.
pub fn fill_json(value: &mut Value) {
    match value {
        Value::String(text) => *text = fill(text),
        Value::Array(items) => items.iter_mut().for_each(fill_json),
        Value::Object(entries) => entries.values_mut().for_each(fill_json),
        _ => {}
    }
}

/// The `{section.name}` placeholders in `text` that name no claim.
pub fn unknown_claims(text: &str) -> Vec<String> {
    placeholders(text).filter(|(_, name)| claims().get(*name).and_then(Value::as_f64).is_none()).map(|(_, name)| name.to_string()).collect()
}

/// Each `{section.name}` in `text`: where it stands, braces included, and the name.
fn placeholders(text: &str) -> impl Iterator<Item = (std::ops::Range<usize>, &str)> {
    let mut from = 0;
    std::iter::from_fn(move || {
        while let Some(open) = text[from..].find('{').map(|i| from + i) {
            from = open + 1;
            if let Some(close) = text[from..].find('}').map(|i| from + i).filter(|&close| is_name(&text[from..close])) {
                from = close + 1;
                return Some((open..close + 1, &text[open + 1..close]));
            }
        }
        None
    })
}

/// A claim's name: a section and a name, of lower-case letters, digits, `_` and `-`.
fn is_name(name: &str) -> bool {
    let ok = |part: &str| !part.is_empty() && part.chars().all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_' || c == '-');
    name.split_once('.').is_some_and(|(section, rest)| ok(section) && rest.split('.').all(ok))
}
