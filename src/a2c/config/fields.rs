//! Every key of the configuration, declared once: its name, Rust type,
//! default, accepted values and one-line doc. The structs, their defaults,
//! the table the page builds its form from, and reading and writing a key by
//! name all come from the one declaration at the bottom of this file.
use serde_json::{Map, Value};

use super::kind::{Kind, Setting, F32_LIMIT};
use super::names::{AdvantageKind, Named, OptimizerKind};
use crate::nn::{Activation, Architecture, NetworkShape};

/// One key of the configuration, as the page and the error messages show it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Field {
    pub name: &'static str,
    pub kind: Kind,
    /// Also a key of [`NetworkConfig`], accepted by the JS `Network`.
    pub network: bool,
    pub doc: &'static str,
}

/// A struct of settings from the declaration, read and written key by key.
pub(super) trait Table: Sized {
    /// Its keys, in the order the page shows them.
    const FIELDS: &'static [Field];
    /// Every key with its value.
    fn to_json_map(&self) -> Map<String, Value>;
    /// Sets a key to a value its [`Kind`] has checked; `None` for a key the
    /// struct does not have.
    fn set(&mut self, name: &str, value: &Value) -> Option<()>;
}

/// Declares the settings: a row `name: Type = default, kind, "doc";` per key,
/// the trainer's keys in `Config`, the network's (flat in JSON like the rest)
/// in `NetworkConfig`, which `Config` holds as `network`.
macro_rules! settings {
    (
        $(#[$config_doc:meta])*
        pub struct Config {
            $($name:ident: $ty:ty = $default:expr, $kind:expr, $doc:literal;)*
        }
        $(#[$network_doc:meta])*
        pub struct NetworkConfig {
            $($n_name:ident: $n_ty:ty = $n_default:expr, $n_kind:expr, $n_doc:literal;)*
        }
    ) => {
        $(#[$config_doc])*
        #[derive(Clone, Debug, PartialEq)]
        pub struct Config {
            $(#[doc = $doc] pub $name: $ty,)*
            /// The network keys (and `seed`), flat in JSON like every other key.
            pub network: NetworkConfig,
        }

        $(#[$network_doc])*
        #[derive(Clone, Debug, PartialEq)]
        pub struct NetworkConfig {
            $(#[doc = $n_doc] pub $n_name: $n_ty,)*
        }

        impl Default for Config {
            fn default() -> Self {
                Config { $($name: $default,)* network: NetworkConfig::default() }
            }
        }

        impl Default for NetworkConfig {
            fn default() -> Self {
                NetworkConfig { $($n_name: $n_default,)* }
            }
        }

        /// Every key, in the order the page shows them.
        const FIELDS: &[Field] = &[
            $(Field { name: stringify!($name), kind: $kind, network: false, doc: $doc },)*
            $(Field { name: stringify!($n_name), kind: $n_kind, network: true, doc: $n_doc },)*
        ];

        impl Table for Config {
            const FIELDS: &'static [Field] = FIELDS;

            fn to_json_map(&self) -> Map<String, Value> {
                let mut map = Map::new();
                $(map.insert(stringify!($name).into(), self.$name.to_value());)*
                map.extend(self.network.to_json_map());
                map
            }

            fn set(&mut self, name: &str, value: &Value) -> Option<()> {
                match name {
                    $(stringify!($name) => self.$name = Setting::from_value(value)?,)*
                    _ => return self.network.set(name, value),
                }
                Some(())
            }
        }

        impl Table for NetworkConfig {
            /// The network's keys come last in [`FIELDS`].
            const FIELDS: &'static [Field] =
                FIELDS.split_at(FIELDS.len() - [$(stringify!($n_name)),*].len()).1;

            fn to_json_map(&self) -> Map<String, Value> {
                let mut map = Map::new();
                $(map.insert(stringify!($n_name).into(), self.$n_name.to_value());)*
                map
            }

            fn set(&mut self, name: &str, value: &Value) -> Option<()> {
                match name {
                    $(stringify!($n_name) => self.$n_name = Setting::from_value(value)?,)*
                    _ => return None,
                }
                Some(())
            }
        }
    };
}

/// The largest integer a JS number holds exactly (`Number.MAX_SAFE_INTEGER`),
/// so a seed or a step count survives the page.
pub const MAX_SAFE_INTEGER: u64 = (1 << 53) - 1;

/// The most A3C workers a run simulates (`a3c_workers`), and so the most a
/// session's A3C companion has.
pub const MAX_A3C_WORKERS: usize = 64;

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

settings! {
    /// Every setting of a training run. The defaults are the tutorial's
    /// `A2CAgent` and `train_a2c` (the `seed` preset) but for one:
    /// `bootstrap_truncated` is on, because a time-out is not a failure (the
    /// pole was still up) and V should not learn that it is; set it to false
    /// to reproduce the tutorial exactly.
    pub struct Config {
        n_envs: usize = 8, Kind::Int { min: 1, max: 256 },
            "CartPole copies stepped in lockstep; an update learns from n_envs × n_steps transitions (n_envs whole episodes when advantage is mc or mc_baseline).";
        n_steps: usize = 5, Kind::Int { min: 1, max: 2048 },
            "Steps collected in every environment before each update (unused when advantage is mc or mc_baseline).";
        gamma: f64 = 0.99, unit(false),
            "Discount factor γ: how much a reward one step later is worth.";
        gae_lambda: f64 = 0.95, unit(false),
            "GAE λ: 0 gives the one-step TD advantage, 1 the discounted return minus V.";
        advantage: AdvantageKind = AdvantageKind::Gae, Kind::Choice(AdvantageKind::NAMES),
            "gae (A2C), mc (REINFORCE: the episode's discounted return G_t, the critic not trained) or mc_baseline (G_t − V(s_t), the critic learning G_t); the mc modes learn from one whole episode per env, so n_steps and gae_lambda do not apply.";
        value_coef: f64 = 0.5, non_negative(false),
            "c1, the weight of the value loss MSE(V, R) in the total loss.";
        entropy_coef: f64 = 0.01, non_negative(false),
            "c2, the weight of the entropy bonus that keeps the policy exploring.";
        max_grad_norm: f64 = 0.5, non_negative(true),
            "Gradients are scaled down to at most this global L2 norm; a huge value means no clipping.";
        lr: f64 = 3e-4, unit(true),
            "Learning rate of the optimiser.";
        optimizer: OptimizerKind = OptimizerKind::Adam, Kind::Choice(OptimizerKind::NAMES),
            "adam (the tutorial's) or rmsprop (Stable-Baselines3's A2C).";
        adam_eps: f64 = 1e-8, unit(true),
            "Adam's ε, added to the denominator for numerical stability.";
        rmsprop_alpha: f64 = 0.99, unit(false),
            "RMSprop's smoothing constant for the running average of squared gradients.";
        rmsprop_eps: f64 = 1e-5, unit(true),
            "RMSprop's ε, added to the denominator for numerical stability.";
        normalize_advantage: bool = true, Kind::Bool,
            "Rescale each batch's advantages to mean 0 and standard deviation 1, as the tutorial does.";
        bootstrap_truncated: bool = true, Kind::Bool,
            "At the 500-step time limit, bootstrap from V of the final observation; off treats it as a failure, as the tutorial does.";
        actor_lr: Option<f64> = None, Kind::Optional(&unit(true)),
            "When set, the actor's own parameters learn at this rate instead of lr (shared ones stay at lr).";
        critic_lr: Option<f64> = None, Kind::Optional(&unit(true)),
            "When set, the critic's own parameters learn at this rate instead of lr (shared ones stay at lr).";
        critic_updates: usize = 1, Kind::Int { min: 1, max: 100 },
            "k > 1: each update takes k optimiser steps on c1·L_V, then one on L_π − c2·H, on the same batch.";
        target_tau: Option<f64> = None, Kind::Optional(&unit(true)),
            "When set, V(s_{t+1}) in GAE comes from a target copy of the critic, soft-updated by τ after each update.";
        entropy_coef_final: Option<f64> = None, Kind::Optional(&non_negative(false)),
            "When set, the entropy coefficient goes linearly from entropy_coef to this over entropy_decay_steps env steps.";
        entropy_decay_steps: u64 = 0, Kind::Int { min: 0, max: MAX_SAFE_INTEGER },
            "Env steps over which the entropy coefficient decays to entropy_coef_final.";
        diagnostics_every: u64 = 10, Kind::Int { min: 1, max: 1_000_000 },
            "Updates between measurements of grad_cosine, which costs two extra backward passes.";
        a3c_workers: usize = 0, Kind::Int { min: 0, max: MAX_A3C_WORKERS as u64 },
            "0 is A2C; w > 0 simulates A3C: w workers, each with its own n_envs envs, whose gradients arrive up to w − 1 updates stale.";
    }

    /// The keys of a network alone: what the JS `Network` accepts. The
    /// defaults are the tutorial's `ActorCriticNetwork` (shared, 256 wide,
    /// ReLU), the widths of its `HybridActorCritic`, and the seed of its
    /// `train_a2c`.
    pub struct NetworkConfig {
        architecture: Architecture = Architecture::Shared, Kind::Choice(Architecture::NAMES),
            "shared trunk with two heads, separate actor and critic networks, or hybrid (shared encoder, separate layers).";
        hidden_dim: usize = 256, WIDTH,
            "Width of the hidden layers of the shared and separate networks.";
        shared_dim: usize = 128, WIDTH,
            "Width of the hybrid network's shared encoder.";
        separate_dim: usize = 64, WIDTH,
            "Width of the hybrid network's actor and critic layers.";
        activation: Activation = Activation::Relu, Kind::Choice(Activation::NAMES),
            "Hidden-layer nonlinearity: relu (the tutorial's) or tanh (Stable-Baselines3's).";
        seed: u64 = 42, Kind::Int { min: 0, max: MAX_SAFE_INTEGER },
            "Seeds the weights, the environments and the action sampling: same seed, same run, on every platform.";
    }
}

impl Config {
    /// The most steps one env takes in an update: `n_steps`, or a whole
    /// episode's time limit in the mc modes.
    pub fn rollout_steps(&self) -> usize {
        if self.advantage.whole_episodes() {
            crate::env::MAX_EPISODE_STEPS as usize
        } else {
            self.n_steps
        }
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
}

/// Every key, in the order the page shows them.
pub fn fields() -> &'static [Field] {
    FIELDS
}

/// When another key's value makes key `name` moot (it stays in the config,
/// so full configs, checkpoints and links keep working, but nothing reads
/// it): `{key, values, why}`. The whole-episode advantage modes collect no
/// rollouts of `n_steps` and estimate no GAE.
fn moot_when(name: &str) -> Option<Value> {
    match name {
        "n_steps" | "gae_lambda" => {
            let values: Vec<&str> = AdvantageKind::VARIANTS.iter().filter(|k| k.whole_episodes()).map(|k| k.name()).collect();
            let why = "learns from one whole episode per env, not from rollouts of n_steps";
            Some(serde_json::json!({ "key": "advantage", "values": values, "why": why }))
        }
        _ => None,
    }
}

/// [`fields`] as JSON for the page: for each key its `name`, `type`
/// ("integer", "number", "boolean" or "string"), `default`, `accepts` (the
/// range in words), `min`/`max` (and `min_exclusive`) or `choices`,
/// `nullable` (null turns the setting off), `network`, `doc`, and for a key
/// another can make moot, `moot_when` (see [`moot_when`]).
pub fn fields_json() -> Value {
    let defaults = Config::default().to_json_map();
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
        if let Some(moot) = moot_when(f.name) {
            m.insert("moot_when".into(), moot);
        }
        Value::Object(m)
    };
    Value::Array(FIELDS.iter().map(describe).collect())
}
