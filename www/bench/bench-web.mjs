// make bench-web: the playground's targets in headless Chromium, preset
// "fast" at max speed, with the value and policy maps and "Inside one
// update" open (both fetch from the worker while training). Prints numbers;
// asserts nothing (timing depends on the machine). The targets: 100-episode mean ≥ 475 within 3 s of
// pressing Train, no main-thread task over 50 ms during a 20 s run, ≥ 55
// frames per second while training, the built site ≤ 300 KB gzipped; and
// "Run 5 seeds" of fast to 50,000 env steps each within 4 s, with no
// main-thread task over 50 ms (BENCH_SEEDS_REPEATS times, 3 by default).
// BENCH_PARTS=run or BENCH_PARTS=seeds runs one part.

import { readdir, readFile } from 'node:fs/promises';
import { join } from 'node:path';
import { gzipSync } from 'node:zlib';
import { cpus, loadavg } from 'node:os';
import { serve, DIST } from '../test/browser/serve.mjs';
import { launch, openPage } from '../test/browser/browser.mjs';

const RUN_MS = Number(process.env.BENCH_RUN_MS ?? 20_000);
const PARTS = (process.env.BENCH_PARTS ?? 'run,seeds').split(',');
const SEEDS = { count: 5, steps: 50_000, targetS: 4, repeats: Number(process.env.BENCH_SEEDS_REPEATS ?? 3) };

// The single file (a2c-playground.html) repeats the whole site in one page,
// so it is counted on its own line, not in the site's total.
const SINGLE_FILE = 'a2c-playground.html';

async function siteSize(dir) {
  let raw = 0, gzipped = 0;
  const files = [];
  for (const entry of await readdir(dir, { recursive: true, withFileTypes: true })) {
    if (!entry.isFile() || entry.name === SINGLE_FILE) continue;
    const path = join(entry.parentPath ?? entry.path, entry.name);
    const body = await readFile(path);
    const gz = gzipSync(body, { level: 9 }).length;
    raw += body.length;
    gzipped += gz;
    files.push({ path: path.slice(dir.length), raw: body.length, gz });
  }
  return { raw, gzipped, files };
}

// Runs in the page before it loads: records long tasks, frames, updates and
// each worker's start-up (created to its 'loaded' push).
function instrument() {
  const rec = { longTasks: [], frames: [], updates: [], workers: [], t0: null };
  const NativeWorker = window.Worker;
  window.Worker = class extends NativeWorker {
    constructor(...args) {
      super(...args);
      const times = { created: performance.now(), loaded: null };
      rec.workers.push(times);
      this.addEventListener('message', (e) => {
        if (e.data?.type === 'loaded') times.loaded ??= performance.now();
      });
    }
  };
  window.benchRecord = rec;
  new PerformanceObserver((list) => {
    for (const e of list.getEntries()) rec.longTasks.push({ start: e.startTime, duration: e.duration });
  }).observe({ type: 'longtask', buffered: true });
  const frame = (now) => { rec.frames.push(now); requestAnimationFrame(frame); };
  requestAnimationFrame(frame);
  document.addEventListener('a2c-update', (e) => rec.updates.push({ t: performance.now(), mean: e.detail.mean_reward, step: e.detail.global_step }));
}

// The main thread's tasks over 50 ms in a Chrome trace, with the CPU time
// each actually used: on a shared machine a task can take 50 ms of wall time
// while the thread waits for a core, which is the machine's doing, not the page's.
function longMainTasks(events) {
  return outermost(mainThreadTasks(events).filter((e) => e.dur > 50_000)).map((e) => ({ wall: e.dur / 1000, cpu: cpuMs(e) }));
}

// The page's main thread's events: its renderer is the busiest one (a browser also keeps idle ones).
function mainThreadTasks(events) {
  const mains = events.filter((e) => e.name === 'thread_name' && e.args.name === 'CrRendererMain');
  const busyness = (m) => events.filter((e) => e.pid === m.pid && e.tid === m.tid).length;
  const main = mains.sort((a, b) => busyness(b) - busyness(a))[0];
  return main ? events.filter((e) => e.pid === main.pid && e.tid === main.tid && e.ph === 'X') : [];
}

// The CPU time, in ms, the page's workers' threads and its main thread used
// in a Chrome trace: beside the wall time it tells the page's cost from the
// wait for a core.
function threadsCpuMs(events) {
  const workers = events.filter((e) => e.name === 'thread_name' && e.args.name === 'DedicatedWorker thread');
  const sum = (tasks) => outermost(tasks).reduce((ms, e) => ms + cpuMs(e), 0);
  return {
    workers: workers.reduce((ms, w) => ms + sum(events.filter((x) => x.pid === w.pid && x.tid === w.tid && x.ph === 'X')), 0),
    main: sum(mainThreadTasks(events)),
  };
}

function cpuMs(e) {
  return (e.tdur ?? e.dur) / 1000;
}

// Outermost events only, in time order: a task's nested events are part of it.
function outermost(events) {
  const tasks = [];
  for (const e of [...events].sort((a, b) => a.ts - b.ts || b.dur - a.dur)) {
    const outer = tasks.at(-1);
    if (outer && e.ts + e.dur <= outer.ts + outer.dur) continue;
    tasks.push(e);
  }
  return tasks;
}

async function startTrace(context, page) {
  const cdp = await context.newCDPSession(page);
  const events = [];
  cdp.on('Tracing.dataCollected', (d) => events.push(...d.value));
  const complete = new Promise((ok) => cdp.on('Tracing.tracingComplete', ok));
  await cdp.send('Tracing.start', { categories: 'toplevel,__metadata', transferMode: 'ReportEvents' });
  return async () => {
    await cdp.send('Tracing.end');
    await complete;
    return events;
  };
}

const loadBefore = loadavg()[0];
const server = await serve();
const browser = await launch({ width: 1280, height: 800 });
try {
  if (PARTS.includes('run')) await trainingRun();
  if (PARTS.includes('seeds')) await seedsRun();
} finally {
  await browser.close();
  await server.close();
}

async function trainingRun() {
  const { page, problems } = await openPage(browser.context, server.url, { init: instrument });
  await page.waitForFunction(() => document.querySelector('a2c-playground')?.debugState.loaded, null, { timeout: 30_000 });
  await page.waitForTimeout(500);
  const stopTrace = await startTrace(browser.context, page);
  await page.evaluate(() => {
    const el = document.querySelector('a2c-playground');
    for (const panel of ['maps', 'update']) el.shadowRoot.querySelector(`details[data-panel="${panel}"]`).open = true;
    el.setAttribute('speed', 'max');
    window.benchRecord.t0 = performance.now();
    el.play();
  });
  await page.waitForTimeout(RUN_MS);
  const traced = longMainTasks(await stopTrace());
  const r = await page.evaluate((runMs) => {
    const rec = window.benchRecord;
    const end = rec.t0 + runMs;
    const inRun = (t) => t >= rec.t0 && t <= end;
    const solved = rec.updates.find((u) => u.mean != null && u.mean >= 475);
    const frames = rec.frames.filter(inRun);
    let worstGap = 0;
    for (let i = 1; i < frames.length; i++) worstGap = Math.max(worstGap, frames[i] - frames[i - 1]);
    const long = rec.longTasks.filter((e) => inRun(e.start));
    const last = rec.updates.filter((u) => inRun(u.t)).at(-1);
    return {
      solvedAfter: solved ? (solved.t - rec.t0) / 1000 : null,
      solvedStep: solved ? solved.step : null,
      longTasks: long.length,
      longestTask: long.reduce((m, e) => Math.max(m, e.duration), 0),
      longAt: long.map((e) => `${((e.start - rec.t0) / 1000).toFixed(1)} s: ${e.duration.toFixed(0)} ms`),
      fps: frames.length / (runMs / 1000),
      worstGap,
      updates: rec.updates.filter((u) => inRun(u.t)).length,
      steps: last ? last.step : 0,
      mean: last ? last.mean : null,
      // Env steps trained by each whole second, to tell warm-up from steady speed.
      stepsBy: [1, 2, 3, 5, 10].map((sec) => rec.updates.filter((u) => u.t - rec.t0 <= sec * 1000).at(-1)?.step ?? 0),
    };
  }, RUN_MS);
  const size = await siteSize(DIST);
  const kb = (n) => `${(n / 1024).toFixed(1)} KB`;
  console.log(`playground benchmark: headless Chromium, preset fast, speed max, maps and update panels open, ${RUN_MS / 1000} s run`);
  console.log(`  time to 100-episode mean >= 475 : ${r.solvedAfter === null ? `not reached in ${RUN_MS / 1000} s (mean ${r.mean?.toFixed?.(1) ?? '—'})` : `${r.solvedAfter.toFixed(2)} s (at env step ${r.solvedStep})`}   target <= 3 s`);
  console.log(`  main-thread long tasks (> 50 ms): ${r.longTasks}${r.longTasks ? ` (longest ${r.longestTask.toFixed(0)} ms; at ${r.longAt.slice(0, 8).join(', ')}${r.longAt.length > 8 ? ', …' : ''})` : ''}   target 0`);
  const busy = traced.filter((t) => t.cpu > 50);
  console.log(`      in the trace: ${traced.length} main-thread tasks over 50 ms of wall time, ${busy.length} of them over 50 ms of CPU time${traced.length ? ` (most CPU any of them used: ${Math.max(...traced.map((t) => t.cpu)).toFixed(0)} ms)` : ''}; load average ${loadBefore.toFixed(1)} before, ${loadavg()[0].toFixed(1)} after, on ${cpus().length} cores`);
  console.log(`  frames per second while training: ${r.fps.toFixed(1)} (worst gap between frames ${r.worstGap.toFixed(0)} ms)   target >= 55`);
  console.log(`  a2c-update events               : ${r.updates} (${(r.updates / (RUN_MS / 1000)).toFixed(1)} per s)`);
  console.log(`  env steps trained               : ${r.steps} (${Math.round(r.steps / (RUN_MS / 1000))} per s)`);
  console.log(`  env steps done after 1/2/3/5/10 s : ${r.stepsBy.join(' / ')}`);
  console.log(`  built site (www/dist)           : ${kb(size.gzipped)} gzipped, ${kb(size.raw)} raw   target <= 300 KB gzipped`);
  for (const f of size.files.sort((a, b) => b.gz - a.gz)) console.log(`      ${f.path.padEnd(44)} ${kb(f.gz).padStart(10)} gzipped`);
  const single = await readFile(join(DIST, SINGLE_FILE));
  console.log(`  the single file (${SINGLE_FILE})  : ${kb(gzipSync(single, { level: 9 }).length)} gzipped, ${kb(single.length)} raw`);
  if (problems.length) console.log(`  page problems: ${problems.join('; ')}`);
  await page.close();
}

// "Run 5 seeds" of fast, SEEDS.repeats times, each on a fresh page: wall
// time from the call to every seed's budget trained, the main thread's long
// tasks meanwhile, and where the time went (CPU time by thread from a Chrome
// trace, each worker's start-up).
async function seedsRun() {
  const results = [];
  for (let i = 0; i < SEEDS.repeats; i++) results.push(await oneSeedsRun());
  const { cores, summary } = results.at(-1);
  console.log(`seeds benchmark: "Run ${SEEDS.count} seeds" of fast to ${thousands(SEEDS.steps)} env steps each, ${cores} at a time (navigator.hardwareConcurrency), ${SEEDS.repeats} times on a fresh page`);
  results.forEach((r, i) => {
    const perCore = (r.cpu.workers / r.wall / cpus().length) * 100;
    console.log(`  run ${i + 1}: ${(r.wall / 1000).toFixed(2)} s wall (${thousands(Math.round(r.total / (r.wall / 1000)))} env steps/s); long tasks ${r.longTasks}`
      + ` (trace: ${r.traced.length} over 50 ms of wall time, ${r.traced.filter((t) => t.cpu > 50).length} over 50 ms of CPU); CPU: workers ${(r.cpu.workers / 1000).toFixed(2)} s`
      + ` (${thousands(Math.round(r.total / (r.cpu.workers / 1000)))} env steps per CPU-second, ${perCore.toFixed(0)}% of the ${cpus().length} cores), main thread ${(r.cpu.main / 1000).toFixed(2)} s;`
      + ` worker start-ups ${r.startups.map((ms) => `${ms.toFixed(0)} ms`).join(', ')}; load average ${r.load[0].toFixed(1)} before, ${r.load[1].toFixed(1)} after`);
  });
  const walls = results.map((r) => r.wall / 1000).sort((a, b) => a - b);
  console.log(`  wall time, call to every seed trained: median ${walls[Math.floor(walls.length / 2)].toFixed(2)} s, best ${walls[0].toFixed(2)} s   target <= ${SEEDS.targetS} s`);
  console.log(`  main-thread long tasks (> 50 ms): ${results.map((r) => r.longTasks).join(', ')}   target 0`);
  console.log(`  ${summary}`);
  for (const r of results) if (r.problems.length) console.log(`  page problems: ${r.problems.join('; ')}`);
}

async function oneSeedsRun() {
  const loadBefore = loadavg()[0];
  const { page, problems } = await openPage(browser.context, server.url, { init: instrument });
  await page.waitForFunction(() => document.querySelector('a2c-playground')?.debugState.metrics, null, { timeout: 30_000 });
  await page.evaluate((count) => document.querySelector('a2c-playground').setAttribute('seeds', String(count)), SEEDS.count);
  await page.waitForFunction((count) => document.querySelector('a2c-playground').debugState.seeds.count === count, SEEDS.count);
  await page.waitForTimeout(500);
  const stopTrace = await startTrace(browser.context, page);
  const r = await page.evaluate(async (steps) => {
    const el = document.querySelector('a2c-playground');
    const t0 = performance.now();
    const runs = await el.runSeeds({ steps });
    const wall = performance.now() - t0;
    return {
      wall,
      cores: navigator.hardwareConcurrency,
      total: runs.reduce((sum, run) => sum + run.metrics.global_step, 0),
      longTasks: window.benchRecord.longTasks.filter((e) => e.start >= t0 && e.start <= t0 + wall).length,
      startups: window.benchRecord.workers.filter((w) => w.created >= t0).map((w) => w.loaded - w.created),
    };
  }, SEEDS.steps);
  // The summary follows the drawing, which trails the runs.
  await page.waitForFunction(() => document.querySelector('a2c-playground').debugState.seeds.done);
  r.summary = await page.evaluate(() => document.querySelector('a2c-playground').debugState.seeds.summary);
  const events = await stopTrace();
  await page.close();
  return { ...r, traced: longMainTasks(events), cpu: threadsCpuMs(events), load: [loadBefore, loadavg()[0]], problems };
}

function thousands(n) {
  return n.toLocaleString('en-US');
}
