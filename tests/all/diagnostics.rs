//! The diagnostics checked against computations of their own: the share of
//! clipped optimiser steps, each step's per-layer gradient norms, and
//! grad_cosine against finite differences of the two parts of the loss.
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use a2c_playground::a2c::config::Config;
use a2c_playground::a2c::metrics::{Metrics, CLIP_WINDOW};
use a2c_playground::a2c::trainer::{Batch, Trainer};
use serde_json::Value;

fn trainer(json: &str) -> Trainer {
    Trainer::new(Config::from_json_str(json).unwrap()).unwrap()
}

#[test]
fn every_step_clips_below_every_gradient_norm_and_none_above() {
    // critic_updates 3: four optimiser steps an update, each counted.
    let mut tiny = trainer(r#"{"preset": "sb3", "seed": 1, "max_grad_norm": 1e-9, "critic_updates": 3}"#);
    assert_eq!(tiny.metrics().grad_clip_fraction, None, "no step yet");
    let mut huge = trainer(r#"{"preset": "sb3", "seed": 1, "max_grad_norm": 1e6, "critic_updates": 3}"#);
    for _ in 0..30 {
        assert_eq!(tiny.update().unwrap().grad_clip_fraction, Some(1.0));
        assert_eq!(huge.update().unwrap().grad_clip_fraction, Some(0.0));
    }
}

/// With critic_updates 1 an update is one step, and `grad_norm` is its norm
/// before clipping: the window can be followed update by update. This run's
/// norms start between 2 and 8 and fall below 3 after some 150 updates, so a
/// threshold of 3 clips some steps and not others.
#[test]
fn the_fraction_counts_the_last_100_steps() {
    let max_grad_norm = 3.0;
    let mut t = trainer(&format!(r#"{{"preset": "fast", "seed": 3, "max_grad_norm": {max_grad_norm}}}"#));
    let mut clipped = Vec::new();
    let mut fractions = Vec::new();
    for _ in 0..250 {
        let m = t.update().unwrap();
        clipped.push(m.grad_norm as f64 > max_grad_norm);
        let window = &clipped[clipped.len().saturating_sub(CLIP_WINDOW)..];
        let want = window.iter().filter(|&&c| c).count() as f64 / window.len() as f64;
        assert_eq!(m.grad_clip_fraction, Some(want), "update {}", clipped.len());
        fractions.push(want);
    }
    // The run has both kinds of step, and the window forgets: its fraction
    // at the end is not that of the whole run.
    let all = clipped.iter().filter(|&&c| c).count() as f64 / clipped.len() as f64;
    assert!(0.0 < all && all < 1.0, "{all}");
    assert_ne!(fractions.last().copied(), Some(all));
}

#[test]
fn a_refused_batch_counts_no_step() {
    let mut t = trainer(r#"{"preset": "sb3", "seed": 2, "max_grad_norm": 1e6}"#);
    t.update().unwrap();
    let huge = [1e30_f32; 4];
    let refused = Batch { obs: &huge, actions: &[0], advantages: &[1e30], returns: &[1e30] };
    assert!(t.update_from_batch(&refused).is_err());
    assert_eq!(t.metrics().grad_clip_fraction, Some(0.0));
}

fn norms(layers: &[(String, f32)], prefix: &str) -> Vec<f32> {
    layers.iter().filter(|(n, _)| n.starts_with(prefix)).map(|&(_, g)| g).collect()
}

#[test]
fn both_steps_report_their_layer_norms() {
    // Separate networks: the value step reaches only the critic's layers, the
    // policy step only the actor's.
    let mut t = trainer(r#"{"preset": "sb3", "seed": 5, "critic_updates": 3}"#);
    let m = t.update().unwrap().clone();
    let names = |layers: &[(String, f32)]| layers.iter().map(|(n, _)| n.clone()).collect::<Vec<_>>();
    assert_eq!(names(&m.layer_grad_norms), ["actor.0", "actor.2", "actor.4", "critic.0", "critic.2", "critic.4"]);
    assert_eq!(names(&m.value_layer_grad_norms), names(&m.layer_grad_norms), "the same layers in the same order");
    assert!(norms(&m.layer_grad_norms, "actor").iter().all(|&g| g > 0.0), "{m:?}");
    assert!(norms(&m.layer_grad_norms, "critic").iter().all(|&g| g == 0.0));
    assert!(norms(&m.value_layer_grad_norms, "critic").iter().all(|&g| g > 0.0));
    assert!(norms(&m.value_layer_grad_norms, "actor").iter().all(|&g| g == 0.0));
    // A shared trunk gets both parts' gradients, each step's its own.
    let mut shared = trainer(r#"{"preset": "seed", "hidden_dim": 16, "critic_updates": 2}"#);
    let m = shared.update().unwrap().clone();
    let (policy, value) = (norms(&m.layer_grad_norms, "shared"), norms(&m.value_layer_grad_norms, "shared"));
    assert!(policy.iter().chain(&value).all(|&g| g > 0.0));
    assert_ne!(policy, value);
    assert_eq!(norms(&m.layer_grad_norms, "critic_head"), [0.0]);
    assert_eq!(norms(&m.value_layer_grad_norms, "actor_head"), [0.0]);
    // One step on the whole loss: its norms, and no value step.
    let mut one = trainer(r#"{"preset": "sb3", "seed": 5}"#);
    let m: Metrics = one.update().unwrap().clone();
    assert!(m.layer_grad_norms.iter().all(|&(_, g)| g > 0.0));
    assert!(m.value_layer_grad_norms.is_empty());
    assert_eq!(m.to_json()["value_layer_grad_norms"], serde_json::json!({}));
}

/// The shared network of hidden width `h` (tanh), as f64 weights read from
/// its PyTorch-shaped JSON: shared.0 (h×4), shared.2 (h×h), actor_head
/// (2×h), critic_head (1×h), each weight row-major followed by its bias.
struct TinyNet {
    h: usize,
    /// Every parameter in the JSON's order; the shared trunk's come first.
    theta: Vec<f64>,
    /// How many of `theta` are the shared trunk's.
    n_shared: usize,
}

impl TinyNet {
    fn read(weights_json: &str, h: usize) -> TinyNet {
        let v: Value = serde_json::from_str(weights_json).unwrap();
        let order = ["shared.0.weight", "shared.0.bias", "shared.2.weight", "shared.2.bias", "actor_head.weight", "actor_head.bias", "critic_head.weight", "critic_head.bias"];
        assert_eq!(v.as_object().unwrap().len(), order.len());
        let theta: Vec<f64> = order.iter().flat_map(|k| v[k]["data"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap())).collect();
        let n_shared = 4 * h + h + h * h + h;
        assert_eq!(theta.len(), n_shared + 2 * h + 2 + h + 1);
        TinyNet { h, theta, n_shared }
    }

    /// `act(W·x + b)` with the weight and bias at `theta[at..]`; returns the output and the next offset.
    fn layer(theta: &[f64], at: usize, x: &[f64], out: usize, act: fn(f64) -> f64) -> (Vec<f64>, usize) {
        let n = x.len();
        let y = (0..out)
            .map(|r| act((0..n).map(|c| theta[at + r * n + c] * x[c]).sum::<f64>() + theta[at + out * n + r]))
            .collect();
        (y, at + out * n + out)
    }

    /// The two parts of the loss at parameters `theta`, as the tutorial
    /// writes them: (L_π − c2·H, c1·L_V), with L_π = −mean(log π(a|s)·A),
    /// H = mean(−Σ π log π), L_V = mean((V − R)²).
    fn parts(&self, theta: &[f64], batch: &Batch, c1: f64, c2: f64) -> (f64, f64) {
        let (h, b) = (self.h, batch.actions.len());
        let (mut pg, mut entropy, mut mse) = (0.0, 0.0, 0.0);
        for j in 0..b {
            let s: Vec<f64> = batch.obs[4 * j..4 * j + 4].iter().map(|&x| x as f64).collect();
            let (z1, at) = Self::layer(theta, 0, &s, h, f64::tanh);
            let (z2, at) = Self::layer(theta, at, &z1, h, f64::tanh);
            let (logits, at) = Self::layer(theta, at, &z2, 2, |x| x);
            let (v, _) = Self::layer(theta, at, &z2, 1, |x| x);
            let top = logits[0].max(logits[1]);
            let log_z = top + ((logits[0] - top).exp() + (logits[1] - top).exp()).ln();
            let log_pi = [logits[0] - log_z, logits[1] - log_z];
            pg += log_pi[batch.actions[j]] * batch.advantages[j] as f64;
            entropy -= log_pi.iter().map(|lp| lp.exp() * lp).sum::<f64>();
            mse += (v[0] - batch.returns[j] as f64).powi(2);
        }
        let n = b as f64;
        (-pg / n - c2 * entropy / n, c1 * mse / n)
    }

    /// The cosine between the gradients of the two parts over the shared
    /// trunk's parameters, each gradient by central differences.
    fn fd_cosine(&self, batch: &Batch, c1: f64, c2: f64) -> f64 {
        // Step 1e-5 on weights of order 0.1–1: the truncation error, O(step²)
        // relative, and the rounding error, O(1e-16 / step), are both far
        // below the tolerance the test allows.
        let step = 1e-5;
        let mut grads = [Vec::new(), Vec::new()];
        for i in 0..self.n_shared {
            let mut theta = self.theta.clone();
            theta[i] += step;
            let plus = self.parts(&theta, batch, c1, c2);
            theta[i] -= 2.0 * step;
            let minus = self.parts(&theta, batch, c1, c2);
            grads[0].push((plus.0 - minus.0) / (2.0 * step));
            grads[1].push((plus.1 - minus.1) / (2.0 * step));
        }
        let dot: f64 = grads[0].iter().zip(&grads[1]).map(|(a, b)| a * b).sum();
        let norm = |g: &[f64]| g.iter().map(|x| x * x).sum::<f64>().sqrt();
        dot / (norm(&grads[0]) * norm(&grads[1]))
    }
}

/// A batch of `b` varied states; `shift` gives another batch of the same size.
fn batch_data(b: usize, shift: usize) -> (Vec<f32>, Vec<usize>, Vec<f32>, Vec<f32>) {
    let obs = (0..4 * b).map(|i| (((i + shift) * 7 % 11) as f32 - 5.0) * 0.15).collect();
    let actions = (0..b).map(|j| (j + shift / 2) % 2).collect();
    let advantages = (0..b).map(|j| ((j * 3 + shift) % 5) as f32 - 2.0).collect();
    let returns = (0..b).map(|j| 1.0 + ((j + shift) % 4) as f32).collect();
    (obs, actions, advantages, returns)
}

#[test]
fn grad_cosine_matches_finite_differences_of_the_two_loss_parts() {
    let h = 4;
    let config = format!(
        r#"{{"preset": "seed", "hidden_dim": {h}, "activation": "tanh", "normalize_advantage": false, "value_coef": 0.5, "entropy_coef": 0.2, "seed": 9}}"#
    );
    let (c1, c2) = (0.5, 0.2_f32 as f64);
    let data = [batch_data(6, 0), batch_data(6, 3)];
    let batches: Vec<Batch> = data.iter().map(|(o, a, adv, r)| Batch { obs: o, actions: a, advantages: adv, returns: r }).collect();
    // The trainer measures grad_cosine on its first update, at the weights it starts from.
    let trainer_cosine = |batch: &Batch| trainer(&config).update_from_batch(batch).unwrap().grad_cosine.unwrap();
    let net = TinyNet::read(&trainer(&config).network().weights_json(), h);
    let fd: Vec<f64> = batches.iter().map(|b| net.fd_cosine(b, c1, c2)).collect();
    let measured: Vec<f64> = batches.iter().map(trainer_cosine).collect();
    // The trainer computes in f32 (unit roundoff 6e-8); through the dozen
    // operations of this net its gradients carry relative errors of a few
    // 1e-7 at most, and their cosine an error no larger (here it is under
    // 1e-8). 1e-6 leaves a margin for that, but not for a wrong part of the
    // loss, a wrong set of parameters or a missing term: leaving out the
    // entropy bonus alone moves these cosines by more than 1e-4.
    let tolerance = 1e-6;
    for (m, f) in measured.iter().zip(&fd) {
        assert!((m - f).abs() < tolerance, "trainer {m} vs finite differences {f}");
    }
    // The comparison can fail: the two batches' cosines are far apart, so the
    // finite differences of one batch do not match the trainer on the other.
    assert!((measured[0] - fd[1]).abs() > 100.0 * tolerance, "{measured:?} vs {fd:?}");
}

/// The norm of a step's whole gradient from its per-layer norms.
fn total_norm(layers: &[(String, f32)]) -> f64 {
    layers.iter().map(|&(_, g)| g as f64 * g as f64).sum::<f64>().sqrt()
}

#[test]
fn each_of_the_k_plus_1_steps_counts() {
    // Separate networks at the start: the value steps' gradients of c1·L_V
    // (returns of several, V near 0) are far larger than the policy step's
    // (here about 18 times). Their geometric mean, a factor of 3 or more
    // from each, clips the 3 value steps but not the policy step, so the
    // first update counts 3 clipped steps of 4.
    let probe = trainer(r#"{"preset": "sb3", "seed": 7, "critic_updates": 3, "max_grad_norm": 1e6}"#).update().unwrap().clone();
    let (policy, value) = (probe.grad_norm as f64, total_norm(&probe.value_layer_grad_norms));
    assert!(value > 10.0 * policy, "the value step's norm {value} is not far above the policy step's {policy}");
    let between = (policy * value).sqrt();
    let mut t = trainer(&format!(r#"{{"preset": "sb3", "seed": 7, "critic_updates": 3, "max_grad_norm": {between}}}"#));
    assert_eq!(t.update().unwrap().grad_clip_fraction, Some(0.75));
}
