// Fixed-capacity store of fixed-width Float32 rows that keeps the newest rows:
// the scatter's last ~2000 points and the recent env-0 trace, in bounded memory.

export class RowRing {
  constructor(width, capacity) {
    if (!Number.isInteger(width) || width < 1) throw new Error(`width must be an integer ≥ 1, got ${width}`);
    if (!Number.isInteger(capacity) || capacity < 1) throw new Error(`capacity must be an integer ≥ 1, got ${capacity}`);
    this.width = width;
    this.capacity = capacity;
    this.data = new Float32Array(width * capacity);
    this.clear();
  }

  clear() {
    this.start = 0;
    this.length = 0;
    // Rows ever pushed, so a reader can tell how many it has missed.
    this.pushed = 0;
  }

  // Appends rows.length / width rows (a flat typed array); the oldest fall out.
  pushRows(rows) {
    const w = this.width;
    const count = Math.floor(rows.length / w);
    // Rows that would be overwritten in this same call are never copied.
    const skip = Math.max(0, count - this.capacity);
    for (let r = skip; r < count; r++) {
      const slot = (this.start + this.length) % this.capacity;
      this.data.set(rows.subarray(r * w, r * w + w), slot * w);
      if (this.length < this.capacity) this.length += 1;
      else this.start = (this.start + 1) % this.capacity;
    }
    this.pushed += count;
  }

  // Row i counted from the oldest kept row, as a view (valid until the next push).
  row(i) {
    const slot = (this.start + i) % this.capacity;
    return this.data.subarray(slot * this.width, slot * this.width + this.width);
  }

  // A fresh flat Float32Array of the kept rows, oldest first (transferable).
  toArray() {
    const w = this.width;
    const out = new Float32Array(this.length * w);
    const firstPart = Math.min(this.length, this.capacity - this.start);
    out.set(this.data.subarray(this.start * w, (this.start + firstPart) * w), 0);
    out.set(this.data.subarray(0, (this.length - firstPart) * w), firstPart * w);
    return out;
  }
}
