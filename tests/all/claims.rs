//! The texts that cite outcomes (the presets' notes, the README's presets)
//! cite only what `make bench` measured: every number in them is a claim of
//! bench/claims.json, a value of some preset's config, a criterion that
//! bench/failure_modes.md states, or one of CartPole's definitions below.
use a2c_playground::a2c::config::presets_json;
use a2c_playground::claims::{claim_text, claims, fill, fill_json, flatten, page_module, unknown_claims};
use serde_json::{Map, Value};

/// Numbers that define the task rather than measure it.
const DEFINITIONS: &[(f64, &str)] = &[
    (500.0, "CartPole-v1's time limit, in steps"),
    (475.0, "CartPole-v1's solved threshold"),
    (100.0, "the solve test's window, in episodes"),
    (2.0, "the two actions (ln 2)"),
    (0.69, "ln 2, the entropy of a coin flip"),
    (1.0, "a probability's or a cosine's bound"),
    (0.0, "zero"),
    (3.0, "the tutorial's numbering of its failure modes"),
];

const README: &str = include_str!("../../README.md");
const FAILURE_MODES: &str = include_str!("../../bench/failure_modes.md");
const CLAIMS_JSON: &str = include_str!("../../bench/claims.json");
const PAGE_CLAIMS: &str = include_str!("../../www/src/figure/claims.js");

/// Every number written in `text`, with the words around it: digits with
/// thousands commas, decimals and exponents (`45,384`, `0.83`, `2.5e-3`),
/// but not the digits of a name (`c1`, `L_π`, `mean100`).
fn numbers(text: &str) -> Vec<(f64, String)> {
    let chars: Vec<char> = text.chars().collect();
    let mut found = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        let named = i > 0 && (chars[i - 1].is_alphanumeric() || chars[i - 1] == '_');
        if !chars[i].is_ascii_digit() || named {
            i += 1;
            continue;
        }
        let start = i;
        let mut digits = String::new();
        while i < chars.len() {
            let c = chars[i];
            let next_digit = chars.get(i + 1).is_some_and(char::is_ascii_digit);
            if c.is_ascii_digit() {
                digits.push(c);
            } else if c == ',' && (1..=3).all(|k| chars.get(i + k).is_some_and(char::is_ascii_digit)) && chars.get(i + 4).is_none_or(|c| !c.is_ascii_digit()) {
                // A thousands comma: exactly three digits follow.
            } else if c == '.' && next_digit {
                digits.push(c);
            } else if c == 'e' && (next_digit || (chars.get(i + 1) == Some(&'-') && chars.get(i + 2).is_some_and(char::is_ascii_digit))) {
                digits.push('e');
                if chars[i + 1] == '-' {
                    digits.push('-');
                    i += 1;
                }
            } else {
                break;
            }
            i += 1;
        }
        // 40k is 40,000; 90th is a word.
        let thousand = if chars.get(i) == Some(&'k') && chars.get(i + 1).is_none_or(|c| !c.is_alphanumeric()) { 1000.0 } else { 1.0 };
        if thousand == 1.0 && chars.get(i).is_some_and(|c| c.is_alphabetic()) {
            continue;
        }
        let context: String = chars[start.saturating_sub(30)..(i + 30).min(chars.len())].iter().collect();
        if let Ok(value) = digits.parse::<f64>() {
            found.push((value * thousand, context));
        }
    }
    found
}

fn config_values(value: &Value, out: &mut Vec<f64>) {
    match value {
        Value::Number(n) => out.extend(n.as_f64()),
        Value::Array(items) => items.iter().for_each(|v| config_values(v, out)),
        Value::Object(entries) => entries.values().for_each(|v| config_values(v, out)),
        _ => {}
    }
}

/// What a text may cite: the claims as the texts show them, every preset's
/// config values, the criteria bench/failure_modes.md states, the definitions.
fn citable() -> Vec<f64> {
    let mut ok: Vec<f64> = claims().values().filter_map(Value::as_f64).filter_map(|v| claim_text(v).replace(',', "").parse().ok()).collect();
    for preset in presets_json().unwrap().as_array().unwrap() {
        config_values(&preset["config"], &mut ok);
    }
    for line in FAILURE_MODES.lines().filter(|l| l.starts_with("Criterion:")) {
        ok.extend(numbers(line).into_iter().map(|(v, _)| v));
    }
    ok.extend(DEFINITIONS.iter().map(|&(v, _)| v));
    ok
}

fn uncited(text: &str, ok: &[f64]) -> Vec<String> {
    let near = |a: f64, b: f64| (a - b).abs() <= 1e-9 * a.abs().max(b.abs());
    numbers(text).into_iter().filter(|(v, _)| !ok.iter().any(|&o| near(*v, o.abs()))).map(|(v, context)| format!("{v} in \"…{context}…\"")).collect()
}

#[test]
fn the_claims_table_is_sections_of_numbers_and_the_page_has_its_copy() {
    let table: Map<String, Value> = serde_json::from_str(CLAIMS_JSON).expect("bench/claims.json is a JSON object");
    for (section, entries) in &table {
        let entries = entries.as_object().unwrap_or_else(|| panic!("section {section} is an object of claims"));
        assert!(entries.values().all(Value::is_number), "section {section}: every claim is a number");
    }
    assert_eq!(flatten(&table).len(), claims().len());
    assert_eq!(PAGE_CLAIMS, page_module(&table), "www/src/figure/claims.js is bench/claims.json's copy: run make bench");
}

#[test]
fn a_claim_fills_its_placeholder_and_an_unknown_one_is_named() {
    let (name, value) = claims().iter().next().expect("make bench has written claims");
    let text = format!("a {{{name}}} and {{learning.no_such_claim}}, {{not a claim}}");
    assert_eq!(fill(&text), format!("a {} and {{learning.no_such_claim}}, {{not a claim}}", claim_text(value.as_f64().unwrap())));
    assert_eq!(unknown_claims(&text), ["learning.no_such_claim"]);
    assert_eq!(claim_text(45384.0), "45,384");
    assert_eq!(claim_text(-1200.0), "-1,200");
    assert_eq!(claim_text(0.834), "0.83");
    assert_eq!(claim_text(15.26), "15.3");
    assert_eq!(claim_text(683.4), "683");
    assert_eq!(claim_text(-0.555), "-0.56");
}

#[test]
fn the_numbers_finder_reads_the_ways_texts_write_numbers() {
    let got: Vec<f64> = numbers("c1 0.25, 45,384 steps, lr 2.5e-3, 64×64 tanh, seeds 0–9, L_π, 1,2 and 40k, the 90th.").into_iter().map(|(v, _)| v).collect();
    assert_eq!(got, [0.25, 45384.0, 2.5e-3, 64.0, 64.0, 0.0, 9.0, 1.0, 2.0, 40000.0]);
}

#[test]
fn every_number_in_the_presets_notes_is_a_claim_a_config_value_or_a_criterion() {
    let mut notes = presets_json().unwrap();
    let raw = notes.to_string();
    assert_eq!(unknown_claims(&raw), Vec::<String>::new(), "placeholders that name no claim");
    fill_json(&mut notes);
    let ok = citable();
    let mut bad = Vec::new();
    for preset in notes.as_array().unwrap() {
        let mut texts = vec![&preset["title"], &preset["summary"]];
        if let Some(lesson) = preset["lesson"].as_object() {
            texts.extend(["symptom", "cause", "remedy", "remedy_shows"].map(|k| &lesson[k]));
        }
        for text in texts.into_iter().filter_map(Value::as_str) {
            bad.extend(uncited(text, &ok).into_iter().map(|b| format!("{}: {b}", preset["name"])));
        }
    }
    assert!(bad.is_empty(), "numbers no table gives:\n{}", bad.join("\n"));
}

#[test]
fn every_number_in_the_readmes_outcomes_is_a_claim_a_config_value_or_a_criterion() {
    // The README's sentences that state outcomes: the presets table, the
    // lessons' criteria, the tutorial's settings against its promise, and
    // the learning benchmark's table.
    let starts = ["| preset | what it is", "The failure-mode presets come with a note", "- **The tutorial's own settings", "| learning, seeds"];
    let ok = citable();
    let mut bad = Vec::new();
    for start in starts {
        let at = README.find(start).unwrap_or_else(|| panic!("the README has \"{start}\""));
        let block = &README[at..];
        let end = block[1..].find("\n\n").into_iter().chain(block[1..].find("\n- ")).min().map_or(block.len(), |e| e + 1);
        bad.extend(uncited(&block[..end], &ok));
    }
    assert!(bad.is_empty(), "numbers no table gives:\n{}", bad.join("\n"));
}
