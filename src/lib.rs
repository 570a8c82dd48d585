//! a2c-playground: Advantage Actor-Critic on CartPole-v1 with its own autodiff.
//!
//! Layers, each building only on those above it: the error type, math and the
//! seeded generator; the environment; the autodiff; the networks (which take
//! their input size from the environment) and their distribution; the
//! optimisers; the learner; and the JS API.
pub mod error;
pub mod snapshot;
pub mod math;
pub mod trig;
pub mod rng;
pub mod env;
pub mod autodiff;
pub mod nn;
pub mod categorical;
pub mod optim;
pub mod a2c;
#[cfg(target_arch = "wasm32")]
pub mod wasm;
// What the benchmark binaries share.
pub mod bench;
// The measured outcomes the texts cite, from `make bench`.
pub mod claims;
// Several seeds of one setting for the command line (`a2c --seeds`).
pub mod seeds;
