//! Every preset: its values beside the page's title, summary and lesson.
use super::{Lesson, Preset, PresetNote};
use crate::a2c::config::{AdvantageKind, Config, NetworkConfig, OptimizerKind};
use crate::nn::{Activation, Architecture};

/// The version of the presets' values. A run link made from a preset stores
/// only the keys that differ from it, so it replays exactly only while the
/// preset keeps its values: any change to an existing preset's values must
/// bump this, and links carrying an older version then say they cannot
/// replay instead of running something else. Adding a preset, or changing
/// its text, needs no bump.
///
/// 2: `critic-too-slow`'s critic learns at 1e-6 (it was 1e-5, at which some
/// seeds learned well enough to pass a 100-episode mean of 200).
/// 3: `entropy-collapse` (and so its remedy) has ReLU units and an actor at
/// 3e-2 (it was tanh at 1.5e-2, from which half the seeds recovered and
/// solved); `coupling-instability` (and so its remedy) learns at 2.5e-3 with
/// no entropy bonus and counts time-outs as failures (at 3e-3, bonus 0.01
/// and bootstrapped time-outs, two seeds in ten never crashed).
/// 4: `coupling-instability` (and so its remedy) runs 64 envs (it was 8, with
/// which most seeds crashed only after the page's first minute at its default
/// speed, and some never in 300,000 steps): the page shows eight times the
/// env steps a second, and every seed crashes within that minute.
pub const PRESETS_VERSION: u32 = 4;

const fn preset(
    name: &'static str,
    title: &'static str,
    summary: &'static str,
    lesson: Option<&'static Lesson>,
    values: fn() -> Config,
) -> Preset {
    Preset {
        name,
        note: PresetNote {
            title,
            summary,
            lesson,
        },
        values,
    }
}

/// Every preset, in the order the page's menu lists them.
pub(super) const PRESETS: &[Preset] = &[
    FAST,
    SEED,
    SB3,
    ONLINE,
    ENTROPY_COLLAPSE,
    ENTROPY_COLLAPSE_FIXED,
    CRITIC_TOO_SLOW,
    CRITIC_TOO_SLOW_FIXED,
    CRITIC_TOO_FAST,
    CRITIC_TOO_FAST_FIXED,
    COUPLING_INSTABILITY,
    COUPLING_INSTABILITY_FIXED,
    ENTROPY_COLLAPSE_BONUS,
    REINFORCE,
    REINFORCE_BASELINE,
];

/// The tutorial's settings, [`Config::default`].
const SEED: Preset = preset(
    "seed",
    "The tutorial's settings",
    "The tutorial's A2C: one shared 256-unit ReLU network, Adam at lr 3e-4, 8 envs × 5 steps per update, \
     c1 0.5, c2 0.01, gradients clipped at 0.5.",
    None,
    Config::default,
);

/// rl-baselines3-zoo's CartPole-v1 settings (`n_envs: 8, ent_coef: 0.0`, the
/// rest Stable-Baselines3's A2C defaults): RMSprop alpha 0.99, eps 1e-5,
/// n_steps 5, γ 0.99, c1 0.5, clip 0.5. SB3 bootstraps on time-outs, so
/// `bootstrap_truncated` stays on.
const SB3: Preset = preset(
    "sb3",
    "Stable-Baselines3's A2C",
    "Stable-Baselines3's A2C with the RL Zoo's CartPole settings: separate 64-unit tanh networks, RMSprop at \
     lr 7e-4, no entropy bonus, no advantage normalisation.",
    None,
    || Config {
        lr: 7e-4,
        optimizer: OptimizerKind::RmsProp,
        rmsprop_alpha: 0.99,
        rmsprop_eps: 1e-5,
        gae_lambda: 1.0,
        entropy_coef: 0.0,
        normalize_advantage: false,
        network: network(Architecture::Separate, 64, Activation::Tanh),
        ..Config::default()
    },
);

/// Found with the learning benchmark over seeds 0–29: it solves in about
/// half the steps `sb3` needs, and all 30 seeds were still solved at
/// 200,000 steps.
const FAST: Preset = preset(
    "fast",
    "Fast",
    "Stable-Baselines3's A2C with new settings, found by a search over many settings and seeds \
     for those that solve CartPole in the fewest env steps.",
    None,
    || Config {
        n_envs: 12,
        n_steps: 4,
        lr: 1.5e-3,
        gamma: 0.98,
        gae_lambda: 0.95,
        value_coef: 0.25,
        max_grad_norm: 0.25,
        ..SB3.config()
    },
);

/// The tutorial's per-step loop: one-step TD advantages.
const ONLINE: Preset = preset(
    "online",
    "Online actor-critic",
    "The tutorial's first loop: one environment and an update after every single step, the actor at lr 1e-4 \
     and the critic at 1e-3. One transition makes a noisy gradient, so it learns far more slowly than the batched \
     presets. Advantage normalisation is off: on a batch of one it would turn every advantage into 0.",
    None,
    || Config {
        n_envs: 1,
        n_steps: 1,
        normalize_advantage: false,
        lr: 1e-4,
        critic_lr: Some(1e-3),
        network: network(Architecture::Separate, 64, Activation::Tanh),
        ..Config::default()
    },
);

// The failure modes of the tutorial, each with its remedy, on small networks:
// the failures show at this size, and they train fast enough to watch live in
// a browser tab. The criteria they meet are measured in bench/failure_modes.md.

const ENTROPY_COLLAPSE_SYMPTOM: &str = "The entropy drops below 0.1 early, after {failure_modes.entropy-collapse.entropy_0_1_at.min} \
    to {failure_modes.entropy-collapse.entropy_0_1_at.max} steps over {failure_modes.entropy-collapse.seeds} seeds (within \
    {failure_modes.entropy-collapse.entropy_0_1_at.seconds.max} s of Train at the page's default speed), while the \
    100-episode mean is still low ({failure_modes.entropy-collapse.100_ep_mean_then.min} to \
    {failure_modes.entropy-collapse.100_ep_mean_then.max}), and then the reward stops improving: the mean is \
    {failure_modes.entropy-collapse.100_ep_mean_at_200k.min} to {failure_modes.entropy-collapse.100_ep_mean_at_200k.max} at \
    200,000 steps. The policy has settled on one action per state (often one action everywhere) before it found good ones.";

const ENTROPY_COLLAPSE_CAUSE: &str = "There is no entropy bonus and the actor learns at 3e-2, a hundred times the \
    tutorial's 3e-4. Adam's steps have about the size of the learning rate whatever the gradient, so a few dozen updates \
    push the two logits far apart. Once π(a|s) is close to 1 the other action is hardly ever tried, and the expected \
    gradient that could change the choice shrinks with its probability: the policy keeps what it had when exploration \
    stopped.";

const ENTROPY_COLLAPSE_LESSON: Lesson = Lesson {
    symptom: ENTROPY_COLLAPSE_SYMPTOM,
    cause: ENTROPY_COLLAPSE_CAUSE,
    remedy: "Same learning rate, plus an entropy schedule: the coefficient starts at 0.5, strong enough to hold the \
        entropy up while the policy is still learning, and falls linearly to 0 over 200,000 steps, so that the policy can \
        become nearly deterministic once it is good.",
    remedy_shows: "The entropy stays above 0.2 while the reward climbs (its lowest before the mean passes 400 is \
        {failure_modes.entropy-collapse-fixed.min_entropy_before.min} to {failure_modes.entropy-collapse-fixed.min_entropy_before.max}), \
        and the 100-episode mean passes 400 after {failure_modes.entropy-collapse-fixed.100_ep_mean_400_at.min} to \
        {failure_modes.entropy-collapse-fixed.100_ep_mean_400_at.max} steps \
        ({failure_modes.entropy-collapse-fixed.100_ep_mean_400_at.seconds.min} to \
        {failure_modes.entropy-collapse-fixed.100_ep_mean_400_at.seconds.max} s at the page's default speed); only then, as the coefficient keeps falling, does \
        the policy become nearly deterministic. {failure_modes.entropy-collapse-fixed.met} of \
        {failure_modes.entropy-collapse-fixed.seeds} seeds pass 400 by 200,000 steps with the entropy above 0.2, and those that solve (a 100-episode \
        mean of 475) do so after {failure_modes.entropy-collapse-fixed.solved_at.min} to \
        {failure_modes.entropy-collapse-fixed.solved_at.max} steps.",
    failure_preset: "entropy-collapse",
    remedy_preset: "entropy-collapse-fixed",
};

const ENTROPY_COLLAPSE: Preset = preset(
    "entropy-collapse",
    "Entropy collapse",
    "No entropy bonus and a fast actor: watch the entropy fall to near 0 while the reward is still low.",
    Some(&ENTROPY_COLLAPSE_LESSON),
    || Config {
        actor_lr: Some(3e-2),
        entropy_coef: 0.0,
        network: network(Architecture::Separate, 64, Activation::Relu),
        ..CRITIC_TOO_SLOW_FIXED.config()
    },
);

const ENTROPY_COLLAPSE_FIXED: Preset = preset(
    "entropy-collapse-fixed",
    "Entropy collapse, remedied",
    "The same agent with an entropy coefficient going from 0.5 down to 0 over 200,000 steps.",
    Some(&ENTROPY_COLLAPSE_LESSON),
    || Config {
        entropy_coef: 0.5,
        entropy_coef_final: Some(0.0),
        entropy_decay_steps: 200_000,
        ..ENTROPY_COLLAPSE.config()
    },
);

/// The tutorial's first solution to entropy collapse, beside the schedule.
const ENTROPY_COLLAPSE_BONUS_LESSON: Lesson = Lesson {
    symptom: ENTROPY_COLLAPSE_SYMPTOM,
    cause: ENTROPY_COLLAPSE_CAUSE,
    remedy: "The tutorial's first solution: the same fast actor with a constant entropy bonus, entropy_coef 0.05 \
        (five times the tutorial's 0.01). The loss subtracts c2·H, so every update pays the actor for keeping both actions \
        likely, from the first step to the last.",
    remedy_shows: "It does not cure this collapse: {failure_modes.entropy-collapse-bonus.met} of \
        {failure_modes.entropy-collapse-bonus.seeds} seeds do what the schedule does (keep the entropy above 0.2 until the \
        100-episode mean passes 400, by 200,000 steps); the entropy falls as low as \
        {failure_modes.entropy-collapse-bonus.min_entropy_before.min}, where the schedule solves in \
        {failure_modes.entropy-collapse-fixed.solved_at.min} to {failure_modes.entropy-collapse-fixed.solved_at.max} steps. Once \
        π(a|s) is saturated, the entropy's gradient vanishes with it, so a small bonus cannot pull the policy back; the \
        schedule's 0.5 holds the entropy up before the logits run apart.",
    failure_preset: "entropy-collapse",
    remedy_preset: "entropy-collapse-bonus",
};

const ENTROPY_COLLAPSE_BONUS: Preset = preset(
    "entropy-collapse-bonus",
    "Entropy collapse, constant bonus",
    "The same agent with a constant entropy bonus of 0.05, the tutorial's first fix: at this actor step it does not \
     prevent the collapse.",
    Some(&ENTROPY_COLLAPSE_BONUS_LESSON),
    || Config {
        entropy_coef: 0.05,
        ..ENTROPY_COLLAPSE.config()
    },
);

const CRITIC_TOO_SLOW_LESSON: Lesson = Lesson {
    symptom: "The explained variance stays near 0 (its mean over 40,000–50,000 steps is \
        {failure_modes.critic-too-slow.mean_explained_variance_40k_50k.min} to \
        {failure_modes.critic-too-slow.mean_explained_variance_40k_50k.max}) and the value loss does not come down: V(s) says \
        nothing about the returns that follow, and the reward creeps up far more slowly than with a working critic (a \
        100-episode mean of {failure_modes.critic-too-slow.100_ep_mean_at_200k.min} to \
        {failure_modes.critic-too-slow.100_ep_mean_at_200k.max} at 200,000 steps).",
    cause: "The critic learns at 1e-6, three hundred times slower than the actor, with one step per update, so V stays near \
        its starting value of about 0. The returns are built from the critic too (GAE adds V of the state where the \
        rollout stops), so with V near 0 they count only the 8 rewards inside the rollout: the actor learns with an \
        8-step horizon and a baseline that removes none of the variance.",
    remedy: "The tutorial's first two strategies: the critic learns at 1e-3, about three times the actor's 3e-4, \
        and takes five steps on each batch before the actor's one. V then tracks the returns, and bootstrapping from it \
        carries reward from beyond the rollout.",
    remedy_shows: "The explained variance averages {failure_modes.critic-too-slow-fixed.mean_explained_variance_40k_50k.min} to \
        {failure_modes.critic-too-slow-fixed.mean_explained_variance_40k_50k.max} over 40,000–50,000 steps and the value loss \
        follows the returns: V(s) predicts what follows, and the agent solves after \
        {failure_modes.critic-too-slow-fixed.solved_at.min} to {failure_modes.critic-too-slow-fixed.solved_at.max} steps \
        ({failure_modes.critic-too-slow-fixed.solved_at.seconds.min} to {failure_modes.critic-too-slow-fixed.solved_at.seconds.max} s \
        at the page's default speed).",
    failure_preset: "critic-too-slow",
    remedy_preset: "critic-too-slow-fixed",
};

const CRITIC_TOO_SLOW: Preset = preset(
    "critic-too-slow",
    "Critic too slow",
    "The critic learns at 1e-6: watch the explained variance stay near 0 and the reward creep.",
    Some(&CRITIC_TOO_SLOW_LESSON),
    || Config {
        critic_lr: Some(1e-6),
        critic_updates: 1,
        ..CRITIC_TOO_SLOW_FIXED.config()
    },
);

/// A healthy agent to build the lessons on; 16 envs × 8 steps make a batch
/// large enough that its explained variance means something.
const CRITIC_TOO_SLOW_FIXED: Preset = preset(
    "critic-too-slow-fixed",
    "Critic too slow, remedied",
    "The critic at 1e-3 with five critic steps per update; the entropy presets build on these settings too.",
    Some(&CRITIC_TOO_SLOW_LESSON),
    || Config {
        n_envs: 16,
        n_steps: 8,
        critic_lr: Some(1e-3),
        critic_updates: 5,
        network: network(Architecture::Separate, 64, Activation::Tanh),
        ..Config::default()
    },
);

const CRITIC_TOO_FAST_LESSON: Lesson = Lesson {
    symptom: "The explained variance climbs (its mean over 20,000–50,000 steps is \
        {failure_modes.critic-too-fast.mean_explained_variance_20k_50k.min} to \
        {failure_modes.critic-too-fast.mean_explained_variance_20k_50k.max}): the critic predicts the returns of the policy it \
        sees. Yet the actor stays random: the entropy stays at or above {failure_modes.critic-too-fast.min_entropy_to_50k.min}, \
        close to the ln 2 ≈ 0.69 of a coin toss, and the 100-episode mean is \
        {failure_modes.critic-too-fast.100_ep_mean_at_50k.min} to {failure_modes.critic-too-fast.100_ep_mean_at_50k.max} at \
        50,000 steps, while \"Fast\", the same agent with the critic's loss weighted as usual, solves in a median of \
        {learning.fast.solve_median} steps.",
    cause: "One optimiser step moves both networks on the whole loss L_π + c1·L_V, and its gradient is clipped to a \
        norm of 0.25 as one vector. With c1 at 10,000 the critic's part of that gradient dwarfs the actor's, so \
        clipping scales every gradient down by as much as the critic's needs. RMSprop divides each gradient by its own running size plus a small ε of 1e-5, so the critic still steps at \
        its full learning rate; what is left of the actor's gradient is far smaller than that ε, so it is divided by \
        about ε rather than by its own size, and the actor's weights hardly move. Each update goes almost wholly to the critic: it learns the \
        value of the random policy well, and the policy it judges never changes. No setting of the actor's is touched; \
        the critic's share of the step starves it.",
    remedy: "The tutorial's second strategy: five steps on c1·L_V, then one on L_π (critic_updates 5). Each step clips \
        its own gradient, so the actor's is no longer scaled down by the critic's; c1 stays at 10,000, which under RMSprop \
        leaves the critic's own steps as they were.",
    remedy_shows: "The actor learns at once: the entropy falls as the reward climbs, and it solves after \
        {failure_modes.critic-too-fast-fixed.solved_at.min} to {failure_modes.critic-too-fast-fixed.solved_at.max} steps (median \
        {failure_modes.critic-too-fast-fixed.solved_at.median}, {failure_modes.critic-too-fast-fixed.solved_at.seconds.median} s at \
        the page's default speed), where \"Fast\" itself takes {learning.fast.solve_min} to \
        {learning.fast.solve_max} (median {learning.fast.solve_median}).",
    failure_preset: "critic-too-fast",
    remedy_preset: "critic-too-fast-fixed",
};

/// Only the critic's side differs from `fast`: the weight of its loss here,
/// and its steps in the remedy.
const CRITIC_TOO_FAST: Preset = preset(
    "critic-too-fast",
    "Critic too fast",
    "The critic's loss weighted 10,000 times in the one clipped step it shares with the actor: watch the explained \
     variance rise while the entropy stays near 0.69 and the reward low.",
    Some(&CRITIC_TOO_FAST_LESSON),
    || Config {
        value_coef: 10_000.0,
        ..FAST.config()
    },
);

const CRITIC_TOO_FAST_FIXED: Preset = preset(
    "critic-too-fast-fixed",
    "Critic too fast, remedied",
    "The same weight, with the critic's five steps taken apart from the actor's one: the actor's step is clipped on \
     its own, and it learns.",
    Some(&CRITIC_TOO_FAST_LESSON),
    || Config {
        critic_updates: 5,
        ..CRITIC_TOO_FAST.config()
    },
);

const COUPLING_INSTABILITY_LESSON: Lesson = Lesson {
    symptom: "The reward climbs to the 500-step limit or near it, then crashes: episodes that had lasted 400 steps or \
        more on average last 150 or fewer, {failure_modes.coupling-instability.s_after_train_at_the_page_s_speed.min} to \
        {failure_modes.coupling-instability.s_after_train_at_the_page_s_speed.max} s after Train at the page's default speed \
        over {failure_modes.coupling-instability.seeds} seeds (the page's seed: \
        {failure_modes.coupling-instability.s_after_train_at_the_page_s_speed.page} s), and the 100-episode mean drops with \
        them. From 4 s to 1 s before that fall most updates have a small value loss and a gradient norm of a few tens \
        (medians of {failure_modes.coupling-instability.signature.value_loss.median.before.min} to \
        {failure_modes.coupling-instability.signature.value_loss.median.before.max} and of \
        {failure_modes.coupling-instability.signature.grad_norm.median.before.min} to \
        {failure_modes.coupling-instability.signature.grad_norm.median.before.max} over the seeds), with single updates far \
        above (peaks of {failure_modes.coupling-instability.signature.value_loss.highest.before.min} to \
        {failure_modes.coupling-instability.signature.value_loss.highest.before.max} and of \
        {failure_modes.coupling-instability.signature.grad_norm.highest.before.min} to \
        {failure_modes.coupling-instability.signature.grad_norm.highest.before.max}). In the last second before the fall the \
        gradient norm's 90th percentile is higher than before in \
        {failure_modes.coupling-instability.signature.grad_norm.90th_percentile.higher} of the \
        {failure_modes.coupling-instability.signature.falling} seeds that fall \
        ({failure_modes.coupling-instability.signature.grad_norm.90th_percentile.around.min} to \
        {failure_modes.coupling-instability.signature.grad_norm.90th_percentile.around.max}, against \
        {failure_modes.coupling-instability.signature.grad_norm.90th_percentile.before.min} to \
        {failure_modes.coupling-instability.signature.grad_norm.90th_percentile.before.max}), with peaks of up to \
        {failure_modes.coupling-instability.signature.grad_norm.highest.around.max}, and the explained variance's median is \
        higher than before in only {failure_modes.coupling-instability.signature.explained_variance.median.higher} of them.",
    cause: "Actor and critic are two heads on one trunk of 128 ReLU units, trained at lr 2.5e-3 (about eight times the \
        tutorial's) with neither gradient clipping nor an entropy bonus, on 64 envs × 5 steps, and, as in the tutorial's \
        code, the 500-step time-out counts as a failure. So V must predict a return of 0 at the time-out from a state that \
        looks like those from which the episode goes on, worth up to 1/(1 − γ) = 100, and the better the policy, the more of \
        its batches hold such a surprise. The gradient of that value loss goes unclipped into the shared trunk and rewrites \
        the features the policy head reads, so the actor loses what it had learned. The diagnostic grad_cosine, the cosine \
        between the actor's and the critic's gradients on the shared weights, does not pick out the crash here: in the last \
        second before the fall its readings stay between \
        {failure_modes.coupling-instability.signature.grad_cosine.lowest.around.min} and \
        {failure_modes.coupling-instability.signature.grad_cosine.highest.around.max}, much as from 4 s to 1 s before \
        ({failure_modes.coupling-instability.signature.grad_cosine.lowest.before.min} to \
        {failure_modes.coupling-instability.signature.grad_cosine.highest.before.max}), and its median is higher in the last \
        second in {failure_modes.coupling-instability.signature.grad_cosine.median.higher} of the \
        {failure_modes.coupling-instability.signature.falling} seeds.",
    remedy: "Separate actor and critic networks of the same size, so no weight receives both gradients; the gradient \
        norm clipped at 0.5, so no single update moves far; and lr 1e-4. A separate critic at 1e-4 learns too slowly to \
        be a useful baseline (see \"Critic too slow\"), so the critic gets 1e-3 and five steps per update.",
    remedy_shows: "The reward climbs to the 500-step limit, solved after \
        {failure_modes.coupling-instability-fixed.solved_at.min} to {failure_modes.coupling-instability-fixed.solved_at.max} \
        env steps ({failure_modes.coupling-instability-fixed.solved_at.seconds.min} to \
        {failure_modes.coupling-instability-fixed.solved_at.seconds.max} s at the page's default speed), and stays there through the minute in which the failure crashes: \
        {failure_modes.coupling-instability-fixed.met} of {failure_modes.coupling-instability-fixed.seeds} seeds solve and do \
        not fall in it. grad_cosine has nothing to measure: no weight is shared.",
    failure_preset: "coupling-instability",
    remedy_preset: "coupling-instability-fixed",
};

const COUPLING_INSTABILITY: Preset = preset(
    "coupling-instability",
    "Actor-critic coupling instability",
    "One shared trunk, a large learning rate and no clipping: it learns, then crashes within a minute at the page's default speed.",
    Some(&COUPLING_INSTABILITY_LESSON),
    || Config {
        n_envs: 64,
        lr: 2.5e-3,
        max_grad_norm: NO_CLIPPING,
        entropy_coef: 0.0,
        bootstrap_truncated: false,
        network: network(Architecture::Shared, 128, Activation::Relu),
        ..Config::default()
    },
);

const COUPLING_INSTABILITY_FIXED: Preset = preset(
    "coupling-instability-fixed",
    "Coupling instability, remedied",
    "Separate networks, clipping and a smaller learning rate: it learns and stays up.",
    Some(&COUPLING_INSTABILITY_LESSON),
    || {
        let aggressive = COUPLING_INSTABILITY.config();
        Config {
            lr: 1e-4,
            max_grad_norm: 0.5,
            critic_lr: Some(1e-3),
            critic_updates: 5,
            network: NetworkConfig {
                architecture: Architecture::Separate,
                ..aggressive.network
            },
            ..aggressive
        }
    },
);

const REINFORCE_LESSON: Lesson = Lesson {
    symptom: "The reward climbs, but unevenly: the 100-episode mean stalls and dips between gains, and pg_variance, the \
        spread of the policy gradient between four quarters of the envs, is the largest of the three ways to estimate the \
        advantage on these settings: a median of {reinforce.mc.pg_variance} over {reinforce.seeds} seeds, against \
        {reinforce.mc_baseline.pg_variance} with a baseline and {reinforce.gae.pg_variance} for A2C.",
    cause: "Every action is weighted by G_t, the discounted return of the rest of its episode. In CartPole every reward is \
        +1, so every G_t is positive and grows with the time left: each action is pushed up, the good and the bad ones alike, \
        and only the difference in size between returns tells them apart. Which episodes an env happened to play changes \
        that size a lot, so two quarters of the same batch point the gradient in quite different directions.",
    remedy: "Subtract a baseline: the critic V(s_t), trained on the same returns G_t (five steps per update at 1e-3), and \
        each action weighted by G_t − V(s_t), how much better the episode went from s_t than the critic expected. A baseline \
        that depends only on the state leaves the expected gradient unchanged, and it removes the part of G_t that every \
        action from s_t would have got anyway.",
    remedy_shows: "pg_variance falls to {reinforce.mc_baseline.variance_share} times REINFORCE's at the same env steps, and \
        the 100-episode mean after {reinforce.steps} steps is {reinforce.mc_baseline.mean} against REINFORCE's {reinforce.mc.mean} \
        (medians over {reinforce.seeds} seeds). A2C on the same settings (advantage gae, rollouts of 32 steps) goes further: its \
        advantages bootstrap from V after a few steps instead of summing a whole episode's rewards, its pg_variance is \
        {reinforce.gae.variance_share} times REINFORCE's and its mean {reinforce.gae.mean}.",
    failure_preset: "reinforce",
    remedy_preset: "reinforce-baseline",
};

/// The tutorial's opening argument, REINFORCE, on settings where only
/// `advantage` differs from `reinforce-baseline` and from A2C (the same with
/// "gae"), so the three compare at equal env steps. Advantages are not
/// normalised: normalising subtracts the batch mean, a baseline of its own.
const REINFORCE: Preset = preset(
    "reinforce",
    "REINFORCE",
    "The Monte Carlo policy gradient: each env plays a whole episode, and every action is weighted by the \
     discounted return G_t that followed it, with no baseline and no critic trained.",
    Some(&REINFORCE_LESSON),
    || Config {
        advantage: AdvantageKind::Mc,
        n_envs: 8,
        n_steps: 32,
        lr: 1e-3,
        critic_lr: Some(1e-3),
        critic_updates: 5,
        normalize_advantage: false,
        network: network(Architecture::Separate, 64, Activation::Tanh),
        ..Config::default()
    },
);

const REINFORCE_BASELINE: Preset = preset(
    "reinforce-baseline",
    "REINFORCE with baseline",
    "REINFORCE with the critic as a baseline: each action is weighted by G_t − V(s_t), and V learns G_t.",
    Some(&REINFORCE_LESSON),
    || Config {
        advantage: AdvantageKind::McBaseline,
        ..REINFORCE.config()
    },
);

/// A network of the given kind, with the default hybrid widths and seed.
fn network(architecture: Architecture, hidden_dim: usize, activation: Activation) -> NetworkConfig {
    NetworkConfig {
        architecture,
        hidden_dim,
        activation,
        ..NetworkConfig::default()
    }
}

/// A clipping norm no gradient of these small networks reaches.
const NO_CLIPPING: f64 = 1e6;
