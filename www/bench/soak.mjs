// make soak: the playground page trained at max speed for 10,000,000 env
// steps in headless Chromium, printing every 1,000,000: env steps per
// wall-clock second (and the trainer's fps, its average since the start over
// its compute time alone: when the first falls and the second does not, the
// worker is being starved of the CPU, not slower), the load average,
// the main thread's busy share, the JS heap after a forced
// garbage collection (training paused for it), the trainer's wasm memory, DOM nodes, frame rate, and
// the bounded buffers' sizes. Numbers, no assertions (timing depends on the
// machine); the targets are printed beside them.
//   SOAK_STEPS=10000000 SOAK_EVERY=1000000 npm --prefix www run soak

import { loadavg, cpus } from 'node:os';
import { serve } from '../test/browser/serve.mjs';
import { launch, openPage } from '../test/browser/browser.mjs';
import { readFileSync } from 'node:fs';
import { initSync, frameLayout } from '../pkg/a2c_playground.js';

const STEPS = Number(process.env.SOAK_STEPS ?? 10_000_000);
const EVERY = Number(process.env.SOAK_EVERY ?? 1_000_000);
const POLL_MS = 250;
// The page's bounded buffers, as the session sizes them: a chart series
// shows at most its bound plus the open bucket's two points.
initSync({ module: readFileSync(new URL('../pkg/a2c_playground_bg.wasm', import.meta.url)) });
const { bounds } = frameLayout();
const CHART_BOUND = bounds.series + 2;
const SCATTER_BOUND = bounds.scatter;

// Counts animation frames from the page's start.
function countFrames() {
  window.soakFrames = 0;
  const frame = () => { window.soakFrames++; requestAnimationFrame(frame); };
  requestAnimationFrame(frame);
}

const server = await serve();
const browser = await launch({ width: 1280, height: 800 });
const rows = [];
try {
  const { page, problems } = await openPage(browser.context, server.url, { init: countFrames });
  await page.waitForFunction(() => document.querySelector('a2c-playground')?.debugState.config, null, { timeout: 30_000 });
  const cdp = await browser.context.newCDPSession(page);
  await cdp.send('Performance.enable');
  const perf = async () => Object.fromEntries((await cdp.send('Performance.getMetrics')).metrics.map((m) => [m.name, m.value]));
  const sample = async () => {
    const [p, s] = await Promise.all([perf(), page.evaluate(() => {
      const el = document.querySelector('a2c-playground');
      const st = el.debugState;
      return { step: st.metrics.global_step, trainerFps: st.metrics.fps, frames: window.soakFrames, t: performance.now(), chartPoints: st.chartPoints, scatter: st.scatterPoints };
    })]);
    return { ...s, task: p.TaskDuration, wall: p.Timestamp };
  };
  console.log(`soak: headless Chromium, preset fast, speed max, ${STEPS.toLocaleString('en')} env steps; load average ${loadavg()[0].toFixed(1)} on ${cpus().length} cores`);
  console.log('targets from the first row to the last: steps/s and frames/s fall <= 10%, busy share rises <= 10 points, heap grows <= 10%, frames/s >= 55');
  console.log(`   env steps   steps/s    fps avg  load  busy %   heap MB  wasm MB  DOM nodes frames/s  chart pts (≤ ${CHART_BOUND})  scatter (≤ ${SCATTER_BOUND})`);
  // index.html starts at a watchable pace; the soak is of max speed.
  await page.evaluate(() => {
    const el = document.querySelector('a2c-playground');
    el.setAttribute('speed', 'max');
    el.play();
  });
  let last = await sample();
  let next = EVERY;
  while (next <= STEPS) {
    await page.waitForFunction((target) => document.querySelector('a2c-playground').debugState.metrics.global_step >= target, next, { timeout: 600_000, polling: POLL_MS });
    const now = await sample();
    // Paused, with the worker's last messages handled, the heap holds what
    // the page keeps, not whichever batches happen to be in flight.
    await page.evaluate(() => document.querySelector('a2c-playground').pause());
    await page.waitForFunction(() => !document.querySelector('a2c-playground').debugState.running, null, { polling: 50 });
    await cdp.send('HeapProfiler.collectGarbage');
    const heap = (await perf()).JSHeapUsedSize;
    const { wasmBytes } = await page.evaluate(() => document.querySelector('a2c-playground').debugMemory());
    const row = {
      step: now.step,
      sps: (now.step - last.step) / ((now.t - last.t) / 1000),
      trainerFps: now.trainerFps,
      load: loadavg()[0],
      busy: (100 * (now.task - last.task)) / (now.wall - last.wall),
      heap: heap / 2 ** 20,
      wasm: wasmBytes / 2 ** 20,
      nodes: (await perf()).Nodes,
      fps: (now.frames - last.frames) / ((now.t - last.t) / 1000),
      points: Math.max(...Object.values(now.chartPoints)),
      scatter: now.scatter,
    };
    rows.push(row);
    console.log(`${String(row.step).padStart(12)} ${row.sps.toFixed(0).padStart(9)} ${row.trainerFps.toFixed(0).padStart(10)} ${row.load.toFixed(1).padStart(5)} ${row.busy.toFixed(1).padStart(7)} ${row.heap.toFixed(1).padStart(9)} ${row.wasm.toFixed(1).padStart(8)} ${String(row.nodes).padStart(10)} ${row.fps.toFixed(1).padStart(8)} ${String(row.points).padStart(17)} ${String(row.scatter).padStart(15)}`);
    await page.evaluate(() => document.querySelector('a2c-playground').play());
    last = await sample();
    next += EVERY;
  }
  const [first, end] = [rows[0], rows.at(-1)];
  const change = (a, b) => `${(((b - a) / a) * 100).toFixed(1)}%`;
  console.log(`first → last: steps/s ${change(first.sps, end.sps)}, frames/s ${change(first.fps, end.fps)}, busy ${(end.busy - first.busy).toFixed(1)} points, heap ${change(first.heap, end.heap)}, wasm ${change(first.wasm, end.wasm)}, buffers within their bounds: ${rows.every((x) => x.points <= CHART_BOUND && x.scatter <= SCATTER_BOUND) ? 'yes' : 'NO'}, lowest frames/s ${Math.min(...rows.map((r) => r.fps)).toFixed(1)}; load average ${loadavg()[0].toFixed(1)}`);
  if (problems.length) console.log(`page problems: ${problems.join('; ')}`);
} finally {
  await browser.close();
  await server.close();
}
