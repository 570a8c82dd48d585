//! The tutorial's A2C box: collect a rollout, estimate advantages with GAE,
//! one gradient step on L = L_π + c1·L_V − c2·H.
use super::config::{Config, OptimizerKind};
use super::gae::normalize_advantages;
use super::metrics::{Metrics, RecentEpisodes};
use super::rollout::{Collector, FinishedEpisode, RolloutBuffer};
use crate::autodiff::{ParamId, Tape};
use crate::error::{Error, Result};
use crate::nn::{ActorCritic, N_ACTIONS, OBS_DIM};
use crate::optim::{clip_grad_norm, Optimizer};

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
pub struct Batch<'a> {
    /// B observations of 4 floats, sample after sample.
    pub obs: &'a [f32],
    pub actions: &'a [usize],
    pub advantages: &'a [f32],
    pub returns: &'a [f32],
}

#[derive(Clone, Debug)]
pub struct Trainer {
    config: Config,
    net: ActorCritic,
    optimizer: Optimizer,
    groups: Vec<(ParamId, f64)>,
    all_params: Vec<ParamId>,
    collector: Collector,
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
        let all_params: Vec<ParamId> = net.params.ids().collect();
        let groups = all_params.iter().map(|&id| (id, config.lr)).collect();
        let collector = Collector::new(config.n_envs, config.n_steps, seed, config.bootstrap_truncated)?;
        Ok(Trainer {
            buf: RolloutBuffer::new(config.n_steps, config.n_envs),
            config,
            net,
            optimizer,
            groups,
            all_params,
            collector,
            tape: Tape::new(),
            metrics: Metrics::default(),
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

    /// The reward of every finished episode, in the order they finished.
    pub fn episode_rewards(&self) -> &[f32] {
        &self.episode_rewards
    }

    /// Env 0's states, π and V over the last rollout (see [`super::rollout::Observers`]).
    pub fn env0_trace(&self) -> &[f32] {
        &self.collector.observers.env0_trace
    }

    /// The episodes finished since the last call (at most the last 64).
    pub fn take_episodes(&mut self) -> Vec<FinishedEpisode> {
        self.collector.observers.finished.drain(..).collect()
    }

    pub fn env_state(&self, i: usize) -> Result<[f64; OBS_DIM]> {
        self.collector.envs.state(i)
    }

    /// Loads weights (see [`ActorCritic::load_weights_json`]) and clears the
    /// optimiser's state, which belonged to the old weights.
    pub fn load_weights_json(&mut self, json: &str) -> Result<()> {
        self.net.load_weights_json(json)?;
        self.optimizer.reset();
        Ok(())
    }

    fn check_running(&self) -> Result<()> {
        match &self.diverged {
            Some(msg) => Err(Error::new(msg.clone())),
            None => Ok(()),
        }
    }

    /// One rollout of n_steps × n_envs and one update.
    pub fn update(&mut self) -> Result<&Metrics> {
        self.check_running()?;
        let start = clock::now();
        let Trainer { collector, net, buf, recent, episode_rewards, metrics, .. } = self;
        collector.collect(net, buf, |end| {
            recent.push(end.reward, end.length);
            episode_rewards.push(end.reward);
            metrics.episodes += 1;
        })?;
        let gamma = self.config.gamma as f32;
        let gae_lambda = self.config.gae_lambda as f32;
        self.buf.compute_gae(gamma, gae_lambda)?;
        let steps = (self.buf.n_steps * self.buf.n_envs) as u64;
        // The buffers move out for the update and back, so `learn` can borrow `self`.
        let buf = std::mem::replace(&mut self.buf, RolloutBuffer::new(0, 0));
        let batch = Batch { obs: &buf.obs, actions: &buf.actions, advantages: &buf.advantages, returns: &buf.returns };
        let result = self.learn(&batch);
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
        let result = self.learn(batch);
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

    /// Builds the loss on the tape, backpropagates, clips and steps. On a
    /// non-finite loss or gradient nothing is stepped: the weights stay as
    /// they were before this update.
    fn learn(&mut self, batch: &Batch) -> Result<Losses> {
        let b = batch.actions.len();
        let normalized;
        let advantages = if self.config.normalize_advantage {
            let mut a = batch.advantages.to_vec();
            normalize_advantages(&mut a);
            normalized = a;
            &normalized[..]
        } else {
            batch.advantages
        };
        let (c1, c2) = (self.config.value_coef as f32, self.config.entropy_coef as f32);
        let mut g = self.tape.graph(&self.net.params);
        let obs = g.input(OBS_DIM, b, batch.obs);
        let (logits, values) = self.net.record(&mut g, obs);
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
        let value_term = g.scale(value_loss, c1);
        let entropy_term = g.scale(entropy, -c2);
        let total = g.add(policy_loss, value_term);
        let total = g.add(total, entropy_term);
        let scalar = |v| g.value(v)[(0, 0)];
        let mut losses = Losses {
            policy_loss: scalar(policy_loss),
            value_loss: scalar(value_loss),
            entropy: scalar(entropy),
            total_loss: scalar(total),
            grad_norm: 0.0,
        };
        self.net.params.zero_grad();
        self.tape.backward(&mut self.net.params, total);
        losses.grad_norm = clip_grad_norm(&mut self.net.params, &self.all_params, self.config.max_grad_norm);
        let named = [
            ("policy_loss", losses.policy_loss),
            ("value_loss", losses.value_loss),
            ("entropy", losses.entropy),
            ("total_loss", losses.total_loss),
            ("grad_norm", losses.grad_norm),
        ];
        if let Some((name, v)) = named.iter().find(|(_, v)| !v.is_finite()) {
            return Err(Error::new(format!(
                "training diverged: {name} became {v} at update {}; the weights from before that update are kept; reset() starts afresh",
                self.metrics.updates + 1
            )));
        }
        self.optimizer.step(&mut self.net.params, &self.groups);
        Ok(losses)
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
