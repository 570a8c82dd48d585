//! The one validated configuration of a training run, shared by the JS API,
//! the command line and the page.
//!
//! - `fields`: every key declared once (type, default, range, doc), from
//!   which the structs, their defaults and the page's form all come;
//! - `kind`: the values a key accepts, checked and put in words;
//! - `names`: the names of the settings that take one of a few;
//! - `presets`: the named base configurations with the page's text;
//! - `parse`: JSON to settings with validation, one path for both structs;
//! - `flags`: command-line flag text as config values;
//! - `suggest`: did-you-mean for mistyped keys and names.
mod fields;
mod flags;
mod kind;
mod names;
mod parse;
mod presets;
mod suggest;

pub use fields::{fields, fields_json, Config, Field, NetworkConfig, MAX_A3C_WORKERS, MAX_SAFE_INTEGER};
pub use flags::flag_value;
pub use kind::Kind;
pub use names::{AdvantageKind, Named, OptimizerKind};
pub use parse::{MAX_BATCH, MAX_EPISODE_BATCH};
pub use presets::{preset_names, preset_notes, presets_json, Lesson, PresetNote, PRESETS_VERSION, PRESET_KEY};
