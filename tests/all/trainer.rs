//! The learner end to end: determinism, hand-given batches, divergence.
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use a2c_playground::a2c::config::Config;
use a2c_playground::a2c::rollout::TRACE_WIDTH;
use a2c_playground::a2c::trainer::{Batch, Trainer};

fn small(seed: u64) -> Config {
    let mut c = Config::preset("sb3").unwrap();
    c.network.seed = seed;
    c
}

#[test]
fn same_seed_same_run_other_seed_other_run() {
    let run = |seed| {
        let mut t = Trainer::new(small(seed)).unwrap();
        (0..30).map(|_| t.update().unwrap().deterministic_part()).collect::<Vec<_>>()
    };
    assert_eq!(run(1), run(1));
    assert_ne!(run(1), run(2));
}

#[test]
fn counters_and_episode_bookkeeping() {
    let mut t = Trainer::new(small(0)).unwrap();
    let m = t.train(4_000).unwrap().clone();
    let (n_envs, n_steps) = (8, 5);
    assert_eq!(m.global_step % (n_envs * n_steps), 0);
    assert!(m.global_step >= 4_000 && m.global_step < 4_000 + n_envs * n_steps);
    assert_eq!(m.updates, m.global_step / (n_envs * n_steps));
    let rewards = t.episode_rewards().to_vec();
    assert_eq!(rewards.len() as u64, m.episodes);
    assert!(m.episodes > 0);
    // CartPole pays 1 per step: an episode's reward is its length.
    let recent = &rewards[rewards.len().saturating_sub(100)..];
    let mean = recent.iter().map(|&r| r as f64).sum::<f64>() / recent.len() as f64;
    assert!((m.mean_reward.unwrap() - mean).abs() < 1e-9);
    assert_eq!(m.mean_length, m.mean_reward);
    // The page's views: env 0's trace, and finished episodes with one value per step.
    let trace = t.env0_trace();
    assert_eq!(trace.len(), n_steps as usize * TRACE_WIDTH);
    for row in trace.chunks(TRACE_WIDTH) {
        assert!((row[4] + row[5] - 1.0).abs() < 1e-6, "π sums to 1: {row:?}");
        assert!([0.0, 1.0, 2.0].contains(&row[7]));
    }
    let episodes = t.take_episodes();
    assert!(!episodes.is_empty() && episodes.len() <= 64);
    for ep in &episodes {
        assert_eq!(ep.values.len(), ep.rewards.len());
        assert!(ep.rewards.iter().all(|&r| r == 1.0));
    }
    assert_eq!(episodes.last().unwrap().rewards.len() as f32, *rewards.last().unwrap());
    assert!(t.take_episodes().is_empty(), "taken episodes are gone");
}

#[test]
fn train_learns_nothing_from_nothing_and_reset_starts_afresh() {
    let mut t = Trainer::new(small(5)).unwrap();
    let first = t.update().unwrap().deterministic_part();
    t.train(2_000).unwrap();
    t.reset().unwrap();
    assert_eq!(t.metrics().updates, 0);
    assert!(t.episode_rewards().is_empty());
    assert_eq!(t.update().unwrap().deterministic_part(), first);
}

fn batch_of(b: usize) -> (Vec<f32>, Vec<usize>, Vec<f32>, Vec<f32>) {
    let obs = (0..b * 4).map(|i| ((i * 7 % 11) as f32 - 5.0) * 0.02).collect();
    let actions = (0..b).map(|i| i % 2).collect();
    let adv = (0..b).map(|i| (i as f32 - 2.0) * 0.3).collect();
    let ret = (0..b).map(|i| 1.0 + i as f32).collect();
    (obs, actions, adv, ret)
}

#[test]
fn update_from_batch_takes_exactly_one_step() {
    let mut t = Trainer::new(small(3)).unwrap();
    let before = t.network().weights_json();
    let (obs, actions, adv, ret) = batch_of(6);
    let batch = Batch { obs: &obs, actions: &actions, advantages: &adv, returns: &ret };
    let m = t.update_from_batch(&batch).unwrap().clone();
    assert_ne!(t.network().weights_json(), before);
    assert_eq!((m.updates, m.global_step), (1, 0));
    // The loss is the tutorial's: L = L_π + c1·L_V − c2·H (sb3: c1 0.5, c2 0).
    assert!((m.total_loss - (m.policy_loss + 0.5 * m.value_loss)).abs() < 1e-5 * m.total_loss.abs().max(1.0));
    // The network starts near uniform, so H ≈ ln 2 and L_V ≈ mean(R²).
    assert!((m.entropy - std::f32::consts::LN_2).abs() < 1e-3);
    let mean_sq = ret.iter().map(|r| r * r).sum::<f32>() / ret.len() as f32;
    assert!((m.value_loss - mean_sq).abs() / mean_sq < 0.2, "{} vs {mean_sq}", m.value_loss);
    // A second trainer from the same seed makes the same step.
    let mut u = Trainer::new(small(3)).unwrap();
    assert_eq!(u.update_from_batch(&batch).unwrap().deterministic_part(), m.deterministic_part());
    assert_eq!(u.network().weights_json(), t.network().weights_json());
}

#[test]
fn bad_batches_are_rejected_and_change_nothing() {
    let mut t = Trainer::new(small(3)).unwrap();
    let before = t.network().weights_json();
    let (obs, actions, adv, ret) = batch_of(4);
    let bad_actions = vec![0, 1, 2, 0];
    let nan = vec![0.0, f32::NAN, 0.0, 0.0];
    let cases: [(Batch, &str); 6] = [
        (Batch { obs: &obs[..15], actions: &actions, advantages: &adv, returns: &ret }, "obs: expected 16 numbers"),
        (Batch { obs: &obs, actions: &bad_actions, advantages: &adv, returns: &ret }, "actions[2]: must be 0 or 1"),
        (Batch { obs: &obs, actions: &actions, advantages: &adv[..3], returns: &ret }, "advantages: expected 4 numbers"),
        (Batch { obs: &obs, actions: &actions, advantages: &adv, returns: &nan }, "returns[1]: must be finite"),
        (Batch { obs: &[], actions: &[], advantages: &[], returns: &[] }, "at least one transition"),
        (Batch { obs: &obs, actions: &actions, advantages: &nan, returns: &ret }, "advantages[1]: must be finite"),
    ];
    for (batch, want) in cases {
        let err = t.update_from_batch(&batch).unwrap_err().to_string();
        assert!(err.contains(want), "expected «{want}» in «{err}»");
    }
    assert_eq!(t.network().weights_json(), before);
    assert_eq!(t.metrics().updates, 0);
    t.update().unwrap();
}

/// The network's weights with every number set to 3e38, finite in f32.
fn huge_weights(t: &Trainer) -> String {
    let mut w: serde_json::Value = serde_json::from_str(&t.network().weights_json()).unwrap();
    for entry in w.as_object_mut().unwrap().values_mut() {
        for x in entry["data"].as_array_mut().unwrap() {
            *x = 3e38.into();
        }
    }
    w.to_string()
}

#[test]
fn divergence_stops_training_keeps_the_weights_and_reset_recovers() {
    let mut t = Trainer::new(small(4)).unwrap();
    t.update().unwrap();
    // Weights this large overflow f32 in the first layer: the loss is not finite.
    t.load_weights_json(&huge_weights(&t)).unwrap();
    let before = t.network().weights_json();
    let err = t.update().unwrap_err().to_string();
    assert!(err.contains("diverged") && err.contains("update 2") && err.contains("reset"), "{err}");
    assert_eq!(t.network().weights_json(), before, "a diverged update must not step");
    // Training stays stopped, with the same message, until reset.
    assert_eq!(t.update().unwrap_err().to_string(), err);
    assert_eq!(t.train(100).unwrap_err().to_string(), err);
    t.reset().unwrap();
    assert!(t.update().is_ok());
}

#[test]
fn a_batch_that_makes_the_loss_infinite_is_refused_and_changes_nothing() {
    let mut t = Trainer::new(small(4)).unwrap();
    t.update().unwrap();
    let before = t.checkpoint_json();
    let (obs, actions, adv, _) = batch_of(4);
    // Returns this large square to infinity in f32: value_loss is not finite.
    let huge = vec![3e38f32; 4];
    let batch = Batch { obs: &obs, actions: &actions, advantages: &adv, returns: &huge };
    let err = t.update_from_batch(&batch).unwrap_err().to_string();
    assert!(err.contains("batch") && err.contains("returns") && err.contains("nothing was changed"), "{err}");
    assert_eq!(t.checkpoint_json(), before);
    assert!(t.update().is_ok(), "the trainer goes on");
}

#[test]
fn loading_weights_resets_the_optimiser() {
    let mut a = Trainer::new(small(6)).unwrap();
    a.train(400).unwrap();
    let json = a.network().weights_json();
    // b continues from a's weights with a fresh optimiser; c is a fresh trainer given the same weights.
    let mut b = Trainer::new(small(6)).unwrap();
    b.train(400).unwrap();
    b.load_weights_json(&json).unwrap();
    let mut c = Trainer::new(small(6)).unwrap();
    c.load_weights_json(&json).unwrap();
    let (obs, actions, adv, ret) = batch_of(8);
    let batch = Batch { obs: &obs, actions: &actions, advantages: &adv, returns: &ret };
    b.update_from_batch(&batch).unwrap();
    c.update_from_batch(&batch).unwrap();
    assert_eq!(b.network().weights_json(), c.network().weights_json());
}

#[test]
fn bad_configs_name_the_field() {
    let err = Config::from_json_str(r#"{"n_steps": 0}"#).unwrap_err().to_string();
    assert!(err.contains("n_steps"), "{err}");
    let err = Config::from_json_str(r#"{"entropy_cof": 0.1}"#).unwrap_err().to_string();
    assert!(err.contains("entropy_coef"), "{err}");
}
