// What several seeds' runs of one setting say together: each seed's curve of
// the solve test's window mean (and of pg_variance) against env steps, the bands over seeds (the
// median, the interquartile range, the minimum and maximum) and the summary
// under the chart. The solve test itself, {window, reward}, is the trainer's
// solveTest(), so the page and the benchmarks judge a run alike.

// One seed's readings of something against env steps: [env step, value]
// pairs, oldest first, and how far the seed has trained.
export class StepCurve {
  constructor() {
    this.means = [];
    // Env steps trained so far (the curve reaches this far).
    this.step = 0;
  }

  // steps[k], values[k]: reading k's env step and value; globalStep: the
  // run's env steps after the last of them.
  add(steps, values, globalStep) {
    for (let k = 0; k < values.length; k++) this.means.push([steps[k], values[k]]);
    this.step = globalStep;
  }

  // The reading at env step x: the last one taken by then, or null before
  // the first (or past where this seed has trained).
  at(x, from = 0) {
    if (x > this.step) return { value: null, index: from };
    let i = from;
    while (i < this.means.length && this.means[i][0] <= x) i++;
    return { value: i === 0 ? null : this.means[i - 1][1], index: i };
  }
}

// One seed's finished episodes, as its worker's train replies bring them,
// read as the mean of the last `window` episodes after each episode.
export class SeedCurve extends StepCurve {
  constructor({ window }) {
    super();
    this.window = window;
    this.rewards = [];
    this.sum = 0;
  }

  // steps[k], rewards[k]: episode k's update's env step and its return;
  // globalStep: the run's env steps after the last of them.
  add(steps, rewards, globalStep) {
    for (let k = 0; k < rewards.length; k++) {
      const i = this.rewards.length;
      this.rewards.push(rewards[k]);
      this.sum += rewards[k];
      if (i >= this.window) this.sum -= this.rewards[i - this.window];
      if (i + 1 >= this.window) this.means.push([steps[k], this.sum / this.window]);
    }
    this.step = globalStep;
  }

  // The env step at which the window mean first reached `reward`, or null.
  solvedAt(reward) {
    return this.means.find(([, mean]) => mean >= reward)?.[0] ?? null;
  }
}

// The q-quantile of sorted numbers, interpolated between neighbours (as numpy's default).
export function quantile(sorted, q) {
  const pos = (sorted.length - 1) * q;
  const lo = Math.floor(pos);
  const hi = Math.ceil(pos);
  if (lo === hi) return sorted[lo];
  return sorted[lo] + (sorted[hi] - sorted[lo]) * (pos - lo);
}

// The bands over seeds at `points` env steps evenly spaced to `budget`:
// rows [x, min, q1, median, q3, max] where at least one seed has a value.
export function bands(curves, budget, points = 120) {
  const rows = [];
  const from = curves.map(() => 0);
  for (let p = 1; p <= points; p++) {
    const x = (budget * p) / points;
    const values = [];
    curves.forEach((curve, s) => {
      const { value, index } = curve.at(x, from[s]);
      from[s] = index;
      if (value !== null) values.push(value);
    });
    if (values.length === 0) continue;
    values.sort((a, b) => a - b);
    rows.push([x, values[0], quantile(values, 0.25), quantile(values, 0.5), quantile(values, 0.75), values[values.length - 1]]);
  }
  return rows;
}

// The median of the steps to solve, a seed that never solved counting as
// later than any that did (null: the median seed did not solve), how many
// solved, and the fewest and most steps among those that did.
export function solveSummary(curves, reward) {
  const solved = curves.map((c) => c.solvedAt(reward)).filter((s) => s !== null).sort((a, b) => a - b);
  const all = [...solved, ...curves.slice(solved.length).map(() => Infinity)];
  const mid = quantile(all, 0.5);
  return {
    seeds: curves.length,
    solved: solved.length,
    median: Number.isFinite(mid) ? mid : null,
    min: solved[0] ?? null,
    max: solved[solved.length - 1] ?? null,
  };
}
