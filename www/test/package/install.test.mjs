// The npm package as a course author uses it: the tarball installed offline
// into a fresh Vite project that imports the element (vite build, and the dev
// server, which pre-bundles it into a copy of its own), and into
// a plain page that loads it from node_modules with no build. In each, the
// figure must train in headless Chromium (and, in the bundled page, the core
// API run); the README's Node snippet must run, and a typed example compile
// against the package's declarations with tsc --strict.

import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { cpSync, readFileSync, readdirSync, rmSync } from 'node:fs';
import { join } from 'node:path';
import { pathToFileURL, fileURLToPath } from 'node:url';
import { makeProject } from './project.mjs';
import { serve } from '../browser/serve.mjs';
import { launch, openPage, until } from '../browser/browser.mjs';

const TIMEOUT = { timeout: 180_000 };
const TSC = fileURLToPath(new URL('../../node_modules/typescript/bin/tsc', import.meta.url));
const EXAMPLE = fileURLToPath(new URL('../../package/example.ts', import.meta.url));

const PAGE = (script) => `<!doctype html>
<html lang="en"><head><meta charset="utf-8"><title>A course page</title><link rel="icon" href="data:,">
<script type="module" src="${script}"></script></head>
<body><a2c-playground preset="fast" seed="2" controls="minimal" autoplay></a2c-playground></body></html>
`;

let dir;
let browser;

// The package README's JavaScript snippet that mentions `word`.
function readmeSnippet(word) {
  const readme = readFileSync(fileURLToPath(new URL('../../package/README.md', import.meta.url)), 'utf8');
  const code = [...readme.matchAll(/^```js\n([\s\S]*?)^```$/gm)].map((m) => m[1]).find((c) => c.includes(word));
  assert.ok(code, `package/README.md has no js snippet with ${word}`);
  return code;
}

// The core API ran in the page the bundler built (main.js).
async function coreRan(page) {
  // train() runs whole updates, so it stops at the first update past 1,000 env steps.
  const steps = await page.evaluate(() => window.coreSteps);
  assert.ok(steps >= 1_000 && steps < 1_200, `the core trained ${steps} env steps`);
}

before(async () => {
  dir = makeProject({
    'index.html': PAGE('./main.js'),
    'plain.html': PAGE('./node_modules/a2c-playground/a2c-playground.js'),
    // The element, and the core API as the package's README initialises it in a bundler.
    'main.js': `import 'a2c-playground';
import init, { Trainer } from 'a2c-playground/core';
await init();
window.coreSteps = new Trainer({ preset: 'fast', seed: 3 }).train(1_000).global_step;
`,
    'node.mjs': readmeSnippet('initSync'),
  });
  browser = await launch({ width: 1280, height: 900 });
});

after(async () => {
  await browser?.close();
  if (dir) rmSync(dir, { recursive: true, force: true });
});

// The figure at `url` loads, trains and reports metrics, with no errors;
// then(page) checks more before the page closes.
async function trains(url, then = async () => {}) {
  const { page, problems } = await openPage(browser.context, url);
  const state = await until(page, (s) => s.metrics?.updates > 5 && s.episodes > 0, 30_000, `expected the figure at ${url} to train`);
  assert.equal(state.error, null);
  await then(page);
  assert.deepEqual(problems, []);
  await page.close();
}

// What the reveal.js snippet relies on: a hidden figure pauses, and goes on when shown.
async function pausesWhenHidden(page) {
  const hide = (on) => page.evaluate((h) => (document.querySelector('a2c-playground').hidden = h), on);
  await hide(true);
  await until(page, (s) => s.suspended, 5_000, 'expected a hidden figure to pause');
  await hide(false);
  await until(page, (s) => !s.suspended, 5_000, 'expected the figure to go on when shown again');
}

const vite = () => import(pathToFileURL(join(dir, 'node_modules/vite/dist/node/index.js')).href);

test('vite build of a project that imports the element: it trains', TIMEOUT, async () => {
  const { build } = await vite();
  await build({ root: dir, logLevel: 'warn' });
  const server = await serve(join(dir, 'dist'));
  try {
    await trains(server.url, coreRan);
  } finally {
    await server.close();
  }
});

test('the Vite dev server, dependency pre-bundling on: it trains', TIMEOUT, async () => {
  const { createServer } = await vite();
  const server = await createServer({ root: dir, logLevel: 'warn', server: { host: '127.0.0.1', port: 0 } });
  await server.listen();
  try {
    await trains(server.resolvedUrls.local[0], coreRan);
    // The element was served from Vite's pre-bundled copy, elsewhere than the package.
    const deps = readdirSync(join(dir, 'node_modules/.vite/deps'));
    assert.ok(deps.some((f) => f.startsWith('a2c-playground')), `pre-bundled: ${deps}`);
  } finally {
    await server.close();
  }
});

test('a plain page loading the element from node_modules, no build: it trains', TIMEOUT, async () => {
  const server = await serve(dir);
  try {
    await trains(`${server.url}plain.html`, pausesWhenHidden);
  } finally {
    await server.close();
  }
});

test('the package README\'s Node snippet runs in the project', TIMEOUT, () => {
  const out = execFileSync(process.execPath, ['node.mjs'], { cwd: dir, encoding: 'utf8' });
  assert.match(out, /^\d+(\.\d+)?\n$/, `printed ${out}`);
});

test('the typed example compiles against the package with tsc --noEmit --strict', TIMEOUT, () => {
  cpSync(EXAMPLE, join(dir, 'example.ts'));
  execFileSync(process.execPath, [TSC, '--noEmit', '--strict', '--target', 'es2022', '--module', 'esnext', '--moduleResolution', 'bundler', '--lib', 'es2022,dom', '--types', '', 'example.ts'], { cwd: dir, stdio: 'inherit' });
});
