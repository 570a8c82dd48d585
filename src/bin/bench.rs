//! Throughput and learning benchmarks: numbers, not assertions (`make bench`).
//!
//! `bench [--throughput] [--learning] [--presets fast,sb3,seed] [--seeds 0-9]
//! [--steps 200000] [--seconds 3] [--runs 3] [--threads 2] [--no-wasm]
//! [--no-jax] [--no-scaling] [--out bench/results.md] [--<config key> VALUE ...]`
//!
//! With neither `--throughput` nor `--learning` it runs both. The throughput
//! part also runs the JAX peer (see `jax.rs`) on the `sb3` configuration and
//! a scaling table over hidden widths and numbers of envs, ours beside JAX.
//! A config key flag overrides that key in every preset benchmarked, which is
//! how the `fast` preset was searched for; results written with overrides say so.
#[path = "bench/jax.rs"]
mod jax;

use a2c_playground::a2c::config::Config;
use a2c_playground::a2c::trainer::Trainer;
use a2c_playground::nn::ActorCritic;
use a2c_playground::bench::{
    main_with, median_solve, number_flag, read_flags, seeds_text, solved_at, thousands, write_claims, Runs, SOLVE_REWARD, SOLVE_WINDOW,
};
use serde_json::{Map, Value};
use std::process::{Command, ExitCode};
use std::time::Instant;

/// "Solved by" column of the summary.
const SOLVE_BY: u64 = 150_000;
/// Training before a throughput run starts its clock: allocations and caches settle.
const WARMUP_SECONDS: f64 = 0.5;

const USAGE: &str = "usage: bench [--throughput] [--learning] [--presets fast,sb3,seed] [--seeds 0-9] \
[--steps 200000] [--seconds 3] [--runs 3] [--threads 2] [--no-wasm] [--no-jax] [--no-scaling] [--out FILE] \
[--<config key> VALUE ...]";

/// The configuration the JAX peer implements: separate tanh networks, RMSprop, clipping.
const PEER_PRESET: &str = "sb3";
/// The scaling table's rows: the peer's preset with (hidden_dim, n_envs) changed.
const SCALING: [(usize, usize); 6] = [(64, 8), (128, 8), (256, 8), (512, 8), (64, 32), (64, 128)];
/// Seconds of each timed run in the scaling table, one run per row and platform.
const SCALING_SECONDS: f64 = 2.0;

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
    jax: bool,
    scaling: bool,
}

impl Args {
    /// Whether these are the runs whose outcomes the texts cite: the default
    /// presets, seeds and steps, and no overrides.
    fn measures_claims(&self) -> bool {
        parse_args(&[]).is_ok_and(|d| {
            (&d.runs.presets, &d.runs.seeds, d.steps) == (&self.runs.presets, &self.runs.seeds, self.steps) && self.runs.overrides.is_empty()
        })
    }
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
        jax: true,
        scaling: true,
    };
    read_flags(args, USAGE, &["throughput", "learning", "no-wasm", "no-jax", "no-scaling"], |flag, value| {
        match (flag, value) {
            ("throughput", None) => a.throughput = true,
            ("learning", None) => a.learning = true,
            ("no-wasm", None) => a.wasm = false,
            ("no-jax", None) => a.jax = false,
            ("no-scaling", None) => a.scaling = false,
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
fn time_wasm(presets: &[String], overrides: &Map<String, Value>, seconds: f64, runs: usize) -> Result<Map<String, Value>, String> {
    let output = Command::new("node")
        .arg("bench/wasm_throughput.mjs")
        .args(["--presets", &presets.join(",")])
        .args(["--seconds", &seconds.to_string(), "--runs", &runs.to_string()])
        .args(["--warmup", &WARMUP_SECONDS.to_string()])
        .args(["--overrides", &Value::Object(overrides.clone()).to_string()])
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
        "sb3" => Some((150_000.0, 120_000.0)),
        "seed" => Some((27_000.0, 48_000.0)),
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
    let wasm = if args.wasm {
        time_wasm(&args.runs.presets, &args.runs.overrides, args.seconds, args.timed_runs)
    } else {
        Err("skipped (--no-wasm)".into())
    };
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
    let peer = if args.jax { jax::Peer::find() } else { Err("skipped (--no-jax)".into()) };
    if let Some(i) = args.runs.presets.iter().position(|p| p == PEER_PRESET) {
        let wasm_run = wasm.as_ref().ok().and_then(|w| wasm_runs(w, PEER_PRESET)).map(median_run);
        s += &against_jax(&peer, &args.runs.config(PEER_PRESET, 0)?, native[i], wasm_run);
    }
    if args.scaling {
        s += &scaling_section(args, &peer)?;
    }
    Ok(s)
}

/// Env steps the JAX peer times on its own configuration.
const JAX_STEPS: u64 = 200_000;

/// The JAX peer on its configuration, beside our medians of the same run.
fn against_jax(peer: &Result<jax::Peer, String>, config: &Config, native: Timing, wasm: Option<Timing>) -> String {
    let h = config.network.hidden_dim;
    let mut s = format!(
        "\n### Against JAX\n\nThe `{PEER_PRESET}` configuration (separate {h}×{h} tanh networks, {} envs × {} steps, \
         RMSprop, gradient clipping) written in JAX and gymnax, the whole update jitted and scanned by XLA, on one CPU \
         thread, run in the same benchmark after ours; ours are the medians above.\n\n",
        config.n_envs, config.n_steps
    );
    let jax = peer
        .as_ref()
        .map_err(String::clone)
        .and_then(|p| p.run(config.n_envs, config.n_steps, h, JAX_STEPS));
    let jax = match jax {
        Ok(m) => m,
        Err(e) => return s + &format!("JAX: {e}; not compared.\n"),
    };
    eprintln!("jax {PEER_PRESET}: {:.0} steps/s", jax.steps_per_second);
    s += "| | env steps/s | vs JAX | target |\n|---|---:|---:|---:|\n";
    s += &format!("| JAX {}, jit + `lax.scan`, one thread | {} | 1 | |\n", jax.version, thousands(jax.steps_per_second));
    for (name, timing, target) in [("ours, native", Some(native), 1.0), ("ours, wasm (Node)", wasm, 0.42)] {
        s += &match timing {
            Some(t) => {
                let ratio = t.steps_per_second() / jax.steps_per_second;
                let verdict = if ratio >= target { "met" } else { "missed" };
                format!("| {name} | {} | {ratio:.2}× | ≥ {target:.2}× {verdict} |\n", thousands(t.steps_per_second()))
            }
            None => format!("| {name} | not run | | ≥ {target:.2}× |\n"),
        };
    }
    s
}

/// FLOPs of the matmuls per env step: every weight's multiply and add in the
/// acting forward pass, the update's forward pass and the update's two
/// backward products (the weight's and the input's gradient), so 8 per
/// weight. Biases, activations, the loss, the optimiser and the env are left out.
/// Ours takes the update's forward pass from the acting one and does 6 of the
/// 8; counting the 8 keeps the GFLOP/s of both sides a rate of the same work.
fn flops_per_env_step(config: &Config) -> Result<f64, String> {
    let net = ActorCritic::new(config.network.shape(), 0).map_err(|e| e.to_string())?;
    let p = &net.params;
    let weights: usize = p.ids().filter(|&id| p.name(id).ends_with(".weight")).map(|id| p.value(id).len()).sum();
    Ok(8.0 * weights as f64)
}

/// Throughput and GFLOP/s as the work per step grows, ours beside JAX.
fn scaling_section(args: &Args, peer: &Result<jax::Peer, String>) -> Result<String, String> {
    let mut s = format!(
        "\n### Scaling\n\nThe `{PEER_PRESET}` configuration with the hidden width (of both layers of both networks) \
         or the number of envs changed; steps/s of one run of ≥ {SCALING_SECONDS} s per platform (wall clock), and \
         the GFLOP/s they mean, counting the matmuls only (8 FLOP per weight per env step: acting forward pass, \
         update forward pass, two backward products; ours reuses the acting pass as the update's and does 6 of \
         the 8, JAX all 8).\n\n"
    );
    if let Err(e) = peer {
        s += &format!("JAX: {e}; its columns are empty.\n\n");
    }
    s += "| hidden | envs | kFLOP/step | native steps/s | GFLOP/s | wasm steps/s | GFLOP/s | JAX steps/s | GFLOP/s | native vs JAX |\n";
    s += "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
    for (hidden, n_envs) in SCALING {
        let mut overrides = args.runs.overrides.clone();
        overrides.insert("hidden_dim".into(), hidden.into());
        overrides.insert("n_envs".into(), n_envs.into());
        let runs = Runs { presets: vec![PEER_PRESET.into()], seeds: vec![0], threads: 1, out: None, overrides };
        let config = runs.config(PEER_PRESET, 0)?;
        let flops = flops_per_env_step(&config)?;
        let native = time_native(config.clone(), SCALING_SECONDS)?.steps_per_second();
        let wasm = if args.wasm {
            let w = time_wasm(&runs.presets, &runs.overrides, SCALING_SECONDS, 1)?;
            wasm_runs(&w, PEER_PRESET).map(median_run).map(|t| t.steps_per_second())
        } else {
            None
        };
        // As many steps as ours took, so both runs last about as long, and
        // at least 50 updates.
        let jax_steps = ((native * SCALING_SECONDS) as u64).max((50 * n_envs * config.n_steps) as u64);
        let jax = peer.as_ref().ok().and_then(|p| {
            p.run(n_envs, config.n_steps, hidden, jax_steps)
                .map_err(|e| eprintln!("jax: {e}"))
                .ok()
        });
        let jax = jax.map(|m| m.steps_per_second);
        let cells = |v: Option<f64>| match v {
            Some(v) => format!("{} | {:.1}", thousands(v), v * flops / 1e9),
            None => "– | –".to_string(),
        };
        let ratio = jax.map_or("–".to_string(), |j| format!("{:.2}×", native / j));
        eprintln!("scaling {hidden} wide, {n_envs} envs: native {native:.0}, wasm {wasm:?}, jax {jax:?} steps/s");
        s += &format!(
            "| {hidden} | {n_envs} | {:.0} | {} | {} | {} | {ratio} |\n",
            flops / 1e3,
            cells(Some(native)),
            cells(wasm),
            cells(jax)
        );
    }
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
    while trainer.metrics().global_step < steps {
        trainer.update().map_err(|e| e.to_string())?;
    }
    Ok(Learning { solved_at: solved_at(&trainer), final_mean: trainer.metrics().mean_reward })
}

/// The learning benchmark's report section and its claims: `steps` (each
/// run's), `solve_by` ([`SOLVE_BY`]), and by preset: `solve_median`,
/// `solve_min` and `solve_max` over the seeds that solved, `solved` (within
/// the steps), `solved_by` (by [`SOLVE_BY`]), `stayed` (solved at the end),
/// `seeds`, and `final_min` and `final_max`, the 100-episode means at the end (rounded).
fn learning_section(args: &Args) -> Result<(String, Vec<(String, f64)>), String> {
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
    s += "| preset | seed | steps to solve | 100-ep mean at end |\n|---|---:|---:|---:|\n";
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
    let mut claims = vec![("steps".to_string(), args.steps as f64), ("solve_by".to_string(), SOLVE_BY as f64)];
    for (preset, runs) in args.runs.presets.iter().zip(&results) {
        let median_steps = median_solve(runs.iter().map(|r| r.solved_at));
        let median = median_steps.map_or(format!("not by {}", thousands(args.steps as f64)), thousands);
        let by = runs.iter().filter(|r| r.solved_at.is_some_and(|n| n <= SOLVE_BY)).count();
        let stayed = runs.iter().filter(|r| r.final_mean.is_some_and(|m| m >= SOLVE_REWARD)).count();
        s += &format!("| {preset} | {median} | {by}/{n} | {stayed}/{n} |\n");
        eprintln!("learning {preset}: median {median}, solved by 150k {by}/{n}, ≥ 475 at end {stayed}/{n}");
        let solved = runs.iter().filter_map(|r| r.solved_at.map(|n| n as f64));
        let finals = runs.iter().filter_map(|r| r.final_mean.map(f64::round));
        let mut claim = |name: &str, value: Option<f64>| {
            if let Some(value) = value {
                claims.push((format!("{preset}.{name}"), value));
            }
        };
        claim("solve_median", median_steps);
        claim("solve_min", solved.clone().reduce(f64::min));
        claim("solve_max", solved.reduce(f64::max));
        claim("solved", Some(runs.iter().filter(|r| r.solved_at.is_some()).count() as f64));
        claim("solved_by", Some(by as f64));
        claim("stayed", Some(stayed as f64));
        claim("seeds", Some(n as f64));
        claim("final_min", finals.clone().reduce(f64::min));
        claim("final_max", finals.reduce(f64::max));
    }
    Ok((s, claims))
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
    report += "\nWhere the time goes (profiles of `sb3` and `seed`): bench/profile.md. \
               How the `fast` preset was found: bench/fast_search.md.\n";
    let mut sections = Vec::new();
    if args.throughput {
        sections.push(throughput_section(&args)?);
    }
    if args.learning {
        let (section, claims) = learning_section(&args)?;
        sections.push(section);
        if args.measures_claims() {
            write_claims("learning", claims)?;
        } else {
            eprintln!("the learning claims were not written: they come from the default presets, seeds, steps and no overrides");
        }
    }
    for section in &sections {
        println!("{section}");
    }
    // One part alone replaces its own section of an earlier report, so a
    // report's throughput and learning may come from different runs.
    let earlier = args.runs.out.as_ref().filter(|_| sections.len() == 1).and_then(|path| std::fs::read_to_string(path).ok());
    let report = match earlier {
        Some(earlier) => sections.iter().fold(earlier, |text, section| replace_section(&text, section)),
        None => sections.iter().fold(report, |text, section| text + "\n" + section),
    };
    args.runs.write(&report)
}

/// `report` with the `## ` section that `section` heads replaced by it, or
/// with it appended when the report has no such section.
fn replace_section(report: &str, section: &str) -> String {
    let heading = section.lines().next().unwrap_or_default();
    let Some(start) = report.find(&format!("\n{heading}\n")).map(|i| i + 1) else {
        return format!("{report}\n{section}");
    };
    let end = report[start + heading.len()..].find("\n## ").map_or(report.len(), |i| start + heading.len() + i + 1);
    format!("{}{section}{}", &report[..start], if end < report.len() { format!("\n{}", &report[end..]) } else { String::new() })
}

fn main() -> ExitCode {
    main_with(USAGE, |args| parse_args(args).and_then(run))
}
