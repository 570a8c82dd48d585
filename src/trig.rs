//! Correctly rounded sine and cosine of an f64: the result is the double
//! nearest the exact value, so it is a property of the input alone and comes
//! out the same on every target and in every library that is also correctly
//! rounded.
//!
//! Why: Gymnasium's CartPole calls numpy's cos/sin (the platform C library).
//! glibc is wrong in the last bit far less often than the `libm` crate:
//! replaying 3000 Gymnasium episodes (595k steps), correctly rounded values
//! drift from 20 of them, `libm`'s from 114.
//!
//! How (Ziv's strategy):
//! 1. Reduce: x = q·π/2 + r with |r| ≤ π/4. Up to π/4, r = x exactly; above,
//!    x·2/π is computed in integer arithmetic from 320 bits of 2/π taken at
//!    the exponent of x (Payne–Hanek), which leaves r accurate to 2^-200
//!    relative even for the doubles closest to a multiple of π/2.
//! 2. Fast path: r = a + h with a = j/128, so sin r = sin a·cos h + cos a·sin h
//!    from a table of sin a, cos a in double-double (computed at compile time
//!    from their Taylor series) and short series in h, |h| ≤ 1/256. Its
//!    relative error is below 2^-84; `FAST_ERROR` allows 2^-80.
//! 3. If the fast value minus and plus that bound round to the same double,
//!    so does the exact value. Otherwise (about one call in 10^7) the slow
//!    path sums the Taylor series of sin r or cos r in 192-bit fixed point
//!    (error below 2^-180) and rounds that. The hardest doubles for sin and
//!    cos are known to need about 2^-120 (Lefèvre and Muller's exhaustive
//!    search), far inside it.
//!
//! Only IEEE +, −, ×, ÷ on f64 (never fused: Rust does not contract) and
//! integer arithmetic, so native and wasm32 give the same bits.

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4};

/// Correctly rounded sin(x); NaN for infinite or NaN x.
pub fn sin(x: f64) -> f64 {
    odd(x, |a| eval(a, SIN))
}

/// Correctly rounded cos(x); NaN for infinite or NaN x.
pub fn cos(x: f64) -> f64 {
    even(x, |a| eval(a, COS))
}

/// sin(x) by the slow path alone, for tests of that path (the fast path
/// hands it only about one input in 10^7).
pub fn sin_slow(x: f64) -> f64 {
    odd(x, |a| slow(a, SIN))
}

/// cos(x) by the slow path alone, for tests of that path.
pub fn cos_slow(x: f64) -> f64 {
    even(x, |a| slow(a, COS))
}

/// sin x from f(|x|), which is called only for |x| ≥ TINY_SIN.
fn odd(x: f64, f: impl Fn(f64) -> f64) -> f64 {
    let a = x.abs();
    if !a.is_finite() {
        return f64::NAN;
    }
    // |sin x − x| < |x|^3/6, less than half the gap below |x| here; this
    // also keeps ±0 and the subnormals.
    if a < TINY_SIN {
        return x;
    }
    let s = f(a);
    if x < 0.0 {
        -s
    } else {
        s
    }
}

/// cos x from f(|x|), which is called only for |x| ≥ TINY_COS.
fn even(x: f64, f: impl Fn(f64) -> f64) -> f64 {
    let a = x.abs();
    if !a.is_finite() {
        return f64::NAN;
    }
    // 1 − cos x < x^2/2, less than half the gap below 1 here.
    if a < TINY_COS {
        return 1.0;
    }
    f(a)
}

const TINY_SIN: f64 = 1.0 / (1u64 << 26) as f64;
const TINY_COS: f64 = 1.0 / (1u64 << 27) as f64;

/// Bound on the fast path's relative error: 16 times its worst case by
/// analysis (2^-84, from the h⁴ terms evaluated in double and the sum of the
/// low parts; measured: 2^-86.8 over 5 million inputs).
const FAST_ERROR: f64 = 1.0 / (1u128 << 80) as f64;

/// Quarter turns added to x: cos x = sin(x + π/2).
const SIN: u32 = 0;
const COS: u32 = 1;

/// sin(a + shift·π/2) for finite a ≥ TINY_COS.
fn eval(a: f64, shift: u32) -> f64 {
    let (q, r) = if a <= FRAC_PI_4 {
        (0, Dd::new(a, 0.0))
    } else {
        reduce_fast(a)
    };
    let k = (q + shift) & 3;
    // sin and cos of |r|, then the sign of r and of the quadrant.
    let (rh, rl, r_neg) = if r.hi < 0.0 {
        (-r.hi, -r.lo, true)
    } else {
        (r.hi, r.lo, false)
    };
    let j = (rh * TABLE_STEP + 0.5) as usize;
    // Exact: a multiple of ulp(rh) below 2^-8, so it fits in 53 bits.
    let h = rh - j as f64 / TABLE_STEP;
    let (sin_a, cos_a) = TABLE[j];
    let (v, neg) = if k & 1 == 0 {
        (expand(sin_a, cos_a, h, rl), r_neg ^ (k == 2))
    } else {
        (expand(cos_a, sin_a.neg(), h, rl), k == 3)
    };
    let err = v.hi * FAST_ERROR;
    let below = v.hi + (v.lo - err);
    let above = v.hi + (v.lo + err);
    if below != above {
        slow(a, shift)
    } else if neg {
        -below
    } else {
        below
    }
}

/// s·cos h + c·sin h for h = hh + hl, |hh| ≤ 1/256, hl the low part of r: this
/// is sin(a + h) for (s, c) = (sin a, cos a) and cos(a + h) for (cos a, −sin a).
/// Every table entry has s ≥ 2·|c·h| (or h ≥ 0 where s = 0), so the partial
/// sums below stay above s/2, which orders the fast two-sums.
fn expand(s: Dd, c: Dd, hh: f64, hl: f64) -> Dd {
    // s·cos h + c·sin h = s + c·h − s·h²/2 − c·h·h²/6 + (h⁴ terms to h⁹).
    // Up to h³ the products are exact (two_prod) with their low parts in
    // double; the h⁴ terms are below 2^-32 of the result, so plain double
    // evaluation errs by less than 2^-84, and the first omitted term (h¹⁰)
    // is below 2^-100.
    let sq = two_prod(hh, hh);
    let (q, q_lo) = (sq.hi, sq.lo + 2.0 * hh * hl);
    let c_h = two_prod(c.hi, hh);
    let c_h_lo = c_h.lo + (c.hi * hl + c.lo * hh);
    let s_q = two_prod(s.hi, q);
    let q6 = two_prod(q, SIXTH.hi);
    let q6_lo = q6.lo + (q * SIXTH.lo + q_lo * SIXTH.hi);
    let t3 = two_prod(c_h.hi, q6.hi);
    let t3_lo = t3.lo + (c_h.hi * q6_lo + c_h_lo * q6.hi);
    // hl is small next to r but not always next to hh, so it enters h⁴ too.
    let qq = (q + q_lo) * (q + q_lo);
    let h4 = s.hi * qq * (1.0 / 24.0 - q * (1.0 / 720.0 - q * (1.0 / 40320.0)))
        + c_h.hi * qq * (1.0 / 120.0 - q * (1.0 / 5040.0 - q * (1.0 / 362880.0)));
    let low = (s.lo + c_h_lo) - 0.5 * (s_q.lo + (s.hi * q_lo + s.lo * q)) - t3_lo + h4;
    let t = two_sum(s.hi, c_h.hi);
    let u = fast_two_sum(t.hi, -0.5 * s_q.hi);
    let w = fast_two_sum(u.hi, -t3.hi);
    fast_two_sum(w.hi, ((t.lo + u.lo) + w.lo) + low)
}

/// 1/6 as hi + lo.
const SIXTH: Dd = recip_factorial(3);

// ---------------------------------------------------------------------------
// Double-double arithmetic: a value is hi + lo with |lo| ≤ ulp(hi)/2. Exact
// sums and products by Knuth's two-sum and Dekker's splitting, not FMA, so
// every target computes the same bits.

#[derive(Clone, Copy)]
struct Dd {
    hi: f64,
    lo: f64,
}

impl Dd {
    const fn new(hi: f64, lo: f64) -> Dd {
        Dd { hi, lo }
    }

    const fn neg(self) -> Dd {
        Dd::new(-self.hi, -self.lo)
    }

    /// To about 2^-104 relative when the terms do not cancel.
    const fn add(self, o: Dd) -> Dd {
        let s = two_sum(self.hi, o.hi);
        fast_two_sum(s.hi, s.lo + (self.lo + o.lo))
    }

    const fn mul(self, o: Dd) -> Dd {
        let p = two_prod(self.hi, o.hi);
        fast_two_sum(p.hi, p.lo + (self.hi * o.lo + self.lo * o.hi))
    }
}

/// a + b exactly as hi + lo.
const fn two_sum(a: f64, b: f64) -> Dd {
    let s = a + b;
    let bb = s - a;
    Dd::new(s, (a - (s - bb)) + (b - bb))
}

/// a + b exactly as hi + lo, given |a| ≥ |b|.
const fn fast_two_sum(a: f64, b: f64) -> Dd {
    let s = a + b;
    Dd::new(s, b - (s - a))
}

/// a = hi + lo with hi holding the top 26 bits (Veltkamp).
const fn split(a: f64) -> (f64, f64) {
    let t = 134_217_729.0 * a; // 2^27 + 1
    let hi = t - (t - a);
    (hi, a - hi)
}

/// a·b exactly as hi + lo (Dekker).
const fn two_prod(a: f64, b: f64) -> Dd {
    let p = a * b;
    let (ah, al) = split(a);
    let (bh, bl) = split(b);
    Dd::new(p, ((ah * bh - p) + ah * bl + al * bh) + al * bl)
}

// ---------------------------------------------------------------------------
// The table of the fast path, built by the compiler (whose floating point is
// IEEE, so the table is the same for every target).

const TABLE_STEP: f64 = 128.0;
/// (sin j/128, cos j/128) for j = 0..=101; 101/128 > π/4 + 1/256.
const TABLE: [(Dd, Dd); 102] = table();

const fn table() -> [(Dd, Dd); 102] {
    let mut t = [(Dd::new(0.0, 0.0), Dd::new(1.0, 0.0)); 102];
    let mut j = 1;
    while j < t.len() {
        t[j] = taylor_sin_cos(j as f64 / TABLE_STEP);
        j += 1;
    }
    t
}

/// Terms of the table's series: the first omitted is below 2^-112 of sin a
/// and 2^-107 of cos a for a ≤ 101/128.
const TABLE_TERMS: u32 = 13;

/// (sin a, cos a) to about 2^-100 by Horner's rule in double-double on
/// y = a²: sin a = a·Σ (−1)^n y^n/(2n+1)!, cos a = Σ (−1)^n y^n/(2n)!.
const fn taylor_sin_cos(a: f64) -> (Dd, Dd) {
    let y = two_prod(a, a);
    let (mut s, mut c) = (Dd::new(0.0, 0.0), Dd::new(0.0, 0.0));
    let mut n = TABLE_TERMS + 1;
    while n > 0 {
        n -= 1;
        let (sn, cn) = (recip_factorial(2 * n + 1), recip_factorial(2 * n));
        let sign = n % 2 == 1;
        s = y.mul(s).add(if sign { sn.neg() } else { sn });
        c = y.mul(c).add(if sign { cn.neg() } else { cn });
    }
    (s.mul(Dd::new(a, 0.0)), c)
}

/// 1/n! to about 2^-106: 110 bits of the quotient by long division, the top
/// 53 rounded to nearest for hi and the rest for lo. Needs n ≤ 34 (u128).
const fn recip_factorial(n: u32) -> Dd {
    if n <= 1 {
        return Dd::new(1.0, 0.0);
    }
    let mut f: u128 = 1;
    let mut i = 2;
    while i <= n {
        f *= i as u128;
        i += 1;
    }
    // f lies in (2^(k−1), 2^k), so q = ⌊2^(k+109)/f⌋ has 110 bits.
    let k = 128 - f.leading_zeros() as i32;
    let (mut q, mut rem) = (0u128, 1u128);
    let mut step = 0;
    while step < k + 109 {
        rem <<= 1;
        q <<= 1;
        if rem >= f {
            rem -= f;
            q |= 1;
        }
        step += 1;
    }
    let shift = 128 - q.leading_zeros() as i32 - 53;
    let mut m = q >> shift;
    let round = (q >> (shift - 1)) & 1 == 1;
    let sticky = q & ((1 << (shift - 1)) - 1) != 0 || rem != 0;
    if round && (sticky || m & 1 == 1) {
        m += 1;
    }
    let scale = -(k + 109);
    let rest = q as i128 - ((m as i128) << shift);
    Dd::new(m as f64 * pow2(shift + scale), rest as f64 * pow2(scale))
}

/// 2^k for normal results (−1022 ≤ k ≤ 1023).
const fn pow2(k: i32) -> f64 {
    f64::from_bits(((k + 1023) as u64) << 52)
}

// ---------------------------------------------------------------------------
// Payne–Hanek reduction in integers.

/// ⌊2^1344·2/π⌋, least significant limb first: bit j weighs 2^(j−1344).
/// 1344 bits cover the largest exponent (971) plus the 320-bit window.
#[rustfmt::skip]
const TWO_OVER_PI: [u64; 21] = [
    0xa9e391615ee61b08, 0xf0cfbc209af4361d, 0x56033046fc7b6bab,
    0x6bfb5fb11f8d5d08, 0x3d0739f78a5292ea, 0x7527bac7ebe5f17b,
    0x4f463f669e5fea2d, 0x6d367ecf27cb09b7, 0xef2f118b5a0a6d1f,
    0x1ff897ffde05980f, 0x9c845f8bbdf9283b, 0x3991d639835339f4,
    0xe99c7026b45f7e41, 0xe88235f52ebb4484, 0xfe1deb1cb129a73e,
    0x06492eea09d1921c, 0xb7246e3a424dd2e0, 0xfe5163abdebbc561,
    0xdb6295993c439041, 0xfc2757d1f534ddc0, 0xa2f9836e4e441529,
];

/// Bits of the reduced fraction (in quarter turns) below the binary point.
const FRAC_BITS: i32 = 318;

/// π/2 as hi + lo.
const PIO2: Dd = Dd::new(FRAC_PI_2, 6.123_233_995_736_766e-17);

/// a·2/π = q + f (mod 4) with f in [−1/2, 1/2]: |f| = frac/2^318, negative if `neg`.
struct Quadrant {
    q: u32,
    neg: bool,
    frac: [u64; 5],
}

/// For finite a > π/4.
fn reduce(a: f64) -> Quadrant {
    let bits = a.to_bits();
    let m = (bits & ((1 << 52) - 1)) | (1 << 52);
    let e = (bits >> 52) as i32 - 1075; // a = m·2^e, a normal number
                                        // Bits of 2/π weighing 2^(−e+1) or more only add multiples of 4 to
                                        // m·2^e·2/π; the next 320 bits give the quadrant and 318 fraction bits,
                                        // and those after them change the fraction by less than 2^-265.
    let lowest = 1026 - e;
    let mut p = [0u64; 5];
    let mut carry = 0u128;
    for (k, limb) in p.iter_mut().enumerate() {
        let t = m as u128 * bits_at(&TWO_OVER_PI, lowest + 64 * k as i32) as u128 + carry;
        *limb = t as u64;
        carry = t >> 64;
    }
    let mut q = (p[4] >> 62) as u32;
    p[4] &= (1 << 62) - 1;
    let neg = p[4] >> 61 == 1;
    if neg {
        // f ≥ 1/2: round to the next quadrant and keep 1 − f.
        q += 1;
        let mut carry = true;
        for limb in p.iter_mut() {
            (*limb, carry) = (!*limb).overflowing_add(u64::from(carry));
        }
        p[4] &= (1 << 62) - 1;
    }
    Quadrant {
        q: q & 3,
        neg,
        frac: p,
    }
}

/// (q mod 4, r) with a = q·π/2 + r, for finite a > π/4.
fn reduce_fast(a: f64) -> (u32, Dd) {
    let Quadrant { q, neg, frac } = reduce(a);
    // The top 106 bits of the fraction, split exactly into two doubles.
    let len = bit_length(&frac);
    let top = bits_at(&frac, len - 64);
    let next = bits_at(&frac, len - 128);
    let hi = (top >> 11) as f64 * pow2(len - 53 - FRAC_BITS);
    let lo = (((top & 0x7ff) << 42) | (next >> 22)) as f64 * pow2(len - 106 - FRAC_BITS);
    let r = Dd::new(hi, lo).mul(PIO2);
    (q, if neg { r.neg() } else { r })
}

/// Bits pos..pos+64 of a little-endian integer, zero outside it.
fn bits_at(limbs: &[u64], pos: i32) -> u64 {
    let word = |i: i32| {
        if (0..limbs.len() as i32).contains(&i) {
            limbs[i as usize]
        } else {
            0
        }
    };
    let (w, off) = (pos.div_euclid(64), pos.rem_euclid(64) as u32);
    if off == 0 {
        word(w)
    } else {
        (word(w) >> off) | (word(w + 1) << (64 - off))
    }
}

fn bit_length(limbs: &[u64]) -> i32 {
    match limbs.iter().rposition(|&l| l != 0) {
        Some(i) => 64 * i as i32 + 64 - limbs[i].leading_zeros() as i32,
        None => 0,
    }
}

// ---------------------------------------------------------------------------
// Slow path: 192-bit arithmetic, truncating (each step errs by < 2^-190).

const LIMBS: usize = 3;
const BITS: i32 = 64 * LIMBS as i32;

/// Series terms: the first omitted is below 2^-196 for |r| ≤ π/4.
const SLOW_TERMS: usize = 21;

/// An unsigned fixed-point number x/2^191, so that 1 is representable.
type Fix = [u64; LIMBS];
const ONE: Fix = [0, 0, 1 << 63];

/// 1/(m(m+1)) for m = 0..=2·SLOW_TERMS (entry 0 unused): the ratios of
/// successive Taylor coefficients, so the series need no division.
const RECIPROCALS: [Fix; 2 * SLOW_TERMS + 1] = reciprocals();

const fn reciprocals() -> [Fix; 2 * SLOW_TERMS + 1] {
    let mut t = [[0; LIMBS]; 2 * SLOW_TERMS + 1];
    let mut m = 1;
    while m < t.len() {
        let d = (m * (m + 1)) as u128;
        let mut rem = 0u128;
        let mut i = LIMBS;
        while i > 0 {
            i -= 1;
            let cur = (rem << 64) | ONE[i] as u128;
            t[m][i] = (cur / d) as u64;
            rem = cur % d;
        }
        m += 1;
    }
    t
}

/// mant·2^(exp−192) with the top bit of mant set; the sign is kept apart.
struct Big {
    mant: [u64; LIMBS],
    exp: i32,
}

/// π/2 as a Big: ⌊2^191·π/2⌋, least significant limb first.
const PIO2_BIG: Big = Big {
    mant: [0x29024e088a67cc74, 0xc4c6628b80dc1cd1, 0xc90fdaa22168c234],
    exp: 1,
};

impl Big {
    /// limbs/2^frac_bits, normalised (truncated to BITS bits).
    fn from_fixed(limbs: &[u64], frac_bits: i32) -> Big {
        let len = bit_length(limbs);
        let mant = std::array::from_fn(|k| bits_at(limbs, len - BITS + 64 * k as i32));
        Big {
            mant,
            exp: len - frac_bits,
        }
    }

    fn mul(&self, o: &Big) -> Big {
        Big::from_fixed(&mul_wide(&self.mant, &o.mant), 2 * BITS - self.exp - o.exp)
    }

    fn mul_fix(&self, o: &Fix) -> Big {
        Big::from_fixed(&mul_wide(&self.mant, o), 2 * BITS - 1 - self.exp)
    }

    /// self², which is below 1 for |self| ≤ π/4.
    fn square_fix(&self) -> Fix {
        let p = mul_wide(&self.mant, &self.mant);
        std::array::from_fn(|k| bits_at(&p, BITS + 1 - 2 * self.exp + 64 * k as i32))
    }

    /// Rounded to the nearest double (ties to even), negated if `neg`.
    fn round(&self, neg: bool) -> f64 {
        let top = self.mant[LIMBS - 1];
        let mut m = top >> 11;
        let round = (top >> 10) & 1 == 1;
        let sticky = top & 0x3ff != 0 || self.mant[..LIMBS - 1].iter().any(|&l| l != 0);
        if round && (sticky || m & 1 == 1) {
            m += 1;
        }
        let v = m as f64 * pow2(self.exp - 53);
        if neg {
            -v
        } else {
            v
        }
    }
}

fn mul_wide(a: &[u64; LIMBS], b: &[u64; LIMBS]) -> [u64; 2 * LIMBS] {
    let mut p = [0u64; 2 * LIMBS];
    for i in 0..LIMBS {
        let mut carry = 0u128;
        for j in 0..LIMBS {
            let t = a[i] as u128 * b[j] as u128 + p[i + j] as u128 + carry;
            p[i + j] = t as u64;
            carry = t >> 64;
        }
        p[i + LIMBS] = carry as u64;
    }
    p
}

fn mul_fix(a: &Fix, b: &Fix) -> Fix {
    let p = mul_wide(a, b);
    std::array::from_fn(|k| bits_at(&p, BITS - 1 + 64 * k as i32))
}

fn one_minus(a: &Fix) -> Fix {
    let mut out = [0u64; LIMBS];
    let mut borrow = false;
    for i in 0..LIMBS {
        let (d, b1) = ONE[i].overflowing_sub(a[i]);
        let (d, b2) = d.overflowing_sub(u64::from(borrow));
        out[i] = d;
        borrow = b1 || b2;
    }
    out
}

/// 1 − u/(m₁(m₁+1))·(1 − u/(m₂(m₂+1))·(1 − ...)) for m = first, first+2, ...:
/// sin r/r for first = 2 and cos r for first = 1, with u = r².
fn nested_series(u: &Fix, first: usize) -> Fix {
    (0..SLOW_TERMS).rev().fold(ONE, |acc, n| {
        one_minus(&mul_fix(&mul_fix(u, &acc), &RECIPROCALS[first + 2 * n]))
    })
}

/// sin(a + shift·π/2) for finite a ≥ TINY_COS, to about 2^-180 before rounding.
fn slow(a: f64, shift: u32) -> f64 {
    let (q, neg, r) = if a <= FRAC_PI_4 {
        let bits = a.to_bits();
        let m = (bits & ((1 << 52) - 1)) | (1 << 52);
        (0, false, Big::from_fixed(&[m], 1075 - (bits >> 52) as i32))
    } else {
        let Quadrant { q, neg, frac } = reduce(a);
        (q, neg, Big::from_fixed(&frac, FRAC_BITS).mul(&PIO2_BIG))
    };
    let u = r.square_fix();
    let k = (q + shift) & 3;
    if k & 1 == 0 {
        r.mul_fix(&nested_series(&u, 2)).round(neg ^ (k == 2))
    } else {
        Big::from_fixed(&nested_series(&u, 1), BITS - 1).round(k == 3)
    }
}
