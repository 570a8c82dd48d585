//! What the learner reports after each update, under the tutorial's names.
//! Every metric is declared once, in the table at the bottom of this file:
//! its name, Rust type, unit, the page's chart it is drawn on, whether a
//! checkpoint keeps it, and a one-line doc. The struct, the names and numbers
//! of the JSON object, the CSV and the page's arrays, the checkpoint's state
//! and the page's chart list (`metricFields()`) all come from that table.
use serde_json::{Map, Value};
use std::collections::VecDeque;
use crate::autodiff::Params;
use crate::error::{Error, Result};
use crate::snapshot::{Reader, Snapshot, Writer};

/// How many finished episodes `mean_reward` and `mean_length` average over.
pub const RECENT_EPISODES: usize = 100;
/// CartPole-v1's solved threshold (Gymnasium's `reward_threshold`): a mean
/// return of at least this over the last [`RECENT_EPISODES`] finished episodes.
pub const SOLVED_MEAN: f64 = 475.0;

/// How many of the latest optimiser steps `grad_clip_fraction` counts.
pub const CLIP_WINDOW: usize = 100;

/// The keys of the per-layer gradient norms in the JSON object, and the
/// prefixes of their columns (`layer_grad_norms.<layer>`,
/// `value_layer_grad_norms.<layer>`) in flat tables, in that order.
pub const LAYER_GRAD_NORMS: &str = "layer_grad_norms";
pub const VALUE_LAYER_GRAD_NORMS: &str = "value_layer_grad_norms";

/// One metric, as the page and the docs show it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MetricField {
    pub name: &'static str,
    /// What one unit of it is ("" for a pure number).
    pub unit: &'static str,
    /// The page's chart it is drawn on; none for a metric no chart plots.
    pub chart: Option<&'static str>,
    /// Whether a checkpoint keeps it. A diagnostic measured on some updates
    /// only belongs to the update that measured it, so a resumed run starts
    /// without it.
    pub kept: bool,
    pub doc: &'static str,
}

/// A metric's value as the update computed it (an f32 loss stays f32), for
/// the JSON object, the CSV row and the page's array.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Number {
    F32(f32),
    F64(f64),
    Int(u64),
    Missing,
}

impl Number {
    /// As a JS number: an f32 becomes the f64 of the same value, a missing one NaN.
    pub fn to_f64(self) -> f64 {
        match self {
            Number::F32(x) => x as f64,
            Number::F64(x) => x,
            Number::Int(x) => x as f64,
            Number::Missing => f64::NAN,
        }
    }

    fn to_json(self) -> Value {
        match self {
            Number::F32(x) => Value::from(x as f64),
            Number::F64(x) => Value::from(x),
            Number::Int(x) => Value::from(x),
            Number::Missing => Value::Null,
        }
    }
}

/// The Rust types a metric can have: how each reads as a [`Number`] and is
/// written to and read from a checkpoint's state.
trait Reading {
    fn number(&self) -> Number;
    fn save(&self, w: &mut Writer);
    fn load(&mut self, r: &mut Reader) -> Result<()>;
}

/// `Reading` for a plain number: its [`Number`] variant and its `Writer` and `Reader` methods.
macro_rules! plain_reading {
    ($($ty:ty: $variant:ident, $io:ident;)*) => {$(
        impl Reading for $ty {
            fn number(&self) -> Number {
                Number::$variant(*self)
            }
            fn save(&self, w: &mut Writer) {
                w.$io(*self);
            }
            fn load(&mut self, r: &mut Reader) -> Result<()> {
                *self = r.$io()?;
                Ok(())
            }
        }
    )*};
}

plain_reading! {
    f32: F32, f32;
    f64: F64, f64;
    u64: Int, u64;
}

impl Reading for Option<f64> {
    fn number(&self) -> Number {
        self.map_or(Number::Missing, Number::F64)
    }
    fn save(&self, w: &mut Writer) {
        w.opt_f64(*self);
    }
    fn load(&mut self, r: &mut Reader) -> Result<()> {
        *self = r.opt_f64()?;
        Ok(())
    }
}

/// Declares the metrics: a row `name: Type, "unit", chart, kept, "doc";` per
/// metric, in the order of the CSV's columns.
macro_rules! metrics {
    (
        $(#[$doc:meta])*
        pub struct Metrics {
            $($name:ident: $ty:ty, $unit:literal, $chart:expr, $kept:expr, $mdoc:literal;)*
        }
    ) => {
        $(#[$doc])*
        #[derive(Clone, Debug, Default, PartialEq)]
        pub struct Metrics {
            $(#[doc = $mdoc] pub $name: $ty,)*
            /// The gradient norm of each layer (weight and bias) before
            /// clipping, in the order of [`layer_names`], of the update's last
            /// step: the step on the whole loss, or with `critic_updates` > 1
            /// the policy step, whose loss L_π − c2·H leaves the critic's own
            /// layers at 0.
            pub layer_grad_norms: Vec<(String, f32)>,
            /// With `critic_updates` > 1, the same for the last value step,
            /// whose loss c1·L_V leaves the actor's own layers at 0; else empty.
            pub value_layer_grad_norms: Vec<(String, f32)>,
        }

        /// Every metric, in the order of the CSV's columns.
        pub const METRIC_FIELDS: &[MetricField] = &[
            $(MetricField { name: stringify!($name), unit: $unit, chart: $chart, kept: $kept, doc: $mdoc },)*
        ];

        impl Metrics {
            /// The names, in CSV column order.
            pub const NAMES: [&'static str; METRIC_FIELDS.len()] = [$(stringify!($name)),*];

            /// The values of [`Metrics::NAMES`], name for name.
            pub fn numbers(&self) -> [Number; METRIC_FIELDS.len()] {
                [$(self.$name.number()),*]
            }

            /// The metric of this name, to be read from a checkpoint.
            fn reading_mut(&mut self, name: &str) -> Option<&mut dyn Reading> {
                match name {
                    $(stringify!($name) => Some(&mut self.$name),)*
                    _ => None,
                }
            }

            /// Every metric, in the order of [`METRIC_FIELDS`], to be written to a checkpoint.
            fn readings(&self) -> [&dyn Reading; METRIC_FIELDS.len()] {
                [$(&self.$name),*]
            }
        }
    };
}

/// The metrics a version-3 checkpoint holds, in its order (the state then
/// had no names).
const V3_ORDER: [&str; 15] = [
    "policy_loss",
    "value_loss",
    "entropy",
    "grad_norm",
    "total_loss",
    "global_step",
    "updates",
    "episodes",
    "mean_reward",
    "mean_length",
    "explained_variance",
    "grad_cosine",
    "grad_clip_fraction",
    "fps",
    "entropy_coef",
];

impl Metrics {
    /// [`Metrics::numbers`], then the gradient norm of each of the network's
    /// `layers` layers, then each layer's of the last value step (each missing
    /// where the update did not measure it).
    pub fn row(&self, layers: usize) -> impl Iterator<Item = Number> + '_ {
        let numbers = self.numbers().into_iter();
        numbers.chain(padded(&self.layer_grad_norms, layers)).chain(padded(&self.value_layer_grad_norms, layers))
    }

    /// A JSON object; a missing mean is `null`, and an f32 becomes the f64 of the same value.
    pub fn to_json(&self) -> Value {
        let mut map: Map<String, Value> =
            Self::NAMES.iter().zip(self.numbers()).map(|(name, n)| (name.to_string(), n.to_json())).collect();
        for (key, norms) in [(LAYER_GRAD_NORMS, &self.layer_grad_norms), (VALUE_LAYER_GRAD_NORMS, &self.value_layer_grad_norms)] {
            let layers = norms.iter().map(|(n, g)| (n.clone(), Value::from(*g as f64)));
            map.insert(key.to_string(), Value::Object(layers.collect()));
        }
        Value::Object(map)
    }

    /// Everything but `fps`, which measures the machine rather than the run.
    pub fn deterministic_part(&self) -> Metrics {
        Metrics { fps: 0.0, ..self.clone() }
    }

    /// Into a checkpoint's state: each kept metric by name, so a metric
    /// added later needs no new format; then the layer norms.
    pub fn save(&self, w: &mut Writer) {
        w.u64(METRIC_FIELDS.iter().filter(|f| f.kept).count() as u64);
        for (field, reading) in METRIC_FIELDS.iter().zip(self.readings()) {
            if field.kept {
                w.str(field.name);
                reading.save(w);
            }
        }
        self.save_layer_norms(w);
    }

    /// From a checkpoint's state of `version`: 1 and 2 hold the metrics of
    /// [`V3_ORDER`] but `grad_clip_fraction`, and the layer norms of the
    /// policy step alone; 3 those of [`V3_ORDER`]; neither has names. A metric
    /// the state does not hold keeps its value.
    pub fn load(&mut self, r: &mut Reader, version: u64) -> Result<()> {
        if version <= 3 {
            for name in V3_ORDER.into_iter().filter(|&name| version == 3 || name != "grad_clip_fraction") {
                self.reading_mut(name).expect("every version-3 metric is a metric").load(r)?;
            }
        } else {
            for _ in 0..r.len(None, METRIC_FIELDS.len())? {
                let name = r.str()?;
                let kept = METRIC_FIELDS.iter().any(|f| f.kept && f.name == name);
                match self.reading_mut(&name) {
                    Some(reading) if kept => reading.load(r)?,
                    _ => return Err(Error::new(format!("checkpoint: the state holds \"{name}\", which is no metric a checkpoint keeps"))),
                }
            }
        }
        self.load_layer_norms(r, if version <= 2 { 1 } else { 2 })
    }

    fn save_layer_norms(&self, w: &mut Writer) {
        for norms in [&self.layer_grad_norms, &self.value_layer_grad_norms] {
            w.u64(norms.len() as u64);
            for (name, norm) in norms {
                w.str(name);
                w.f32(*norm);
            }
        }
    }

    /// The first `lists` of the policy step's and the last value step's layer norms.
    fn load_layer_norms(&mut self, r: &mut Reader, lists: usize) -> Result<()> {
        for norms in [&mut self.layer_grad_norms, &mut self.value_layer_grad_norms].into_iter().take(lists) {
            let n = r.len(None, 1 << 16)?;
            *norms = (0..n).map(|_| Ok((r.str()?, r.f32()?))).collect::<Result<_>>()?;
        }
        Ok(())
    }
}

/// Every metric as JSON, in column order: `{name, unit, chart, kept, doc}`,
/// `chart` null for a metric no chart plots.
pub fn fields_json() -> Value {
    let field = |f: &MetricField| {
        serde_json::json!({ "name": f.name, "unit": f.unit, "chart": f.chart, "kept": f.kept, "doc": f.doc })
    };
    Value::Array(METRIC_FIELDS.iter().map(field).collect())
}

/// `layers` norms: those given, then missing ones.
fn padded(norms: &[(String, f32)], layers: usize) -> impl Iterator<Item = Number> + '_ {
    norms.iter().map(|&(_, g)| Number::F32(g)).chain(std::iter::repeat(Number::Missing)).take(layers)
}

/// The returns and lengths of the most recent finished episodes.
#[derive(Clone, Debug, Default)]
pub struct RecentEpisodes {
    episodes: VecDeque<(f32, u32)>,
}

impl RecentEpisodes {
    pub fn push(&mut self, reward: f32, length: u32) {
        if self.episodes.len() == RECENT_EPISODES {
            self.episodes.pop_front();
        }
        self.episodes.push_back((reward, length));
    }

    /// Mean reward and mean length, or none before the first episode.
    pub fn means(&self) -> (Option<f64>, Option<f64>) {
        let n = self.episodes.len();
        (mean(self.episodes.iter().map(|e| e.0 as f64), n), mean(self.episodes.iter().map(|e| e.1 as f64), n))
    }
}

/// Whether each of the last [`CLIP_WINDOW`] optimiser steps clipped its gradient.
#[derive(Clone, Debug, Default)]
pub struct ClipWindow {
    clipped: VecDeque<bool>,
}

impl ClipWindow {
    pub fn push(&mut self, clipped: bool) {
        if self.clipped.len() == CLIP_WINDOW {
            self.clipped.pop_front();
        }
        self.clipped.push_back(clipped);
    }

    /// The fraction of the steps held that clipped; none before the first.
    pub fn fraction(&self) -> Option<f64> {
        let n = self.clipped.len();
        mean(self.clipped.iter().map(|&c| if c { 1.0 } else { 0.0 }), n)
    }
}

/// `mean_reward` as it stood after each episode from index `first` on, given
/// every finished episode's reward in order: the same window and the same
/// sum as [`RecentEpisodes::means`], so the last equals the metric's bits.
pub fn mean_rewards_since(rewards: &[f32], first: usize) -> Vec<f64> {
    (first..rewards.len())
        .map(|k| {
            let window = &rewards[(k + 1).saturating_sub(RECENT_EPISODES)..=k];
            mean(window.iter().map(|&r| r as f64), window.len()).unwrap_or(f64::NAN)
        })
        .collect()
}

/// 1 − Var(R − V)/Var(R), in f64: 1 for a perfect critic, 0 for one no
/// better than the mean return, negative for a worse one; none when Var(R) is 0.
/// The batch's `explained_variance`, and the value-vs-return scatter's.
pub fn explained_variance(returns: &[f32], values: &[f32]) -> Option<f64> {
    let var = |xs: &mut dyn Iterator<Item = f64>| {
        let xs: Vec<f64> = xs.collect();
        let mean = xs.iter().sum::<f64>() / xs.len() as f64;
        xs.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / xs.len() as f64
    };
    let var_r = var(&mut returns.iter().map(|&r| r as f64));
    let var_err = var(&mut returns.iter().zip(values).map(|(&r, &v)| r as f64 - v as f64));
    (var_r > 0.0).then(|| 1.0 - var_err / var_r)
}

/// The mean of `n` numbers summed in order; none when there are none.
fn mean(xs: impl Iterator<Item = f64>, n: usize) -> Option<f64> {
    (n > 0).then(|| xs.sum::<f64>() / n as f64)
}

/// The layer a parameter belongs to: a layer's weight and bias
/// (`actor.0.weight`, `actor.0.bias`) share the name before their last dot.
pub fn layer_of(param: &str) -> &str {
    param.rsplit_once('.').map_or(param, |(layer, _)| layer)
}

/// The layers of a network, in parameter order.
pub fn layer_names(params: &Params) -> Vec<String> {
    let mut layers: Vec<String> = Vec::new();
    for id in params.ids() {
        let layer = layer_of(params.name(id));
        if layers.last().is_none_or(|l| l != layer) {
            layers.push(layer.to_string());
        }
    }
    layers
}

impl Snapshot for ClipWindow {
    fn save(&self, w: &mut Writer) {
        w.u64(self.clipped.len() as u64);
        for &c in &self.clipped {
            w.bool(c);
        }
    }
    fn load(&mut self, r: &mut Reader) -> Result<()> {
        let n = r.len(None, CLIP_WINDOW)?;
        self.clipped = (0..n).map(|_| r.bool()).collect::<Result<_>>()?;
        Ok(())
    }
}

impl Snapshot for RecentEpisodes {
    fn save(&self, w: &mut Writer) {
        w.u64(self.episodes.len() as u64);
        for &(reward, length) in &self.episodes {
            w.f32(reward);
            w.u64(length as u64);
        }
    }
    fn load(&mut self, r: &mut Reader) -> Result<()> {
        let n = r.len(None, RECENT_EPISODES)?;
        self.episodes = (0..n).map(|_| Ok((r.f32()?, r.u64()?.min(u32::MAX as u64) as u32))).collect::<Result<_>>()?;
        Ok(())
    }
}

metrics! {
    /// One update's metrics. Losses are the f32 values the update computed.
    pub struct Metrics {
        global_step: u64, "env steps", None, true,
            "Env steps taken so far, over all envs.";
        updates: u64, "updates", None, true,
            "Updates made so far.";
        episodes: u64, "episodes", None, true,
            "Episodes finished so far, over all envs.";
        mean_reward: Option<f64>, "reward", None, true,
            "Mean return of the last 100 finished episodes (RECENT_EPISODES); none before the first.";
        mean_length: Option<f64>, "env steps", None, true,
            "Mean length of the last 100 finished episodes; none before the first.";
        solved_at: Option<f64>, "env steps", None, true,
            "The env steps after the update in which the mean return of the last 100 finished episodes first reached 475, CartPole-v1's solved threshold; none before.";
        policy_loss: f32, "", Some("losses"), true,
            "L_π = −mean(log π(a_t|s_t)·Â_t) over the update's batch.";
        value_loss: f32, "", Some("losses"), true,
            "L_V = mean((V(s_t) − R_t)²) over the update's batch.";
        entropy: f32, "nats", Some("entropy"), true,
            "H = mean entropy of π(·|s_t) over the update's batch.";
        grad_norm: f32, "", Some("grad_norm"), true,
            "The gradient's L2 norm before clipping, of the update's last step.";
        total_loss: f32, "", None, true,
            "L = L_π + c1·L_V − c2·H.";
        fps: f64, "env steps / s", None, true,
            "Env steps per second of compute: only the time spent in the updates counts, not the page's pace or pauses, so it is above the page's wall-clock steps/s.";
        entropy_coef: f64, "", Some("entropy_coef"), true,
            "The entropy coefficient c2 this update used (it follows the schedule, if any).";
        explained_variance: Option<f64>, "", Some("ev_cosine"), true,
            "1 − Var(R − V)/Var(R) over the update's batch; none when the returns do not vary.";
        grad_cosine: Option<f64>, "", Some("ev_cosine"), true,
            "Cosine between the gradients of the policy part and of the value part of the loss on the shared parameters, from the latest measurement (every diagnostics_every updates); none for separate networks.";
        pg_variance: Option<f64>, "", Some("pg_variance"), false,
            "The spread of the policy gradient over 4 parts of the batch split by env, (1/3)·Σ‖g_k − ḡ‖², every diagnostics_every updates; none on the other updates and when n_envs is not a multiple of 4.";
        grad_clip_fraction: Option<f64>, "", Some("grad_norm"), true,
            "The fraction of the last 100 optimiser steps (CLIP_WINDOW; all of them while there are fewer) whose gradient norm exceeded max_grad_norm, each of an update's k + 1 steps counting when critic_updates is k > 1; none before the first step.";
        approx_kl: Option<f64>, "nats", Some("approx_kl"), false,
            "How far the policy step moved π: the mean over the update's batch of KL(π_before ‖ π_after), every diagnostics_every updates; none on the other updates.";
    }
}
