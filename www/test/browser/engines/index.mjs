// One way to drive any of the three browser engines the tests run in, so a
// scenario is written once: Chromium (playwright-core), Firefox ESR
// (puppeteer-core over WebDriver BiDi) and WebKitGTK (WebKitWebDriver, plain
// W3C WebDriver). Each engine module exports launch(options), which resolves
// to a session with one page:
//
//   open(url)                navigates to url (a fresh page where the engine can)
//   evaluate(fn, arg)        fn(arg) in the page (fn may be async); its JSON result
//   setViewport(w, h)
//   screenshot(path)         a PNG of what is in view
//   problems()               page errors and console errors seen since open(),
//                            or null where the engine cannot tell (WebDriver classic)
//   close()
//
// options: {width, height, locale}. locale is the LANG the browser runs
// under (WebKitGTK takes navigator.language from it); by default en_US.UTF-8.

import assert from 'node:assert/strict';

export const ENGINES = ['chromium', 'firefox', 'webkit'];

export async function launch(name, options = {}) {
  if (!ENGINES.includes(name)) throw new Error(`unknown engine "${name}"; expected one of ${ENGINES.join(', ')}`);
  const engine = await import(`./${name}.mjs`);
  return engine.launch({ width: 1280, height: 800, ...options });
}

// The engines A2C_ENGINES names (comma list), all three by default.
export function enginesToRun() {
  const asked = (process.env.A2C_ENGINES ?? ENGINES.join(',')).split(',').map((s) => s.trim()).filter(Boolean);
  for (const name of asked) if (!ENGINES.includes(name)) throw new Error(`A2C_ENGINES: unknown engine "${name}"; expected a comma list of ${ENGINES.join(', ')}`);
  return asked;
}

const POLL_MS = 100;

// Polls fn(arg) in the page until it returns something truthy, and returns
// that; fails after timeoutMs saying what was expected and what fn last gave.
export async function waitFor(session, fn, arg, { timeout = 20_000, what = 'the condition' } = {}) {
  const end = Date.now() + timeout;
  let last;
  for (;;) {
    last = await session.evaluate(fn, arg);
    if (last) return last;
    if (Date.now() > end) break;
    await new Promise((resolve) => setTimeout(resolve, POLL_MS));
  }
  assert.fail(`expected ${what} within ${timeout / 1000} s; last: ${JSON.stringify(last)}`);
}
