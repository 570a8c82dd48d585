// The element's animation-frame loop. Each frame it asks the worker for the
// next batch unless one is still on its way, so batches never outnumber
// frames and a busy page slows the messages, not the training; it redraws at
// most one of the views with new data, in turn (each canvas that changes
// costs the compositor a copy), and each at most once per redrawEveryMs, so
// the charts cost the main thread a bounded share however fast the data
// comes; and it lets the element draw what changes
// every frame (the cart).

export class FrameLoop {
  // views: the ids of the views that take turns. hooks: drawView(id),
  // viewFailed(id, error) (drawView threw: the view is drawn no more), everyFrame(now, dt), pull() (asks for a batch), canPull() and
  // suspended() (off screen: nothing is asked for or drawn).
  constructor(views, hooks, { redrawEveryMs = 0 } = {}) {
    this.views = views;
    this.hooks = hooks;
    this.redrawEveryMs = redrawEveryMs;
    this.drawnAt = new Map();
    this.stale = new Set(views);
    this.hidden = new Set();
    this.failed = new Set();
    this.turn = 0;
    this.lastFrame = null;
    this.pullOutstanding = false;
    this.frame = (now) => this.onFrame(now);
  }

  start() {
    this.raf = requestAnimationFrame(this.frame);
  }

  stop() {
    cancelAnimationFrame(this.raf);
  }

  // The batch asked for has come: the next frame may ask again.
  arrived() {
    this.pullOutstanding = false;
  }

  // Every view has data it has not drawn yet.
  invalidate() {
    for (const id of this.views) this.stale.add(id);
  }

  // Views the page hides are not drawn; one shown again is drawn afresh.
  setHidden(ids) {
    for (const id of this.hidden) {
      if (ids.has(id)) continue;
      this.stale.add(id);
      this.drawnAt.delete(id);
    }
    this.hidden = ids;
  }

  onFrame(now) {
    this.raf = requestAnimationFrame(this.frame);
    const dt = this.lastFrame === null ? 0 : Math.min(now - this.lastFrame, 250);
    this.lastFrame = now;
    if (this.hooks.suspended()) return;
    if (!this.pullOutstanding && this.hooks.canPull()) {
      this.pullOutstanding = true;
      this.hooks.pull();
    }
    this.drawNextView(now);
    this.hooks.everyFrame(now, dt);
  }

  // The next view, in turn, that has new data since it was drawn and was
  // not drawn in the last redrawEveryMs.
  drawNextView(now) {
    for (let i = 0; i < this.views.length; i++) {
      const id = this.views[(this.turn + i) % this.views.length];
      if (!this.stale.has(id) || this.hidden.has(id) || this.failed.has(id)) continue;
      if (now - (this.drawnAt.get(id) ?? -Infinity) < this.redrawEveryMs) continue;
      this.stale.delete(id);
      this.drawnAt.set(id, now);
      this.turn = (this.turn + i + 1) % this.views.length;
      try {
        this.hooks.drawView(id);
      } catch (error) {
        this.failed.add(id);
        this.hooks.viewFailed(id, error);
      }
      return;
    }
  }
}
