//! The terms of the A2C loss, recorded on a tape. Each is the tape ops
//! PyTorch's expression performs, in its order, so every term and the total
//! come out with PyTorch's last bit.
use crate::autodiff::{Graph, Var};

/// L_π = −mean(log π(a|s)·Â), from log π of the actions taken (1 × B).
pub fn policy_loss(g: &mut Graph, log_pi: Var, advantages: Var) -> Var {
    let weighted = g.mul(log_pi, advantages);
    let mean = g.mean(weighted);
    g.scale(mean, -1.0)
}

/// mean((a − b)²)
pub fn mse(g: &mut Graph, a: Var, b: Var) -> Var {
    let err = g.sub(a, b);
    let sq = g.square(err);
    g.mean(sq)
}

/// H = mean over the batch of −Σ_a π·log π, from log π (one column per state).
pub fn entropy(g: &mut Graph, log_probs: Var) -> Var {
    let batch = g.value(log_probs).ncols();
    let probs = g.exp(log_probs);
    let plogp = g.mul(probs, log_probs);
    let sum = g.sum(plogp);
    g.scale(sum, -1.0 / batch as f32)
}

/// The total loss with the two parts a split update steps on.
#[derive(Clone, Copy)]
pub struct Total {
    /// L = L_π + c1·L_V − c2·H
    pub total: Var,
    /// L_π − c2·H
    pub policy_part: Var,
    /// c1·L_V
    pub value_part: Var,
}

/// L = L_π + c1·L_V − c2·H, summed as the tutorial writes it,
/// (L_π + c1·L_V) − c2·H.
pub fn total(g: &mut Graph, policy_loss: Var, value_loss: Var, entropy: Var, value_coef: f32, entropy_coef: f32) -> Total {
    let entropy_term = g.scale(entropy, -entropy_coef);
    let policy_part = g.add(policy_loss, entropy_term);
    let value_part = g.scale(value_loss, value_coef);
    let policy_and_value = g.add(policy_loss, value_part);
    let total = g.add(policy_and_value, entropy_term);
    Total { total, policy_part, value_part }
}
