//! a2c-playground: Advantage Actor-Critic on CartPole-v1 with its own autodiff.
pub mod error;
pub mod rng;
pub mod math;
pub mod env;
pub mod optim;
pub mod a2c;
