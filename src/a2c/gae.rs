//! Generalised Advantage Estimation over a rollout, per environment, backwards
//! in time, and the tutorial's advantage normalisation.
//!
//! Buffers are flat `[n_steps × n_envs]`: step `t` of environment `e` is at
//! index `t * n_envs + e`. Each environment's trace reads only its own column,
//! so environments never mix (the tutorial's flattened loop mixes them).
use crate::error::{Error, Result};

/// One rollout, as the trainer collected it.
#[derive(Clone, Copy, Debug)]
pub struct Rollout<'a> {
    pub n_envs: usize,
    /// r_t, the reward of step t.
    pub rewards: &'a [f32],
    /// V(s_t), of the observation step t acted on.
    pub values: &'a [f32],
    /// V of the observation that followed step t in that environment. For a
    /// step that ended an episode this is V of the episode's final
    /// observation, never of the reset observation; otherwise it equals
    /// `values` at step t+1, and at the last step it is the bootstrap value.
    pub next_values: &'a [f32],
    /// The episode ended by failure: no bootstrap from `next_values`.
    /// With `bootstrap_truncated` off the trainer passes `done` here, which
    /// treats a time-out as a failure, as the tutorial does.
    pub terminated: &'a [bool],
    /// The episode ended (terminated or truncated): the trace is cut.
    pub done: &'a [bool],
}

/// What GAE computes from a rollout, each `[n_steps × n_envs]`.
pub struct Estimates<'a> {
    /// δ_t = r_t + γ·V_next,t·(1 − terminated_t) − V_t
    pub deltas: &'a mut [f32],
    /// A_t = δ_t + γλ·(1 − done_t)·A_{t+1}
    pub advantages: &'a mut [f32],
    /// R_t = A_t + V_t
    pub returns: &'a mut [f32],
}

/// Fills `out` from the rollout (see [`Estimates`] for the formulas).
pub fn compute_gae(rollout: &Rollout, gamma: f32, gae_lambda: f32, out: Estimates) -> Result<()> {
    let Estimates { deltas, advantages, returns } = out;
    let n = rollout.rewards.len();
    check_lengths(rollout, n, [("deltas", deltas.len()), ("advantages", advantages.len()), ("returns", returns.len())])?;
    let n_envs = rollout.n_envs;
    let gamma_lambda = gamma * gae_lambda;
    // Walking the flat buffer backwards visits every step of a later time
    // before any of an earlier one, so A_{t+1} of the same env is ready at i + n_envs.
    for i in (0..n).rev() {
        let value = rollout.values[i];
        let delta = if rollout.terminated[i] {
            rollout.rewards[i] - value
        } else {
            rollout.rewards[i] + gamma * rollout.next_values[i] - value
        };
        let next_advantage = if rollout.done[i] || i + n_envs >= n {
            0.0
        } else {
            advantages[i + n_envs]
        };
        deltas[i] = delta;
        advantages[i] = delta + gamma_lambda * next_advantage;
        returns[i] = advantages[i] + value;
    }
    Ok(())
}

fn check_lengths(rollout: &Rollout, n: usize, outputs: [(&str, usize); 3]) -> Result<()> {
    if rollout.n_envs == 0 || !n.is_multiple_of(rollout.n_envs) {
        return Err(Error::new(format!(
            "compute_gae: n_envs must be at least 1 and divide the rollout length {n}, got {}",
            rollout.n_envs
        )));
    }
    let lengths = [
        ("values", rollout.values.len()),
        ("next_values", rollout.next_values.len()),
        ("terminated", rollout.terminated.len()),
        ("done", rollout.done.len()),
    ];
    for (name, len) in lengths.into_iter().chain(outputs) {
        if len != n {
            return Err(Error::new(format!(
                "compute_gae: {name} must have the length of rewards ({n}), got {len}"
            )));
        }
    }
    Ok(())
}

/// The tutorial's `(A − mean) / (std + 1e-8)` with the unbiased std, in place.
///
/// Mean and variance are accumulated in `f64` in index order (PyTorch's std
/// accumulates in double too), then rounded to `f32` and applied in `f32` as
/// PyTorch does. A batch of one has no unbiased std (PyTorch returns NaN);
/// here its std counts as 0, so the single advantage becomes 0 instead of
/// poisoning the update with NaN.
pub fn normalize_advantages(advantages: &mut [f32]) {
    let n = advantages.len();
    if n == 0 {
        return;
    }
    let mean = advantages.iter().map(|&a| a as f64).sum::<f64>() / n as f64;
    let std = if n > 1 {
        let sum_sq: f64 = advantages
            .iter()
            .map(|&a| {
                let d = a as f64 - mean;
                d * d
            })
            .sum();
        (sum_sq / (n - 1) as f64).sqrt() as f32
    } else {
        0.0
    };
    let mean = mean as f32;
    let denom = std + 1e-8;
    for a in advantages {
        *a = (*a - mean) / denom;
    }
}
