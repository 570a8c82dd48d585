//! Every metric comes from one declaration row: the names, numbers, JSON,
//! checkpoint and chart list agree with it; `approx_kl` is what it says.
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use a2c_playground::a2c::config::Config;
use a2c_playground::a2c::metrics::{explained_variance, fields_json, Metrics, METRIC_FIELDS, SOLVED_MEAN};
use a2c_playground::a2c::trainer::{Batch, Trainer};

fn config(json: &str) -> Config {
    Config::from_json_str(json).unwrap()
}

#[test]
fn names_numbers_json_and_fields_follow_the_table() {
    let names: Vec<&str> = METRIC_FIELDS.iter().map(|f| f.name).collect();
    assert_eq!(Metrics::NAMES.to_vec(), names);
    let mut t = Trainer::new(config(r#"{"preset": "sb3", "diagnostics_every": 1}"#)).unwrap();
    let m = t.update().unwrap().clone();
    assert_eq!(m.numbers().len(), names.len());
    let json = m.to_json();
    for (name, n) in names.iter().zip(m.numbers()) {
        let v = &json[*name];
        assert_eq!(v.as_f64().unwrap_or(f64::NAN).to_bits(), n.to_f64().to_bits(), "{name}");
    }
    let fields = fields_json();
    let listed: Vec<&str> = fields.as_array().unwrap().iter().map(|f| f["name"].as_str().unwrap()).collect();
    assert_eq!(listed, names);
    let kl = fields.as_array().unwrap().iter().find(|f| f["name"] == "approx_kl").unwrap();
    assert_eq!(kl["chart"], "approx_kl");
    assert_eq!(kl["unit"], "nats");
}

/// KL(p ‖ q) averaged over samples, from two lists of π(·|s), in f64.
fn mean_kl(before: &[f32], after: &[f32]) -> f64 {
    let kl: f64 = before
        .chunks(2)
        .zip(after.chunks(2))
        .map(|(p, q)| p.iter().zip(q).map(|(&p, &q)| p as f64 * (p as f64 / q as f64).ln()).sum::<f64>())
        .sum();
    kl / (before.len() / 2) as f64
}

#[test]
fn approx_kl_is_the_policy_steps_mean_kl_over_the_batch() {
    let obs: Vec<f32> = (0..48).map(|i| ((i * 29 % 23) as f32 - 11.0) * 0.04).collect();
    let actions: Vec<usize> = (0..12).map(|i| (i * 7) % 2).collect();
    let advantages: Vec<f32> = (0..12).map(|i| (i as f32 - 5.5) * 0.3).collect();
    let returns: Vec<f32> = (0..12).map(|i| 1.0 + i as f32 * 0.5).collect();
    let batch = Batch { obs: &obs, actions: &actions, advantages: &advantages, returns: &returns };
    for json in [
        r#"{"preset": "sb3", "lr": 0.01, "seed": 4}"#,
        r#"{"architecture": "shared", "lr": 0.01, "seed": 4}"#,
        r#"{"preset": "sb3", "lr": 0.01, "critic_updates": 3, "seed": 4}"#,
    ] {
        let mut t = Trainer::new(config(json)).unwrap();
        let probs = |t: &Trainer| {
            let mut tape = a2c_playground::autodiff::Tape::new();
            t.network().forward(&mut tape, &obs).unwrap().0
        };
        // With critic_updates k > 1 the value steps move the critic only
        // (separate networks), so π before the policy step is π before the update.
        let before = probs(&t);
        let kl = t.update_from_batch(&batch).unwrap().approx_kl.expect("the first update measures");
        let want = mean_kl(&before, &probs(&t));
        assert!(kl > 0.0, "{json}: {kl}");
        assert!((kl - want).abs() <= 1e-4 * want, "{json}: approx_kl {kl}, KL from the probabilities {want}");
    }
}

#[test]
fn approx_kl_is_measured_every_diagnostics_every_updates() {
    let mut t = Trainer::new(config(r#"{"preset": "sb3", "diagnostics_every": 3}"#)).unwrap();
    let measured: Vec<bool> = (0..7).map(|_| t.update().unwrap().approx_kl.is_some()).collect();
    assert_eq!(measured, [true, false, false, true, false, false, true]);
}

#[test]
fn solved_at_is_the_step_of_the_first_update_ending_with_a_full_100_episode_mean_of_475() {
    let mut t = Trainer::new(config(r#"{"preset": "fast", "seed": 11}"#)).unwrap();
    let mut solved = None;
    while t.metrics().global_step < 200_000 {
        let m = t.update().unwrap();
        let reached = m.episodes >= 100 && m.mean_reward.is_some_and(|r| r >= SOLVED_MEAN);
        let want = solved.or(reached.then_some(m.global_step as f64));
        assert_eq!(m.solved_at, want, "at {} env steps, mean {:?} over {} episodes", m.global_step, m.mean_reward, m.episodes);
        solved = want;
    }
    assert!(solved.is_some(), "fast seed 11 solves within 200,000 env steps");
    // Kept in a checkpoint.
    let again = Trainer::from_checkpoint_json(&t.checkpoint_json()).unwrap();
    assert_eq!(again.metrics().solved_at, solved);
}

#[test]
fn explained_variance_is_1_for_a_perfect_critic_0_for_the_mean_and_negative_for_worse() {
    let g = [1.0f32, 2.0, 3.0, 4.0];
    assert_eq!(explained_variance(&g, &g), Some(1.0));
    assert_eq!(explained_variance(&g, &[2.5; 4]), Some(0.0));
    assert!(explained_variance(&g, &[4.0, 3.0, 2.0, 1.0]).unwrap() < 0.0);
    // A constant offset is invisible to it, as in the tutorial's diagnostic.
    assert_eq!(explained_variance(&g, &g.map(|v| v + 10.0)), Some(1.0));
    // Without variance in the returns there is nothing to explain.
    assert_eq!(explained_variance(&[3.0, 3.0, 3.0], &[1.0, 2.0, 3.0]), None);
    assert_eq!(explained_variance(&[1.0], &[1.0]), None);
}
