//! Gymnasium 1.4.0's `CartPole-v1` inside its `TimeLimit(500)` wrapper.
//! Every expression keeps Gymnasium's operand order, so the f64 state is the
//! same bits as Gymnasium's (tests/all/cartpole.rs replays its trajectories).
use crate::error::{Error, Result};
use crate::math;
use crate::rng::{streams, Rng};
use crate::snapshot::{Reader, Snapshot, Writer};

/// Length of an observation: cart position, cart velocity, pole angle, pole angular velocity.
pub const OBS_DIM: usize = 4;
/// Gymnasium's `max_episode_steps` for CartPole-v1.
pub const MAX_EPISODE_STEPS: u32 = 500;
/// What every step pays, the terminating one included.
pub const REWARD: f32 = 1.0;

const GRAVITY: f64 = 9.8;
const MASSCART: f64 = 1.0;
const MASSPOLE: f64 = 0.1;
const TOTAL_MASS: f64 = MASSPOLE + MASSCART;
/// Half the pole's length, as in Gymnasium.
const LENGTH: f64 = 0.5;
const POLEMASS_LENGTH: f64 = MASSPOLE * LENGTH;
const FORCE_MAG: f64 = 10.0;
/// Seconds between state updates.
const TAU: f64 = 0.02;
/// The pole angle (12°, in radians) past which an episode terminates.
pub const THETA_THRESHOLD_RADIANS: f64 = 12.0 * 2.0 * std::f64::consts::PI / 360.0;
/// The cart position past which an episode terminates.
pub const X_THRESHOLD: f64 = 2.4;
const RESET_LOW: f64 = -0.05;
const RESET_HIGH: f64 = 0.05;

/// What one call to [`CartPole::step`] returns.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Step {
    pub obs: [f32; OBS_DIM],
    /// [`REWARD`], on every step.
    pub reward: f32,
    /// The pole fell or the cart left the track.
    pub terminated: bool,
    /// This was step [`MAX_EPISODE_STEPS`] of the episode, whether or not it also terminated.
    pub truncated: bool,
}

#[derive(Clone, Debug)]
pub struct CartPole {
    state: [f64; OBS_DIM],
    rng: Rng,
    elapsed_steps: u32,
    running: bool,
}

impl CartPole {
    /// An env whose resets draw from `Rng::new(seed, streams::ENV_RESET)`.
    /// Call [`CartPole::reset`] (or [`CartPole::set_state`]) before stepping.
    pub fn new(seed: u64) -> CartPole {
        CartPole {
            state: [0.0; OBS_DIM],
            rng: Rng::new(seed, streams::ENV_RESET),
            elapsed_steps: 0,
            running: false,
        }
    }

    /// Starts an episode from a state drawn uniformly from (-0.05, 0.05) per component.
    pub fn reset(&mut self) -> [f32; OBS_DIM] {
        for s in &mut self.state {
            *s = self.rng.uniform(RESET_LOW, RESET_HIGH);
        }
        self.start_episode();
        self.obs()
    }

    /// Starts an episode at step 0 from `state` = [x, x_dot, theta, theta_dot].
    pub fn set_state(&mut self, state: &[f64]) -> Result<()> {
        let state: [f64; OBS_DIM] = state.try_into().map_err(|_| {
            Error::new(format!(
                "state: expected {OBS_DIM} numbers [x, x_dot, theta, theta_dot], got {}",
                state.len()
            ))
        })?;
        if let Some(i) = state.iter().position(|v| !v.is_finite()) {
            return Err(Error::new(format!(
                "state[{i}]: must be a finite number, got {}",
                state[i]
            )));
        }
        self.state = state;
        self.start_episode();
        Ok(())
    }

    /// Action 0 pushes the cart left, 1 pushes it right.
    pub fn step(&mut self, action: u32) -> Result<Step> {
        if !self.running {
            return Err(Error::new(
                "step: no episode is running (it ended or never started); call reset() first",
            ));
        }
        let force = match action {
            1 => FORCE_MAG,
            0 => -FORCE_MAG,
            _ => {
                return Err(Error::new(format!(
                    "action: must be 0 (push left) or 1 (push right), got {action}"
                )))
            }
        };
        let [x, x_dot, theta, theta_dot] = self.state;
        let costheta = math::cos_f64(theta);
        let sintheta = math::sin_f64(theta);

        let temp = (force + POLEMASS_LENGTH * (theta_dot * theta_dot) * sintheta) / TOTAL_MASS;
        let thetaacc = (GRAVITY * sintheta - costheta * temp)
            / (LENGTH * (4.0 / 3.0 - MASSPOLE * (costheta * costheta) / TOTAL_MASS));
        let xacc = temp - POLEMASS_LENGTH * thetaacc * costheta / TOTAL_MASS;

        // Explicit Euler: every update reads the velocities from before the step.
        let x = x + TAU * x_dot;
        let x_dot = x_dot + TAU * xacc;
        let theta = theta + TAU * theta_dot;
        let theta_dot = theta_dot + TAU * thetaacc;
        self.state = [x, x_dot, theta, theta_dot];

        // Gymnasium's four comparisons as written (a NaN does not terminate
        // there, where `!range.contains` would).
        #[allow(clippy::manual_range_contains)]
        let terminated = x < -X_THRESHOLD
            || x > X_THRESHOLD
            || theta < -THETA_THRESHOLD_RADIANS
            || theta > THETA_THRESHOLD_RADIANS;
        self.elapsed_steps += 1;
        let truncated = self.elapsed_steps >= MAX_EPISODE_STEPS;
        self.running = !(terminated || truncated);
        Ok(Step {
            obs: self.obs(),
            reward: REWARD,
            terminated,
            truncated,
        })
    }

    pub fn state(&self) -> [f64; OBS_DIM] {
        self.state
    }

    /// Steps taken in the current (or just ended) episode.
    pub fn elapsed_steps(&self) -> u32 {
        self.elapsed_steps
    }

    fn start_episode(&mut self) {
        self.elapsed_steps = 0;
        self.running = true;
    }

    fn obs(&self) -> [f32; OBS_DIM] {
        self.state.map(|v| v as f32)
    }
}

impl Snapshot for CartPole {
    fn save(&self, w: &mut Writer) {
        self.state.iter().for_each(|&s| w.f64(s));
        self.rng.save(w);
        w.u64(self.elapsed_steps as u64);
        w.bool(self.running);
    }
    fn load(&mut self, r: &mut Reader) -> Result<()> {
        for s in &mut self.state {
            *s = r.f64()?;
        }
        self.rng.load(r)?;
        self.elapsed_steps = r.u64()?.min(MAX_EPISODE_STEPS as u64) as u32;
        self.running = r.bool()?;
        Ok(())
    }
}
