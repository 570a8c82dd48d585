//! CartPole-v1 exactly as Gymnasium 1.4.0 computes it, one env or n with auto-reset.
pub mod cartpole;
pub mod vec_env;

pub use cartpole::{CartPole, Step, MAX_EPISODE_STEPS, OBS_DIM};
pub use vec_env::VecEnv;
