//! A small tape-based reverse-mode autodiff on nalgebra matrices.
//!
//! It knows matrices, parameters and ops; it knows nothing of networks or losses
//! (`nn.rs` and the learner build on it, never the reverse).
//!
//! Convention: a batch is one sample per column, so each sample's features are
//! contiguous in nalgebra's column-major storage and the hot loops in
//! [`kernels`] run over long contiguous rows of features.
pub mod kernels;
pub(crate) mod lanes;
mod params;
mod tape;

pub use kernels::Activation;
pub use params::{ParamId, Params};
pub use tape::{log_softmax_column, Graph, Tape, Var};

/// The matrix type of the whole crate: column-major f32.
pub type Matrix = nalgebra::DMatrix<f32>;
