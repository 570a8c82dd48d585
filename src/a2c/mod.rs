//! The A2C learner: its validated configuration and the advantage estimate.
pub mod config;
pub mod gae;
mod loss;
pub mod metrics;
pub mod rollout;
pub mod trainer;
