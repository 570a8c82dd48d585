//! The settings that take one of a few names. The enums of the network live
//! in [`crate::nn`], which knows nothing of JSON; this gives them their names.
use crate::nn::{Activation, Architecture};

/// A setting that takes one of a few names.
pub trait Named: Copy + PartialEq + 'static {
    /// Every variant, in the order the page lists them.
    const VARIANTS: &'static [Self];
    /// The name of each of [`Named::VARIANTS`], index for index.
    const NAMES: &'static [&'static str];

    fn name(self) -> &'static str {
        let i = Self::VARIANTS.iter().position(|&v| v == self);
        i.map_or("", |i| Self::NAMES[i])
    }

    fn from_name(name: &str) -> Option<Self> {
        let i = Self::NAMES.iter().position(|&n| n == name)?;
        Self::VARIANTS.get(i).copied()
    }
}

/// The optimiser of the learner.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OptimizerKind {
    /// `torch.optim.Adam`, the tutorial's.
    Adam,
    /// `torch.optim.RMSprop`, Stable-Baselines3's A2C default.
    RmsProp,
}

impl Named for OptimizerKind {
    const VARIANTS: &'static [Self] = &[OptimizerKind::Adam, OptimizerKind::RmsProp];
    const NAMES: &'static [&'static str] = &["adam", "rmsprop"];
}

/// Where the advantage Â_t of the policy loss comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AdvantageKind {
    /// GAE over rollouts of `n_steps`: A2C.
    Gae,
    /// The Monte Carlo return G_t of the whole episode, no baseline: REINFORCE.
    Mc,
    /// G_t − V(s_t), the critic learning G_t: REINFORCE with baseline.
    McBaseline,
}

impl AdvantageKind {
    /// An update learns from whole episodes rather than a rollout of `n_steps`.
    pub fn whole_episodes(self) -> bool {
        self != AdvantageKind::Gae
    }
}

impl Named for AdvantageKind {
    const VARIANTS: &'static [Self] = &[AdvantageKind::Gae, AdvantageKind::Mc, AdvantageKind::McBaseline];
    const NAMES: &'static [&'static str] = &["gae", "mc", "mc_baseline"];
}

impl Named for Architecture {
    const VARIANTS: &'static [Self] = &[
        Architecture::Shared,
        Architecture::Separate,
        Architecture::Hybrid,
    ];
    const NAMES: &'static [&'static str] = &["shared", "separate", "hybrid"];
}

impl Named for Activation {
    const VARIANTS: &'static [Self] = &[Activation::Relu, Activation::Tanh];
    const NAMES: &'static [&'static str] = &["relu", "tanh"];
}
