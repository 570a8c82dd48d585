//! The categorical distribution over actions, from log-probabilities
//! (a log-softmax of logits), so it stays finite for large logits.
use crate::math;
use crate::rng::Rng;

/// Samples an index by inverting the cumulative distribution at one uniform draw.
pub fn sample(log_probs: &[f32], rng: &mut Rng) -> usize {
    let u = rng.uniform_f32();
    let mut cumulative = 0.0f32;
    for (i, &lp) in log_probs.iter().enumerate() {
        cumulative += math::exp_f32(lp);
        if u < cumulative {
            return i;
        }
    }
    // Rounding can leave the total a hair below 1: the last action takes the rest.
    log_probs.len() - 1
}
