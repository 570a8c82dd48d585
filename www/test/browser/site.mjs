// What most browser test files share: the built site (www/dist) served and
// one headless Chromium, started before the file's tests and closed after them.

import { before, after } from 'node:test';
import { serve } from './serve.mjs';
import { launch, stateOf, until } from './browser.mjs';

// Returns {server, browser}, both set by the time the file's tests run.
// launchOptions: as launch() takes them (the window size).
export function siteAndBrowser(launchOptions) {
  const site = { server: null, browser: null };
  before(async () => {
    site.server = await serve();
    site.browser = await launch(launchOptions);
  });
  after(async () => {
    await site.browser?.close();
    await site.server?.close();
  });
  return site;
}

// An init script (openPage's `init`): collects a2c-error details in window.a2cErrors.
export function collectErrors() {
  window.a2cErrors = [];
  document.addEventListener('a2c-error', (e) => window.a2cErrors.push(e.detail));
}

// n more updates of the page's element, one step() at a time; resolves to the
// state after the last.
export async function stepN(page, n) {
  const start = (await stateOf(page)).metrics.updates;
  await page.evaluate((k) => { for (let i = 0; i < k; i++) document.querySelector('a2c-playground').step(); }, n);
  return until(page, (s) => s.metrics.updates === start + n, 20_000, `expected ${n} more updates`);
}

// Metrics that must match bit for bit between two runs: all but fps, the
// trainer's wall-clock rate.
export function exact({ fps, ...rest }) {
  return rest;
}
