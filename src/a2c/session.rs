//! One run as the page trains and draws it: the run, the optional companion
//! trained beside it for comparison, and the [`Frame`] of what is new since
//! the page last drew. Time comes in from outside (a clock the caller
//! passes), so a session given the same clock readings does the same thing.
use super::config::{Config, MAX_A3C_WORKERS};
use super::feed::PAGE_TRACE_WIDTH;
use super::frame::{Bounds, Frame, Frames, CHART_COLUMNS, PAGE_BOUNDS, SPS};
use super::metrics::Metrics;
use super::run::Run;
use super::trainer::{checkpoint_of_text, Trainer};
use crate::error::{Error, Result};
use crate::snapshot::{Reader, Writer};

/// The key of a saved run's charts (see [`Session::checkpoint_json`]).
const CHARTS_KEY: &str = "charts";

/// Window over which [`SPS`] is measured, in ms.
pub const SPS_WINDOW_MS: f64 = 250.0;

/// What a companion's number of A3C workers must be, as errors say it.
pub fn companion_workers() -> String {
    format!("a whole number of A3C workers from 1 to {MAX_A3C_WORKERS}")
}

/// The companion of a run compared with A3C: the same settings as A3C with
/// `workers` workers, or as plain A2C when the run is itself A3C. Errors
/// name `compare`, since the settings the companion cannot run with may
/// come from a preset rather than from the caller.
pub fn companion_config(config: &Config, workers: usize) -> Result<Config> {
    // Checked beside an A3C run too, where it goes unused, so that a wrong number is never ignored.
    if !(1..=MAX_A3C_WORKERS).contains(&workers) {
        return Err(Error::new(format!("compare: expected {}, got {workers}", companion_workers())));
    }
    companion_settings(config, workers).map_err(|e| {
        let companion = if config.a3c_workers > 0 { "plain A2C".to_string() } else { format!("A3C with {workers} workers") };
        Error::new(format!("compare: the companion ({companion}) cannot run with these settings: {}", e.0))
    })
}

/// The settings of [`companion_config`] for `workers` it accepts, refused
/// in the validator's own words: for the page, whose own words say already
/// which comparison cannot be made.
pub fn companion_settings(config: &Config, workers: usize) -> Result<Config> {
    let mut json = config.to_json_value();
    json["a3c_workers"] = (if config.a3c_workers > 0 { 0 } else { workers }).into();
    // Validated again: some settings (several critic steps per update) have no A3C form.
    Config::from_json_value(&json)
}

/// The episodes and metrics of [`Session::train`].
#[derive(Clone, Debug, PartialEq)]
pub struct Trained {
    /// The main run's metrics row after the last update.
    pub latest: Vec<f64>,
    /// For each finished episode, the global step of the update it ended in.
    pub steps: Vec<f64>,
    /// Each finished episode's return.
    pub rewards: Vec<f64>,
    /// For each update that measured `pg_variance` (every
    /// `diagnostics_every`-th), its global step and that variance.
    pub pg_steps: Vec<f64>,
    pub pg_variance: Vec<f64>,
}

#[derive(Clone, Debug)]
pub struct Session {
    main: Run,
    companion: Option<Run>,
    frames: Frames,
    speed: Speed,
    /// Where each of [`CHART_COLUMNS`] is in the main run's metrics row (`None`: [`SPS`]).
    chart_sources: [Option<usize>; CHART_COLUMNS.len()],
    /// Env 0's steps in the last drawn update; `None` before the first.
    env0_steps: Option<u64>,
    /// What loading the run could not restore (see [`Session::load_note`]).
    load_note: Option<String>,
}

impl Session {
    /// A fresh run of `config`, and with `compare` = Some(workers) its
    /// A3C companion ([`companion_config`]).
    pub fn new(config: Config, compare: Option<usize>) -> Result<Session> {
        let companion = compare.map(|workers| companion_config(&config, workers)).transpose()?;
        let main = Trainer::new(config)?;
        let companion = companion.map(Trainer::new).transpose()?;
        Ok(Session::of(main, companion, PAGE_BOUNDS))
    }

    /// A session that resumes a saved run ([`Session::checkpoint_json`], or a
    /// trainer's checkpoint, which has no charts), with no companion: its
    /// charts as they were saved, its metrics and env 0 in the first frame.
    pub fn from_checkpoint_json(text: &str) -> Result<Session> {
        let saved = checkpoint_of_text(text)?;
        let mut session = Session::of(Trainer::from_checkpoint_value(&saved)?, None, PAGE_BOUNDS);
        let charts_note = match saved.get(CHARTS_KEY) {
            Some(charts) => {
                let charts = charts.as_str().ok_or_else(|| Error::new(format!("checkpoint: \"{CHARTS_KEY}\" must be a string")))?;
                let mut r = Reader::from_base64(charts)?;
                session.frames.load_charts(&mut r)?;
                r.finish()?;
                None
            }
            None => Some("The file holds no charts (a trainer's checkpoint, or a run saved before runs kept them): they start from here."),
        };
        let trainer_note = session.main.trainer().load_note();
        session.load_note = match (trainer_note, charts_note) {
            (Some(a), Some(b)) => Some(format!("{a} {b}")),
            (a, b) => a.or(b).map(String::from),
        };
        session.frames.show_latest(session.main.metrics_row());
        let row = session.main.present_row()?;
        session.frames.add_trace(&row);
        Ok(session)
    }

    /// For a run loaded from a file, the one line that says what of it
    /// starts afresh ([`Trainer::load_note`], and the charts when the file
    /// has none); none otherwise.
    pub fn load_note(&self) -> Option<&str> {
        self.load_note.as_deref()
    }

    /// The main run's checkpoint ([`Trainer::checkpoint_json`]) with its
    /// charts as the page keeps them, so a loaded run looks as it was.
    pub fn checkpoint_json(&self) -> String {
        let mut saved = self.main.trainer().checkpoint_value();
        let mut w = Writer::default();
        self.frames.save_charts(&mut w);
        saved[CHARTS_KEY] = w.into_base64().into();
        saved.to_string()
    }

    /// A session of `main` and `companion` (trainers fresh or resumed) that
    /// keeps `bounds` of each part of a frame.
    pub fn of(main: Trainer, companion: Option<Trainer>, bounds: Bounds) -> Session {
        let chart_sources = CHART_COLUMNS.map(|column| {
            let metric = Metrics::NAMES.iter().position(|&name| name == column);
            (column != SPS).then(|| metric.expect("every chart column but sps is a metric"))
        });
        Session {
            main: Run::new(main),
            companion: companion.map(Run::new),
            frames: Frames::new(bounds),
            speed: Speed::default(),
            chart_sources,
            env0_steps: None,
            load_note: None,
        }
    }

    pub fn main(&self) -> &Run {
        &self.main
    }

    pub fn main_mut(&mut self) -> &mut Run {
        &mut self.main
    }

    pub fn companion(&self) -> Option<&Run> {
        self.companion.as_ref()
    }

    /// How many steps env 0 takes in an update, which paces training to
    /// env 0's clock: `n_steps`; in the mc modes a whole episode, whose
    /// length the last drawn update gives (`n_steps` before the first).
    pub fn env0_steps_per_update(&self) -> u64 {
        let config = self.main.trainer().config();
        match self.env0_steps {
            Some(steps) if config.advantage.whole_episodes() => steps,
            _ => config.n_steps as u64,
        }
    }

    /// Whole updates of the main run (each with the companion's until it has
    /// caught up in env steps), at most `due` of them and none begun once
    /// `budget_ms` have passed on `clock` (ms); env 0's steps in all, for
    /// the pacing. Each update's [`SPS`] is measured on `clock`.
    pub fn advance(&mut self, due: u64, budget_ms: f64, clock: &mut dyn FnMut() -> Result<f64>) -> Result<u64> {
        let start = clock()?;
        let mut steps = 0;
        for _ in 0..due {
            if clock()? - start >= budget_ms {
                break;
            }
            self.update(Some(&mut *clock))?;
            steps += self.env0_steps_per_update();
        }
        Ok(steps)
    }

    /// One update, as [`Session::advance`] makes them, but untimed: its [`SPS`] is NaN.
    pub fn step(&mut self) -> Result<()> {
        self.update(None)
    }

    /// [`SPS`] is measured afresh from `now_ms` (after a pause, the paused
    /// time does not count), NaN until a whole window has passed.
    pub fn restart_speed(&mut self, now_ms: f64) {
        self.speed = Speed { t: now_ms, steps: self.global_step(), value: f64::NAN };
    }

    /// Env-0 rows not from training (the policy run on its own), for the
    /// next frame: whole rows of [`PAGE_TRACE_WIDTH`], or an error and none added.
    pub fn add_trace(&mut self, rows: &[f32]) -> Result<()> {
        if rows.len() % PAGE_TRACE_WIDTH != 0 {
            return Err(Error::new(format!(
                "rows: expected whole rows of {PAGE_TRACE_WIDTH} numbers (the trace's columns), got {} numbers",
                rows.len()
            )));
        }
        self.frames.add_trace(rows);
        Ok(())
    }

    /// Everything new since the last frame; `None` when there is nothing.
    pub fn frame(&mut self) -> Option<Frame> {
        self.frames.take()
    }

    /// Whole updates of the main run alone, undrawn, until it has `target`
    /// env steps or `budget_ms` have passed on `clock`: what a page's
    /// several seeds train. The companion waits.
    pub fn train(&mut self, target: u64, budget_ms: f64, clock: &mut dyn FnMut() -> Result<f64>) -> Result<Trained> {
        let start = clock()?;
        let (mut steps, mut rewards, mut pg_steps, mut pg_variance) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        while self.global_step() < target && clock()? - start < budget_ms {
            if let Some(variance) = self.main.update()?.pg_variance {
                pg_steps.push(self.global_step() as f64);
                pg_variance.push(variance);
            }
            let finished = self.main.take_finished();
            steps.extend(finished.rewards.iter().map(|_| finished.global_step as f64));
            rewards.extend(finished.rewards);
        }
        Ok(Trained { latest: self.main.metrics_row(), steps, rewards, pg_steps, pg_variance })
    }

    fn global_step(&self) -> u64 {
        self.main.trainer().metrics().global_step
    }

    /// One drawn update of the main run, then the companion's until it
    /// stands at as many env steps, so both curves stand at equal env steps.
    /// A clock that fails once the main run has updated is reported after the
    /// update is whole (drawn, the companion caught up), so a failed slice
    /// leaves no update half drawn.
    fn update(&mut self, clock: Option<&mut dyn FnMut() -> Result<f64>>) -> Result<()> {
        self.main.update()?;
        let now = clock.map(|clock| clock()).transpose();
        let trace = self.main.page_trace();
        self.env0_steps = Some((trace.len() / PAGE_TRACE_WIDTH) as u64);
        self.frames.add_trace(trace);
        self.frames.add_episodes(&self.main.take_finished());
        let global_step = self.global_step();
        let sps = match now {
            Ok(Some(t)) => self.speed.measure(t, global_step),
            _ => f64::NAN,
        };
        let latest = self.main.metrics_row();
        let row = self.chart_sources.map(|source| source.map_or(sps, |i| latest[i]));
        self.frames.add_metrics(global_step as f64, &row, latest, sps);
        if let Some(companion) = &mut self.companion {
            while companion.trainer().metrics().global_step < global_step {
                companion.update()?;
                self.frames.add_compare(&companion.take_finished(), companion.metrics_row());
            }
        }
        now.map(drop)
    }
}

/// Env steps per second of wall-clock time, over windows of [`SPS_WINDOW_MS`].
#[derive(Clone, Copy, Debug)]
struct Speed {
    /// When the window began (ms), and the global step then.
    t: f64,
    steps: u64,
    /// NaN until a whole window has been measured: a gap, not a false zero.
    value: f64,
}

impl Default for Speed {
    fn default() -> Speed {
        Speed { t: 0.0, steps: 0, value: f64::NAN }
    }
}

impl Speed {
    fn measure(&mut self, now: f64, global_step: u64) -> f64 {
        if now - self.t >= SPS_WINDOW_MS {
            self.value = (global_step - self.steps) as f64 * 1000.0 / (now - self.t);
            self.t = now;
            self.steps = global_step;
        }
        self.value
    }
}
