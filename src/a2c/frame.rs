//! What the page draws of a run, kept between its animation frames and
//! handed over as one [`Frame`]. The charts' series cover the whole run, min/max
//! downsampled here and only here, and the scatter holds the newest points,
//! so the page draws what a frame brings as it is; the env-0 trace is a
//! stream of the rows since the last frame, which the page plays back at its
//! own pace. Every part is bounded, so a page that stops asking (hidden,
//! busy) never makes the memory grow.
use super::downsample::MinMaxSeries;
use super::feed::{Finished, PAGE_TRACE_WIDTH, SCATTER_WIDTH};
use super::metrics::{explained_variance, METRIC_FIELDS};
use crate::error::{Error, Result};
use crate::snapshot::{Reader, Snapshot, Writer};
use std::collections::VecDeque;

/// The metric chart's columns after x = global_step: every metric whose
/// declaration row names a chart ([`METRIC_FIELDS`]), in row order, then
/// [`SPS`]. The page takes them from `frameLayout()`.
pub const CHART_COLUMNS: [&str; CHARTED + 1] = {
    let mut columns = [SPS; CHARTED + 1];
    let (mut i, mut j) = (0, 0);
    while i < METRIC_FIELDS.len() {
        if METRIC_FIELDS[i].chart.is_some() {
            columns[j] = METRIC_FIELDS[i].name;
            j += 1;
        }
        i += 1;
    }
    columns
};
/// How many metrics a chart draws.
const CHARTED: usize = {
    let (mut i, mut n) = (0, 0);
    while i < METRIC_FIELDS.len() {
        n += METRIC_FIELDS[i].chart.is_some() as usize;
        i += 1;
    }
    n
};
/// Env steps per second of wall-clock training time, measured by the session.
pub const SPS: &str = "sps";
/// The episode charts' columns after x = the global step of the update the
/// episode ended in (the page's EPISODE_COLUMNS, checked likewise).
pub const EPISODE_COLUMNS: [&str; 2] = ["reward", "mean100"];

/// The layout of a saved run's charts ([`Frames::save_charts`]): a change to
/// it, or to the series' bounds, needs a new version.
const CHARTS_VERSION: u64 = 1;

/// How much of each part a [`Frames`] keeps.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bounds {
    /// Points of a chart series, besides the open bucket's two (a multiple of 4).
    pub series: usize,
    /// Scatter rows: the newest.
    pub scatter: usize,
    /// Trace rows waiting for the next frame: the newest.
    pub trace: usize,
}

/// The page's bounds: a chart over a whole run in a few thousand points, the
/// scatter's last ~2000, and some seconds of env 0 at the fastest playback.
pub const PAGE_BOUNDS: Bounds = Bounds { series: 2048, scatter: 2000, trace: 1024 };

/// Everything new since the last frame. A part that has not changed is
/// `None`: the page keeps what it has.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// Columns [x, …[`CHART_COLUMNS`]] over the whole run, downsampled.
    pub metrics: Option<Vec<Vec<f64>>>,
    /// Columns [x, …[`EPISODE_COLUMNS`]] of the main run's episodes.
    pub episodes: Option<Vec<Vec<f64>>>,
    /// The same of the companion's episodes.
    pub compare: Option<Vec<Vec<f64>>>,
    /// The newest scatter rows of [`SCATTER_WIDTH`], oldest first.
    pub scatter: Option<Vec<f32>>,
    /// The explained variance of those rows' V(s_t) for their G_t (NaN when
    /// the returns do not vary), with the scatter.
    pub scatter_ev: Option<f64>,
    /// Env 0's rows of [`PAGE_TRACE_WIDTH`] since the last frame (possibly none).
    pub trace: Vec<f32>,
    /// The main run's last metrics row (its `metric_names()` order), if it updated.
    pub latest: Option<Vec<f64>>,
    /// The companion's, if it updated.
    pub compare_latest: Option<Vec<f64>>,
    /// The last update's [`SPS`] (NaN when none was measured).
    pub sps: f64,
}

/// What has come since the last [`Frames::take`].
#[derive(Clone, Debug)]
pub struct Frames {
    metrics: MinMaxSeries,
    episodes: MinMaxSeries,
    compare: MinMaxSeries,
    scatter: Rows,
    trace: Rows,
    metrics_changed: bool,
    episodes_changed: bool,
    compare_changed: bool,
    scatter_changed: bool,
    latest: Option<Vec<f64>>,
    compare_latest: Option<Vec<f64>>,
    sps: f64,
}

impl Frames {
    pub fn new(bounds: Bounds) -> Frames {
        let series = |columns: usize| MinMaxSeries::new(columns, bounds.series).expect("the series bound is a multiple of 4, at least 8");
        Frames {
            metrics: series(CHART_COLUMNS.len()),
            episodes: series(EPISODE_COLUMNS.len()),
            compare: series(EPISODE_COLUMNS.len()),
            scatter: Rows::new(SCATTER_WIDTH, bounds.scatter),
            trace: Rows::new(PAGE_TRACE_WIDTH, bounds.trace),
            metrics_changed: false,
            episodes_changed: false,
            compare_changed: false,
            scatter_changed: false,
            latest: None,
            compare_latest: None,
            sps: f64::NAN,
        }
    }

    /// One update of the main run: its chart row ([`CHART_COLUMNS`] values),
    /// its whole metrics row and the steps per second measured so far.
    pub fn add_metrics(&mut self, global_step: f64, row: &[f64], latest: Vec<f64>, sps: f64) {
        self.metrics.push(global_step, row);
        self.metrics_changed = true;
        self.latest = Some(latest);
        self.sps = sps;
    }

    /// The main run's finished episodes and their scatter rows.
    pub fn add_episodes(&mut self, finished: &Finished) {
        self.episodes_changed |= push_episodes(&mut self.episodes, finished);
        if !finished.scatter.is_empty() {
            self.scatter.push(&finished.scatter);
            self.scatter_changed = true;
        }
    }

    /// One update of the companion: its finished episodes and metrics row.
    pub fn add_compare(&mut self, finished: &Finished, latest: Vec<f64>) {
        self.compare_changed |= push_episodes(&mut self.compare, finished);
        self.compare_latest = Some(latest);
    }

    /// The main run's metrics row as it stands, with no new update: what a
    /// page shows first of a run it has been handed.
    pub fn show_latest(&mut self, latest: Vec<f64>) {
        self.latest = Some(latest);
    }

    /// The main run's charts as a saved run carries them: its metrics and
    /// episode series and the scatter (the companion's are not saved: a
    /// loaded run has none).
    pub fn save_charts(&self, w: &mut Writer) {
        w.u64(CHARTS_VERSION);
        self.metrics.save(w);
        self.episodes.save(w);
        w.f32s(&self.scatter.to_vec());
    }

    /// Charts [`Frames::save_charts`] wrote, in place of these, all sent with the next frame.
    pub fn load_charts(&mut self, r: &mut Reader) -> Result<()> {
        let version = r.u64()?;
        if version != CHARTS_VERSION {
            return Err(Error::new(format!("checkpoint: charts: version {version} is not one this build reads ({CHARTS_VERSION})")));
        }
        self.metrics.load(r)?;
        self.episodes.load(r)?;
        let scatter = r.f32s()?;
        if scatter.len() % SCATTER_WIDTH != 0 {
            return Err(Error::new("checkpoint: charts: the scatter's rows are not whole"));
        }
        self.scatter.clear();
        self.scatter.push(&scatter);
        (self.metrics_changed, self.episodes_changed, self.scatter_changed) = (true, true, true);
        Ok(())
    }

    /// Env-0 rows of [`PAGE_TRACE_WIDTH`], from training or from the policy alone.
    pub fn add_trace(&mut self, rows: &[f32]) {
        self.trace.push(rows);
    }

    /// The frame of everything new, or `None` when there is none: no new
    /// metrics and no trace rows (watching the policy learns nothing, so
    /// its frames are trace rows alone).
    pub fn take(&mut self) -> Option<Frame> {
        if self.latest.is_none() && self.trace.is_empty() {
            return None;
        }
        let series = |changed: bool, s: &MinMaxSeries| changed.then(|| s.columns());
        let scatter = self.scatter_changed.then(|| self.scatter.to_vec());
        let frame = Frame {
            scatter_ev: scatter.as_deref().map(scatter_ev),
            scatter,
            metrics: series(self.metrics_changed, &self.metrics),
            episodes: series(self.episodes_changed, &self.episodes),
            compare: series(self.compare_changed, &self.compare),
            trace: self.trace.to_vec(),
            latest: self.latest.take(),
            compare_latest: self.compare_latest.take(),
            sps: self.sps,
        };
        self.trace.clear();
        self.metrics_changed = false;
        self.episodes_changed = false;
        self.compare_changed = false;
        self.scatter_changed = false;
        Some(frame)
    }
}

/// The explained variance of scatter rows [G_t, V(s_t), …], NaN for none.
fn scatter_ev(rows: &[f32]) -> f64 {
    let column = |j: usize| rows.chunks_exact(SCATTER_WIDTH).map(|r| r[j]).collect::<Vec<f32>>();
    explained_variance(&column(0), &column(1)).unwrap_or(f64::NAN)
}

/// Each episode as a point (x = the global step it ended at, reward,
/// mean100); whether there was any.
fn push_episodes(series: &mut MinMaxSeries, finished: &Finished) -> bool {
    let x = finished.global_step as f64;
    for (&reward, &mean100) in finished.rewards.iter().zip(&finished.mean100) {
        series.push(x, &[reward, mean100]);
    }
    !finished.rewards.is_empty()
}

/// Fixed-width rows, the newest `capacity` of them.
#[derive(Clone, Debug)]
struct Rows {
    width: usize,
    capacity: usize,
    data: VecDeque<f32>,
}

impl Rows {
    fn new(width: usize, capacity: usize) -> Rows {
        Rows { width, capacity, data: VecDeque::with_capacity(width * capacity) }
    }

    /// Appends the whole rows of `rows`; the oldest fall out.
    fn push(&mut self, rows: &[f32]) {
        let count = rows.len() / self.width;
        // Rows that would fall out in this same call are never copied.
        let skip = count.saturating_sub(self.capacity);
        self.data.extend(&rows[skip * self.width..count * self.width]);
        let extra = self.data.len().saturating_sub(self.capacity * self.width);
        self.data.drain(..extra);
    }

    fn is_empty(&self) -> bool {
        self.data.is_empty()
    }

    fn clear(&mut self) {
        self.data.clear();
    }

    /// The kept rows, oldest first.
    fn to_vec(&self) -> Vec<f32> {
        let (front, back) = self.data.as_slices();
        [front, back].concat()
    }
}
