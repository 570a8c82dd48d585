//! What the page draws of a run, computed once where the data lives: env 0's
//! trace with its episode number and return so far, and the finished
//! episodes with their returns, the running 100-episode mean and the
//! value-vs-return scatter.
use super::completion::completed_returns;
use super::metrics::mean_rewards_since;
use super::rollout::{FinishedEpisode, KEPT_EPISODES, TRACE_COLUMNS, TRACE_FLAG, TRACE_WIDTH};
use super::trainer::Trainer;
use crate::autodiff::Tape;
use crate::env::cartpole::REWARD;
use crate::error::Result;
use std::collections::VecDeque;

/// Columns of the page's trace: [`TRACE_COLUMNS`], then env 0's episode
/// number (1-based) and its undiscounted return so far in that episode.
pub fn page_trace_columns() -> Vec<&'static str> {
    TRACE_COLUMNS.iter().copied().chain(["episode", "ret"]).collect()
}
pub const PAGE_TRACE_WIDTH: usize = TRACE_WIDTH + 2;

/// Columns of one scatter row: G_t, V(s_t), completed (0 or 1), episode number.
/// Completed: the time limit cut the episode and G_t is its completed return
/// (see [`super::completion`]); 0: the pole fell and G_t is exact.
pub const SCATTER_WIDTH: usize = 4;
/// At most this many evenly spaced steps of an episode go to the scatter, so
/// its points span many episodes rather than a few 500-step ones.
pub const SCATTER_STEPS: usize = 100;
/// The scatter rows of at most this many episodes wait for [`Feed::take_finished`].
pub const SCATTER_EPISODES: usize = 256;

/// The episodes finished since the last [`Feed::take_finished`].
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Finished {
    /// The number of the first of them, counted over the run as `metrics.episodes` counts.
    pub first_episode: u64,
    /// The global step after the last update.
    pub global_step: u64,
    /// Each episode's undiscounted return.
    pub rewards: Vec<f64>,
    /// `mean_reward` as it stood after each of them.
    pub mean100: Vec<f64>,
    /// Rows of [`SCATTER_WIDTH`] (see [`scatter_rows`]) for the most recent of
    /// them, up to [`SCATTER_EPISODES`] (and up to the trainer's
    /// [`KEPT_EPISODES`] of one update), in the order they finished.
    pub scatter: Vec<f32>,
}

/// What the page is shown of one trainer, fed after each of its rollouts.
#[derive(Clone, Debug)]
pub struct Feed {
    gamma: f64,
    /// The run's seed, which seeds the completions' action streams.
    seed: u64,
    /// The completions' own tape, so that training's is never touched.
    tape: Tape,
    /// Env 0's steps in the last update, [`PAGE_TRACE_WIDTH`] per row.
    page_trace: Vec<f32>,
    /// Env 0's episode number and return, counted since this feed began.
    env0_episode: u64,
    env0_return: f32,
    /// How many episodes of the run [`Feed::take_finished`] has handed over.
    taken: u64,
    /// Each waiting episode's scatter rows, oldest first.
    scatter: VecDeque<Vec<f32>>,
    /// The episodes [`Feed::take_episodes`] hands over, oldest first.
    episodes: VecDeque<FinishedEpisode>,
    kept_episodes: usize,
}

impl Feed {
    /// A feed that starts at the trainer's present state; episodes finished
    /// before it and not yet taken from the trainer go to [`Feed::take_episodes`].
    pub fn new(trainer: &mut Trainer) -> Feed {
        let workers = trainer.config().a3c_workers.max(1);
        let mut feed = Feed {
            gamma: trainer.config().gamma,
            seed: trainer.config().network.seed,
            tape: Tape::new(),
            page_trace: Vec::new(),
            env0_episode: 1,
            env0_return: 0.0,
            taken: trainer.metrics().episodes,
            scatter: VecDeque::new(),
            episodes: VecDeque::new(),
            kept_episodes: KEPT_EPISODES * workers,
        };
        feed.keep(trainer.take_episodes());
        feed
    }

    /// Reads what update number `update` (0-based) collected.
    pub fn record_rollout(&mut self, trainer: &mut Trainer, update: u64) {
        self.page_trace.clear();
        // Under A3C only worker 0's turns collect with the env 0 shown.
        if trainer.a3c_worker_of(update).unwrap_or(0) == 0 {
            self.record_trace(trainer.env0_trace());
        }
        let finished = trainer.take_episodes();
        // The trainer keeps the last episodes of the rollout, which are the
        // last ones counted.
        let first = (trainer.metrics().episodes + 1).saturating_sub(finished.len() as u64);
        // Only the episodes the scatter keeps are completed, all at once.
        let skip = finished.len().saturating_sub(SCATTER_EPISODES);
        let numbered = || finished.iter().zip(first..).skip(skip);
        let cut: Vec<_> = numbered().filter_map(|(ep, n)| ep.final_state.map(|s| (s, n))).collect();
        let mut tails = completed_returns(trainer.network(), &mut self.tape, self.seed, self.gamma, &cut).into_iter();
        for (ep, n) in numbered() {
            if self.scatter.len() == SCATTER_EPISODES {
                self.scatter.pop_front();
            }
            let tail = ep.final_state.and_then(|_| tails.next());
            self.scatter.push_back(scatter_rows(ep, self.gamma, n, tail));
        }
        self.keep(finished);
    }

    /// An update that took no env steps (a batch given by hand).
    pub fn record_batch_update(&mut self) {
        self.page_trace.clear();
    }

    fn record_trace(&mut self, trace: &[f32]) {
        for step in trace.chunks(TRACE_WIDTH) {
            self.env0_return += REWARD;
            self.page_trace.extend_from_slice(step);
            self.page_trace.extend([self.env0_episode as f32, self.env0_return]);
            if step[TRACE_FLAG] != 0.0 {
                self.env0_episode += 1;
                self.env0_return = 0.0;
            }
        }
    }

    fn keep(&mut self, finished: Vec<FinishedEpisode>) {
        self.episodes.extend(finished);
        let extra = self.episodes.len().saturating_sub(self.kept_episodes);
        self.episodes.drain(..extra);
    }

    /// Env 0 over the last update: a row of [`page_trace_columns`] per step
    /// it took (none when the update collected in other envs, or none).
    pub fn page_trace(&self) -> &[f32] {
        &self.page_trace
    }

    /// Env 0 as it stands, one row of [`page_trace_columns`] with π and V
    /// from the network as it is now: what the cart shows of a run handed
    /// over between updates (loaded from a file).
    pub fn present_row(&mut self, trainer: &Trainer) -> Result<Vec<f32>> {
        let obs = trainer.env0_observation();
        let (probs, values) = trainer.network().forward(&mut self.tape, obs)?;
        let row: [f32; TRACE_WIDTH] = [obs[0], obs[1], obs[2], obs[3], probs[0], probs[1], values[0], 0.0];
        Ok(row.into_iter().chain([self.env0_episode as f32, self.env0_return]).collect())
    }

    /// Every episode finished since the last call (since the feed began, at first).
    pub fn take_finished(&mut self, trainer: &Trainer) -> Finished {
        let all = trainer.episode_rewards();
        let first = (self.taken as usize).min(all.len());
        self.taken = all.len() as u64;
        Finished {
            first_episode: first as u64 + 1,
            global_step: trainer.metrics().global_step,
            rewards: all[first..].iter().map(|&r| r as f64).collect(),
            mean100: mean_rewards_since(all, first),
            scatter: self.scatter.drain(..).flatten().collect(),
        }
    }

    /// The episodes finished since the last call, in the order they
    /// finished, with every step's value and reward: at most the last
    /// [`KEPT_EPISODES`] per collecting worker.
    pub fn take_episodes(&mut self) -> Vec<FinishedEpisode> {
        self.episodes.drain(..).collect()
    }
}

/// Rows [G_t, V(s_t), completed, `number`] of one episode, with
/// G_t = r_t + γ·G_{t+1} and, after the last step, G = `completion` (the
/// continuation's return, for an episode the time limit cut) or 0. Completed
/// is 1 when a completion was given. At most [`SCATTER_STEPS`] evenly spaced
/// steps, always the last one: every `ceil(len / SCATTER_STEPS)`-th counting
/// back from it, in time order.
pub fn scatter_rows(ep: &FinishedEpisode, gamma: f64, number: u64, completion: Option<f64>) -> Vec<f32> {
    let len = ep.rewards.len().min(ep.values.len());
    let mut returns = vec![0.0; len];
    let mut g = completion.unwrap_or(0.0);
    for t in (0..len).rev() {
        g = ep.rewards[t] as f64 + gamma * g;
        returns[t] = g;
    }
    let stride = len.div_ceil(SCATTER_STEPS).max(1);
    let first = len.saturating_sub(1) % stride;
    let completed = if completion.is_some() { 1.0 } else { 0.0 };
    (first..len).step_by(stride).flat_map(|t| [returns[t] as f32, ep.values[t], completed, number as f32]).collect()
}
