//! Adam, RMSprop and gradient clipping on cases small enough to compute by hand.
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use a2c_playground::autodiff::{Matrix, ParamId, Params};
use a2c_playground::optim::{clip_grad_norm, Optimizer};

/// One parameter with the given values and gradients, as a column.
fn one_param(values: &[f32], grads: &[f32]) -> (Params, ParamId) {
    let mut params = Params::new();
    let id = params.add("p", Matrix::from_column_slice(values.len(), 1, values));
    params.grad_mut(id).copy_from_slice(grads);
    (params, id)
}

fn assert_close(got: &[f32], want: &[f64], tol: f64) {
    assert_eq!(got.len(), want.len());
    for (i, (&g, &w)) in got.iter().zip(want).enumerate() {
        assert!(
            (g as f64 - w).abs() <= tol,
            "element {i}: got {g}, want {w}"
        );
    }
}

#[test]
fn adam_first_step_by_hand() {
    // lr 0.1, eps 1e-8, betas (0.9, 0.999), step 1: bias corrections
    // bc1 = 0.1, bc2 = 0.001, so the update is lr·(m/bc1)/(sqrt(v/bc2) + eps).
    // g = 0.5:  m = 0.1·0.5 = 0.05, v = 0.001·0.25 = 0.00025;
    //           update = 1.0·0.05/(0.5 + 1e-8) ≈ 0.1        → p = 0.9
    // g = -2:   m = -0.2, v = 0.004; update = -0.2/(2 + 1e-8) → p = 1.1
    // g = 0:    m = v = 0, update = 0/eps = 0              → p = 1
    // g = 1e-9: m = 1e-10, sqrt(v/bc2) = 1e-9, so eps dominates:
    //           update = 1e-10/(1e-9 + 1e-8) = 1/110       → p = 0.990909...
    let (mut params, id) = one_param(&[1.0; 4], &[0.5, -2.0, 0.0, 1e-9]);
    let mut adam = Optimizer::adam(&params, 1e-8);
    adam.step(&mut params, &[(id, 0.1)]);
    assert_close(
        params.value(id).as_slice(),
        &[0.9, 1.1, 1.0, 1.0 - 1.0 / 110.0],
        1e-6,
    );
}

#[test]
fn adam_two_steps_use_the_second_bias_correction() {
    // Step 1 as above: g = 0.5 gives m1 = 0.05, v1 = 0.00025, p1 = 0.9.
    // Step 2 with g = -0.25:
    //   m2 = 0.05 + 0.1·(-0.25 - 0.05) = 0.02
    //   v2 = 0.999·0.00025 + 0.001·0.0625 = 0.00031225
    //   bc1 = 1 - 0.9² = 0.19, bc2 = 1 - 0.999² = 0.001999
    //   update = (0.1/0.19)·0.02/(sqrt(0.00031225)/sqrt(0.001999) + 1e-8)
    //          = 0.5263158·0.02/0.3952228 = 0.0266337
    //   p2 = 0.9 - 0.0266337 = 0.8733663
    let (mut params, id) = one_param(&[1.0], &[0.5]);
    let mut adam = Optimizer::adam(&params, 1e-8);
    adam.step(&mut params, &[(id, 0.1)]);
    params.grad_mut(id).copy_from_slice(&[-0.25]);
    adam.step(&mut params, &[(id, 0.1)]);
    assert_close(params.value(id).as_slice(), &[0.8733662987], 1e-6);
    assert_eq!(adam.step_count(id), 2);
}

#[test]
fn rmsprop_steps_by_hand() {
    // alpha 0.99, eps 1e-5, lr 0.01, g = 0.5:
    //   sq = 0.01·0.25 = 0.0025, sqrt(sq) + eps = 0.05001
    //   p = 1 - 0.01·0.5/0.05001 = 0.9000199960
    // Then g = -1: sq = 0.99·0.0025 + 0.01·1 = 0.012475,
    //   sqrt(sq) + eps = 0.1116915..., p = 0.9000199960 + 0.01/0.1116915 = 0.9895516
    let (mut params, id) = one_param(&[1.0], &[0.5]);
    let mut rms = Optimizer::rmsprop(&params, 0.99, 1e-5);
    rms.step(&mut params, &[(id, 0.01)]);
    assert_close(params.value(id).as_slice(), &[0.9000199960], 1e-6);
    params.grad_mut(id).copy_from_slice(&[-1.0]);
    rms.step(&mut params, &[(id, 0.01)]);
    let sq: f64 = 0.99 * 0.0025 + 0.01;
    assert_close(
        params.value(id).as_slice(),
        &[0.9000199960 + 0.01 / (sq.sqrt() + 1e-5)],
        1e-6,
    );
}

#[test]
fn each_parameter_has_its_own_step_count_and_learning_rate() {
    // a and b get the same gradients; b skips the first step. Its first step
    // must then use step 1's bias correction, as PyTorch's per-parameter
    // `step` does, and so move exactly as a did on its first step.
    let mut params = Params::new();
    let a = params.add("a", Matrix::from_column_slice(2, 1, &[1.0, 2.0]));
    let b = params.add("b", Matrix::from_column_slice(2, 1, &[1.0, 2.0]));
    let c = params.add("c", Matrix::from_column_slice(1, 1, &[3.0]));
    for id in [a, b, c] {
        params.grad_mut(id).fill(0.5);
    }
    let mut adam = Optimizer::adam(&params, 1e-8);
    adam.step(&mut params, &[(a, 0.1)]);
    let a_after_one = params.value(a).clone();
    adam.step(&mut params, &[(a, 0.1), (b, 0.1)]);
    assert_eq!(params.value(b), &a_after_one);
    assert_eq!(
        (adam.step_count(a), adam.step_count(b), adam.step_count(c)),
        (2, 1, 0)
    );
    assert_eq!(
        params.value(c).as_slice(),
        &[3.0],
        "an unlisted parameter does not move"
    );

    // The learning rate is per entry: half the rate, half the first step.
    let (mut params, id) = one_param(&[1.0], &[0.5]);
    let mut adam = Optimizer::adam(&params, 1e-8);
    adam.step(&mut params, &[(id, 0.05)]);
    assert_close(params.value(id).as_slice(), &[0.95], 1e-6);
}

#[test]
fn reset_forgets_moments_and_steps() {
    for make in [
        |p: &Params| Optimizer::adam(p, 1e-8),
        |p: &Params| Optimizer::rmsprop(p, 0.99, 1e-5),
    ] {
        let (mut params, id) = one_param(&[1.0, -1.0], &[0.5, 0.25]);
        let mut opt = make(&params);
        let mut fresh_params = params.clone();
        let mut fresh = make(&params);
        fresh.step(&mut fresh_params, &[(id, 0.01)]);

        opt.step(&mut params, &[(id, 0.01)]);
        opt.step(&mut params, &[(id, 0.01)]);
        opt.reset();
        assert_eq!(opt.step_count(id), 0);
        let mut restarted = params.clone();
        restarted.value_mut(id).copy_from_slice(&[1.0, -1.0]);
        opt.step(&mut restarted, &[(id, 0.01)]);
        assert_eq!(restarted.value(id), fresh_params.value(id));
    }
}

/// Two parameters with gradients (3, 4) and (12): total norm sqrt(9 + 16 + 144) = 13.
fn norm_thirteen() -> (Params, ParamId, ParamId) {
    let mut params = Params::new();
    let a = params.add("a", Matrix::zeros(2, 1));
    let b = params.add("b", Matrix::zeros(1, 1));
    params.grad_mut(a).copy_from_slice(&[3.0, 4.0]);
    params.grad_mut(b).copy_from_slice(&[12.0]);
    (params, a, b)
}

#[test]
fn clipping_returns_the_norm_before_and_scales_to_max_norm() {
    // max_norm 6.5 scales every gradient by 6.5/(13 + 1e-6) ≈ 0.5.
    let (mut params, a, b) = norm_thirteen();
    let norm = clip_grad_norm(&mut params, &[a, b], 6.5);
    assert_eq!(norm, 13.0);
    let coef = 6.5 / (13.0 + 1e-6);
    assert_close(params.grad(a).as_slice(), &[3.0 * coef, 4.0 * coef], 1e-6);
    assert_close(params.grad(b).as_slice(), &[12.0 * coef], 1e-6);
}

#[test]
fn clipping_below_max_norm_leaves_gradients_alone() {
    let (mut params, a, b) = norm_thirteen();
    assert_eq!(clip_grad_norm(&mut params, &[a, b], 20.0), 13.0);
    assert_eq!(params.grad(a).as_slice(), &[3.0, 4.0]);
    // Only the listed parameters count and get scaled.
    assert_eq!(clip_grad_norm(&mut params, &[a], 2.5), 5.0);
    assert_close(params.grad(a).as_slice(), &[1.5, 2.0], 1e-6);
    assert_eq!(params.grad(b).as_slice(), &[12.0]);
}

#[test]
fn clipping_a_non_finite_norm_touches_nothing() {
    for bad in [f32::INFINITY, f32::NAN] {
        let (mut params, id) = one_param(&[0.0, 0.0], &[1.0, bad]);
        let norm = clip_grad_norm(&mut params, &[id], 0.5);
        assert!(!norm.is_finite());
        assert_eq!(params.grad(id)[0], 1.0);
    }
    // Squares of f32 values that overflow f32 still give a finite norm.
    let (mut params, id) = one_param(&[0.0, 0.0], &[3e20, 4e20]);
    let norm = clip_grad_norm(&mut params, &[id], 1.0);
    assert!((norm as f64 / 5e20 - 1.0).abs() < 1e-6, "norm {norm}");
}

#[test]
fn clipping_norm_is_accurate_over_many_weights() {
    // 70,001 weights (a remainder after the eight lanes): the norm must be
    // the correctly rounded sqrt(n·0.1²), which an f32 running sum misses.
    let n = 70_001;
    let (mut params, id) = one_param(&vec![0.0; n], &vec![0.1; n]);
    let exact = ((0.1_f32 as f64).powi(2) * n as f64).sqrt() as f32;
    assert_eq!(clip_grad_norm(&mut params, &[id], 1e9), exact);
}

/// FNV-1a over the bits of every value, so one flipped bit changes it.
fn fingerprint(values: &[f32]) -> u64 {
    values.iter().fold(0xcbf2_9ce4_8422_2325, |h, v| {
        (h ^ v.to_bits() as u64).wrapping_mul(0x100_0000_01b3)
    })
}

#[test]
fn same_bits_on_every_target() {
    // 1003 weights (vector body and remainder), three steps of each optimiser
    // with clipping; the constant is asserted natively and in wasm alike.
    let n = 1003;
    let values: Vec<f32> = (0..n).map(|i| (i * 37 % 101) as f32 / 50.0 - 1.0).collect();
    let grads: Vec<f32> = (0..n).map(|i| (i * 53 % 97) as f32 / 97.0 - 0.5).collect();
    let mut bits = Vec::new();
    for make in [
        |p: &Params| Optimizer::adam(p, 1e-8),
        |p: &Params| Optimizer::rmsprop(p, 0.99, 1e-5),
    ] {
        let (mut params, id) = one_param(&values, &grads);
        let mut opt = make(&params);
        for step in 1..=3 {
            let g: Vec<f32> = grads.iter().map(|g| g * step as f32).collect();
            params.grad_mut(id).copy_from_slice(&g);
            bits.push(clip_grad_norm(&mut params, &[id], 5.0));
            opt.step(&mut params, &[(id, 3e-4)]);
        }
        bits.extend_from_slice(params.value(id).as_slice());
    }
    assert_eq!(fingerprint(&bits), 3_851_949_703_765_734_333);
}
