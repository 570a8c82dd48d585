//! The A2C learner: its validated configuration and the advantage estimate.
pub mod check;
pub mod config;
pub mod csv;
pub mod feed;
pub mod gae;
pub mod metrics;
pub mod rollout;
pub mod run;
pub mod trainer;
