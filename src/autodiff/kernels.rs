//! The three products of a linear layer, written so they vectorise without
//! reordering any sum: native and wasm (simd128) give the same bits.
//!
//! All matrices are column-major slices. With `W` (out×in), a batch `X` (in×N)
//! and the upstream gradient `G` (out×N):
//! - forward `W·X`         [`matmul`]
//! - weight grad `G·Xᵀ`    [`add_a_bt`]
//! - input grad `Wᵀ·G`     [`add_at_b`]
//!
//! All three are one register-blocked "axpy" kernel: an 8-row strip of one
//! column of the left matrix is scaled into NR accumulators; every output
//! element is still the plain sum over the inner index in ascending order,
//! exactly what the textbook triple loop computes, on every target. (The
//! third transposes `W` first, so that its strips are contiguous too.)

/// Rows per register block (two 128-bit vectors of f32).
const MR: usize = 8;
/// Columns per register block.
const NR: usize = 4;

/// `out[r, c] (+)= Σ_s a[r, s] · b[s·ss + c·sc]` for `a` of shape `m × s_len`
/// and `out` of shape `m × n_cols`; the strides let `b` be read as itself or
/// transposed. The sum over `s` runs in ascending order from zero.
#[allow(clippy::too_many_arguments)]
fn axpy_gemm(
    a: &[f32],
    m: usize,
    s_len: usize,
    b: &[f32],
    ss: usize,
    sc: usize,
    out: &mut [f32],
    n_cols: usize,
    accumulate: bool,
) {
    debug_assert_eq!(a.len(), m * s_len);
    debug_assert_eq!(out.len(), m * n_cols);
    let mut c0 = 0;
    while c0 + NR <= n_cols {
        rows::<NR>(a, m, s_len, b, ss, sc, out, c0, accumulate);
        c0 += NR;
    }
    while c0 < n_cols {
        rows::<1>(a, m, s_len, b, ss, sc, out, c0, accumulate);
        c0 += 1;
    }
}

/// All rows of the `NC` output columns starting at `c0`.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn rows<const NC: usize>(
    a: &[f32],
    m: usize,
    s_len: usize,
    b: &[f32],
    ss: usize,
    sc: usize,
    out: &mut [f32],
    c0: usize,
    accumulate: bool,
) {
    let mut r0 = 0;
    while r0 + MR <= m {
        block::<MR, NC>(a, m, s_len, b, ss, sc, out, r0, c0, accumulate);
        r0 += MR;
    }
    while r0 < m {
        block::<1, NC>(a, m, s_len, b, ss, sc, out, r0, c0, accumulate);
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
    accumulate: bool,
) {
    let mut acc = [[0.0f32; MRB]; NC];
    for s in 0..s_len {
        let strip: &[f32; MRB] = a[s * m + r0..s * m + r0 + MRB].try_into().unwrap();
        for (c, acc_c) in acc.iter_mut().enumerate() {
            let coef = b[s * ss + (c0 + c) * sc];
            for r in 0..MRB {
                acc_c[r] += strip[r] * coef;
            }
        }
    }
    for (c, acc_c) in acc.iter().enumerate() {
        let col = &mut out[(c0 + c) * m + r0..(c0 + c) * m + r0 + MRB];
        for r in 0..MRB {
            col[r] = if accumulate { col[r] + acc_c[r] } else { acc_c[r] };
        }
    }
}

/// `out = a · b` with `a` m×k, `b` k×n, `out` m×n.
pub fn matmul(a: &[f32], m: usize, k: usize, b: &[f32], n: usize, out: &mut [f32]) {
    debug_assert_eq!(b.len(), k * n);
    axpy_gemm(a, m, k, b, 1, k, out, n, false);
}

/// `out += a · bᵀ` with `a` m×n, `b` k×n, `out` m×k (the weight gradient `G·Xᵀ`).
pub fn add_a_bt(a: &[f32], m: usize, n: usize, b: &[f32], k: usize, out: &mut [f32]) {
    debug_assert_eq!(b.len(), k * n);
    axpy_gemm(a, m, n, b, k, 1, out, k, true);
}

/// `out += aᵀ · b` with `a` m×k, `b` m×n, `out` k×n (the input gradient `Wᵀ·G`).
/// `a` is first transposed into `scratch`, so this too is the axpy kernel,
/// summing over the m rows of `a` in ascending order.
pub fn add_at_b(a: &[f32], m: usize, k: usize, b: &[f32], n: usize, out: &mut [f32], scratch: &mut Vec<f32>) {
    debug_assert_eq!(a.len(), m * k);
    scratch.clear();
    scratch.resize(k * m, 0.0);
    // aᵀ is k×m: its column r is row r of a.
    for (p, a_col) in a.chunks_exact(m).enumerate() {
        for (r, &v) in a_col.iter().enumerate() {
            scratch[r * k + p] = v;
        }
    }
    axpy_gemm(scratch, k, m, b, 1, m, out, n, true);
}
