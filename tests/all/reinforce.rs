//! REINFORCE and REINFORCE with baseline: Monte Carlo returns over whole
//! episodes, a critic left alone without a baseline, the batch limit, and
//! `pg_variance` against a computation of its own.
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use a2c_playground::a2c::config::{AdvantageKind, Config};
use a2c_playground::a2c::rollout::{RolloutBuffer, TRACE_WIDTH};
use a2c_playground::a2c::trainer::Trainer;
use a2c_playground::autodiff::Tape;
use a2c_playground::nn::{Role, OBS_DIM};

fn config(json: &str) -> Config {
    Config::from_json_str(json).unwrap()
}

#[test]
fn mc_returns_equal_a_hand_computation() {
    // Two episodes, of 3 and 2 steps, with γ = 0.5 (exact in f32).
    let mut buf = RolloutBuffer::new(0, 2);
    buf.episode_lengths = vec![3, 2];
    buf.rewards = vec![1.0, 1.0, 1.0, 2.0, 4.0];
    buf.values = vec![0.5, 0.25, 1.0, 3.0, 1.0];
    buf.next_values = vec![0.25, 1.0, 0.0, 1.0, 0.0];
    let n = buf.rewards.len();
    buf.deltas = vec![0.0; n];
    buf.advantages = vec![0.0; n];
    buf.returns = vec![0.0; n];
    // G = 1 + 0.5·(1 + 0.5·1) = 1.75, 1.5, 1; then 2 + 0.5·4 = 4, 4.
    let g = [1.75, 1.5, 1.0, 4.0, 4.0];
    buf.compute_mc(0.5, false);
    assert_eq!(buf.returns, g);
    assert_eq!(buf.advantages, g);
    buf.compute_mc(0.5, true);
    assert_eq!(buf.returns, g);
    assert_eq!(buf.advantages, [1.25, 1.25, 0.0, 1.0, 3.0]);
    // δ = r + γ·V(s_{t+1}) − V(s_t), V(s_{t+1}) = 0 at each end.
    assert_eq!(buf.deltas, [0.625, 1.25, 0.0, -0.5, 3.0]);
}

#[test]
fn an_update_takes_one_whole_episode_per_env() {
    let mut t = Trainer::new(config(r#"{"preset": "reinforce", "seed": 5}"#)).unwrap();
    for _ in 0..3 {
        let before = t.metrics().clone();
        t.update().unwrap();
        let u = t.last_update().unwrap();
        assert_eq!(u.n_steps(), None);
        let lengths = u.episode_lengths().unwrap().to_vec();
        assert_eq!(lengths.len(), 8);
        let total: usize = lengths.iter().sum();
        assert_eq!(u.rewards().len(), total);
        assert_eq!(t.metrics().global_step - before.global_step, total as u64);
        assert_eq!(t.metrics().episodes - before.episodes, 8);
        // Env 0's trace is its episode, ending on the step that ended it.
        let trace = t.env0_trace();
        assert_eq!(trace.len(), lengths[0] * TRACE_WIDTH);
        assert_ne!(trace[trace.len() - 1], 0.0);
        let done: Vec<f32> = u.terminated().iter().zip(u.truncated()).map(|(a, b)| a + b).collect();
        let mut end = 0;
        for len in lengths {
            end += len;
            assert_eq!(done[end - 1], 1.0);
            assert!(done[end - len..end - 1].iter().all(|&d| d == 0.0));
        }
    }
}

fn critic_weights(t: &Trainer) -> Vec<Vec<f32>> {
    let p = &t.network().params;
    p.ids().filter(|&id| t.network().role(id) == Role::Critic).map(|id| p.value(id).as_slice().to_vec()).collect()
}

#[test]
fn reinforce_leaves_the_critic_untouched() {
    for architecture in ["separate", "shared"] {
        let json = format!(r#"{{"preset": "reinforce", "architecture": "{architecture}", "hidden_dim": 16, "seed": 2}}"#);
        let mut t = Trainer::new(config(&json)).unwrap();
        let before = critic_weights(&t);
        assert!(!before.is_empty());
        for _ in 0..3 {
            t.update().unwrap();
        }
        assert_eq!(critic_weights(&t), before, "{architecture}");
        assert_eq!(t.last_update().unwrap().value_step_losses(), &[] as &[f32]);
        let mut baseline = Trainer::new(config(&json.replace("\"reinforce\"", "\"reinforce-baseline\""))).unwrap();
        baseline.update().unwrap();
        assert_ne!(critic_weights(&baseline), before, "{architecture}: mc_baseline trains the critic");
    }
}

#[test]
fn whole_episodes_must_fit_the_batch_limit() {
    let err = Config::from_json_str(r#"{"advantage": "mc", "n_envs": 40}"#).unwrap_err().to_string();
    assert!(err.contains("n_envs must be at most 32") && err.contains("40 × 500 = 20000"), "{err}");
    // n_steps does not apply: a rollout this long would not fit, a whole episode per env does.
    let c = config(r#"{"advantage": "mc_baseline", "n_envs": 32, "n_steps": 2048}"#);
    assert_eq!(c.advantage, AdvantageKind::McBaseline);
    let err = Config::from_json_str(r#"{"advantage": "reinforce"}"#).unwrap_err().to_string();
    assert!(err.contains(r#"advantage must be one of "gae", "mc", "mc_baseline", got "reinforce""#), "{err}");
}

#[test]
fn a_checkpoint_resumes_whole_episodes_and_old_ones_load_as_gae() {
    let mut t = Trainer::new(config(r#"{"preset": "reinforce-baseline", "seed": 3}"#)).unwrap();
    t.update().unwrap();
    let checkpoint = t.checkpoint_json();
    let mut resumed = Trainer::from_checkpoint_json(&checkpoint).unwrap();
    assert_eq!(resumed.config(), t.config());
    for _ in 0..3 {
        assert_eq!(resumed.update().unwrap().deterministic_part(), t.update().unwrap().deterministic_part());
    }
    assert_eq!(resumed.network().weights_json(), t.network().weights_json());
    // A checkpoint written before the key existed has no "advantage": it is GAE's.
    let gae = Trainer::new(config(r#"{"preset": "sb3", "seed": 3}"#)).unwrap();
    let mut old: serde_json::Value = serde_json::from_str(&gae.checkpoint_json()).unwrap();
    old["config"].as_object_mut().unwrap().remove("advantage").unwrap();
    let loaded = Trainer::from_checkpoint_json(&old.to_string()).unwrap();
    assert_eq!(loaded.config().advantage, AdvantageKind::Gae);
}

/// pg_variance recomputed: the gradient of −mean(log π(a|s)·Â) on each
/// quarter of the envs' samples, taken on the network before the update,
/// then the unbiased variance of the four, summed over every parameter.
fn recomputed_pg_variance(before: &Trainer, after: &Trainer) -> f64 {
    let u = after.last_update().unwrap();
    let n_envs = u.n_envs();
    let samples_of = |e: usize| -> Vec<usize> {
        match u.episode_lengths() {
            Some(lengths) => {
                let start: usize = lengths[..e].iter().sum();
                (start..start + lengths[e]).collect()
            }
            None => (0..u.n_steps().unwrap()).map(|t| t * n_envs + e).collect(),
        }
    };
    let mut net = before.network().clone();
    let mut tape = Tape::new();
    let (obs, actions, adv) = (u.obs(), u.actions(), u.normalized_advantages());
    let mut grads: Vec<Vec<f64>> = Vec::new();
    for k in 0..4 {
        let part: Vec<usize> = (k * n_envs / 4..(k + 1) * n_envs / 4).flat_map(samples_of).collect();
        let x: Vec<f32> = part.iter().flat_map(|&i| obs[i * OBS_DIM..(i + 1) * OBS_DIM].to_vec()).collect();
        let a: Vec<usize> = part.iter().map(|&i| actions[i] as usize).collect();
        let w: Vec<f32> = part.iter().map(|&i| adv[i]).collect();
        let mut g = tape.graph(&net.params);
        let x = g.input(OBS_DIM, part.len(), &x);
        let (logits, _) = net.record(&mut g, x);
        let log_probs = g.log_softmax(logits);
        let log_pi = g.gather(log_probs, &a);
        let w = g.input(1, part.len(), &w);
        let weighted = g.mul(log_pi, w);
        let mean = g.mean(weighted);
        let loss = g.scale(mean, -1.0);
        net.params.zero_grad();
        tape.backward(&mut net.params, loss);
        let ids: Vec<_> = net.params.ids().collect();
        grads.push(ids.into_iter().flat_map(|id| net.params.grad(id).as_slice().to_vec()).map(f64::from).collect());
    }
    let dim = grads[0].len();
    let mut total = 0.0;
    for j in 0..dim {
        let mean = (grads[0][j] + grads[1][j] + grads[2][j] + grads[3][j]) / 4.0;
        total += grads.iter().map(|g| (g[j] - mean).powi(2)).sum::<f64>();
    }
    total / 3.0
}

#[test]
fn pg_variance_is_the_spread_of_four_parts_gradients() {
    for json in [
        r#"{"preset": "reinforce", "seed": 1}"#,
        r#"{"preset": "reinforce-baseline", "seed": 1, "normalize_advantage": true}"#,
        r#"{"preset": "seed", "n_envs": 12, "seed": 1}"#,
    ] {
        let mut t = Trainer::new(config(json)).unwrap();
        for _ in 0..2 {
            let before = t.clone();
            let measured = t.update().unwrap().pg_variance.expect(json);
            let want = recomputed_pg_variance(&before, &t);
            assert!(measured > 0.0 && (measured - want).abs() <= 1e-9 * want, "{json}: {measured} vs {want}");
            // Measured every diagnostics_every updates: the first, then none for a while.
            t.update().unwrap();
            assert_eq!(t.metrics().pg_variance, None, "{json}");
            for _ in 2..t.config().diagnostics_every {
                t.update().unwrap();
            }
        }
    }
}

#[test]
fn pg_variance_needs_n_envs_a_multiple_of_four() {
    for n_envs in [1, 2, 6] {
        let mut t = Trainer::new(config(&format!(r#"{{"preset": "reinforce", "n_envs": {n_envs}}}"#))).unwrap();
        assert_eq!(t.update().unwrap().pg_variance, None, "n_envs {n_envs}");
    }
}
