//! Random inputs for the fuzzer: JSON values with the numbers, strings and
//! keys that break parsers (edge numbers, near-miss names, prototype keys,
//! huge and empty text), and mutations of valid inputs and of their text.
use a2c_playground::rng::Rng;
use serde_json::{Map, Value};

/// Numbers at the edges of what some field or type accepts: zero of both
/// signs, the f32 and integer limits and just past them, subnormals, the
/// configs' ranges and the non-finite ones.
const EDGE_NUMBERS: &[f64] = &[
    0.0, -0.0, 1.0, -1.0, 0.5, 2.0, 7.0, 8.0, 1.5, 0.99, 1.0000001, 0.9999999, 1e-8, 1e-5, 3e-4,
    1e-45, 5e-324, -5e-324, 1e-300, 1e38, 3.4028234663852886e38, 3.4028235677973366e38, 1e39,
    1e300, f64::MAX, f64::MIN, 9007199254740991.0, 9007199254740992.0, 9007199254740994.0,
    9.223372036854776e18, 1.8446744073709552e19, 64.0, 65.0, 100.0, 101.0, 255.0, 256.0,
    257.0, 1024.0, 1025.0, 2048.0, 2049.0, 16384.0, 1e6, f64::NAN, f64::INFINITY, f64::NEG_INFINITY,
];

/// Names JS objects inherit, which a careless `obj[key]` reads or sets.
pub const PROTOTYPE_KEYS: &[&str] =
    &["__proto__", "constructor", "prototype", "toString", "hasOwnProperty", "valueOf", "__defineGetter__"];

/// Text that a field of some kind accepts, nearly accepts, or mistakes.
const EDGE_STRINGS: &[&str] = &[
    "", " ", "adam", "rmsprop", "Adam", "adam ", "shared", "separate", "hybrid", "relu", "tanh",
    "fast", "seed", "sb3", "online", "entropy-collapse", "8", "0.5", "true", "null", "off", "NaN",
    "Infinity", "-1", "1e400", "0x10", "\u{0}", "é", "🙂", "\u{202e}x", "\"", "\\", "{}", "[]",
];

pub struct Gen(Rng);

impl Gen {
    /// The generator of case `case`: each case has its own stream, so any
    /// one case replays alone from its number.
    pub fn new(seed: u64, case: u64) -> Gen {
        Gen(Rng::new(seed, case))
    }

    pub fn below(&mut self, n: usize) -> usize {
        (self.0.next_u64() % n.max(1) as u64) as usize
    }

    pub fn chance(&mut self, p: f64) -> bool {
        self.0.uniform_f64() < p
    }

    pub fn pick<'a, T>(&mut self, xs: &'a [T]) -> &'a T {
        &xs[self.below(xs.len())]
    }

    /// An edge number, a small integer, a plain number or any magnitude.
    pub fn number(&mut self) -> f64 {
        match self.below(5) {
            0 | 1 => *self.pick(EDGE_NUMBERS),
            2 => self.below(3000) as f64,
            3 => self.0.uniform(-10.0, 10.0),
            _ => {
                let sign = if self.chance(0.5) { 1.0 } else { -1.0 };
                sign * 10f64.powf(self.0.uniform(-320.0, 308.0))
            }
        }
    }

    /// [`Gen::number`] as JSON, an integral one sometimes as JSON's integer
    /// (`8` rather than `8.0`); JSON has no NaN or ±∞, which become `null`.
    pub fn json_number(&mut self) -> Value {
        let x = self.number();
        if x.fract() == 0.0 && x.abs() < 1.8e19 && self.chance(0.5) {
            return if x >= 0.0 { Value::from(x as u64) } else { Value::from(x as i64) };
        }
        Value::from(x)
    }

    pub fn string(&mut self) -> String {
        match self.below(4) {
            0 | 1 => self.pick(EDGE_STRINGS).to_string(),
            2 => (0..self.below(12)).map(|_| (b' ' + self.below(95) as u8) as char).collect(),
            _ => "x".repeat(*self.pick(&[100, 1000, 20_000])),
        }
    }

    /// A key: one of `names`, a near miss of one, a prototype key or any string.
    pub fn key(&mut self, names: &[&str]) -> String {
        match self.below(6) {
            0 | 1 => self.pick(names).to_string(),
            2 => {
                let name = self.pick(names).to_string();
                self.near_miss(name)
            }
            3 => self.pick(PROTOTYPE_KEYS).to_string(),
            _ => self.string(),
        }
    }

    /// `name` with one letter dropped, swapped, doubled or changed in case, or dashed.
    fn near_miss(&mut self, name: String) -> String {
        let mut chars: Vec<char> = name.chars().collect();
        if chars.len() < 2 {
            return name + "x";
        }
        let i = self.below(chars.len() - 1);
        match self.below(5) {
            0 => drop(chars.remove(i)),
            1 => chars.swap(i, i + 1),
            2 => chars.insert(i, chars[i]),
            3 => chars[i] = chars[i].to_ascii_uppercase(),
            _ => return name.replace('_', "-"),
        }
        chars.into_iter().collect()
    }

    /// Any JSON value, nested at most `depth` deep.
    pub fn value(&mut self, depth: u32) -> Value {
        let kinds = if depth == 0 { 4 } else { 6 };
        match self.below(kinds) {
            0 => Value::Null,
            1 => Value::Bool(self.chance(0.5)),
            2 => self.json_number(),
            3 => Value::String(self.string()),
            4 => Value::Array((0..self.below(5)).map(|_| self.value(depth - 1)).collect()),
            _ => {
                let keys: Vec<String> = (0..self.below(4)).map(|_| self.string()).collect();
                Value::Object(keys.into_iter().map(|k| (k, self.value(depth - 1))).collect())
            }
        }
    }

    /// A value for a key that takes `like` (a valid value): most often one of
    /// its own type at an edge, else any value.
    pub fn value_like(&mut self, like: &Value) -> Value {
        if self.chance(0.3) {
            return self.value(2);
        }
        match like {
            Value::Bool(_) => Value::Bool(self.chance(0.5)),
            Value::String(_) => Value::String(self.string()),
            _ if self.chance(0.1) => Value::Null,
            _ => self.json_number(),
        }
    }

    /// An object of 0–5 keys from `names` (and some others), with any values.
    pub fn object(&mut self, names: &[&str]) -> Map<String, Value> {
        (0..self.below(6)).map(|_| (self.key(names), self.value(2))).collect()
    }

    /// `text` with a few edits: a cut, a deleted, inserted or replaced
    /// character, or a repeated slice, on character boundaries.
    pub fn mutate_text(&mut self, text: &str) -> String {
        const INSERTS: &[char] = &['{', '}', '[', ']', '"', ',', ':', '0', '9', 'e', '-', '.', 'n', '\\', ' ', 'é'];
        let mut chars: Vec<char> = text.chars().collect();
        for _ in 0..1 + self.below(3) {
            let i = self.below(chars.len() + 1);
            match self.below(5) {
                0 => chars.truncate(i),
                1 if i < chars.len() => drop(chars.remove(i)),
                2 => chars.insert(i, *self.pick(INSERTS)),
                3 if i < chars.len() => chars[i] = *self.pick(INSERTS),
                _ => {
                    let end = (i + self.below(20)).min(chars.len());
                    let slice = chars[i..end].to_vec();
                    chars.splice(i..i, slice);
                }
            }
        }
        chars.into_iter().collect()
    }
}
