//! The one validated configuration of a training run, shared by the JS API,
//! the command line and the page.
//!
//! [`fields`] is the single description of every key: its type, range and
//! one-line doc drive validation, error messages and the page's form. The
//! structs derive serde only to move between JSON and Rust; a test checks the
//! table and the structs list the same keys.
//!
//! Parsing starts from a base (the `preset` key, or the tutorial's defaults),
//! checks every given key against the table, overlays it, and validates the
//! whole. Hyperparameters are kept as `f64`, exactly as JSON gives them (and
//! as PyTorch's Python floats are); the learner rounds them to `f32` where it
//! computes in `f32`, so a value must stay in range after that rounding too.
use serde::{de::DeserializeOwned, Deserialize, Serialize};
use serde_json::{Map, Value};

use crate::error::{Error, Result};
use crate::nn::{Activation, Architecture, NetworkShape};

/// A setting that takes one of a few names. The enums of the network live in
/// [`crate::nn`], which knows nothing of JSON; this gives them their names.
pub trait Named: Copy + PartialEq + 'static {
    /// Every variant, in the order the page lists them.
    const VARIANTS: &'static [Self];
    /// The name of each of [`Named::VARIANTS`], index for index.
    const NAMES: &'static [&'static str];

    fn name(self) -> &'static str {
        let i = Self::VARIANTS.iter().position(|&v| v == self);
        i.map_or("", |i| Self::NAMES[i])
    }

    fn from_name(name: &str) -> Option<Self> {
        let i = Self::NAMES.iter().position(|&n| n == name)?;
        Self::VARIANTS.get(i).copied()
    }
}

/// The optimiser of the learner.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OptimizerKind {
    /// `torch.optim.Adam`, the tutorial's.
    Adam,
    /// `torch.optim.RMSprop`, Stable-Baselines3's A2C default.
    RmsProp,
}

impl Named for OptimizerKind {
    const VARIANTS: &'static [Self] = &[OptimizerKind::Adam, OptimizerKind::RmsProp];
    const NAMES: &'static [&'static str] = &["adam", "rmsprop"];
}

impl Named for Architecture {
    const VARIANTS: &'static [Self] = &[
        Architecture::Shared,
        Architecture::Separate,
        Architecture::Hybrid,
    ];
    const NAMES: &'static [&'static str] = &["shared", "separate", "hybrid"];
}

impl Named for Activation {
    const VARIANTS: &'static [Self] = &[Activation::Relu, Activation::Tanh];
    const NAMES: &'static [&'static str] = &["relu", "tanh"];
}

/// serde glue for [`Named`] fields: a name in JSON, a variant in Rust.
mod by_name {
    use super::Named;
    use serde::{de::Error as _, Deserialize, Deserializer, Serializer};

    pub fn serialize<T: Named, S: Serializer>(value: &T, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(value.name())
    }

    pub fn deserialize<'de, T: Named, D: Deserializer<'de>>(d: D) -> Result<T, D::Error> {
        let name = String::deserialize(d)?;
        T::from_name(&name).ok_or_else(|| D::Error::custom(format!("unknown name \"{name}\"")))
    }
}

/// The keys of a network alone: what the JS `Network` accepts.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct NetworkConfig {
    #[serde(with = "by_name")]
    pub architecture: Architecture,
    pub hidden_dim: usize,
    pub shared_dim: usize,
    pub separate_dim: usize,
    #[serde(with = "by_name")]
    pub activation: Activation,
    /// Seeds the initial weights; in a [`Config`] it seeds the whole run.
    pub seed: u64,
}

/// Every setting of a training run. [`Config::default`] is the tutorial's
/// (the `seed` preset); see [`fields`] for each key's meaning and range.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Config {
    pub n_envs: usize,
    pub n_steps: usize,
    pub gamma: f64,
    pub gae_lambda: f64,
    pub value_coef: f64,
    pub entropy_coef: f64,
    pub max_grad_norm: f64,
    pub lr: f64,
    #[serde(with = "by_name")]
    pub optimizer: OptimizerKind,
    pub adam_eps: f64,
    pub rmsprop_alpha: f64,
    pub rmsprop_eps: f64,
    pub normalize_advantage: bool,
    /// With `false` the trainer passes `done` as `terminated` to GAE.
    pub bootstrap_truncated: bool,
    pub actor_lr: Option<f64>,
    pub critic_lr: Option<f64>,
    pub critic_updates: usize,
    pub target_tau: Option<f64>,
    pub entropy_coef_final: Option<f64>,
    pub entropy_decay_steps: u64,
    pub diagnostics_every: u64,
    pub a3c_workers: usize,
    /// The network keys (and `seed`), flat in JSON like every other key.
    #[serde(flatten)]
    pub network: NetworkConfig,
}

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

/// One key of the configuration, as the page and the error messages show it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Field {
    pub name: &'static str,
    pub kind: Kind,
    /// Also a key of [`NetworkConfig`], accepted by the JS `Network`.
    pub network: bool,
    pub doc: &'static str,
}

/// Coefficients and the clipping norm have no natural upper bound; they only
/// have to stay finite once the learner rounds them to `f32`.
const F32_LIMIT: f64 = f32::MAX as f64;

/// The largest integer a JS number holds exactly, so a seed survives the page.
const MAX_SEED: u64 = (1 << 53) - 1;

/// n_envs × n_steps transitions are one batch; beyond this the activations of
/// a 1024-wide network would not fit in wasm's memory.
pub const MAX_BATCH: usize = 16_384;

const fn field(name: &'static str, kind: Kind, network: bool, doc: &'static str) -> Field {
    Field {
        name,
        kind,
        network,
        doc,
    }
}

const fn unit(min_exclusive: bool) -> Kind {
    Kind::Float {
        min: 0.0,
        max: 1.0,
        min_exclusive,
    }
}

const fn non_negative(min_exclusive: bool) -> Kind {
    Kind::Float {
        min: 0.0,
        max: F32_LIMIT,
        min_exclusive,
    }
}

const WIDTH: Kind = Kind::Int { min: 1, max: 1024 };

/// Every key, in the order the page shows them.
#[rustfmt::skip]
const FIELDS: &[Field] = &[
    field("n_envs", Kind::Int { min: 1, max: 256 }, false,
        "CartPole copies stepped in lockstep; an update learns from n_envs × n_steps transitions."),
    field("n_steps", Kind::Int { min: 1, max: 2048 }, false,
        "Steps collected in every environment before each update."),
    field("gamma", unit(false), false,
        "Discount factor γ: how much a reward one step later is worth."),
    field("gae_lambda", unit(false), false,
        "GAE λ: 0 gives the one-step TD advantage, 1 the discounted return minus V."),
    field("value_coef", non_negative(false), false,
        "c1, the weight of the value loss MSE(V, R) in the total loss."),
    field("entropy_coef", non_negative(false), false,
        "c2, the weight of the entropy bonus that keeps the policy exploring."),
    field("max_grad_norm", non_negative(true), false,
        "Gradients are scaled down to at most this global L2 norm; a huge value means no clipping."),
    field("lr", unit(true), false,
        "Learning rate of the optimiser."),
    field("optimizer", Kind::Choice(OptimizerKind::NAMES), false,
        "adam (the tutorial's) or rmsprop (Stable-Baselines3's A2C)."),
    field("adam_eps", unit(true), false,
        "Adam's ε, added to the denominator for numerical stability."),
    field("rmsprop_alpha", unit(false), false,
        "RMSprop's smoothing constant for the running average of squared gradients."),
    field("rmsprop_eps", unit(true), false,
        "RMSprop's ε, added to the denominator for numerical stability."),
    field("normalize_advantage", Kind::Bool, false,
        "Rescale each batch's advantages to mean 0 and standard deviation 1, as the tutorial does."),
    field("bootstrap_truncated", Kind::Bool, false,
        "At the 500-step time limit, bootstrap from V of the final observation; off treats it as a failure, as the tutorial does."),
    field("actor_lr", Kind::Optional(&unit(true)), false,
        "When set, the actor's own parameters learn at this rate instead of lr (shared ones stay at lr)."),
    field("critic_lr", Kind::Optional(&unit(true)), false,
        "When set, the critic's own parameters learn at this rate instead of lr (shared ones stay at lr)."),
    field("critic_updates", Kind::Int { min: 1, max: 100 }, false,
        "k > 1: each update takes k optimiser steps on c1·L_V, then one on L_π − c2·H, on the same batch."),
    field("target_tau", Kind::Optional(&unit(true)), false,
        "When set, V(s_{t+1}) in GAE comes from a target copy of the critic, soft-updated by τ after each update."),
    field("entropy_coef_final", Kind::Optional(&non_negative(false)), false,
        "When set, the entropy coefficient goes linearly from entropy_coef to this over entropy_decay_steps env steps."),
    field("entropy_decay_steps", Kind::Int { min: 0, max: MAX_SEED }, false,
        "Env steps over which the entropy coefficient decays to entropy_coef_final."),
    field("diagnostics_every", Kind::Int { min: 1, max: 1_000_000 }, false,
        "Updates between measurements of grad_cosine, which costs two extra backward passes."),
    field("a3c_workers", Kind::Int { min: 0, max: 64 }, false,
        "0 is A2C; w > 0 simulates A3C: w workers, each with its own n_envs envs, whose gradients arrive up to w − 1 updates stale."),
    field("architecture", Kind::Choice(Architecture::NAMES), true,
        "shared trunk with two heads, separate actor and critic networks, or hybrid (shared encoder, separate layers)."),
    field("hidden_dim", WIDTH, true,
        "Width of the hidden layers of the shared and separate networks."),
    field("shared_dim", WIDTH, true,
        "Width of the hybrid network's shared encoder."),
    field("separate_dim", WIDTH, true,
        "Width of the hybrid network's actor and critic layers."),
    field("activation", Kind::Choice(Activation::NAMES), true,
        "Hidden-layer nonlinearity: relu (the tutorial's) or tanh (Stable-Baselines3's)."),
    field("seed", Kind::Int { min: 0, max: MAX_SEED }, true,
        "Seeds the weights, the environments and the action sampling: same seed, same run, on every platform."),
];

/// The key that names a base configuration; the other keys override it.
const PRESET_KEY: &str = "preset";

const PRESET_NAMES: &[&str] = &[
    "seed",
    "sb3",
    "fast",
    "online",
    "entropy-collapse",
    "entropy-collapse-fixed",
    "critic-too-slow",
    "critic-too-slow-fixed",
    "coupling-instability",
    "coupling-instability-fixed",
];

/// The small networks of the lesson presets: the failures show at this size,
/// and they train fast enough to watch live in a browser tab.
fn lesson_network(architecture: Architecture, hidden_dim: usize, activation: Activation) -> NetworkConfig {
    NetworkConfig {
        architecture,
        hidden_dim,
        activation,
        ..NetworkConfig::default()
    }
}

/// A clipping norm no gradient of these small networks reaches.
const NO_CLIPPING: f64 = 1e6;

/// Every preset name, in the order the page lists them.
pub fn preset_names() -> &'static [&'static str] {
    PRESET_NAMES
}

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
    /// The preset that shows the failure.
    pub failure_preset: &'static str,
    /// The preset the page's "apply the remedy" button switches to.
    pub remedy_preset: &'static str,
}

/// `entropy-collapse` and its remedy, `entropy-collapse-fixed`.
const ENTROPY_COLLAPSE: Lesson = Lesson {
    symptom: "The entropy drops to near 0 early on, while the mean reward is still low, \
        and then the reward stops improving: the policy has settled on one action per state before it found good ones.",
    cause: "There is no entropy bonus and the actor learns at 1.5e-2, fifty times the tutorial's 3e-4. Adam's steps \
        have about the size of the learning rate whatever the gradient, so a few hundred updates push the two logits far \
        apart. Once π(a|s) is close to 1 the other action is hardly ever tried, and the expected gradient that could change \
        the choice shrinks with its probability: the policy keeps what it had when exploration stopped.",
    remedy: "Same learning rate, plus an entropy schedule: the coefficient starts at 0.5, strong enough to hold the \
        entropy up while the policy is still learning, and falls linearly to 0 over 200,000 steps, so that the policy can \
        become nearly deterministic once it is good.",
    failure_preset: "entropy-collapse",
    remedy_preset: "entropy-collapse-fixed",
};

/// `critic-too-slow` and its remedy, `critic-too-slow-fixed`.
const CRITIC_TOO_SLOW: Lesson = Lesson {
    symptom: "The explained variance stays near 0 and the value loss does not come down: V(s) says nothing about \
        the returns that follow, and the reward creeps up far more slowly than with a working critic.",
    cause: "The critic learns at 1e-5, thirty times slower than the actor, with one step per update, so V stays near \
        its starting value of about 0. The returns are built from the critic too (GAE adds V of the state where the \
        rollout stops), so with V near 0 they count only the 8 rewards inside the rollout: the actor learns with an \
        8-step horizon and a baseline that removes none of the variance.",
    remedy: "The tutorial's first two strategies: the critic learns at 1e-3, about three times the actor's 3e-4, \
        and takes five steps on each batch before the actor's one. V then tracks the returns (explained variance above \
        0.8 between 40,000 and 50,000 steps), and bootstrapping from it carries reward from beyond the rollout.",
    failure_preset: "critic-too-slow",
    remedy_preset: "critic-too-slow-fixed",
};

/// `coupling-instability` and its remedy, `coupling-instability-fixed`.
const COUPLING_INSTABILITY: Lesson = Lesson {
    symptom: "The reward climbs fast and holds the 500-step limit, then crashes: the 20-episode mean falls from \
        above 400 to below 150 and takes tens of thousands of steps to come back. At the crash the value loss and the \
        gradient norm jump by orders of magnitude.",
    cause: "Actor and critic are two heads on one trunk of 128 ReLU units, trained at lr 3e-3 (ten times the \
        tutorial's) without gradient clipping. While every episode lasts 500 steps, V learns to predict about the same \
        for every state. The first episode that fails again brings value errors in the thousands; the gradient of that \
        value loss, with a norm of hundreds to thousands, goes unclipped into the shared trunk and rewrites the features \
        the policy head reads, so the actor loses what it had learned.",
    remedy: "Separate actor and critic networks of the same size, so no weight receives both gradients; the gradient \
        norm clipped at 0.5, so no single update moves far; and lr 1e-4. A separate critic at 1e-4 learns too slowly to \
        be a useful baseline (see \"Critic too slow\"), so the critic gets 1e-3 and five steps per update.",
    failure_preset: "coupling-instability",
    remedy_preset: "coupling-instability-fixed",
};

const fn note(title: &'static str, summary: &'static str, lesson: Option<&'static Lesson>) -> PresetNote {
    PresetNote { title, summary, lesson }
}

/// A note for every name in [`PRESET_NAMES`], in the same order.
const PRESET_NOTES: &[PresetNote] = &[
    note(
        "The tutorial's settings",
        "The tutorial's A2C: one shared 256-unit ReLU network, Adam at lr 3e-4, 8 envs × 5 steps per update, \
         c1 0.5, c2 0.01, gradients clipped at 0.5.",
        None,
    ),
    note(
        "Stable-Baselines3's A2C",
        "Stable-Baselines3's A2C with the RL Zoo's CartPole settings: separate 64-unit tanh networks, RMSprop at \
         lr 7e-4, no entropy bonus, no advantage normalisation.",
        None,
    ),
    note(
        "Fast",
        "Stable-Baselines3's A2C retuned with our learning benchmark to solve CartPole in the fewest steps \
         (bench/fast_search.md).",
        None,
    ),
    note(
        "Online actor-critic",
        "The tutorial's first loop: one environment and an update after every single step, the actor at lr 1e-4 \
         and the critic at 1e-3. One transition makes a noisy gradient, so it learns far more slowly than the batched \
         presets. Advantage normalisation is off: on a batch of one it would turn every advantage into 0.",
        None,
    ),
    note(
        "Entropy collapse",
        "No entropy bonus and a fast actor: watch the entropy fall to near 0 while the reward is still low.",
        Some(&ENTROPY_COLLAPSE),
    ),
    note(
        "Entropy collapse, remedied",
        "The same agent with an entropy coefficient going from 0.5 down to 0 over 200,000 steps.",
        Some(&ENTROPY_COLLAPSE),
    ),
    note(
        "Critic too slow",
        "The critic learns at 1e-5: watch the explained variance stay near 0 and the reward creep.",
        Some(&CRITIC_TOO_SLOW),
    ),
    note(
        "Critic too slow, remedied",
        "The critic at 1e-3 with five critic steps per update; the entropy presets build on these settings too.",
        Some(&CRITIC_TOO_SLOW),
    ),
    note(
        "Actor-critic coupling instability",
        "One shared trunk, a large learning rate and no clipping: fast learning, then crashes.",
        Some(&COUPLING_INSTABILITY),
    ),
    note(
        "Coupling instability, remedied",
        "Separate networks, clipping and a smaller learning rate: it learns and stays up.",
        Some(&COUPLING_INSTABILITY),
    ),
];

/// The page's text for a preset; none for a name that is not a preset.
pub fn preset_notes(name: &str) -> Option<&'static PresetNote> {
    let i = PRESET_NAMES.iter().position(|&n| n == name)?;
    PRESET_NOTES.get(i)
}

/// Every preset for the page, in [`preset_names`] order: its `name`, `title`,
/// `summary`, `lesson` (null, or `symptom`, `cause`, `remedy`,
/// `failure_preset` and `remedy_preset`) and its full `config`.
pub fn presets_json() -> Result<Value> {
    let describe = |(&name, note): (&&str, &PresetNote)| -> Result<Value> {
        let mut m = object_of(note);
        m.insert("name".into(), name.into());
        m.insert("config".into(), Config::preset(name)?.to_json_value());
        Ok(Value::Object(m))
    };
    PRESET_NAMES.iter().zip(PRESET_NOTES).map(describe).collect()
}

/// A command-line flag's text as a config value: a number, boolean or
/// `null` where it reads as one, else a string (`--optimizer rmsprop`).
pub fn flag_value(text: &str) -> Value {
    serde_json::from_str::<Value>(text)
        .ok()
        .filter(|v| v.is_number() || v.is_boolean() || v.is_null())
        .unwrap_or_else(|| Value::String(text.to_string()))
}

/// Every key, in the order the page shows them.
pub fn fields() -> &'static [Field] {
    FIELDS
}

/// [`fields`] as JSON for the page: for each key its `name`, `type`
/// ("integer", "number", "boolean" or "string"), `default`, `accepts` (the
/// range in words), `min`/`max` (and `min_exclusive`) or `choices`,
/// `nullable` (null turns the setting off), `network` and `doc`.
pub fn fields_json() -> Value {
    let defaults = Config::default().to_json_value();
    let describe = |f: &Field| {
        let mut m = Map::new();
        m.insert("name".into(), f.name.into());
        m.insert("default".into(), defaults[f.name].clone());
        m.insert("accepts".into(), f.kind.describe().into());
        let (kind, nullable) = match f.kind {
            Kind::Optional(inner) => (*inner, true),
            kind => (kind, false),
        };
        m.insert("nullable".into(), nullable.into());
        let type_name = match kind {
            Kind::Int { min, max } => {
                m.insert("min".into(), min.into());
                m.insert("max".into(), max.into());
                "integer"
            }
            Kind::Float {
                min,
                max,
                min_exclusive,
            } => {
                m.insert("min".into(), min.into());
                m.insert("max".into(), max.into());
                m.insert("min_exclusive".into(), min_exclusive.into());
                "number"
            }
            Kind::Bool => "boolean",
            Kind::Choice(names) => {
                m.insert("choices".into(), names.to_vec().into());
                "string"
            }
            Kind::Optional(_) => unreachable!("options do not nest"),
        };
        m.insert("type".into(), type_name.into());
        m.insert("network".into(), f.network.into());
        m.insert("doc".into(), f.doc.into());
        Value::Object(m)
    };
    Value::Array(FIELDS.iter().map(describe).collect())
}

impl Default for NetworkConfig {
    /// The tutorial's `ActorCriticNetwork`: shared, 256 wide, ReLU; the
    /// hybrid widths are issue 2's; the seed is the tutorial's `train_a2c` default.
    fn default() -> Self {
        NetworkConfig {
            architecture: Architecture::Shared,
            hidden_dim: 256,
            shared_dim: 128,
            separate_dim: 64,
            activation: Activation::Relu,
            seed: 42,
        }
    }
}

impl Default for Config {
    /// The tutorial's `A2CAgent` and `train_a2c` defaults: Adam lr 3e-4,
    /// n_steps 5, 8 envs, γ 0.99, λ 0.95, c1 0.5, c2 0.01, clip 0.5, advantage
    /// normalisation. `bootstrap_truncated` is on: the tutorial cuts a
    /// time-out like a failure, which the issue treats as a bug to fix by
    /// default; set it to false to reproduce the tutorial exactly.
    fn default() -> Self {
        Config {
            n_envs: 8,
            n_steps: 5,
            gamma: 0.99,
            gae_lambda: 0.95,
            value_coef: 0.5,
            entropy_coef: 0.01,
            max_grad_norm: 0.5,
            lr: 3e-4,
            optimizer: OptimizerKind::Adam,
            adam_eps: 1e-8,
            rmsprop_alpha: 0.99,
            rmsprop_eps: 1e-5,
            normalize_advantage: true,
            bootstrap_truncated: true,
            actor_lr: None,
            critic_lr: None,
            critic_updates: 1,
            target_tau: None,
            entropy_coef_final: None,
            entropy_decay_steps: 0,
            diagnostics_every: 10,
            a3c_workers: 0,
            network: NetworkConfig::default(),
        }
    }
}

impl Config {
    /// A named base configuration; see [`preset_names`].
    ///
    /// - `seed`: the tutorial's settings, [`Config::default`].
    /// - `sb3`: Stable-Baselines3's A2C with rl-baselines3-zoo's CartPole-v1
    ///   settings (`n_envs: 8, ent_coef: 0.0`, the rest SB3 defaults): separate
    ///   64×64 tanh networks, RMSprop lr 7e-4 (alpha 0.99, eps 1e-5), n_steps
    ///   5, γ 0.99, λ 1.0, c1 0.5, c2 0.0, clip 0.5, no advantage
    ///   normalisation; SB3 bootstraps on time-outs, so `bootstrap_truncated` stays on.
    /// - `fast`: ours, `sb3` with 12 envs × 4 steps, RMSprop lr 1.5e-3, γ 0.98,
    ///   λ 0.95, c1 0.25 and clip 0.25, found with the learning benchmark
    ///   over seeds 0–29 (bench/fast_search.md): it solves in about half the
    ///   steps `sb3` needs, and all 30 seeds were still solved at 200,000 steps.
    /// - `online`: the tutorial's per-step loop, n_envs 1 and n_steps 1
    ///   (one-step TD advantages), separate 64-unit tanh networks, actor lr
    ///   1e-4, critic lr 1e-3, no advantage normalisation (it zeroes a batch of one).
    ///
    /// The failure modes of the tutorial, each with its remedy (the page's
    /// texts, with why each setting was chosen, are in [`preset_notes`]; the
    /// criteria they meet are measured in bench/failure_modes.md):
    /// - `critic-too-slow-fixed`: a healthy agent to build the lessons on:
    ///   separate 64-unit tanh networks, 16 envs × 8 steps (a batch large
    ///   enough that its explained variance means something), actor lr 3e-4,
    ///   critic lr 1e-3 with 5 critic steps per update.
    /// - `critic-too-slow`: the same with critic lr 1e-5 and one critic step.
    /// - `entropy-collapse`: `critic-too-slow-fixed` with actor lr 1.5e-2 and
    ///   no entropy bonus; `entropy-collapse-fixed` adds the schedule
    ///   c2 = 0.5 → 0 over 200,000 steps.
    /// - `coupling-instability`: the tutorial's settings with a shared
    ///   128-unit ReLU trunk, lr 3e-3 and no clipping;
    ///   `coupling-instability-fixed` makes the networks separate, clips at
    ///   0.5, lowers lr to 1e-4 and gives the critic lr 1e-3 and 5 steps.
    pub fn preset(name: &str) -> Result<Config> {
        match name {
            "seed" => Ok(Config::default()),
            "sb3" => Ok(Config {
                lr: 7e-4,
                optimizer: OptimizerKind::RmsProp,
                rmsprop_alpha: 0.99,
                rmsprop_eps: 1e-5,
                gae_lambda: 1.0,
                entropy_coef: 0.0,
                normalize_advantage: false,
                network: NetworkConfig {
                    architecture: Architecture::Separate,
                    hidden_dim: 64,
                    activation: Activation::Tanh,
                    ..NetworkConfig::default()
                },
                ..Config::default()
            }),
            "fast" => Ok(Config {
                n_envs: 12,
                n_steps: 4,
                lr: 1.5e-3,
                gamma: 0.98,
                gae_lambda: 0.95,
                value_coef: 0.25,
                max_grad_norm: 0.25,
                ..Config::preset("sb3")?
            }),
            "online" => Ok(Config {
                n_envs: 1,
                n_steps: 1,
                normalize_advantage: false,
                lr: 1e-4,
                critic_lr: Some(1e-3),
                network: lesson_network(Architecture::Separate, 64, Activation::Tanh),
                ..Config::default()
            }),
            "entropy-collapse" => Ok(Config {
                actor_lr: Some(1.5e-2),
                entropy_coef: 0.0,
                ..Config::preset("critic-too-slow-fixed")?
            }),
            "entropy-collapse-fixed" => Ok(Config {
                entropy_coef: 0.5,
                entropy_coef_final: Some(0.0),
                entropy_decay_steps: 200_000,
                ..Config::preset("entropy-collapse")?
            }),
            "critic-too-slow" => Ok(Config {
                critic_lr: Some(1e-5),
                critic_updates: 1,
                ..Config::preset("critic-too-slow-fixed")?
            }),
            "critic-too-slow-fixed" => Ok(Config {
                n_envs: 16,
                n_steps: 8,
                critic_lr: Some(1e-3),
                critic_updates: 5,
                network: lesson_network(Architecture::Separate, 64, Activation::Tanh),
                ..Config::default()
            }),
            "coupling-instability" => Ok(Config {
                lr: 3e-3,
                max_grad_norm: NO_CLIPPING,
                network: lesson_network(Architecture::Shared, 128, Activation::Relu),
                ..Config::default()
            }),
            "coupling-instability-fixed" => {
                let aggressive = Config::preset("coupling-instability")?;
                Ok(Config {
                    lr: 1e-4,
                    max_grad_norm: 0.5,
                    critic_lr: Some(1e-3),
                    critic_updates: 5,
                    network: NetworkConfig { architecture: Architecture::Separate, ..aggressive.network },
                    ..aggressive
                })
            }
            _ => Err(Error::new(format!(
                "{PRESET_KEY} must be {}, got {}{}",
                one_of(PRESET_NAMES),
                Value::from(name),
                suggestion(name, PRESET_NAMES.iter().copied())
            ))),
        }
    }

    /// Parses a JSON object of settings: `preset` (default `seed`) gives the
    /// base, every other key overrides it.
    pub fn from_json_value(value: &Value) -> Result<Config> {
        let given = as_object(value, "config")?;
        let base = match given.get(PRESET_KEY) {
            None => Config::default(),
            Some(Value::String(name)) => Config::preset(name)?,
            Some(other) => {
                return Err(Error::new(format!(
                    "{PRESET_KEY} must be {}, got {other}",
                    one_of(PRESET_NAMES)
                )))
            }
        }
        .to_json_map();
        let settings = given.iter().filter(|(key, _)| *key != PRESET_KEY);
        let config: Config = overlay(base, settings, |key| {
            FIELDS.iter().find(|f| f.name == key).ok_or_else(|| {
                let keys = FIELDS.iter().map(|f| f.name).chain([PRESET_KEY]);
                unknown_key(key, keys, "")
            })
        })?;
        config.validate()?;
        Ok(config)
    }

    /// [`Config::from_json_value`] of JSON text.
    pub fn from_json_str(text: &str) -> Result<Config> {
        Config::from_json_value(&parse_json(text, "config")?)
    }

    /// Every key with its value (no `preset`: the result stands alone), for
    /// the page and for sharing a run.
    pub fn to_json_value(&self) -> Value {
        Value::Object(self.to_json_map())
    }

    fn to_json_map(&self) -> Map<String, Value> {
        object_of(self)
    }

    /// Checks every key's range and the settings that constrain each other;
    /// for a `Config` built in Rust rather than parsed.
    pub fn validate(&self) -> Result<()> {
        check_all(&self.to_json_map(), |_| true)?;
        if self.a3c_workers > 0 && self.critic_updates > 1 {
            return Err(Error::new(format!(
                "critic_updates must be 1 when a3c_workers > 0 (each simulated worker sends one gradient), got {}",
                self.critic_updates
            )));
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

impl NetworkConfig {
    /// The structure [`crate::nn::ActorCritic::new`] builds, without the seed.
    pub fn shape(&self) -> NetworkShape {
        NetworkShape {
            architecture: self.architecture,
            hidden_dim: self.hidden_dim,
            shared_dim: self.shared_dim,
            separate_dim: self.separate_dim,
            activation: self.activation,
        }
    }

    /// Parses a JSON object of network keys only (see [`fields`], `network`);
    /// keys left out take the tutorial's values. Trainer keys are rejected,
    /// so a `Network` never silently ignores a setting.
    pub fn from_json_value(value: &Value) -> Result<NetworkConfig> {
        let given = as_object(value, "network config")?;
        let base = NetworkConfig::default().to_json_map();
        let network_keys = || FIELDS.iter().filter(|f| f.network).map(|f| f.name);
        let config: NetworkConfig = overlay(base, given.iter(), |key| {
            FIELDS
                .iter()
                .find(|f| f.network && f.name == key)
                .ok_or_else(|| {
                    if key == PRESET_KEY || FIELDS.iter().any(|f| f.name == key) {
                        Error::new(format!(
                        "config key \"{key}\" belongs to the trainer; a network accepts only {}",
                        network_keys().collect::<Vec<_>>().join(", ")
                    ))
                    } else {
                        unknown_key(key, network_keys(), " network")
                    }
                })
        })?;
        config.validate()?;
        Ok(config)
    }

    /// [`NetworkConfig::from_json_value`] of JSON text.
    pub fn from_json_str(text: &str) -> Result<NetworkConfig> {
        NetworkConfig::from_json_value(&parse_json(text, "network config")?)
    }

    /// Every network key with its value.
    pub fn to_json_value(&self) -> Value {
        Value::Object(self.to_json_map())
    }

    fn to_json_map(&self) -> Map<String, Value> {
        object_of(self)
    }

    /// Checks every key's range; for a `NetworkConfig` built in Rust.
    pub fn validate(&self) -> Result<()> {
        check_all(&self.to_json_map(), |f| f.network)
    }
}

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
    fn check(&self, name: &str, value: &Value) -> Result<Value> {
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
        Error::new(format!("{name} must be {}, got {value}{hint}", self.describe()))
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

/// Checks every key of a serialised config that `select` picks.
fn check_all(map: &Map<String, Value>, select: impl Fn(&Field) -> bool) -> Result<()> {
    for field in FIELDS.iter().filter(|f| select(f)) {
        let value = map.get(field.name).unwrap_or(&Value::Null);
        field.kind.check(field.name, value)?;
    }
    Ok(())
}

/// Checks each given setting against the field `field_for` finds for its key
/// (or the error it gives), puts it over `base`, and reads the result.
fn overlay<'a, T: DeserializeOwned>(
    mut base: Map<String, Value>,
    settings: impl Iterator<Item = (&'a String, &'a Value)>,
    field_for: impl Fn(&str) -> Result<&'static Field>,
) -> Result<T> {
    for (key, value) in settings {
        let field = field_for(key)?;
        base.insert(key.clone(), field.kind.check(field.name, value)?);
    }
    serde_json::from_value(Value::Object(base)).map_err(|e| Error::new(format!("config: {e}")))
}

/// A config struct as a JSON object; its fields are numbers, booleans and
/// names, which always serialise.
fn object_of<T: Serialize>(config: &T) -> Map<String, Value> {
    match serde_json::to_value(config) {
        Ok(Value::Object(map)) => map,
        _ => unreachable!("config structs serialise to objects"),
    }
}

fn as_object<'a>(value: &'a Value, what: &str) -> Result<&'a Map<String, Value>> {
    value.as_object().ok_or_else(|| {
        Error::new(format!(
            "{what} must be an object of settings like {{\"lr\": 0.001}}, got {value}"
        ))
    })
}

fn parse_json(text: &str, what: &str) -> Result<Value> {
    serde_json::from_str(text).map_err(|e| Error::new(format!("{what} is not valid JSON: {e}")))
}

fn unknown_key<'a>(key: &str, valid: impl Iterator<Item = &'a str> + Clone, what: &str) -> Error {
    let hint = match nearest(key, valid.clone()) {
        Some(name) => format!("; did you mean \"{name}\"?"),
        None => format!("; valid keys: {}", valid.collect::<Vec<_>>().join(", ")),
    };
    Error::new(format!(
        "unknown{what} config key {}{hint}",
        Value::from(key)
    ))
}

/// `; did you mean "x"?` when a valid name is close to `typed`, else nothing.
fn suggestion<'a>(typed: &str, valid: impl Iterator<Item = &'a str>) -> String {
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
    let mut containing = None;
    let mut closest: Option<(usize, &str)> = None;
    for name in valid {
        if containing.is_none() && typed.len() >= 3 && name.contains(typed.as_str()) {
            containing = Some(name);
        }
        let d = edit_distance(&typed, name);
        if closest.is_none_or(|(best, _)| d < best) {
            closest = Some((d, name));
        }
    }
    let limit = (typed.chars().count() / 3).max(2);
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

/// `one of "a", "b", "c"`.
fn one_of(names: &[&str]) -> String {
    let quoted: Vec<String> = names.iter().map(|n| format!("\"{n}\"")).collect();
    format!("one of {}", quoted.join(", "))
}

/// A number as a person writes it: `0`, `1`, `0.5`, `1e-8`.
fn number_text(x: f64) -> String {
    if x.fract() == 0.0 && x.abs() < 1e15 {
        format!("{x:.0}")
    } else {
        Value::from(x).to_string()
    }
}
