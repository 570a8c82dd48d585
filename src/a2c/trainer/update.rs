//! The A2C update: the loss L = L_π + c1·L_V − c2·H on a batch, and its
//! gradient steps, with the remedies the tutorial names: per-part learning
//! rates, several critic steps before the actor's, an entropy schedule.
use super::batch::Batch;
use super::diagnostics::{approx_kl, grad_cosine, layer_grad_norms, pg_parts, pg_variance};
use crate::a2c::metrics::explained_variance;
use super::{a3c, Trainer};
use crate::a2c::config::{AdvantageKind, Config};
use crate::a2c::gae::normalize_advantages;
use crate::a2c::loss;
use crate::a2c::rollout::RolloutBuffer;
use crate::autodiff::{Matrix, Params, Tape, Var};
use crate::error::{Error, Result};
use crate::nn::{ActorCritic, Role, OBS_DIM};
use crate::optim::{clip_coef, clip_grad_norm};

/// The loss terms of one update, as the tutorial names them.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Losses {
    pub policy_loss: f32,
    pub value_loss: f32,
    pub entropy: f32,
    pub total_loss: f32,
    pub grad_norm: f32,
}

/// The loss recorded on a tape.
struct Recorded {
    loss: loss::Total,
    losses: Losses,
    /// V(s) of the batch, for the explained variance.
    values: Var,
    /// log π(·|s), both actions per sample.
    log_probs: Var,
}

/// Which parameters a step moves, and so which part of the loss it descends.
#[derive(Clone, Copy, PartialEq)]
enum Part {
    /// Everything, on the total loss.
    All,
    /// The critic's own and the shared parameters, on the value part.
    Value,
    /// The actor's own and the shared parameters, on the policy part.
    Policy,
}

impl Part {
    /// The steps of one update: one step on the whole loss, or for
    /// `critic_updates` k > 1, k value steps and then one policy step.
    /// REINFORCE without a baseline has no critic to train: one policy step.
    fn schedule(config: &Config) -> Vec<Part> {
        match (config.advantage, config.critic_updates) {
            (AdvantageKind::Mc, _) => vec![Part::Policy],
            (_, 1) => vec![Part::All],
            (_, k) => [vec![Part::Value; k], vec![Part::Policy]].concat(),
        }
    }

    fn moves(self, role: Role) -> bool {
        match self {
            Part::All => true,
            Part::Value => role != Role::Actor,
            Part::Policy => role != Role::Critic,
        }
    }

    fn loss(self, loss: &loss::Total) -> Var {
        match self {
            Part::All => loss.total,
            Part::Value => loss.value_part,
            Part::Policy => loss.policy_part,
        }
    }
}

/// Records the loss of `batch` for `net` on `tape`; the network's dense
/// nodes take their values from `forward` when it holds them (see
/// [`RolloutBuffer::forward`]).
fn record_loss(tape: &mut Tape, net: &ActorCritic, forward: &[Matrix], batch: &Batch, advantages: &[f32], c1: f32, c2: f32) -> Recorded {
    let b = batch.actions.len();
    let mut g = tape.graph_with_dense_outputs(&net.params, forward);
    let obs = g.input(OBS_DIM, b, batch.obs);
    let (logits, values) = net.record(&mut g, obs);
    let log_probs = g.log_softmax(logits);
    let log_pi = g.gather(log_probs, batch.actions);
    let advantages = g.input(1, b, advantages);
    let policy_loss = loss::policy_loss(&mut g, log_pi, advantages);
    let returns = g.input(1, b, batch.returns);
    let value_loss = loss::mse(&mut g, values, returns);
    let entropy = loss::entropy(&mut g, log_probs);
    let total = loss::total(&mut g, policy_loss, value_loss, entropy, c1, c2);
    let scalar = |v| g.value(v)[(0, 0)];
    let losses = Losses {
        policy_loss: scalar(policy_loss),
        value_loss: scalar(value_loss),
        entropy: scalar(entropy),
        total_loss: scalar(total.total),
        grad_norm: 0.0,
    };
    Recorded { loss: total, losses, values, log_probs }
}

impl Trainer {
    /// The entropy coefficient at the current env step: `entropy_coef`, or
    /// its linear decay to `entropy_coef_final` over `entropy_decay_steps`.
    fn entropy_coef_now(&self) -> f64 {
        let c = &self.config;
        match c.entropy_coef_final {
            None => c.entropy_coef,
            Some(last) if self.metrics.global_step >= c.entropy_decay_steps => last,
            Some(last) => {
                let progress = self.metrics.global_step as f64 / c.entropy_decay_steps as f64;
                c.entropy_coef - (c.entropy_coef - last) * progress
            }
        }
    }

    /// The gradient steps of one update. Gradients are taken on A3C
    /// `worker`'s copy of the parameters, or on the network itself; steps
    /// always move the network. On a non-finite loss or gradient the network
    /// and optimiser are left as they were before this update.
    /// `rollout`, the buffer behind the batch, says which env each sample is
    /// from, for `pg_variance`; none (a batch given by hand) leaves it unmeasured.
    pub(super) fn learn(&mut self, batch: &Batch, worker: Option<usize>, rollout: Option<&RolloutBuffer>) -> Result<Losses> {
        // The record's buffer is lent out for the update, so `self` stays free to borrow.
        let mut advantages = std::mem::take(&mut self.record.normalized_advantages);
        advantages.clear();
        advantages.extend_from_slice(batch.advantages);
        if self.config.normalize_advantage {
            normalize_advantages(&mut advantages);
        }
        let result = self.learn_with(batch, &advantages, worker, rollout);
        self.record.normalized_advantages = advantages;
        result
    }

    fn learn_with(&mut self, batch: &Batch, advantages: &[f32], worker: Option<usize>, rollout: Option<&RolloutBuffer>) -> Result<Losses> {
        let c1 = self.config.value_coef as f32;
        let c2 = self.entropy_coef_now();
        self.metrics.entropy_coef = c2;
        let c2 = c2 as f32;
        let update = self.metrics.updates + 1;
        let has_shared = self.net.params.ids().any(|id| self.net.role(id) == Role::Shared);
        let measure = (update - 1) % self.config.diagnostics_every == 0;

        let source = a3c::gradient_source(&mut self.net, &mut self.snapshots, worker);
        // The rollout's forward pass was on these very parameters.
        let forward = rollout.map_or(&[][..], |r| &r.forward);
        // Before the loss is recorded: these passes reuse the tape.
        self.metrics.pg_variance = rollout
            .filter(|_| measure)
            .and_then(pg_parts)
            .map(|parts| pg_variance(&mut self.tape, source, forward, batch, advantages, &parts));
        let mut recorded = record_loss(&mut self.tape, source, forward, batch, advantages, c1, c2);
        let mut losses = recorded.losses;
        let values = self.tape.value(&source.params, recorded.values).as_slice();
        self.metrics.explained_variance = explained_variance(batch.returns, values);
        let log_probs = self.tape.value(&source.params, recorded.log_probs).as_slice();
        self.record.log_probs.clear();
        self.record.log_probs.extend_from_slice(log_probs);
        self.record.entropy_coef = c2;
        self.record.value_step_losses.clear();
        check_finite(&losses, update)?;
        if !has_shared {
            self.metrics.grad_cosine = None;
        } else if measure {
            let loss = &recorded.loss;
            self.metrics.grad_cosine = grad_cosine(&mut self.tape, source, loss.policy_part, loss.value_part);
        }

        let schedule = Part::schedule(&self.config);
        // One step fails before it moves anything; of several, a later one may
        // fail after earlier ones moved the network.
        let backup = (schedule.len() > 1).then(|| (self.net.params.clone(), self.optimizer.clone()));
        // Whether each step clipped, kept until all steps succeed, so a refused update counts none.
        let mut clipped = Vec::with_capacity(schedule.len());
        let mut value_layer_grad_norms = Vec::new();
        // log π(·|s) of the batch before the policy step, for `approx_kl`.
        let mut log_before = Vec::new();
        for (i, &part) in schedule.iter().enumerate() {
            let source = a3c::gradient_source(&mut self.net, &mut self.snapshots, worker);
            // A step after the first descends the loss at the parameters the step before left.
            if i > 0 {
                recorded = record_loss(&mut self.tape, source, &[], batch, advantages, c1, c2);
            }
            if part == Part::Value {
                self.record.value_step_losses.push(recorded.losses.value_loss);
            } else if measure {
                log_before.extend_from_slice(self.tape.value(&source.params, recorded.log_probs).as_slice());
            }
            source.params.zero_grad();
            self.tape.backward(&mut source.params, part.loss(&recorded.loss));
            self.send_gradient(worker);
            let norms = layer_grad_norms(&self.net.params);
            match part {
                Part::Value => value_layer_grad_norms = norms,
                _ => self.metrics.layer_grad_norms = norms,
            }
            match self.step(part, update) {
                Ok(grad_norm) => {
                    losses.grad_norm = grad_norm;
                    clipped.push(clip_coef(grad_norm, self.config.max_grad_norm) < 1.0);
                }
                Err(e) => {
                    if let Some(backup) = backup {
                        (self.net.params, self.optimizer) = backup;
                    }
                    return Err(e);
                }
            }
        }
        self.receive_parameters(worker);
        self.metrics.approx_kl = measure.then(|| approx_kl(&mut self.tape, &self.net, batch.obs, &log_before));
        self.metrics.value_layer_grad_norms = value_layer_grad_norms;
        clipped.into_iter().for_each(|c| self.clips.push(c));
        self.metrics.grad_clip_fraction = self.clips.fraction();
        self.record.clip_coef = clip_coef(losses.grad_norm, self.config.max_grad_norm);
        self.record.losses = losses;
        Ok(losses)
    }

    /// Clips the gradients of the parameters `part` moves and steps them, each
    /// at its learning rate; returns the gradient norm before clipping.
    fn step(&mut self, part: Part, update: u64) -> Result<f32> {
        let c = &self.config;
        let mut ids = Vec::with_capacity(self.net.params.len());
        let mut groups = Vec::with_capacity(self.net.params.len());
        for id in self.net.params.ids() {
            let role = self.net.role(id);
            if part.moves(role) {
                let lr = match role {
                    Role::Actor => c.actor_lr.unwrap_or(c.lr),
                    Role::Critic => c.critic_lr.unwrap_or(c.lr),
                    Role::Shared => c.lr,
                };
                ids.push(id);
                groups.push((id, lr));
            }
        }
        let grad_norm = clip_grad_norm(&mut self.net.params, &ids, c.max_grad_norm);
        if !grad_norm.is_finite() {
            return Err(diverged("grad_norm", grad_norm, update));
        }
        self.optimizer.step(&mut self.net.params, &groups);
        Ok(grad_norm)
    }
}

/// target ← τ·online + (1 − τ)·target
pub(super) fn soft_update(target: &mut Params, online: &Params, tau: f32) {
    for id in online.ids() {
        let t = target.value_mut(id).as_mut_slice();
        for (t, &p) in t.iter_mut().zip(online.value(id).as_slice()) {
            *t = tau * p + (1.0 - tau) * *t;
        }
    }
}

fn diverged(name: &str, v: f32, update: u64) -> Error {
    Error::new(format!(
        "training diverged: {name} became {v} at update {update}; the weights from before that update are kept; reset() starts afresh"
    ))
}

fn check_finite(l: &Losses, update: u64) -> Result<()> {
    let named = [
        ("policy_loss", l.policy_loss),
        ("value_loss", l.value_loss),
        ("entropy", l.entropy),
        ("total_loss", l.total_loss),
    ];
    match named.iter().find(|(_, v)| !v.is_finite()) {
        Some(&(name, v)) => Err(diverged(name, v, update)),
        None => Ok(()),
    }
}
