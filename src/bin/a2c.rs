//! Native command line: `a2c --preset seed --seed 42 --total-timesteps 500000`.
//!
//! Every config key is a flag of the same name (`--n_steps 5`, `--gae_lambda=0.9`),
//! listed by `--help` from the field table; the run's own flags are in [`RUN_FLAGS`].
//! `--seeds 0-9` (seeds and ranges) trains those seeds in parallel and prints their summary.
use a2c_playground::a2c::config::{fields, flag_value, preset_names, Config, Kind, PRESET_KEY};
use a2c_playground::a2c::csv;
use a2c_playground::a2c::metrics::Metrics;
use a2c_playground::a2c::trainer::Trainer;
use a2c_playground::bench::{main_with, number_flag, parse_seeds, read_flags, thousands};
use a2c_playground::seeds;
use serde_json::{Map, Value};
use std::io::{IsTerminal, Write};
use std::process::ExitCode;
use std::time::{Duration, Instant};

const USAGE: &str = "usage: a2c [--preset NAME] [--<config key> VALUE ...] [--total-timesteps N]
           [--log-interval UPDATES] [--csv FILE] [--seeds 0-4,7] [--quiet | --progress]
           (--help lists every flag)";

/// The run's own flags: the flag and its value, what it does, its default.
const RUN_FLAGS: &[(&str, &str, &str)] = &[
    ("total-timesteps N", "Train until at least N env steps.", "500000"),
    ("log-interval UPDATES", "Print the log line every UPDATES updates.", "10"),
    ("csv FILE", "Write every update's metrics to FILE as CSV (the columns of metricNames()); with --seeds, a seed column first and one row per seed per update.", "none"),
    ("seeds LIST", "Train these seeds (e.g. 0-9 or 0-4,7) in parallel threads, one per core, and print how many solved (a 20-episode mean of 475) and the median env steps to solve.", "one run at --seed"),
    ("quiet", "No progress line.", ""),
    ("progress", "The progress line even when standard error is not a terminal (a log file, a pipe).", ""),
    ("help", "This list.", ""),
];

/// The help's lines wrap at this width.
const WIDTH: usize = 100;
const INDENT: &str = "        ";

/// Every flag with its doc and default: the run's, then each config key's
/// from the field table.
fn help() -> String {
    let mut out = format!("{USAGE}\n\n");
    out.push_str(&wrapped(
        "Trains A2C on CartPole-v1 and prints the tutorial's log line to standard output every --log-interval \
updates, then a last line with the final mean reward. While it trains, a progress line (env steps, mean reward, \
time left) is redrawn on standard error a few times a second when standard error is a terminal; --quiet turns it \
off, --progress on. A flag's value follows it (--lr 0.001) or an = (--lr=0.001).",
        "",
    ));
    out.push_str("\nRun flags:\n");
    for &(flag, doc, default) in RUN_FLAGS {
        let default = if default.is_empty() { String::new() } else { format!(" Default: {default}.") };
        push_flag(&mut out, flag, &format!("{doc}{default}"));
    }
    out.push_str("\nConfig flags (the defaults are the tutorial's; --preset changes them):\n");
    let presets = preset_names().join(", ");
    push_flag(&mut out, &format!("{PRESET_KEY} NAME"), &format!("The base config the other config flags override: {presets}."));
    let defaults = Config::default().to_json_value();
    for field in fields() {
        let flag = format!("{} {}", field.name, placeholder(&field.kind));
        let doc = format!("{} Accepts {}. Default: {}.", field.doc, field.kind.describe(), defaults[field.name]);
        push_flag(&mut out, &flag, &doc);
    }
    out
}

/// What a flag's value looks like in the list.
fn placeholder(kind: &Kind) -> String {
    match kind {
        Kind::Int { .. } => "N".into(),
        Kind::Float { .. } => "X".into(),
        Kind::Bool => "true|false".into(),
        Kind::Choice(names) => names.join("|"),
        Kind::Optional(inner) => format!("{}|null", placeholder(inner)),
    }
}

/// `  --flag VALUE` and its doc under it.
fn push_flag(out: &mut String, flag: &str, doc: &str) {
    out.push_str(&format!("  --{flag}\n"));
    out.push_str(&wrapped(doc, INDENT));
}

/// `text` in lines of at most [`WIDTH`] characters, each after `indent`.
fn wrapped(text: &str, indent: &str) -> String {
    let mut out = String::new();
    let mut line = String::from(indent);
    for word in text.split(' ') {
        if line.len() > indent.len() && line.chars().count() + 1 + word.chars().count() > WIDTH {
            out.push_str(line.trim_end());
            out.push('\n');
            line = String::from(indent);
        }
        line.push_str(word);
        line.push(' ');
    }
    out.push_str(line.trim_end());
    out.push('\n');
    out
}

/// When the progress line shows.
#[derive(Clone, Copy, PartialEq)]
enum Show {
    OnTerminal,
    Always,
    Never,
}

struct Run {
    config: Config,
    total_timesteps: u64,
    log_interval: u64,
    csv: Option<String>,
    progress: Show,
    /// `--seeds`: these seeds of the config keys given, rather than one run.
    seeds: Option<(Vec<u64>, Map<String, Value>)>,
}

fn parse_args(args: &[String]) -> Result<Run, String> {
    let mut keys = Map::new();
    let mut run = Run {
        config: Config::default(),
        total_timesteps: 500_000,
        log_interval: 10,
        csv: None,
        progress: Show::OnTerminal,
        seeds: None,
    };
    read_flags(args, USAGE, &["quiet", "progress"], |flag, value| {
        let value = value.unwrap_or_default();
        let whole = |v: &str| number_flag(flag, v, "a whole number", |_: &u64| true);
        match flag {
            "total-timesteps" => run.total_timesteps = whole(value)?,
            "log-interval" => run.log_interval = whole(value)?.max(1),
            "csv" => run.csv = Some(value.to_string()),
            "seeds" => run.seeds = Some((parse_seeds(value)?, Map::new())),
            "quiet" | "progress" if !value.is_empty() => return Err(format!("--{flag} takes no value")),
            "quiet" => run.progress = Show::Never,
            "progress" => run.progress = Show::Always,
            key => drop(keys.insert(key.to_string(), flag_value(value))),
        }
        Ok(())
    })?;
    run.config = Config::from_json_value(&Value::Object(keys.clone())).map_err(|e| e.to_string())?;
    if let Some((_, seed_keys)) = &mut run.seeds {
        *seed_keys = keys;
    }
    Ok(run)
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

/// The progress line on standard error, redrawn in place at most
/// [`Progress::EVERY`]; standard output gets whole lines between redraws.
struct Progress {
    on: bool,
    total: u64,
    start: Instant,
    drawn: Option<Instant>,
}

impl Progress {
    const EVERY: Duration = Duration::from_millis(250);

    fn new(show: Show, total: u64) -> Progress {
        let on = match show {
            Show::OnTerminal => std::io::stderr().is_terminal(),
            Show::Always => true,
            Show::Never => false,
        };
        Progress { on, total, start: Instant::now(), drawn: None }
    }

    fn tick(&mut self, m: &Metrics) {
        if !self.on || self.drawn.is_some_and(|t| t.elapsed() < Self::EVERY) {
            return;
        }
        let done = m.global_step.min(self.total);
        let elapsed = self.start.elapsed().as_secs_f64();
        let left = if done > 0 { elapsed * (self.total - done) as f64 / done as f64 } else { f64::NAN };
        let reward = m.mean_reward.map_or("–".to_string(), |r| format!("{r:.1}"));
        let percent = 100.0 * done as f64 / self.total.max(1) as f64;
        // \r returns to the line's start and \x1b[K clears what a longer line left.
        eprint!(
            "\r{} / {} env steps ({percent:.0}%) | mean reward {reward} | ETA {}\x1b[K",
            thousands(done as f64),
            thousands(self.total as f64),
            clock(left)
        );
        let _ = std::io::stderr().flush();
        self.drawn = Some(Instant::now());
    }

    /// Removes the line, so what follows on the terminal starts clean.
    fn clear(&mut self) {
        if self.drawn.take().is_some() {
            eprint!("\r\x1b[K");
        }
    }
}

/// Seconds as `m:ss` or `h:mm:ss`.
fn clock(seconds: f64) -> String {
    if !seconds.is_finite() {
        return "–".into();
    }
    let s = seconds.round() as u64;
    match s / 3600 {
        0 => format!("{}:{:02}", s / 60, s % 60),
        h => format!("{h}:{:02}:{:02}", s / 60 % 60, s % 60),
    }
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
    let mut progress = Progress::new(run.progress, run.total_timesteps);
    while trainer.metrics().global_step < run.total_timesteps {
        let m = match trainer.update() {
            Ok(m) => m,
            Err(e) => {
                progress.clear();
                return Err(e.to_string());
            }
        };
        if let Some(f) = csv_file.as_mut() {
            writeln!(f, "{}", csv::row(m, 0)).map_err(|e| e.to_string())?;
        }
        if m.updates % run.log_interval == 0 && m.episodes > 0 {
            progress.clear();
            println!("{}", log_line(m));
        }
        progress.tick(m);
    }
    progress.clear();
    let m = trainer.metrics();
    println!("Training complete! Final mean reward: {:.2}", m.mean_reward.unwrap_or(f64::NAN));
    Ok(())
}

fn main() -> ExitCode {
    main_with(&help(), |args| parse_args(args).and_then(run))
}
