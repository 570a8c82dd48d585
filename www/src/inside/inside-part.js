// "Inside one update"'s part of a figure: the last update's batch, asked of
// the worker only while the panel is open and shown, at most one request at
// a time, after each new update (so Step shows exactly the update it made)
// and, while training, at most twice a second, so it never holds training up.

import { UpdateTable } from './update-table.js';
import { setText } from '../ui/text.js';
import { Feed, isOpen } from '../ui/feed.js';

const REFRESH_MS = 500;

export class InsidePart {
  // ui: the figure's refs; request(method, arg): a promise of the worker's answer.
  constructor(ui, request) {
    this.ui = ui;
    this.request = request;
    this.table = new UpdateTable(ui);
    this.feed = new Feed(REFRESH_MS);
    // Columns cut off by a narrow screen are said to be there.
    new ResizeObserver(() => this.showScrollCue()).observe(ui.updateScroll);
    this.clear();
  }

  showScrollCue() {
    const scroll = this.ui.updateScroll;
    this.ui.updateScrollCue.hidden = scroll.scrollWidth <= scroll.clientWidth + 1;
  }

  // A new run: nothing fetched for it yet.
  clear() {
    this.feed.forget();
    this.table.clear();
  }

  // Once per frame. run: the element's run (null before the first);
  // running: whether it trains.
  frame(now, run, running) {
    if (!run) return;
    const ui = this.ui;
    this.feed.poll({ now, key: `${run.metrics?.updates ?? 0}`, running, open: isOpen(ui.updatePanel) },
      () => this.request('lastUpdate'),
      (batch) => {
        this.table.show(batch, run.config);
        this.showScrollCue();
      },
      (error) => setText(ui.updateSummary, error.message));
  }
}
