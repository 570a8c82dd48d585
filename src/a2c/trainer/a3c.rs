//! A3C simulated deterministically. Each of `a3c_workers` workers has its
//! own envs and its own copy of the parameters, taken as its last turn ended.
//! The workers take turns in round-robin order; in its turn a worker collects
//! a rollout and takes the gradient with its copy, and the network steps on
//! that gradient, which is as stale as the steps the other workers' turns
//! made since.
use super::Trainer;
use crate::a2c::config::Config;
use crate::a2c::rollout::Collector;
use crate::error::Result;
use crate::nn::ActorCritic;

/// One collector for A2C; one per worker for A3C. Worker i's envs are seeded
/// after worker i − 1's, so no two envs share a seed.
pub(super) fn collectors(config: &Config) -> Result<Vec<Collector>> {
    (0..config.a3c_workers.max(1))
        .map(|i| {
            let env_seed = config.network.seed.wrapping_add((i * config.n_envs) as u64);
            Collector::new(config.n_envs, config.rollout_steps(), env_seed, config.bootstrap_truncated)
        })
        .collect()
}

/// Each worker's copy of the parameters; none for A2C.
pub(super) fn snapshots(config: &Config, net: &ActorCritic) -> Vec<ActorCritic> {
    vec![net.clone(); config.a3c_workers]
}

/// The network a gradient is taken on: the worker's copy for A3C, the network itself for A2C.
pub(super) fn gradient_source<'a>(
    net: &'a mut ActorCritic,
    snapshots: &'a mut [ActorCritic],
    worker: Option<usize>,
) -> &'a mut ActorCritic {
    match worker {
        Some(w) => &mut snapshots[w],
        None => net,
    }
}

impl Trainer {
    /// The worker whose turn it is; none for A2C.
    pub(super) fn a3c_turn(&self) -> Option<usize> {
        self.a3c_worker_of(self.metrics.updates)
    }

    /// The worker that collects update number `update` (0-based): the
    /// workers take turns in order. None for A2C.
    pub fn a3c_worker_of(&self, update: u64) -> Option<usize> {
        let workers = self.snapshots.len() as u64;
        (workers > 0).then(|| (update % workers) as usize)
    }

    /// The worker's gradient becomes the network's, for the optimiser to apply.
    pub(super) fn send_gradient(&mut self, worker: Option<usize>) {
        if let Some(w) = worker {
            let from = &self.snapshots[w].params;
            for id in from.ids() {
                self.net.params.grad_mut(id).as_mut_slice().copy_from_slice(from.grad(id).as_slice());
            }
        }
    }

    /// The worker copies the network as its turn ends.
    pub(super) fn receive_parameters(&mut self, worker: Option<usize>) {
        if let Some(w) = worker {
            self.snapshots[w].params.clone_from(&self.net.params);
        }
    }
}
