//! Each failure-mode preset and its remedy, run against the criterion that
//! shows the failure and the fix (`make bench`).
//!
//! `failure_modes [--presets entropy-collapse,...] [--seeds 0-4] [--threads 2]
//! [--out bench/failure_modes.md] [--<config key> VALUE ...]`
//!
//! Each preset runs on every seed and is judged by its criterion, which its
//! lesson selects (a lesson's remedy preset is judged as the remedy); a criterion holds for the preset
//! when at least 9 in 10 of the seeds meet it ([`MIN_SHARE_MET`]), and for a
//! failure also at the page's default seed ([`PAGE_SEED`]). A config key flag
//! overrides that key in every preset run, for trying settings before they
//! become a preset; a report written with overrides says so.
use a2c_playground::a2c::config::{preset_names, preset_notes, Config};
use a2c_playground::a2c::trainer::Trainer;
use a2c_playground::bench::{main_with, read_flags, seeds_text, solved_at, thousands, write_claims, Episodes, Runs};
use serde_json::Map;
use std::process::ExitCode;

const USAGE: &str = "usage: failure_modes [--presets NAME,...] [--seeds 0-4] [--threads 2] \
[--out FILE] [--<config key> VALUE ...]";

/// "Each met in at least 9 of 10 seeds": a criterion holds when it is met in
/// at least this share of the seeds other than [`PAGE_SEED`].
const MIN_SHARE_MET: (usize, usize) = (9, 10);
/// The seed a page starts with: a failure preset must show its failure there.
const PAGE_SEED: u64 = 42;
/// A failure that stays failed: the 100-episode mean is still below this at [`SOLVE_BY`].
const STILL_FAILED_BELOW: f64 = 200.0;
/// The solve test's deadline: the remedies must solve by this many env steps.
const SOLVE_BY: u64 = 200_000;
/// The coupling instability's crash is read on the mean of this many episodes,
/// short enough to fall within a crash (the solve test's 100 would smooth it away).
const FALL_WINDOW: usize = 20;
/// A critic too fast for its actor shows by this many env steps.
const FAST_CRITIC_BY: u64 = 50_000;
/// Env-0 steps per second at the playground page's default speed: index.html
/// starts it at speed "5", 250 in SPEEDS (www/src/worker/protocol.js). An
/// update steps every env as far as env 0, so the page shows
/// `PAGE_PACE × n_envs` env steps a second.
const PAGE_PACE: u64 = 250;
/// A student watching the coupling preset at the page's default speed sees
/// its collapse within this many seconds of pressing Train, and its remedy
/// solve and stay up for as long.
const COLLAPSE_WITHIN_S: u64 = 60;

/// What one update leaves for the criteria and the coupling's signatures.
struct Point {
    step: u64,
    entropy: f32,
    /// The 100-episode mean reward.
    mean_reward: Option<f64>,
    explained_variance: Option<f64>,
    value_loss: f32,
    grad_norm: f32,
    /// Only on the updates that measure it (every `diagnostics_every`).
    grad_cosine: Option<f64>,
}

/// A whole run: every update's point, every finished episode and when it was solved.
struct Trace {
    points: Vec<Point>,
    episodes: Episodes,
    solved_at: Option<u64>,
}

impl Trace {
    fn solved_at(&self) -> Option<u64> {
        self.solved_at
    }

    fn solved_in_time(&self) -> bool {
        self.solved_at().is_some_and(|s| s <= SOLVE_BY)
    }

    /// The 100-episode mean at the end of the run.
    fn final_mean(&self) -> Option<f64> {
        self.points.last().and_then(|p| p.mean_reward)
    }

    fn still_failed(&self) -> bool {
        self.final_mean().is_some_and(|m| m < STILL_FAILED_BELOW)
    }

    /// The points of the updates that end after `from` and at most at `to` env steps.
    fn between(&self, from: u64, to: u64) -> impl Iterator<Item = &Point> {
        self.points.iter().filter(move |p| p.step > from && p.step <= to)
    }

    /// The mean explained variance of the updates that end after `from` and at most at `to`.
    fn mean_explained_variance(&self, from: u64, to: u64) -> Option<f64> {
        let window: Vec<f64> = self.between(from, to).filter_map(|p| p.explained_variance).collect();
        (!window.is_empty()).then(|| window.iter().sum::<f64>() / window.len() as f64)
    }
}

/// Which lesson a preset teaches, and whether it is the broken or the fixed side.
#[derive(Clone, Copy, PartialEq)]
enum Lesson {
    EntropyCollapse,
    CriticTooSlow,
    CriticTooFast,
    Coupling,
    /// `online` and any other preset: no criterion, only how it learns.
    None,
}

struct Criterion {
    lesson: Lesson,
    fixed: bool,
    /// The run's envs, which set how many env steps the page shows a second.
    n_envs: usize,
}

impl Criterion {
    fn of(preset: &str, config: &Config) -> Criterion {
        // A remedy is judged by its lesson's failure; `entropy-collapse` has two remedies.
        let lesson = preset_notes(preset).and_then(|n| n.lesson);
        let fixed = lesson.is_some_and(|l| l.remedy_preset == preset);
        let lesson = match lesson.map_or(preset, |l| l.failure_preset) {
            "entropy-collapse" => Lesson::EntropyCollapse,
            "critic-too-slow" => Lesson::CriticTooSlow,
            "critic-too-fast" => Lesson::CriticTooFast,
            "coupling-instability" => Lesson::Coupling,
            _ => Lesson::None,
        };
        Criterion { lesson, fixed, n_envs: config.n_envs }
    }

    /// The env steps the page shows a second at its default speed.
    fn page_steps_per_second(&self) -> u64 {
        PAGE_PACE * self.n_envs as u64
    }

    /// The env steps the page shows in [`COLLAPSE_WITHIN_S`] at its default speed.
    fn collapse_budget(&self) -> u64 {
        COLLAPSE_WITHIN_S * self.page_steps_per_second()
    }

    /// Env steps a run needs for the criterion to be decided.
    fn steps(&self) -> u64 {
        match (self.lesson, self.fixed) {
            (Lesson::EntropyCollapse, false) => SOLVE_BY,
            (Lesson::EntropyCollapse, true) => 300_000,
            (Lesson::CriticTooSlow | Lesson::None, _) => SOLVE_BY,
            (Lesson::CriticTooFast, false) => FAST_CRITIC_BY,
            (Lesson::CriticTooFast, true) => SOLVE_BY,
            (Lesson::Coupling, _) => self.collapse_budget(),
        }
    }

    /// Whether the rest of the run can change neither the verdict nor a cell of the row.
    fn decided(&self, t: &Trace) -> bool {
        let step = t.points.last().map_or(0, |p| p.step);
        match (self.lesson, self.fixed) {
            (Lesson::EntropyCollapse, true) => {
                t.solved_at().is_some() && t.points.iter().any(|p| p.mean_reward.is_some_and(|m| m > 400.0))
            }
            (Lesson::CriticTooSlow, true) => step >= 50_000 && t.solved_at().is_some(),
            (Lesson::CriticTooFast, true) => t.solved_at().is_some(),
            _ => false,
        }
    }

    fn text(&self) -> String {
        let text = match (self.lesson, self.fixed) {
            (Lesson::EntropyCollapse, false) => {
                "entropy < 0.1 within 50,000 steps while the 100-episode mean < 200, and that mean still < 200 at 200,000 steps"
            }
            (Lesson::EntropyCollapse, true) => {
                "entropy > 0.2 until the 100-episode mean passes 400, which it does by 200,000 steps"
            }
            (Lesson::CriticTooSlow, false) => {
                "explained variance averaged over 40,000–50,000 steps < 0.2, and the 100-episode mean < 200 at 200,000 steps"
            }
            (Lesson::CriticTooSlow, true) => "explained variance averaged over 40,000–50,000 steps > 0.5, and solved by 200,000 steps",
            (Lesson::CriticTooFast, false) => {
                "explained variance averaged over 20,000–50,000 steps ≥ 0.5 while the entropy stays ≥ 0.6, and the 100-episode mean < 100 at 50,000 steps"
            }
            (Lesson::CriticTooFast, true) => "solved (100-episode mean ≥ 475) by 200,000 steps",
            (Lesson::Coupling, false) => {
                return format!(
                    "within {COLLAPSE_WITHIN_S} s at the page's default speed ({} env steps: {PAGE_PACE} env-0 steps/s × {} envs) \
                     the 20-episode mean falls from ≥ 400 to ≤ 150 at least once",
                    thousands(self.collapse_budget() as f64),
                    self.n_envs
                )
            }
            (Lesson::Coupling, true) => {
                return format!(
                    "solved (100-episode mean ≥ 475) and no such fall within the same {COLLAPSE_WITHIN_S} s ({} env steps)",
                    thousands(self.collapse_budget() as f64)
                );
            }
            (Lesson::None, _) => "none (how it learns in 200,000 steps)",
        };
        text.into()
    }

    fn columns(&self) -> &'static [&'static str] {
        match (self.lesson, self.fixed) {
            (Lesson::EntropyCollapse, false) => &["entropy < 0.1 at", "100-ep mean then", "100-ep mean at 200k"],
            (Lesson::EntropyCollapse, true) => &["100-ep mean > 400 at", "min entropy before", "solved at"],
            (Lesson::CriticTooSlow, false) => &["mean explained variance 40k–50k", "100-ep mean at 200k"],
            (Lesson::CriticTooSlow, true) => &["mean explained variance 40k–50k", "solved at"],
            (Lesson::CriticTooFast, false) => &["mean explained variance 20k–50k", "min entropy to 50k", "100-ep mean at 50k"],
            (Lesson::CriticTooFast, true) => &["solved at"],
            (Lesson::Coupling, _) => &["highest 20-ep mean", "fall ≥ 400 → ≤ 150 at", "s after Train at the page's speed", "solved at"],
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
                let met = low.is_some_and(|p| p.mean_reward.is_none_or(|m| m < 200.0)) && t.still_failed();
                let mut cells = match low {
                    Some(p) => vec![steps_text(Some(p.step)), number(p.mean_reward)],
                    None => vec![steps_text(None), "–".into()],
                };
                cells.push(number(t.final_mean()));
                (cells, Some(met))
            }
            (Lesson::EntropyCollapse, true) => {
                let passes = t.points.iter().position(|p| p.mean_reward.is_some_and(|m| m > 400.0));
                let before = &t.points[..passes.unwrap_or(t.points.len())];
                let min_entropy = before.iter().map(|p| p.entropy).fold(f32::INFINITY, f32::min);
                let passed_at = passes.map(|i| t.points[i].step);
                let met = passed_at.is_some_and(|step| step <= SOLVE_BY) && min_entropy > 0.2;
                let cells = vec![steps_text(passed_at), format!("{min_entropy:.3}"), steps_text(solved)];
                (cells, Some(met))
            }
            (Lesson::CriticTooSlow, fixed) => {
                let mean = t.mean_explained_variance(40_000, 50_000);
                let met = match mean {
                    None => false,
                    Some(ev) if fixed => ev > 0.5 && t.solved_in_time(),
                    Some(ev) => ev < 0.2 && t.still_failed(),
                };
                let last = if fixed { steps_text(solved) } else { number(t.final_mean()) };
                (vec![number(mean), last], Some(met))
            }
            (Lesson::CriticTooFast, false) => {
                let mean = t.mean_explained_variance(20_000, FAST_CRITIC_BY);
                let min_entropy = t.between(0, FAST_CRITIC_BY).map(|p| p.entropy).fold(f32::INFINITY, f32::min);
                let met = mean.is_some_and(|ev| ev >= 0.5) && min_entropy >= 0.6 && t.final_mean().is_some_and(|m| m < 100.0);
                (vec![number(mean), format!("{min_entropy:.3}"), number(t.final_mean())], Some(met))
            }
            (Lesson::CriticTooFast, true) => (vec![steps_text(solved)], Some(t.solved_in_time())),
            (Lesson::Coupling, fixed) => {
                let means = t.episodes.window_means(FALL_WINDOW);
                let highest = means.iter().map(|&(_, m)| m).reduce(f64::max);
                let fall = first_fall(&means).filter(|&f| f <= self.steps());
                let seconds = fall.map_or("–".into(), |f| format!("{:.0}", f as f64 / self.page_steps_per_second() as f64));
                let met = if fixed { fall.is_none() && solved.is_some() } else { fall.is_some() };
                (vec![number(highest), steps_text(fall), seconds, steps_text(solved)], Some(met))
            }
            (Lesson::None, _) => (vec![steps_text(solved), number(t.points.last().and_then(|p| p.mean_reward))], None),
        }
    }
}

/// The env step at which the [`FALL_WINDOW`]-episode mean first fell to ≤ 150 after having been ≥ 400.
fn first_fall(means: &[(u64, f64)]) -> Option<u64> {
    let peak = means.iter().position(|&(_, m)| m >= 400.0)?;
    means[peak..].iter().find(|&&(_, m)| m <= 150.0).map(|&(step, _)| step)
}

/// The stretches of a coupling run its signatures compare, in seconds at the
/// page's default speed before the fall: `before` from 4 s to 1 s, `around`
/// the last second, whose updates the student sees as the crash.
const SIGNATURE_WINDOWS_S: [(&str, u64, u64); 2] = [("before", 4, 1), ("around", 1, 0)];

/// The statistics of a stretch the signatures report, as quantiles.
const SIGNATURE_QUANTILES: [(&str, f64); 5] =
    [("lowest", 0.0), ("10th percentile", 0.1), ("median", 0.5), ("90th percentile", 0.9), ("highest", 1.0)];

/// A metric the coupling's signatures read, by the name metrics.rs gives it.
const SIGNATURES: [(&str, fn(&Point) -> Option<f64>); 5] = [
    ("value_loss", |p| Some(p.value_loss as f64)),
    ("grad_norm", |p| Some(p.grad_norm as f64)),
    ("grad_cosine", |p| p.grad_cosine),
    ("explained_variance", |p| p.explained_variance),
    ("entropy", |p| Some(p.entropy as f64)),
];

/// The `q` quantile (0 to 1) of `xs`, by the nearest rank; none when empty.
fn quantile(mut xs: Vec<f64>, q: f64) -> Option<f64> {
    xs.sort_by(f64::total_cmp);
    let last = xs.len().checked_sub(1)?;
    Some(xs[(q * last as f64).round() as usize])
}

/// What sets the collapse apart, if anything: each metric's quantiles over
/// the updates of each of [`SIGNATURE_WINDOWS_S`] in every run that falls,
/// per seed, then over the seeds: the range of each, and in how many seeds
/// it is higher around the fall than before. With the report's text come its
/// claims, by metric and statistic: the range over the seeds of each stretch
/// (`<metric>.<statistic>.before.min`, `….around.max`, …), `….higher`, in how
/// many seeds it is higher around, and `falling`, how many seeds fall.
fn coupling_signatures(criterion: &Criterion, seeds: &[u64], runs: &[Trace]) -> (String, Vec<(String, f64)>) {
    let per_second = criterion.page_steps_per_second();
    let statistics: Vec<&str> = SIGNATURE_QUANTILES.iter().map(|&(name, _)| name).collect();
    let stretches: Vec<String> =
        SIGNATURE_WINDOWS_S.iter().map(|(name, from, to)| format!("**{name}**, from {from} s to {to} s before it")).collect();
    let mut s = format!(
        "\nSignatures: each metric's {} over the updates of two stretches before the fall, timed at the page's default \
         speed: {} (grad_cosine only on the updates that measure it).\n\n| seed | stretch | env steps |",
        statistics.join(" / "),
        stretches.join(", and ")
    );
    for (name, _) in SIGNATURES {
        s += &format!(" {name} |");
    }
    s += "\n|---:|---|---:|";
    s += &"---:|".repeat(SIGNATURES.len());
    s += "\n";
    // Per metric, per seed that falls: the quantiles of each stretch.
    let mut all: Vec<Vec<[[f64; SIGNATURE_QUANTILES.len()]; 2]>> = vec![Vec::new(); SIGNATURES.len()];
    for (&seed, t) in seeds.iter().zip(runs) {
        let Some(fall) = first_fall(&t.episodes.window_means(FALL_WINDOW)) else { continue };
        let mut rows = [String::new(), String::new()];
        let mut got = vec![[[f64::NAN; SIGNATURE_QUANTILES.len()]; 2]; SIGNATURES.len()];
        for (w, &(stretch, from_s, to_s)) in SIGNATURE_WINDOWS_S.iter().enumerate() {
            let (from, to) = (fall.saturating_sub(from_s * per_second), fall - to_s * per_second);
            rows[w] = format!("| {seed} | {stretch} | {}–{} |", thousands(from as f64), thousands(to as f64));
            for (k, (_, read)) in SIGNATURES.iter().enumerate() {
                let xs: Vec<f64> = t.between(from, to).filter_map(read).collect();
                let qs = SIGNATURE_QUANTILES.map(|(_, q)| quantile(xs.clone(), q).unwrap_or(f64::NAN));
                rows[w] += &format!(" {} |", qs.map(short).join(" / "));
                got[k][w] = qs;
            }
        }
        s += &format!("{}\n{}\n", rows[0], rows[1]);
        for (k, q) in got.into_iter().enumerate() {
            all[k].push(q);
        }
    }
    let mut claims = vec![("falling".to_string(), all[0].len() as f64)];
    s += &format!(
        "\nOver the {} seeds that fall: the range (lowest – highest) of each seed's statistic, in how many seeds it is \
         higher around the fall than before, and the range of around ÷ before.\n\n\
         | metric | statistic | before | around | higher around | around ÷ before |\n|---|---|---:|---:|---:|---:|\n",
        all[0].len()
    );
    for ((name, _), per_seed) in SIGNATURES.iter().zip(&all) {
        for (i, (statistic, _)) in SIGNATURE_QUANTILES.iter().enumerate() {
            let range = |xs: Vec<f64>| {
                let xs: Vec<f64> = xs.into_iter().filter(|x| x.is_finite()).collect();
                match (quantile(xs.clone(), 0.0), quantile(xs, 1.0)) {
                    (Some(lo), Some(hi)) => format!("{} – {}", short(lo), short(hi)),
                    _ => "–".into(),
                }
            };
            let before: Vec<f64> = per_seed.iter().map(|q| q[0][i]).collect();
            let around: Vec<f64> = per_seed.iter().map(|q| q[1][i]).collect();
            let higher = per_seed.iter().filter(|q| q[1][i] > q[0][i]).count();
            let key = format!("{name}.{}", claim_key(statistic));
            claims.push((format!("{key}.higher"), higher as f64));
            for (stretch, xs) in [("before", &before), ("around", &around)] {
                let finite: Vec<f64> = xs.iter().copied().filter(|x| x.is_finite()).collect();
                claims.extend(quantile(finite.clone(), 0.0).map(|lo| (format!("{key}.{stretch}.min"), lo)));
                claims.extend(quantile(finite, 1.0).map(|hi| (format!("{key}.{stretch}.max"), hi)));
            }
            // A ratio says something only where every value is positive (not grad_cosine's).
            let positive = before.iter().chain(&around).all(|&x| x > 0.0);
            let ratio: Vec<f64> = if positive { per_seed.iter().map(|q| q[1][i] / q[0][i]).collect() } else { Vec::new() };
            s += &format!(
                "| {name} | {statistic} | {} | {} | {higher} of {} | {} |\n",
                range(before),
                range(around),
                per_seed.len(),
                range(ratio)
            );
        }
    }
    (s, claims)
}

/// About three significant digits, enough to read a signature off.
fn short(x: f64) -> String {
    if !x.is_finite() {
        return "–".into();
    }
    let decimals = (2 - x.abs().log10().floor() as i32).clamp(0, 3) as usize;
    format!("{x:.decimals$}")
}

fn number(x: Option<f64>) -> String {
    x.map_or("–".into(), |x| format!("{x:.2}"))
}

/// Updates between checks of [`Criterion::decided`], which reads the whole trace.
const CHECK_EVERY: usize = 200;

/// Trains until the criterion is decided or its budget of env steps is spent.
fn train(config: Config, criterion: &Criterion) -> Result<Trace, String> {
    let every = config.diagnostics_every;
    let mut trainer = Trainer::new(config).map_err(|e| e.to_string())?;
    let mut trace = Trace { points: Vec::new(), episodes: Episodes::default(), solved_at: None };
    while trainer.metrics().global_step < criterion.steps() {
        let m = trainer.update().map_err(|e| e.to_string())?;
        let measured = (m.updates - 1).is_multiple_of(every);
        trace.points.push(Point {
            step: m.global_step,
            entropy: m.entropy,
            mean_reward: m.mean_reward,
            explained_variance: m.explained_variance,
            value_loss: m.value_loss,
            grad_norm: m.grad_norm,
            grad_cosine: m.grad_cosine.filter(|_| measured),
        });
        trace.episodes.record(&trainer);
        trace.solved_at = solved_at(&trainer);
        if trace.points.len().is_multiple_of(CHECK_EVERY) && criterion.decided(&trace) {
            break;
        }
    }
    Ok(trace)
}

/// The presets of the failure modes and their remedies, and `online`, in the
/// page's order but each remedy beside its failure, wherever the menu lists it.
fn lesson_presets() -> Vec<String> {
    let teaches = |name: &str| name == "online" || preset_notes(name).is_some_and(|n| n.lesson.is_some());
    let failure_at = |name: &str| {
        let failure = preset_notes(name).and_then(|n| n.lesson).map(|l| l.failure_preset);
        failure.and_then(|f| preset_names().iter().position(|&p| p == f))
    };
    let mut names: Vec<&str> = preset_names().iter().copied().filter(|n| teaches(n)).collect();
    names.sort_by_key(|&n| failure_at(n));
    names.into_iter().map(String::from).collect()
}

fn parse_args(args: &[String]) -> Result<Runs, String> {
    let mut runs = Runs {
        presets: lesson_presets(),
        seeds: default_seeds(),
        threads: 2,
        out: Some("bench/failure_modes.md".into()),
        overrides: Map::new(),
    };
    // No switches, so every flag comes with a value.
    read_flags(args, USAGE, &[], |flag, value| runs.take(flag, value.unwrap_or_default()))?;
    runs.check()?;
    Ok(runs)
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

fn report(args: &Runs, traces: &[Vec<Trace>]) -> Result<String, String> {
    let mut s = format!(
        "# Failure modes and their remedies\n\nWritten by `make bench` (`cargo run --release --bin failure_modes`): \
         each preset on seeds {}; a criterion holds when at least {} in {} of the seeds other than {PAGE_SEED} meet it, \
         and for a failure also seed {PAGE_SEED}, the page's default.\n",
        seeds_text(&args.seeds),
        MIN_SHARE_MET.0,
        MIN_SHARE_MET.1
    );
    if let Some(overrides) = args.overrides_text() {
        s += &format!("\n{overrides}");
    }
    let mut summary = String::from("\n## Summary\n\n| preset | criterion | seeds met | holds |\n|---|---|---:|---|\n");
    for (preset, runs) in args.presets.iter().zip(traces) {
        let config = args.config(preset, 0)?;
        let criterion = Criterion::of(preset, &config);
        let title = preset_notes(preset).map_or(String::new(), |n| format!(": {}", n.title));
        s += &format!("\n## `{preset}`{title}\n\nSettings (changed from the tutorial's): {}.\n\n", settings_text(&config));
        s += &format!("Criterion: {}.\n\n| seed | {} | met |\n|---:|", criterion.text(), criterion.columns().join(" | "));
        s += &"---:|".repeat(criterion.columns().len());
        s += "---|\n";
        let (mut met, mut counted, mut page_seed) = (0, 0, None);
        for (&seed, trace) in args.seeds.iter().zip(runs) {
            let (cells, verdict) = criterion.judge(trace);
            let ok = verdict == Some(true);
            if seed == PAGE_SEED {
                page_seed = Some(ok);
            } else {
                met += usize::from(ok);
                counted += 1;
            }
            let mark = verdict.map_or("–", |v| if v { "yes" } else { "no" });
            s += &format!("| {seed} | {} | {mark} |\n", cells.join(" | "));
        }
        if criterion.lesson == Lesson::Coupling && !criterion.fixed {
            s += &coupling_signatures(&criterion, &args.seeds, runs).0;
        }
        let share_met = met * MIN_SHARE_MET.1 >= counted * MIN_SHARE_MET.0;
        let holds = if criterion.lesson == Lesson::None {
            "–"
        } else if share_met && (criterion.fixed || page_seed != Some(false)) {
            "yes"
        } else {
            "**no**"
        };
        let page_text = page_seed.map_or(String::new(), |ok| format!(", seed {PAGE_SEED}: {}", if ok { "yes" } else { "no" }));
        let count = if criterion.lesson == Lesson::None { "–".into() } else { format!("{met}/{counted}{page_text}") };
        summary += &format!("| `{preset}` | {} | {count} | {holds} |\n", criterion.text());
    }
    s += &summary;
    Ok(s)
}

fn run(args: Runs) -> Result<(), String> {
    let traces = args.run_all(|preset, config| {
        let criterion = Criterion::of(preset, &config);
        train(config, &criterion)
    })?;
    let text = report(&args, &traces)?;
    println!("{text}");
    args.write(&text)?;
    if args.overrides.is_empty() && args.presets == lesson_presets() && args.seeds == default_seeds() {
        write_claims("failure_modes", claims(&args, &traces)?)
    } else {
        eprintln!("the failure_modes claims were not written: they come from every lesson preset, seeds {}, and no overrides", seeds_text(&default_seeds()));
        Ok(())
    }
}

/// The claims the lessons' notes cite: the rule (`min_met`, `share_of`,
/// `page_seed`), and by preset and column of its table:
/// `<preset>.<column>.min`, `.max` and `.median` over the seeds other than
/// [`PAGE_SEED`] of every number the column holds, `.page` at [`PAGE_SEED`]
/// (for a column of env steps, the same in `.seconds.` at the page's default
/// speed, whole seconds), and `<preset>.met` and `<preset>.seeds`, how many of those seeds met the
/// criterion; for the coupling failure, its signatures' claims under
/// `<preset>.signature.` ([`coupling_signatures`]).
fn claims(args: &Runs, traces: &[Vec<Trace>]) -> Result<Vec<(String, f64)>, String> {
    // The rule itself: at least `min_met` in `share_of` seeds, and the page's seed.
    let mut claims = vec![
        ("min_met".to_string(), MIN_SHARE_MET.0 as f64),
        ("share_of".to_string(), MIN_SHARE_MET.1 as f64),
        ("page_seed".to_string(), PAGE_SEED as f64),
    ];
    for (preset, runs) in args.presets.iter().zip(traces) {
        let criterion = Criterion::of(preset, &args.config(preset, 0)?);
        let judged: Vec<(u64, (Vec<String>, Option<bool>))> = args.seeds.iter().zip(runs).map(|(&seed, trace)| (seed, criterion.judge(trace))).collect();
        let others = || judged.iter().filter(|(seed, _)| *seed != PAGE_SEED).map(|(_, judged)| judged);
        if criterion.lesson != Lesson::None {
            claims.push((format!("{preset}.met"), others().filter(|(_, verdict)| *verdict == Some(true)).count() as f64));
        }
        claims.push((format!("{preset}.seeds"), others().count() as f64));
        for (c, column) in criterion.columns().iter().enumerate() {
            let key = format!("{preset}.{}", claim_key(column));
            let mut values: Vec<f64> = others().filter_map(|(cells, _)| cell_number(&cells[c])).collect();
            values.sort_by(f64::total_cmp);
            // A column of env steps ("… at") is also read as the seconds it takes at the page's default speed.
            let per_second = criterion.page_steps_per_second() as f64;
            let scales: &[(&str, f64)] = if column.ends_with(" at") { &[("", 1.0), (".seconds", per_second)] } else { &[("", 1.0)] };
            for &(unit, per) in scales {
                let in_unit = |x: f64| if per == 1.0 { x } else { (x / per).round() };
                if let (Some(&min), Some(&max)) = (values.first(), values.last()) {
                    let n = values.len();
                    claims.push((format!("{key}{unit}.min"), in_unit(min)));
                    claims.push((format!("{key}{unit}.max"), in_unit(max)));
                    claims.push((format!("{key}{unit}.median"), in_unit((values[(n - 1) / 2] + values[n / 2]) / 2.0)));
                }
                if let Some(page) = judged.iter().find(|(seed, _)| *seed == PAGE_SEED).and_then(|(_, (cells, _))| cell_number(&cells[c])) {
                    claims.push((format!("{key}{unit}.page"), in_unit(page)));
                }
            }
        }
        if criterion.lesson == Lesson::Coupling && !criterion.fixed {
            let (_, signatures) = coupling_signatures(&criterion, &args.seeds, runs);
            claims.extend(signatures.into_iter().map(|(name, value)| (format!("{preset}.signature.{name}"), value)));
        }
    }
    Ok(claims)
}

/// A column's header as a claim's name: "100-ep mean > 400 at" is `100_ep_mean_400_at`.
fn claim_key(column: &str) -> String {
    let words: Vec<String> = column.split(|c: char| !c.is_ascii_alphanumeric()).filter(|w| !w.is_empty()).map(str::to_ascii_lowercase).collect();
    words.join("_")
}

/// The number a table cell shows ("45,384", "0.83"); none for "–" or "not by 200,000".
fn cell_number(cell: &str) -> Option<f64> {
    cell.replace(',', "").parse().ok()
}

/// Seeds 0–9 and the page's.
fn default_seeds() -> Vec<u64> {
    (0..10).chain([PAGE_SEED]).collect()
}

fn main() -> ExitCode {
    main_with(USAGE, |args| parse_args(args).and_then(run))
}
