//! Throughput and learning benchmarks: numbers, not assertions (`make bench`).
//!
//! `bench [--throughput] [--learning] [--presets fast,sb3,seed] [--seeds 0-9]
//! [--steps 200000] [--seconds 3] [--runs 3] [--threads 2] [--no-wasm]
//! [--out bench/results.md] [--<config key> VALUE ...]`
//!
//! With neither `--throughput` nor `--learning` it runs both. A config key
//! flag overrides that key in every preset benchmarked, which is how the
//! `fast` preset was searched for; results written with overrides say so.
use a2c_playground::a2c::config::Config;
use a2c_playground::a2c::trainer::Trainer;
use a2c_playground::bench::{
    main_with, median_solve, number_flag, read_flags, seeds_text, thousands, Episodes, Runs, SOLVE_REWARD, SOLVE_WINDOW,
};
use serde_json::{Map, Value};
use std::process::{Command, ExitCode};
use std::time::Instant;

/// "Solved by" column of the summary.
const SOLVE_BY: u64 = 150_000;
/// Training before a throughput run starts its clock: allocations and caches settle.
const WARMUP_SECONDS: f64 = 0.5;

const USAGE: &str = "usage: bench [--throughput] [--learning] [--presets fast,sb3,seed] [--seeds 0-9] \
[--steps 200000] [--seconds 3] [--runs 3] [--threads 2] [--no-wasm] [--out FILE] [--<config key> VALUE ...]";

struct Args {
    throughput: bool,
    learning: bool,
    /// The presets, the learning benchmark's seeds and its threads, the report's file, the overrides.
    runs: Runs,
    steps: u64,
    seconds: f64,
    /// Timed runs of each preset for the throughput's median.
    timed_runs: usize,
    wasm: bool,
}

fn parse_args(args: &[String]) -> Result<Args, String> {
    let mut a = Args {
        throughput: false,
        learning: false,
        runs: Runs {
            presets: ["fast", "sb3", "seed"].map(String::from).to_vec(),
            seeds: (0..10).collect(),
            threads: 2,
            out: None,
            overrides: Map::new(),
        },
        steps: 200_000,
        seconds: 3.0,
        timed_runs: 3,
        wasm: true,
    };
    read_flags(args, USAGE, &["throughput", "learning", "no-wasm"], |flag, value| {
        match (flag, value) {
            ("throughput", None) => a.throughput = true,
            ("learning", None) => a.learning = true,
            ("no-wasm", None) => a.wasm = false,
            ("steps", Some(v)) => a.steps = number_flag(flag, v, "a whole number", |_| true)?,
            ("seconds", Some(v)) => a.seconds = number_flag(flag, v, "a number > 0", |&s| s > 0.0)?,
            ("runs", Some(v)) => a.timed_runs = number_flag(flag, v, "a whole number ≥ 1", |&n| n > 0)?,
            (_, Some(v)) => a.runs.take(flag, v)?,
            (_, None) => unreachable!("every switch has its arm"),
        }
        Ok(())
    })?;
    if !a.throughput && !a.learning {
        (a.throughput, a.learning) = (true, true);
    }
    a.runs.check()?;
    Ok(a)
}

/// Seconds of user CPU time this process has used: the machine is shared, so
/// wall time alone measures the neighbours too.
fn user_cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    // Fields after the parenthesised command name; utime is field 14 of the
    // whole line, in USER_HZ ticks, which Linux fixes at 100 per second.
    let utime: f64 = stat.rsplit_once(')')?.1.split_whitespace().nth(11)?.parse().ok()?;
    Some(utime / 100.0)
}

/// One timed run: env steps, wall seconds and user CPU seconds.
#[derive(Clone, Copy, Debug)]
struct Timing {
    steps: f64,
    wall: f64,
    cpu: Option<f64>,
}

impl Timing {
    fn steps_per_second(&self) -> f64 {
        self.steps / self.wall
    }
    fn cpu_us_per_step(&self) -> Option<f64> {
        self.cpu.map(|c| c * 1e6 / self.steps)
    }
}

/// Full training (rollout + update) for at least `seconds` after a warm-up.
fn time_native(config: Config, seconds: f64) -> Result<Timing, String> {
    let mut trainer = Trainer::new(config).map_err(|e| e.to_string())?;
    let batch = trainer.config().n_envs * trainer.config().n_steps;
    let warm = Instant::now();
    while warm.elapsed().as_secs_f64() < WARMUP_SECONDS {
        trainer.update().map_err(|e| e.to_string())?;
    }
    let (start, cpu_start, steps_start) = (Instant::now(), user_cpu_seconds(), trainer.metrics().global_step);
    while start.elapsed().as_secs_f64() < seconds {
        // A batch of updates between clock reads keeps the clock out of the profile.
        trainer.train((batch * 16) as u64).map_err(|e| e.to_string())?;
    }
    let wall = start.elapsed().as_secs_f64();
    let cpu = user_cpu_seconds().zip(cpu_start).map(|(end, start)| end - start);
    Ok(Timing { steps: (trainer.metrics().global_step - steps_start) as f64, wall, cpu })
}

/// The run with the median steps per second.
fn median_run(mut runs: Vec<Timing>) -> Timing {
    runs.sort_by(|a, b| a.steps_per_second().total_cmp(&b.steps_per_second()));
    runs[runs.len() / 2]
}

/// Runs bench/wasm_throughput.mjs on the Node build in target/pkg-node; its
/// stdout is a JSON object of preset name → list of runs.
fn time_wasm(args: &Args) -> Result<Map<String, Value>, String> {
    let output = Command::new("node")
        .arg("bench/wasm_throughput.mjs")
        .args(["--presets", &args.runs.presets.join(",")])
        .args(["--seconds", &args.seconds.to_string(), "--runs", &args.timed_runs.to_string()])
        .args(["--warmup", &WARMUP_SECONDS.to_string()])
        .args(["--overrides", &Value::Object(args.runs.overrides.clone()).to_string()])
        .stderr(std::process::Stdio::inherit())
        .output()
        .map_err(|e| format!("could not run node: {e}"))?;
    if !output.status.success() {
        return Err(format!("node bench/wasm_throughput.mjs failed ({})", output.status));
    }
    match serde_json::from_slice(&output.stdout) {
        Ok(Value::Object(map)) => Ok(map),
        _ => Err("node bench/wasm_throughput.mjs printed no JSON object".into()),
    }
}

fn wasm_runs(results: &Map<String, Value>, preset: &str) -> Option<Vec<Timing>> {
    let runs = results.get(preset)?.as_array()?;
    runs.iter()
        .map(|r| {
            Some(Timing {
                steps: r.get("steps")?.as_f64()?,
                wall: r.get("wall")?.as_f64()?,
                cpu: r.get("user_cpu").and_then(Value::as_f64),
            })
        })
        .collect()
}

/// The throughput the playground aims for, in steps per second: (wasm, native).
fn throughput_targets(preset: &str) -> Option<(f64, f64)> {
    match preset {
        "sb3" => Some((100_000.0, 120_000.0)),
        "seed" => Some((12_000.0, 15_000.0)),
        _ => None,
    }
}

fn throughput_section(args: &Args) -> Result<String, String> {
    let mut native = Vec::new();
    for preset in &args.runs.presets {
        let mut runs = Vec::new();
        for run in 0..args.timed_runs {
            runs.push(time_native(args.runs.config(preset, run as u64)?, args.seconds)?);
        }
        eprintln!("native {preset}: {:.0} steps/s", median_run(runs.clone()).steps_per_second());
        native.push(median_run(runs));
    }
    let wasm = if args.wasm { time_wasm(args) } else { Err("skipped (--no-wasm)".into()) };
    let mut s = format!(
        "## Throughput\n\nEnv steps per second of full training (rollout + update), {} of ≥ {} s \
         after a {WARMUP_SECONDS} s warm-up, one thread. User CPU is the process's user time per step, which \
         the other agents on this shared machine do not inflate; CPU/wall below 100% means the run waited for a core.\n\n",
        if args.timed_runs == 1 { "one run".to_string() } else { format!("the median of {} runs", args.timed_runs) },
        args.seconds
    );
    s += "| preset | platform | steps/s (wall) | target | user CPU µs/step | steps per CPU-second | CPU/wall |\n";
    s += "|---|---|---:|---:|---:|---:|---:|\n";
    for (preset, native) in args.runs.presets.iter().zip(&native) {
        let targets = throughput_targets(preset);
        let wasm_run = wasm.as_ref().ok().and_then(|w| wasm_runs(w, preset)).map(median_run);
        for (platform, timing, target) in
            [("native", Some(*native), targets.map(|t| t.1)), ("wasm (Node)", wasm_run, targets.map(|t| t.0))]
        {
            let target_text = |speed: Option<f64>| match (target, speed) {
                (None, _) => "–".to_string(),
                (Some(t), None) => format!("≥ {}", thousands(t)),
                (Some(t), Some(v)) => format!("≥ {} {}", thousands(t), if v >= t { "met" } else { "missed" }),
            };
            s += &match timing {
                Some(t) => {
                    let cpu = t.cpu_us_per_step();
                    format!(
                        "| {preset} | {platform} | {} | {} | {} | {} | {} |\n",
                        thousands(t.steps_per_second()),
                        target_text(Some(t.steps_per_second())),
                        cpu.map_or("n/a".into(), |c| format!("{c:.2}")),
                        cpu.map_or("n/a".into(), |c| thousands(1e6 / c)),
                        t.cpu.map_or("n/a".into(), |c| format!("{:.0}%", 100.0 * c / t.wall)),
                    )
                }
                None => format!("| {preset} | {platform} | not run | {} | | | |\n", target_text(None)),
            };
        }
    }
    if let Err(e) = &wasm {
        s += &format!("\nwasm: {e}\n");
    }
    s += "\nFor scale, on this machine: Stable-Baselines3 2.9 (PyTorch, one thread) runs the `sb3` configuration at \
          about 8,500 steps/s, and the tutorial's loop in PyTorch about 9,500 steps/s at 256 hidden units.\n";
    Ok(s)
}

/// One learning run's outcome.
#[derive(Clone, Copy, Debug)]
struct Learning {
    /// Env steps when the mean of the last [`SOLVE_WINDOW`] episodes first reached [`SOLVE_REWARD`].
    solved_at: Option<u64>,
    /// The 100-episode mean when the budget was spent.
    final_mean: Option<f64>,
}

/// Trains for `steps` env steps.
fn learn(config: Config, steps: u64) -> Result<Learning, String> {
    let mut trainer = Trainer::new(config).map_err(|e| e.to_string())?;
    let mut episodes = Episodes::default();
    while trainer.metrics().global_step < steps {
        trainer.update().map_err(|e| e.to_string())?;
        episodes.record(&trainer);
    }
    Ok(Learning { solved_at: episodes.solved_at(), final_mean: trainer.metrics().mean_reward })
}

fn learning_section(args: &Args) -> Result<String, String> {
    let started = Instant::now();
    let results = args.runs.run_all(|_, config| learn(config, args.steps))?;
    let mut s = format!(
        "## Learning\n\nEnv steps until the mean of the last {SOLVE_WINDOW} finished episodes first reaches \
         {SOLVE_REWARD} (counted at the end of the update in which it happens), and the 100-episode mean after \
         {} steps, for seeds {}. Wall time {:.0} s on {} threads.\n\n",
        thousands(args.steps as f64),
        seeds_text(&args.runs.seeds),
        started.elapsed().as_secs_f64(),
        args.runs.threads
    );
    s += "| preset | seed | steps to 20-ep mean ≥ 475 | 100-ep mean at end |\n|---|---:|---:|---:|\n";
    for (preset, runs) in args.runs.presets.iter().zip(&results) {
        for (seed, r) in args.runs.seeds.iter().zip(runs) {
            let solved = r.solved_at.map_or(format!("not by {}", thousands(args.steps as f64)), |n| thousands(n as f64));
            let mean = r.final_mean.map_or("–".into(), |m| format!("{m:.1}"));
            s += &format!("| {preset} | {seed} | {solved} | {mean} |\n");
        }
    }
    let n = args.runs.seeds.len();
    s += &format!(
        "\n| preset | median steps to solve | solved by {} | 100-ep mean ≥ 475 at {} |\n|---|---:|---:|---:|\n",
        thousands(SOLVE_BY as f64),
        thousands(args.steps as f64)
    );
    for (preset, runs) in args.runs.presets.iter().zip(&results) {
        let median = median_solve(runs.iter().map(|r| r.solved_at)).map_or(format!("not by {}", thousands(args.steps as f64)), thousands);
        let by = runs.iter().filter(|r| r.solved_at.is_some_and(|n| n <= SOLVE_BY)).count();
        let stayed = runs.iter().filter(|r| r.final_mean.is_some_and(|m| m >= SOLVE_REWARD)).count();
        s += &format!("| {preset} | {median} | {by}/{n} | {stayed}/{n} |\n");
        eprintln!("learning {preset}: median {median}, solved by 150k {by}/{n}, ≥ 475 at end {stayed}/{n}");
    }
    s += "| targets for `fast` | ≤ 60,000 | 10/10 | ≥ 9/10 |\n";
    s += "\nFor scale: SB3 with rl-baselines3-zoo's settings needed about 93,000–105,000 steps on this machine (3 seeds), \
          and the tutorial's own settings had not solved by 300,000 in 2 of 3 seeds.\n";
    Ok(s)
}

/// A line per fact about the machine: the numbers mean little without it.
fn machine_text() -> String {
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|c| c.lines().find(|l| l.starts_with("model name")).map(|l| l.split(':').nth(1).unwrap_or("").trim().to_string()))
        .unwrap_or_else(|| "unknown CPU".into());
    let cores = std::thread::available_parallelism().map_or(0, |n| n.get());
    let load = std::fs::read_to_string("/proc/loadavg").map_or("unknown".into(), |l| {
        l.split_whitespace().take(3).collect::<Vec<_>>().join(" ")
    });
    format!("Machine: {cpu}, {cores} cores shared with other agents; load average at start {load}.\n")
}

fn run(args: Args) -> Result<(), String> {
    let mut report = String::from("# Benchmarks\n\nWritten by `make bench` (`cargo run --release --bin bench`).\n");
    report += &machine_text();
    if let Some(overrides) = args.runs.overrides_text() {
        report += &overrides;
    }
    if args.throughput {
        let section = throughput_section(&args)?;
        println!("{section}");
        report += &format!("\n{section}");
    }
    if args.learning {
        let section = learning_section(&args)?;
        println!("{section}");
        report += &format!("\n{section}");
    }
    report += "\nWhere the time goes (perf profile of the `seed` preset): bench/profile.md. \
               How the `fast` preset was found: bench/fast_search.md.\n";
    args.runs.write(&report)
}

fn main() -> ExitCode {
    main_with(USAGE, |args| parse_args(args).and_then(run))
}
