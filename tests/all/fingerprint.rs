//! Same seed, same bits, native and wasm: these constants are asserted under
//! both `cargo test` and `wasm-pack test --node`. A change to init, the
//! kernels, the loss or the RNG changes them on purpose; a change on only one
//! target is a reproducibility bug.
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use a2c_playground::a2c::config::Config;
use a2c_playground::a2c::trainer::Trainer;
use a2c_playground::autodiff::Tape;
use a2c_playground::nn::{Activation, ActorCritic, Architecture, NetworkShape};

/// FNV-1a over 64-bit words.
#[derive(Default)]
struct Fnv(u64);

impl Fnv {
    fn new() -> Self {
        Fnv(0xcbf2_9ce4_8422_2325)
    }
    fn word(&mut self, w: u64) {
        for b in w.to_le_bytes() {
            self.0 ^= b as u64;
            self.0 = self.0.wrapping_mul(0x100_0000_01b3);
        }
    }
    fn f32s(&mut self, xs: &[f32]) {
        xs.iter().for_each(|x| self.word(x.to_bits() as u64));
    }
}

/// Initial weights, a forward pass and the gradients of a fixed loss, for each architecture.
fn network_fingerprint(architecture: Architecture) -> u64 {
    let shape = NetworkShape { architecture, hidden_dim: 64, shared_dim: 32, separate_dim: 16, activation: Activation::Tanh };
    let mut net = ActorCritic::new(shape, 42).unwrap();
    let mut h = Fnv::new();
    for id in net.params.ids() {
        h.f32s(net.params.value(id).as_slice());
    }
    let obs: Vec<f32> = (0..40).map(|i| ((i * 37 % 17) as f32 - 8.0) * 0.05).collect();
    let mut tape = Tape::new();
    let (probs, values) = net.forward(&mut tape, &obs).unwrap();
    h.f32s(&probs);
    h.f32s(&values);
    // d/dθ of Σ log π(a_j|s_j) + Σ V(s_j)², with a_j = j mod 2.
    let actions: Vec<usize> = (0..10).map(|j| j % 2).collect();
    let mut g = tape.graph(&net.params);
    let x = g.input(4, 10, &obs);
    let (logits, v) = net.record(&mut g, x);
    let logp = g.log_softmax(logits);
    let picked = g.gather(logp, &actions);
    let a = g.sum(picked);
    let v2 = g.square(v);
    let b = g.sum(v2);
    let loss = g.add(a, b);
    net.params.zero_grad();
    tape.backward(&mut net.params, loss);
    for id in net.params.ids() {
        h.f32s(net.params.grad(id).as_slice());
    }
    h.0
}

#[test]
fn network_fingerprints_are_the_same_on_every_target() {
    let got = [Architecture::Shared, Architecture::Separate, Architecture::Hybrid].map(network_fingerprint);
    assert_eq!(got, [0xe81c9dafe0f00734, 0xfec91e9bb9e7cd94, 0xc2c421f11751b283], "network fingerprints: {got:#x?}");
}

/// Every metric but fps of the first 50 updates.
fn trainer_fingerprint(preset: &str) -> u64 {
    let mut config = Config::preset(preset).unwrap();
    config.network.seed = 7;
    let mut trainer = Trainer::new(config).unwrap();
    let mut h = Fnv::new();
    for _ in 0..50 {
        let m = trainer.update().unwrap().deterministic_part();
        h.f32s(&[m.policy_loss, m.value_loss, m.entropy, m.grad_norm, m.total_loss]);
        for n in [m.global_step, m.updates, m.episodes] {
            h.word(n);
        }
        for x in [m.mean_reward, m.mean_length, m.explained_variance, m.grad_cosine, Some(m.entropy_coef)] {
            h.word(x.map_or(u64::MAX, f64::to_bits));
        }
        for (_, norm) in &m.layer_grad_norms {
            h.word(norm.to_bits() as u64);
        }
    }
    h.0
}

#[test]
fn trainer_fingerprints_are_the_same_on_every_target() {
    let got = ["seed", "sb3", "fast"].map(trainer_fingerprint);
    assert_eq!(got, [0x279d85812f4dee7c, 0xf8d2b46fcbbf7fee, 0xca33d3892f1412a0], "trainer fingerprints: {got:#x?}");
}

/// The whole-episode presets: [`trainer_fingerprint`] and every
/// `pg_variance` of its 50 updates (the A2C presets' constants above predate it).
fn whole_episode_fingerprint(preset: &str) -> u64 {
    let mut h = Fnv(trainer_fingerprint(preset));
    let mut config = Config::preset(preset).unwrap();
    config.network.seed = 7;
    let mut trainer = Trainer::new(config).unwrap();
    for _ in 0..50 {
        let m = trainer.update().unwrap();
        h.word(m.pg_variance.map_or(u64::MAX, f64::to_bits));
    }
    h.0
}

#[test]
fn whole_episode_fingerprints_are_the_same_on_every_target() {
    let got = ["reinforce", "reinforce-baseline"].map(whole_episode_fingerprint);
    assert_eq!(got, [0xb8b98078f56997aa, 0x9f7400f627dc4af8], "whole-episode fingerprints: {got:#x?}");
}
