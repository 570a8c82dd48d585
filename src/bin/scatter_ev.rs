//! The value-vs-return scatter's explained variance, as the page computes it,
//! for a solved agent and for the slow critic beside its remedy (`make bench`).
//!
//! `scatter_ev [--seeds 0-4] [--threads 2] [--out bench/scatter_ev.md] [--<config key> VALUE ...]`
//!
//! Each run is a [`Run`], whose feed gives the scatter rows the page plots
//! (episodes the time limit cut, completed past it); the explained variance
//! 1 − Var(G − V)/Var(G) is taken over the last [`PAGE_SCATTER_POINTS`] rows
//! when the run reaches its preset's step count.
use a2c_playground::a2c::feed::SCATTER_WIDTH;
use a2c_playground::a2c::run::Run;
use a2c_playground::a2c::trainer::Trainer;
use a2c_playground::bench::{main_with, read_flags, seeds_text, thousands, Runs};
use serde_json::Map;
use std::collections::VecDeque;

const USAGE: &str = "usage: scatter_ev [--seeds 0-4] [--threads 2] [--out FILE] [--<config key> VALUE ...]";

/// The rows the page's scatter holds (its batch's `scatterCapacity`).
const PAGE_SCATTER_POINTS: usize = 2000;

/// Each preset with the env steps at which its scatter is read.
const RUNS: [(&str, u64); 3] = [("fast", 100_000), ("critic-too-slow", 50_000), ("critic-too-slow-fixed", 50_000)];

/// The scatter at the end of a run: its explained variance and how its points ended.
struct Scatter {
    explained_variance: Option<f64>,
    points: usize,
    completed: usize,
}

fn steps_of(preset: &str) -> u64 {
    RUNS.iter().find(|(p, _)| *p == preset).map_or(0, |&(_, s)| s)
}

fn train(preset: &str, config: a2c_playground::a2c::config::Config) -> Result<Scatter, String> {
    let mut run = Run::new(Trainer::new(config).map_err(|e| e.to_string())?);
    let mut rows: VecDeque<[f32; SCATTER_WIDTH]> = VecDeque::with_capacity(PAGE_SCATTER_POINTS);
    while run.trainer().metrics().global_step < steps_of(preset) {
        run.update().map_err(|e| e.to_string())?;
        for row in run.take_finished().scatter.chunks_exact(SCATTER_WIDTH) {
            if rows.len() == PAGE_SCATTER_POINTS {
                rows.pop_front();
            }
            rows.push_back(row.try_into().expect("a chunk of SCATTER_WIDTH"));
        }
    }
    let g: Vec<f64> = rows.iter().map(|r| r[0] as f64).collect();
    let err: Vec<f64> = rows.iter().map(|r| r[0] as f64 - r[1] as f64).collect();
    let var_g = variance(&g);
    Ok(Scatter {
        explained_variance: (var_g > 0.0).then(|| 1.0 - variance(&err) / var_g),
        points: rows.len(),
        completed: rows.iter().filter(|r| r[2] == 1.0).count(),
    })
}

fn variance(xs: &[f64]) -> f64 {
    let mean = xs.iter().sum::<f64>() / xs.len() as f64;
    xs.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / xs.len() as f64
}

fn report(args: &Runs, results: &[Vec<Scatter>]) -> String {
    let mut s = format!(
        "# The value-vs-return scatter's explained variance\n\nWritten by `make bench` (`cargo run --release --bin scatter_ev`): \
         1 − Var(G − V)/Var(G) over the last {} points the scatter shows (those of episodes the time limit cut \
         with their return completed past the limit, and those whose pole fell), on seeds {}.\n",
        thousands(PAGE_SCATTER_POINTS as f64),
        seeds_text(&args.seeds)
    );
    if let Some(overrides) = args.overrides_text() {
        s += &format!("\n{overrides}");
    }
    s += "\n| preset | at step | seed | explained variance | completed points |\n|---|---:|---:|---:|---:|\n";
    for (preset, runs) in args.presets.iter().zip(results) {
        for (seed, r) in args.seeds.iter().zip(runs) {
            let ev = r.explained_variance.map_or("–".into(), |x| format!("{:.3}", x + 0.0));
            s += &format!("| `{preset}` | {} | {seed} | {ev} | {} of {} |\n", thousands(steps_of(preset) as f64), r.completed, r.points);
        }
    }
    s
}

fn main() -> std::process::ExitCode {
    main_with(USAGE, |argv| {
        let mut args = Runs {
            presets: RUNS.iter().map(|(p, _)| p.to_string()).collect(),
            seeds: (0..5).collect(),
            threads: 2,
            out: Some("bench/scatter_ev.md".into()),
            overrides: Map::new(),
        };
        read_flags(argv, USAGE, &[], |flag, value| args.take(flag, value.unwrap_or_default()))?;
        if let Some(p) = args.presets.iter().find(|p| steps_of(p) == 0) {
            return Err(format!("--presets: {p} has no step count here; the presets are fast, critic-too-slow, critic-too-slow-fixed"));
        }
        args.check()?;
        let results = args.run_all(train)?;
        let text = report(&args, &results);
        println!("{text}");
        args.write(&text)
    })
}
