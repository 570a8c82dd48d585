//! Our own tanh against a double-precision reference.
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use a2c_playground::math::tanh_f32;

/// Distance in representable f32 values between two finite floats of the same sign.
fn ulps(a: f32, b: f32) -> u32 {
    (a.to_bits() as i64 - b.to_bits() as i64).unsigned_abs() as u32
}

#[test]
fn tanh_is_within_4_ulp_everywhere() {
    let mut worst = (0u32, 0.0f32);
    // Every 97th f32 from 1e-30 up to 20, both signs.
    let (lo, hi) = (1e-30f32.to_bits(), 20.0f32.to_bits());
    for bits in (lo..hi).step_by(97) {
        for x in [f32::from_bits(bits), -f32::from_bits(bits)] {
            let want = libm::tanh(x as f64) as f32;
            let got = tanh_f32(x);
            let u = ulps(got, want);
            if u > worst.0 {
                worst = (u, x);
            }
        }
    }
    assert!(worst.0 <= 4, "tanh({}) is {} ulp off", worst.1, worst.0);
}

#[test]
fn tanh_edge_values() {
    assert_eq!(tanh_f32(0.0).to_bits(), 0.0f32.to_bits());
    assert_eq!(tanh_f32(-0.0).to_bits(), (-0.0f32).to_bits());
    assert_eq!(tanh_f32(10.0), 1.0);
    assert_eq!(tanh_f32(1e6), 1.0);
    assert_eq!(tanh_f32(f32::INFINITY), 1.0);
    assert_eq!(tanh_f32(f32::NEG_INFINITY), -1.0);
    assert!(tanh_f32(f32::NAN).is_nan());
}
