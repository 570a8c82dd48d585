//! The tutorial's A2C box: collect a rollout, estimate advantages with GAE,
//! one gradient step on L = L_π + c1·L_V − c2·H; with the tutorial's remedies
//! as options: per-part learning rates, several critic steps, a target critic,
//! an entropy schedule, and A3C's stale gradients simulated deterministically.
mod a3c;
mod batch;
mod checkpoint;
pub use checkpoint::checkpoint_of_text;
mod diagnostics;
mod last_update;
mod update;

pub use last_update::{LastUpdate, LOSS_TERMS};
pub use batch::Batch;
pub use update::Losses;

use super::config::{AdvantageKind, Config, OptimizerKind};
use super::metrics::{ClipWindow, Metrics, RecentEpisodes, RECENT_EPISODES, SOLVED_MEAN};
use super::rollout::{Collector, EpisodeEnd, FinishedEpisode, RolloutBuffer};
use crate::autodiff::Tape;
use crate::error::{Error, Result};
use crate::nn::{ActorCritic, OBS_DIM};
use crate::optim::Optimizer;

#[derive(Clone, Debug)]
pub struct Trainer {
    config: Config,
    net: ActorCritic,
    optimizer: Optimizer,
    /// A soft-updated copy of the network whose V bootstraps GAE (`target_tau`).
    target: Option<ActorCritic>,
    /// One collector for A2C; one per simulated A3C worker.
    collectors: Vec<Collector>,
    /// Each A3C worker's copy of the parameters, which its rollout and gradient use.
    snapshots: Vec<ActorCritic>,
    buf: RolloutBuffer,
    /// What the last update used beside `buf`, for [`Trainer::last_update`].
    record: last_update::Record,
    tape: Tape,
    metrics: Metrics,
    recent: RecentEpisodes,
    /// Which of the latest optimiser steps clipped, for `grad_clip_fraction`.
    clips: ClipWindow,
    episode_rewards: Vec<f32>,
    seconds_training: f64,
    /// Set when an update met a non-finite loss or gradient: training stops until `reset`.
    diverged: Option<String>,
    /// What a checkpoint of an older version could not restore (see [`Trainer::load_note`]).
    load_note: Option<String>,
}

impl Trainer {
    pub fn new(config: Config) -> Result<Trainer> {
        config.validate()?;
        let net = ActorCritic::new(config.network.shape(), config.network.seed)?;
        let optimizer = match config.optimizer {
            OptimizerKind::Adam => Optimizer::adam(&net.params, config.adam_eps),
            OptimizerKind::RmsProp => Optimizer::rmsprop(&net.params, config.rmsprop_alpha, config.rmsprop_eps),
        };
        Ok(Trainer {
            collectors: a3c::collectors(&config)?,
            snapshots: a3c::snapshots(&config, &net),
            buf: RolloutBuffer::new(config.rollout_steps(), config.n_envs),
            record: Default::default(),
            target: config.target_tau.map(|_| net.clone()),
            metrics: Metrics { entropy_coef: config.entropy_coef, ..Metrics::default() },
            config,
            net,
            optimizer,
            tape: Tape::new(),
            recent: RecentEpisodes::default(),
            clips: ClipWindow::default(),
            episode_rewards: Vec::new(),
            seconds_training: 0.0,
            diverged: None,
            load_note: None,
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

    /// For a trainer resumed from a checkpoint of an older version, one line
    /// naming what of the run it could not restore and starts afresh; none
    /// for a fresh run or one restored whole.
    pub fn load_note(&self) -> Option<&str> {
        self.load_note.as_deref()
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

    /// Env 0's observation, the one it acts on next.
    pub fn env0_observation(&self) -> &[f32] {
        &self.collectors[0].envs.observations()[..OBS_DIM]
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

    /// One rollout of n_steps × n_envs, or in the mc modes one whole episode
    /// per env, and one update (for A3C: the rollout
    /// and gradient of the next worker in round-robin order).
    pub fn update(&mut self) -> Result<&Metrics> {
        self.check_running()?;
        self.record.valid = false;
        let start = clock::now();
        let worker = self.a3c_turn();
        let Trainer { collectors, snapshots, net, target, buf, recent, episode_rewards, metrics, .. } = self;
        let acting = worker.map_or(&*net, |w| &snapshots[w]);
        let collector = &mut collectors[worker.unwrap_or(0)];
        let on_episode = |end: EpisodeEnd| {
            recent.push(end.reward, end.length);
            episode_rewards.push(end.reward);
            metrics.episodes += 1;
        };
        let gamma = self.config.gamma as f32;
        match self.config.advantage {
            AdvantageKind::Gae => {
                collector.collect(acting, target.as_ref(), buf, on_episode)?;
                self.buf.compute_gae(gamma, self.config.gae_lambda as f32)?;
            }
            mc => {
                collector.collect_episodes(acting, buf, on_episode)?;
                self.buf.compute_mc(gamma, mc == AdvantageKind::McBaseline);
            }
        }
        let steps = self.buf.len() as u64;
        // The buffers move out for the update and back, so `learn` can borrow `self`.
        let buf = std::mem::replace(&mut self.buf, RolloutBuffer::new(0, 0));
        let batch = Batch { obs: &buf.obs, actions: &buf.actions, advantages: &buf.advantages, returns: &buf.returns };
        let result = self.learn(&batch, worker, Some(&buf));
        self.buf = buf;
        self.metrics.global_step += steps;
        self.seconds_training += clock::now() - start;
        self.record.valid = result.is_ok();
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
    /// A batch on which the loss or its gradient is not finite is a bad
    /// input rather than a run gone wrong: it is refused and changes nothing.
    pub fn update_from_batch(&mut self, batch: &Batch) -> Result<&Metrics> {
        self.check_running()?;
        batch::check_batch(batch)?;
        // lastUpdate() describes rollouts only: a caller's batch has none behind it.
        self.record.valid = false;
        let metrics = self.metrics.clone();
        match self.learn(batch, None, None) {
            Ok(losses) => self.finish_update(Ok(losses)),
            Err(_) => {
                self.metrics = metrics;
                Err(Error::new(
                    "batch: the loss or its gradient is not finite on this batch (its obs, advantages or returns are too large); nothing was changed",
                ))
            }
        }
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
            update::soft_update(&mut target.params, &self.net.params, tau as f32);
        }
        let m = &mut self.metrics;
        m.policy_loss = losses.policy_loss;
        m.value_loss = losses.value_loss;
        m.entropy = losses.entropy;
        m.total_loss = losses.total_loss;
        m.grad_norm = losses.grad_norm;
        m.updates += 1;
        (m.mean_reward, m.mean_length) = self.recent.means();
        let full = m.episodes >= RECENT_EPISODES as u64;
        if m.solved_at.is_none() && full && m.mean_reward.is_some_and(|r| r >= SOLVED_MEAN) {
            m.solved_at = Some(m.global_step as f64);
        }
        m.fps = if self.seconds_training > 0.0 { m.global_step as f64 / self.seconds_training } else { 0.0 };
        Ok(&self.metrics)
    }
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
