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
//! column of the left matrix is scaled into NC accumulators, held in vector
//! registers (lanes.rs); every output
//! element is still the plain sum over the inner index in ascending order,
//! exactly what the textbook triple loop computes, on every target. (The
//! third transposes `W` or `G` first, so that its strips are contiguous too.)
//!
//! The vector lanes run across output rows, never along a sum, so the width
//! of the vectors changes only how many outputs are computed at once: on
//! x86-64 the kernels are compiled three times, for SSE2 (the baseline), AVX2
//! and AVX-512, and the widest the CPU has runs (chosen at run time). None of
//! them fuses a multiply and an add, so all give the bits of wasm's simd128.
use super::lanes::{self, Lanes};
use crate::math;

/// Columns per register block.
const NC: usize = 4;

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

/// Defines `fn $name(args)` that runs `$generic::<V>(args)` compiled
/// for the widest vectors the CPU has, `V` being that width's [`Lanes`]. The
/// generic body is `#[inline(always)]`, so each instance is vectorised for
/// its own target features.
macro_rules! widest {
    ($(#[$doc:meta])* $vis:vis fn $name:ident($($arg:ident: $ty:ty),* $(,)?) $(-> $ret:ty)? => $generic:ident) => {
        $(#[$doc])*
        #[allow(clippy::too_many_arguments)]
        $vis fn $name($($arg: $ty),*) $(-> $ret)? {
            #[cfg(target_arch = "x86_64")]
            {
                #[target_feature(enable = "avx512f")]
                #[allow(clippy::too_many_arguments)]
                unsafe fn avx512($($arg: $ty),*) $(-> $ret)? {
                    $generic::<$crate::autodiff::lanes::F32x16>($($arg),*)
                }
                #[target_feature(enable = "avx2")]
                #[allow(clippy::too_many_arguments)]
                unsafe fn avx2($($arg: $ty),*) $(-> $ret)? {
                    $generic::<$crate::autodiff::lanes::F32x8>($($arg),*)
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
            $generic::<$crate::autodiff::lanes::F32x4>($($arg),*)
        }
    };
}
/// The optimisers' element loops and the gradient norm are compiled the same way.
pub(crate) use widest;

/// `out[r, c] (+)= Σ_s a[r, s] · b[s·ss + c·sc]` for `a` of shape
/// `m × s_len` and `out` of shape `m × n_cols`; the strides let `b` be read as
/// itself or transposed. The sum over `s` runs in ascending order from zero;
/// it is then stored, or with `ADD` added to what `out` holds.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn axpy_gemm<V: Lanes, const ADD: bool>(
    a: &[f32],
    m: usize,
    s_len: usize,
    b: &[f32],
    ss: usize,
    sc: usize,
    out: &mut [f32],
    n_cols: usize,
) {
    assert_eq!(a.len(), m * s_len);
    assert_eq!(out.len(), m * n_cols);
    if m * s_len * n_cols == 0 {
        out.iter_mut().for_each(|o| *o = if ADD { *o + 0.0 } else { 0.0 });
        return;
    }
    assert!((s_len - 1) * ss + (n_cols - 1) * sc < b.len(), "axpy_gemm: b is too short");
    let k = Kernel { a, m, s_len, b, ss, sc };
    let mut c0 = 0;
    while c0 + NC <= n_cols {
        k.rows::<V, NC, ADD>(out, c0);
        c0 += NC;
    }
    while c0 < n_cols {
        k.rows::<V, 1, ADD>(out, c0);
        c0 += 1;
    }
}

/// The operands of one [`axpy_gemm`], bounds already checked.
#[derive(Clone, Copy)]
struct Kernel<'a> {
    a: &'a [f32],
    m: usize,
    s_len: usize,
    b: &'a [f32],
    ss: usize,
    sc: usize,
}

impl Kernel<'_> {
    /// All rows of the `NCB` output columns starting at `c0`: blocks of two
    /// `V`s of rows, then of two 128-bit vectors, then single rows.
    #[inline(always)]
    fn rows<V: Lanes, const NCB: usize, const ADD: bool>(self, out: &mut [f32], c0: usize) {
        let mut r0 = 0;
        while r0 + 2 * V::LANES <= self.m {
            // SAFETY: the block's rows and columns lie inside `a`, `b` and `out` (see `block`).
            unsafe { self.block::<V, NCB, ADD>(out, r0, c0) };
            r0 += 2 * V::LANES;
        }
        while V::LANES > lanes::F32x4::LANES && r0 + 2 * lanes::F32x4::LANES <= self.m {
            // SAFETY: as above.
            unsafe { self.block::<lanes::F32x4, NCB, ADD>(out, r0, c0) };
            r0 += 2 * lanes::F32x4::LANES;
        }
        while r0 < self.m {
            self.row::<NCB, ADD>(out, r0, c0);
            r0 += 1;
        }
    }

    /// One register block of the output: rows `r0..r0 + 2·V::LANES`, columns
    /// `c0..c0 + NCB`, its accumulators in `2·NCB` vector registers.
    ///
    /// SAFETY: `r0 + 2·V::LANES ≤ m`, `c0 + NCB ≤ n_cols`, the bounds
    /// [`axpy_gemm`] checked, and `V`'s target feature enabled.
    #[inline(always)]
    unsafe fn block<V: Lanes, const NCB: usize, const ADD: bool>(self, out: &mut [f32], r0: usize, c0: usize) {
        let Kernel { a, m, s_len, b, ss, sc } = self;
        debug_assert!(r0 + 2 * V::LANES <= m && (c0 + NCB) * m <= out.len());
        unsafe {
            let mut acc = [[V::zero(); 2]; NCB];
            for s in 0..s_len {
                // The strip lies in `a` (a.len() = m·s_len); the index of `b` is at
                // most (s_len − 1)·ss + (n_cols − 1)·sc < b.len().
                let strip = a.as_ptr().add(s * m + r0);
                let strip = [V::load(strip), V::load(strip.add(V::LANES))];
                for (c, acc_c) in acc.iter_mut().enumerate() {
                    let coef = V::splat(*b.get_unchecked(s * ss + (c0 + c) * sc));
                    for (acc_cr, strip_r) in acc_c.iter_mut().zip(strip) {
                        *acc_cr = acc_cr.add(strip_r.mul(coef));
                    }
                }
            }
            for (c, acc_c) in acc.iter().enumerate() {
                let col = out.as_mut_ptr().add((c0 + c) * m + r0);
                for (h, &sum) in acc_c.iter().enumerate() {
                    let p = col.add(h * V::LANES);
                    let sum = if ADD { V::load(p).add(sum) } else { sum };
                    sum.store(p);
                }
            }
        }
    }

    /// One row `r0` of the output's columns `c0..c0 + NCB`, in scalars.
    #[inline(always)]
    fn row<const NCB: usize, const ADD: bool>(self, out: &mut [f32], r0: usize, c0: usize) {
        let Kernel { a, m, s_len, b, ss, sc } = self;
        debug_assert!(r0 < m && (c0 + NCB) * m <= out.len());
        let mut acc = [0.0f32; NCB];
        for s in 0..s_len {
            // SAFETY: r0 < m and s < s_len, so the index is below a.len() = m·s_len;
            // that of `b` is at most (s_len − 1)·ss + (n_cols − 1)·sc < b.len(), as in `block`.
            let x = unsafe { *a.get_unchecked(s * m + r0) };
            for (c, acc_c) in acc.iter_mut().enumerate() {
                *acc_c += x * unsafe { *b.get_unchecked(s * ss + (c0 + c) * sc) };
            }
        }
        for (c, &sum) in acc.iter().enumerate() {
            let o = &mut out[(c0 + c) * m + r0];
            *o = if ADD { *o + sum } else { sum };
        }
    }
}

#[inline(always)]
fn matmul_generic<V: Lanes>(a: &[f32], m: usize, k: usize, b: &[f32], n: usize, out: &mut [f32]) {
    assert_eq!(b.len(), k * n);
    axpy_gemm::<V, false>(a, m, k, b, 1, k, out, n);
}

widest! {
    /// `out = a · b` with `a` m×k, `b` k×n, `out` m×n.
    pub fn matmul(a: &[f32], m: usize, k: usize, b: &[f32], n: usize, out: &mut [f32]) => matmul_generic
}

#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn dense_generic<V: Lanes>(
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
    axpy_gemm::<V, false>(w, m, k, x, 1, k, out, n);
    // A second pass over the output, still in L1 cache, vectorises the
    // activation whole; one loop per activation, so none tests which it is per element.
    let columns = out.chunks_exact_mut(m);
    match activation {
        Activation::Identity => columns.for_each(|col| add_map(col, bias, |v| v)),
        Activation::Relu => columns.for_each(|col| add_map(col, bias, relu)),
        Activation::Tanh => columns.for_each(|col| add_tanh(col, bias)),
    }
}

/// `col[r] = tanh(col[r] + bias[r])`, [`math::tanh_f32`]'s bits. Its two
/// forms are both computed for every element, so that a vector of them
/// needs no branch; a run of [`TANH_RUN`] inputs all on one side of
/// [`math::TANH_SERIES_BELOW`] computes only that side's, which is most runs.
#[inline(always)]
fn add_tanh(col: &mut [f32], bias: &[f32]) {
    let mut runs = col.chunks_exact_mut(TANH_RUN);
    let mut bias_runs = bias.chunks_exact(TANH_RUN);
    for (run, b) in (&mut runs).zip(&mut bias_runs) {
        let mut z = [0.0f32; TANH_RUN];
        for ((z, &o), &b) in z.iter_mut().zip(&*run).zip(b) {
            *z = o + b;
        }
        // NaN is neither: it takes the whole tanh_f32, which keeps it.
        let small = z.iter().fold(true, |all, v| all & (v.abs() < math::TANH_SERIES_BELOW));
        let large = z.iter().fold(true, |all, v| all & (v.abs() >= math::TANH_SERIES_BELOW));
        if small {
            map_run(run, &z, math::tanh_small_f32);
        } else if large {
            map_run(run, &z, math::tanh_large_f32);
        } else {
            map_run(run, &z, math::tanh_f32);
        }
    }
    add_map(runs.into_remainder(), bias_runs.remainder(), math::tanh_f32);
}

/// Inputs per run of [`add_tanh`]: one AVX-512 vector, four of wasm's.
const TANH_RUN: usize = 16;

/// `out[i] = f(z[i])` over one run.
#[inline(always)]
fn map_run(out: &mut [f32], z: &[f32; TANH_RUN], f: impl Fn(f32) -> f32) {
    for (o, &z) in out.iter_mut().zip(z) {
        *o = f(z);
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
fn add_a_bt_generic<V: Lanes>(a: &[f32], m: usize, n: usize, b: &[f32], k: usize, out: &mut [f32]) {
    assert_eq!(b.len(), k * n);
    axpy_gemm::<V, true>(a, m, n, b, k, 1, out, k);
}

widest! {
    /// `out += a · bᵀ` with `a` m×n, `b` k×n, `out` m×k (the weight gradient `G·Xᵀ`).
    pub fn add_a_bt(a: &[f32], m: usize, n: usize, b: &[f32], k: usize, out: &mut [f32]) => add_a_bt_generic
}

#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn add_at_b_generic<V: Lanes>(
    a: &[f32],
    m: usize,
    k: usize,
    b: &[f32],
    n: usize,
    out: &mut [f32],
    scratch: &mut Vec<f32>,
) {
    assert_eq!(a.len(), m * k);
    assert_eq!(b.len(), m * n);
    assert_eq!(out.len(), k * n);
    // Either way every output is Σ_r a[r, j]·b[r, c] over r ascending, then
    // added to `out`: the same bits. Which one moves fewer floats through
    // transposes depends on the shapes: a 256×256 layer's `a` on a batch of 40
    // is three times `b` and the product together.
    if m * k <= n * (m + k) {
        // aᵀ is k×m: its column r is row r of a.
        let at = grown(scratch, k * m);
        transpose(a, m, k, at);
        axpy_gemm::<V, true>(at, k, m, b, 1, m, out, n);
    } else {
        // (aᵀ·b)ᵀ = bᵀ·a, n×k, from bᵀ (n×m), then transposed into `out`.
        let (bt, product) = grown(scratch, n * m + n * k).split_at_mut(n * m);
        transpose(b, m, n, bt);
        axpy_gemm::<V, false>(bt, n, m, a, 1, m, product, k);
        for (j, product_col) in product.chunks_exact(n).enumerate() {
            for (c, &v) in product_col.iter().enumerate() {
                out[c * k + j] += v;
            }
        }
    }
}

/// The first `len` floats of `buf`, which is only ever grown: every caller
/// writes all of them before it reads any.
fn grown(buf: &mut Vec<f32>, len: usize) -> &mut [f32] {
    if buf.len() < len {
        buf.resize(len, 0.0);
    }
    &mut buf[..len]
}

/// `out = xᵀ` for `x` of shape `rows × cols` (both column-major).
#[inline(always)]
fn transpose(x: &[f32], rows: usize, cols: usize, out: &mut [f32]) {
    for (c, x_col) in x.chunks_exact(rows).enumerate() {
        for (r, &v) in x_col.iter().enumerate() {
            out[r * cols + c] = v;
        }
    }
}

widest! {
    /// `out += aᵀ · b` with `a` m×k, `b` m×n, `out` k×n (the input gradient
    /// `Wᵀ·G`), summing over the m rows of `a` in ascending order. `a` or
    /// `b` is first transposed into `scratch`, so this too is the axpy kernel.
    pub fn add_at_b(a: &[f32], m: usize, k: usize, b: &[f32], n: usize, out: &mut [f32], scratch: &mut Vec<f32>) => add_at_b_generic
}

#[inline(always)]
fn activation_grad_generic<V: Lanes>(activation: Activation, g: &[f32], y: &[f32], dz: &mut Vec<f32>) {
    dz.clear();
    let pairs = g.iter().zip(y);
    match activation {
        Activation::Identity => dz.extend(g.iter().map(|&gi| negligible_to_zero(gi))),
        Activation::Relu => dz.extend(pairs.map(|(&gi, &yi)| if yi > 0.0 { negligible_to_zero(gi) } else { 0.0 })),
        Activation::Tanh => dz.extend(pairs.map(|(&gi, &yi)| negligible_to_zero(gi * (1.0 - yi * yi)))),
    }
}

/// Below this magnitude a layer's pre-activation gradient counts as zero.
///
/// When the policy is nearly certain, the gradients of its logits fall
/// towards 1e-35 and, scaled by the weights layer after layer, become
/// subnormal inside the products of the backward pass; x86 and wasm engines
/// compute every operation on a subnormal in microcode, and long runs slowed
/// to a third of their speed. A gradient this small changes nothing: added to
/// any contribution above 2^-40 it is lost in f32 rounding, and alone it gives
/// an optimiser step below 1e-10 of the learning rate (Adam's and RMSprop's
/// `eps` dominate its denominator). Zeroing it by an explicit comparison, not
/// by the CPU's flush-to-zero mode, keeps every target's bits the same.
const NEGLIGIBLE_GRAD: f32 = f32::from_bits(63 << 23); // 2^-64

#[inline(always)]
fn negligible_to_zero(x: f32) -> f32 {
    if x.abs() < NEGLIGIBLE_GRAD {
        0.0
    } else {
        x
    }
}

widest! {
    /// `dz = g · act'(z)` into `dz`, from `y = act(z)`: `g` for the identity,
    /// `g·[y > 0]` for relu, `g·(1 − y²)` for tanh.
    pub fn activation_grad(activation: Activation, g: &[f32], y: &[f32], dz: &mut Vec<f32>) => activation_grad_generic
}
