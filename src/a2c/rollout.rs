//! Collecting one rollout of `n_steps × n_envs` transitions, and keeping what
//! the page shows of it (env 0's states, finished episodes' values and rewards).
use super::gae::{compute_gae, Estimates, Rollout};
use crate::autodiff::{Matrix, Tape};
use crate::categorical;
use crate::env::VecEnv;
use crate::error::{Error, Result};
use crate::math;
use crate::env::MAX_EPISODE_STEPS;
use crate::nn::{ActorCritic, N_ACTIONS, OBS_DIM};
use crate::rng::{streams, Rng};
use std::collections::VecDeque;
use crate::snapshot::{Reader, Snapshot, Writer};

/// Preallocated `[n_steps × n_envs]` buffers: step `t` of env `e` at `t·n_envs + e`.
#[derive(Clone, Debug)]
pub struct RolloutBuffer {
    pub n_steps: usize,
    pub n_envs: usize,
    /// Observations acted on, 4 floats each: a 4×(n_steps·n_envs) matrix.
    pub obs: Vec<f32>,
    pub actions: Vec<usize>,
    pub rewards: Vec<f32>,
    pub values: Vec<f32>,
    pub next_values: Vec<f32>,
    /// The pole fell or the cart left the track (a time-out is `done` but not this).
    pub terminated: Vec<bool>,
    /// What GAE treats as "no bootstrap": terminated, or done when time-outs count as failures.
    pub no_bootstrap: Vec<bool>,
    pub done: Vec<bool>,
    pub deltas: Vec<f32>,
    pub advantages: Vec<f32>,
    pub returns: Vec<f32>,
    /// Empty for a rollout of `n_steps`. For whole episodes (the mc modes),
    /// each env's episode length: the buffers hold env 0's episode, then env
    /// 1's, and so on, each step after step.
    pub episode_lengths: Vec<usize>,
    /// The acting network's dense outputs on `obs`, one matrix per dense node
    /// (its width × the samples), which are the update's forward pass as long
    /// as the parameters have not moved. Empty when the rollout did not
    /// compute them in the batch's order (whole episodes).
    pub forward: Vec<Matrix>,
}

impl RolloutBuffer {
    pub fn new(n_steps: usize, n_envs: usize) -> Self {
        let n = n_steps * n_envs;
        RolloutBuffer {
            n_steps,
            n_envs,
            obs: vec![0.0; n * OBS_DIM],
            actions: vec![0; n],
            rewards: vec![0.0; n],
            values: vec![0.0; n],
            next_values: vec![0.0; n],
            terminated: vec![false; n],
            no_bootstrap: vec![false; n],
            done: vec![false; n],
            deltas: vec![0.0; n],
            advantages: vec![0.0; n],
            returns: vec![0.0; n],
            episode_lengths: Vec::new(),
            forward: Vec::new(),
        }
    }

    /// Step `t`'s dense outputs, `n_envs` columns each, become columns
    /// `t·n_envs..` of [`RolloutBuffer::forward`].
    fn store_forward<'a>(&mut self, t: usize, outputs: impl Iterator<Item = &'a Matrix>) {
        let samples = self.n_steps * self.n_envs;
        let mut count = 0;
        for (j, step) in outputs.enumerate() {
            if self.forward.len() == j {
                self.forward.push(Matrix::zeros(0, 0));
            }
            let all = &mut self.forward[j];
            if all.shape() != (step.nrows(), samples) {
                *all = Matrix::zeros(step.nrows(), samples);
            }
            let len = step.len();
            all.as_mut_slice()[t * len..(t + 1) * len].copy_from_slice(step.as_slice());
            count = j + 1;
        }
        self.forward.truncate(count);
    }

    /// Every column at `n` samples.
    fn resize(&mut self, n: usize) {
        self.obs.resize(n * OBS_DIM, 0.0);
        self.actions.resize(n, 0);
        for col in [&mut self.rewards, &mut self.values, &mut self.next_values, &mut self.deltas, &mut self.advantages, &mut self.returns] {
            col.resize(n, 0.0);
        }
        for col in [&mut self.terminated, &mut self.no_bootstrap, &mut self.done] {
            col.resize(n, false);
        }
    }

    /// Moves the episodes staged `stride` apart (env e's at `e·stride`) to
    /// follow one another, and sets V(s_{t+1}): V of the next step in the
    /// episode, 0 at its end.
    fn close_up(&mut self, stride: usize, lengths: &[usize]) {
        let mut to = 0;
        for (e, &len) in lengths.iter().enumerate() {
            let from = e * stride;
            self.obs.copy_within(from * OBS_DIM..(from + len) * OBS_DIM, to * OBS_DIM);
            self.actions.copy_within(from..from + len, to);
            for col in [&mut self.rewards, &mut self.values] {
                col.copy_within(from..from + len, to);
            }
            for col in [&mut self.terminated, &mut self.no_bootstrap, &mut self.done] {
                col.copy_within(from..from + len, to);
            }
            for i in to..to + len {
                self.next_values[i] = if i + 1 < to + len { self.values[i + 1] } else { 0.0 };
            }
            to += len;
        }
        self.resize(to);
        self.episode_lengths.clear();
        self.episode_lengths.extend_from_slice(lengths);
    }

    /// The transitions the buffer holds.
    pub fn len(&self) -> usize {
        self.actions.len()
    }

    pub fn is_empty(&self) -> bool {
        self.actions.is_empty()
    }

    /// The buffer's range of env `e`'s samples: its episode for whole
    /// episodes, else its column, as indices.
    pub fn env_samples(&self, e: usize) -> Vec<usize> {
        if self.episode_lengths.is_empty() {
            (0..self.n_steps).map(|t| t * self.n_envs + e).collect()
        } else {
            let start: usize = self.episode_lengths[..e].iter().sum();
            (start..start + self.episode_lengths[e]).collect()
        }
    }

    /// Fills `deltas`, `advantages` and `returns` of whole episodes:
    /// R_t = G_t = r_t + γ·G_{t+1}, the episode's discounted return, never
    /// bootstrapped (a time-out's return stops at the time limit); Â_t = G_t,
    /// or G_t − V(s_t) with a `baseline`. δ_t, which these advantages do not
    /// use, is the TD error r_t + γ·V(s_{t+1}) − V(s_t), V(s_{t+1}) = 0 at an
    /// episode's end, for the page to set beside them.
    pub fn compute_mc(&mut self, gamma: f32, baseline: bool) {
        let mut end = 0;
        for &len in &self.episode_lengths {
            let start = end;
            end += len;
            let mut g = 0.0f32;
            for i in (start..end).rev() {
                g = self.rewards[i] + gamma * g;
                self.returns[i] = g;
                self.advantages[i] = if baseline { g - self.values[i] } else { g };
                self.deltas[i] = self.rewards[i] + gamma * self.next_values[i] - self.values[i];
            }
        }
    }

    /// Fills `deltas`, `advantages` and `returns` from the collected rollout.
    pub fn compute_gae(&mut self, gamma: f32, gae_lambda: f32) -> Result<()> {
        let rollout = Rollout {
            n_envs: self.n_envs,
            rewards: &self.rewards,
            values: &self.values,
            next_values: &self.next_values,
            terminated: &self.no_bootstrap,
            done: &self.done,
        };
        let out = Estimates { deltas: &mut self.deltas, advantages: &mut self.advantages, returns: &mut self.returns };
        compute_gae(&rollout, gamma, gae_lambda, out)
    }
}

/// The columns of one row of [`Observers::env0_trace`]: the state x, ẋ, θ,
/// θ̇, then π(left), π(right), V, and the flag of [`TRACE_FLAG`].
pub const TRACE_COLUMNS: [&str; TRACE_WIDTH] = ["x", "x_dot", "theta", "theta_dot", "p_left", "p_right", "value", "flag"];
pub const TRACE_WIDTH: usize = 8;
/// The column that says how the step ended: 0 the episode goes on, 1 this
/// step terminated it, 2 the time limit truncated it.
pub const TRACE_FLAG: usize = 7;

/// One episode, finished, as the value-vs-return scatter needs it.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FinishedEpisode {
    pub values: Vec<f32>,
    pub rewards: Vec<f32>,
    /// Ended by the time limit: its return is censored.
    pub truncated: bool,
    /// For an episode the time limit ended, the f64 state it ended in.
    pub final_state: Option<[f64; OBS_DIM]>,
}

/// How many finished episodes are kept for the page between two reads.
pub const KEPT_EPISODES: usize = 64;

/// What the page sees of training: env 0's last rollout and recent episodes.
#[derive(Clone, Debug, Default)]
pub struct Observers {
    /// `n_steps` rows of [`TRACE_COLUMNS`] for env 0; for whole episodes, a
    /// row per step of env 0's episode.
    pub env0_trace: Vec<f32>,
    running: Vec<FinishedEpisode>,
    pub finished: VecDeque<FinishedEpisode>,
}

impl Observers {
    fn new(n_envs: usize, n_steps: usize) -> Self {
        Observers {
            env0_trace: vec![0.0; n_steps * TRACE_WIDTH],
            running: vec![FinishedEpisode::default(); n_envs],
            finished: VecDeque::new(),
        }
    }

    /// Row `t` of env 0's trace: its state, π from log π, and V.
    fn trace_step(&mut self, t: usize, state: [f64; OBS_DIM], logp: &[f32], value: f32) {
        let row = &mut self.env0_trace[t * TRACE_WIDTH..(t + 1) * TRACE_WIDTH];
        for (r, s) in row.iter_mut().zip(state) {
            *r = s as f32;
        }
        row[4] = math::exp_f32(logp[0]);
        row[5] = math::exp_f32(logp[1]);
        row[6] = value;
    }

    /// The flag of row `t` of env 0's trace (see [`TRACE_FLAG`]).
    fn trace_end(&mut self, t: usize, done: bool, terminated: bool) {
        self.env0_trace[t * TRACE_WIDTH + TRACE_FLAG] = match (done, terminated) {
            (false, _) => 0.0,
            (true, true) => 1.0,
            (true, false) => 2.0,
        };
    }

    /// One step of env `env`; `truncated` carries the state a time-out ended in.
    fn record(&mut self, env: usize, value: f32, reward: f32, done: bool, truncated: Option<[f64; OBS_DIM]>) {
        let ep = &mut self.running[env];
        ep.values.push(value);
        ep.rewards.push(reward);
        if done {
            let mut ep = std::mem::take(ep);
            ep.truncated = truncated.is_some();
            ep.final_state = truncated;
            if self.finished.len() == KEPT_EPISODES {
                self.finished.pop_front();
            }
            self.finished.push_back(ep);
        }
    }
}

/// Finished episodes of the rollout, in the order they ended.
pub struct EpisodeEnd {
    pub reward: f32,
    pub length: u32,
}

/// The acting side of the learner: envs, the action sampler and a tape for
/// batches of `n_envs`.
#[derive(Clone, Debug)]
pub struct Collector {
    pub envs: VecEnv,
    rng: Rng,
    tape: Tape,
    bootstrap_truncated: bool,
    pub observers: Observers,
    actions: Vec<u32>,
    scratch_values: Vec<f32>,
}

impl Collector {
    /// `n_envs` envs seeded `seed, seed + 1, …`; actions sampled from the seed's action stream.
    pub fn new(n_envs: usize, n_steps: usize, seed: u64, bootstrap_truncated: bool) -> Result<Self> {
        let mut envs = VecEnv::new(n_envs, seed)?;
        envs.reset();
        Ok(Collector {
            envs,
            rng: Rng::new(seed, streams::ACTIONS),
            tape: Tape::new(),
            bootstrap_truncated,
            observers: Observers::new(n_envs, n_steps),
            actions: vec![0; n_envs],
            scratch_values: vec![0.0; n_envs],
        })
    }

    /// Runs π in every env for `buf.n_steps` steps, filling the buffer
    /// (advantages and returns excepted) and calling `on_episode` for every
    /// episode that ends. With a `target` network, every V(s_{t+1}) is the
    /// target's; otherwise it is `net`'s, read off the next step's forward pass.
    pub fn collect(
        &mut self,
        net: &ActorCritic,
        target: Option<&ActorCritic>,
        buf: &mut RolloutBuffer,
        mut on_episode: impl FnMut(EpisodeEnd),
    ) -> Result<()> {
        let n = buf.n_envs;
        // A row per step, whatever a loaded checkpoint left.
        self.observers.env0_trace.resize(buf.n_steps * TRACE_WIDTH, 0.0);
        for t in 0..buf.n_steps {
            let rows = t * n..(t + 1) * n;
            let obs = &mut buf.obs[t * n * OBS_DIM..(t + 1) * n * OBS_DIM];
            obs.copy_from_slice(self.envs.observations());
            let state0 = self.envs.state(0)?;
            {
                let mut g = self.tape.graph(&net.params);
                let x = g.input(OBS_DIM, n, obs);
                let (logits, values) = net.record(&mut g, x);
                let logp = g.log_softmax(logits);
                let logp = g.value(logp).as_slice();
                buf.values[rows.clone()].copy_from_slice(g.value(values).as_slice());
                for e in 0..n {
                    let a = categorical::sample(&logp[e * N_ACTIONS..(e + 1) * N_ACTIONS], &mut self.rng);
                    buf.actions[t * n + e] = a;
                    self.actions[e] = a as u32;
                }
                self.observers.trace_step(t, state0, logp, buf.values[t * n]);
            }
            buf.store_forward(t, self.tape.dense_values());
            self.envs.step(&self.actions)?;
            let mut any_truncated = false;
            for e in 0..n {
                let i = t * n + e;
                let (terminated, truncated) = (self.envs.terminated()[e], self.envs.truncated()[e]);
                let done = terminated || truncated;
                buf.rewards[i] = self.envs.rewards()[e];
                buf.done[i] = done;
                buf.terminated[i] = terminated;
                buf.no_bootstrap[i] = terminated || (truncated && !self.bootstrap_truncated);
                any_truncated |= done && !buf.no_bootstrap[i];
                let timed_out = (truncated && !terminated).then(|| self.envs.final_state(e));
                self.observers.record(e, buf.values[i], buf.rewards[i], done, timed_out);
                if done {
                    on_episode(EpisodeEnd {
                        reward: self.envs.episode_returns()[e],
                        length: self.envs.episode_lengths()[e],
                    });
                }
            }
            self.observers.trace_end(t, buf.done[t * n], self.envs.terminated()[0]);
            // A time-out bootstraps from V of the episode's final observation,
            // never of the reset one the env now shows.
            if let Some(target) = target {
                self.values_of(target, true);
                buf.next_values[rows].copy_from_slice(&self.scratch_values);
            } else if any_truncated {
                self.values_of(net, true);
                for e in 0..n {
                    let i = t * n + e;
                    if buf.done[i] && !buf.no_bootstrap[i] {
                        buf.next_values[i] = self.scratch_values[e];
                    }
                }
            }
        }
        if target.is_some() {
            return Ok(());
        }
        // V(s_{t+1}) of a step that did not end its episode is V of the next step's observation.
        for i in 0..(buf.n_steps - 1) * n {
            if !buf.done[i] {
                buf.next_values[i] = buf.values[i + n];
            }
        }
        self.values_of(net, false);
        let last = (buf.n_steps - 1) * n;
        for e in 0..n {
            if !buf.done[last + e] {
                buf.next_values[last + e] = self.scratch_values[e];
            }
        }
        Ok(())
    }

    /// Runs π in every env until each has finished one whole episode, an env
    /// whose episode has ended waiting (not stepped) for the others, so every
    /// env starts the next update at the start of a fresh episode. Fills the
    /// buffer's columns episode after episode (see
    /// [`RolloutBuffer::episode_lengths`]), V(s_{t+1}) 0 at each episode's
    /// end, and calls `on_episode` for each as it ends.
    pub fn collect_episodes(
        &mut self,
        net: &ActorCritic,
        buf: &mut RolloutBuffer,
        mut on_episode: impl FnMut(EpisodeEnd),
    ) -> Result<()> {
        let n = buf.n_envs;
        // Env e's step t is staged at e·MAX + t, then the episodes are closed up.
        let max = MAX_EPISODE_STEPS as usize;
        buf.resize(max * n);
        // Staged out of the batch's order: the update does its own forward pass.
        buf.forward.clear();
        self.observers.env0_trace.resize(max * TRACE_WIDTH, 0.0);
        let mut active = vec![true; n];
        let mut lengths = vec![0; n];
        for t in 0..max {
            if !active.contains(&true) {
                break;
            }
            let state0 = self.envs.state(0)?;
            {
                let obs = self.envs.observations();
                let mut g = self.tape.graph(&net.params);
                let x = g.input(OBS_DIM, n, obs);
                let (logits, values) = net.record(&mut g, x);
                let logp = g.log_softmax(logits);
                let logp = g.value(logp).as_slice();
                let values = g.value(values).as_slice();
                for e in (0..n).filter(|&e| active[e]) {
                    let i = e * max + t;
                    buf.obs[i * OBS_DIM..(i + 1) * OBS_DIM].copy_from_slice(&obs[e * OBS_DIM..(e + 1) * OBS_DIM]);
                    buf.values[i] = values[e];
                    let a = categorical::sample(&logp[e * N_ACTIONS..(e + 1) * N_ACTIONS], &mut self.rng);
                    buf.actions[i] = a;
                    self.actions[e] = a as u32;
                }
                if active[0] {
                    self.observers.trace_step(t, state0, logp, values[0]);
                }
            }
            self.envs.step_active(&self.actions, Some(&active))?;
            for e in 0..n {
                if !active[e] {
                    continue;
                }
                let i = e * max + t;
                let (terminated, truncated) = (self.envs.terminated()[e], self.envs.truncated()[e]);
                let done = terminated || truncated;
                buf.rewards[i] = self.envs.rewards()[e];
                buf.done[i] = done;
                buf.terminated[i] = terminated;
                buf.no_bootstrap[i] = done;
                let timed_out = (truncated && !terminated).then(|| self.envs.final_state(e));
                self.observers.record(e, buf.values[i], buf.rewards[i], done, timed_out);
                if e == 0 {
                    self.observers.trace_end(t, done, terminated);
                }
                if done {
                    active[e] = false;
                    lengths[e] = t + 1;
                    on_episode(EpisodeEnd {
                        reward: self.envs.episode_returns()[e],
                        length: self.envs.episode_lengths()[e],
                    });
                }
            }
        }
        self.observers.env0_trace.truncate(lengths[0] * TRACE_WIDTH);
        buf.close_up(max, &lengths);
        Ok(())
    }

    /// V of every env's final observations (`finals`) or current ones, into `scratch_values`.
    fn values_of(&mut self, net: &ActorCritic, finals: bool) {
        let obs = if finals { self.envs.final_observations() } else { self.envs.observations() };
        let n = self.envs.num_envs();
        let mut g = self.tape.graph(&net.params);
        let x = g.input(OBS_DIM, n, obs);
        let (_, values) = net.record(&mut g, x);
        self.scratch_values.copy_from_slice(g.value(values).as_slice());
    }
}

impl FinishedEpisode {
    fn save(&self, w: &mut Writer) {
        w.f32s(&self.values);
        w.f32s(&self.rewards);
        w.bool(self.truncated);
        w.bool(self.final_state.is_some());
        self.final_state.iter().flatten().for_each(|&s| w.f64(s));
    }
    /// `with_final_state`: the state holds the flag and state written after
    /// `truncated` (checkpoints before version 2 have neither).
    fn load(&mut self, r: &mut Reader, with_final_state: bool) -> Result<()> {
        self.values = r.f32s()?;
        self.rewards = r.f32s()?;
        self.truncated = r.bool()?;
        self.final_state = None;
        if with_final_state && r.bool()? {
            let mut state = [0.0; OBS_DIM];
            for s in &mut state {
                *s = r.f64()?;
            }
            self.final_state = Some(state);
        }
        Ok(())
    }
}

/// Envs, the action sampler, and what the page is shown, so that a resumed
/// run also shows the episodes that were under way.
impl Collector {
    pub fn save(&self, w: &mut Writer) {
        self.envs.save(w);
        self.rng.save(w);
        w.f32s(&self.observers.env0_trace);
        self.observers.running.iter().for_each(|e| e.save(w));
        w.u64(self.observers.finished.len() as u64);
        self.observers.finished.iter().for_each(|e| e.save(w));
    }
    /// `with_final_states`: see [`FinishedEpisode::load`].
    pub fn load(&mut self, r: &mut Reader, with_final_states: bool) -> Result<()> {
        self.envs.load(r)?;
        self.rng.load(r)?;
        // Whole episodes leave a trace as long as env 0's last episode, at
        // most the rows the collector was made with.
        let trace = r.f32s()?;
        if trace.len() > self.observers.env0_trace.len() || !trace.len().is_multiple_of(TRACE_WIDTH) {
            return Err(Error::new(format!("checkpoint: env 0's trace holds {} numbers, not whole rows of {TRACE_WIDTH}", trace.len())));
        }
        self.observers.env0_trace = trace;
        for e in &mut self.observers.running {
            e.load(r, with_final_states)?;
        }
        let n = r.len(None, KEPT_EPISODES)?;
        self.observers.finished = (0..n)
            .map(|_| {
                let mut e = FinishedEpisode::default();
                e.load(r, with_final_states).map(|_| e)
            })
            .collect::<Result<_>>()?;
        Ok(())
    }
}
