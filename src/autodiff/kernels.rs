//! The three products of a linear layer, written so they vectorise without
//! reordering any sum: native and wasm (simd128) give the same bits.
//!
//! All matrices are column-major slices. With `W` (out×in), a batch `X` (in×N)
//! and the upstream gradient `G` (out×N):
//! - forward `act(W·X + b·1ᵀ)` [`dense`] (and plain `W·X`, [`matmul`])
//! - weight grad `G·Xᵀ`        [`add_a_bt`]
//! - input grad `Wᵀ·G`         [`add_at_b`]
//!
//! All three are one register-blocked "axpy" kernel: a strip of rows of one
//! column of the left matrix is scaled into NR accumulators; every output
//! element is still the plain sum over the inner index in ascending order,
//! exactly what the textbook triple loop computes, on every target. (The
//! third transposes `W` first, so that its strips are contiguous too.)
//!
//! The vector lanes run across output rows, never along a sum, so the width
//! of the vectors changes only how many outputs are computed at once: on
//! x86-64 the kernels are compiled three times, for SSE2 (the baseline), AVX2
//! and AVX-512, and the widest the CPU has runs (chosen at run time). None of
//! them fuses a multiply and an add, so all give the bits of wasm's simd128.
use crate::math;

/// Rows per register block with 128-bit vectors (SSE2, wasm simd128): two vectors of f32.
const ROWS_128: usize = 8;
/// With AVX2: two 256-bit vectors.
#[cfg(target_arch = "x86_64")]
const ROWS_256: usize = 16;
/// With AVX-512: two 512-bit vectors.
#[cfg(target_arch = "x86_64")]
const ROWS_512: usize = 32;
/// Columns per register block.
const NR: usize = 4;

/// What a layer applies to `W·x + b`, elementwise.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Activation {
    Identity,
    Relu,
    Tanh,
}

#[inline(always)]
pub fn relu(x: f32) -> f32 {
    if x > 0.0 {
        x
    } else {
        0.0
    }
}

/// Defines `pub fn $name(args)` that runs `$generic::<ROWS>(args)` compiled
/// for the widest vectors the CPU has, `ROWS` being that width's rows per
/// register block. The generic body is `#[inline(always)]`, so each
/// instance is vectorised for its own target features.
macro_rules! widest {
    ($(#[$doc:meta])* pub fn $name:ident($($arg:ident: $ty:ty),* $(,)?) => $generic:ident) => {
        $(#[$doc])*
        #[allow(clippy::too_many_arguments)]
        pub fn $name($($arg: $ty),*) {
            #[cfg(target_arch = "x86_64")]
            {
                #[target_feature(enable = "avx512f")]
                #[allow(clippy::too_many_arguments)]
                unsafe fn avx512($($arg: $ty),*) {
                    $generic::<ROWS_512>($($arg),*)
                }
                #[target_feature(enable = "avx2")]
                #[allow(clippy::too_many_arguments)]
                unsafe fn avx2($($arg: $ty),*) {
                    $generic::<ROWS_256>($($arg),*)
                }
                if std::arch::is_x86_feature_detected!("avx512f") {
                    // SAFETY: the CPU has the features the function is compiled for.
                    return unsafe { avx512($($arg),*) };
                }
                if std::arch::is_x86_feature_detected!("avx2") {
                    // SAFETY: as above.
                    return unsafe { avx2($($arg),*) };
                }
            }
            $generic::<ROWS_128>($($arg),*)
        }
    };
}

/// `out[r, c] = finish(out[r, c], Σ_s a[r, s] · b[s·ss + c·sc])` for `a` of
/// shape `m × s_len` and `out` of shape `m × n_cols`; the strides let `b` be
/// read as itself or transposed. The sum over `s` runs in ascending order
/// from zero; `finish` stores it or adds it to what is there.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn axpy_gemm<const MR: usize>(
    a: &[f32],
    m: usize,
    s_len: usize,
    b: &[f32],
    ss: usize,
    sc: usize,
    out: &mut [f32],
    n_cols: usize,
    finish: impl Fn(f32, f32) -> f32 + Copy,
) {
    assert_eq!(a.len(), m * s_len);
    assert_eq!(out.len(), m * n_cols);
    if m * s_len * n_cols == 0 {
        out.iter_mut().for_each(|o| *o = finish(*o, 0.0));
        return;
    }
    assert!((s_len - 1) * ss + (n_cols - 1) * sc < b.len(), "axpy_gemm: b is too short");
    let mut c0 = 0;
    while c0 + NR <= n_cols {
        rows::<MR, NR>(a, m, s_len, b, ss, sc, out, c0, finish);
        c0 += NR;
    }
    while c0 < n_cols {
        rows::<MR, 1>(a, m, s_len, b, ss, sc, out, c0, finish);
        c0 += 1;
    }
}

/// All rows of the `NC` output columns starting at `c0`: blocks of `MR`
/// rows, then of [`ROWS_128`], then single rows.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn rows<const MR: usize, const NC: usize>(
    a: &[f32],
    m: usize,
    s_len: usize,
    b: &[f32],
    ss: usize,
    sc: usize,
    out: &mut [f32],
    c0: usize,
    finish: impl Fn(f32, f32) -> f32 + Copy,
) {
    let mut r0 = 0;
    while r0 + MR <= m {
        block::<MR, NC>(a, m, s_len, b, ss, sc, out, r0, c0, finish);
        r0 += MR;
    }
    while MR > ROWS_128 && r0 + ROWS_128 <= m {
        block::<ROWS_128, NC>(a, m, s_len, b, ss, sc, out, r0, c0, finish);
        r0 += ROWS_128;
    }
    while r0 < m {
        block::<1, NC>(a, m, s_len, b, ss, sc, out, r0, c0, finish);
        r0 += 1;
    }
}

/// One `MRB × NC` register block of the output.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn block<const MRB: usize, const NC: usize>(
    a: &[f32],
    m: usize,
    s_len: usize,
    b: &[f32],
    ss: usize,
    sc: usize,
    out: &mut [f32],
    r0: usize,
    c0: usize,
    finish: impl Fn(f32, f32) -> f32 + Copy,
) {
    debug_assert!(r0 + MRB <= m && c0 + NC <= out.len() / m);
    let mut acc = [[0.0f32; MRB]; NC];
    for s in 0..s_len {
        // SAFETY: r0 + MRB ≤ m and s < s_len, so the strip lies in `a`
        // (a.len() = m·s_len); c0 + c < n_cols, so the index is at most
        // (s_len − 1)·ss + (n_cols − 1)·sc < b.len(), both checked by `axpy_gemm`.
        let strip: &[f32; MRB] = unsafe { &*a.as_ptr().add(s * m + r0).cast() };
        for (c, acc_c) in acc.iter_mut().enumerate() {
            let coef = unsafe { *b.get_unchecked(s * ss + (c0 + c) * sc) };
            for r in 0..MRB {
                acc_c[r] += strip[r] * coef;
            }
        }
    }
    for (c, acc_c) in acc.iter().enumerate() {
        let col = &mut out[(c0 + c) * m + r0..(c0 + c) * m + r0 + MRB];
        for r in 0..MRB {
            col[r] = finish(col[r], acc_c[r]);
        }
    }
}

#[inline(always)]
fn matmul_generic<const MR: usize>(a: &[f32], m: usize, k: usize, b: &[f32], n: usize, out: &mut [f32]) {
    assert_eq!(b.len(), k * n);
    axpy_gemm::<MR>(a, m, k, b, 1, k, out, n, |_, sum| sum);
}

widest! {
    /// `out = a · b` with `a` m×k, `b` k×n, `out` m×n.
    pub fn matmul(a: &[f32], m: usize, k: usize, b: &[f32], n: usize, out: &mut [f32]) => matmul_generic
}

#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn dense_generic<const MR: usize>(
    w: &[f32],
    m: usize,
    k: usize,
    x: &[f32],
    n: usize,
    bias: &[f32],
    activation: Activation,
    out: &mut [f32],
) {
    assert_eq!(x.len(), k * n);
    assert_eq!(bias.len(), m);
    axpy_gemm::<MR>(w, m, k, x, 1, k, out, n, |_, sum| sum);
    // A second pass over the output, still in L1 cache, vectorises the
    // activation whole; one loop per activation, so none tests which it is per element.
    let columns = out.chunks_exact_mut(m);
    match activation {
        Activation::Identity => columns.for_each(|col| add_map(col, bias, |v| v)),
        Activation::Relu => columns.for_each(|col| add_map(col, bias, relu)),
        Activation::Tanh => columns.for_each(|col| add_map(col, bias, math::tanh_f32)),
    }
}

/// `col[r] = f(col[r] + bias[r])`.
#[inline(always)]
fn add_map(col: &mut [f32], bias: &[f32], f: impl Fn(f32) -> f32) {
    for (o, &b) in col.iter_mut().zip(bias) {
        *o = f(*o + b);
    }
}

widest! {
    /// `out = act(w · x + bias·1ᵀ)` with `w` m×k, `x` k×n, `bias` m×1:
    /// [`matmul`], then the bias added, then `act`, element by element.
    pub fn dense(
        w: &[f32],
        m: usize,
        k: usize,
        x: &[f32],
        n: usize,
        bias: &[f32],
        activation: Activation,
        out: &mut [f32],
    ) => dense_generic
}

#[inline(always)]
fn add_a_bt_generic<const MR: usize>(a: &[f32], m: usize, n: usize, b: &[f32], k: usize, out: &mut [f32]) {
    assert_eq!(b.len(), k * n);
    axpy_gemm::<MR>(a, m, n, b, k, 1, out, k, |old, sum| old + sum);
}

widest! {
    /// `out += a · bᵀ` with `a` m×n, `b` k×n, `out` m×k (the weight gradient `G·Xᵀ`).
    pub fn add_a_bt(a: &[f32], m: usize, n: usize, b: &[f32], k: usize, out: &mut [f32]) => add_a_bt_generic
}

#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn add_at_b_generic<const MR: usize>(
    a: &[f32],
    m: usize,
    k: usize,
    b: &[f32],
    n: usize,
    out: &mut [f32],
    scratch: &mut Vec<f32>,
) {
    assert_eq!(a.len(), m * k);
    // Every element is written below, so the buffer is only ever grown.
    scratch.resize(k * m, 0.0);
    // aᵀ is k×m: its column r is row r of a.
    for (p, a_col) in a.chunks_exact(m).enumerate() {
        for (r, &v) in a_col.iter().enumerate() {
            scratch[r * k + p] = v;
        }
    }
    assert_eq!(b.len(), m * n);
    axpy_gemm::<MR>(scratch, k, m, b, 1, m, out, n, |old, sum| old + sum);
}

widest! {
    /// `out += aᵀ · b` with `a` m×k, `b` m×n, `out` k×n (the input gradient `Wᵀ·G`).
    /// `a` is first transposed into `scratch`, so this too is the axpy kernel,
    /// summing over the m rows of `a` in ascending order.
    pub fn add_at_b(a: &[f32], m: usize, k: usize, b: &[f32], n: usize, out: &mut [f32], scratch: &mut Vec<f32>) => add_at_b_generic
}

#[inline(always)]
fn activation_grad_generic<const MR: usize>(activation: Activation, g: &[f32], y: &[f32], dz: &mut Vec<f32>) {
    dz.clear();
    let pairs = g.iter().zip(y);
    match activation {
        Activation::Identity => dz.extend_from_slice(g),
        Activation::Relu => dz.extend(pairs.map(|(&gi, &yi)| if yi > 0.0 { gi } else { 0.0 })),
        Activation::Tanh => dz.extend(pairs.map(|(&gi, &yi)| gi * (1.0 - yi * yi))),
    }
}

widest! {
    /// `dz = g · act'(z)` into `dz`, from `y = act(z)`: `g` for the identity,
    /// `g·[y > 0]` for relu, `g·(1 − y²)` for tanh.
    pub fn activation_grad(activation: Activation, g: &[f32], y: &[f32], dz: &mut Vec<f32>) => activation_grad_generic
}
