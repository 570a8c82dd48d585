//! The presets: named base configurations, each declared once in `table`
//! with what the page says about it, and looked up by name here.
use serde::Serialize;
use serde_json::Value;

use super::fields::Config;
use super::suggest::{one_of, suggestion};
use crate::error::{Error, Result};
use table::PRESETS;

mod table;

pub use table::PRESETS_VERSION;

/// The key that names a base configuration; the other keys override it.
pub const PRESET_KEY: &str = "preset";

/// What the page says about a preset.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct PresetNote {
    pub title: &'static str,
    /// What the preset is, in a sentence or two.
    pub summary: &'static str,
    /// The failure mode the preset shows or cures; none for the general presets.
    pub lesson: Option<&'static Lesson>,
}

/// One of the tutorial's failure modes, shared by its two presets.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Lesson {
    pub symptom: &'static str,
    /// Why it happens.
    pub cause: &'static str,
    /// What the remedy preset changes, and why that helps.
    pub remedy: &'static str,
    /// What the remedy preset shows instead of the symptom.
    pub remedy_shows: &'static str,
    /// The preset that shows the failure.
    pub failure_preset: &'static str,
    /// The preset the page's "apply the remedy" button switches to.
    pub remedy_preset: &'static str,
}

/// A named base configuration with its note; `values` builds the config.
struct Preset {
    name: &'static str,
    note: PresetNote,
    values: fn() -> Config,
}

impl Preset {
    fn config(&self) -> Config {
        (self.values)()
    }
}

/// The names of [`PRESETS`], as the slice [`preset_names`] lends out.
const NAMES: [&str; PRESETS.len()] = {
    let mut names = [""; PRESETS.len()];
    let mut i = 0;
    while i < PRESETS.len() {
        names[i] = PRESETS[i].name;
        i += 1;
    }
    names
};

/// Every preset name, in the order the page's menu lists them.
pub fn preset_names() -> &'static [&'static str] {
    &NAMES
}

fn find(name: &str) -> Option<&'static Preset> {
    PRESETS.iter().find(|p| p.name == name)
}

/// The page's text for a preset; none for a name that is not a preset.
pub fn preset_notes(name: &str) -> Option<&'static PresetNote> {
    find(name).map(|p| &p.note)
}

/// Every preset for the page, in [`preset_names`] order: its `name`, `title`,
/// `summary`, `lesson` (null, or `symptom`, `cause`, `remedy`,
/// `remedy_shows`, `failure_preset` and `remedy_preset`) and its full `config`.
pub fn presets_json() -> Result<Value> {
    let describe = |p: &Preset| -> Result<Value> {
        let note =
            serde_json::to_value(p.note).map_err(|e| Error::new(format!("preset note: {e}")))?;
        let Value::Object(mut m) = note else {
            unreachable!("a note is a struct, which serialises to an object")
        };
        m.insert("name".into(), p.name.into());
        m.insert("config".into(), p.config().to_json_value());
        Ok(Value::Object(m))
    };
    PRESETS.iter().map(describe).collect()
}

/// The error for a `preset` that names none; `got` is the JSON it was given.
pub(super) fn unknown_preset(got: &Value) -> Error {
    let hint = got
        .as_str()
        .map(|name| suggestion(name, NAMES.iter().copied()));
    Error::new(format!(
        "{PRESET_KEY} must be {}, got {got}{}",
        one_of(&NAMES),
        hint.unwrap_or_default()
    ))
}

impl Config {
    /// A named base configuration; see [`preset_names`] and [`preset_notes`].
    pub fn preset(name: &str) -> Result<Config> {
        find(name)
            .map(Preset::config)
            .ok_or_else(|| unknown_preset(&Value::from(name)))
    }
}
