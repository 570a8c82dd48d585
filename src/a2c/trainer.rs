//! The tutorial's A2C box: collect a rollout, estimate advantages with GAE,
//! one gradient step on L = L_π + c1·L_V − c2·H; with the tutorial's remedies
//! as options: per-part learning rates, several critic steps, a target critic,
//! an entropy schedule, and A3C's stale gradients simulated deterministically.
use super::config::{Config, OptimizerKind};
use super::gae::normalize_advantages;
use super::metrics::{Metrics, RecentEpisodes};
use super::rollout::{Collector, FinishedEpisode, RolloutBuffer};
use crate::autodiff::{ParamId, Params, Tape, Var};
use crate::error::{Error, Result};
use crate::nn::{ActorCritic, Role, N_ACTIONS, OBS_DIM};
use crate::optim::{clip_grad_norm, Optimizer};
use crate::snapshot::{Reader, Snapshot, Writer};
use serde_json::{json, Value};

/// The loss terms of one update, as the tutorial names them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Losses {
    pub policy_loss: f32,
    pub value_loss: f32,
    pub entropy: f32,
    pub total_loss: f32,
    pub grad_norm: f32,
}

/// A batch given by hand (see [`Trainer::update_from_batch`]).
#[derive(Clone, Copy)]
pub struct Batch<'a> {
    /// B observations of 4 floats, sample after sample.
    pub obs: &'a [f32],
    pub actions: &'a [usize],
    pub advantages: &'a [f32],
    pub returns: &'a [f32],
}

/// The loss recorded on a tape: its two parts and the total.
struct LossVars {
    /// L_π − c2·H
    policy_part: Var,
    /// c1·L_V
    value_part: Var,
    total: Var,
    losses: Losses,
    /// V(s) of the batch, for the explained variance.
    values: Var,
}

/// Which parameters a step moves.
#[derive(Clone, Copy, PartialEq)]
enum Part {
    All,
    /// The critic's own and the shared parameters.
    Value,
    /// The actor's own and the shared parameters.
    Policy,
}

impl Part {
    fn moves(self, role: Role) -> bool {
        match self {
            Part::All => true,
            Part::Value => role != Role::Actor,
            Part::Policy => role != Role::Critic,
        }
    }
}

#[derive(Clone, Debug)]
pub struct Trainer {
    config: Config,
    net: ActorCritic,
    optimizer: Optimizer,
    /// A soft-updated copy of the network whose V bootstraps GAE (`target_tau`).
    target: Option<ActorCritic>,
    /// One collector for A2C; one per simulated A3C worker.
    collectors: Vec<Collector>,
    /// The parameters each A3C worker copied when it started its rollout.
    snapshots: Vec<ActorCritic>,
    buf: RolloutBuffer,
    tape: Tape,
    metrics: Metrics,
    recent: RecentEpisodes,
    episode_rewards: Vec<f32>,
    seconds_training: f64,
    /// Set when an update met a non-finite loss or gradient: training stops until `reset`.
    diverged: Option<String>,
}

impl Trainer {
    pub fn new(config: Config) -> Result<Trainer> {
        config.validate()?;
        let seed = config.network.seed;
        let net = ActorCritic::new(config.network.shape(), seed)?;
        let optimizer = match config.optimizer {
            OptimizerKind::Adam => Optimizer::adam(&net.params, config.adam_eps),
            OptimizerKind::RmsProp => Optimizer::rmsprop(&net.params, config.rmsprop_alpha, config.rmsprop_eps),
        };
        // Worker i's envs are seeded after worker i − 1's, so no two envs share a seed.
        let workers = config.a3c_workers.max(1);
        let collectors = (0..workers)
            .map(|i| {
                let env_seed = seed.wrapping_add((i * config.n_envs) as u64);
                Collector::new(config.n_envs, config.n_steps, env_seed, config.bootstrap_truncated)
            })
            .collect::<Result<_>>()?;
        let snapshots = if config.a3c_workers > 0 { vec![net.clone(); workers] } else { Vec::new() };
        Ok(Trainer {
            buf: RolloutBuffer::new(config.n_steps, config.n_envs),
            target: config.target_tau.map(|_| net.clone()),
            metrics: Metrics { entropy_coef: config.entropy_coef, ..Metrics::default() },
            config,
            net,
            optimizer,
            collectors,
            snapshots,
            tape: Tape::new(),
            recent: RecentEpisodes::default(),
            episode_rewards: Vec::new(),
            seconds_training: 0.0,
            diverged: None,
        })
    }

    /// Starts afresh with the same config: new network, envs and optimiser from the seed.
    pub fn reset(&mut self) -> Result<()> {
        *self = Trainer::new(self.config.clone())?;
        Ok(())
    }

    pub fn config(&self) -> &Config {
        &self.config
    }

    pub fn network(&self) -> &ActorCritic {
        &self.net
    }

    pub fn metrics(&self) -> &Metrics {
        &self.metrics
    }

    /// The optimiser, for reading its per-parameter step counts.
    pub fn optimizer(&self) -> &Optimizer {
        &self.optimizer
    }

    /// The reward of every finished episode, in the order they finished.
    pub fn episode_rewards(&self) -> &[f32] {
        &self.episode_rewards
    }

    /// Env 0's states, π and V over its last rollout (see [`super::rollout::Observers`]).
    pub fn env0_trace(&self) -> &[f32] {
        &self.collectors[0].observers.env0_trace
    }

    /// The episodes finished since the last call (at most the last 64 of each worker).
    pub fn take_episodes(&mut self) -> Vec<FinishedEpisode> {
        self.collectors.iter_mut().flat_map(|c| c.observers.finished.drain(..)).collect()
    }

    pub fn env_state(&self, i: usize) -> Result<[f64; OBS_DIM]> {
        self.collectors[0].envs.state(i)
    }

    /// Loads weights (see [`ActorCritic::load_weights_json`]) and clears the
    /// optimiser's state, which belonged to the old weights. The target critic
    /// and the A3C workers start from the loaded weights too.
    pub fn load_weights_json(&mut self, json: &str) -> Result<()> {
        self.net.load_weights_json(json)?;
        self.optimizer.reset();
        for copy in self.target.iter_mut().chain(self.snapshots.iter_mut()) {
            copy.params.clone_from(&self.net.params);
        }
        Ok(())
    }

    fn check_running(&self) -> Result<()> {
        match &self.diverged {
            Some(msg) => Err(Error::new(msg.clone())),
            None => Ok(()),
        }
    }

    /// The entropy coefficient at the current env step: `entropy_coef`, or
    /// its linear decay to `entropy_coef_final` over `entropy_decay_steps`.
    fn entropy_coef_now(&self) -> f64 {
        let c = &self.config;
        match c.entropy_coef_final {
            None => c.entropy_coef,
            Some(last) if self.metrics.global_step >= c.entropy_decay_steps => last,
            Some(last) => {
                let progress = self.metrics.global_step as f64 / c.entropy_decay_steps as f64;
                c.entropy_coef - (c.entropy_coef - last) * progress
            }
        }
    }

    /// One rollout of n_steps × n_envs and one update (for A3C: the rollout
    /// and gradient of the next worker in round-robin order).
    pub fn update(&mut self) -> Result<&Metrics> {
        self.check_running()?;
        let start = clock::now();
        let worker = if self.snapshots.is_empty() { 0 } else { self.metrics.updates as usize % self.snapshots.len() };
        let Trainer { collectors, snapshots, net, target, buf, recent, episode_rewards, metrics, .. } = self;
        let acting = snapshots.get(worker).unwrap_or(net);
        collectors[worker].collect(acting, target.as_ref(), buf, |end| {
            recent.push(end.reward, end.length);
            episode_rewards.push(end.reward);
            metrics.episodes += 1;
        })?;
        self.buf.compute_gae(self.config.gamma as f32, self.config.gae_lambda as f32)?;
        let steps = (self.buf.n_steps * self.buf.n_envs) as u64;
        // The buffers move out for the update and back, so `learn` can borrow `self`.
        let buf = std::mem::replace(&mut self.buf, RolloutBuffer::new(0, 0));
        let batch = Batch { obs: &buf.obs, actions: &buf.actions, advantages: &buf.advantages, returns: &buf.returns };
        let result = self.learn(&batch, Some(worker).filter(|_| !self.snapshots.is_empty()));
        self.buf = buf;
        self.metrics.global_step += steps;
        self.seconds_training += clock::now() - start;
        self.finish_update(result)
    }

    /// Whole updates until at least `env_steps` more env steps are done.
    pub fn train(&mut self, env_steps: u64) -> Result<&Metrics> {
        self.check_running()?;
        let target = self.metrics.global_step + env_steps;
        while self.metrics.global_step < target {
            self.update()?;
        }
        Ok(&self.metrics)
    }

    /// Exactly one optimiser step of the loss on a batch given by hand
    /// (advantages normalised per the config), for checking the learner.
    pub fn update_from_batch(&mut self, batch: &Batch) -> Result<&Metrics> {
        self.check_running()?;
        check_batch(batch)?;
        let result = self.learn(batch, None);
        self.finish_update(result)
    }

    fn finish_update(&mut self, result: Result<Losses>) -> Result<&Metrics> {
        let losses = match result {
            Ok(l) => l,
            Err(e) => {
                self.diverged = Some(e.0.clone());
                return Err(e);
            }
        };
        if let (Some(tau), Some(target)) = (self.config.target_tau, self.target.as_mut()) {
            soft_update(&mut target.params, &self.net.params, tau as f32);
        }
        let m = &mut self.metrics;
        m.policy_loss = losses.policy_loss;
        m.value_loss = losses.value_loss;
        m.entropy = losses.entropy;
        m.total_loss = losses.total_loss;
        m.grad_norm = losses.grad_norm;
        m.updates += 1;
        (m.mean_reward, m.mean_length) = self.recent.means();
        m.fps = if self.seconds_training > 0.0 { m.global_step as f64 / self.seconds_training } else { 0.0 };
        Ok(&self.metrics)
    }

    /// Records the loss of `batch` for `net` on `tape`.
    fn record_loss(tape: &mut Tape, net: &ActorCritic, batch: &Batch, advantages: &[f32], c1: f32, c2: f32) -> LossVars {
        let b = batch.actions.len();
        let mut g = tape.graph(&net.params);
        let obs = g.input(OBS_DIM, b, batch.obs);
        let (logits, values) = net.record(&mut g, obs);
        let log_probs = g.log_softmax(logits);
        // L_π = −mean(log π(a|s)·Â)
        let chosen = g.gather(log_probs, batch.actions);
        let adv = g.input(1, b, advantages);
        let weighted = g.mul(chosen, adv);
        let mean_weighted = g.mean(weighted);
        let policy_loss = g.scale(mean_weighted, -1.0);
        // L_V = mean((V − R)²)
        let returns = g.input(1, b, batch.returns);
        let err = g.sub(values, returns);
        let sq = g.square(err);
        let value_loss = g.mean(sq);
        // H = mean over the batch of −Σ_a π·log π
        let probs = g.exp(log_probs);
        let plogp = g.mul(probs, log_probs);
        let sum_plogp = g.sum(plogp);
        let entropy = g.scale(sum_plogp, -1.0 / b as f32);
        let entropy_term = g.scale(entropy, -c2);
        let policy_part = g.add(policy_loss, entropy_term);
        let value_part = g.scale(value_loss, c1);
        // Summed in the tutorial's order, (L_π + c1·L_V) − c2·H, so total_loss has PyTorch's last bit.
        let pi_plus_v = g.add(policy_loss, value_part);
        let total = g.add(pi_plus_v, entropy_term);
        let scalar = |v| g.value(v)[(0, 0)];
        let losses = Losses {
            policy_loss: scalar(policy_loss),
            value_loss: scalar(value_loss),
            entropy: scalar(entropy),
            total_loss: scalar(total),
            grad_norm: 0.0,
        };
        LossVars { policy_part, value_part, total, losses, values }
    }

    /// The gradient step(s) of one update. Gradients are computed on the
    /// acting worker's snapshot for A3C, on the network itself otherwise;
    /// steps always move the network. On a non-finite loss or gradient the
    /// network and optimiser are left as they were before this update.
    fn learn(&mut self, batch: &Batch, worker: Option<usize>) -> Result<Losses> {
        let normalized;
        let advantages = if self.config.normalize_advantage {
            let mut a = batch.advantages.to_vec();
            normalize_advantages(&mut a);
            normalized = a;
            &normalized[..]
        } else {
            batch.advantages
        };
        let c1 = self.config.value_coef as f32;
        let c2 = self.entropy_coef_now();
        self.metrics.entropy_coef = c2;
        let c2 = c2 as f32;
        let update = self.metrics.updates + 1;
        let has_shared = self.net.params.ids().any(|id| self.net.role(id) == Role::Shared);
        let source = match worker {
            Some(w) => &mut self.snapshots[w],
            None => &mut self.net,
        };
        let vars = Self::record_loss(&mut self.tape, source, batch, advantages, c1, c2);
        let mut losses = vars.losses;
        let values = self.tape.value(&source.params, vars.values).as_slice().to_vec();
        self.metrics.explained_variance = explained_variance(batch.returns, &values);
        check_finite(&losses, update)?;
        if has_shared {
            if (update - 1) % self.config.diagnostics_every == 0 {
                self.metrics.grad_cosine = grad_cosine(&mut self.tape, source, &vars);
            }
        } else {
            self.metrics.grad_cosine = None;
        }
        let k = self.config.critic_updates;
        if k == 1 {
            source.params.zero_grad();
            self.tape.backward(&mut source.params, vars.total);
            if let Some(w) = worker {
                copy_grads(&self.snapshots[w].params, &mut self.net.params);
            }
            self.metrics.layer_grad_norms = layer_grad_norms(&self.net.params);
            losses.grad_norm = self.step(Part::All, update)?;
            if let Some(w) = worker {
                self.snapshots[w].params.clone_from(&self.net.params);
            }
            return Ok(losses);
        }
        // k critic steps, then one actor step, each on a fresh recording of the loss;
        // a divergence midway restores what the update started from.
        let backup = (self.net.params.clone(), self.optimizer.clone());
        let result = (|| {
            for i in 0..=k {
                let part = if i < k { Part::Value } else { Part::Policy };
                let vars = Self::record_loss(&mut self.tape, &self.net, batch, advantages, c1, c2);
                self.net.params.zero_grad();
                let loss = if part == Part::Value { vars.value_part } else { vars.policy_part };
                self.tape.backward(&mut self.net.params, loss);
                self.metrics.layer_grad_norms = layer_grad_norms(&self.net.params);
                losses.grad_norm = self.step(part, update)?;
            }
            Ok(losses)
        })();
        if result.is_err() {
            (self.net.params, self.optimizer) = backup;
        }
        result
    }

    /// Clips the gradients of the parameters `part` moves and steps them, each
    /// at its learning rate; returns the gradient norm before clipping.
    fn step(&mut self, part: Part, update: u64) -> Result<f32> {
        let c = &self.config;
        let mut ids = Vec::with_capacity(self.net.params.len());
        let mut groups = Vec::with_capacity(self.net.params.len());
        for id in self.net.params.ids() {
            let role = self.net.role(id);
            if part.moves(role) {
                let lr = match role {
                    Role::Actor => c.actor_lr.unwrap_or(c.lr),
                    Role::Critic => c.critic_lr.unwrap_or(c.lr),
                    Role::Shared => c.lr,
                };
                ids.push(id);
                groups.push((id, lr));
            }
        }
        let grad_norm = clip_grad_norm(&mut self.net.params, &ids, c.max_grad_norm);
        if !grad_norm.is_finite() {
            return Err(diverged("grad_norm", grad_norm, update));
        }
        self.optimizer.step(&mut self.net.params, &groups);
        Ok(grad_norm)
    }
}

/// What a checkpoint's JSON says it is, so another file is refused by name.
const CHECKPOINT_FORMAT: &str = "a2c-playground checkpoint";
const CHECKPOINT_VERSION: u64 = 1;

impl Trainer {
    /// The whole run as JSON: `format`, `version`, the full `config` (seed
    /// included), `global_step`, `updates`, `episodes`, and `state`, every
    /// number the run needs to go on exactly as it would have (weights,
    /// optimiser moments, envs, random generators, episode records) as base64.
    pub fn checkpoint_json(&self) -> String {
        let mut w = Writer::default();
        self.save(&mut w);
        json!({
            "format": CHECKPOINT_FORMAT,
            "version": CHECKPOINT_VERSION,
            "config": self.config.to_json_value(),
            "global_step": self.metrics.global_step,
            "updates": self.metrics.updates,
            "episodes": self.metrics.episodes,
            "state": w.into_base64(),
        })
        .to_string()
    }

    /// A trainer that resumes a [`Trainer::checkpoint_json`] bit for bit.
    pub fn from_checkpoint_json(text: &str) -> Result<Trainer> {
        let v: Value =
            serde_json::from_str(text).map_err(|e| Error::new(format!("checkpoint: not valid JSON ({e})")))?;
        if v.get("format").and_then(Value::as_str) != Some(CHECKPOINT_FORMAT) {
            return Err(Error::new(format!("checkpoint: \"format\" must be \"{CHECKPOINT_FORMAT}\"; is this a checkpoint file?")));
        }
        if v.get("version").and_then(Value::as_u64) != Some(CHECKPOINT_VERSION) {
            return Err(Error::new(format!(
                "checkpoint: \"version\" must be {CHECKPOINT_VERSION}, got {}",
                v.get("version").unwrap_or(&Value::Null)
            )));
        }
        let config = v.get("config").ok_or_else(|| Error::new("checkpoint: \"config\" is missing"))?;
        let config = Config::from_json_value(config).map_err(|e| Error::new(format!("checkpoint: config: {e}")))?;
        let state = v.get("state").and_then(Value::as_str).ok_or_else(|| Error::new("checkpoint: \"state\" must be a string"))?;
        let mut trainer = Trainer::new(config)?;
        let mut r = Reader::from_base64(state)?;
        trainer.load(&mut r)?;
        r.finish()?;
        if v.get("global_step").and_then(Value::as_u64) != Some(trainer.metrics.global_step) {
            return Err(Error::new("checkpoint: \"global_step\" does not match the state"));
        }
        Ok(trainer)
    }
}

impl Snapshot for Trainer {
    fn save(&self, w: &mut Writer) {
        self.net.params.save(w);
        for copy in self.target.iter().chain(&self.snapshots) {
            copy.params.save(w);
        }
        self.optimizer.save(w);
        self.collectors.iter().for_each(|c| c.save(w));
        self.metrics.save(w);
        self.recent.save(w);
        w.f32s(&self.episode_rewards);
        w.f64(self.seconds_training);
        w.bool(self.diverged.is_some());
        w.str(self.diverged.as_deref().unwrap_or(""));
    }
    fn load(&mut self, r: &mut Reader) -> Result<()> {
        self.net.params.load(r)?;
        for copy in self.target.iter_mut().chain(&mut self.snapshots) {
            copy.params.load(r)?;
        }
        self.optimizer.load(r)?;
        for c in &mut self.collectors {
            c.load(r)?;
        }
        self.metrics.load(r)?;
        self.recent.load(r)?;
        self.episode_rewards = r.f32s()?;
        self.seconds_training = r.f64()?;
        let diverged = r.bool()?;
        let message = r.str()?;
        self.diverged = diverged.then_some(message);
        Ok(())
    }
}

fn diverged(name: &str, v: f32, update: u64) -> Error {
    Error::new(format!(
        "training diverged: {name} became {v} at update {update}; the weights from before that update are kept; reset() starts afresh"
    ))
}

fn check_finite(l: &Losses, update: u64) -> Result<()> {
    let named = [
        ("policy_loss", l.policy_loss),
        ("value_loss", l.value_loss),
        ("entropy", l.entropy),
        ("total_loss", l.total_loss),
    ];
    match named.iter().find(|(_, v)| !v.is_finite()) {
        Some(&(name, v)) => Err(diverged(name, v, update)),
        None => Ok(()),
    }
}

/// 1 − Var(R − V)/Var(R), in f64; none when Var(R) is 0.
fn explained_variance(returns: &[f32], values: &[f32]) -> Option<f64> {
    let var = |xs: &mut dyn Iterator<Item = f64>| {
        let xs: Vec<f64> = xs.collect();
        let mean = xs.iter().sum::<f64>() / xs.len() as f64;
        xs.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / xs.len() as f64
    };
    let var_r = var(&mut returns.iter().map(|&r| r as f64));
    let var_err = var(&mut returns.iter().zip(values).map(|(&r, &v)| r as f64 - v as f64));
    (var_r > 0.0).then(|| 1.0 - var_err / var_r)
}

/// The cosine, over the shared parameters, between the gradients of the
/// policy part (L_π − c2·H) and of the value part (c1·L_V) of the loss:
/// two extra backward passes on the recorded tape.
fn grad_cosine(tape: &mut Tape, net: &mut ActorCritic, vars: &LossVars) -> Option<f64> {
    let shared: Vec<ParamId> = net.params.ids().filter(|&id| net.role(id) == Role::Shared).collect();
    let mut flat = [Vec::new(), Vec::new()];
    for (loss, out) in [vars.policy_part, vars.value_part].into_iter().zip(flat.iter_mut()) {
        net.params.zero_grad();
        tape.backward(&mut net.params, loss);
        for &id in &shared {
            out.extend(net.params.grad(id).iter().map(|&g| g as f64));
        }
    }
    let dot: f64 = flat[0].iter().zip(&flat[1]).map(|(a, b)| a * b).sum();
    let norm = |v: &[f64]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
    let denom = norm(&flat[0]) * norm(&flat[1]);
    (denom > 0.0).then(|| dot / denom)
}

/// The L2 norm of each layer's gradient (its weight and bias together), in layer order.
fn layer_grad_norms(params: &Params) -> Vec<(String, f32)> {
    let mut layers: Vec<(String, f64)> = Vec::new();
    for id in params.ids() {
        let name = params.name(id);
        let layer = name.rsplit_once('.').map_or(name, |(l, _)| l);
        let sq: f64 = params.grad(id).iter().map(|&g| g as f64 * g as f64).sum();
        match layers.last_mut() {
            Some((l, s)) if l == layer => *s += sq,
            _ => layers.push((layer.to_string(), sq)),
        }
    }
    layers.into_iter().map(|(l, s)| (l, s.sqrt() as f32)).collect()
}

fn copy_grads(from: &Params, to: &mut Params) {
    for id in from.ids() {
        to.grad_mut(id).copy_from(from.grad(id));
    }
}

/// target ← τ·online + (1 − τ)·target
fn soft_update(target: &mut Params, online: &Params, tau: f32) {
    for id in online.ids() {
        let t = target.value_mut(id).as_mut_slice();
        for (t, &p) in t.iter_mut().zip(online.value(id).as_slice()) {
            *t = tau * p + (1.0 - tau) * *t;
        }
    }
}

fn check_batch(batch: &Batch) -> Result<()> {
    let b = batch.actions.len();
    if b == 0 {
        return Err(Error::new("actions: the batch must hold at least one transition"));
    }
    if batch.obs.len() != b * OBS_DIM {
        return Err(Error::new(format!(
            "obs: expected {} numbers (4 per action, {b} actions), got {}",
            b * OBS_DIM,
            batch.obs.len()
        )));
    }
    if let Some(i) = batch.actions.iter().position(|&a| a >= N_ACTIONS) {
        return Err(Error::new(format!("actions[{i}]: must be 0 or 1, got {}", batch.actions[i])));
    }
    for (name, xs) in [("obs", batch.obs), ("advantages", batch.advantages), ("returns", batch.returns)] {
        if name != "obs" && xs.len() != b {
            return Err(Error::new(format!("{name}: expected {b} numbers (one per action), got {}", xs.len())));
        }
        if let Some(i) = xs.iter().position(|v| !v.is_finite()) {
            return Err(Error::new(format!("{name}[{i}]: must be finite, got {}", xs[i])));
        }
    }
    Ok(())
}

/// Wall-clock seconds, for `fps` only: nothing the learner computes depends on it.
mod clock {
    #[cfg(not(target_arch = "wasm32"))]
    pub fn now() -> f64 {
        use std::sync::OnceLock;
        use std::time::Instant;
        static START: OnceLock<Instant> = OnceLock::new();
        START.get_or_init(Instant::now).elapsed().as_secs_f64()
    }

    #[cfg(target_arch = "wasm32")]
    pub fn now() -> f64 {
        js_sys::Date::now() / 1000.0
    }
}
