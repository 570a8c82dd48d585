// Paces updates so env 0 advances at a chosen number of steps per second.

export class Pacer {
  // rate: env-0 steps per second (Infinity = flat out). maxLag: seconds of
  // backlog kept when the worker falls behind; beyond it the schedule slips
  // instead of bursting to catch up (after a slow patch or a long pause).
  constructor(rate, maxLag = 0.25) {
    this.rate = rate;
    this.maxLag = maxLag;
    this.restart(0);
  }

  restart(now) {
    this.origin = now;
    this.done = 0;
  }

  // How many updates of stepsPerUpdate env-0 steps are due at `now`: update k
  // is due once k * stepsPerUpdate steps' worth of time has passed.
  due(now, stepsPerUpdate) {
    if (this.rate === Infinity) return Infinity;
    const allowed = ((now - this.origin) / 1000) * this.rate;
    const backlog = allowed - this.done;
    const maxBacklog = this.rate * this.maxLag;
    if (backlog > maxBacklog) this.origin += ((backlog - maxBacklog) / this.rate) * 1000;
    const behind = Math.min(backlog, maxBacklog);
    return behind < 0 ? 0 : Math.floor(behind / stepsPerUpdate) + 1;
  }

  consume(steps) {
    this.done += steps;
  }

  // Milliseconds until the next update is due.
  wait(now) {
    if (this.rate === Infinity) return 0;
    return Math.max(0, (this.done / this.rate) * 1000 - (now - this.origin));
  }
}
