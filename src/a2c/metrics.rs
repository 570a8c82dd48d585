//! What the learner reports after each update, under the tutorial's names.
use serde_json::{Map, Value};
use std::collections::VecDeque;
use crate::autodiff::Params;
use crate::error::Result;
use crate::snapshot::{Reader, Snapshot, Writer};

/// How many finished episodes `mean_reward` and `mean_length` average over.
pub const RECENT_EPISODES: usize = 100;

/// How many of the latest optimiser steps `grad_clip_fraction` counts.
pub const CLIP_WINDOW: usize = 100;

/// The keys of the per-layer gradient norms in the JSON object, and the
/// prefixes of their columns (`layer_grad_norms.<layer>`,
/// `value_layer_grad_norms.<layer>`) in flat tables, in that order.
pub const LAYER_GRAD_NORMS: &str = "layer_grad_norms";
pub const VALUE_LAYER_GRAD_NORMS: &str = "value_layer_grad_norms";

/// One update's metrics. Losses are the f32 values the update computed.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Metrics {
    pub policy_loss: f32,
    pub value_loss: f32,
    pub entropy: f32,
    pub grad_norm: f32,
    pub total_loss: f32,
    pub global_step: u64,
    pub updates: u64,
    pub episodes: u64,
    /// Mean return of the last [`RECENT_EPISODES`] finished episodes; none before the first.
    pub mean_reward: Option<f64>,
    pub mean_length: Option<f64>,
    /// Env steps per second of time spent training (pauses do not count).
    pub fps: f64,
    /// The entropy coefficient this update used (it follows the schedule, if any).
    pub entropy_coef: f64,
    /// 1 − Var(R − V)/Var(R) over the update's batch; none when the returns do not vary.
    pub explained_variance: Option<f64>,
    /// Cosine between the gradients of the policy part and of the value part
    /// of the loss on the shared parameters, from the latest measurement;
    /// none for separate networks.
    pub grad_cosine: Option<f64>,
    /// The spread of the policy gradient over 4 parts of the batch split by
    /// env, every `diagnostics_every` updates (see `Trainer` diagnostics);
    /// none on the other updates and when n_envs is not a multiple of 4. It
    /// belongs to the update that measured it, so a checkpoint leaves it out.
    pub pg_variance: Option<f64>,
    /// The fraction of the last [`CLIP_WINDOW`] optimiser steps (of all of
    /// them while there are fewer) whose gradient norm exceeded
    /// `max_grad_norm`, so that clipping scaled the gradient down; each of an
    /// update's k + 1 steps counts when `critic_updates` is k > 1. None before
    /// the first step.
    pub grad_clip_fraction: Option<f64>,
    /// The gradient norm of each layer (weight and bias) before clipping, in
    /// the order of [`layer_names`], of the update's last step: the step on
    /// the whole loss, or with `critic_updates` > 1 the policy step, whose
    /// loss L_π − c2·H leaves the critic's own layers at 0.
    pub layer_grad_norms: Vec<(String, f32)>,
    /// With `critic_updates` > 1, the same for the last value step, whose
    /// loss c1·L_V leaves the actor's own layers at 0; else empty.
    pub value_layer_grad_norms: Vec<(String, f32)>,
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
}

impl Metrics {
    /// The names, in CSV column order.
    pub const NAMES: [&'static str; 16] = [
        "global_step",
        "updates",
        "episodes",
        "mean_reward",
        "mean_length",
        "policy_loss",
        "value_loss",
        "entropy",
        "grad_norm",
        "total_loss",
        "fps",
        "entropy_coef",
        "explained_variance",
        "grad_cosine",
        "pg_variance",
        "grad_clip_fraction",
    ];

    /// The values of [`Metrics::NAMES`], name for name.
    pub fn numbers(&self) -> [Number; 16] {
        let opt = |v: Option<f64>| v.map_or(Number::Missing, Number::F64);
        [
            Number::Int(self.global_step),
            Number::Int(self.updates),
            Number::Int(self.episodes),
            opt(self.mean_reward),
            opt(self.mean_length),
            Number::F32(self.policy_loss),
            Number::F32(self.value_loss),
            Number::F32(self.entropy),
            Number::F32(self.grad_norm),
            Number::F32(self.total_loss),
            Number::F64(self.fps),
            Number::F64(self.entropy_coef),
            opt(self.explained_variance),
            opt(self.grad_cosine),
            opt(self.pg_variance),
            opt(self.grad_clip_fraction),
        ]
    }

    /// [`Metrics::numbers`], then the gradient norm of each of the network's
    /// `layers` layers, then each layer's of the last value step (each missing
    /// where the update did not measure it).
    pub fn row(&self, layers: usize) -> impl Iterator<Item = Number> + '_ {
        let numbers = self.numbers().into_iter();
        numbers.chain(padded(&self.layer_grad_norms, layers)).chain(padded(&self.value_layer_grad_norms, layers))
    }

    /// A JSON object; a missing mean is `null`, and an f32 becomes the f64 of the same value.
    pub fn to_json(&self) -> Value {
        let mut map = Map::new();
        for (name, n) in Self::NAMES.iter().zip(self.numbers()) {
            let v = match n {
                Number::F32(x) => Value::from(x as f64),
                Number::F64(x) => Value::from(x),
                Number::Int(x) => Value::from(x),
                Number::Missing => Value::Null,
            };
            map.insert(name.to_string(), v);
        }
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

impl Snapshot for Metrics {
    fn save(&self, w: &mut Writer) {
        for x in [self.policy_loss, self.value_loss, self.entropy, self.grad_norm, self.total_loss] {
            w.f32(x);
        }
        for n in [self.global_step, self.updates, self.episodes] {
            w.u64(n);
        }
        for x in [self.mean_reward, self.mean_length, self.explained_variance, self.grad_cosine, self.grad_clip_fraction] {
            w.opt_f64(x);
        }
        w.f64(self.fps);
        w.f64(self.entropy_coef);
        for norms in [&self.layer_grad_norms, &self.value_layer_grad_norms] {
            w.u64(norms.len() as u64);
            for (name, norm) in norms {
                w.str(name);
                w.f32(*norm);
            }
        }
    }
    fn load(&mut self, r: &mut Reader) -> Result<()> {
        for x in [&mut self.policy_loss, &mut self.value_loss, &mut self.entropy, &mut self.grad_norm, &mut self.total_loss] {
            *x = r.f32()?;
        }
        for n in [&mut self.global_step, &mut self.updates, &mut self.episodes] {
            *n = r.u64()?;
        }
        for x in [
            &mut self.mean_reward,
            &mut self.mean_length,
            &mut self.explained_variance,
            &mut self.grad_cosine,
            &mut self.grad_clip_fraction,
        ] {
            *x = r.opt_f64()?;
        }
        self.fps = r.f64()?;
        self.entropy_coef = r.f64()?;
        for norms in [&mut self.layer_grad_norms, &mut self.value_layer_grad_norms] {
            let n = r.len(None, 1 << 16)?;
            *norms = (0..n).map(|_| Ok((r.str()?, r.f32()?))).collect::<Result<_>>()?;
        }
        Ok(())
    }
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
