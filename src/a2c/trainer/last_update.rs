//! What the last update computed, step by step, for a page that shows the
//! computation: the rollout buffer as GAE left it, and what the loss used.
//! The update only copies what it already has into reused buffers; the
//! derived columns (log π of the action taken, each state's entropy) are
//! worked out when they are asked for.
use super::{Losses, Trainer};
use crate::a2c::rollout::RolloutBuffer;
use crate::math;
use crate::nn::N_ACTIONS;

/// What one update used beside its rollout buffer.
#[derive(Clone, Debug, Default)]
pub(super) struct Record {
    /// The buffer and this record describe the last update (not a batch given by hand).
    pub valid: bool,
    /// The advantages the policy loss used.
    pub normalized_advantages: Vec<f32>,
    /// log π(·|s) of both actions per sample, as the loss recorded them.
    pub log_probs: Vec<f32>,
    pub losses: Losses,
    /// The entropy coefficient c2 of this update (it follows the schedule, if any).
    pub entropy_coef: f32,
    /// The factor clipping applied to the gradient of the last step; 1 when none.
    pub clip_coef: f32,
    /// L_V before each value step, when there are several.
    pub value_step_losses: Vec<f32>,
}

/// The loss terms of [`LastUpdate::losses`], under the tutorial's names.
pub const LOSS_TERMS: [&str; 8] =
    ["policy_loss", "value_loss", "entropy", "total_loss", "value_term", "entropy_term", "grad_norm", "clip_coef"];

/// The last update: each per-sample column step-major (`t·n_envs + e`), or
/// episode after episode in the mc modes.
pub struct LastUpdate<'a> {
    buf: &'a RolloutBuffer,
    record: &'a Record,
    value_coef: f32,
    has_target: bool,
    pub gamma: f64,
    pub gae_lambda: f64,
}

impl LastUpdate<'_> {
    pub fn n_envs(&self) -> usize {
        self.buf.n_envs
    }

    /// The rollout's length; none for whole episodes (see [`Self::episode_lengths`]).
    pub fn n_steps(&self) -> Option<usize> {
        self.episode_lengths().is_none().then_some(self.buf.n_steps)
    }

    /// In the mc modes, each env's episode length: every per-sample column
    /// holds env 0's episode, then env 1's, and so on. None for a rollout.
    pub fn episode_lengths(&self) -> Option<&[usize]> {
        let lengths = &self.buf.episode_lengths;
        (!lengths.is_empty()).then_some(lengths.as_slice())
    }

    /// 4 floats per sample: x, ẋ, θ, θ̇.
    pub fn obs(&self) -> &[f32] {
        &self.buf.obs
    }

    pub fn actions(&self) -> Vec<f32> {
        self.buf.actions.iter().map(|&a| a as f32).collect()
    }

    pub fn rewards(&self) -> &[f32] {
        &self.buf.rewards
    }

    /// 1 where the pole fell or the cart left the track.
    pub fn terminated(&self) -> Vec<f32> {
        flags(self.buf.terminated.iter().copied())
    }

    /// 1 where the time limit ended the episode.
    pub fn truncated(&self) -> Vec<f32> {
        flags(self.buf.done.iter().zip(&self.buf.terminated).map(|(&d, &t)| d && !t))
    }

    /// V(s_t), as the rollout recorded it.
    pub fn values(&self) -> &[f32] {
        &self.buf.values
    }

    /// The V(s_{t+1}) the bootstrap used. Where no bootstrap happens (the
    /// pole fell, or a time-out with `bootstrap_truncated` off) no V was
    /// computed unless a target critic computes all of them: there it is 0.
    pub fn next_values(&self) -> Vec<f32> {
        let b = self.buf;
        let unused = |i: usize| b.no_bootstrap[i] && !self.has_target;
        (0..b.next_values.len()).map(|i| if unused(i) { 0.0 } else { b.next_values[i] }).collect()
    }

    /// δ_t = r_t + γ·V(s_{t+1})·(1 − no bootstrap) − V(s_t)
    pub fn deltas(&self) -> &[f32] {
        &self.buf.deltas
    }

    /// GAE's Â_t, before normalisation.
    pub fn advantages(&self) -> &[f32] {
        &self.buf.advantages
    }

    /// What the policy loss used: Â_t normalised, or Â_t when the config does not normalise.
    pub fn normalized_advantages(&self) -> &[f32] {
        &self.record.normalized_advantages
    }

    /// R_t = Â_t + V(s_t), the critic's target.
    pub fn returns(&self) -> &[f32] {
        &self.buf.returns
    }

    /// log π(a_t|s_t) of the action taken.
    pub fn log_probs(&self) -> Vec<f32> {
        let lp = &self.record.log_probs;
        self.buf.actions.iter().enumerate().map(|(i, &a)| lp[i * N_ACTIONS + a]).collect()
    }

    /// H(π(·|s_t)) = −Σ_a π·log π, per sample.
    pub fn entropies(&self) -> Vec<f32> {
        let per_state = |lp: &[f32]| -lp.iter().map(|&l| math::exp_f32(l) * l).sum::<f32>();
        self.record.log_probs.chunks(N_ACTIONS).map(per_state).collect()
    }

    /// The values of [`LOSS_TERMS`], name for name: value_term = c1·L_V,
    /// entropy_term = −c2·H, as the total adds them.
    pub fn losses(&self) -> [f32; 8] {
        let Losses { policy_loss, value_loss, entropy, total_loss, grad_norm } = self.record.losses;
        let value_term = self.value_coef * value_loss;
        let entropy_term = -self.record.entropy_coef * entropy;
        [policy_loss, value_loss, entropy, total_loss, value_term, entropy_term, grad_norm, self.record.clip_coef]
    }

    /// L_V before each value step when `critic_updates` > 1, else empty.
    pub fn value_step_losses(&self) -> &[f32] {
        &self.record.value_step_losses
    }
}

fn flags(xs: impl Iterator<Item = bool>) -> Vec<f32> {
    xs.map(|x| if x { 1.0 } else { 0.0 }).collect()
}

impl Trainer {
    /// The last update's batch and losses; none before the first update,
    /// after a reset, after a failed update and after [`Trainer::update_from_batch`].
    pub fn last_update(&self) -> Option<LastUpdate<'_>> {
        let c = &self.config;
        self.record.valid.then_some(LastUpdate {
            buf: &self.buf,
            record: &self.record,
            value_coef: c.value_coef as f32,
            has_target: self.target.is_some(),
            gamma: c.gamma,
            gae_lambda: c.gae_lambda,
        })
    }
}
