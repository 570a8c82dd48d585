//! The `fast` preset learns CartPole: a short run that fails if learning breaks.
//! It is deterministic, so it passes or fails the same way on every target;
//! bench/results.md has the learning curves of ten seeds.
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use a2c_playground::a2c::config::Config;
use a2c_playground::a2c::metrics::RECENT_EPISODES;
use a2c_playground::a2c::trainer::Trainer;

/// Gym's original CartPole threshold, over the last 100 episodes.
const THRESHOLD: f64 = 195.0;
const BUDGET: u64 = 60_000;

#[test]
fn fast_preset_reaches_a_100_episode_mean_of_195_within_60000_steps() {
    let mut config = Config::preset("fast").unwrap();
    config.network.seed = 0;
    let mut trainer = Trainer::new(config).unwrap();
    let mut reached = None;
    while trainer.metrics().global_step < BUDGET {
        let m = trainer.update().unwrap();
        let full_window = m.episodes >= RECENT_EPISODES as u64;
        if full_window && m.mean_reward.is_some_and(|r| r >= THRESHOLD) {
            reached = Some(m.global_step);
            break;
        }
    }
    let m = trainer.metrics();
    assert!(
        reached.is_some(),
        "100-episode mean {:?} after {} steps ({} episodes), below {THRESHOLD}",
        m.mean_reward,
        m.global_step,
        m.episodes
    );
}
