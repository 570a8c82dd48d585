// Plays env-0 trace rows back at the speed they were simulated at, so real
// time looks like real time however the worker's updates are spaced.

import { RowRing } from './ring.js';

export class TracePlayer {
  // flagColumn: the column that is non-zero on a row whose step ended an episode.
  constructor(width, flagColumn, capacity = 4096) {
    this.ring = new RowRing(width, capacity);
    this.flagColumn = flagColumn;
    this.rate = Infinity;
    this.clear();
  }

  clear() {
    this.ring.clear();
    // Absolute index (rows ever pushed) of the row shown, -1 before any.
    this.pos = -1;
  }

  setRate(rowsPerSecond) {
    this.rate = rowsPerSecond;
  }

  push(rows) {
    this.ring.pushRows(rows);
  }

  // Moves the playhead by dtMs. Returns the row to draw (a view, or null) and
  // the last row passed on the way whose step ended an episode (or null).
  // The playhead never lags more than maxLag seconds behind the newest row.
  advance(dtMs, maxLag = 0.5) {
    const newest = this.ring.pushed - 1;
    if (newest < 0) return { row: null, ended: null };
    const oldest = this.ring.pushed - this.ring.length;
    const before = Math.max(Math.floor(this.pos), oldest - 1);
    let pos;
    if (this.rate === Infinity) pos = newest;
    else pos = this.pos < 0 ? oldest : this.pos + (this.rate * dtMs) / 1000;
    pos = Math.min(Math.max(pos, oldest, newest - this.rate * maxLag), newest);
    this.pos = pos;
    const at = Math.floor(pos);
    let ended = null;
    for (let i = at; i > before; i--) {
      const row = this.ring.row(i - oldest);
      if (row[this.flagColumn] !== 0) { ended = row; break; }
    }
    return { row: this.ring.row(at - oldest), ended };
  }
}
