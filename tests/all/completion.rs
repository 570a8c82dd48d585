//! Completing the return of an episode the time limit cut: deterministic,
//! bounded by the discount, the same batched as alone, and invisible to training.
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use a2c_playground::a2c::completion::completed_returns;
use a2c_playground::a2c::config::Config;
use a2c_playground::a2c::run::Run;
use a2c_playground::a2c::trainer::Trainer;
use a2c_playground::autodiff::Tape;
use a2c_playground::nn::{ActorCritic, Activation, Architecture, NetworkShape};

fn net() -> ActorCritic {
    let shape = NetworkShape { architecture: Architecture::Separate, hidden_dim: 16, shared_dim: 16, separate_dim: 8, activation: Activation::Tanh };
    ActorCritic::new(shape, 3).unwrap()
}

#[test]
fn a_pole_past_the_angle_falls_at_once_and_gamma_0_stops_after_one_step() {
    let net = net();
    let fallen = [0.0, 0.0, 0.5, 3.0];
    assert_eq!(completed_returns(&net, &mut Tape::new(), 1, 0.99, &[(fallen, 1)]), [1.0]);
    let upright = [0.0, 0.0, 0.0, 0.0];
    assert_eq!(completed_returns(&net, &mut Tape::new(), 1, 0.0, &[(upright, 1)]), [1.0]);
}

#[test]
fn completions_are_seeded_bounded_and_the_same_batched_as_alone() {
    let net = net();
    let gamma = 0.99;
    let episodes: Vec<([f64; 4], u64)> = (0..6).map(|k| ([0.01 * k as f64, 0.0, -0.02 + 0.008 * k as f64, 0.0], 10 + k)).collect();
    let batched = completed_returns(&net, &mut Tape::new(), 7, gamma, &episodes);
    for (ep, &g) in episodes.iter().zip(&batched) {
        assert_eq!(completed_returns(&net, &mut Tape::new(), 7, gamma, &[*ep]), [g]);
        assert!((1.0..=1.0 / (1.0 - gamma)).contains(&g), "{g}");
    }
    assert_eq!(completed_returns(&net, &mut Tape::new(), 7, gamma, &episodes), batched);
    // Another seed or another episode number samples other actions.
    let other_seed = completed_returns(&net, &mut Tape::new(), 8, gamma, &episodes);
    let renumbered: Vec<_> = episodes.iter().map(|&(s, n)| (s, n + 100)).collect();
    assert_ne!(other_seed, batched);
    assert_ne!(completed_returns(&net, &mut Tape::new(), 7, gamma, &renumbered), batched);
}

#[test]
fn a_balancing_policy_continues_past_the_time_limit() {
    // A trained agent: its completion at γ 0.995 runs until γ^k < 1e-3
    // (1,379 steps), past the copy's own 500-step limit, so it exceeds the
    // return of 500 steps of reward that the limit would give.
    let mut t = Trainer::new(Config::from_json_str(r#"{"preset": "fast", "seed": 1}"#).unwrap()).unwrap();
    while t.metrics().mean_reward.is_none_or(|m| m < 450.0) {
        t.update().unwrap();
        assert!(t.metrics().global_step < 300_000, "fast solves seed 1 well before 300,000 steps");
    }
    let gamma = 0.995;
    let g = completed_returns(t.network(), &mut Tape::new(), 1, gamma, &[([0.0; 4], 1)])[0];
    let limit_return = (1.0 - gamma.powi(500)) / (1.0 - gamma);
    assert!(g > limit_return, "{g} ≤ {limit_return}");
}

#[test]
fn the_feed_completing_episodes_changes_no_bit_of_training() {
    let config = Config::from_json_str(r#"{"preset": "fast", "seed": 4}"#).unwrap();
    let mut alone = Trainer::new(config.clone()).unwrap();
    let mut fed = Run::new(Trainer::new(config).unwrap());
    let mut completed = 0;
    for _ in 0..800 {
        let m = alone.update().unwrap().deterministic_part();
        assert_eq!(fed.update().unwrap().deterministic_part(), m);
        let f = fed.take_finished();
        completed += f.scatter.chunks(4).filter(|row| row[2] == 1.0).count();
    }
    assert!(completed > 0, "some episode reached the time limit");
    assert_eq!(alone.network().weights_json(), fed.trainer().network().weights_json());
}
