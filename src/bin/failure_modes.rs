//! The failure-mode presets against the criteria of issue 5 (`make bench`).
//!
//! `failure_modes [--presets entropy-collapse,...] [--seeds 0-4] [--threads 2]
//! [--out bench/failure_modes.md] [--<config key> VALUE ...]`
//!
//! Each preset runs on every seed and is judged by its criterion, which the
//! name selects (`…-fixed` is the remedy's); a criterion holds for the preset
//! when at least 4 in 5 of the seeds meet it ([`MIN_SHARE_MET`]). A config key flag
//! overrides that key in every preset run, for trying settings before they
//! become a preset; a report written with overrides says so.
use a2c_playground::a2c::config::{flag_value, preset_names, preset_notes, Config};
use a2c_playground::a2c::trainer::Trainer;
use serde_json::{Map, Value};
use std::process::ExitCode;

const USAGE: &str = "usage: failure_modes [--presets NAME,...] [--seeds 0-4] [--threads 2] \
[--out FILE] [--<config key> VALUE ...]";

/// "Each met in at least 4 of 5 seeds": a criterion holds when it is met in at least this share of the seeds.
const MIN_SHARE_MET: (usize, usize) = (4, 5);
/// The solve test: the mean of the last [`SOLVE_WINDOW`] finished episodes reaches [`SOLVE_REWARD`].
const SOLVE_WINDOW: usize = 20;
const SOLVE_REWARD: f64 = 475.0;
const SOLVE_BY: u64 = 200_000;

struct Args {
    presets: Vec<String>,
    seeds: Vec<u64>,
    threads: usize,
    out: Option<String>,
    overrides: Map<String, Value>,
}

/// What one update leaves for the criteria.
struct Point {
    step: u64,
    entropy: f32,
    /// The 100-episode mean reward.
    mean_reward: Option<f64>,
    explained_variance: Option<f64>,
    /// Finished episodes so far.
    episodes: usize,
}

/// A whole run: every update's point and every finished episode's reward.
struct Trace {
    points: Vec<Point>,
    rewards: Vec<f32>,
}

impl Trace {
    /// The mean of the last [`SOLVE_WINDOW`] episodes after each episode from
    /// the window's size on, with the env step of the update it finished in.
    fn window_means(&self) -> Vec<(u64, f64)> {
        let mut means = Vec::new();
        let mut sum = 0.0;
        let mut episode = 0;
        for p in &self.points {
            while episode < p.episodes {
                sum += self.rewards[episode] as f64;
                if episode >= SOLVE_WINDOW {
                    sum -= self.rewards[episode - SOLVE_WINDOW] as f64;
                }
                episode += 1;
                if episode >= SOLVE_WINDOW {
                    means.push((p.step, sum / SOLVE_WINDOW as f64));
                }
            }
        }
        means
    }

    /// The env step at which the 20-episode mean first reached 475.
    fn solved_at(&self) -> Option<u64> {
        self.window_means().into_iter().find(|&(_, m)| m >= SOLVE_REWARD).map(|(step, _)| step)
    }

    fn solved_in_time(&self) -> bool {
        self.solved_at().is_some_and(|s| s <= SOLVE_BY)
    }
}

/// Which lesson a preset teaches, and whether it is the broken or the fixed side.
#[derive(Clone, Copy, PartialEq)]
enum Lesson {
    EntropyCollapse,
    CriticTooSlow,
    Coupling,
    /// `online` and any other preset: no criterion, only how it learns.
    None,
}

struct Criterion {
    lesson: Lesson,
    fixed: bool,
}

impl Criterion {
    fn of(preset: &str) -> Criterion {
        let (base, fixed) = match preset.strip_suffix("-fixed") {
            Some(base) => (base, true),
            None => (preset, false),
        };
        let lesson = match base {
            "entropy-collapse" => Lesson::EntropyCollapse,
            "critic-too-slow" => Lesson::CriticTooSlow,
            "coupling-instability" => Lesson::Coupling,
            _ => Lesson::None,
        };
        Criterion { lesson, fixed: fixed && lesson != Lesson::None }
    }

    /// Env steps a run needs for the criterion to be decided.
    fn steps(&self) -> u64 {
        match (self.lesson, self.fixed) {
            (Lesson::EntropyCollapse, false) => 50_000,
            (Lesson::EntropyCollapse, true) => 300_000,
            (Lesson::CriticTooSlow | Lesson::None, _) => SOLVE_BY,
            (Lesson::Coupling, _) => 300_000,
        }
    }

    /// Whether the rest of the run can change neither the verdict nor a cell of the row.
    fn decided(&self, t: &Trace) -> bool {
        let step = t.points.last().map_or(0, |p| p.step);
        match (self.lesson, self.fixed) {
            (Lesson::EntropyCollapse, true) => {
                t.solved_at().is_some() && t.points.iter().any(|p| p.mean_reward.is_some_and(|m| m > 400.0))
            }
            (Lesson::CriticTooSlow, _) => step >= 50_000 && t.solved_at().is_some(),
            _ => false,
        }
    }

    fn text(&self) -> &'static str {
        match (self.lesson, self.fixed) {
            (Lesson::EntropyCollapse, false) => "entropy < 0.1 within 50,000 steps while the 100-episode mean < 200",
            (Lesson::EntropyCollapse, true) => {
                "entropy > 0.2 until the 100-episode mean passes 400, and solved (20-episode mean ≥ 475) by 200,000 steps"
            }
            (Lesson::CriticTooSlow, false) => "explained variance averaged over 40,000–50,000 steps < 0.2",
            (Lesson::CriticTooSlow, true) => "explained variance averaged over 40,000–50,000 steps > 0.5, and solved by 200,000 steps",
            (Lesson::Coupling, false) => "within 300,000 steps the 20-episode mean falls from ≥ 400 to ≤ 150 at least once",
            (Lesson::Coupling, true) => "no such fall within 300,000 steps",
            (Lesson::None, _) => "none (how it learns in 200,000 steps)",
        }
    }

    fn columns(&self) -> &'static [&'static str] {
        match (self.lesson, self.fixed) {
            (Lesson::EntropyCollapse, false) => &["entropy < 0.1 at", "100-ep mean then"],
            (Lesson::EntropyCollapse, true) => &["100-ep mean > 400 at", "min entropy before", "solved at"],
            (Lesson::CriticTooSlow, _) => &["mean explained variance 40k–50k", "solved at"],
            (Lesson::Coupling, _) => &["highest 20-ep mean", "fall ≥ 400 → ≤ 150 at", "solved at"],
            (Lesson::None, _) => &["solved at", "100-ep mean at end"],
        }
    }

    /// The row's cells and whether the criterion is met (none without a criterion).
    fn judge(&self, t: &Trace) -> (Vec<String>, Option<bool>) {
        let not_by = format!("not by {}", thousands(self.steps() as f64));
        let steps_text = |step: Option<u64>| step.map_or(not_by.clone(), |s| thousands(s as f64));
        let solved = t.solved_at();
        match (self.lesson, self.fixed) {
            (Lesson::EntropyCollapse, false) => {
                let low = t.points.iter().find(|p| p.step <= 50_000 && p.entropy < 0.1);
                let met = low.is_some_and(|p| p.mean_reward.is_none_or(|m| m < 200.0));
                let cells = match low {
                    Some(p) => vec![steps_text(Some(p.step)), number(p.mean_reward)],
                    None => vec![steps_text(None), "–".into()],
                };
                (cells, Some(met))
            }
            (Lesson::EntropyCollapse, true) => {
                let passes = t.points.iter().position(|p| p.mean_reward.is_some_and(|m| m > 400.0));
                let before = &t.points[..passes.unwrap_or(t.points.len())];
                let min_entropy = before.iter().map(|p| p.entropy).fold(f32::INFINITY, f32::min);
                let met = passes.is_some() && min_entropy > 0.2 && t.solved_in_time();
                let passed_at = passes.map(|i| t.points[i].step);
                let cells = vec![steps_text(passed_at), format!("{min_entropy:.3}"), steps_text(solved)];
                (cells, Some(met))
            }
            (Lesson::CriticTooSlow, fixed) => {
                let window: Vec<f64> = t
                    .points
                    .iter()
                    .filter(|p| p.step > 40_000 && p.step <= 50_000)
                    .filter_map(|p| p.explained_variance)
                    .collect();
                let mean = (!window.is_empty()).then(|| window.iter().sum::<f64>() / window.len() as f64);
                let met = match mean {
                    None => false,
                    Some(ev) if fixed => ev > 0.5 && t.solved_in_time(),
                    Some(ev) => ev < 0.2,
                };
                (vec![number(mean), steps_text(solved)], Some(met))
            }
            (Lesson::Coupling, fixed) => {
                let means = t.window_means();
                let highest = means.iter().map(|&(_, m)| m).reduce(f64::max);
                let fall = first_fall(&means);
                (vec![number(highest), steps_text(fall), steps_text(solved)], Some(fall.is_none() == fixed))
            }
            (Lesson::None, _) => (vec![steps_text(solved), number(t.points.last().and_then(|p| p.mean_reward))], None),
        }
    }
}

/// The env step at which the 20-episode mean first fell to ≤ 150 after having been ≥ 400.
fn first_fall(means: &[(u64, f64)]) -> Option<u64> {
    let peak = means.iter().position(|&(_, m)| m >= 400.0)?;
    means[peak..].iter().find(|&&(_, m)| m <= 150.0).map(|&(step, _)| step)
}

fn number(x: Option<f64>) -> String {
    x.map_or("–".into(), |x| format!("{x:.2}"))
}

fn thousands(x: f64) -> String {
    let digits = format!("{:.0}", x);
    let mut out = String::new();
    for (i, c) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i) % 3 == 0 {
            out.push(',');
        }
        out.push(c);
    }
    out
}

/// Updates between checks of [`Criterion::decided`], which reads the whole trace.
const CHECK_EVERY: usize = 200;

/// Trains until the criterion is decided or its budget of env steps is spent.
fn train(config: Config, criterion: &Criterion) -> Result<Trace, String> {
    let mut trainer = Trainer::new(config).map_err(|e| e.to_string())?;
    let mut trace = Trace { points: Vec::new(), rewards: Vec::new() };
    while trainer.metrics().global_step < criterion.steps() {
        let m = trainer.update().map_err(|e| e.to_string())?;
        trace.points.push(Point {
            step: m.global_step,
            entropy: m.entropy,
            mean_reward: m.mean_reward,
            explained_variance: m.explained_variance,
            episodes: m.episodes as usize,
        });
        if trace.points.len().is_multiple_of(CHECK_EVERY) {
            trace.rewards = trainer.episode_rewards().to_vec();
            if criterion.decided(&trace) {
                break;
            }
        }
    }
    trace.rewards = trainer.episode_rewards().to_vec();
    Ok(trace)
}

/// The presets of the failure modes and their remedies, and `online`, in the page's order.
fn lesson_presets() -> Vec<String> {
    let teaches = |name: &str| name == "online" || preset_notes(name).is_some_and(|n| n.lesson.is_some());
    preset_names().iter().filter(|n| teaches(n)).map(|n| n.to_string()).collect()
}

fn parse_args(args: &[String]) -> Result<Args, String> {
    let mut a = Args {
        presets: lesson_presets(),
        seeds: (0..5).collect(),
        threads: 2,
        out: Some("bench/failure_modes.md".into()),
        overrides: Map::new(),
    };
    let mut i = 0;
    while i < args.len() {
        let flag = args[i].strip_prefix("--").ok_or_else(|| format!("unexpected argument \"{}\"\n{USAGE}", args[i]))?;
        if flag == "help" {
            return Err(USAGE.to_string());
        }
        i += 1;
        let value = args.get(i).ok_or_else(|| format!("--{flag} needs a value\n{USAGE}"))?;
        match flag {
            "presets" => a.presets = value.split(',').map(String::from).collect(),
            "seeds" => {
                let bad = || format!("--seeds must be a range like 0-4, got \"{value}\"");
                let (lo, hi) = value.split_once('-').unwrap_or((value, value));
                let (lo, hi): (u64, u64) = (lo.parse().map_err(|_| bad())?, hi.parse().map_err(|_| bad())?);
                a.seeds = (lo..=hi).collect();
                if a.seeds.is_empty() {
                    return Err(bad());
                }
            }
            "threads" => {
                a.threads = value
                    .parse()
                    .ok()
                    .filter(|&n| n > 0)
                    .ok_or_else(|| format!("--threads must be a whole number ≥ 1, got \"{value}\""))?
            }
            "out" => a.out = Some(value.clone()),
            key => {
                a.overrides.insert(key.to_string(), flag_value(value));
            }
        }
        i += 1;
    }
    for preset in &a.presets {
        config_for(&a, preset, 0)?;
    }
    Ok(a)
}

fn config_for(args: &Args, preset: &str, seed: u64) -> Result<Config, String> {
    let mut keys = args.overrides.clone();
    keys.insert("preset".into(), preset.into());
    keys.insert("seed".into(), seed.into());
    Config::from_json_value(&Value::Object(keys)).map_err(|e| e.to_string())
}

/// Every (preset, seed) run, spread over the threads; the runs are
/// independent and deterministic, so the threads change only the wall time.
fn run_all(args: &Args) -> Result<Vec<Vec<Trace>>, String> {
    let jobs: Vec<(&String, u64)> = args.presets.iter().flat_map(|p| args.seeds.iter().map(move |&s| (p, s))).collect();
    let run = |j: usize| {
        let (preset, seed) = jobs[j];
        let trace = train(config_for(args, preset, seed)?, &Criterion::of(preset));
        trace.map(|t| (j, t)).map_err(|e| format!("{preset}, seed {seed}: {e}"))
    };
    let (jobs, run) = (&jobs, &run);
    // Thread i runs jobs i, i + threads, ...: the costly presets spread over all of them.
    let mut done: Vec<(usize, Trace)> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..args.threads)
            .map(|i| scope.spawn(move || (i..jobs.len()).step_by(args.threads).map(run).collect::<Result<Vec<_>, _>>()))
            .collect();
        let mut all = Vec::new();
        for h in handles {
            all.extend(h.join().map_err(|_| "a run's thread panicked".to_string())??);
        }
        Ok::<_, String>(all)
    })?;
    done.sort_by_key(|&(j, _)| j);
    let mut traces = done.into_iter().map(|(_, t)| t);
    Ok(args.presets.iter().map(|_| traces.by_ref().take(args.seeds.len()).collect()).collect())
}

/// The settings a preset changes from the tutorial's, as `key value` pairs.
fn settings_text(config: &Config) -> String {
    let base = Config::default().to_json_value();
    let own = config.to_json_value();
    let changed: Vec<String> = own
        .as_object()
        .into_iter()
        .flatten()
        .filter(|(key, value)| key.as_str() != "seed" && base.get(key.as_str()) != Some(value))
        .map(|(key, value)| format!("{key} {value}"))
        .collect();
    changed.join(", ")
}

fn report(args: &Args, traces: &[Vec<Trace>]) -> Result<String, String> {
    let mut s = String::from(
        "# Failure modes and their remedies\n\nWritten by `make bench` (`cargo run --release --bin failure_modes`): \
         each preset of issue 5 §4 on seeds ",
    );
    s += &format!(
        "{}–{}; a criterion holds when at least {} in {} of the seeds meet it.\n",
        args.seeds[0],
        args.seeds[args.seeds.len() - 1],
        MIN_SHARE_MET.0,
        MIN_SHARE_MET.1
    );
    if !args.overrides.is_empty() {
        s += &format!("\nConfig overrides on every preset: {}\n", Value::Object(args.overrides.clone()));
    }
    let mut summary = String::from("\n## Summary\n\n| preset | criterion | seeds met | holds |\n|---|---|---:|---|\n");
    for (preset, runs) in args.presets.iter().zip(traces) {
        let criterion = Criterion::of(preset);
        let title = preset_notes(preset).map_or(String::new(), |n| format!(": {}", n.title));
        s += &format!("\n## `{preset}`{title}\n\nSettings (changed from the tutorial's): {}.\n\n", settings_text(&config_for(args, preset, 0)?));
        s += &format!("Criterion: {}.\n\n| seed | {} | met |\n|---:|", criterion.text(), criterion.columns().join(" | "));
        s += &"---:|".repeat(criterion.columns().len());
        s += "---|\n";
        let mut met = 0;
        for (seed, trace) in args.seeds.iter().zip(runs) {
            let (cells, verdict) = criterion.judge(trace);
            met += usize::from(verdict == Some(true));
            let mark = verdict.map_or("–", |v| if v { "yes" } else { "no" });
            s += &format!("| {seed} | {} | {mark} |\n", cells.join(" | "));
        }
        let holds = if criterion.lesson == Lesson::None {
            "–"
        } else if met * MIN_SHARE_MET.1 >= runs.len() * MIN_SHARE_MET.0 {
            "yes"
        } else {
            "**no**"
        };
        let count = if criterion.lesson == Lesson::None { "–".into() } else { format!("{met}/{}", runs.len()) };
        summary += &format!("| `{preset}` | {} | {count} | {holds} |\n", criterion.text());
    }
    s += &summary;
    Ok(s)
}

fn run(args: Args) -> Result<(), String> {
    let traces = run_all(&args)?;
    let text = report(&args, &traces)?;
    println!("{text}");
    if let Some(path) = &args.out {
        std::fs::write(path, text).map_err(|e| format!("--out {path}: {e}"))?;
        eprintln!("wrote {path}");
    }
    Ok(())
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match parse_args(&args).and_then(run) {
        Ok(()) => ExitCode::SUCCESS,
        Err(msg) => {
            eprintln!("{msg}");
            ExitCode::FAILURE
        }
    }
}
