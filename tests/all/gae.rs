//! GAE and advantage normalisation on hand-computed rollouts.
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use a2c_playground::a2c::gae::{compute_gae, normalize_advantages, Estimates, Rollout};

fn estimates<'a>(deltas: &'a mut [f32], advantages: &'a mut [f32], returns: &'a mut [f32]) -> Estimates<'a> {
    Estimates { deltas, advantages, returns }
}

/// TD errors, advantages and returns of a rollout, starting from NaN so every slot must be written.
fn gae_all(rollout: &Rollout, gamma: f32, gae_lambda: f32) -> [Vec<f32>; 3] {
    let n = rollout.rewards.len();
    let [mut d, mut a, mut r] = [vec![f32::NAN; n], vec![f32::NAN; n], vec![f32::NAN; n]];
    compute_gae(rollout, gamma, gae_lambda, estimates(&mut d, &mut a, &mut r)).unwrap();
    [d, a, r]
}

/// Advantages and returns of a rollout.
fn gae(rollout: &Rollout, gamma: f32, gae_lambda: f32) -> (Vec<f32>, Vec<f32>) {
    let [_, advantages, returns] = gae_all(rollout, gamma, gae_lambda);
    (advantages, returns)
}

fn assert_close(got: &[f32], want: &[f32]) {
    assert_eq!(got.len(), want.len());
    for (i, (g, w)) in got.iter().zip(want).enumerate() {
        assert!(
            (g - w).abs() < 1e-5,
            "index {i}: got {g}, want {w}; all {got:?}"
        );
    }
}

#[test]
fn termination_at_the_last_step() {
    // γ 0.9, λ 0.8 (γλ = 0.72), rewards 1, V = (0.5, 0.4, 0.3), fails at t = 2:
    // t=2: δ = 1 - 0.3 = 0.7 (no bootstrap)                 A = 0.7
    // t=1: δ = 1 + 0.9·0.3 - 0.4 = 0.87,  A = 0.87 + 0.72·0.7   = 1.374
    // t=0: δ = 1 + 0.9·0.4 - 0.5 = 0.86,  A = 0.86 + 0.72·1.374 = 1.84928
    let rollout = Rollout {
        n_envs: 1,
        rewards: &[1.0, 1.0, 1.0],
        values: &[0.5, 0.4, 0.3],
        next_values: &[0.4, 0.3, 0.2],
        terminated: &[false, false, true],
        done: &[false, false, true],
    };
    let [deltas, advantages, returns] = gae_all(&rollout, 0.9, 0.8);
    assert_close(&deltas, &[0.86, 0.87, 0.7]);
    assert_close(&advantages, &[1.84928, 1.374, 0.7]);
    assert_close(&returns, &[2.34928, 1.774, 1.0]);
}

/// An episode that ends at t = 1 and a new one from t = 2 (whose reset
/// observation has V = 0.7), bootstrapped with V = 0.9 after t = 3.
fn ends_mid_rollout<'a>(terminated: &'a [bool], final_value: &'a [f32; 4]) -> Rollout<'a> {
    Rollout {
        n_envs: 1,
        rewards: &[1.0; 4],
        values: &[0.5, 0.6, 0.7, 0.8],
        next_values: final_value,
        terminated,
        done: &[false, true, false, false],
    }
}

#[test]
fn termination_mid_rollout_cuts_the_trace() {
    // t=3: δ = 1 + 0.9·0.9 - 0.8 = 1.01,   A = 1.01
    // t=2: δ = 1 + 0.9·0.8 - 0.7 = 1.02,   A = 1.02 + 0.72·1.01 = 1.7472
    // t=1: δ = 1 - 0.6 = 0.4, and the trace is cut: A = 0.4
    // t=0: δ = 1 + 0.9·0.6 - 0.5 = 1.04,   A = 1.04 + 0.72·0.4 = 1.328
    // V(final observation) is 100 here; termination must ignore it.
    let rollout = ends_mid_rollout(&[false, true, false, false], &[0.6, 100.0, 0.8, 0.9]);
    let (advantages, returns) = gae(&rollout, 0.9, 0.8);
    assert_close(&advantages, &[1.328, 0.4, 1.7472, 1.01]);
    assert_close(&returns, &[1.828, 1.0, 2.4472, 1.81]);
}

#[test]
fn truncation_bootstraps_from_the_final_observation() {
    // As above, but t = 1 is a time-out whose final observation has V = 2.0
    // (the reset observation's 0.7 must not be used):
    // t=1: δ = 1 + 0.9·2.0 - 0.6 = 2.2, cut: A = 2.2
    // t=0: A = 1.04 + 0.72·2.2 = 2.624
    let rollout = ends_mid_rollout(&[false; 4], &[0.6, 2.0, 0.8, 0.9]);
    let (advantages, _) = gae(&rollout, 0.9, 0.8);
    assert_close(&advantages, &[2.624, 2.2, 1.7472, 1.01]);
}

#[test]
fn truncation_without_bootstrap_is_a_failure() {
    // bootstrap_truncated = false: the trainer passes terminated = done, and
    // the time-out gives exactly the termination case's numbers.
    let done = [false, true, false, false];
    let rollout = ends_mid_rollout(&done, &[0.6, 2.0, 0.8, 0.9]);
    let (advantages, _) = gae(&rollout, 0.9, 0.8);
    assert_close(&advantages, &[1.328, 0.4, 1.7472, 1.01]);
}

#[test]
fn environments_do_not_mix() {
    // Env 0 is the termination case's first two steps (bootstrap 0.3 after
    // t = 1); env 1 ends at t = 0 and restarts. Interleaved in one buffer,
    // each must come out as it does alone.
    let env0 = Rollout {
        n_envs: 1,
        rewards: &[1.0, 1.0],
        values: &[0.5, 0.4],
        next_values: &[0.4, 0.3],
        terminated: &[false, false],
        done: &[false, false],
    };
    let env1 = Rollout {
        n_envs: 1,
        rewards: &[2.0, -1.0],
        values: &[1.5, 0.2],
        next_values: &[7.0, -0.5],
        terminated: &[true, false],
        done: &[true, false],
    };
    let both = Rollout {
        n_envs: 2,
        rewards: &[1.0, 2.0, 1.0, -1.0],
        values: &[0.5, 1.5, 0.4, 0.2],
        next_values: &[0.4, 7.0, 0.3, -0.5],
        terminated: &[false, true, false, false],
        done: &[false, true, false, false],
    };
    let (a0, _) = gae(&env0, 0.9, 0.8);
    let (a1, _) = gae(&env1, 0.9, 0.8);
    let (a, r) = gae(&both, 0.9, 0.8);
    assert_eq!(a, vec![a0[0], a1[0], a0[1], a1[1]]);
    // env 0 by hand: t=1: δ = 1 + 0.27 - 0.4 = 0.87; t=0: 0.86 + 0.72·0.87 = 1.4864
    // env 1 by hand: t=1: δ = -1 - 0.45 - 0.2 = -1.65; t=0: 2 - 1.5 = 0.5 (cut)
    assert_close(&a, &[1.4864, 0.5, 0.87, -1.65]);
    assert_close(&r, &[1.9864, 2.0, 1.27, -1.45]);
}

#[test]
fn lambda_one_is_the_discounted_return_with_bootstrap() {
    // With λ = 1 the values telescope away: R_t = Σ_k γ^k r_{t+k} + γ^(T-t)·V_boot.
    // R3 = 4 + 0.9·2 = 5.8, R2 = 3 + 0.9·5.8 = 8.22,
    // R1 = 2 + 0.9·8.22 = 9.398, R0 = 1 + 0.9·9.398 = 9.4582
    let rollout = Rollout {
        n_envs: 1,
        rewards: &[1.0, 2.0, 3.0, 4.0],
        values: &[0.3, -0.2, 0.5, 1.0],
        next_values: &[-0.2, 0.5, 1.0, 2.0],
        terminated: &[false; 4],
        done: &[false; 4],
    };
    let (advantages, returns) = gae(&rollout, 0.9, 1.0);
    assert_close(&returns, &[9.4582, 9.398, 8.22, 5.8]);
    assert_close(&advantages, &[9.1582, 9.598, 7.72, 4.8]);
}

#[test]
fn mismatched_buffers_are_errors_that_name_them() {
    let rollout = Rollout {
        n_envs: 2,
        rewards: &[1.0, 1.0],
        values: &[0.0, 0.0],
        next_values: &[0.0],
        terminated: &[false, false],
        done: &[false, false],
    };
    let (mut d, mut a, mut r) = (vec![0.0; 2], vec![0.0; 2], vec![0.0; 2]);
    let err = compute_gae(&rollout, 0.9, 0.8, estimates(&mut d, &mut a, &mut r)).unwrap_err();
    assert!(err.to_string().contains("next_values"), "{err}");
    let three_envs = Rollout { n_envs: 3, ..rollout };
    let err = compute_gae(&three_envs, 0.9, 0.8, estimates(&mut d, &mut a, &mut r)).unwrap_err();
    assert!(err.to_string().contains("n_envs"), "{err}");
    let err = compute_gae(&rollout, 0.9, 0.8, estimates(&mut d, &mut a, &mut r[..1])).unwrap_err();
    assert!(err.to_string().contains("next_values"), "{err}");
    let fine = Rollout {
        next_values: &[0.0, 0.0],
        ..rollout
    };
    let err = compute_gae(&fine, 0.9, 0.8, estimates(&mut d, &mut a, &mut r[..1])).unwrap_err();
    assert!(err.to_string().contains("returns"), "{err}");
}

#[test]
fn normalisation_uses_the_unbiased_std() {
    // mean 2.5, unbiased variance (2.25 + 0.25 + 0.25 + 2.25)/3 = 5/3,
    // std 1.2909944: (x - 2.5)/std = ±0.3872983, ±1.1618950
    let mut advantages = [1.0, 2.0, 3.0, 4.0];
    normalize_advantages(&mut advantages);
    assert_close(&advantages, &[-1.161895, -0.3872983, 0.3872983, 1.161895]);
}

#[test]
fn normalisation_of_degenerate_batches_stays_finite() {
    // One advantage: the unbiased std is undefined, treated as 0, so the
    // centred value 0 is divided by 1e-8 and stays 0.
    let mut one = [5.0];
    normalize_advantages(&mut one);
    assert_eq!(one, [0.0]);
    let mut constant = [3.0, 3.0, 3.0];
    normalize_advantages(&mut constant);
    assert_eq!(constant, [0.0; 3]);
    let mut empty: [f32; 0] = [];
    normalize_advantages(&mut empty);
}
