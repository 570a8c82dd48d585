//! JSON to settings and back, one path for [`Config`] and [`NetworkConfig`]:
//! start from a base, check every given key against its field, overlay it,
//! and validate the whole. Hyperparameters are kept as `f64`, exactly as
//! JSON gives them (and as PyTorch's Python floats are); the learner rounds
//! them to `f32` where it computes in `f32`, so a value must stay in range
//! after that rounding too.
use serde_json::{Map, Value};

use super::fields::{Config, NetworkConfig, Table};
use super::names::Named;
use super::presets::{unknown_preset, PRESET_KEY};
use super::suggest::suggestion;
use crate::env::MAX_EPISODE_STEPS;
use crate::error::{Error, Result};

/// n_envs × n_steps transitions are one batch; beyond this the activations of
/// a 1024-wide network would not fit in wasm's memory.
pub const MAX_BATCH: usize = 16_384;

/// In the mc modes an update learns from one whole episode per env, up to
/// the time limit each: n_envs × 500 transitions must fit in [`MAX_BATCH`].
pub const MAX_EPISODE_BATCH: usize = MAX_EPISODE_STEPS as usize;

/// What parsing a struct of settings needs beyond its fields.
trait Settings: Table {
    /// What error messages call an object of these settings.
    const WHAT: &'static str;
    /// The key that names the base instead of setting a field.
    const BASE_KEY: Option<&'static str> = None;
    /// The settings the given keys override.
    fn base(given: &Map<String, Value>) -> Result<Self>;
    /// The error for a key that is none of [`Table::FIELDS`].
    fn unknown_key(key: &str) -> Error;
    /// Checks the settings that constrain each other.
    fn check_together(&self) -> Result<()> {
        Ok(())
    }
}

impl Settings for Config {
    const WHAT: &'static str = "config";
    const BASE_KEY: Option<&'static str> = Some(PRESET_KEY);

    /// The preset `preset` names, or the tutorial's defaults.
    fn base(given: &Map<String, Value>) -> Result<Config> {
        match given.get(PRESET_KEY) {
            None => Ok(Config::default()),
            Some(Value::String(name)) => Config::preset(name),
            Some(other) => Err(unknown_preset(other)),
        }
    }

    fn unknown_key(key: &str) -> Error {
        let keys = Config::FIELDS.iter().map(|f| f.name).chain([PRESET_KEY]);
        unknown_key(key, keys, "")
    }

    fn check_together(&self) -> Result<()> {
        if self.a3c_workers > 0 && self.critic_updates > 1 {
            return Err(Error::new(format!(
                "critic_updates must be 1 when a3c_workers > 0 (each simulated worker sends one gradient), got {}",
                self.critic_updates
            )));
        }
        if self.advantage.whole_episodes() {
            let batch = self.n_envs.saturating_mul(MAX_EPISODE_BATCH);
            if batch > MAX_BATCH {
                return Err(Error::new(format!(
                    "n_envs must be at most {} when advantage is \"{}\": an update learns from one whole episode per env, up to {MAX_EPISODE_BATCH} steps each, and n_envs × {MAX_EPISODE_BATCH} must be at most {MAX_BATCH}, got {} × {MAX_EPISODE_BATCH} = {batch}",
                    MAX_BATCH / MAX_EPISODE_BATCH,
                    self.advantage.name(),
                    self.n_envs
                )));
            }
            return Ok(());
        }
        let batch = self.n_envs.saturating_mul(self.n_steps);
        if batch > MAX_BATCH {
            return Err(Error::new(format!(
                "n_envs × n_steps (the batch of one update) must be at most {MAX_BATCH}, got {} × {} = {batch}",
                self.n_envs, self.n_steps
            )));
        }
        Ok(())
    }
}

impl Settings for NetworkConfig {
    const WHAT: &'static str = "network config";

    /// Keys left out take the tutorial's values.
    fn base(_: &Map<String, Value>) -> Result<NetworkConfig> {
        Ok(NetworkConfig::default())
    }

    /// Trainer keys are named as such, so a `Network` never silently ignores
    /// a setting and the user learns where it belongs.
    fn unknown_key(key: &str) -> Error {
        let network_keys = || NetworkConfig::FIELDS.iter().map(|f| f.name);
        if key == PRESET_KEY || Config::FIELDS.iter().any(|f| f.name == key) {
            Error::new(format!(
                "config key \"{key}\" belongs to the trainer; a network accepts only {}",
                network_keys().collect::<Vec<_>>().join(", ")
            ))
        } else {
            unknown_key(key, network_keys(), " network")
        }
    }
}

fn from_json_value<T: Settings>(value: &Value) -> Result<T> {
    let given = value.as_object().ok_or_else(|| {
        Error::new(format!(
            "{} must be an object of settings like {{\"lr\": 0.001}}, got {value}",
            T::WHAT
        ))
    })?;
    let mut settings = T::base(given)?;
    for (key, value) in given
        .iter()
        .filter(|(key, _)| Some(key.as_str()) != T::BASE_KEY)
    {
        overlay(&mut settings, key, value)?;
    }
    validate(&settings)?;
    Ok(settings)
}

/// Sets one given key: it must be a field, and the value of its kind.
fn overlay<T: Settings>(settings: &mut T, key: &str, value: &Value) -> Result<()> {
    let field = T::FIELDS.iter().find(|f| f.name == key);
    let field = field.ok_or_else(|| T::unknown_key(key))?;
    let checked = field.kind.check(field.name, value)?;
    settings.set(field.name, &checked).ok_or_else(|| {
        Error::new(format!("{}: {} cannot hold {checked}", T::WHAT, field.name))
    })?;
    Ok(())
}

/// One key checked by itself, as [`from_json_value`] checks it, but not the
/// rules that tie it to other keys: whether it is wrong does not depend on
/// what else is given.
fn check_key<T: Settings>(key: &str, value: &Value) -> Result<()> {
    let mut settings = T::base(&Map::new())?;
    overlay(&mut settings, key, value)?;
    check_fields(&settings)
}

fn from_json_str<T: Settings>(text: &str) -> Result<T> {
    let value = serde_json::from_str(text)
        .map_err(|e| Error::new(format!("{} is not valid JSON: {e}", T::WHAT)))?;
    from_json_value(&value)
}

/// Checks every key's range, then the settings that constrain each other.
fn validate<T: Settings>(settings: &T) -> Result<()> {
    check_fields(settings)?;
    settings.check_together()
}

/// Checks every key's range.
fn check_fields<T: Settings>(settings: &T) -> Result<()> {
    let map = settings.to_json_map();
    for field in T::FIELDS {
        let value = map.get(field.name).unwrap_or(&Value::Null);
        field.kind.check(field.name, value)?;
    }
    Ok(())
}

fn unknown_key<'a>(key: &str, valid: impl Iterator<Item = &'a str> + Clone, what: &str) -> Error {
    let mut hint = suggestion(key, valid.clone());
    if hint.is_empty() {
        hint = format!("; valid keys: {}", valid.collect::<Vec<_>>().join(", "));
    }
    Error::new(format!(
        "unknown{what} config key {}{hint}",
        Value::from(key)
    ))
}

/// The public methods of both structs, over the one path above.
macro_rules! json_methods {
    ($($settings:ident),*) => {$(
        impl $settings {
            /// Parses a JSON object of settings. A `Config` starts from the
            /// preset its `preset` key names (default `seed`), a
            /// `NetworkConfig` from the tutorial's network, which accepts
            /// only the network keys; every other key overrides the base.
            pub fn from_json_value(value: &Value) -> Result<$settings> {
                from_json_value(value)
            }

            /// One key (not the base's) checked by itself: known, of its
            /// field's kind and in its range, whatever the other keys are.
            pub fn check_key(key: &str, value: &Value) -> Result<()> {
                check_key::<$settings>(key, value)
            }

            /// [`Self::from_json_value`] of JSON text.
            pub fn from_json_str(text: &str) -> Result<$settings> {
                from_json_str(text)
            }

            /// Every key with its value (no `preset`: the result stands
            /// alone), for the page and for sharing a run.
            pub fn to_json_value(&self) -> Value {
                Value::Object(self.to_json_map())
            }

            /// Checks every key's range and the settings that constrain each
            /// other; for settings built in Rust rather than parsed.
            pub fn validate(&self) -> Result<()> {
                validate(self)
            }
        }
    )*};
}

json_methods!(Config, NetworkConfig);
