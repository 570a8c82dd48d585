//! Gradient clipping, Adam and RMSprop with PyTorch's semantics, step for step.
//!
//! Hyperparameters arrive as `f64`, as PyTorch's Python floats do, and are
//! rounded to `f32` at exactly the points where PyTorch rounds them: a scalar
//! handed to a tensor op is rounded on its own (`mul_(beta2)`, `add_(eps)`),
//! while scalar arithmetic done in Python first (`1 - beta2`, `lr / bias_correction1`)
//! is done in `f64` and rounded once. Rounding `1 - 0.999` in `f32` instead
//! would already differ from PyTorch in the last bit.
//!
//! The element loops are plain passes over contiguous slices with the operands
//! in PyTorch's order and no fused multiply-add, so every target gives the
//! same bits. (PyTorch's own vectorised `lerp` fuses; that differs from its
//! scalar path, and from ours, by at most an ulp of the first moment.)
//! `sqrt` is std's: IEEE 754 makes it correctly rounded on every target, and
//! it compiles to one instruction, where libm's is a software routine in wasm.
use crate::autodiff::kernels::widest;
use crate::autodiff::lanes::Lanes;
use crate::autodiff::{ParamId, Params};
use crate::error::Result;
use crate::snapshot::{Reader, Snapshot, Writer};

/// PyTorch's default Adam betas.
const ADAM_BETA1: f64 = 0.9;
const ADAM_BETA2: f64 = 0.999;

/// Partial sums of the gradient norm: eight fixed lanes let the compiler use
/// SIMD without reordering any sum, so the result is the same on every target.
const NORM_LANES: usize = 8;

/// `torch.nn.utils.clip_grad_norm_` over the listed parameters' gradients.
///
/// Returns the total L2 norm before clipping. When it exceeds `max_norm`,
/// every listed gradient is multiplied by `max_norm / (norm + 1e-6)`.
/// A non-finite norm is returned with the gradients untouched, so the caller
/// can stop on divergence with the gradients still inspectable.
///
/// The sum of squares runs in `f64`: each square of an `f32` is exact there and
/// the sum loses nothing measurable, so the norm is the correctly rounded one
/// whatever order PyTorch's reduction uses (an `f32` running sum over 70,000
/// weights drifts by ~1e-4 relative), and it cannot overflow.
pub fn clip_grad_norm(params: &mut Params, ids: &[ParamId], max_norm: f64) -> f32 {
    let sum_sq: f64 = ids
        .iter()
        .map(|&id| sum_of_squares(params.grad(id).as_slice()))
        .sum();
    let total_norm = sum_sq.sqrt() as f32;
    if !total_norm.is_finite() {
        return total_norm;
    }
    let clip_coef = clip_coef(total_norm, max_norm);
    if clip_coef < 1.0 {
        for &id in ids {
            for g in params.grad_mut(id).as_mut_slice() {
                *g *= clip_coef;
            }
        }
    }
    total_norm
}

/// The factor [`clip_grad_norm`] multiplies the gradients by for a total
/// norm of `total_norm`: below 1 when clipping, else 1.
pub fn clip_coef(total_norm: f32, max_norm: f64) -> f32 {
    // torch: clip_coef = max_norm / (total_norm + 1e-6), and `float / tensor`
    // is evaluated as `tensor.reciprocal() * float`, all in f32.
    let coef = (1.0 / (total_norm + 1e-6_f32)) * max_norm as f32;
    coef.min(1.0)
}

widest! {
    /// Σ x², in eight interleaved lanes (lane i takes elements i, i+8, ...)
    /// that are then added in lane order; the lanes fix the order, so the
    /// vector width changes no bit.
    pub(crate) fn sum_of_squares(xs: &[f32]) -> f64 => sum_of_squares_generic
}

#[inline(always)]
fn sum_of_squares_generic<V: Lanes>(xs: &[f32]) -> f64 {
    let mut lanes = [0.0_f64; NORM_LANES];
    let mut chunks = xs.chunks_exact(NORM_LANES);
    for chunk in &mut chunks {
        for (lane, &x) in lanes.iter_mut().zip(chunk) {
            let x = x as f64;
            *lane += x * x;
        }
    }
    for (lane, &x) in lanes.iter_mut().zip(chunks.remainder()) {
        let x = x as f64;
        *lane += x * x;
    }
    lanes.iter().sum()
}

/// Adam or RMSprop, with state for every parameter of one [`Params`] store.
#[derive(Clone, Debug)]
pub enum Optimizer {
    Adam(Adam),
    RmsProp(RmsProp),
}

/// `torch.optim.Adam` with its defaults (betas 0.9 and 0.999, bias correction,
/// no weight decay, no amsgrad) and a configurable `eps`.
#[derive(Clone, Debug)]
pub struct Adam {
    eps: f64,
    state: Vec<AdamState>,
}

#[derive(Clone, Debug)]
struct AdamState {
    /// PyTorch keeps `step` per parameter; parameters stepped a different
    /// number of times get different bias corrections.
    step: u64,
    /// beta1^step and beta2^step as running products: exact at steps 1 and 2,
    /// within `step` f64 ulps after (invisible once rounded to f32), and free
    /// of a `pow` whose last bit differs between libms.
    beta1_power: f64,
    beta2_power: f64,
    exp_avg: Vec<f32>,
    exp_avg_sq: Vec<f32>,
}

/// `torch.optim.RMSprop` without momentum, not centred, no weight decay.
#[derive(Clone, Debug)]
pub struct RmsProp {
    alpha: f64,
    eps: f64,
    state: Vec<RmsPropState>,
}

#[derive(Clone, Debug)]
struct RmsPropState {
    step: u64,
    square_avg: Vec<f32>,
}

impl Optimizer {
    /// Adam for every parameter of `params`, state allocated once here.
    pub fn adam(params: &Params, eps: f64) -> Self {
        let state = params
            .ids()
            .map(|id| {
                let n = params.value(id).len();
                AdamState {
                    step: 0,
                    beta1_power: 1.0,
                    beta2_power: 1.0,
                    exp_avg: vec![0.0; n],
                    exp_avg_sq: vec![0.0; n],
                }
            })
            .collect();
        Optimizer::Adam(Adam { eps, state })
    }

    /// RMSprop with smoothing constant `alpha` for every parameter of `params`.
    pub fn rmsprop(params: &Params, alpha: f64, eps: f64) -> Self {
        let state = params
            .ids()
            .map(|id| RmsPropState {
                step: 0,
                square_avg: vec![0.0; params.value(id).len()],
            })
            .collect();
        Optimizer::RmsProp(RmsProp { alpha, eps, state })
    }

    /// One optimiser step of the listed parameters, each at its own learning
    /// rate; parameters not listed keep their values and their state.
    ///
    /// `params` must be the store (or a clone of it) the optimiser was made for.
    pub fn step(&mut self, params: &mut Params, groups: &[(ParamId, f64)]) {
        match self {
            Optimizer::Adam(adam) => {
                for &(id, lr) in groups {
                    let (value, grad) = params.value_and_grad_mut(id);
                    adam.step_one(id, value.as_mut_slice(), grad.as_slice(), lr);
                }
            }
            Optimizer::RmsProp(rms) => {
                for &(id, lr) in groups {
                    let (value, grad) = params.value_and_grad_mut(id);
                    rms.step_one(id, value.as_mut_slice(), grad.as_slice(), lr);
                }
            }
        }
    }

    /// Forgets all moments and step counts, as a freshly made optimiser.
    pub fn reset(&mut self) {
        match self {
            Optimizer::Adam(adam) => {
                for s in &mut adam.state {
                    s.step = 0;
                    s.beta1_power = 1.0;
                    s.beta2_power = 1.0;
                    s.exp_avg.fill(0.0);
                    s.exp_avg_sq.fill(0.0);
                }
            }
            Optimizer::RmsProp(rms) => {
                for s in &mut rms.state {
                    s.step = 0;
                    s.square_avg.fill(0.0);
                }
            }
        }
    }

    /// How many steps parameter `id` has taken since creation or [`reset`](Self::reset).
    pub fn step_count(&self, id: ParamId) -> u64 {
        match self {
            Optimizer::Adam(adam) => adam.state[id.0].step,
            Optimizer::RmsProp(rms) => rms.state[id.0].step,
        }
    }
}

impl Adam {
    /// torch's `_single_tensor_adam` (the CPU default):
    /// ```text
    /// exp_avg.lerp_(grad, 1 - beta1)
    /// exp_avg_sq.mul_(beta2).addcmul_(grad, grad, value=1 - beta2)
    /// step_size = lr / (1 - beta1 ** step)
    /// denom = (exp_avg_sq.sqrt() / sqrt(1 - beta2 ** step)).add_(eps)
    /// param.addcdiv_(exp_avg, denom, value=-step_size)
    /// ```
    fn step_one(&mut self, id: ParamId, value: &mut [f32], grad: &[f32], lr: f64) {
        let s = &mut self.state[id.0];
        assert_eq!(
            value.len(),
            s.exp_avg.len(),
            "Adam: parameter {} changed size",
            id.0
        );
        s.step += 1;
        s.beta1_power *= ADAM_BETA1;
        s.beta2_power *= ADAM_BETA2;
        let bias_correction1 = 1.0 - s.beta1_power;
        let bias_correction2 = 1.0 - s.beta2_power;
        let neg_step_size = (-(lr / bias_correction1)) as f32;
        let bias_correction2_sqrt = bias_correction2.sqrt() as f32;
        let w1 = (1.0 - ADAM_BETA1) as f32;
        let beta2 = ADAM_BETA2 as f32;
        let w2 = (1.0 - ADAM_BETA2) as f32;
        let eps = self.eps as f32;
        let k = AdamCoefs { w1, beta2, w2, bias_correction2_sqrt, eps, neg_step_size };
        adam_pass(value, grad, &mut s.exp_avg, &mut s.exp_avg_sq, k);
    }
}

impl RmsProp {
    /// torch's `_single_tensor_rmsprop` without momentum, not centred:
    /// ```text
    /// square_avg.mul_(alpha).addcmul_(grad, grad, value=1 - alpha)
    /// avg = square_avg.sqrt().add_(eps)
    /// param.addcdiv_(grad, avg, value=-lr)
    /// ```
    fn step_one(&mut self, id: ParamId, value: &mut [f32], grad: &[f32], lr: f64) {
        let s = &mut self.state[id.0];
        assert_eq!(
            value.len(),
            s.square_avg.len(),
            "RMSprop: parameter {} changed size",
            id.0
        );
        s.step += 1;
        let alpha = self.alpha as f32;
        let w = (1.0 - self.alpha) as f32;
        let eps = self.eps as f32;
        let neg_lr = (-lr) as f32;
        rmsprop_pass(value, grad, &mut s.square_avg, [alpha, w, eps, neg_lr]);
    }
}

/// Adam's per-element constants, rounded to f32 where PyTorch rounds them.
#[derive(Clone, Copy)]
struct AdamCoefs {
    w1: f32,
    beta2: f32,
    w2: f32,
    bias_correction2_sqrt: f32,
    eps: f32,
    neg_step_size: f32,
}

#[inline(always)]
fn adam_pass_generic<V: Lanes>(value: &mut [f32], grad: &[f32], exp_avg: &mut [f32], exp_avg_sq: &mut [f32], k: AdamCoefs) {
    let moments = exp_avg.iter_mut().zip(exp_avg_sq.iter_mut());
    for ((p, &g), (m, v)) in value.iter_mut().zip(grad).zip(moments) {
        // lerp with a weight below 0.5: self + weight * (end - self).
        *m = flush_subnormal(*m + k.w1 * (g - *m));
        *v = flush_subnormal(*v * k.beta2 + k.w2 * g * g);
        let denom = v.sqrt() / k.bias_correction2_sqrt + k.eps;
        *p += k.neg_step_size * *m / denom;
    }
}

widest! {
    /// Adam's element loop over one parameter, in the widest vectors the CPU
    /// has (`V` only picks them: each element is computed on its own, so the
    /// width changes no bit).
    fn adam_pass(value: &mut [f32], grad: &[f32], exp_avg: &mut [f32], exp_avg_sq: &mut [f32], k: AdamCoefs) => adam_pass_generic
}

#[inline(always)]
fn rmsprop_pass_generic<V: Lanes>(value: &mut [f32], grad: &[f32], square_avg: &mut [f32], [alpha, w, eps, neg_lr]: [f32; 4]) {
    for ((p, &g), sq) in value.iter_mut().zip(grad).zip(square_avg.iter_mut()) {
        *sq = flush_subnormal(*sq * alpha + w * g * g);
        let avg = sq.sqrt() + eps;
        *p += neg_lr * g / avg;
    }
}

widest! {
    /// RMSprop's element loop over one parameter, as [`adam_pass`].
    fn rmsprop_pass(value: &mut [f32], grad: &[f32], square_avg: &mut [f32], coefs: [f32; 4]) => rmsprop_pass_generic
}

/// A moment that has decayed below f32's smallest normal number becomes 0.
///
/// Where a gradient stays 0 (a ReLU unit that never fires), a moment decays
/// geometrically and spends ~150 steps as a subnormal, on which x86 and wasm
/// engines compute in microcode, up to 70 times slower: a third of the `seed`
/// preset's time went there. PyTorch keeps the subnormal; the step it would
/// give is below 1e-30 and leaves every f32 weight as it is. An explicit
/// comparison, not the CPU's flush-to-zero mode, so every target agrees.
#[inline(always)]
fn flush_subnormal(x: f32) -> f32 {
    if x.abs() < f32::MIN_POSITIVE { 0.0 } else { x }
}

impl Snapshot for Optimizer {
    fn save(&self, w: &mut Writer) {
        match self {
            Optimizer::Adam(adam) => adam.state.iter().for_each(|s| {
                w.u64(s.step);
                w.f64(s.beta1_power);
                w.f64(s.beta2_power);
                w.f32s(&s.exp_avg);
                w.f32s(&s.exp_avg_sq);
            }),
            Optimizer::RmsProp(rms) => rms.state.iter().for_each(|s| {
                w.u64(s.step);
                w.f32s(&s.square_avg);
            }),
        }
    }
    fn load(&mut self, r: &mut Reader) -> Result<()> {
        match self {
            Optimizer::Adam(adam) => {
                for s in &mut adam.state {
                    s.step = r.u64()?;
                    s.beta1_power = r.f64()?;
                    s.beta2_power = r.f64()?;
                    r.f32s_into(&mut s.exp_avg)?;
                    r.f32s_into(&mut s.exp_avg_sq)?;
                }
            }
            Optimizer::RmsProp(rms) => {
                for s in &mut rms.state {
                    s.step = r.u64()?;
                    r.f32s_into(&mut s.square_avg)?;
                }
            }
        }
        Ok(())
    }
}
