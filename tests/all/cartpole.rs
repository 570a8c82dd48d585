#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use a2c_playground::env::{CartPole, Step, VecEnv, MAX_EPISODE_STEPS, OBS_DIM};
use a2c_playground::rng::{random_seed, streams, Rng};
use serde::Deserialize;

/// Trajectories written by Gymnasium 1.4.0 (a copy of ../shared/golden/).
const GOLDEN: &str = include_str!("../golden/cartpole_v1_gymnasium.json");

#[derive(Deserialize)]
struct Golden {
    cases: Vec<Case>,
}

#[derive(Deserialize)]
struct Case {
    kind: String,
    start_state: Vec<f64>,
    actions: Vec<u32>,
    steps: Vec<GoldenStep>,
}

#[derive(Deserialize)]
struct GoldenStep {
    obs: [f32; 4],
    state: [f64; 4],
    reward: f32,
    terminated: bool,
    truncated: bool,
}

/// A linear controller that keeps the pole up and the cart near the centre
/// for a whole episode from any reset state (checked where it is relied on).
fn balance(state: [f64; 4]) -> u32 {
    u32::from(0.1 * state[0] + 0.5 * state[1] + 10.0 * state[2] + state[3] > 0.0)
}

fn bits<const N: usize>(v: [f32; N]) -> [u32; N] {
    v.map(f32::to_bits)
}

fn bits64<const N: usize>(v: [f64; N]) -> [u64; N] {
    v.map(f64::to_bits)
}

#[test]
fn golden_trajectories_match_gymnasium_bit_for_bit() {
    let golden: Golden = serde_json::from_str(GOLDEN).unwrap();
    assert_eq!(golden.cases.len(), 10);
    let mut steps_checked = 0;
    for (c, case) in golden.cases.iter().enumerate() {
        assert_eq!(case.actions.len(), case.steps.len());
        let mut env = CartPole::new(0);
        env.set_state(&case.start_state).unwrap();
        for (t, (&action, want)) in case.actions.iter().zip(&case.steps).enumerate() {
            let got = env.step(action).unwrap();
            let at = format!("case {c} ({}), step {t}", case.kind);
            assert_eq!(
                bits64(env.state()),
                bits64(want.state),
                "state at {at}: {:?} vs {:?}",
                env.state(),
                want.state
            );
            assert_eq!(bits(got.obs), bits(want.obs), "obs at {at}");
            assert_eq!(
                got.reward.to_bits(),
                want.reward.to_bits(),
                "reward at {at}"
            );
            assert_eq!(got.terminated, want.terminated, "terminated at {at}");
            assert_eq!(got.truncated, want.truncated, "truncated at {at}");
            steps_checked += 1;
        }
        let last = case.steps.last().unwrap();
        assert!(
            last.terminated || last.truncated,
            "case {c} should end its episode"
        );
    }
    assert_eq!(steps_checked, 2072);
}

#[test]
fn an_action_other_than_0_or_1_is_an_error_and_changes_nothing() {
    let mut env = CartPole::new(3);
    env.reset();
    let before = env.state();
    for action in [2, 7, u32::MAX] {
        let err = env.step(action).unwrap_err();
        assert!(
            err.0.contains("action") && err.0.contains("0") && err.0.contains("1"),
            "{err}"
        );
    }
    assert_eq!(bits64(env.state()), bits64(before));
    assert_eq!(env.elapsed_steps(), 0);
    assert!(env.step(0).is_ok());
}

#[test]
fn stepping_before_reset_is_an_error() {
    let err = CartPole::new(0).step(1).unwrap_err();
    assert!(err.0.contains("reset"), "{err}");
}

#[test]
fn stepping_an_ended_episode_is_an_error_until_reset() {
    let mut env = CartPole::new(0);
    // Pole already past 12 degrees, so the first step terminates.
    env.set_state(&[0.0, 0.0, 0.25, 0.0]).unwrap();
    let step = env.step(1).unwrap();
    assert!(step.terminated && !step.truncated);
    assert_eq!(step.reward, 1.0);
    let err = env.step(1).unwrap_err();
    assert!(err.0.contains("reset"), "{err}");
    env.reset();
    assert!(env.step(1).is_ok());
}

#[test]
fn set_state_rejects_wrong_lengths_and_non_finite_values() {
    let mut env = CartPole::new(0);
    for state in [&[][..], &[0.0; 3][..], &[0.0; 5][..]] {
        let err = env.set_state(state).unwrap_err();
        assert!(err.0.contains("state") && err.0.contains('4'), "{err}");
    }
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let err = env.set_state(&[0.0, 0.0, bad, 0.0]).unwrap_err();
        assert!(
            err.0.contains("state[2]") && err.0.contains("finite"),
            "{err}"
        );
    }
    // A rejected state does not start an episode.
    assert!(env.step(0).is_err());
}

#[test]
fn set_state_starts_a_new_episode_at_step_0() {
    let mut env = CartPole::new(0);
    env.reset();
    env.step(0).unwrap();
    env.step(1).unwrap();
    env.set_state(&[0.5, -0.25, 0.125, 1.0]).unwrap();
    assert_eq!(env.elapsed_steps(), 0);
    assert_eq!(env.state(), [0.5, -0.25, 0.125, 1.0]);
}

#[test]
fn the_500th_step_is_truncated_and_ends_the_episode() {
    let mut env = CartPole::new(11);
    env.reset();
    for t in 1..=MAX_EPISODE_STEPS {
        let step = env.step(balance(env.state())).unwrap();
        assert!(
            !step.terminated,
            "the balancing controller failed at step {t}"
        );
        assert_eq!(
            step.truncated,
            t == MAX_EPISODE_STEPS,
            "truncated at step {t}"
        );
        assert_eq!(env.elapsed_steps(), t);
    }
    assert!(env.step(0).unwrap_err().0.contains("reset"));
}

#[test]
fn a_500th_step_that_terminates_is_also_truncated() {
    // From a reset, balance for m steps, then push one way until the pole
    // falls; search seeds, m and the direction for a fall exactly on step 500.
    let mut candidates = (0..20)
        .flat_map(|seed| (450..MAX_EPISODE_STEPS).flat_map(move |m| [(seed, m, 0), (seed, m, 1)]));
    let found = candidates.find_map(|(seed, m, push)| {
        let mut env = CartPole::new(seed);
        env.reset();
        for _ in 0..m {
            env.step(balance(env.state())).unwrap();
        }
        loop {
            let step = env.step(push).unwrap();
            if step.terminated || step.truncated {
                return (step.terminated && env.elapsed_steps() == MAX_EPISODE_STEPS)
                    .then_some(step);
            }
        }
    });
    let step: Step = found.expect("no seed and balancing prefix made the fall land on step 500");
    assert!(step.truncated);
    assert_eq!(step.reward, 1.0);
}

#[test]
fn reset_draws_each_component_from_minus_to_plus_0_05() {
    let mut env = CartPole::new(2024);
    let (mut lo, mut hi) = ([f64::MAX; 4], [f64::MIN; 4]);
    for _ in 0..2000 {
        let obs = env.reset();
        let state = env.state();
        assert_eq!(bits(obs), bits(state.map(|v| v as f32)));
        for i in 0..OBS_DIM {
            assert!((-0.05..0.05).contains(&state[i]), "{state:?}");
            lo[i] = lo[i].min(state[i]);
            hi[i] = hi[i].max(state[i]);
        }
    }
    // Each component covers the interval, so they are not one shared draw or a constant.
    for i in 0..OBS_DIM {
        assert!(
            lo[i] < -0.049 && hi[i] > 0.049,
            "component {i} spans only [{}, {}]",
            lo[i],
            hi[i]
        );
    }
}

#[test]
fn reset_draws_x_x_dot_theta_theta_dot_from_the_env_reset_stream() {
    let mut env = CartPole::new(8);
    let mut rng = Rng::new(8, streams::ENV_RESET);
    for _ in 0..3 {
        env.reset();
        let want = [(); 4].map(|_| rng.uniform(-0.05, 0.05));
        assert_eq!(bits64(env.state()), bits64(want));
    }
}

#[test]
fn resets_are_determined_by_the_seed() {
    let resets = |seed: u64| {
        let mut env = CartPole::new(seed);
        [env.reset(), env.reset(), env.reset()].map(bits)
    };
    assert_eq!(resets(42), resets(42));
    assert_ne!(resets(42), resets(43));
    assert_ne!(resets(0), resets(u64::MAX));
    // Successive resets of one env differ.
    let r = resets(42);
    assert!(r[0] != r[1] && r[1] != r[2]);
}

#[test]
fn rng_is_the_same_sequence_on_every_target() {
    // Fixed by the algorithm (PCG64 seeded through SplitMix64); the constants
    // come from an independent Python transcription of it, and must come out
    // under both cargo test and wasm-pack test.
    let mut rng = Rng::new(0, 0);
    let first: Vec<u64> = (0..3).map(|_| rng.next_u64()).collect();
    assert_eq!(first, RNG_FINGERPRINT);
    let mut rng = Rng::new(123, 4);
    let draws = [
        rng.uniform_f64(),
        rng.uniform(-2.0, 3.0),
        f64::from(rng.uniform_f32()),
        rng.normal(),
    ];
    assert_eq!(bits64(draws), RNG_DRAWS_FINGERPRINT);
}

const RNG_FINGERPRINT: [u64; 3] = [
    10176735181478563847,
    6176714715614204610,
    17949651144280801397,
];
/// 0.060790693774925963, -0.4976752613842237, 0.6741667985916138, 1.0500788571069044
const RNG_DRAWS_FINGERPRINT: [u64; 4] = [
    4588921683302429648,
    13826008977259567744,
    4604247574231121920,
    4607407953922223203,
];

#[test]
fn rng_streams_and_seeds_give_different_sequences() {
    let take = |seed, stream| {
        let mut rng = Rng::new(seed, stream);
        [
            rng.next_u64(),
            rng.next_u64(),
            rng.next_u64(),
            rng.next_u64(),
        ]
    };
    assert_eq!(take(9, 0), take(9, 0));
    let sequences = [
        take(9, 0),
        take(9, 1),
        take(9, 2),
        take(10, 0),
        take(10, 1),
        take(8, 1),
    ];
    for (i, a) in sequences.iter().enumerate() {
        for b in &sequences[i + 1..] {
            assert_ne!(a, b);
        }
    }
}

#[test]
fn rng_uniforms_stay_in_range_and_normal_has_unit_variance() {
    let mut rng = Rng::new(77, 0);
    let n = 20_000;
    let (mut sum, mut sum_sq) = (0.0, 0.0);
    for _ in 0..n {
        let u = rng.uniform_f64();
        assert!((0.0..1.0).contains(&u));
        let f = rng.uniform_f32();
        assert!((0.0..1.0).contains(&f));
        let x = rng.uniform(-3.0, -1.0);
        assert!((-3.0..-1.0).contains(&x));
        let z = rng.normal();
        assert!(z.is_finite());
        sum += z;
        sum_sq += z * z;
    }
    let mean = sum / n as f64;
    let var = sum_sq / n as f64 - mean * mean;
    // Standard errors are about 0.007 (mean) and 0.01 (variance).
    assert!(mean.abs() < 0.03, "mean {mean}");
    assert!((var - 1.0).abs() < 0.05, "variance {var}");
}

#[test]
fn random_seed_gives_fresh_seeds() {
    let a = random_seed().unwrap();
    let b = random_seed().unwrap();
    assert_ne!(a, b);
}

/// Drives a VecEnv and, by hand, one CartPole per env with the same seeds,
/// resetting the twins where the VecEnv should auto-reset; every buffer must
/// agree with the twins at every step.
#[test]
fn vec_env_auto_resets_and_keeps_the_final_observation() {
    let seed = 31;
    let n = 3;
    let mut vec_env = VecEnv::new(n, seed).unwrap();
    assert_eq!(vec_env.num_envs(), n);
    let mut twins: Vec<CartPole> = (0..n as u64).map(|i| CartPole::new(seed + i)).collect();
    let first = vec_env.reset().to_vec();
    for (i, twin) in twins.iter_mut().enumerate() {
        assert_eq!(
            bits(twin.reset()).to_vec(),
            to_bits(&first[i * OBS_DIM..(i + 1) * OBS_DIM])
        );
    }
    let mut returns = vec![0.0f32; n];
    let (mut terminations, mut truncations) = (0, 0);
    let mut rng = Rng::new(seed, 99);
    for _ in 0..1500 {
        // Env 0 balances (so it reaches the time limit); the others act at random (so they fall).
        let actions: Vec<u32> = (0..n)
            .map(|i| {
                if i == 0 {
                    balance(twins[0].state())
                } else {
                    u32::from(rng.uniform_f64() < 0.5)
                }
            })
            .collect();
        vec_env.step(&actions).unwrap();
        for (i, twin) in twins.iter_mut().enumerate() {
            let slot = i * OBS_DIM..(i + 1) * OBS_DIM;
            let step = twin.step(actions[i]).unwrap();
            returns[i] += step.reward;
            assert_eq!(
                bits(step.obs).to_vec(),
                to_bits(&vec_env.final_observations()[slot.clone()])
            );
            assert_eq!(vec_env.rewards()[i], step.reward);
            assert_eq!(vec_env.terminated()[i], step.terminated);
            assert_eq!(vec_env.truncated()[i], step.truncated);
            let next = if step.terminated || step.truncated {
                terminations += usize::from(step.terminated);
                truncations += usize::from(step.truncated && !step.terminated);
                assert_eq!(vec_env.episode_returns()[i], returns[i]);
                assert_eq!(vec_env.episode_lengths()[i], twin.elapsed_steps());
                returns[i] = 0.0;
                twin.reset()
            } else {
                assert_eq!(
                    (vec_env.episode_returns()[i], vec_env.episode_lengths()[i]),
                    (0.0, 0)
                );
                step.obs
            };
            assert_eq!(bits(next).to_vec(), to_bits(&vec_env.observations()[slot]));
            assert_eq!(bits64(vec_env.state(i).unwrap()), bits64(twin.state()));
        }
    }
    assert!(
        truncations >= 2,
        "expected env 0 to reach the time limit, saw {truncations} truncations"
    );
    assert!(
        terminations >= 20,
        "expected the random envs to fall, saw {terminations} terminations"
    );
}

fn to_bits(v: &[f32]) -> Vec<u32> {
    v.iter().map(|x| x.to_bits()).collect()
}

#[test]
fn vec_env_seeds_env_i_with_seed_plus_i_wrapping() {
    let mut vec_env = VecEnv::new(2, u64::MAX).unwrap();
    let obs = vec_env.reset().to_vec();
    assert_eq!(
        to_bits(&obs[..4]),
        bits(CartPole::new(u64::MAX).reset()).to_vec()
    );
    assert_eq!(to_bits(&obs[4..]), bits(CartPole::new(0).reset()).to_vec());
}

#[test]
fn vec_env_rejects_bad_input_and_changes_nothing() {
    assert!(VecEnv::new(0, 1).unwrap_err().0.contains("n_envs"));
    let mut vec_env = VecEnv::new(2, 1).unwrap();
    assert!(vec_env.step(&[0, 1]).unwrap_err().0.contains("reset"));
    vec_env.reset();
    let before = vec_env.observations().to_vec();
    let states_before = [vec_env.state(0).unwrap(), vec_env.state(1).unwrap()].map(bits64);
    let err = vec_env.step(&[0]).unwrap_err();
    assert!(err.0.contains("actions") && err.0.contains('2'), "{err}");
    let err = vec_env.step(&[1, 2]).unwrap_err();
    assert!(err.0.contains("actions[1]"), "{err}");
    assert_eq!(vec_env.observations(), &before[..]);
    assert_eq!(
        [vec_env.state(0).unwrap(), vec_env.state(1).unwrap()].map(bits64),
        states_before
    );
    assert!(vec_env.state(2).unwrap_err().0.contains("env index"));
}
