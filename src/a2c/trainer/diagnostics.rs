//! What an update measures beside its losses, to tell the failure modes
//! apart: how much of the returns the critic explains, whether the actor and
//! critic pull the shared layers the same way, and each layer's gradient.
use crate::a2c::metrics::layer_of;
use crate::autodiff::{ParamId, Params, Tape, Var};
use crate::nn::{ActorCritic, Role};
use crate::optim::sum_of_squares;

/// 1 − Var(R − V)/Var(R), in f64; none when Var(R) is 0.
pub(super) fn explained_variance(returns: &[f32], values: &[f32]) -> Option<f64> {
    let var = |xs: &mut dyn Iterator<Item = f64>| {
        let xs: Vec<f64> = xs.collect();
        let mean = xs.iter().sum::<f64>() / xs.len() as f64;
        xs.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / xs.len() as f64
    };
    let var_r = var(&mut returns.iter().map(|&r| r as f64));
    let var_err = var(&mut returns.iter().zip(values).map(|(&r, &v)| r as f64 - v as f64));
    (var_r > 0.0).then(|| 1.0 - var_err / var_r)
}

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
            out.extend(net.params.grad(id).as_slice().iter().map(|&g| g as f64));
        }
    }
    let dot: f64 = flat[0].iter().zip(&flat[1]).map(|(a, b)| a * b).sum();
    let norm = |v: &[f64]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
    let denom = norm(&flat[0]) * norm(&flat[1]);
    (denom > 0.0).then(|| dot / denom)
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
