// The session of an engine whose client has pages with evaluate, screenshot
// and error events (playwright-core and puppeteer-core agree on these).

import { LOAD_TIMEOUT_MS } from '../browser.mjs';

export function pageSession({ newPage, setViewport, close }) {
  let page = null;
  let seen = [];
  // Asked for before a page is open, it applies to the next one.
  let viewport = null;
  return {
    async open(url) {
      await page?.close();
      page = await newPage();
      if (viewport) await setViewport(page, ...viewport);
      const problems = [];
      seen = problems;
      page.on('console', (msg) => {
        if (msg.type() === 'error') problems.push(`console error: ${msg.text()}`);
      });
      page.on('pageerror', (err) => problems.push(`page error: ${err.message}`));
      await page.goto(url, { timeout: LOAD_TIMEOUT_MS });
    },
    evaluate: (fn, arg) => page.evaluate(fn, arg),
    async setViewport(w, h) {
      viewport = [w, h];
      if (page) await setViewport(page, w, h);
    },
    screenshot: (path) => page.screenshot({ path }),
    problems: () => [...seen],
    async close() {
      await page?.close();
      await close();
    },
  };
}
