//! The return of an episode the time limit cut, completed: the episode goes
//! on past the limit with the current policy, on a copy of the env that
//! training never sees and with its own seeded action stream, until the pole
//! falls or the discount γ^k drops below [`TOLERANCE`]. The value-vs-return
//! scatter plots V(s_t) against this completed return, so that a solved agent,
//! whose every episode ends at the limit, still shows how well V predicts.
use crate::autodiff::Tape;
use crate::categorical;
use crate::env::{CartPole, MAX_EPISODE_STEPS, OBS_DIM};
use crate::nn::{ActorCritic, N_ACTIONS};
use crate::rng::{streams, Rng};

/// The continuation stops once γ^k is below this: what it leaves out is at
/// most γ^k/(1 − γ) of reward, 0.1 for γ = 0.99.
pub const TOLERANCE: f64 = 1e-3;
/// And after this many steps in any case (γ close to 1 would need more).
pub const MAX_STEPS: u32 = 10 * MAX_EPISODE_STEPS;

/// Σ_k γ^k·r_{T+k} of the continuation of each episode, from the state it
/// ended in and with actions sampled from `Rng::new(seed,
/// streams::completion(episode))`, all episodes stepped together (one
/// batched forward pass per step) on `tape`.
pub fn completed_returns(net: &ActorCritic, tape: &mut Tape, seed: u64, gamma: f64, episodes: &[([f64; OBS_DIM], u64)]) -> Vec<f64> {
    let mut envs: Vec<CartPole> = episodes
        .iter()
        .map(|(state, _)| {
            let mut env = CartPole::new(seed);
            env.set_state(state).expect("an env's own state is 4 finite numbers");
            env
        })
        .collect();
    let mut rngs: Vec<Rng> = episodes.iter().map(|&(_, episode)| Rng::new(seed, streams::completion(episode))).collect();
    let mut returns = vec![0.0; episodes.len()];
    let mut running: Vec<usize> = (0..episodes.len()).collect();
    let mut obs = Vec::with_capacity(episodes.len() * OBS_DIM);
    let mut discount = 1.0;
    for _ in 0..MAX_STEPS {
        if discount < TOLERANCE || running.is_empty() {
            break;
        }
        obs.clear();
        for &i in &running {
            obs.extend(envs[i].state().map(|s| s as f32));
        }
        let mut g = tape.graph(&net.params);
        let x = g.input(OBS_DIM, running.len(), &obs);
        let (logits, _) = net.record(&mut g, x);
        let log_probs = g.log_softmax(logits);
        let log_probs = g.value(log_probs).as_slice();
        // `retain` visits the running episodes in order, sample k after sample k − 1.
        let mut k = 0;
        running.retain(|&i| {
            let action = categorical::sample(&log_probs[k * N_ACTIONS..(k + 1) * N_ACTIONS], &mut rngs[i]);
            k += 1;
            let env = &mut envs[i];
            let step = env.step(action as u32).expect("a running env takes action 0 or 1");
            returns[i] += discount * step.reward as f64;
            if step.truncated && !step.terminated {
                // The copy has a time limit of its own; the continuation has none.
                let state = env.state();
                env.set_state(&state).expect("an env's own state is 4 finite numbers");
            }
            !step.terminated
        });
        discount *= gamma;
    }
    returns
}
