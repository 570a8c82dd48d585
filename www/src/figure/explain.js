// What the page says about each of its panels ("What am I seeing?") and
// where this playground departs from the tutorial, in the tutorial's names.
// The element's template shows these; README.md's "Differences from the
// tutorial" says the same for readers of the repository. Measured outcomes
// come from the claims `make bench` wrote, never typed here.

import { CLAIMS } from './claims.js';

export const EXPLAIN = {
  cartpole:
    'Env 0, one of the n_envs copies of CartPole the rollouts run, drawn from its state s_t = (x, ẋ, θ, θ̇), with the ' +
    "critic's V(s_t) (the discounted return it expects from here) and the actor's π(left|s_t) and π(right|s_t). " +
    'Healthy: episodes grow longer, the pole stays near upright, and V(s_t) rises towards 1/(1 − γ) as the agent learns to survive. ' +
    'If π sits at 0 or 1 from early on while the pole keeps falling, the entropy has collapsed; if V(s_t) stays near 0 while episodes last, the critic is too slow.',
  reward:
    "Each dot is one finished episode's reward: the steps the pole stayed up, at most 500 (the time limit). The line is " +
    'the mean of the last 100 episodes; 475 counts as solved. Healthy: the mean climbs and stays near 500. ' +
    'A mean that flattens far below while the entropy falls is entropy collapse; a slow creep is a critic too slow to give useful advantages; ' +
    'a climb to 500 and then a sudden crash is the coupling instability.',
  seeds:
    "One seed's curve proves little: the same settings on the next seeds may solve twice as fast, or not at all. " +
    'Run N seeds trains the settings above on seed, seed + 1, …, each in a worker of its own, and draws the mean of each ' +
    "seed's last 100 episodes (the solve test's window) against env steps (thin lines), the median over seeds (the thick line), the middle half of the seeds " +
    '(the dark band) and all of them (the light band). Healthy: a narrow band that reaches 475; a wide one says the result hangs on luck.',
  losses:
    'policy_loss L_π = −mean(log π(a_t|s_t)·Â_t) over the batch (left axis) and value_loss L_V = mean((R_t − V(s_t))²) ' +
    '(right axis), two of the three terms of L = L_π + c1·L_V − c2·H. With normalised advantages L_π stays near 0 and says little on its own; ' +
    'L_V falls, rises again as episodes (and so returns) grow, then settles. A value_loss that never comes down is a critic that is not learning; ' +
    'spikes far above its usual size, unclipped into a shared trunk, are what the coupling instability crashes on.',
  entropy:
    "The policy's entropy H = mean over the batch of −Σ_a π(a|s)·log π(a|s), at most ln 2 ≈ 0.69 nats for two actions " +
    '(a coin flip) and 0 for a policy that always does the same thing. Healthy: it starts near ln 2 and drifts down as the reward rises. ' +
    'Entropy collapse is a fall to near 0 while the reward is still low: the actor stopped exploring before it learned.',
  entropy_coef:
    'entropy_coef is c2, the weight of the entropy bonus in L = L_π + c1·L_V − c2·H: the larger it is, the more each update pays the ' +
    'actor for keeping both actions likely. With entropy_coef_final and entropy_decay_steps set, it falls linearly from entropy_coef to ' +
    'entropy_coef_final over that many env steps and then stays there; without them it is the same at every update.',
  grad_norm:
    'The norm ‖∇L‖ of the whole gradient of L, measured before clipping to max_grad_norm. Healthy: it stays within a ' +
    'factor of ten or so of its usual size. Spikes of hundreds or thousands, unclipped, are what rewrites a shared trunk in the coupling ' +
    'instability; a gradient that shrinks to almost 0 early comes with entropy collapse (nothing left to learn from). ' +
    'The dashed line is max_grad_norm, where it is near enough to clip anything; grad_clip_fraction, on the right axis, is the share ' +
    'of the last 100 optimiser steps it scaled down (each of the critic_updates + 1 steps counts). Near 1 for long, clipping sets every step\'s size.',
  sps:
    'Env steps per second of training, measured in the worker over wall-clock time, at the speed chosen above. ' +
    'At "real time" env 0 moves at 50 steps per second (τ = 0.02 s); at max the trainer runs flat out. ' +
    'Dips are the machine being busy, not the agent learning worse.',
  compare:
    "The 100-episode mean reward of this A2C run and of an A3C run of the same settings and seed, at equal env steps. A3C's " +
    'workers each compute their gradient on parameters copied when they started, so a gradient is up to workers − 1 updates stale; ' +
    "A2C's are always fresh. Healthy: both learn; stale gradients make A3C's curve noisier or slower, more so with more workers.",
  scatter:
    "The critic's report card: each point is one step s_t of a recently finished episode, V(s_t) predicted against G_t, " +
    'the discounted return that followed. On y = x the critic is perfect; the scatter explained variance 1 − Var(G − V)/Var(G) is 1 then, ' +
    '0 for a critic no better than the mean, and far below 0 once solved, when every return is nearly the same and small errors outweigh Var(G): ' +
    'read the distance from y = x then. An episode cut by the time limit has its return completed past the limit (hollow squares), ' +
    'so a solved agent still shows its critic. A flat row of points near V = 0 is a critic too slow; points far above or below the line after a crash are the coupling instability.',
  diagnostics:
    'The batch explained variance 1 − Var(R_t − V(s_t))/Var(R_t) of each update, and grad_cosine, the cosine between the gradients ' +
    'of L_π − c2·H and of c1·L_V on the parameters the actor and critic share. Healthy: the explained variance climbs towards 1 and the ' +
    'cosine stays near 0. Near 0 for long while the episodes are short: a critic too slow. Once solved (the dotted line), the returns ' +
    'barely vary, so it swings to 0 and below even for a good critic: read the scatter then. A cosine near −1: the two heads pull the ' +
    'shared trunk apart (not so at the coupling preset\'s crash: see its note). pg_variance, the spread of the policy gradient over four parts of the ' +
    'batch, is largest for REINFORCE, smaller with a baseline, smaller again with A2C. With critic_updates > 1 each layer has two bars: ' +
    "the policy step's and the last value step's.",
  maps:
    "What the networks have learned over a slice of the state space: V(s) (left) and π(right|s) (right) for every (θ, θ̇) with x and ẋ held " +
    'at the sliders, or every (x, ẋ) with θ and θ̇ held; the ring is env 0 now. Healthy: V is highest around upright and still, and π(right) ' +
    'forms a boundary, pushing right when the pole leans or falls to the right (θ, θ̇ > 0). A V that is flat everywhere is a critic too slow; π at 0 ' +
    'or 1 everywhere, with no boundary, is entropy collapse.',
  update:
    "The last update's batch, one row per step t: the state s_t, the action a_t, the reward r_t, V(s_t), the TD error " +
    'δ_t = r_t + γ·V(s_{t+1})·(1 − terminated) − V(s_t), the GAE advantage Â_t = δ_t + γλ·Â_{t+1} (reset at each episode end), its normalised ' +
    'value, the return R_t = Â_t + V(s_t) the critic learns, and log π(a_t|s_t). Healthy: δ_t and Â_t are small and of both signs; a critic too slow ' +
    'shows R_t far from V(s_t) in every row; with entropy collapse log π(a_t|s_t) is about 0 everywhere (every action certain). ' +
    'With advantage mc or mc_baseline the batch is one whole episode per env, each env\'s rows its episode from t = 0: R_t is G_t, ' +
    'the discounted return to the episode\'s end, and Â_t is G_t (REINFORCE) or G_t − V(s_t) (with baseline); δ_t is shown for comparison.',
};

// How the tutorial's settings (preset seed) fare against its promise, in
// the numbers of the last `make bench`.
function tutorialSettings() {
  const seeds = claim('learning.seed.seeds');
  const solved = claim('learning.seed.solved');
  const steps = claim('learning.steps');
  const solves = solved === '0' ? `no seed solves (0 of ${seeds})` : `${solved} of ${seeds} seeds solve`;
  return {
    title: solved === '0' ? `The tutorial's settings do not solve CartPole in ${steps} steps` : `The tutorial's settings solve CartPole in ${solved} of ${seeds} seeds`,
    text: `The tutorial promises about 500 within 100,000–200,000 steps with its settings (preset seed). Measured over ${seeds} seeds, ` +
      `its 100-episode mean reward at ${steps} steps is ${claim('learning.seed.final_min')}–${claim('learning.seed.final_max')}, and ${solves}. ` +
      `The preset fast solves ${claim('learning.fast.solved')} of ${claim('learning.fast.seeds')} seeds, in a median of ${claim('learning.fast.solve_median')} env steps ` +
      '(a 100-episode mean of 475).',
  };
}

// A measured outcome as the texts write it; a name the last `make bench` did not write is a bug.
function claim(name) {
  if (!Object.hasOwn(CLAIMS, name)) throw new Error(`no claim "${name}" in bench/claims.json: run make bench`);
  return CLAIMS[name];
}

// Where this playground departs from the tutorial, and why.
export const DIFFERENCES = [
  {
    title: 'GAE runs per environment',
    text: "The tutorial's vectorised loop runs GAE over one flat list of every environment's steps, so the \"next\" value of a step " +
      "is another environment's, and the vectorised bootstrap value does not fit that list (the code stops with a shape error). " +
      'Here Â_t runs over each environment\'s own steps, reset at each of its episode ends.',
  },
  {
    title: 'Time-outs are bootstrapped',
    text: 'An episode cut by the 500-step time limit did not fail, so its last advantage bootstraps from V of the final observation ' +
      "instead of treating the cut as a fall. The setting bootstrap_truncated (on by default) switches this; off, it shows the tutorial's treatment.",
  },
  {
    title: 'grad_cosine on the shared parameters, from two backward passes',
    text: "The tutorial's snippet takes the cosine between the policy head's and the value head's gradients, which have different sizes. " +
      'Here the gradients of L_π − c2·H and of c1·L_V come from two separate backward passes and are compared on the parameters both reach (the shared trunk).',
  },
  {
    title: 'Orthogonal initialisation everywhere',
    text: "The tutorial initialises only its shared network orthogonally (gain √2, heads 0.01 and 1) and leaves its separate and hybrid " +
      "networks at PyTorch's default. Here all three architectures start from that orthogonal initialisation, so comparing them compares architectures, not initialisations.",
  },
  tutorialSettings(),
];

const ESCAPES = { '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;' };
const escape = (text) => text.replace(/[&<>"]/g, (c) => ESCAPES[c]);

// The "What am I seeing?" disclosure of panel `id`, as markup.
export function explainHtml(id) {
  if (!Object.hasOwn(EXPLAIN, id)) throw new Error(`no explanation for panel "${id}"`);
  return `<details class="explain" data-explain="${id}"><summary>What am I seeing?</summary><p>${escape(EXPLAIN[id])}</p></details>`;
}

// The differences from the tutorial, as markup.
export function differencesHtml() {
  return DIFFERENCES.map((d) => `<dt>${escape(d.title)}</dt><dd>${escape(d.text)}</dd>`).join('');
}
