//! Native command line: `a2c --preset seed --seed 42 --total-timesteps 500000`.
//!
//! Every config key is a flag of the same name (`--n_steps 5`, `--gae_lambda 0.9`);
//! the run's own flags are `--total-timesteps`, `--log-interval` and `--csv FILE`;
//! `--seeds 0-9` (seeds and ranges) trains those seeds in parallel and prints their summary.
use a2c_playground::a2c::config::{flag_value, Config};
use a2c_playground::a2c::csv;
use a2c_playground::a2c::metrics::Metrics;
use a2c_playground::a2c::trainer::Trainer;
use a2c_playground::bench::{main_with, parse_seeds};
use a2c_playground::seeds;
use serde_json::{Map, Value};
use std::io::Write;
use std::process::ExitCode;

const USAGE: &str = "usage: a2c [--preset fast|seed|sb3] [--<config key> VALUE ...] \
[--total-timesteps N] [--log-interval UPDATES] [--csv FILE] [--seeds 0-4,7]";

struct Run {
    config: Config,
    total_timesteps: u64,
    log_interval: u64,
    csv: Option<String>,
    /// `--seeds`: these seeds of the config keys given, rather than one run.
    seeds: Option<(Vec<u64>, Map<String, Value>)>,
}

fn parse_args(args: &[String]) -> Result<Run, String> {
    let mut keys = Map::new();
    let (mut total_timesteps, mut log_interval, mut csv, mut seeds) = (500_000u64, 10u64, None, None);
    let mut i = 0;
    while i < args.len() {
        let arg = &args[i];
        let flag = arg.strip_prefix("--").ok_or_else(|| format!("unexpected argument \"{arg}\"\n{USAGE}"))?;
        if flag == "help" {
            return Err(USAGE.to_string());
        }
        let (name, value) = match flag.split_once('=') {
            Some((n, v)) => (n.to_string(), v.to_string()),
            None => {
                i += 1;
                let v = args.get(i).ok_or_else(|| format!("--{flag} needs a value\n{USAGE}"))?;
                (flag.to_string(), v.clone())
            }
        };
        let whole = |v: &str| {
            v.parse::<u64>().map_err(|_| format!("--{name} must be a whole number, got \"{v}\""))
        };
        match name.as_str() {
            "total-timesteps" => total_timesteps = whole(&value)?,
            "log-interval" => log_interval = whole(&value)?.max(1),
            "csv" => csv = Some(value),
            "seeds" => seeds = Some(parse_seeds(&value)?),
            _ => {
                keys.insert(name, flag_value(&value));
            }
        }
        i += 1;
    }
    let config = Config::from_json_value(&Value::Object(keys.clone())).map_err(|e| e.to_string())?;
    let seeds = seeds.map(|s| (s, keys));
    Ok(Run { config, total_timesteps, log_interval, csv, seeds })
}

/// The tutorial's log line.
fn log_line(m: &Metrics) -> String {
    format!(
        "Step: {:8} | Episodes: {:4} | Mean Reward: {:7.2} | Policy Loss: {:7.4} | Value Loss: {:7.4} | Entropy: {:5.3} | FPS: {:.0}",
        m.global_step,
        m.episodes,
        m.mean_reward.unwrap_or(f64::NAN),
        m.policy_loss,
        m.value_loss,
        m.entropy,
        m.fps
    )
}

fn run(run: Run) -> Result<(), String> {
    if let Some((list, keys)) = &run.seeds {
        println!("{}", seeds::run(keys, list.clone(), run.total_timesteps, run.csv.as_deref())?);
        return Ok(());
    }
    let mut csv_file = match &run.csv {
        Some(path) => {
            let mut f = std::fs::File::create(path).map_err(|e| format!("--csv {path}: {e}"))?;
            writeln!(f, "{}", csv::header(&[])).map_err(|e| e.to_string())?;
            Some(std::io::BufWriter::new(f))
        }
        None => None,
    };
    let mut trainer = Trainer::new(run.config).map_err(|e| e.to_string())?;
    while trainer.metrics().global_step < run.total_timesteps {
        let m = trainer.update().map_err(|e| e.to_string())?;
        if let Some(f) = csv_file.as_mut() {
            writeln!(f, "{}", csv::row(m, 0)).map_err(|e| e.to_string())?;
        }
        if m.updates % run.log_interval == 0 && m.episodes > 0 {
            println!("{}", log_line(m));
        }
    }
    let m = trainer.metrics();
    println!("Training complete! Final mean reward: {:.2}", m.mean_reward.unwrap_or(f64::NAN));
    Ok(())
}

fn main() -> ExitCode {
    main_with(|args| parse_args(args).and_then(run))
}
