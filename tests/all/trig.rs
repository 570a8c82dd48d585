//! Correctly rounded sin and cos (src/trig.rs) against values computed with
//! mpmath at 400 bits and rounded to nearest, and the fast path against the
//! slow one and against libm.
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use a2c_playground::math::{cos_f64, sin_f64};
use a2c_playground::rng::Rng;
use a2c_playground::trig::{cos, cos_slow, sin, sin_slow};

/// (x, sin x, cos x) as bits, the exact values rounded to nearest by mpmath.
const CASES: &[(u64, u64, u64)] = &[
    // special values: zeros, subnormals, the tiny cut-offs, multiples of pi/2 and their neighbours, huge
    (0x0000000000000000, 0x0000000000000000, 0x3ff0000000000000),
    (0x0000000000000001, 0x0000000000000001, 0x3ff0000000000000),
    (0x000fffffffffffff, 0x000fffffffffffff, 0x3ff0000000000000),
    (0x0010000000000000, 0x0010000000000000, 0x3ff0000000000000),
    (0x01a56e1fc2f8f359, 0x01a56e1fc2f8f359, 0x3ff0000000000000),
    (0x3e3fffffffffffff, 0x3e3fffffffffffff, 0x3ff0000000000000),
    (0x3e40000000000000, 0x3e40000000000000, 0x3ff0000000000000),
    (0x3e40000000000001, 0x3e40000000000001, 0x3ff0000000000000),
    (0x3e4fffffffffffff, 0x3e4fffffffffffff, 0x3fefffffffffffff),
    (0x3e50000000000000, 0x3e50000000000000, 0x3fefffffffffffff),
    (0x3e50000000000001, 0x3e50000000000001, 0x3fefffffffffffff),
    (0x3e46a09e667f3bcd, 0x3e46a09e667f3bcd, 0x3fefffffffffffff),
    (0x3ddb7cdfd9d7bdbb, 0x3ddb7cdfd9d7bdbb, 0x3ff0000000000000),
    (0x3ee4f8b588e368f1, 0x3ee4f8b588e1e8a2, 0x3feffffffff920c8),
    (0x3fb999999999999a, 0x3fb98eaecb8bcb2c, 0x3fefd712f9a817c1),
    (0x3fcacd9e83e425af, 0x3fca9b957a70f94e, 0x3fef4d0d6c44afb7),
    (0x3fd3333333333333, 0x3fd2e9cd95baba33, 0x3fee921dd42f09ba),
    (0x3fe0000000000000, 0x3fdeaee8744b05f0, 0x3fec1528065b7d50),
    (0x3ff0000000000000, 0x3feaed548f090cee, 0x3fe14a280fb5068c),
    (0x4000000000000000, 0x3fed18f6ead1b446, 0xbfdaa22657537205),
    (0x4008000000000000, 0x3fc210386db6d55b, 0xbfefae04be85e5d2),
    (0x4024000000000000, 0xbfe1689ef5f34f52, 0xbfead9ac890c6b1f),
    (0x4059000000000000, 0xbfe03425b78c4db8, 0x3feb981dbf665fdf),
    (0x3fe921fb54442d17, 0x3fe6a09e667f3bcc, 0x3fe6a09e667f3bcd),
    (0x3fe921fb54442d18, 0x3fe6a09e667f3bcc, 0x3fe6a09e667f3bcd),
    (0x3fe921fb54442d19, 0x3fe6a09e667f3bcd, 0x3fe6a09e667f3bcc),
    (0x3ff921fb54442d17, 0x3ff0000000000000, 0x3cb469898cc51702),
    (0x3ff921fb54442d18, 0x3ff0000000000000, 0x3c91a62633145c07),
    (0x3ff921fb54442d19, 0x3ff0000000000000, 0xbca72cece675d1fd),
    (0x400921fb54442d17, 0x3cc469898cc51702, 0xbff0000000000000),
    (0x400921fb54442d18, 0x3ca1a62633145c07, 0xbff0000000000000),
    (0x400921fb54442d19, 0xbcb72cece675d1fd, 0xbff0000000000000),
    (0x4012d97c7f3321d1, 0xbff0000000000000, 0xbcd34f272993d141),
    (0x4012d97c7f3321d2, 0xbff0000000000000, 0xbcaa79394c9e8a0a),
    (0x4012d97c7f3321d3, 0xbff0000000000000, 0x3cc961b1acd85d7d),
    (0x401921fb54442d17, 0xbcd469898cc51702, 0x3ff0000000000000),
    (0x401921fb54442d18, 0xbcb1a62633145c07, 0x3ff0000000000000),
    (0x401921fb54442d19, 0x3cc72cece675d1fd, 0x3ff0000000000000),
    (0x412e848000000000, 0xbfd6664b2568d867, 0x3fedf9df9906d32c),
    (0x4202a05f20000000, 0xbfdf334c7896a4e3, 0x3febf098901c931a),
    (0x430c6bf526340000, 0x3feb76f88136ceba, 0xbfe06c154609d33f),
    (0x4330000000000000, 0x3febf996908bb506, 0xbfdf1300d681503f),
    (0x4340000000000000, 0xbfeb2a66c8f35586, 0xbfe0e9918bb35aac),
    (0x4480f0cf064dd592, 0xbfeb453ab76bf397, 0x3fe0be2cef01c8f4),
    (0x54b249ad2594c37d, 0xbfd85c5e5b929359, 0x3fed9757496841f5),
    (0x6974e718d7d7625a, 0xbfe49b644938c64c, 0x3fe87b4df51f679e),
    (0x7e37e43c8800759c, 0xbfea2c16b010e385, 0xbfe2699022adc4c1),
    (0x7fe0000000000000, 0x3fe205248cbdb760, 0xbfea719f26c232bf),
    (0x7fefffffffffffff, 0x3f7452fc98b34e97, 0xbfefffe62ecfab75),
    (0x7506ac5b262ca1fe, 0xbfe392680b64726c, 0x3fe9511a46ce5cdd),
    (0x7506ac5b262ca1ff, 0x3ff0000000000000, 0xbc214ae72e6ba22f),
    (0x7506ac5b262ca200, 0xbfe392680b64726c, 0xbfe9511a46ce5cdd),
    (0x4012d97c7f3321d2, 0xbff0000000000000, 0xbcaa79394c9e8a0a),
    (0x401f6a7a2955385e, 0x3ff0000000000000, 0x3cb60fafbfd97309),
    (0x4025fdbbe9bba775, 0xbff0000000000000, 0xbcbee2c2d963a10c),
    (0x402c463abeccb2bb, 0x3ff0000000000000, 0x3cc3daeaf976e788),
    (0x40988b2f704a940a, 0x3d32c3beb21e1e21, 0x3ff0000000000000),
    (0x4137f7ec53a8d491, 0xbddeacd7c60e9693, 0x3ff0000000000000),
    (0x41d7681cc9b2df96, 0xbe51d32adda8fc30, 0x3fefffffffffffff),
    (0x4276dbac1cf8ae59, 0x3f1ca5f207ed5340, 0x3feffffffccb477c),
    (0x43165286144ada42, 0xbfbe73716d61a202, 0x3fefc5d6fb4145a3),
    (0x43b5cc96efd11925, 0x3fee1408590ebc88, 0xbfd5d844490be97b),
    // hardest known cases for sin (46 to 59 equal bits after the rounding bit)
    (0x400005023d32fee5, 0x3fed109ad145c88f, 0xbfdac6909aedad7b),
    (0x3ff0192deafac33f, 0x3feb0868a9061ed0, 0x3fe11fb29d501531),
    (0x400043e268ba402a, 0x3feca3e4da58b3bd, 0xbfdc8c218f1f902d),
    (0x3fe05eeb68fa23d4, 0x3fdf54f9fe91d352, 0x3febe72afc58e04c),
    (0x40007edc73037d32, 0x3fec37a443d7154b, 0xbfde2f51b1571150),
    (0x3ff0ba1b997d2e32, 0x3febaf4178eab2d2, 0x3fe00c7ccfd0c9c8),
    (0x3fe0eb0a4929f5af, 0x3fe02413924490c4, 0x3feba1875896cd80),
    (0x3ff1398b22718210, 0x3fec2ba1257c4d0a, 0x3fde5c11ac3c27bd),
    (0x3e7184a0aa58191e, 0x3e7184a0aa58191b, 0x3fefffffffffffed),
    (0x3e7184a0aa581922, 0x3e7184a0aa58191e, 0x3fefffffffffffed),
    (0x3fe1b44eae436cb3, 0x3fe0d09982c44a57, 0x3feb39e25b4c62bc),
    (0x3fe203cb9cfd8df4, 0x3fe114068f4ec75e, 0x3feb0fc9e6ae083a),
    (0x3ff273a233829bc6, 0x3fed402279d27d56, 0x3fd9f44e8912a298),
    (0x3fe2b355124f0498, 0x3fe1a7754ceb4a70, 0x3feab085b81bd208),
    (0x3fe2eec2492cd293, 0x3fe1d8e74ccd45f9, 0x3fea8f8ec437bb7e),
    (0x3e730c7efbee12b0, 0x3e730c7efbee12ab, 0x3fefffffffffffe9),
    (0x3fe3ada488786eac, 0x3fe27616482d1ff9, 0x3fea2342a76c84e0),
    (0x400407f8eb75c760, 0x3fe30d19481ae015, 0xbfe9b600ed9162a3),
    (0x3fe4b6ccc52c899c, 0x3fe34c27bdfb49ff, 0x3fe986cf2234daac),
    (0x3ff5473f39abf1e6, 0x3fef1370e11883d2, 0x3fce89bf5e987efb),
    (0x3ff57006c1b011c8, 0x3fef26812a04dc4d, 0x3fcd4c8cf54db034),
    (0x40057d2baabad457, 0x3fdc2720f46b9f2a, 0xbfecbcd8a8d74068),
    (0x4005d9b876341713, 0x3fd9871447a6afbd, 0xbfed58207548093f),
    (0x3fe65ddbedbb99d2, 0x3fe496e55f28d43f, 0x3fe87f1603a5c2bc),
    // hardest known cases for cos
    (0x3f30009effd4beda, 0x3f30009efd29c4ac, 0x3fefffffeffec1fc),
    (0x3e800ff807f60dee, 0x3e800ff807f60de3, 0x3fefffffffffffbf),
    (0x3e703f81f636b80d, 0x3e703f81f636b80a, 0x3fefffffffffffef),
    (0x3fd090379dc5cdf1, 0x3fd0610aa0ec84f4, 0x3feeef2eef197108),
    (0x3ff0c86069092edc, 0x3febbd866736ff80, 0x3fdfe78c10310a5f),
    (0x3e60f876ccdf6cd6, 0x3e60f876ccdf6cd5, 0x3feffffffffffffc),
    (0x3ff11a08114c99bc, 0x3fec0d850be7035c, 0x3fdecacd1a2e19c6),
    (0x3fd15842cb04f9ce, 0x3fd1221b16d0dcdb, 0x3feed4feedc0d276),
    (0x3ff1e400c741b302, 0x3fecc70f7600f430, 0x3fdbfd45f2f7a9e9),
    (0x3ff217532b8faae7, 0x3fecf35ed6a9b762, 0x3fdb4419cf431a7c),
    (0x3ff22b826533dc99, 0x3fed047a95f16b9f, 0x3fdafaf8dce405d5),
    (0x3fe28b84886ff618, 0x3fe1863299f6e91f, 0x3feac6682d694648),
    (0x3e62c2fc595456aa, 0x3e62c2fc595456a9, 0x3feffffffffffffa),
    (0x3ff2e0ae5857311d, 0x3fed95ea825e0a0c, 0x3fd863499852a2da),
    (0x3fe35b3a711dc35a, 0x3fe23288561c180e, 0x3fea5277916675ab),
    (0x3ff3aca9ac4d718d, 0x3fee27eba14e9a59, 0x3fd5697e515c2dc5),
    (0x3e7432f24fb01c7b, 0x3e7432f24fb01c76, 0x3fefffffffffffe7),
    (0x3e6465655f122ff9, 0x3e6465655f122ff8, 0x3feffffffffffff9),
    (0x3e74975cd5768089, 0x3e74975cd5768083, 0x3fefffffffffffe6),
    (0x3e74f9e6bbc4ecb4, 0x3e74f9e6bbc4ecae, 0x3fefffffffffffe5),
    (0x3ff522e45e58fbbe, 0x3fef01c7e1efadde, 0x3fcfa3e06c2f31e2),
    (0x3fd580cbeee3b848, 0x3fd519cf579a27cf, 0x3fee35f318c9d995),
    (0x3fd60e8be543e6c8, 0x3fd59f6e1aadc1b8, 0x3fee1e4afef34eb8),
    (0x3fe679e49ab6dc28, 0x3fe4ac534d37c3f7, 0x3fe86d0301c4aeb2),
    // |x| < 0.3 within 2^-70 of a rounding boundary, found by search; the last two take the slow path
    (0xbfd1f95267f42688, 0xbfd1bd12dfd2927f, 0x3feebf0e65d03b04),
    (0x3fca8446d9ab8da9, 0x3fca53d39995a417, 0x3fef50d805c0c4aa),
    (0x3fd19686835294d5, 0x3fd15e10df162007, 0x3feecc9ac20fbe28),
    (0x3fbca04ddf36d1d6, 0x3fbc910aa70f122b, 0x3fefccd6515cb65d),
    (0x3fbfa8bf69dbaec4, 0x3fbf941ac68640a6, 0x3fefc16f943879f8),
    (0x3fc70e66dc877ffe, 0x3fc6ee891ba11d94, 0x3fef7b7610de2d66),
    (0xbfcd0881bb11cbb6, 0xbfccc8f05c0bf0ae, 0x3fef2e2b7a0e6ec9),
    (0xbfc6d277725bb72e, 0xbfc6b38f6dfb60a1, 0x3fef7e21d3250e87),
    (0xbfce97780dcb2517, 0xbfce4d2054a5c9e7, 0x3fef17261d5b98f3),
    (0xbfbd0d88a2582cdb, 0xbfbcfd942947bb96, 0x3fefcb4d6259e317),
    (0x3faf0c541f133313, 0x3faf077543d40cf3, 0x3feff0f13a97db51),
    (0xbfd2b84d538456ac, 0xbfd2744251d9427a, 0x3feea40e3b114965),
    (0x3fbf15990d4b5f08, 0x3fbf020eecf1fa03, 0x3fefc3af2df62af5),
    (0x3fb551fa0edaf713, 0x3fb54bab6d4fd170, 0x3fefe39b5f7812d0),
    (0x3fd2fd4871a11078, 0x3fd2b6449ed62c91, 0x3fee9a0a792fb352),
    (0xbfc2b96bb99bde1c, 0xbfc2a857eb67940c, 0x3fefa8819f480fde),
    (0xbfc5e256e4911d6c, 0xbfc5c715fed1e3d7, 0x3fef888ffef7857b),
    (0x3fa603fa4a845ae0, 0x3fa6023db98d1d1f, 0x3feff86d9024d0ce),
    (0x3fbca9ae593ef755, 0x3fbc9a5c1e358bc3, 0x3fefccb4d03a75c5),
    (0xbfc1c05e4efc1929, 0xbfc1b1d0bf21213d, 0x3fefb1590863a046),
    (0xbfab8583ed703db3, 0xbfab821f7a7217eb, 0x3feff42afce2b403),
    (0x3fc0a62d23bdfa01, 0x3fc09a2b0e4dfe2e, 0x3fefbacc9ea547cc),
];

fn check(name: &str, f: fn(f64) -> f64, x: f64, want: f64) {
    let got = f(x);
    assert_eq!(
        got.to_bits(),
        want.to_bits(),
        "{name}({x:e} = {:#x}) = {got:e}, want {want:e}",
        x.to_bits()
    );
}

#[test]
fn hard_and_special_cases_are_correctly_rounded() {
    for &(x, s, c) in CASES {
        let (x, s, c) = (f64::from_bits(x), f64::from_bits(s), f64::from_bits(c));
        for (x, s) in [(x, s), (-x, -s)] {
            check("sin", sin, x, s);
            check("cos", cos, x, c);
            check("sin_slow", sin_slow, x, s);
            check("cos_slow", cos_slow, x, c);
        }
    }
}

#[test]
fn non_finite_inputs_give_nan() {
    for x in [f64::INFINITY, f64::NEG_INFINITY, f64::NAN] {
        assert!(sin(x).is_nan() && cos(x).is_nan() && sin_slow(x).is_nan() && cos_slow(x).is_nan());
    }
}

/// Inputs for the sweeps: CartPole's angles, a wider range, and any finite double.
fn sweep(n: usize) -> Vec<f64> {
    let mut rng = Rng::new(2024, 0);
    let mut xs: Vec<f64> = (0..n).map(|_| rng.uniform(-0.5, 0.5)).collect();
    xs.extend((0..n / 4).map(|_| rng.uniform(-1e6, 1e6)));
    while xs.len() < n + n / 2 {
        let x = f64::from_bits(rng.next_u64());
        if x.is_finite() {
            xs.push(x);
        }
    }
    xs
}

/// The slow path shares only the argument reduction with the fast one: its
/// series is summed in integers. Both must give the same double.
#[test]
fn fast_and_slow_paths_agree() {
    for x in sweep(8000) {
        check("sin", sin, x, sin_slow(x));
        check("cos", cos, x, cos_slow(x));
    }
}

/// libm is within one ulp, and independent of our argument reduction too.
#[test]
fn within_one_ulp_of_libm() {
    let ulps = |a: f64, b: f64| {
        (a.to_bits() as i64)
            .wrapping_sub(b.to_bits() as i64)
            .unsigned_abs()
    };
    for x in sweep(20000) {
        assert!(ulps(sin(x), libm::sin(x)) <= 1, "sin({x:e})");
        assert!(ulps(cos(x), libm::cos(x)) <= 1, "cos({x:e})");
    }
}

/// 6000 more inputs against mpmath, as one hash, under both cargo test and
/// wasm-pack test.
#[test]
fn a_sweep_matches_mpmath_on_every_target() {
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    for x in sweep(4000) {
        for v in [sin(x), cos(x)] {
            for b in v.to_bits().to_le_bytes() {
                hash = (hash ^ b as u64).wrapping_mul(0x100_0000_01b3);
            }
        }
    }
    assert_eq!(hash, SWEEP_HASH);
}

/// FNV-1a of the bytes of sin and cos over sweep(4000), rounded to nearest
/// from mpmath (the inputs from a Python transcription of Rng).
const SWEEP_HASH: u64 = 7_801_810_564_843_186_071;

#[test]
fn math_module_uses_them() {
    for x in [0.1, -0.2, 3.0, 1e6] {
        assert_eq!(sin_f64(x).to_bits(), sin(x).to_bits());
        assert_eq!(cos_f64(x).to_bits(), cos(x).to_bits());
    }
}
