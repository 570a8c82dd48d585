//! A run saved whole and resumed bit for bit: the checkpoint's JSON and the
//! binary state inside it.
use super::Trainer;
use crate::a2c::config::Config;
use crate::a2c::metrics::{mean_rewards_since, RECENT_EPISODES, SOLVED_MEAN};
use crate::error::{Error, Result};
use crate::snapshot::{Reader, Snapshot, Writer};
use serde_json::{json, Value};

/// What a checkpoint's JSON says it is, so another file is refused by name.
const CHECKPOINT_FORMAT: &str = "a2c-playground checkpoint";
/// 1: the first.
/// 2: a finished episode cut by the time limit keeps the state it ended in.
/// 3: the clipping of the latest optimiser steps (`grad_clip_fraction`) and
/// the last value step's layer norms are kept.
/// 4: the metrics are kept by name, so that a new metric needs no new version.
const CHECKPOINT_VERSION: u64 = 4;
/// Every version written reads: what an older state lacks starts afresh, and
/// [`Trainer::load_note`] says which of it the run had.
const READABLE_VERSIONS: [u64; 4] = [1, 2, 3, CHECKPOINT_VERSION];

impl Trainer {
    /// The whole run as JSON: `format`, `version`, the full `config` (seed
    /// included), `global_step`, `updates`, `episodes`, and `state`, every
    /// number the run needs to go on exactly as it would have (weights,
    /// optimiser moments, envs, random generators, episode records) as base64.
    pub fn checkpoint_json(&self) -> String {
        self.checkpoint_value().to_string()
    }

    /// [`Trainer::checkpoint_json`] as a JSON value, for a file that adds to it.
    pub fn checkpoint_value(&self) -> Value {
        let mut w = Writer::default();
        self.save_state(&mut w);
        json!({
            "format": CHECKPOINT_FORMAT,
            "version": CHECKPOINT_VERSION,
            "config": self.config.to_json_value(),
            "global_step": self.metrics.global_step,
            "updates": self.metrics.updates,
            "episodes": self.metrics.episodes,
            "state": w.into_base64(),
        })
    }

    /// A trainer that resumes a [`Trainer::checkpoint_json`] bit for bit.
    pub fn from_checkpoint_json(text: &str) -> Result<Trainer> {
        Trainer::from_checkpoint_value(&checkpoint_of_text(text)?)
    }

    /// [`Trainer::from_checkpoint_json`] of the parsed JSON.
    pub fn from_checkpoint_value(v: &Value) -> Result<Trainer> {
        if v.get("format").and_then(Value::as_str) != Some(CHECKPOINT_FORMAT) {
            return Err(Error::new(format!("checkpoint: \"format\" must be \"{CHECKPOINT_FORMAT}\"; is this a checkpoint file?")));
        }
        let version = v.get("version").and_then(Value::as_u64).filter(|v| READABLE_VERSIONS.contains(v));
        let Some(version) = version else {
            let accepted: Vec<String> = READABLE_VERSIONS.iter().map(u64::to_string).collect();
            return Err(Error::new(format!(
                "checkpoint: \"version\" must be one of {}, got {}",
                accepted.join(", "),
                v.get("version").unwrap_or(&Value::Null)
            )));
        };
        let config = v.get("config").ok_or_else(|| Error::new("checkpoint: \"config\" is missing"))?;
        let config = Config::from_json_value(config).map_err(|e| Error::new(format!("checkpoint: config: {e}")))?;
        let state = v.get("state").and_then(Value::as_str).ok_or_else(|| Error::new("checkpoint: \"state\" must be a string"))?;
        let mut trainer = Trainer::new(config)?;
        let mut r = Reader::from_base64(state)?;
        trainer.load_state(&mut r, version)?;
        r.finish()?;
        if v.get("global_step").and_then(Value::as_u64) != Some(trainer.metrics.global_step) {
            return Err(Error::new("checkpoint: \"global_step\" does not match the state"));
        }
        trainer.load_note = trainer.started_afresh(version);
        Ok(trainer)
    }

    /// The one line that says what of the run a checkpoint of an older
    /// `version` could not restore; none when it restored everything the run had.
    fn started_afresh(&self, version: u64) -> Option<String> {
        let trained = self.metrics.updates > 0;
        let cut_episode = self.collectors.iter().flat_map(|c| &c.observers.finished).any(|e| e.truncated);
        let solved = mean_rewards_since(&self.episode_rewards, RECENT_EPISODES - 1).iter().any(|&m| m >= SOLVED_MEAN);
        let lost = [
            (version < 2 && cut_episode, "the state the time limit cut the latest episodes in (the scatter shows their returns uncompleted)"),
            (version < 3 && trained, "the clipping record of the last optimiser steps"),
            (version < 3 && trained && self.config.critic_updates > 1, "the last value step's layer norms"),
            (version < 4 && solved, "when the run first solved CartPole (solved_at)"),
        ];
        let lost: Vec<&str> = lost.iter().filter(|(l, _)| *l).map(|(_, what)| *what).collect();
        let (last, rest) = lost.split_last()?;
        let parts = if rest.is_empty() { last.to_string() } else { format!("{} and {last}", rest.join(", ")) };
        let verb = if lost.len() == 1 { "starts" } else { "start" };
        Some(format!("This run was saved by an older version (checkpoint version {version}): {parts} {verb} afresh."))
    }
}

/// A checkpoint file's text as JSON, or an error saying it is not JSON.
pub fn checkpoint_of_text(text: &str) -> Result<Value> {
    serde_json::from_str(text).map_err(|e| Error::new(format!("checkpoint: not valid JSON ({e})")))
}

/// The order of the fields is the state's format: changing it needs a new `CHECKPOINT_VERSION`.
impl Trainer {
    fn save_state(&self, w: &mut Writer) {
        self.net.params.save(w);
        for copy in self.target.iter().chain(&self.snapshots) {
            copy.params.save(w);
        }
        self.optimizer.save(w);
        self.collectors.iter().for_each(|c| c.save(w));
        self.metrics.save(w);
        self.recent.save(w);
        self.clips.save(w);
        w.f32s(&self.episode_rewards);
        w.f64(self.seconds_training);
        w.bool(self.diverged.is_some());
        w.str(self.diverged.as_deref().unwrap_or(""));
    }
    fn load_state(&mut self, r: &mut Reader, version: u64) -> Result<()> {
        self.net.params.load(r)?;
        for copy in self.target.iter_mut().chain(&mut self.snapshots) {
            copy.params.load(r)?;
        }
        self.optimizer.load(r)?;
        for c in &mut self.collectors {
            c.load(r, version >= 2)?;
        }
        self.metrics.load(r, version)?;
        self.recent.load(r)?;
        if version >= 3 {
            self.clips.load(r)?;
        }
        self.episode_rewards = r.f32s()?;
        self.seconds_training = r.f64()?;
        let diverged = r.bool()?;
        let message = r.str()?;
        self.diverged = diverged.then_some(message);
        Ok(())
    }
}
