//! `Trainer::last_update`: what it reports is what the update computed, and
//! recomputing GAE and the loss from its columns gives the same numbers.
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use a2c_playground::a2c::config::Config;
use a2c_playground::a2c::trainer::{Batch, LastUpdate, Trainer};

fn trainer(json: &str) -> Trainer {
    Trainer::new(Config::from_json_str(json).unwrap()).unwrap()
}

fn close(got: f64, want: f64, what: &str) {
    assert!((got - want).abs() <= 1e-5 * want.abs().max(1.0), "{what}: got {got}, want {want}");
}

/// δ_t, GAE per env, the returns, the normalisation and the three losses,
/// in f64 from the reported columns, against the reported numbers.
fn recompute(u: &LastUpdate, c: &Config, entropy_coef: f64) {
    let (n_envs, n) = (u.n_envs(), u.n_envs() * u.n_steps().unwrap());
    let (r, v, nv) = (u.rewards(), u.values(), u.next_values());
    let (term, trunc) = (u.terminated(), u.truncated());
    let mut adv = vec![0.0; n];
    for i in (0..n).rev() {
        let no_bootstrap = term[i] == 1.0 || (trunc[i] == 1.0 && !c.bootstrap_truncated);
        let delta = r[i] as f64 + if no_bootstrap { 0.0 } else { c.gamma * nv[i] as f64 } - v[i] as f64;
        close(u.deltas()[i] as f64, delta, &format!("deltas[{i}]"));
        let done = term[i] == 1.0 || trunc[i] == 1.0;
        let next = if done || i + n_envs >= n { 0.0 } else { adv[i + n_envs] };
        adv[i] = delta + c.gamma * c.gae_lambda * next;
        close(u.advantages()[i] as f64, adv[i], &format!("advantages[{i}]"));
        close(u.returns()[i] as f64, adv[i] + v[i] as f64, &format!("returns[{i}]"));
    }
    let a: Vec<f64> = u.advantages().iter().map(|&a| a as f64).collect();
    let mean = a.iter().sum::<f64>() / n as f64;
    let std = (a.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt();
    for i in 0..n {
        let want = if c.normalize_advantage { (a[i] - mean) / (std + 1e-8) } else { a[i] };
        close(u.normalized_advantages()[i] as f64, want, &format!("normalized_advantages[{i}]"));
    }
    let mean_of = |f: &dyn Fn(usize) -> f64| (0..n).map(f).sum::<f64>() / n as f64;
    let lp = u.log_probs();
    let policy_loss = -mean_of(&|i| u.normalized_advantages()[i] as f64 * lp[i] as f64);
    let value_loss = mean_of(&|i| (v[i] as f64 - u.returns()[i] as f64).powi(2));
    let entropy = mean_of(&|i| u.entropies()[i] as f64);
    let [pl, vl, h, total, value_term, entropy_term, grad_norm, clip_coef] = u.losses().map(f64::from);
    close(pl, policy_loss, "policy_loss");
    close(vl, value_loss, "value_loss");
    close(h, entropy, "entropy");
    close(value_term, c.value_coef * value_loss, "value_term");
    close(entropy_term, -entropy_coef * entropy, "entropy_term");
    close(total, policy_loss + c.value_coef * value_loss - entropy_coef * entropy, "total_loss");
    close(clip_coef, (c.max_grad_norm / (grad_norm + 1e-6)).min(1.0), "clip_coef");
}

/// Updates, recomputing every batch, until batches with a termination and
/// with a time-out have both been checked.
fn check_until_both(json: &str, max_steps: u64) {
    let mut t = trainer(json);
    let (mut terminated, mut truncated) = (false, false);
    while !(terminated && truncated) {
        assert!(t.metrics().global_step < max_steps, "{json}: no time-out and termination within {max_steps} steps");
        t.update().unwrap();
        let c = t.config().clone();
        let u = t.last_update().unwrap();
        recompute(&u, &c, t.metrics().entropy_coef);
        terminated |= u.terminated().contains(&1.0);
        truncated |= u.truncated().contains(&1.0);
    }
}

#[test]
fn gae_and_the_losses_recompute_from_the_reported_columns() {
    check_until_both(r#"{"preset": "fast", "seed": 1}"#, 200_000);
    check_until_both(r#"{"preset": "fast", "seed": 2, "bootstrap_truncated": false}"#, 200_000);
}

#[test]
fn the_record_is_what_the_update_used() {
    let mut t = trainer(r#"{"preset": "sb3", "seed": 5}"#);
    assert!(t.last_update().is_none());
    let m = t.update().unwrap().clone();
    let u = t.last_update().unwrap();
    let [pl, vl, h, total, ..] = u.losses();
    assert_eq!((pl, vl, h, total), (m.policy_loss, m.value_loss, m.entropy, m.total_loss));
    assert_eq!(u.losses()[6], m.grad_norm);
    // Without a done step, V(s_{t+1}) is the next step's V(s_t).
    let n_envs = u.n_envs();
    for i in 0..u.values().len() - n_envs {
        if u.terminated()[i] == 0.0 && u.truncated()[i] == 0.0 {
            assert_eq!(u.next_values()[i], u.values()[i + n_envs], "next_values[{i}]");
        }
    }
    assert!(u.value_step_losses().is_empty());
    assert!(u.entropies().iter().all(|&h| (0.0..=std::f32::consts::LN_2 + 1e-6).contains(&h)));
    let obs = u.obs()[..4].to_vec();
    t.update_from_batch(&Batch { obs: &obs, actions: &[1], advantages: &[1.0], returns: &[0.5] }).unwrap();
    assert!(t.last_update().is_none());
    t.update().unwrap();
    assert!(t.last_update().is_some());
    t.reset().unwrap();
    assert!(t.last_update().is_none());
}

#[test]
fn several_critic_steps_report_each_value_loss() {
    let mut t = trainer(r#"{"preset": "critic-too-slow-fixed", "seed": 3}"#);
    t.update().unwrap();
    let u = t.last_update().unwrap();
    let steps = u.value_step_losses();
    assert_eq!(steps.len(), 5);
    // The first is the loss at the rollout's parameters; each step brings it down on this batch.
    assert_eq!(steps[0], u.losses()[1]);
    assert!(steps.windows(2).all(|w| w[1] < w[0]), "{steps:?}");
}
