//! Every integration test file is a module of this one crate, so `cargo test`
//! and `wasm-pack test --node` link one test binary, not one per file. A
//! module that runs on one target only says so in its own `#![cfg]`.

mod autodiff;
mod bench;
mod cartpole;
mod checkpoint;
mod claims;
mod cli;
mod completion;
mod config;
mod diagnostics;
mod feed;
mod fingerprint;
mod frame;
mod gae;
mod js_api;
mod last_update;
mod learning;
mod math;
mod metric_table;
mod nn;
mod optim;
mod presets;
mod reinforce;
mod remedies;
mod seeds;
mod session;
mod state_map;
mod trainer;
mod trig;
