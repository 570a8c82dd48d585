// Several seeds (seed, seed + 1, …) of one or more settings, each trained
// to the same env-step budget in a worker of its own, at most as many at a
// time as the machine has cores, apart from the element's own run. Each
// worker is the page's usual one (worker/worker.js through run/client.js), asked only
// to reset and train; this gathers what they answer.

import { WorkerClient } from '../run/client.js';
import { SeedCurve, StepCurve } from './seed-stats.js';
import { metricsObject } from '../run/metrics.js';

export class SeedRuns {
  // sides: [{label, settings}], valid settings whose seed is the first (all
  // the same); count: how many seeds; budget: env steps per seed; solve: the
  // trainer's solveTest(); onChange(): something new to draw.
  constructor({ sides, count, budget, solve, onChange }) {
    this.budget = budget;
    this.solve = solve;
    this.onChange = onChange;
    // One per setting, each with one run per seed in seed order: {seed,
  // metrics, curve, variance}, variance the pg_variance readings.
    this.sets = sides.map(({ label, settings }) => ({
      label,
      settings,
      runs: Array.from({ length: count }, (_, i) => ({
        seed: settings.seed + i,
        settings,
        name: sides.length > 1 ? `${label}, seed ${settings.seed + i}` : `seed ${settings.seed + i}`,
        metrics: null,
        curve: new SeedCurve(solve),
        variance: new StepCurve(),
      })),
    }));
    this.runs = this.sets[0].runs;
    this.clients = new Set();
    this.stopped = null;
    this.done = false;
  }

  // Resolves once every seed has trained its budget; rejects with the first
  // failure (a refused config, a crashed worker) or stop()'s reason. Each
  // lane keeps one worker for all the runs it trains, which saves the rest
  // a worker's start-up (loading and compiling the wasm).
  async start(parallel) {
    // Seed by seed, each setting in turn, so the settings' bands grow alike.
    const queue = this.runs.flatMap((_, i) => this.sets.map((set) => set.runs[i]));
    let next = 0;
    const lane = async () => {
      const worker = this.worker();
      try {
        while (next < queue.length && this.stopped === null) await this.train(worker, queue[next++]);
      } finally {
        worker.client.stop('its runs of seeds have trained');
        this.clients.delete(worker.client);
      }
    };
    try {
      await Promise.all(Array.from({ length: Math.min(parallel, queue.length) }, lane));
    } catch (error) {
      this.stop(error.message);
      throw error;
    }
    if (this.stopped !== null) throw new Error(this.stopped);
    this.done = true;
    this.onChange();
  }

  stop(why) {
    this.stopped ??= why;
    for (const client of this.clients) client.stop(why);
    this.clients.clear();
  }

  // A started worker, and what it said if it failed: {client, failure}.
  worker() {
    const worker = { client: null, failure: null };
    worker.client = new WorkerClient((message) => {
      if (message.type === 'error') worker.failure ??= message.message;
    });
    this.clients.add(worker.client);
    worker.client.start();
    return worker;
  }

  async train(worker, run) {
    const { client } = worker;
    try {
      const { names } = await client.request('reset', { config: { ...run.settings, seed: run.seed }, compare: null });
      const stepAt = names.indexOf('global_step');
      let step = 0;
      while (step < this.budget) {
        const { latest, steps, rewards, pg_steps, pg_variance } = await client.request('train', this.budget);
        step = latest[stepAt];
        run.metrics = metricsObject(names, latest);
        run.curve.add(steps, rewards, step);
        run.variance.add(pg_steps, pg_variance, step);
        this.onChange();
      }
    } catch (error) {
      throw new Error(`${run.name}: ${worker.failure ?? error.message}`);
    }
  }
}
