//! The JAX peer: A2C on gymnax's CartPole in JAX, the whole update (rollout,
//! GAE, loss, gradient, RMSprop) jitted and scanned by XLA, the stack a
//! speed-minded user picks for small RL. It is not part of this project: a
//! script kept beside it, run with one CPU thread so that it and we each get one.
//!
//! `JAX_PEER` names the script (by default `../shared/peers/jax_a2c_speed.py`,
//! beside the checkout) and `JAX_PYTHON` the Python with jax, gymnax and optax
//! installed (by default `target/jax-venv/bin/python`, which `make bench`
//! installs when the script is there).
use std::path::PathBuf;
use std::process::Command;

const DEFAULT_SCRIPT: &str = "../shared/peers/jax_a2c_speed.py";
const DEFAULT_PYTHON: &str = "target/jax-venv/bin/python";
/// XLA's flags for one CPU thread, from the script's header.
const ONE_THREAD: &str = "--xla_cpu_multi_thread_eigen=false intra_op_parallelism_threads=1";

/// One run of the peer.
pub struct Measured {
    /// JAX's version, as the script prints it.
    pub version: String,
    pub steps_per_second: f64,
}

pub struct Peer {
    script: PathBuf,
    python: PathBuf,
}

impl Peer {
    /// The peer, or why there is none.
    pub fn find() -> Result<Peer, String> {
        let path = |var: &str, default: &str| PathBuf::from(std::env::var(var).unwrap_or_else(|_| default.into()));
        let (script, python) = (path("JAX_PEER", DEFAULT_SCRIPT), path("JAX_PYTHON", DEFAULT_PYTHON));
        if !script.is_file() {
            return Err(format!("no JAX peer script at {} (set JAX_PEER)", script.display()));
        }
        if !python.is_file() {
            return Err(format!("no Python at {} (set JAX_PYTHON, or run `make bench`, which installs it)", python.display()));
        }
        Ok(Peer { script, python })
    }

    /// Env steps per second of the peer's second call (the first compiles),
    /// for about `steps` env steps with `n_envs` envs, `n_steps` steps per
    /// update and `hidden` units in both hidden layers of both networks.
    pub fn run(&self, n_envs: usize, n_steps: usize, hidden: usize, steps: u64) -> Result<Measured, String> {
        let updates = (steps / (n_envs * n_steps) as u64).max(1);
        let args = [n_envs as u64, n_steps as u64, updates, hidden as u64].map(|n| n.to_string());
        let run = |pin: bool| {
            let mut cmd = if pin {
                let mut c = Command::new("taskset");
                c.args(["-c", "0"]).arg(&self.python);
                c
            } else {
                Command::new(&self.python)
            };
            cmd.arg(&self.script).args(&args).env("XLA_FLAGS", ONE_THREAD).output()
        };
        // Pinned to one core when taskset is there; XLA's flags alone keep it to one thread.
        let output = run(true).or_else(|_| run(false)).map_err(|e| format!("could not run {}: {e}", self.python.display()))?;
        let stdout = String::from_utf8_lossy(&output.stdout);
        if !output.status.success() {
            let stderr = String::from_utf8_lossy(&output.stderr);
            let last = stderr.lines().last().unwrap_or("");
            return Err(format!("{} failed ({}): {last}", self.script.display(), output.status));
        }
        let steps_per_second = stdout
            .lines()
            .rev()
            .find_map(|l| l.strip_prefix("steps/s ")?.trim().parse().ok())
            .ok_or_else(|| format!("{} printed no \"steps/s N\" line", self.script.display()))?;
        // Its first line starts "jax 0.10.2: ...".
        let version = stdout.lines().find_map(|l| l.strip_prefix("jax ")?.split(':').next()).unwrap_or("?").to_string();
        Ok(Measured { version, steps_per_second })
    }
}
