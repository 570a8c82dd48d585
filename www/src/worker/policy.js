// The current policy in one CartPole, one step at a time and with no
// learning: "watch" lets the agent act (greedy or sampled), "play" lets the
// arrow keys act, and a poke pushes the pole mid-episode in either. The
// worker calls step() 50 times a second; each step gives one env-0 trace row
// (protocol.js's TRACE layout), so the page draws it like training.

import { TRACE, TRACE_WIDTH, FLAG_TERMINATED, FLAG_TRUNCATED } from './protocol.js';

// How hard a poke pushes the pole, in rad/s added to theta_dot: about what a
// pushed cart gives it in a few steps, enough to see the agent catch it.
export const POKE_THETA_DOT = 0.6;

export const MODES = ['watch', 'play'];

export class PolicyPlayer {
  // env, agentEnv: CartPoles ({reset, step, state, setState}); agentEnv replays
  // your start state with the agent in charge, for the score to beat.
  // forward(obs: Float32Array(4)) → {probs, values}; random() → [0, 1).
  // maxSteps: CartPole-v1's time limit (the trainer's maxEpisodeSteps()),
  // counted here, since a poke's setState restarts the env's own count.
  constructor({ env, agentEnv, forward, maxSteps, random = Math.random }) {
    this.env = env;
    this.agentEnv = agentEnv;
    this.forward = forward;
    this.maxSteps = maxSteps;
    this.random = random;
    this.mode = null;
    this.greedy = true;
    this.key = null;
    this.alternate = 0;
    this.episode = 0;
  }

  start(mode, greedy = true) {
    if (!MODES.includes(mode)) throw new Error(`policy mode must be one of ${MODES.map((m) => `"${m}"`).join(', ')}, got "${mode}"`);
    this.mode = mode;
    this.greedy = greedy;
    this.key = null;
    this.newEpisode();
  }

  // The arrow key held down: 0 pushes the cart left, 1 right, null none.
  setKey(action) {
    this.key = action;
  }

  // direction +1 swings the pole to the right (theta_dot up), −1 to the left.
  poke(direction) {
    const state = Array.from(this.env.state());
    state[3] += Math.sign(direction) * POKE_THETA_DOT;
    this.env.setState(state);
    this.obs = Float32Array.from(state);
  }

  // One env step. Returns {row, ended}: ended is null, or when the episode
  // just ended {episode, ret, fell, agentRet} (agentRet: in "play", what the
  // greedy agent scores from the same start state; otherwise null).
  step() {
    const { probs, values } = this.forward(this.obs);
    const action = this.mode === 'play' ? this.humanAction() : this.agentAction(probs);
    const s = this.obs;
    const result = this.env.step(action);
    this.steps += 1;
    this.ret += result.reward;
    const fell = result.terminated;
    const flag = fell ? FLAG_TERMINATED : result.truncated || this.steps >= this.maxSteps ? FLAG_TRUNCATED : 0;
    const row = new Float32Array(TRACE_WIDTH);
    row.set(s.subarray(0, 4), TRACE.x);
    row[TRACE.p_left] = probs[0];
    row[TRACE.p_right] = probs[1];
    row[TRACE.value] = values[0];
    row[TRACE.flag] = flag;
    row[TRACE.episode] = this.episode;
    row[TRACE.ret] = this.ret;
    this.obs = result.obs;
    if (flag === 0) return { row, ended: null };
    const ended = { episode: this.episode, ret: this.ret, fell, agentRet: this.mode === 'play' ? this.agentReturn(this.startState) : null };
    this.newEpisode();
    return { row, ended };
  }

  newEpisode() {
    this.obs = this.env.reset();
    this.startState = Array.from(this.env.state());
    this.episode += 1;
    this.steps = 0;
    this.ret = 0;
  }

  agentAction(probs) {
    if (this.greedy) return probs[1] > probs[0] ? 1 : 0;
    return this.random() < probs[1] ? 1 : 0;
  }

  // CartPole has no "do nothing": with no key held the cart is pushed left
  // and right in turn, which on average is no push.
  humanAction() {
    if (this.key !== null) return this.key;
    this.alternate ^= 1;
    return this.alternate;
  }

  // The greedy agent's return from `state`, played out at once.
  agentReturn(state) {
    this.agentEnv.setState(state);
    let obs = Float32Array.from(state);
    let ret = 0;
    for (let t = 0; t < this.maxSteps; t++) {
      const { probs } = this.forward(obs);
      const result = this.agentEnv.step(probs[1] > probs[0] ? 1 : 0);
      ret += result.reward;
      obs = result.obs;
      if (result.terminated || result.truncated) break;
    }
    return ret;
  }
}
