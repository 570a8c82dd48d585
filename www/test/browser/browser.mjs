// Headless Chromium for the tests and the bench, driven by playwright-core:
// the system's /usr/bin/chromium (never a downloaded browser), a fresh
// profile every time, nothing that talks to the network on its own.

import { chromium } from 'playwright-core';
import assert from 'node:assert/strict';
import { mkdtemp, rm } from 'node:fs/promises';
import { tmpdir } from 'node:os';
import { join } from 'node:path';

export const CHROMIUM = process.env.CHROMIUM ?? '/usr/bin/chromium';

const ARGS = [
  '--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking',
  '--disable-component-update', '--disable-sync', '--no-first-run', '--disable-quic',
];

const BROWSER = { executablePath: CHROMIUM, args: ARGS, headless: true };

// The longest a page may take to load, or a click to be taken, before a test
// fails: a generous bound, not a wait. On a host busy with other work, pages
// loading side by side have taken over Playwright's default 30 s.
export const LOAD_TIMEOUT_MS = 120_000;

// A context's window size and colour scheme, from launch's options; any
// other option (hasTouch, isMobile) as Playwright takes it.
function contextOptions({ width = 1280, height = 800, colorScheme = 'light', ...rest } = {}) {
  return { viewport: { width, height }, colorScheme, ...rest };
}

// Resolves to {context, close()}; the profile directory is removed on close.
export async function launch(options) {
  const profile = await mkdtemp(join(tmpdir(), 'a2c-chromium-'));
  const context = await chromium.launchPersistentContext(profile, { ...BROWSER, ...contextOptions(options) });
  context.setDefaultTimeout(LOAD_TIMEOUT_MS);
  return {
    context,
    close: async () => {
      await context.close();
      await rm(profile, { recursive: true, force: true });
    },
  };
}

// One browser for many contexts, each with its own size and colour scheme
// (a context is as fresh as a new profile): resolves to {context(options),
// close()}, options as launch's. Starting Chromium once instead of per
// context saves most of a test file's start-up work.
export async function launchBrowser() {
  const browser = await chromium.launch(BROWSER);
  return {
    context: async (options) => {
      const context = await browser.newContext(contextOptions(options));
      context.setDefaultTimeout(LOAD_TIMEOUT_MS);
      return context;
    },
    close: () => browser.close(),
  };
}

// Opens `url` in a new page, recording console errors, page errors and any
// request that leaves the page's origin. `init` runs in the page before its
// own scripts (page.addInitScript).
export async function openPage(context, url, { init } = {}) {
  const page = await context.newPage();
  if (init) await page.addInitScript(init);
  const problems = [];
  const origin = new URL(url).origin;
  page.on('console', (msg) => {
    if (msg.type() === 'error') problems.push(`console error: ${msg.text()}`);
  });
  page.on('pageerror', (err) => problems.push(`page error: ${err.message}`));
  page.on('request', (req) => {
    const u = req.url();
    if (!u.startsWith(origin) && !u.startsWith('data:') && !u.startsWith('blob:')) problems.push(`request left the origin: ${u}`);
  });
  await page.goto(url);
  return { page, problems };
}

// The debugState of the element `selector` picks (the first <a2c-playground> by default).
export function stateOf(page, selector = 'a2c-playground') {
  return page.evaluate((sel) => document.querySelector(sel).debugState, selector);
}

// Resolves after the page has drawn n more animation frames: time measured
// in the page's own progress, so a busy machine makes it longer, never too short.
export function afterFrames(page, n) {
  return page.evaluate((count) => new Promise((resolve) => {
    let left = count;
    const frame = () => (--left <= 0 ? resolve() : requestAnimationFrame(frame));
    requestAnimationFrame(frame);
  }), n);
}

// Polls stateOf until predicate(state) holds; fails saying `what` was expected.
export async function until(page, predicate, timeoutMs, what, selector = 'a2c-playground') {
  const end = Date.now() + timeoutMs;
  let state;
  while (Date.now() < end) {
    state = await stateOf(page, selector);
    if (predicate(state)) return state;
    await page.waitForTimeout(200);
  }
  assert.fail(`${what} within ${timeoutMs / 1000} s; last state: ${JSON.stringify({ ...state, metrics: state?.metrics })}`);
}
