// WebKitGTK through WebKitWebDriver, which speaks plain W3C WebDriver over
// HTTP (this file is its whole client), driving Debian's MiniBrowser. The
// MiniBrowser needs a display: xvfb-run gives it a virtual one.

import { spawn } from 'node:child_process';
import { createServer } from 'node:net';
import { mkdir, writeFile } from 'node:fs/promises';
import { dirname } from 'node:path';
import { LOAD_TIMEOUT_MS } from '../browser.mjs';

export const MINIBROWSER = process.env.MINIBROWSER ?? '/usr/lib/x86_64-linux-gnu/webkit2gtk-4.1/MiniBrowser';
const DRIVER = process.env.WEBKIT_WEBDRIVER ?? 'WebKitWebDriver';
// Large enough for any viewport the tests ask for.
const SCREEN = '1600x1400x24';
const SCRIPT_TIMEOUT_MS = 120_000;

export async function launch({ width, height, locale = 'en_US.UTF-8' }) {
  const port = await freePort();
  // Its own process group, so close() ends xvfb-run, Xvfb, the driver and the browser together.
  const driver = spawn('xvfb-run', ['-a', '-s', `-screen 0 ${SCREEN}`, DRIVER, `--port=${port}`], {
    detached: true,
    stdio: ['ignore', 'ignore', 'pipe'],
    env: { ...process.env, LANG: locale, LC_ALL: locale, LANGUAGE: '' },
  });
  let stderr = '';
  driver.stderr.on('data', (d) => { stderr = (stderr + d).slice(-4000); });
  const exited = new Promise((resolve) => driver.once('exit', resolve));
  const base = `http://127.0.0.1:${port}`;
  const stop = async () => {
    try { process.kill(-driver.pid, 'SIGTERM'); } catch { /* already gone */ }
    await exited;
  };
  try {
    await ready(base, exited, () => stderr);
    const { sessionId } = await call(base, 'POST', '/session', {
      capabilities: { alwaysMatch: { 'webkitgtk:browserOptions': { binary: MINIBROWSER, args: ['--automation'] } } },
    });
    const session = (method, path, body) => call(base, method, `/session/${sessionId}${path}`, body);
    await session('POST', '/timeouts', { script: SCRIPT_TIMEOUT_MS, pageLoad: LOAD_TIMEOUT_MS });
    const setViewport = (w, h) => session('POST', '/window/rect', { width: w, height: h });
    await setViewport(width, height);
    return {
      open: (url) => session('POST', '/url', { url }),
      async evaluate(fn, arg) {
        const result = await session('POST', '/execute/async', { script: asyncCall(fn), args: [arg ?? null] });
        if (!result.ok) throw new Error(`in WebKit: ${result.error}`);
        return result.value;
      },
      setViewport,
      async screenshot(path) {
        await mkdir(dirname(path), { recursive: true });
        await writeFile(path, Buffer.from(await session('GET', '/screenshot'), 'base64'));
      },
      problems: () => null,
      async close() {
        await session('DELETE', '').catch(() => {});
        await stop();
      },
    };
  } catch (error) {
    await stop();
    throw error;
  }
}

// The script body that runs fn on its argument and hands back {ok, value} or
// {ok: false, error}, so a throw in the page arrives with its message. fn's
// source is part of the script (no eval, which a page's CSP may forbid).
function asyncCall(fn) {
  return `const [arg, done] = arguments;
Promise.resolve().then(() => (${fn})(arg)).then(
  (value) => done({ ok: true, value: value === undefined ? null : value }),
  (e) => done({ ok: false, error: String(e && e.stack ? e.message + '\\n' + e.stack : e) }));`;
}

async function call(base, method, path, body) {
  const response = await fetch(base + path, {
    method,
    headers: body === undefined ? {} : { 'content-type': 'application/json' },
    body: body === undefined ? undefined : JSON.stringify(body),
  });
  const { value } = await response.json();
  if (!response.ok) throw new Error(`WebDriver ${method} ${path}: ${value?.error}: ${value?.message}`);
  return value;
}

// Waits until the driver answers /status, or fails with what it printed.
async function ready(base, exited, stderr) {
  let gone = false;
  exited.then(() => { gone = true; });
  const end = Date.now() + 30_000;
  while (Date.now() < end && !gone) {
    try {
      if ((await call(base, 'GET', '/status')).ready) return;
    } catch { /* not listening yet */ }
    await new Promise((resolve) => setTimeout(resolve, 100));
  }
  throw new Error(`WebKitWebDriver did not start (is webkit2gtk-driver installed? scripts/ensure-tools.sh browser installs it): ${stderr()}`);
}

function freePort() {
  return new Promise((resolve, reject) => {
    const server = createServer().once('error', reject).listen(0, '127.0.0.1', () => {
      const { port } = server.address();
      server.close(() => resolve(port));
    });
  });
}
