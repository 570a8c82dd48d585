//! What the benchmark binaries (`bench` and `failure_modes`) share: their
//! command-line flags, the config of one run, the runs spread over threads,
//! the solve test, the finished episodes' window means, and how numbers are written; and
//! the `main` of every binary, `a2c` included.
use crate::a2c::config::{flag_value, Config};
use crate::a2c::trainer::Trainer;
use serde_json::{Map, Value};
use std::process::ExitCode;
use std::str::FromStr;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

/// A binary's `main`: `--help` (or `-h`) anywhere prints `help` to standard
/// output and succeeds; otherwise `run` gets the command line's arguments,
/// and its error is printed to standard error with exit status 1.
pub fn main_with(help: &str, run: impl FnOnce(&[String]) -> Result<(), String>) -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.iter().any(|a| a == "--help" || a == "-h") {
        println!("{help}");
        return ExitCode::SUCCESS;
    }
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(msg) => {
            eprintln!("{msg}");
            ExitCode::FAILURE
        }
    }
}

/// The solve test, Gymnasium's for CartPole-v1 and the trainer's `solved_at`:
/// the mean of the last `SOLVE_WINDOW` finished episodes reaches `SOLVE_REWARD`.
pub const SOLVE_WINDOW: usize = crate::a2c::metrics::RECENT_EPISODES;
pub const SOLVE_REWARD: f64 = crate::a2c::metrics::SOLVED_MEAN;

/// Walks `--flag value` (or `--flag=value`) pairs and hands each to `take`;
/// a flag named in `switches` takes no value and reaches `take` with `None`.
/// A malformed command line ends in an error that carries `usage`.
pub fn read_flags(
    args: &[String],
    usage: &str,
    switches: &[&str],
    mut take: impl FnMut(&str, Option<&str>) -> Result<(), String>,
) -> Result<(), String> {
    let mut args = args.iter();
    while let Some(arg) = args.next() {
        let flag = arg.strip_prefix("--").ok_or_else(|| format!("unexpected argument \"{arg}\"\n{usage}"))?;
        if let Some((flag, value)) = flag.split_once('=') {
            take(flag, Some(value))?;
        } else if switches.contains(&flag) {
            take(flag, None)?;
        } else {
            let value = args.next().ok_or_else(|| format!("--{flag} needs a value\n{usage}"))?;
            take(flag, Some(value))?;
        }
    }
    Ok(())
}

/// A flag's value as a number that passes `valid`; `what` says which numbers do.
pub fn number_flag<T: FromStr>(flag: &str, value: &str, what: &str, valid: fn(&T) -> bool) -> Result<T, String> {
    value.parse().ok().filter(valid).ok_or_else(|| format!("--{flag} must be {what}, got \"{value}\""))
}

/// Seeds and ranges of seeds, `0-4,7,9`, in the order written.
pub fn parse_seeds(text: &str) -> Result<Vec<u64>, String> {
    let bad = || format!("--seeds must be seeds and ranges like 0-4,7,9, got \"{text}\"");
    let mut seeds = Vec::new();
    for part in text.split(',') {
        let (lo, hi) = part.split_once('-').unwrap_or((part, part));
        let (lo, hi): (u64, u64) = (lo.parse().map_err(|_| bad())?, hi.parse().map_err(|_| bad())?);
        if lo > hi {
            return Err(bad());
        }
        seeds.extend(lo..=hi);
    }
    Ok(seeds)
}

/// `0–9` for a run of more than two consecutive seeds, else the list.
pub fn seeds_text(seeds: &[u64]) -> String {
    let consecutive = seeds.windows(2).all(|w| w[1] == w[0] + 1);
    match (seeds.first(), seeds.last()) {
        (Some(lo), Some(hi)) if consecutive && seeds.len() > 2 => format!("{lo}–{hi}"),
        _ => seeds.iter().map(u64::to_string).collect::<Vec<_>>().join(", "),
    }
}

/// Which runs to make: every preset on every seed, each with the same config
/// overrides, over `threads` threads; and the file the report goes to.
pub struct Runs {
    pub presets: Vec<String>,
    pub seeds: Vec<u64>,
    pub threads: usize,
    pub out: Option<String>,
    /// Config keys set on every preset (`--lr 0.001`): how settings are
    /// tried before they become a preset.
    pub overrides: Map<String, Value>,
}

impl Runs {
    /// Takes the flags of [`Runs`]: `--presets`, `--seeds`, `--threads`,
    /// `--out`; any other flag is a config key to override.
    pub fn take(&mut self, flag: &str, value: &str) -> Result<(), String> {
        match flag {
            "presets" => self.presets = value.split(',').map(String::from).collect(),
            "seeds" => self.seeds = parse_seeds(value)?,
            "threads" => self.threads = number_flag(flag, value, "a whole number ≥ 1", |&n| n > 0)?,
            "out" => self.out = Some(value.to_string()),
            key => {
                self.overrides.insert(key.to_string(), flag_value(value));
            }
        }
        Ok(())
    }

    /// The preset with the overrides and the given seed.
    pub fn config(&self, preset: &str, seed: u64) -> Result<Config, String> {
        let mut keys = self.overrides.clone();
        keys.insert("preset".into(), preset.into());
        keys.insert("seed".into(), seed.into());
        Config::from_json_value(&Value::Object(keys)).map_err(|e| e.to_string())
    }

    /// Whether every preset, with the overrides, is a valid config: checked
    /// before any run starts, so a typo fails at once.
    pub fn check(&self) -> Result<(), String> {
        self.presets.iter().try_for_each(|preset| self.config(preset, 0).map(drop))
    }

    /// Writes the report to the `--out` file, if there is one.
    pub fn write(&self, report: &str) -> Result<(), String> {
        if let Some(path) = &self.out {
            std::fs::write(path, report).map_err(|e| format!("--out {path}: {e}"))?;
            eprintln!("wrote {path}");
        }
        Ok(())
    }

    /// The report's line on the overrides, if there are any.
    pub fn overrides_text(&self) -> Option<String> {
        (!self.overrides.is_empty())
            .then(|| format!("Config overrides on every preset: {}\n", Value::Object(self.overrides.clone())))
    }

    /// `run(preset, config)` for every preset on every seed, one row of
    /// results per preset in the seeds' order. Each run is independent and
    /// deterministic, so the threads change only the wall time; each takes
    /// the next run not yet started, so the costly presets spread over all of them.
    pub fn run_all<T: Send>(
        &self,
        run: impl Fn(&str, Config) -> Result<T, String> + Sync,
    ) -> Result<Vec<Vec<T>>, String> {
        let jobs: Vec<(&str, u64)> =
            self.presets.iter().flat_map(|p| self.seeds.iter().map(move |&s| (p.as_str(), s))).collect();
        let next = AtomicUsize::new(0);
        let failed = AtomicBool::new(false);
        let worker = || -> Result<Vec<(usize, T)>, String> {
            let mut done = Vec::new();
            while !failed.load(Ordering::Relaxed) {
                let j = next.fetch_add(1, Ordering::Relaxed);
                let Some(&(preset, seed)) = jobs.get(j) else { break };
                match self.config(preset, seed).and_then(|config| run(preset, config)) {
                    Ok(result) => done.push((j, result)),
                    Err(e) => {
                        failed.store(true, Ordering::Relaxed);
                        return Err(format!("{preset}, seed {seed}: {e}"));
                    }
                }
            }
            Ok(done)
        };
        let mut done = std::thread::scope(|scope| {
            let handles: Vec<_> = (0..self.threads).map(|_| scope.spawn(worker)).collect();
            let mut all = Vec::new();
            for h in handles {
                all.extend(h.join().map_err(|_| "a run's thread panicked".to_string())??);
            }
            Ok::<_, String>(all)
        })?;
        done.sort_by_key(|&(j, _)| j);
        let mut results = done.into_iter().map(|(_, result)| result);
        Ok(self.presets.iter().map(|_| results.by_ref().take(self.seeds.len()).collect()).collect())
    }
}

/// Every finished episode's reward and the env step of the update it finished
/// in: an episode that ends within an update counts at the update's last step,
/// so a step read from here is late by less than one batch.
#[derive(Default)]
pub struct Episodes {
    pub rewards: Vec<f32>,
    pub steps: Vec<u64>,
}

impl Episodes {
    /// Takes the episodes that finished in the trainer's last update.
    pub fn record(&mut self, trainer: &Trainer) {
        let new = &trainer.episode_rewards()[self.rewards.len()..];
        self.steps.extend(std::iter::repeat_n(trainer.metrics().global_step, new.len()));
        self.rewards.extend_from_slice(new);
    }

    /// The mean of the last `window` episodes after each episode from the
    /// window's size on, with that episode's step.
    pub fn window_means(&self, window: usize) -> Vec<(u64, f64)> {
        let mut means = Vec::new();
        let mut sum = 0.0;
        for (i, (&reward, &step)) in self.rewards.iter().zip(&self.steps).enumerate() {
            sum += reward as f64;
            if i >= window {
                sum -= self.rewards[i - window] as f64;
            }
            if i + 1 >= window {
                means.push((step, sum / window as f64));
            }
        }
        means
    }
}

/// The env step at which a run was solved ([`SOLVE_WINDOW`], [`SOLVE_REWARD`]), if it was.
pub fn solved_at(trainer: &Trainer) -> Option<u64> {
    trainer.metrics().solved_at.map(|step| step as u64)
}

/// The median of the steps to solve, with a run that never solved counting
/// as later than any that did; none when the median itself is unsolved (or
/// there are no runs).
pub fn median_solve(solved_at: impl IntoIterator<Item = Option<u64>>) -> Option<f64> {
    let mut at: Vec<u64> = solved_at.into_iter().map(|s| s.unwrap_or(u64::MAX)).collect();
    at.sort_unstable();
    let n = at.len();
    let (lo, hi) = (*at.get(n.saturating_sub(1) / 2)?, at[n / 2]);
    (hi != u64::MAX).then(|| (lo as f64 + hi as f64) / 2.0)
}

/// Where `make bench` keeps the claims (`crate::claims`), and the page's copy.
const CLAIMS_PATH: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/bench/claims.json");
const PAGE_CLAIMS_PATH: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/www/src/figure/claims.js");

/// Replaces `section` of bench/claims.json with `claims` (name, value), keeping
/// the other binaries' sections, and writes the page's copy of the table.
pub fn write_claims(section: &str, claims: Vec<(String, f64)>) -> Result<(), String> {
    let text = std::fs::read_to_string(CLAIMS_PATH).unwrap_or_else(|_| "{}".into());
    let mut table: Map<String, Value> = serde_json::from_str(&text).map_err(|e| format!("{CLAIMS_PATH}: {e}"))?;
    let entries: Map<String, Value> = claims.into_iter().map(|(name, value)| (name, value.into())).collect();
    table.insert(section.into(), Value::Object(entries));
    let json = serde_json::to_string_pretty(&table).map_err(|e| e.to_string())?;
    std::fs::write(CLAIMS_PATH, json + "\n").map_err(|e| format!("{CLAIMS_PATH}: {e}"))?;
    std::fs::write(PAGE_CLAIMS_PATH, crate::claims::page_module(&table)).map_err(|e| format!("{PAGE_CLAIMS_PATH}: {e}"))?;
    eprintln!("wrote the {section} claims to {CLAIMS_PATH} and {PAGE_CLAIMS_PATH}");
    Ok(())
}

/// A whole number with thousands separators: `45,384`, `-1,200`.
pub fn thousands(x: f64) -> String {
    let rounded = format!("{:.0}", x.round());
    let (sign, digits) = rounded.split_at(usize::from(rounded.starts_with('-')));
    let mut out = sign.to_string();
    for (i, c) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i) % 3 == 0 {
            out.push(',');
        }
        out.push(c);
    }
    out
}
