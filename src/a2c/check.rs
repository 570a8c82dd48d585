//! Checking a config as a form does: every wrong field at once, each error
//! keyed by the field it is about.
use super::config::{Config, PRESET_KEY};
use serde_json::{Map, Value};

/// What [`check_config`] finds.
#[derive(Clone, Debug, PartialEq)]
pub struct Checked {
    /// The normalised config, when there is no error.
    pub config: Option<Config>,
    /// `(field, message)` for each wrong field; the field is `""` for an
    /// error about no single field.
    pub errors: Vec<(String, String)>,
}

/// The preset, then each given field by itself (so every wrong field is
/// reported at once, and none for a rule another given field satisfies),
/// then the whole config for the rules that tie fields together. A rule's
/// error goes to the given field which, set back to its preset's value,
/// makes the config valid (the first such in the order of
/// [`super::config::fields`]), or to `""` when no single field does.
pub fn check_config(given: &Value) -> Checked {
    let Some(settings) = given.as_object() else {
        return whole(given, || "");
    };
    let mut errors = Vec::new();
    if let Some(preset) = settings.get(PRESET_KEY) {
        let alone = Map::from_iter([(PRESET_KEY.to_string(), preset.clone())]);
        if let Err(e) = Config::from_json_value(&Value::Object(alone)) {
            errors.push((PRESET_KEY.to_string(), e.0));
        }
    }
    for (key, value) in settings.iter().filter(|(key, _)| *key != PRESET_KEY) {
        if let Err(e) = Config::check_key(key, value) {
            errors.push((key.clone(), e.0));
        }
    }
    if !errors.is_empty() {
        return Checked { config: None, errors };
    }
    whole(given, || rule_field(settings))
}

/// The whole config checked; an error goes to the field `field_of` finds.
fn whole(given: &Value, field_of: impl FnOnce() -> &'static str) -> Checked {
    match Config::from_json_value(given) {
        Ok(config) => Checked { config: Some(config), errors: Vec::new() },
        Err(e) => Checked { config: None, errors: vec![(field_of().to_string(), e.0)] },
    }
}

/// The first field, in the fields' order, whose removal from `settings`
/// (so it takes its preset's value) leaves a valid config; `""` if none does.
fn rule_field(settings: &Map<String, Value>) -> &'static str {
    let valid_without = |name: &str| {
        let mut rest = settings.clone();
        rest.remove(name).is_some() && Config::from_json_value(&Value::Object(rest)).is_ok()
    };
    super::config::fields().iter().map(|f| f.name).find(|name| valid_without(name)).unwrap_or("")
}
