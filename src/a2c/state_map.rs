//! V(s) and π(right | s) over a 2-D slice of CartPole's state space, for the
//! page's maps of what the critic and the actor have learned: one batched
//! forward pass of the network over a grid, touching nothing of training.
use crate::autodiff::Tape;
use crate::env::cartpole::{THETA_THRESHOLD_RADIANS, X_THRESHOLD};
use crate::error::{Error, Result};
use crate::nn::{ActorCritic, N_ACTIONS, OBS_DIM};
use serde_json::Value;

/// The velocities a map spans, ẋ and θ̇ alike: CartPole sets no bound on
/// them, and a balancing policy keeps both well inside ±2.
pub const VELOCITY_RANGE: f64 = 2.0;
/// The grid sizes accepted.
pub const MIN_SIZE: usize = 2;
pub const MAX_SIZE: usize = 128;

/// Which two state variables vary over the map.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Plane {
    /// θ across, θ̇ up; x and ẋ fixed.
    Theta,
    /// x across, ẋ up; θ and θ̇ fixed.
    X,
}

impl Plane {
    pub fn name(self) -> &'static str {
        match self {
            Plane::Theta => "theta",
            Plane::X => "x",
        }
    }

    /// The horizontal axis's range: the termination bound of its variable.
    pub fn x_range(self) -> [f64; 2] {
        let bound = match self {
            Plane::Theta => THETA_THRESHOLD_RADIANS,
            Plane::X => X_THRESHOLD,
        };
        [-bound, bound]
    }

    /// The vertical axis's range (a velocity).
    pub fn y_range(self) -> [f64; 2] {
        [-VELOCITY_RANGE, VELOCITY_RANGE]
    }

    /// The observation [x, ẋ, θ, θ̇] at horizontal `h`, vertical `v` and the two fixed values.
    fn state(self, h: f64, v: f64, fixed: [f64; 2]) -> [f64; OBS_DIM] {
        match self {
            Plane::Theta => [fixed[0], fixed[1], h, v],
            Plane::X => [h, v, fixed[0], fixed[1]],
        }
    }
}

/// What a map shows: `{plane, fixed, size}`, each optional.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MapSpec {
    pub plane: Plane,
    /// The two state variables not on the map: [x, ẋ] for θ × θ̇, [θ, θ̇] for x × ẋ.
    pub fixed: [f64; 2],
    /// Cells per side.
    pub size: usize,
}

impl Default for MapSpec {
    fn default() -> Self {
        MapSpec { plane: Plane::Theta, fixed: [0.0, 0.0], size: 64 }
    }
}

const SPEC_KEYS: [&str; 3] = ["plane", "fixed", "size"];

impl MapSpec {
    /// From a JSON object whose keys are all optional; an error names the key and what it accepts.
    pub fn from_json(v: &Value) -> Result<MapSpec> {
        let mut spec = MapSpec::default();
        let obj = match v {
            Value::Null => return Ok(spec),
            Value::Object(obj) => obj,
            other => return Err(Error::new(format!("spec: expected an object {{plane, fixed, size}}, got {other}"))),
        };
        if let Some(key) = obj.keys().find(|k| !SPEC_KEYS.contains(&k.as_str())) {
            return Err(Error::new(format!("spec: unknown key {key:?}; the keys are plane, fixed and size")));
        }
        if let Some(plane) = obj.get("plane") {
            spec.plane = match plane.as_str() {
                Some("theta") => Plane::Theta,
                Some("x") => Plane::X,
                _ => return Err(Error::new(format!("plane: must be \"theta\" or \"x\", got {plane}"))),
            };
        }
        if let Some(fixed) = obj.get("fixed") {
            let pair = fixed.as_array().filter(|a| a.len() == 2).and_then(|a| {
                let [a, b] = [a[0].as_f64()?, a[1].as_f64()?];
                // The network reads f32: a number beyond its range is no state either.
                ((a as f32).is_finite() && (b as f32).is_finite()).then_some([a, b])
            });
            spec.fixed = pair.ok_or_else(|| {
                Error::new(format!(
                    "fixed: must be two finite numbers ([x, x_dot] for plane \"theta\", [theta, theta_dot] for plane \"x\"), got {fixed}"
                ))
            })?;
        }
        if let Some(size) = obj.get("size") {
            spec.size = size
                .as_u64()
                .map(|s| s as usize)
                .filter(|s| (MIN_SIZE..=MAX_SIZE).contains(s))
                .ok_or_else(|| Error::new(format!("size: must be a whole number from {MIN_SIZE} to {MAX_SIZE}, got {size}")))?;
        }
        Ok(spec)
    }
}

/// The network's V(s) and π(right | s) over a `size × size` grid, row-major:
/// cell (row, col) at `row·size + col`, row 0 at the vertical range's low
/// end, col 0 at the horizontal range's, cell centres evenly spaced from
/// each range's low end to its high end inclusive.
#[derive(Clone, Debug, PartialEq)]
pub struct StateMap {
    pub spec: MapSpec,
    pub value: Vec<f32>,
    pub p_right: Vec<f32>,
}

/// `size` evenly spaced points from `lo` to `hi` inclusive.
fn axis([lo, hi]: [f64; 2], size: usize) -> impl Iterator<Item = f64> {
    (0..size).map(move |i| lo + (hi - lo) * i as f64 / (size - 1) as f64)
}

/// One batched forward pass of `net` over the grid of `spec`, on a tape of the caller's.
pub fn state_map(net: &ActorCritic, tape: &mut Tape, spec: &MapSpec) -> Result<StateMap> {
    let MapSpec { plane, fixed, size } = *spec;
    let mut obs = Vec::with_capacity(size * size * OBS_DIM);
    for v in axis(plane.y_range(), size) {
        for h in axis(plane.x_range(), size) {
            obs.extend(plane.state(h, v, fixed).map(|s| s as f32));
        }
    }
    let (probs, value) = net.forward(tape, &obs)?;
    let p_right = probs.chunks(N_ACTIONS).map(|p| p[1]).collect();
    Ok(StateMap { spec: *spec, value, p_right })
}
