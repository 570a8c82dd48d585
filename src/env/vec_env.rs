//! n CartPoles stepped together with auto-reset, writing into buffers that are
//! allocated once. Observations are env-major (env i's 4 floats contiguous),
//! which is a 4×n column-major matrix with one sample per column:
//! `Matrix::from_column_slice(OBS_DIM, n, vec_env.observations())`.
use super::cartpole::{CartPole, OBS_DIM};
use crate::error::{Error, Result};
use crate::snapshot::{Reader, Snapshot, Writer};

#[derive(Clone, Debug)]
pub struct VecEnv {
    envs: Vec<CartPole>,
    observations: Vec<f32>,
    final_observations: Vec<f32>,
    /// The f64 state each env's last ended episode ended in.
    final_states: Vec<[f64; OBS_DIM]>,
    rewards: Vec<f32>,
    terminated: Vec<bool>,
    truncated: Vec<bool>,
    running_returns: Vec<f32>,
    episode_returns: Vec<f32>,
    episode_lengths: Vec<u32>,
    started: bool,
}

impl VecEnv {
    /// `n` envs; env i is seeded with `seed + i` (wrapping), as Gymnasium
    /// seeds its vector envs. Call [`VecEnv::reset`] before stepping.
    pub fn new(n: usize, seed: u64) -> Result<VecEnv> {
        if n == 0 {
            return Err(Error::new("n_envs: must be at least 1, got 0"));
        }
        Ok(VecEnv {
            envs: (0..n as u64)
                .map(|i| CartPole::new(seed.wrapping_add(i)))
                .collect(),
            observations: vec![0.0; n * OBS_DIM],
            final_observations: vec![0.0; n * OBS_DIM],
            final_states: vec![[0.0; OBS_DIM]; n],
            rewards: vec![0.0; n],
            terminated: vec![false; n],
            truncated: vec![false; n],
            running_returns: vec![0.0; n],
            episode_returns: vec![0.0; n],
            episode_lengths: vec![0; n],
            started: false,
        })
    }

    pub fn num_envs(&self) -> usize {
        self.envs.len()
    }

    /// Resets every env and returns the n×4 observations.
    pub fn reset(&mut self) -> &[f32] {
        for (i, env) in self.envs.iter_mut().enumerate() {
            let obs = env.reset();
            self.observations[i * OBS_DIM..(i + 1) * OBS_DIM].copy_from_slice(&obs);
        }
        self.final_observations.copy_from_slice(&self.observations);
        self.running_returns.fill(0.0);
        self.rewards.fill(0.0);
        self.terminated.fill(false);
        self.truncated.fill(false);
        self.episode_returns.fill(0.0);
        self.episode_lengths.fill(0);
        self.started = true;
        &self.observations
    }

    /// Steps env i with `actions[i]` (0 or 1); an env whose episode ends is
    /// reset at once. All actions are checked first, so an error changes nothing.
    pub fn step(&mut self, actions: &[u32]) -> Result<()> {
        self.step_active(actions, None)
    }

    /// [`VecEnv::step`] of only the envs `active` marks (all when none); the
    /// others stay where they are, with no reward and no episode end.
    pub fn step_active(&mut self, actions: &[u32], active: Option<&[bool]>) -> Result<()> {
        if active.is_some_and(|a| a.len() != self.envs.len()) {
            return Err(Error::new(format!("active: expected {} flags (one per env)", self.envs.len())));
        }
        if !self.started {
            return Err(Error::new(
                "step: the envs have not been reset; call reset() first",
            ));
        }
        if actions.len() != self.envs.len() {
            return Err(Error::new(format!(
                "actions: expected {} actions (one per env), got {}",
                self.envs.len(),
                actions.len()
            )));
        }
        if let Some(i) = actions.iter().position(|&a| a > 1) {
            return Err(Error::new(format!(
                "actions[{i}]: must be 0 (push left) or 1 (push right), got {}",
                actions[i]
            )));
        }
        for (i, (env, &action)) in self.envs.iter_mut().zip(actions).enumerate() {
            if active.is_some_and(|a| !a[i]) {
                self.rewards[i] = 0.0;
                self.terminated[i] = false;
                self.truncated[i] = false;
                self.episode_returns[i] = 0.0;
                self.episode_lengths[i] = 0;
                continue;
            }
            let step = env.step(action)?;
            let slot = i * OBS_DIM..(i + 1) * OBS_DIM;
            self.final_observations[slot.clone()].copy_from_slice(&step.obs);
            self.rewards[i] = step.reward;
            self.terminated[i] = step.terminated;
            self.truncated[i] = step.truncated;
            self.running_returns[i] += step.reward;
            if step.terminated || step.truncated {
                self.episode_returns[i] = self.running_returns[i];
                self.episode_lengths[i] = env.elapsed_steps();
                self.final_states[i] = env.state();
                self.running_returns[i] = 0.0;
                self.observations[slot].copy_from_slice(&env.reset());
            } else {
                self.episode_returns[i] = 0.0;
                self.episode_lengths[i] = 0;
                self.observations[slot].copy_from_slice(&step.obs);
            }
        }
        Ok(())
    }

    /// n×4 observations to act on next: after an episode ended, the first
    /// observation of the new one.
    pub fn observations(&self) -> &[f32] {
        &self.observations
    }

    /// n×4 observations each env's last action led to, before any auto-reset.
    /// For an env that was truncated this is the state to bootstrap from;
    /// for one still running it equals its slot in [`VecEnv::observations`].
    pub fn final_observations(&self) -> &[f32] {
        &self.final_observations
    }

    /// The f64 state in which env `i`'s last ended episode ended, before
    /// the auto-reset: where a continuation of that episode starts.
    pub fn final_state(&self, i: usize) -> [f64; OBS_DIM] {
        self.final_states[i]
    }

    pub fn rewards(&self) -> &[f32] {
        &self.rewards
    }

    pub fn terminated(&self) -> &[bool] {
        &self.terminated
    }

    pub fn truncated(&self) -> &[bool] {
        &self.truncated
    }

    /// For each env whose episode ended on the last step, that episode's
    /// return; 0 for the others.
    pub fn episode_returns(&self) -> &[f32] {
        &self.episode_returns
    }

    /// For each env whose episode ended on the last step, that episode's
    /// length in steps; 0 for the others.
    pub fn episode_lengths(&self) -> &[u32] {
        &self.episode_lengths
    }

    /// The f64 state of env `i` (for drawing it).
    pub fn state(&self, i: usize) -> Result<[f64; OBS_DIM]> {
        self.envs.get(i).map(CartPole::state).ok_or_else(|| {
            Error::new(format!(
                "env index: must be below {} (the number of envs), got {i}",
                self.envs.len()
            ))
        })
    }
}

impl Snapshot for VecEnv {
    fn save(&self, w: &mut Writer) {
        self.envs.iter().for_each(|e| e.save(w));
        for xs in [&self.observations, &self.final_observations, &self.rewards, &self.running_returns, &self.episode_returns] {
            w.f32s(xs);
        }
        w.bools(&self.terminated);
        w.bools(&self.truncated);
        self.episode_lengths.iter().for_each(|&l| w.u64(l as u64));
        w.bool(self.started);
    }
    fn load(&mut self, r: &mut Reader) -> Result<()> {
        for e in &mut self.envs {
            e.load(r)?;
        }
        for xs in [
            &mut self.observations,
            &mut self.final_observations,
            &mut self.rewards,
            &mut self.running_returns,
            &mut self.episode_returns,
        ] {
            r.f32s_into(xs)?;
        }
        r.bools_into(&mut self.terminated)?;
        r.bools_into(&mut self.truncated)?;
        for l in &mut self.episode_lengths {
            *l = r.u64()?.min(u32::MAX as u64) as u32;
        }
        self.started = r.bool()?;
        Ok(())
    }
}
