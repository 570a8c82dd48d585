//! The tutorial's three actor-critic networks, built on the autodiff.
//!
//! Parameter names and shapes are those of the tutorial's PyTorch classes, so
//! a `state_dict` moves both ways as JSON ([`ActorCritic::weights_json`]).
use crate::autodiff::{self, Graph, Matrix, ParamId, Params, Tape, Var};
use crate::error::{Error, Result};
use crate::math;
use crate::rng::Rng;
use nalgebra::DMatrix;

/// The networks' input: one observation, as the env defines it.
pub use crate::env::OBS_DIM;
/// CartPole's number of actions: the actor's outputs.
pub const N_ACTIONS: usize = 2;

/// How actor and critic share parameters (the tutorial's three classes).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Architecture {
    /// `SharedActorCritic`: one trunk, two heads.
    Shared,
    /// `SeparateActorCritic`: two independent MLPs.
    Separate,
    /// `HybridActorCritic`: a shared encoder, then separate layers.
    Hybrid,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Activation {
    Relu,
    Tanh,
}

/// The structure of a network: everything but its seed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NetworkShape {
    pub architecture: Architecture,
    /// Width of the hidden layers of `shared` and `separate`.
    pub hidden_dim: usize,
    /// Width of the hybrid's shared encoder.
    pub shared_dim: usize,
    /// Width of the hybrid's separate layers.
    pub separate_dim: usize,
    pub activation: Activation,
}

/// Which part of the network a parameter belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Role {
    Actor,
    Critic,
    Shared,
}

/// `y = W·x + b`, with `W` out×in and `b` out×1 as in `nn.Linear`.
#[derive(Clone, Copy, Debug)]
struct Linear {
    weight: ParamId,
    bias: ParamId,
}

impl Linear {
    /// `activation(W·x + b)`, one node on the tape.
    fn record(&self, g: &mut Graph, x: Var, activation: autodiff::Activation) -> Var {
        let w = g.param(self.weight);
        let b = g.param(self.bias);
        g.dense(w, x, b, activation)
    }
}

#[derive(Clone, Debug)]
enum Body {
    Shared { trunk: Vec<Linear>, actor_head: Linear, critic_head: Linear },
    Separate { actor: Vec<Linear>, critic: Vec<Linear> },
    Hybrid { encoder: Linear, actor: Vec<Linear>, critic: Vec<Linear> },
}

/// An actor-critic network with its parameters.
#[derive(Clone, Debug)]
pub struct ActorCritic {
    pub params: Params,
    shape: NetworkShape,
    body: Body,
    roles: Vec<Role>,
}

/// The tutorial's init gains: √2 for hidden layers, 0.01 for the actor head, 1 for the critic head.
const HIDDEN_GAIN: f64 = std::f64::consts::SQRT_2;
const ACTOR_GAIN: f64 = 0.01;
const CRITIC_GAIN: f64 = 1.0;

struct Builder<'a> {
    params: Params,
    roles: Vec<Role>,
    rng: &'a mut Rng,
}

impl Builder<'_> {
    fn linear(&mut self, name: &str, fan_in: usize, fan_out: usize, gain: f64, role: Role) -> Linear {
        let w = orthogonal(self.rng, fan_out, fan_in, gain);
        let weight = self.params.add(&format!("{name}.weight"), w);
        let bias = self.params.add(&format!("{name}.bias"), Matrix::zeros(fan_out, 1));
        self.roles.extend([role, role]);
        Linear { weight, bias }
    }

    /// `nn.Sequential(Linear, act, Linear, act, …)` named `prefix.0`, `prefix.2`, …
    /// through the given widths; the last layer gets `last_gain`.
    fn sequential(&mut self, prefix: &str, widths: &[usize], last_gain: f64, role: Role) -> Vec<Linear> {
        let n = widths.len() - 1;
        (0..n)
            .map(|i| {
                let gain = if i + 1 == n { last_gain } else { HIDDEN_GAIN };
                self.linear(&format!("{prefix}.{}", 2 * i), widths[i], widths[i + 1], gain, role)
            })
            .collect()
    }
}

/// PyTorch's `nn.init.orthogonal_`: QR of a Gaussian matrix (transposed when
/// wide), columns of Q multiplied by the signs of R's diagonal, times `gain`.
/// Done in f64 for accuracy, then rounded to f32.
fn orthogonal(rng: &mut Rng, rows: usize, cols: usize, gain: f64) -> Matrix {
    let wide = rows < cols;
    let (r, c) = if wide { (cols, rows) } else { (rows, cols) };
    let gaussian = DMatrix::<f64>::from_fn(r, c, |_, _| rng.normal());
    let qr = gaussian.qr();
    let mut q = qr.q();
    let diag = qr.r().diagonal();
    for (j, mut col) in q.column_iter_mut().enumerate() {
        if diag[j] < 0.0 {
            col.neg_mut();
        }
    }
    let q = if wide { q.transpose() } else { q };
    q.map(|v| (v * gain) as f32)
}

impl ActorCritic {
    pub fn new(shape: NetworkShape, seed: u64) -> Result<ActorCritic> {
        for (name, v) in [("hidden_dim", shape.hidden_dim), ("shared_dim", shape.shared_dim), ("separate_dim", shape.separate_dim)] {
            if v == 0 {
                return Err(Error::new(format!("{name} must be a positive integer, got 0")));
            }
        }
        // Stream 1 of the seed is the network's: the learner draws its other streams from the same seed.
        let mut rng = Rng::new(seed, 1);
        let mut b = Builder { params: Params::new(), roles: Vec::new(), rng: &mut rng };
        let (h, s, p) = (shape.hidden_dim, shape.shared_dim, shape.separate_dim);
        let body = match shape.architecture {
            Architecture::Shared => {
                let trunk = b.sequential("shared", &[OBS_DIM, h, h], HIDDEN_GAIN, Role::Shared);
                let actor_head = b.linear("actor_head", h, N_ACTIONS, ACTOR_GAIN, Role::Actor);
                let critic_head = b.linear("critic_head", h, 1, CRITIC_GAIN, Role::Critic);
                Body::Shared { trunk, actor_head, critic_head }
            }
            Architecture::Separate => Body::Separate {
                actor: b.sequential("actor", &[OBS_DIM, h, h, N_ACTIONS], ACTOR_GAIN, Role::Actor),
                critic: b.sequential("critic", &[OBS_DIM, h, h, 1], CRITIC_GAIN, Role::Critic),
            },
            Architecture::Hybrid => Body::Hybrid {
                encoder: b.linear("shared_encoder.0", OBS_DIM, s, HIDDEN_GAIN, Role::Shared),
                actor: b.sequential("actor_layers", &[s, p, N_ACTIONS], ACTOR_GAIN, Role::Actor),
                critic: b.sequential("critic_layers", &[s, p, 1], CRITIC_GAIN, Role::Critic),
            },
        };
        let Builder { params, roles, .. } = b;
        Ok(ActorCritic { params, shape, body, roles })
    }

    pub fn shape(&self) -> NetworkShape {
        self.shape
    }

    /// Whether each parameter (in registration order) is the actor's, the critic's or shared.
    pub fn role(&self, id: ParamId) -> Role {
        self.roles[id.0]
    }

    /// Layers with the activation after each, or after all but the last.
    fn stack(&self, g: &mut Graph, layers: &[Linear], mut x: Var, act_last: bool) -> Var {
        let hidden = match self.shape.activation {
            Activation::Relu => autodiff::Activation::Relu,
            Activation::Tanh => autodiff::Activation::Tanh,
        };
        for (i, layer) in layers.iter().enumerate() {
            let last = i + 1 == layers.len();
            x = layer.record(g, x, if act_last || !last { hidden } else { autodiff::Activation::Identity });
        }
        x
    }

    /// Records the forward pass of observations `obs` (4×N): logits (2×N) and values (1×N).
    pub fn record(&self, g: &mut Graph, obs: Var) -> (Var, Var) {
        match &self.body {
            Body::Shared { trunk, actor_head, critic_head } => {
                let features = self.stack(g, trunk, obs, true);
                let identity = autodiff::Activation::Identity;
                (actor_head.record(g, features, identity), critic_head.record(g, features, identity))
            }
            Body::Separate { actor, critic } => {
                (self.stack(g, actor, obs, false), self.stack(g, critic, obs, false))
            }
            Body::Hybrid { encoder, actor, critic } => {
                let features = self.stack(g, std::slice::from_ref(encoder), obs, true);
                (self.stack(g, actor, features, false), self.stack(g, critic, features, false))
            }
        }
    }

    /// Records the policy's forward pass alone: the logits (2×N), without
    /// the critic's own layers.
    pub fn record_policy(&self, g: &mut Graph, obs: Var) -> Var {
        let identity = autodiff::Activation::Identity;
        match &self.body {
            Body::Shared { trunk, actor_head, .. } => {
                let features = self.stack(g, trunk, obs, true);
                actor_head.record(g, features, identity)
            }
            Body::Separate { actor, .. } => self.stack(g, actor, obs, false),
            Body::Hybrid { encoder, actor, .. } => {
                let features = self.stack(g, std::slice::from_ref(encoder), obs, true);
                self.stack(g, actor, features, false)
            }
        }
    }

    /// π(·|s) and V(s) for `obs`, N×4 values sample after sample.
    pub fn forward(&self, tape: &mut Tape, obs: &[f32]) -> Result<(Vec<f32>, Vec<f32>)> {
        check_obs(obs)?;
        let n = obs.len() / OBS_DIM;
        let mut g = tape.graph(&self.params);
        let x = g.input(OBS_DIM, n, obs);
        let (logits, values) = self.record(&mut g, x);
        let logp = g.log_softmax(logits);
        let probs = g.value(logp).as_slice().iter().map(|&l| math::exp_f32(l)).collect();
        Ok((probs, g.value(values).as_slice().to_vec()))
    }

    /// The weights as a PyTorch-`state_dict`-shaped JSON object:
    /// `{"name": {"shape": [out, in], "data": [row-major…]}, …}` in PyTorch's order.
    /// Each f32 is written as the shortest decimal of its exact f64 value, so
    /// any parser, f32 or f64, reads back the same bits.
    pub fn weights_json(&self) -> String {
        let mut s = String::from("{");
        for id in self.params.ids() {
            let m = self.params.value(id);
            let is_bias = self.params.name(id).ends_with(".bias");
            let shape = if is_bias { format!("[{}]", m.nrows()) } else { format!("[{}, {}]", m.nrows(), m.ncols()) };
            if id.0 > 0 {
                s.push_str(", ");
            }
            s.push_str(&format!("\"{}\": {{\"shape\": {shape}, \"data\": [", self.params.name(id)));
            for r in 0..m.nrows() {
                for c in 0..m.ncols() {
                    if r + c > 0 {
                        s.push_str(", ");
                    }
                    s.push_str(&format!("{}", m[(r, c)] as f64));
                }
            }
            s.push_str("]}");
        }
        s.push('}');
        s
    }

    /// Loads weights written by [`ActorCritic::weights_json`] or by the
    /// tutorial's PyTorch classes. Checks every key, shape and value first and
    /// loads all or nothing.
    pub fn load_weights_json(&mut self, json: &str) -> Result<()> {
        let root: serde_json::Value =
            serde_json::from_str(json).map_err(|e| Error::new(format!("weights: not valid JSON ({e})")))?;
        let obj = root
            .as_object()
            .ok_or_else(|| Error::new("weights: expected a JSON object of parameter names"))?;
        let names: Vec<&str> = self.params.ids().map(|id| self.params.name(id)).collect();
        if let Some(k) = obj.keys().find(|k| !names.contains(&k.as_str())) {
            return Err(Error::new(format!(
                "weights: unknown parameter \"{k}\" for this architecture; expected: {}",
                names.join(", ")
            )));
        }
        let mut loaded = Vec::with_capacity(names.len());
        for id in self.params.ids() {
            let name = self.params.name(id);
            let (rows, cols) = self.params.value(id).shape();
            let entry = obj.get(name).ok_or_else(|| Error::new(format!("weights: missing parameter \"{name}\"")))?;
            let want: Vec<usize> = if name.ends_with(".bias") { vec![rows] } else { vec![rows, cols] };
            let shape: Option<Vec<usize>> = entry
                .get("shape")
                .and_then(|s| s.as_array())
                .map(|a| a.iter().map(|v| v.as_u64().map(|u| u as usize)).collect::<Option<_>>())
                .unwrap_or(None);
            if shape.as_ref() != Some(&want) {
                return Err(Error::new(format!(
                    "weights: \"{name}\".shape must be {want:?}, got {}",
                    entry.get("shape").map_or("nothing".to_string(), |s| s.to_string())
                )));
            }
            let data = entry
                .get("data")
                .and_then(|d| d.as_array())
                .ok_or_else(|| Error::new(format!("weights: \"{name}\".data must be an array of numbers")))?;
            if data.len() != rows * cols {
                return Err(Error::new(format!(
                    "weights: \"{name}\".data has {} numbers, shape {want:?} needs {}",
                    data.len(),
                    rows * cols
                )));
            }
            let mut values = Vec::with_capacity(data.len());
            for (i, v) in data.iter().enumerate() {
                let x = v.as_f64().map(|x| x as f32).filter(|x| x.is_finite()).ok_or_else(|| {
                    Error::new(format!("weights: \"{name}\".data[{i}] must be a finite number, got {v}"))
                })?;
                values.push(x);
            }
            loaded.push(Matrix::from_row_slice(rows, cols, &values));
        }
        for (id, m) in self.params.ids().zip(loaded) {
            *self.params.value_mut(id) = m;
        }
        Ok(())
    }
}

/// Observations must be whole samples of four finite numbers.
pub fn check_obs(obs: &[f32]) -> Result<()> {
    if obs.is_empty() || obs.len() % OBS_DIM != 0 {
        return Err(Error::new(format!(
            "obs must hold N×{OBS_DIM} numbers (N ≥ 1 observations of {OBS_DIM}), got {}",
            obs.len()
        )));
    }
    if let Some(i) = obs.iter().position(|v| !v.is_finite()) {
        return Err(Error::new(format!("obs[{i}] must be finite, got {}", obs[i])));
    }
    Ok(())
}
