//! The metrics as CSV: one writer for the command line and the page.
//!
//! Columns are [`Metrics::NAMES`], then `layer_grad_norms.<layer>` for each
//! layer asked for (the command line asks for none), then
//! `value_layer_grad_norms.<layer>` for each. Each cell is the
//! shortest decimal that reads back as the same f64 (an f32 loss as the f64
//! of the same value, which is also what the JS API reports, so any reader
//! gets the exact number); a missing value is an empty cell.
use super::metrics::{Metrics, Number, LAYER_GRAD_NORMS, VALUE_LAYER_GRAD_NORMS};

/// The column names: [`Metrics::NAMES`], then `layer_grad_norms.<layer>`
/// for each of `layers`, then `value_layer_grad_norms.<layer>` for each
/// (also the order of [`Metrics::row`]).
pub fn columns(layers: &[String]) -> Vec<String> {
    let names = Metrics::NAMES.iter().map(|n| n.to_string());
    let per_layer = |key| layers.iter().map(move |l| format!("{key}.{l}"));
    names.chain(per_layer(LAYER_GRAD_NORMS)).chain(per_layer(VALUE_LAYER_GRAD_NORMS)).collect()
}

/// The header line, without its newline.
pub fn header(layers: &[String]) -> String {
    columns(layers).join(",")
}

/// One update's line, without its newline, for a header of `layers` layers.
pub fn row(m: &Metrics, layers: usize) -> String {
    line(m.row(layers))
}

fn line(cells: impl Iterator<Item = Number>) -> String {
    cells.map(cell).collect::<Vec<_>>().join(",")
}

fn cell(n: Number) -> String {
    match n {
        Number::F32(x) => (x as f64).to_string(),
        Number::F64(x) => x.to_string(),
        Number::Int(x) => x.to_string(),
        Number::Missing => String::new(),
    }
}

/// How many rows [`MetricsLog`] holds before it thins them.
pub const LOG_CAPACITY: usize = 20_000;

/// Every update's metrics, in bounded memory: all updates until
/// [`LOG_CAPACITY`] rows are held, then every 2nd row is dropped and from
/// then on only every 2nd, 4th, … update is recorded, so the rows stay exact
/// and evenly spaced however long the run.
#[derive(Clone, Debug)]
pub struct MetricsLog {
    layers: Vec<String>,
    /// The kept rows, one after the other, each `Metrics::NAMES.len() + 2 · layers.len()` numbers.
    cells: Vec<Number>,
    /// Every `stride`-th update is recorded.
    stride: u64,
    seen: u64,
}

impl MetricsLog {
    pub fn new(layers: Vec<String>) -> Self {
        MetricsLog { layers, cells: Vec::new(), stride: 1, seen: 0 }
    }

    /// The layers whose gradient norms are columns.
    pub fn layers(&self) -> &[String] {
        &self.layers
    }

    /// Forgets every row.
    pub fn clear(&mut self) {
        *self = MetricsLog::new(std::mem::take(&mut self.layers));
    }

    fn width(&self) -> usize {
        Metrics::NAMES.len() + 2 * self.layers.len()
    }

    /// How many rows are kept.
    pub fn len(&self) -> usize {
        self.cells.len() / self.width()
    }

    pub fn is_empty(&self) -> bool {
        self.cells.is_empty()
    }

    /// Records one update's metrics (if this update is one the stride keeps).
    pub fn push(&mut self, m: &Metrics) {
        let index = self.seen;
        self.seen += 1;
        if index % self.stride != 0 {
            return;
        }
        self.cells.extend(m.row(self.layers.len()));
        if self.len() == LOG_CAPACITY {
            let width = self.width();
            let kept: Vec<Number> = self.cells.chunks(width).step_by(2).flatten().copied().collect();
            self.cells = kept;
            self.stride *= 2;
        }
    }

    /// The header and one line per kept update, each ended by a newline.
    pub fn to_csv(&self) -> String {
        let mut out = header(&self.layers);
        out.push('\n');
        for cells in self.cells.chunks(self.width()) {
            out.push_str(&line(cells.iter().copied()));
            out.push('\n');
        }
        out
    }
}
