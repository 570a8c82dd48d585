//! The tutorial's remedies as config fields, and the diagnostics that show them.
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use a2c_playground::a2c::config::Config;
use a2c_playground::a2c::metrics::Metrics;
use a2c_playground::a2c::trainer::{Batch, Trainer};
use a2c_playground::nn::Architecture;

fn config(json: &str) -> Config {
    Config::from_json_str(json).unwrap()
}

fn run(c: &Config, updates: usize) -> Vec<Metrics> {
    let mut t = Trainer::new(c.clone()).unwrap();
    (0..updates).map(|_| t.update().unwrap().deterministic_part()).collect()
}

fn weights(t: &Trainer, name: &str) -> Vec<f32> {
    let p = &t.network().params;
    p.value(p.find(name).unwrap()).as_slice().to_vec()
}

fn batch() -> (Vec<f32>, Vec<usize>, Vec<f32>, Vec<f32>) {
    let b = 8;
    let obs = (0..b * 4).map(|i| ((i * 5 % 9) as f32 - 4.0) * 0.03).collect();
    (obs, (0..b).map(|i| i % 2).collect(), (0..b).map(|i| i as f32 - 3.5).collect(), vec![2.0; b])
}

#[test]
fn actor_and_critic_learning_rates_apply_to_their_own_parameters() {
    let c = config(r#"{"preset": "sb3", "actor_lr": 1e-9, "critic_lr": 0.01}"#);
    let mut t = Trainer::new(c).unwrap();
    let (a0, c0) = (weights(&t, "actor.0.weight"), weights(&t, "critic.0.weight"));
    let (obs, actions, adv, ret) = batch();
    t.update_from_batch(&Batch { obs: &obs, actions: &actions, advantages: &adv, returns: &ret }).unwrap();
    let moved = |before: &[f32], after: Vec<f32>| before.iter().zip(after).map(|(x, y)| (x - y).abs()).fold(0.0, f32::max);
    assert!(moved(&a0, weights(&t, "actor.0.weight")) < 1e-7);
    assert!(moved(&c0, weights(&t, "critic.0.weight")) > 1e-4);
}

#[test]
fn critic_updates_take_k_value_steps_then_one_policy_step() {
    let c = config(r#"{"preset": "seed", "hidden_dim": 16, "critic_updates": 3}"#);
    let mut t = Trainer::new(c).unwrap();
    t.update().unwrap();
    let p = &t.network().params;
    let count = |n: &str| t.optimizer().step_count(p.find(n).unwrap());
    assert_eq!((count("critic_head.weight"), count("actor_head.weight"), count("shared.0.weight")), (3, 1, 4));
}

#[test]
fn a_target_with_tau_1_is_the_network_itself() {
    let plain = config(r#"{"preset": "sb3", "seed": 3}"#);
    let tau_1 = config(r#"{"preset": "sb3", "seed": 3, "target_tau": 1.0}"#);
    let tau_small = config(r#"{"preset": "sb3", "seed": 3, "target_tau": 0.05}"#);
    assert_eq!(run(&plain, 40), run(&tau_1, 40));
    assert_ne!(run(&plain, 40), run(&tau_small, 40));
}

#[test]
fn one_a3c_worker_is_a2c_and_more_are_stale_but_deterministic() {
    let a2c = config(r#"{"preset": "sb3", "seed": 4}"#);
    let one = config(r#"{"preset": "sb3", "seed": 4, "a3c_workers": 1}"#);
    let three = config(r#"{"preset": "sb3", "seed": 4, "a3c_workers": 3}"#);
    assert_eq!(run(&a2c, 30), run(&one, 30));
    assert_ne!(run(&a2c, 30), run(&three, 30));
    assert_eq!(run(&three, 30), run(&three, 30));
    let err = Config::from_json_str(r#"{"a3c_workers": 2, "critic_updates": 2}"#).unwrap_err().to_string();
    assert!(err.contains("critic_updates"), "{err}");
}

#[test]
fn the_entropy_coefficient_decays_linearly_then_stays() {
    let c = config(r#"{"preset": "sb3", "entropy_coef": 0.1, "entropy_coef_final": 0.01, "entropy_decay_steps": 400}"#);
    let coefs: Vec<f64> = run(&c, 12).iter().map(|m| m.entropy_coef).collect();
    // 40 env steps per update: at the start of update u, global_step = 40·(u − 1).
    assert_eq!(coefs[0], 0.1);
    assert!((coefs[5] - (0.1 - 0.09 * 0.5)).abs() < 1e-12, "{coefs:?}");
    assert_eq!(&coefs[10..], &[0.01, 0.01]);
}

#[test]
fn diagnostics_explained_variance_grad_cosine_and_layer_norms() {
    let shared = run(&config(r#"{"preset": "seed", "hidden_dim": 32, "diagnostics_every": 2}"#), 6);
    for m in &shared {
        assert!(m.explained_variance.unwrap() <= 1.0);
        let cos = m.grad_cosine.unwrap();
        assert!((-1.0..=1.0).contains(&cos));
        let names: Vec<&str> = m.layer_grad_norms.iter().map(|(n, _)| n.as_str()).collect();
        assert_eq!(names, ["shared.0", "shared.2", "actor_head", "critic_head"]);
    }
    // Measured every 2nd update: in between the last measurement stands.
    assert_eq!(shared[0].grad_cosine, shared[1].grad_cosine);
    assert_ne!(shared[1].grad_cosine, shared[2].grad_cosine);
    let separate = run(&config(r#"{"preset": "sb3"}"#), 2);
    assert!(separate.iter().all(|m| m.grad_cosine.is_none()));
    let hybrid = config(r#"{"architecture": "hybrid", "shared_dim": 16, "separate_dim": 8}"#);
    assert_eq!(hybrid.network.architecture, Architecture::Hybrid);
    assert!(run(&hybrid, 1)[0].grad_cosine.is_some());
}

#[test]
fn remedy_fields_are_validated() {
    for (json, key) in [
        (r#"{"actor_lr": 0}"#, "actor_lr"),
        (r#"{"critic_lr": "fast"}"#, "critic_lr"),
        (r#"{"critic_updates": 0}"#, "critic_updates"),
        (r#"{"target_tau": 1.5}"#, "target_tau"),
        (r#"{"entropy_coef_final": -1}"#, "entropy_coef_final"),
        (r#"{"diagnostics_every": 0}"#, "diagnostics_every"),
        (r#"{"a3c_workers": 100}"#, "a3c_workers"),
    ] {
        let err = Config::from_json_str(json).unwrap_err().to_string();
        assert!(err.starts_with(key), "{json}: {err}");
    }
    // null turns an optional remedy off.
    assert_eq!(config(r#"{"target_tau": null}"#).target_tau, None);
}
