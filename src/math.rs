//! Every transcendental function of the crate. The `libm` crate is plain Rust
//! with no target-specific code paths, so native and wasm give the same bits,
//! which the std functions (the platform's libm) do not promise.
//!
//! Gymnasium's CartPole calls numpy's cos/sin, which are the platform C
//! library's, so its last bit differs between platforms (glibc, glibc's FMA
//! variant, musl). `libm` is musl's algorithm; tests/cartpole.rs checks that
//! it reproduces the Gymnasium golden trajectories bit for bit.

pub fn exp_f32(x: f32) -> f32 {
    libm::expf(x)
}

pub fn ln_f32(x: f32) -> f32 {
    libm::logf(x)
}

pub fn tanh_f32(x: f32) -> f32 {
    libm::tanhf(x)
}

pub fn sqrt_f32(x: f32) -> f32 {
    libm::sqrtf(x)
}

pub fn powf_f32(x: f32, y: f32) -> f32 {
    libm::powf(x, y)
}

pub fn ln_f64(x: f64) -> f64 {
    libm::log(x)
}

pub fn sqrt_f64(x: f64) -> f64 {
    libm::sqrt(x)
}

pub fn cos_f64(x: f64) -> f64 {
    libm::cos(x)
}

pub fn sin_f64(x: f64) -> f64 {
    libm::sin(x)
}
