//! A trainer together with what is read of it after every update: the
//! page's [`Feed`] and the [`MetricsLog`] behind its CSV export.
use super::csv::{self, MetricsLog};
use super::feed::{Feed, Finished};
use super::metrics::{layer_names, Metrics};
use super::rollout::FinishedEpisode;
use super::trainer::{Batch, Trainer};
use crate::error::Result;

#[derive(Clone, Debug)]
pub struct Run {
    trainer: Trainer,
    feed: Feed,
    log: MetricsLog,
}

impl Run {
    /// Feed and log start from the trainer as it is (fresh, or resumed from a checkpoint).
    pub fn new(mut trainer: Trainer) -> Run {
        let feed = Feed::new(&mut trainer);
        let log = MetricsLog::new(layer_names(&trainer.network().params));
        Run { trainer, feed, log }
    }

    pub fn trainer(&self) -> &Trainer {
        &self.trainer
    }

    /// [`Metrics::NAMES`], then `layer_grad_norms.<layer>` for each layer of
    /// the network: the order of [`Run::metrics_row`] and of the CSV.
    pub fn metric_names(&self) -> Vec<String> {
        csv::columns(self.log.layers())
    }

    /// The last update's metrics in [`Run::metric_names`] order; a missing one is NaN.
    pub fn metrics_row(&self) -> Vec<f64> {
        self.trainer.metrics().row(self.log.layers().len()).map(|n| n.to_f64()).collect()
    }

    /// [`Trainer::update`], then the feed and the log read it.
    pub fn update(&mut self) -> Result<&Metrics> {
        let Metrics { global_step, updates, .. } = *self.trainer.metrics();
        let result = self.trainer.update().map(|_| ());
        // A diverging update has still stepped the envs and finished episodes.
        if self.trainer.metrics().global_step != global_step {
            self.feed.record_rollout(&mut self.trainer, updates);
        }
        result?;
        self.log.push(self.trainer.metrics());
        Ok(self.trainer.metrics())
    }

    /// [`Trainer::train`], one [`Run::update`] at a time so every update is read.
    pub fn train(&mut self, env_steps: u64) -> Result<&Metrics> {
        // A run that has diverged refuses even zero steps, as Trainer::train does.
        self.trainer.train(0)?;
        let target = self.trainer.metrics().global_step + env_steps;
        while self.trainer.metrics().global_step < target {
            self.update()?;
        }
        Ok(self.trainer.metrics())
    }

    /// [`Trainer::update_from_batch`]; it takes no env steps, so the page's trace of it is empty.
    pub fn update_from_batch(&mut self, batch: &Batch) -> Result<&Metrics> {
        self.trainer.update_from_batch(batch)?;
        self.feed.record_batch_update();
        self.log.push(self.trainer.metrics());
        Ok(self.trainer.metrics())
    }

    /// Starts afresh with the same config; the feed and the log start again too.
    pub fn reset(&mut self) -> Result<()> {
        self.trainer.reset()?;
        self.feed = Feed::new(&mut self.trainer);
        self.log.clear();
        Ok(())
    }

    /// [`Trainer::load_weights_json`]: the run goes on, and so do its feed and log.
    pub fn load_weights_json(&mut self, json: &str) -> Result<()> {
        self.trainer.load_weights_json(json)
    }

    /// See [`Feed::page_trace`].
    pub fn page_trace(&self) -> &[f32] {
        self.feed.page_trace()
    }

    /// See [`Feed::present_row`].
    pub fn present_row(&mut self) -> Result<Vec<f32>> {
        self.feed.present_row(&self.trainer)
    }

    /// See [`Feed::take_finished`].
    pub fn take_finished(&mut self) -> Finished {
        self.feed.take_finished(&self.trainer)
    }

    /// See [`Feed::take_episodes`].
    pub fn take_episodes(&mut self) -> Vec<FinishedEpisode> {
        self.feed.take_episodes()
    }

    /// Every update's metrics since the run was made, reset or resumed, as CSV (see [`MetricsLog`]).
    pub fn metrics_csv(&self) -> String {
        self.log.to_csv()
    }
}
