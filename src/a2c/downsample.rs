//! Streaming min/max decimation: a chart series that stays within a fixed
//! number of points however long the run, while keeping its shape (every
//! spike and dip survives, because each bucket keeps its minimum and maximum).
//!
//! Points arrive in buckets of `span` raw points; each full bucket becomes one
//! pair of stored points: for every y column its min and max, in the order they
//! occurred, at the bucket's first and last x. When the store is full, adjacent
//! pairs are merged the same way and `span` doubles, so memory is
//! O(capacity × columns) for any number of points.
use crate::error::{Error, Result};
use crate::snapshot::{Reader, Snapshot, Writer};

#[derive(Clone, Debug)]
pub struct MinMaxSeries {
    capacity: usize,
    x: Vec<f64>,
    /// One column of stored points per y column.
    y: Vec<Vec<f64>>,
    /// Raw points per bucket.
    span: usize,
    /// Raw points pushed since the series was made or cleared.
    total: u64,
    bucket: Bucket,
}

impl MinMaxSeries {
    /// `columns` y columns, at most `capacity` points shown (a multiple of 4, at least 8).
    pub fn new(columns: usize, capacity: usize) -> Result<MinMaxSeries> {
        if columns < 1 {
            return Err(Error::new(format!("columns must be an integer ≥ 1, got {columns}")));
        }
        if capacity < 8 || capacity % 4 != 0 {
            return Err(Error::new(format!("capacity must be a multiple of 4 and ≥ 8, got {capacity}")));
        }
        Ok(MinMaxSeries {
            capacity,
            x: Vec::with_capacity(capacity),
            y: vec![Vec::with_capacity(capacity); columns],
            span: 2,
            total: 0,
            bucket: Bucket::new(columns),
        })
    }

    pub fn clear(&mut self) {
        self.x.clear();
        self.y.iter_mut().for_each(Vec::clear);
        self.span = 2;
        self.total = 0;
        self.bucket.clear();
    }

    /// Raw points pushed since the series was made or cleared.
    pub fn total(&self) -> u64 {
        self.total
    }

    /// Stored points plus the open bucket's current min/max.
    pub fn len(&self) -> usize {
        self.x.len() + self.bucket.count.min(2)
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// One raw point; `ys` has a value per y column.
    pub fn push(&mut self, x: f64, ys: &[f64]) {
        self.total += 1;
        self.bucket.add(x, ys);
        if self.bucket.count == self.span {
            let (x, y) = (&mut self.x, &mut self.y);
            self.bucket.emit(|px, pys| append(x, y, px, pys));
            self.bucket.clear();
            if self.x.len() == self.capacity {
                self.compact();
            }
        }
    }

    /// Merge stored pairs two by two: n points become n/2, same rule as a
    /// bucket. In place: the merged points are written no later than where
    /// the four they come from were read.
    fn compact(&mut self) {
        let mut merged = Bucket::new(self.y.len());
        let mut row = vec![0.0; self.y.len()];
        let mut n = 0;
        for start in (0..self.x.len()).step_by(4) {
            merged.clear();
            for i in start..start + 4 {
                row.iter_mut().zip(&self.y).for_each(|(r, col)| *r = col[i]);
                merged.add(self.x[i], &row);
            }
            let (x, y) = (&mut self.x, &mut self.y);
            merged.emit(|px, pys| {
                x[n] = px;
                y.iter_mut().zip(pys).for_each(|(col, &v)| col[n] = v);
                n += 1;
            });
        }
        self.x.truncate(n);
        self.y.iter_mut().for_each(|col| col.truncate(n));
        self.span *= 2;
    }

    /// Columns [x, y0, y1, …] of every shown point: the stored ones, then the
    /// open bucket's, without committing it.
    pub fn columns(&self) -> Vec<Vec<f64>> {
        let mut out: Vec<Vec<f64>> = Vec::with_capacity(self.y.len() + 1);
        for column in std::iter::once(&self.x).chain(&self.y) {
            let mut copy = Vec::with_capacity(self.len());
            copy.extend_from_slice(column);
            out.push(copy);
        }
        self.bucket.emit(|x, ys| {
            out[0].push(x);
            out[1..].iter_mut().zip(ys).for_each(|(col, &y)| col.push(y));
        });
        out
    }
}

/// A saved run's chart: the stored points, the open bucket and the span, so
/// that the series goes on as if it had never stopped. A series loads into
/// one of the same columns and capacity.
impl Snapshot for MinMaxSeries {
    fn save(&self, w: &mut Writer) {
        w.u64(self.x.len() as u64);
        for column in std::iter::once(&self.x).chain(&self.y) {
            column.iter().for_each(|&v| w.f64(v));
        }
        w.u64(self.span as u64);
        w.u64(self.total);
        let b = &self.bucket;
        w.u64(b.count as u64);
        w.f64(b.x_first);
        w.f64(b.x_last);
        for j in 0..self.y.len() {
            w.f64(b.min[j]);
            w.f64(b.max[j]);
            w.u64(b.min_at[j] as u64);
            w.u64(b.max_at[j] as u64);
        }
    }

    fn load(&mut self, r: &mut Reader) -> Result<()> {
        let n = r.len(None, self.capacity - 1)?;
        let mut columns = vec![Vec::with_capacity(self.capacity); self.y.len() + 1];
        for column in &mut columns {
            for _ in 0..n {
                column.push(r.f64()?);
            }
        }
        let span = r.u64()?;
        let total = r.u64()?;
        let count = r.u64()?;
        if !span.is_power_of_two() || span < 2 || count >= span {
            return Err(Error::new("checkpoint: charts: a series whose buckets do not fit"));
        }
        let mut bucket = Bucket::new(self.y.len());
        bucket.count = count as usize;
        bucket.x_first = r.f64()?;
        bucket.x_last = r.f64()?;
        for j in 0..self.y.len() {
            bucket.min[j] = r.f64()?;
            bucket.max[j] = r.f64()?;
            bucket.min_at[j] = r.u64()?.min(count) as usize;
            bucket.max_at[j] = r.u64()?.min(count) as usize;
        }
        self.x = columns.remove(0);
        self.y = columns;
        (self.span, self.total, self.bucket) = (span as usize, total, bucket);
        Ok(())
    }
}

fn append(x: &mut Vec<f64>, y: &mut [Vec<f64>], px: f64, ys: &[f64]) {
    x.push(px);
    y.iter_mut().zip(ys).for_each(|(col, &v)| col.push(v));
}

/// The min/max summary of one bucket of raw points.
#[derive(Clone, Debug)]
struct Bucket {
    count: usize,
    x_first: f64,
    x_last: f64,
    min: Vec<f64>,
    max: Vec<f64>,
    min_at: Vec<usize>,
    max_at: Vec<usize>,
}

impl Bucket {
    fn new(columns: usize) -> Bucket {
        let mut bucket = Bucket {
            count: 0,
            x_first: 0.0,
            x_last: 0.0,
            min: vec![f64::NAN; columns],
            max: vec![f64::NAN; columns],
            min_at: vec![0; columns],
            max_at: vec![0; columns],
        };
        bucket.clear();
        bucket
    }

    fn clear(&mut self) {
        self.count = 0;
        self.min.fill(f64::NAN);
        self.max.fill(f64::NAN);
    }

    fn add(&mut self, x: f64, ys: &[f64]) {
        if self.count == 0 {
            self.x_first = x;
        }
        self.x_last = x;
        for (j, &v) in ys.iter().enumerate() {
            // A NaN never beats a number, so a gap only shows if the whole bucket is NaN.
            if self.min[j].is_nan() || v < self.min[j] {
                self.min[j] = v;
                self.min_at[j] = self.count;
            }
            if self.max[j].is_nan() || v > self.max[j] {
                self.max[j] = v;
                self.max_at[j] = self.count;
            }
        }
        self.count += 1;
    }

    /// Hands the bucket's one or two points to `append(x, ys)`.
    fn emit(&self, mut append: impl FnMut(f64, &[f64])) {
        if self.count == 0 {
            return;
        }
        let min_first = |j: usize| self.min_at[j] <= self.max_at[j];
        let first: Vec<f64> = (0..self.min.len()).map(|j| if min_first(j) { self.min[j] } else { self.max[j] }).collect();
        append(self.x_first, &first);
        if self.count > 1 {
            let second: Vec<f64> = (0..self.min.len()).map(|j| if min_first(j) { self.max[j] } else { self.min[j] }).collect();
            append(self.x_last, &second);
        }
    }
}
