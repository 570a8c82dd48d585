//! What an update measures beside its losses, to tell the failure modes
//! apart: how much of the returns the critic explains, whether the actor and
//! critic pull the shared layers the same way, each layer's gradient, and
//! how far a step moves the policy.
use super::batch::Batch;
use crate::a2c::loss;
use crate::a2c::metrics::layer_of;
use crate::a2c::rollout::RolloutBuffer;
use crate::autodiff::{Matrix, ParamId, Params, Tape, Var};
use crate::math::exp_f32;
use crate::nn::{ActorCritic, Role, OBS_DIM};
use crate::optim::sum_of_squares;

/// How many parts `pg_variance` splits a batch into.
const PG_PARTS: usize = 4;

/// The cosine, over the shared parameters, between the gradients of the
/// policy part (L_π − c2·H) and of the value part (c1·L_V) of the loss
/// recorded on `tape`: two extra backward passes.
pub(super) fn grad_cosine(tape: &mut Tape, net: &mut ActorCritic, policy_part: Var, value_part: Var) -> Option<f64> {
    let shared: Vec<ParamId> = net.params.ids().filter(|&id| net.role(id) == Role::Shared).collect();
    let mut flat = [Vec::new(), Vec::new()];
    for (loss, out) in [policy_part, value_part].into_iter().zip(flat.iter_mut()) {
        net.params.zero_grad();
        tape.backward(&mut net.params, loss);
        for &id in &shared {
            out.extend_from_slice(net.params.grad(id).as_slice());
        }
    }
    // Each sum runs in order from -0.0, as `Iterator::sum` does; the three in
    // one loop, so that their chains of dependent adds overlap.
    let (mut dot, mut sq0, mut sq1) = (-0.0f64, -0.0f64, -0.0f64);
    for (&a, &b) in flat[0].iter().zip(&flat[1]) {
        let (a, b) = (a as f64, b as f64);
        dot += a * b;
        sq0 += a * a;
        sq1 += b * b;
    }
    let denom = sq0.sqrt() * sq1.sqrt();
    (denom > 0.0).then(|| dot / denom)
}

/// How far a step moved the policy: the mean over the batch of
/// KL(π_before ‖ π_after) = Σ_a π_before(a|s)·(log π_before(a|s) − log π_after(a|s)),
/// with π_after the policy `net` holds now; `log_before` holds
/// log π_before(·|s) of the batch's observations `obs`, as the loss recorded
/// it. One forward pass of the policy; the sum runs in f64, in sample order.
pub(super) fn approx_kl(tape: &mut Tape, net: &ActorCritic, obs: &[f32], log_before: &[f32]) -> f64 {
    let b = obs.len() / OBS_DIM;
    let mut g = tape.graph(&net.params);
    let x = g.input(OBS_DIM, b, obs);
    let logits = net.record_policy(&mut g, x);
    let log_after = g.log_softmax(logits);
    let log_after = g.value(log_after).as_slice();
    let kl = log_before.iter().zip(log_after).fold(-0.0f64, |s, (&p, &q)| s + exp_f32(p) as f64 * (p as f64 - q as f64));
    kl / b as f64
}

/// The L2 norm of each layer's gradient (its weight and bias together), in layer order.
pub(super) fn layer_grad_norms(params: &Params) -> Vec<(String, f32)> {
    let mut layers: Vec<(String, f64)> = Vec::new();
    for id in params.ids() {
        let name = params.name(id);
        let layer = layer_of(name);
        // In the clipping norm's eight lanes: a single running sum was a chain
        // of dependent adds, a tenth of an update on the 256-wide presets.
        let sq = sum_of_squares(params.grad(id).as_slice());
        match layers.last_mut() {
            Some((l, s)) if l == layer => *s += sq,
            _ => layers.push((layer.to_string(), sq)),
        }
    }
    layers.into_iter().map(|(l, s)| (l, s.sqrt() as f32)).collect()
}

/// The samples of each of [`PG_PARTS`] equal parts of the buffer's batch,
/// split by env: part k holds envs k·n_envs/4 to (k+1)·n_envs/4 − 1, all their
/// steps (in the mc modes, their whole episodes). None unless n_envs is a
/// multiple of 4: the parts would not be equal.
pub(super) fn pg_parts(buf: &RolloutBuffer) -> Option<Vec<Vec<usize>>> {
    let per_part = buf.n_envs / PG_PARTS;
    if per_part == 0 || !buf.n_envs.is_multiple_of(PG_PARTS) {
        return None;
    }
    let part = |k: usize| (k * per_part..(k + 1) * per_part).flat_map(|e| buf.env_samples(e)).collect();
    Some((0..PG_PARTS).map(part).collect())
}

/// The spread of the policy gradient estimate: g_k, the gradient of
/// L_π = −mean(log π(a|s)·Â) over part k's samples alone (Â as the update
/// uses them), over every parameter; then (1/(K − 1))·Σ_k ‖g_k − ḡ‖², the
/// unbiased variance of the K estimates summed over the parameters. K backward
/// passes on the parts, which together are one batch.
/// The network's dense outputs on the batch (see `RolloutBuffer::forward`),
/// when given, spare the parts their forward passes: a part's are their columns.
pub(super) fn pg_variance(
    tape: &mut Tape,
    net: &mut ActorCritic,
    forward: &[Matrix],
    batch: &Batch,
    advantages: &[f32],
    parts: &[Vec<usize>],
) -> f64 {
    let mut grads: Vec<Vec<f32>> = Vec::with_capacity(parts.len());
    for samples in parts {
        let obs: Vec<f32> = samples.iter().flat_map(|&i| batch.obs[i * OBS_DIM..(i + 1) * OBS_DIM].iter().copied()).collect();
        let actions: Vec<usize> = samples.iter().map(|&i| batch.actions[i]).collect();
        let adv: Vec<f32> = samples.iter().map(|&i| advantages[i]).collect();
        let part_forward: Vec<Matrix> = forward.iter().map(|all| all.select_columns(samples)).collect();
        let mut g = tape.graph_with_dense_outputs(&net.params, &part_forward);
        let x = g.input(OBS_DIM, samples.len(), &obs);
        let (logits, _) = net.record(&mut g, x);
        let log_probs = g.log_softmax(logits);
        let log_pi = g.gather(log_probs, &actions);
        let adv = g.input(1, samples.len(), &adv);
        let policy_loss = loss::policy_loss(&mut g, log_pi, adv);
        net.params.zero_grad();
        tape.backward(&mut net.params, policy_loss);
        let mut flat = Vec::with_capacity(grads.first().map_or(0, Vec::len));
        for id in net.params.ids() {
            flat.extend_from_slice(net.params.grad(id).as_slice());
        }
        grads.push(flat);
    }
    spread(&grads)
}

/// (1/(K − 1))·Σ_k ‖g_k − ḡ‖² of K ≥ 2 vectors of one length, in f64.
fn spread(grads: &[Vec<f32>]) -> f64 {
    let k = grads.len() as f64;
    // Each sum runs in order from -0.0, as `Iterator::sum` does: ḡ_j over k,
    // each ‖g_k − ḡ‖² over j (the K of them in one loop, so that their chains
    // of dependent adds overlap), then their sum over k.
    let mut sq = vec![-0.0f64; grads.len()];
    for j in 0..grads[0].len() {
        let mean = grads.iter().fold(-0.0f64, |s, g| s + g[j] as f64) / k;
        for (sq, g) in sq.iter_mut().zip(grads) {
            let d = g[j] as f64 - mean;
            *sq += d * d;
        }
    }
    sq.iter().sum::<f64>() / (k - 1.0)
}
