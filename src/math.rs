//! Every transcendental function of the crate, each with the same bits
//! natively and in wasm, which the std functions (the platform's libm) do not
//! promise: exp and ln from the `libm` crate (plain Rust, no target-specific
//! paths), tanh our own (below), sin and cos our own correctly rounded ones
//! (`trig.rs`).
//!
//! Gymnasium's CartPole calls numpy's cos/sin, which are the platform C
//! library's (glibc here), and glibc is not correctly rounded either; a
//! correctly rounded sin/cos is the closest to it that gives one answer on
//! every target (`trig.rs` says by how much). tests/all/cartpole.rs checks the
//! Gymnasium golden trajectories bit for bit.

pub fn exp_f32(x: f32) -> f32 {
    libm::expf(x)
}

pub fn ln_f32(x: f32) -> f32 {
    libm::logf(x)
}

/// tanh without a libm call: every network with `activation: "tanh"` runs
/// it on each hidden unit of each sample, and libm's `tanhf` (a branchy
/// `expm1f`) was half of the `sb3` preset's time. This one is branch-free, so
/// the loops over it vectorise (it is always inlined: wasm builds otherwise
/// call it per element); it is within 4 ulp of the true tanh (tests/all/math.rs).
///
/// |x| < [`TANH_SERIES_BELOW`]: the odd Taylor series to x¹⁹ (the next term is < 3e-9·|x|).
/// Otherwise 1 − 2/(e^{2|x|} + 1), with |x| capped at 10, where tanh rounds to 1.
#[inline(always)]
pub fn tanh_f32(x: f32) -> f32 {
    let a = x.abs();
    let (series, rational) = (tanh_series(a), tanh_rational(a));
    let t = if a < TANH_SERIES_BELOW { series } else { rational };
    // NaN stays NaN, so a diverging network is still caught.
    if x.is_nan() { x } else { t.copysign(x) }
}

/// Where [`tanh_f32`] changes from its series to its rational form.
pub const TANH_SERIES_BELOW: f32 = 0.55;

/// [`tanh_f32`] for |x| < [`TANH_SERIES_BELOW`] only, with its bits: its
/// series alone. A vector of such inputs needs nothing else.
#[inline(always)]
pub fn tanh_small_f32(x: f32) -> f32 {
    tanh_series(x.abs()).copysign(x)
}

/// [`tanh_f32`] for |x| ≥ [`TANH_SERIES_BELOW`] only (so not NaN), with its
/// bits: its rational form alone.
#[inline(always)]
pub fn tanh_large_f32(x: f32) -> f32 {
    tanh_rational(x.abs()).copysign(x)
}

/// tanh(a) for 0 ≤ a < [`TANH_SERIES_BELOW`].
#[inline(always)]
fn tanh_series(a: f32) -> f32 {
    const SERIES: [f32; 9] = [
        -1.0 / 3.0,
        2.0 / 15.0,
        -17.0 / 315.0,
        62.0 / 2835.0,
        -1382.0 / 155_925.0,
        21_844.0 / 6_081_075.0,
        -929_569.0 / 638_512_875.0,
        6_404_582.0 / 10_854_718_875.0,
        -443_861_162.0 / 1_856_156_927_625.0,
    ];
    let a2 = a * a;
    let mut poly = 0.0f32;
    for c in SERIES.iter().rev() {
        poly = a2 * (c + poly);
    }
    a + a * poly
}

/// tanh(a) for a ≥ [`TANH_SERIES_BELOW`].
#[inline(always)]
fn tanh_rational(a: f32) -> f32 {
    let a = if a > 10.0 { 10.0 } else { a };
    1.0 - 2.0 / (exp_small_f32(2.0 * a) + 1.0)
}

/// e^y for 0 ≤ y ≤ 20 (tanh's range), branch-free: y = k·ln 2 + r with
/// |r| ≤ ln 2 / 2, e^r by its Taylor series to r⁷ (remainder < 6e-9), times 2^k.
#[inline(always)]
fn exp_small_f32(y: f32) -> f32 {
    const LOG2_E: f32 = std::f32::consts::LOG2_E;
    // ln 2 split so that k·LN2_HI is exact for the k that occur here.
    const LN2_HI: f32 = 0.693_145_751_953_125;
    const LN2_LO: f32 = 1.428_606_765_330_187e-6;
    // Adding and removing 1.5·2^23 rounds to the nearest integer without a
    // libm call. While the sum is between 2^23 and 2^24 its bits are ROUND's
    // plus k, which gives the integer k without a float-to-int conversion
    // (x86 has no vector one that saturates as Rust's `as i32` must).
    const ROUND: f32 = 12_582_912.0;
    let shifted = y * LOG2_E + ROUND;
    let k = shifted - ROUND;
    let k_int = shifted.to_bits().wrapping_sub(ROUND.to_bits());
    let r = (y - k * LN2_HI) - k * LN2_LO;
    let p = 1.0
        + r * (1.0
            + r * (1.0 / 2.0
                + r * (1.0 / 6.0 + r * (1.0 / 24.0 + r * (1.0 / 120.0 + r * (1.0 / 720.0 + r * (1.0 / 5040.0)))))));
    p * f32::from_bits(k_int.wrapping_add(127) << 23)
}

pub fn ln_f64(x: f64) -> f64 {
    libm::log(x)
}

pub fn sqrt_f64(x: f64) -> f64 {
    libm::sqrt(x)
}

pub fn cos_f64(x: f64) -> f64 {
    crate::trig::cos(x)
}

pub fn sin_f64(x: f64) -> f64 {
    crate::trig::sin(x)
}
