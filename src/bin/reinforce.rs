//! Why a critic at all: REINFORCE, REINFORCE with baseline and A2C on the
//! same settings, measured by the spread of their policy gradient
//! (`pg_variance`) and the 100-episode mean reward (`make bench`).
//!
//! `reinforce [--seeds 0-4] [--steps 100000] [--threads 2]
//! [--out bench/reinforce.md] [--<config key> VALUE ...]`
//!
//! The three settings are the `reinforce` preset with `advantage` "mc",
//! "mc_baseline" (the `reinforce-baseline` preset) and "gae": nothing else
//! differs, and each runs the same env steps. A config key flag overrides
//! that key in all three; a report written with overrides says so.
use a2c_playground::a2c::trainer::Trainer;
use a2c_playground::bench::{main_with, number_flag, read_flags, seeds_text, thousands, write_claims, Runs};
use serde_json::{Map, Value};
use std::process::ExitCode;

const USAGE: &str = "usage: reinforce [--seeds 0-4] [--steps 100000] [--threads 2] [--out FILE] [--<config key> VALUE ...]";

/// Each setting's name in the report and its `advantage`.
const SETTINGS: [(&str, &str); 3] =
    [("REINFORCE", "mc"), ("REINFORCE with baseline", "mc_baseline"), ("A2C", "gae")];
/// The preset all three start from.
const BASE_PRESET: &str = "reinforce";

/// What one run leaves for the report.
struct Outcome {
    /// The median of every `pg_variance` measured over the run.
    pg_variance: Option<f64>,
    /// The 100-episode mean at the end of the run.
    mean_reward: Option<f64>,
    episodes: u64,
    updates: u64,
}

fn run_one(mut trainer: Trainer, steps: u64) -> Result<Outcome, String> {
    let mut spreads = Vec::new();
    while trainer.metrics().global_step < steps {
        let m = trainer.update().map_err(|e| e.to_string())?;
        spreads.extend(m.pg_variance);
    }
    let m = trainer.metrics();
    Ok(Outcome { pg_variance: median(&mut spreads), mean_reward: m.mean_reward, episodes: m.episodes, updates: m.updates })
}

fn median(xs: &mut [f64]) -> Option<f64> {
    xs.sort_by(f64::total_cmp);
    let n = xs.len();
    match n {
        0 => None,
        _ if n % 2 == 1 => Some(xs[n / 2]),
        _ => Some((xs[n / 2 - 1] + xs[n / 2]) / 2.0),
    }
}

/// A variance in the report: three significant digits, in scientific notation.
fn sci(x: Option<f64>) -> String {
    x.map_or("—".to_string(), |x| format!("{x:.2e}"))
}

fn mean_text(x: Option<f64>) -> String {
    x.map_or("—".to_string(), |x| format!("{x:.1}"))
}

/// The runs the texts cite: these seeds, each this many env steps.
const DEFAULT_SEEDS: std::ops::Range<u64> = 0..5;
const DEFAULT_STEPS: u64 = 100_000;

/// The claims the REINFORCE lesson cites: `steps` and `seeds`, and by
/// advantage (`mc`, `mc_baseline`, `gae`) the medians over seeds of
/// `pg_variance` and of the final 100-episode `mean` (rounded), and
/// `variance_share`, its pg_variance over REINFORCE's.
fn claims(medians: &[(&str, Option<f64>, Option<f64>)], seeds: usize, steps: u64) -> Vec<(String, f64)> {
    let mut claims = vec![("steps".to_string(), steps as f64), ("seeds".to_string(), seeds as f64)];
    let reinforce = medians[0].1;
    for (&(_, advantage), &(_, spread, mean)) in SETTINGS.iter().zip(medians) {
        claims.extend(spread.map(|v| (format!("{advantage}.pg_variance"), v)));
        claims.extend(mean.map(|m| (format!("{advantage}.mean"), m.round())));
        claims.extend(spread.zip(reinforce).map(|(v, r)| (format!("{advantage}.variance_share"), v / r)));
    }
    claims
}

fn main() -> ExitCode {
    main_with(USAGE, |args| {
        let mut runs = Runs { presets: vec![BASE_PRESET.into()], seeds: DEFAULT_SEEDS.collect(), threads: 2, out: None, overrides: Map::new() };
        let mut steps = DEFAULT_STEPS;
        read_flags(args, USAGE, &[], |flag, value| {
            let value = value.unwrap_or_default();
            match flag {
                "steps" => steps = number_flag(flag, value, "a whole number ≥ 1", |&n| n > 0)?,
                "presets" => return Err(format!("--presets: the three settings are fixed (the {BASE_PRESET} preset)\n{USAGE}")),
                _ => runs.take(flag, value)?,
            }
            Ok(())
        })?;
        let given_overrides = runs.overrides_text();
        let measures_claims = given_overrides.is_none() && runs.seeds == DEFAULT_SEEDS.collect::<Vec<_>>() && steps == DEFAULT_STEPS;
        let mut report = format!(
            "# REINFORCE, REINFORCE with baseline and A2C\n\n\
             Written by `make bench` (`cargo run --release --bin reinforce`). The `{BASE_PRESET}` preset with `advantage` \
             \"mc\" (REINFORCE), \"mc_baseline\" (REINFORCE with baseline, the `reinforce-baseline` preset) and \"gae\" \
             (A2C): nothing else differs. Each runs {} env steps on seeds {}.\n\n\
             - `pg_variance`: the median over the run of its measurements (every `diagnostics_every` updates): the \
             batch split by env into 4 equal parts, the policy-loss gradient g_k of each, (1/3)·Σ_k ‖g_k − ḡ‖².\n\
             - mean: the 100-episode mean reward after the last update.\n\n\
             The parts are not of one size across the settings: in the mc modes a part is two whole episodes (tens to \
             a thousand steps, longer as the policy improves), in A2C two envs × n_steps. A mean over fewer steps is \
             noisier, so A2C's parts, the smallest, would spread the most if the advantages were alike. Advantages are \
             not normalised, so the spread also grows with their size: G_t, up to 1/(1 − γ), against G_t − V(s_t) and \
             GAE's, near 0 once the critic has learned.\n\n",
            thousands(steps as f64),
            seeds_text(&runs.seeds)
        );
        if let Some(text) = &given_overrides {
            report.push_str(text);
            report.push('\n');
        }
        report.push_str("| setting | seed | pg_variance | mean | episodes | updates |\n|---|---|---|---|---|---|\n");
        let mut medians = Vec::new();
        for (name, advantage) in SETTINGS {
            runs.overrides.insert("advantage".into(), Value::from(advantage));
            runs.check()?;
            let outcomes = runs.run_all(|_, config| run_one(Trainer::new(config).map_err(|e| e.to_string())?, steps))?.remove(0);
            for (seed, o) in runs.seeds.iter().zip(&outcomes) {
                report.push_str(&format!(
                    "| {name} | {seed} | {} | {} | {} | {} |\n",
                    sci(o.pg_variance),
                    mean_text(o.mean_reward),
                    o.episodes,
                    o.updates
                ));
            }
            let mut spreads: Vec<f64> = outcomes.iter().filter_map(|o| o.pg_variance).collect();
            let mut means: Vec<f64> = outcomes.iter().filter_map(|o| o.mean_reward).collect();
            medians.push((name, median(&mut spreads), median(&mut means)));
        }
        report.push_str("\nMedians over the seeds:\n\n| setting | pg_variance | mean |\n|---|---|---|\n");
        for &(name, spread, mean) in &medians {
            report.push_str(&format!("| {name} | {} | {} |\n", sci(spread), mean_text(mean)));
        }
        print!("{report}");
        runs.write(&report)?;
        if !measures_claims {
            eprintln!("the reinforce claims were not written: they come from seeds {} and {} steps, with no overrides", seeds_text(&DEFAULT_SEEDS.collect::<Vec<_>>()), thousands(DEFAULT_STEPS as f64));
            return Ok(());
        }
        write_claims("reinforce", claims(&medians, runs.seeds.len(), steps))
    })
}
