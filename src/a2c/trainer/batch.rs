//! A batch of transitions the update learns from, as a caller gives it.
use crate::error::{Error, Result};
use crate::nn::{N_ACTIONS, OBS_DIM};

/// A batch given by hand (see [`Trainer::update_from_batch`]).
#[derive(Clone, Copy)]
pub struct Batch<'a> {
    /// B observations of 4 floats, sample after sample.
    pub obs: &'a [f32],
    pub actions: &'a [usize],
    pub advantages: &'a [f32],
    pub returns: &'a [f32],
}

pub(super) fn check_batch(batch: &Batch) -> Result<()> {
    let b = batch.actions.len();
    if b == 0 {
        return Err(Error::new("actions: the batch must hold at least one transition"));
    }
    if batch.obs.len() != b * OBS_DIM {
        return Err(Error::new(format!(
            "obs: expected {} numbers (4 per action, {b} actions), got {}",
            b * OBS_DIM,
            batch.obs.len()
        )));
    }
    if let Some(i) = batch.actions.iter().position(|&a| a >= N_ACTIONS) {
        return Err(Error::new(format!("actions[{i}]: must be 0 or 1, got {}", batch.actions[i])));
    }
    for (name, xs) in [("obs", batch.obs), ("advantages", batch.advantages), ("returns", batch.returns)] {
        if name != "obs" && xs.len() != b {
            return Err(Error::new(format!("{name}: expected {b} numbers (one per action), got {}", xs.len())));
        }
        if let Some(i) = xs.iter().position(|v| !v.is_finite()) {
            return Err(Error::new(format!("{name}[{i}]: must be finite, got {}", xs[i])));
        }
    }
    Ok(())
}
