//! The values a key accepts: the range that validation checks and error
//! messages and the page put in words, and how each Rust type of a setting
//! reads and writes its JSON value.
use serde_json::Value;

use super::names::Named;
use super::suggest::{one_of, suggestion};
use crate::error::{Error, Result};

/// The values a key accepts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Kind {
    /// An integral number from `min` to `max` inclusive.
    Int {
        min: u64,
        max: u64,
    },
    /// A number from `min` (excluded when `min_exclusive`) to `max` inclusive.
    Float {
        min: f64,
        max: f64,
        min_exclusive: bool,
    },
    Bool,
    /// One of the listed strings.
    Choice(&'static [&'static str]),
    /// `null` (the setting is off) or a value of the inner kind.
    Optional(&'static Kind),
}

/// Coefficients and the clipping norm have no natural upper bound; they only
/// have to stay finite once the learner rounds them to `f32`.
pub(super) const F32_LIMIT: f64 = f32::MAX as f64;

impl Kind {
    /// The accepted values in words, as error messages and the page say them.
    pub fn describe(&self) -> String {
        match *self {
            Kind::Int { min, max } => format!("an integer from {min} to {max}"),
            Kind::Float {
                min,
                max,
                min_exclusive,
            } if max == F32_LIMIT => {
                let op = if min_exclusive { ">" } else { ">=" };
                format!("a number {op} {} that fits in f32", number_text(min))
            }
            Kind::Float {
                min,
                max,
                min_exclusive,
            } => {
                let open = if min_exclusive { "(" } else { "[" };
                format!(
                    "a number in {open}{}, {}]",
                    number_text(min),
                    number_text(max)
                )
            }
            Kind::Bool => "true or false".to_string(),
            Kind::Choice(names) => one_of(names),
            Kind::Optional(inner) => format!("null (off) or {}", inner.describe()),
        }
    }

    /// The value in canonical form (an integer given as `8.0` becomes `8`),
    /// or an error naming the key, what it accepts and what it got.
    pub(super) fn check(&self, name: &str, value: &Value) -> Result<Value> {
        if let Kind::Optional(inner) = self {
            return match value {
                Value::Null => Ok(Value::Null),
                v => inner.check(name, v).map_err(|_| self.error(name, value)),
            };
        }
        let checked = match *self {
            Kind::Int { min, max } => {
                let n = value.as_u64().or_else(|| {
                    value
                        .as_f64()
                        .filter(|x| x.fract() == 0.0 && *x >= 0.0 && *x <= max as f64)
                        .map(|x| x as u64)
                });
                n.filter(|n| (min..=max).contains(n)).map(Value::from)
            }
            Kind::Float { .. } => value
                .as_f64()
                .filter(|&x| self.float_in_range(x) && self.float_in_range(x as f32 as f64))
                .map(Value::from),
            Kind::Bool => value.as_bool().map(Value::from),
            Kind::Choice(names) => value
                .as_str()
                .filter(|s| names.contains(s))
                .map(Value::from),
            Kind::Optional(_) => unreachable!("handled above"),
        };
        checked.ok_or_else(|| self.error(name, value))
    }

    fn error(&self, name: &str, value: &Value) -> Error {
        let hint = match (self, value) {
            (Kind::Choice(names), Value::String(s)) => suggestion(s, names.iter().copied()),
            _ => String::new(),
        };
        Error::new(format!(
            "{name} must be {}, got {value}{hint}",
            self.describe()
        ))
    }

    fn float_in_range(&self, x: f64) -> bool {
        match *self {
            Kind::Float {
                min,
                max,
                min_exclusive,
            } => {
                let above_min = if min_exclusive { x > min } else { x >= min };
                above_min && x <= max
            }
            _ => false,
        }
    }
}

/// A number as a person writes it: `0`, `1`, `0.5`, `1e-8`.
fn number_text(x: f64) -> String {
    if x.fract() == 0.0 && x.abs() < 1e15 {
        format!("{x:.0}")
    } else {
        Value::from(x).to_string()
    }
}

/// The Rust type of a setting, as JSON: `from_value` reads a value that its
/// [`Kind`] has already checked, so it fails only where the two disagree.
pub(super) trait Setting: Sized {
    fn to_value(&self) -> Value;
    fn from_value(value: &Value) -> Option<Self>;
}

/// Numbers and booleans are themselves in JSON; `read` takes a checked value
/// back to the Rust type.
macro_rules! plain_settings {
    ($($ty:ty => $read:expr,)*) => {$(
        impl Setting for $ty {
            fn to_value(&self) -> Value {
                Value::from(*self)
            }
            fn from_value(value: &Value) -> Option<Self> {
                $read(value)
            }
        }
    )*};
}

plain_settings! {
    usize => |v: &Value| v.as_u64().and_then(|n| usize::try_from(n).ok()),
    u64 => Value::as_u64,
    f64 => Value::as_f64,
    bool => Value::as_bool,
}

/// `null` is off.
impl Setting for Option<f64> {
    fn to_value(&self) -> Value {
        self.map_or(Value::Null, Value::from)
    }
    fn from_value(value: &Value) -> Option<Self> {
        match value {
            Value::Null => Some(None),
            v => v.as_f64().map(Some),
        }
    }
}

impl<T: Named> Setting for T {
    fn to_value(&self) -> Value {
        Value::from(self.name())
    }
    fn from_value(value: &Value) -> Option<Self> {
        value.as_str().and_then(T::from_name)
    }
}
