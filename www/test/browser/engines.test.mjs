// The core scenarios in every engine (A2C_ENGINES, all three by default),
// written once against the engine-neutral session of engines/index.mjs:
// the page loads, `fast` trains to a solved 100-episode mean, the charts
// draw, same-seed runs agree bit for bit (with each other and with the
// package run in Node), the lesson trains under a strict CSP with the wasm
// sent as application/octet-stream, a run whose figures are all off screen
// pauses, and the single file trains opened from disk.
// WebKitGTK runs the first scenarios a second time under the C locale, whose
// navigator.language ("C") Intl rejects.

import { describe, test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { fileURLToPath, pathToFileURL } from 'node:url';
import { serve, DIST } from './serve.mjs';
import { launch, waitFor, enginesToRun } from './engines/index.mjs';
import { exact } from './site.mjs';
import { metricsObject } from '../../src/run/metrics.js';

const RESULTS = fileURLToPath(new URL('../../test-results/', import.meta.url));
const TIMEOUT = { timeout: 120_000 };
const STRICT_CSP = "default-src 'self'; script-src 'self' 'wasm-unsafe-eval'; style-src 'self'";
const SOLVED = 475;
const UPDATES = 50;
const SEED = 11;

const pkg = await import('../../pkg/a2c_playground.js');
pkg.initSync({ module: readFileSync(new URL('../../pkg/a2c_playground_bg.wasm', import.meta.url)) });

// What UPDATES updates of this config give in Node, as the element reports them.
function reference(config) {
  const trainer = new pkg.Trainer(config);
  for (let i = 0; i < UPDATES; i++) trainer.updateArray();
  const metrics = metricsObject(trainer.metricNames(), trainer.metricsArray());
  trainer.free();
  return exact(metrics);
}

// --- in the page ---------------------------------------------------------------

function loadedState(selector) {
  const el = document.querySelector(selector);
  const s = el?.debugState;
  return s && ((s.loaded && s.metrics) || s.error) ? s : null;
}

// A figure whose module has not run yet is an HTMLElement with no debugState.
function allConfigured(count) {
  const els = [...document.querySelectorAll('a2c-playground')];
  return els.length >= count && els.every((el) => el.debugState?.config) ? els.length : 0;
}

// The ids of the lesson's runs (<a2c-run>) once `count` of them have their first run in place.
function lessonRuns(count) {
  const ids = [...document.querySelectorAll('a2c-run')].filter((run) => run.config).map((run) => run.id);
  return ids.length >= count && ids;
}

// The lesson's run `id`, with its first figure scrolled into view: its env
// steps and the failure its bar shows (null for none), once it has trained
// or failed.
function trainedInView(id) {
  const run = document.getElementById(id);
  document.querySelector(`a2c-figure[run="${id}"]`).scrollIntoView();
  const box = run.shadowRoot.querySelector('[data-ref="error"]');
  const error = box.hidden ? null : box.textContent;
  const steps = run.metrics?.global_step ?? 0;
  return (error || steps > 0) && { error, steps };
}

function stepBoth(n) {
  const els = [...document.querySelectorAll('a2c-playground')];
  for (const el of els) for (let i = 0; i < n; i++) el.step();
}

// Non-blank pixels in each chart's canvases once every chart has some: a
// chart that drew has its axes and lines.
function chartInk(ids) {
  const root = document.querySelector('a2c-playground').shadowRoot;
  const counts = Object.fromEntries(ids.map((id) => {
    let ink = 0;
    for (const canvas of root.querySelectorAll(`[data-chart="${id}"] canvas`)) {
      const { data } = canvas.getContext('2d').getImageData(0, 0, canvas.width, canvas.height);
      for (let i = 3; i < data.length; i += 4) if (data[i] > 0) ink++;
    }
    return [id, ink];
  }));
  return Object.values(counts).every((n) => n > 1000) && counts;
}

// -------------------------------------------------------------------------------

let server;
let strict;
before(async () => {
  server = await serve();
  strict = await serve(undefined, { headers: { 'content-security-policy': STRICT_CSP }, types: { '.wasm': 'application/octet-stream' } });
});
after(async () => {
  await server?.close();
  await strict?.close();
});

const state = (session, selector = 'a2c-playground') => session.evaluate((sel) => document.querySelector(sel).debugState, selector);

async function openLoaded(session, url) {
  await session.open(url);
  const s = await waitFor(session, loadedState, 'a2c-playground', { timeout: 30_000, what: 'the element to load' });
  assert.equal(s.error, null, 'the element shows no error');
  return s;
}

// The metrics each engine reported after UPDATES same-seed updates.
const agreed = {};

function coreScenarios(engine, { locale, full }) {
  const label = locale ? `${engine} (LANG=${locale})` : engine;
  // One session, one scenario after another.
  describe(label, { concurrency: 1 }, () => {
    let session;
    before(async () => {
      session = await launch(engine, locale ? { locale } : {});
    });
    after(async () => {
      await session?.close();
    });

    test(`${label}: the page loads with no errors`, TIMEOUT, async () => {
      const s = await openLoaded(session, server.url);
      assert.equal(s.metrics.global_step, 0);
      const problems = session.problems();
      if (problems) assert.deepEqual(problems, []);
    });

    test(`${label}: fast trains to a 100-episode mean ≥ ${SOLVED}; the charts draw`, TIMEOUT, async () => {
      await openLoaded(session, server.url);
      const started = Date.now();
      // Flat out: at the page's ×5 each engine would spend half a minute
      // drawing while it waits for the pace. Learning is the same either way.
      await session.evaluate(() => {
        const el = document.querySelector('a2c-playground');
        el.setAttribute('speed', 'max');
        el.play();
      });
      const s = await waitFor(session, (solved) => {
        const m = document.querySelector('a2c-playground').debugState.metrics;
        return m.mean_reward >= solved && m;
      }, SOLVED, { timeout: 90_000, what: `the 100-episode mean to reach ${SOLVED}` });
      const seconds = (Date.now() - started) / 1000;
      await session.evaluate(() => document.querySelector('a2c-playground').pause());
      console.log(`# ${label}: mean ${s.mean_reward.toFixed(1)} after ${s.global_step} env steps, ${seconds.toFixed(1)} s`);
      const charts = ['reward', 'losses', 'entropy'];
      const drawn = await waitFor(session, (ids) => {
        const st = document.querySelector('a2c-playground').debugState;
        return ids.every((id) => st.chartPoints[id] > 0) && st.chartPoints;
      }, charts, { what: 'points in the reward, losses and entropy charts' });
      const ink = await waitFor(session, chartInk, charts, { what: 'the charts to draw' });
      assert.ok(drawn.reward > 0 && ink.reward > 1000, JSON.stringify({ drawn, ink }));
      await session.screenshot(`${RESULTS}engine-${label.replace(/[^a-z0-9]+/gi, '-')}.png`);
    });

    test(`${label}: two same-seed elements agree bit for bit after ${UPDATES} updates, and with Node`, TIMEOUT, async () => {
      // Small figures in a tall window, so both are on screen (off screen, a figure is paused).
      await session.setViewport(1280, 1300);
      await session.open(`${server.url}embed.html?preset=fast&seed=${SEED}&controls=none&charts=cartpole`);
      await waitFor(session, allConfigured, 1, { timeout: 30_000, what: 'the first element to start a run' });
      await session.evaluate((seed) => {
        const second = document.createElement('a2c-playground');
        for (const [name, value] of Object.entries({ preset: 'fast', seed: String(seed), controls: 'none', charts: 'cartpole' })) second.setAttribute(name, value);
        document.body.prepend(second);
      }, SEED);
      await waitFor(session, allConfigured, 2, { timeout: 30_000, what: 'the second element to start a run' });
      await session.evaluate(stepBoth, UPDATES);
      const [a, b] = await waitFor(session, (n) => {
        const states = [...document.querySelectorAll('a2c-playground')].map((el) => el.debugState);
        return states.every((s) => s.metrics.updates === n) && states;
      }, UPDATES, { timeout: 60_000, what: `${UPDATES} updates in both elements` });
      assert.equal(a.config.seed, SEED);
      assert.deepEqual(exact(a.metrics), exact(b.metrics));
      const expected = reference(a.config);
      assert.deepEqual(exact(a.metrics), expected, 'the page and Node agree');
      agreed[label] = exact(a.metrics);
      await session.setViewport(1280, 800);
    });

    if (!full) return;

    test(`${label}: the single file trains opened from disk`, TIMEOUT, async () => {
      await session.open(`${pathToFileURL(`${DIST}a2c-playground.html`).href}?preset=fast&seed=${SEED}`);
      const s = await waitFor(session, loadedState, 'a2c-playground', { timeout: 30_000, what: 'the single file to load' });
      assert.equal(s.error, null);
      assert.equal(s.config.seed, SEED);
      await session.evaluate(() => document.querySelector('a2c-playground').step());
      await waitFor(session, () => document.querySelector('a2c-playground').debugState.metrics.updates === 1, null, { what: 'one update' });
    });

    test(`${label}: under a strict CSP, with the wasm sent as application/octet-stream, the lesson trains`, TIMEOUT, async () => {
      await session.open(`${strict.url}examples/lesson.html`);
      const runs = await waitFor(session, lessonRuns, 3, { timeout: 30_000, what: 'the three runs to start' });
      // Each run trains once one of its figures is in view.
      for (const id of runs) {
        const s = await waitFor(session, trainedInView, id, { timeout: 30_000, what: `the run ${id} to train under the CSP` });
        assert.equal(s.error, null);
      }
    });

    test(`${label}: a run whose figures are all scrolled out of view pauses, and resumes when one is seen again`, TIMEOUT, async () => {
      await session.open(`${server.url}examples/lesson.html`);
      // The tutorial's run is read from its first figure's debugState; a run's env steps from the run.
      const steps = (id) => session.evaluate((i) => document.getElementById(i).metrics?.global_step ?? 0, id);
      await waitFor(session, () => {
        const st = document.querySelector('a2c-figure[run="tutorial"]').debugState;
        return st?.metrics?.global_step > 0 && !st.suspended;
      }, null, { timeout: 30_000, what: 'the tutorial\'s run to train' });
      // The remedy's last figure, at the foot of the page: none of the tutorial's is in view.
      await session.evaluate(() => [...document.querySelectorAll('a2c-figure[run="remedy"]')].pop().scrollIntoView());
      await waitFor(session, () => document.querySelector('a2c-figure[run="tutorial"]').debugState.suspended, null, { what: 'the tutorial\'s run to be suspended off screen' });
      // A batch already on its way may still land; once the run in view
      // has trained on, the tutorial's count holds.
      const moreSteps = async (id, more) => {
        const from = await steps(id);
        await waitFor(session, ([i, target]) => (document.getElementById(i).metrics?.global_step ?? 0) >= target, [id, from + more], { timeout: 30_000, what: `the run ${id} to train on` });
      };
      await moreSteps('remedy', 2000);
      const off = await steps('tutorial');
      await moreSteps('remedy', 4000);
      assert.equal(await steps('tutorial'), off, 'no training off screen');
      await session.evaluate(() => document.querySelector('a2c-figure[run="tutorial"]').scrollIntoView());
      await waitFor(session, (was) => {
        const st = document.querySelector('a2c-figure[run="tutorial"]').debugState;
        return !st.suspended && st.metrics.global_step > was;
      }, off, { what: 'the tutorial\'s run to resume' });
    });
  });
}

// The engines side by side, each in its own browser: most of their time is
// spent waiting on a driver or a page, not computing.
describe('every engine at once', { concurrency: true }, () => {
  for (const engine of enginesToRun()) {
    if (engine !== 'webkit') {
      coreScenarios(engine, { full: true });
      continue;
    }
    // WebKitGTK takes navigator.language from the locale: under C it is "C".
    // One after the other: two xvfb-run -a started at once can pick the same display.
    describe('webkit, then under the C locale', { concurrency: 1 }, () => {
      coreScenarios(engine, { full: true });
      coreScenarios(engine, { locale: 'C.UTF-8', full: false });
    });
  }
});

test('every engine reports the same metrics after the same-seed updates', () => {
  const labels = Object.keys(agreed);
  assert.ok(labels.length >= 1, 'at least one engine ran');
  for (const label of labels.slice(1)) assert.deepEqual(agreed[label], agreed[labels[0]], `${label} and ${labels[0]}`);
});
