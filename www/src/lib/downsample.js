// Streaming min/max decimation: a chart series that stays within a fixed
// number of points however long the run, while keeping its shape (every
// spike and dip survives, because each bucket keeps its minimum and maximum).
//
// Points arrive in buckets of `span` raw points; each full bucket becomes one
// pair of stored points: for every y column its min and max, in the order they
// occurred, at the bucket's first and last x. When the store is full, adjacent
// pairs are merged the same way and `span` doubles, so memory is
// O(capacity × columns) for any number of points.

export class MinMaxSeries {
  constructor(columns, capacity = 2048) {
    if (!Number.isInteger(columns) || columns < 1) throw new Error(`columns must be an integer ≥ 1, got ${columns}`);
    if (!Number.isInteger(capacity) || capacity < 8 || capacity % 4 !== 0) {
      throw new Error(`capacity must be a multiple of 4 and ≥ 8, got ${capacity}`);
    }
    this.columns = columns;
    this.capacity = capacity;
    this.x = new Float64Array(capacity);
    this.y = Array.from({ length: columns }, () => new Float64Array(capacity));
    this.bucket = new Bucket(columns);
    this.appendFn = (x, ys) => this.append(x, ys);
    this.clear();
  }

  clear() {
    this.n = 0;
    this.span = 2;
    this.total = 0;
    this.bucket.clear();
  }

  // Stored points plus the open bucket's current min/max.
  get length() {
    return this.n + this.bucket.shownCount();
  }

  push(x, ys) {
    this.total += 1;
    this.bucket.add(x, ys);
    if (this.bucket.count === this.span) {
      this.bucket.emit(this.appendFn);
      this.bucket.clear();
      if (this.n === this.capacity) this.compact();
    }
  }

  // Stores one point; only buckets call this.
  append(x, ys) {
    this.x[this.n] = x;
    for (let j = 0; j < this.columns; j++) this.y[j][this.n] = ys[j];
    this.n += 1;
  }

  // Merge stored pairs two by two: n points become n/2, same rule as a bucket.
  compact() {
    const merged = new Bucket(this.columns);
    const row = new Float64Array(this.columns);
    const old = this.n;
    this.n = 0;
    for (let start = 0; start < old; start += 4) {
      merged.clear();
      for (let i = start; i < start + 4; i++) {
        for (let j = 0; j < this.columns; j++) row[j] = this.y[j][i];
        merged.add(this.x[i], row);
      }
      merged.emit(this.appendFn);
    }
    this.span *= 2;
  }

  // Fresh Float64Arrays [x, y0, y1, ...] of every shown point (transferable).
  columnsCopy() {
    const len = this.length;
    const out = [this.x.slice(0, len)];
    for (let j = 0; j < this.columns; j++) out.push(this.y[j].slice(0, len));
    // The open bucket is shown after the stored points without committing it.
    let i = this.n;
    this.bucket.emit((x, ys) => {
      out[0][i] = x;
      for (let j = 0; j < this.columns; j++) out[j + 1][i] = ys[j];
      i += 1;
    });
    return out;
  }
}

// The min/max summary of one bucket of raw points.
class Bucket {
  constructor(columns) {
    this.columns = columns;
    this.min = new Float64Array(columns);
    this.max = new Float64Array(columns);
    this.minAt = new Int32Array(columns);
    this.maxAt = new Int32Array(columns);
    this.clear();
  }

  clear() {
    this.count = 0;
    this.min.fill(NaN);
    this.max.fill(NaN);
  }

  add(x, ys) {
    if (this.count === 0) this.xFirst = x;
    this.xLast = x;
    for (let j = 0; j < this.columns; j++) {
      const v = ys[j];
      // A NaN never beats a number, so a gap only shows if the whole bucket is NaN.
      if (Number.isNaN(this.min[j]) || v < this.min[j]) { this.min[j] = v; this.minAt[j] = this.count; }
      if (Number.isNaN(this.max[j]) || v > this.max[j]) { this.max[j] = v; this.maxAt[j] = this.count; }
    }
    this.count += 1;
  }

  shownCount() {
    return Math.min(this.count, 2);
  }

  // Hands the bucket's one or two points to append(x, ys).
  emit(append) {
    if (this.count === 0) return;
    const first = new Float64Array(this.columns);
    const second = new Float64Array(this.columns);
    for (let j = 0; j < this.columns; j++) {
      const minFirst = this.minAt[j] <= this.maxAt[j];
      first[j] = minFirst ? this.min[j] : this.max[j];
      second[j] = minFirst ? this.max[j] : this.min[j];
    }
    append(this.xFirst, first);
    if (this.count > 1) append(this.xLast, second);
  }
}
