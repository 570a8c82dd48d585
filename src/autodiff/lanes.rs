//! Vectors of f32 for the matmul kernel's accumulators: one type per vector
//! width, each a thin wrapper over its target's intrinsics.
//!
//! Written with intrinsics because the compiler, left to vectorise the
//! kernel's loops itself, kept the accumulators of a register block in memory
//! (a store and a reload on every step of the sum); as vector values they stay
//! in registers. Only a separate multiply and add exist here, never a fused
//! one, so every width gives the bits of the scalar `acc += a * b`.
//!
//! The methods are `unsafe` and always inlined: each is only called from a
//! function compiled for its vector width's target feature (kernels.rs checks
//! the CPU before it calls one), where the intrinsic is inlined too.

/// `LANES` f32 in one vector register.
pub trait Lanes: Copy {
    const LANES: usize;
    /// Every lane zero.
    unsafe fn zero() -> Self;
    /// Every lane `x`.
    unsafe fn splat(x: f32) -> Self;
    /// `LANES` floats from `p` on (no alignment needed).
    unsafe fn load(p: *const f32) -> Self;
    /// `LANES` floats to `p` on (no alignment needed).
    unsafe fn store(self, p: *mut f32);
    unsafe fn add(self, other: Self) -> Self;
    unsafe fn mul(self, other: Self) -> Self;
}

/// Defines a [`Lanes`] type over one set of intrinsics.
macro_rules! lanes {
    ($(#[$doc:meta])* $name:ident($vector:ty, $lanes:expr) {
        zero: $zero:path, splat: $splat:path, load: $load:expr, store: $store:expr, add: $add:path, mul: $mul:path $(,)?
    }) => {
        $(#[$doc])*
        #[derive(Clone, Copy)]
        pub struct $name($vector);

        // Safe on some targets (wasm, SSE2), unsafe on others (AVX).
        #[allow(unused_unsafe)]
        impl Lanes for $name {
            const LANES: usize = $lanes;
            #[inline(always)]
            unsafe fn zero() -> Self {
                unsafe { $name($zero()) }
            }
            #[inline(always)]
            unsafe fn splat(x: f32) -> Self {
                unsafe { $name($splat(x)) }
            }
            #[inline(always)]
            unsafe fn load(p: *const f32) -> Self {
                unsafe { $name(($load)(p)) }
            }
            #[inline(always)]
            unsafe fn store(self, p: *mut f32) {
                unsafe { ($store)(p, self.0) }
            }
            #[inline(always)]
            unsafe fn add(self, other: Self) -> Self {
                unsafe { $name($add(self.0, other.0)) }
            }
            #[inline(always)]
            unsafe fn mul(self, other: Self) -> Self {
                unsafe { $name($mul(self.0, other.0)) }
            }
        }
    };
}

#[cfg(target_arch = "x86_64")]
mod x86 {
    use super::Lanes;
    use std::arch::x86_64::*;

    lanes! {
        /// SSE2, the x86-64 baseline.
        F32x4(__m128, 4) {
            zero: _mm_setzero_ps, splat: _mm_set1_ps, load: _mm_loadu_ps, store: _mm_storeu_ps,
            add: _mm_add_ps, mul: _mm_mul_ps,
        }
    }

    lanes! {
        /// AVX2 (256-bit vectors); only for functions compiled with `avx2`.
        F32x8(__m256, 8) {
            zero: _mm256_setzero_ps, splat: _mm256_set1_ps, load: _mm256_loadu_ps, store: _mm256_storeu_ps,
            add: _mm256_add_ps, mul: _mm256_mul_ps,
        }
    }

    lanes! {
        /// AVX-512 (512-bit vectors); only for functions compiled with `avx512f`.
        F32x16(__m512, 16) {
            zero: _mm512_setzero_ps, splat: _mm512_set1_ps, load: _mm512_loadu_ps, store: _mm512_storeu_ps,
            add: _mm512_add_ps, mul: _mm512_mul_ps,
        }
    }
}
#[cfg(target_arch = "x86_64")]
pub use x86::{F32x16, F32x4, F32x8};

#[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
mod wasm {
    use super::Lanes;
    use std::arch::wasm32::*;

    lanes! {
        /// wasm simd128.
        F32x4(v128, 4) {
            zero: zero_v128, splat: f32x4_splat,
            load: |p: *const f32| unsafe { v128_load(p.cast()) },
            store: |p: *mut f32, v| unsafe { v128_store(p.cast(), v) },
            add: f32x4_add, mul: f32x4_mul,
        }
    }

    #[inline(always)]
    fn zero_v128() -> v128 {
        f32x4_splat(0.0)
    }
}
#[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
pub use wasm::F32x4;

/// Four plain floats, on targets with neither of the above.
#[cfg(not(any(target_arch = "x86_64", all(target_arch = "wasm32", target_feature = "simd128"))))]
#[derive(Clone, Copy)]
pub struct F32x4([f32; 4]);

#[cfg(not(any(target_arch = "x86_64", all(target_arch = "wasm32", target_feature = "simd128"))))]
impl Lanes for F32x4 {
    const LANES: usize = 4;
    #[inline(always)]
    unsafe fn zero() -> Self {
        F32x4([0.0; 4])
    }
    #[inline(always)]
    unsafe fn splat(x: f32) -> Self {
        F32x4([x; 4])
    }
    #[inline(always)]
    unsafe fn load(p: *const f32) -> Self {
        F32x4(unsafe { p.cast::<[f32; 4]>().read_unaligned() })
    }
    #[inline(always)]
    unsafe fn store(self, p: *mut f32) {
        unsafe { p.cast::<[f32; 4]>().write_unaligned(self.0) }
    }
    #[inline(always)]
    unsafe fn add(self, other: Self) -> Self {
        F32x4(std::array::from_fn(|i| self.0[i] + other.0[i]))
    }
    #[inline(always)]
    unsafe fn mul(self, other: Self) -> Self {
        F32x4(std::array::from_fn(|i| self.0[i] * other.0[i]))
    }
}
