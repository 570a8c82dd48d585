//! The A2C learner: its configuration, rollouts, advantage estimate, loss and
//! trainer, and what the page and the CSV read after each update.
pub mod check;
pub mod completion;
pub mod config;
pub mod csv;
pub mod downsample;
pub mod feed;
pub mod frame;
pub mod gae;
mod loss;
pub mod metrics;
pub mod rollout;
pub mod run;
pub mod session;
pub mod state_map;
pub mod trainer;
