//! Reading the command line's `--key value` flags as config values.
use serde_json::Value;

/// A command-line flag's text as a config value: a number, boolean or
/// `null` where it reads as one, else a string (`--optimizer rmsprop`).
pub fn flag_value(text: &str) -> Value {
    serde_json::from_str::<Value>(text)
        .ok()
        .filter(|v| v.is_number() || v.is_boolean() || v.is_null())
        .unwrap_or_else(|| Value::String(text.to_string()))
}
