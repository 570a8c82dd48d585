// Every course snippet of the READMEs fits where it is put: each is taken
// from its "Use it in a course" section as written, rendered at the size its
// paragraph states ("a 1280 × 720 slide", "a content area 900 × 480"), and
// every view it names (each <a2c-figure>, the run's bar, the playground's
// panels shown) must lie inside that area with nothing to scroll. A
// screenshot of each, light and dark, at its size and on a phone, goes to
// www/test-results/course-*.png.

import { describe, test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { mkdir, readFile } from 'node:fs/promises';
import { fileURLToPath } from 'node:url';
import { serve } from './serve.mjs';
import { launchBrowser, openPage, LOAD_TIMEOUT_MS } from './browser.mjs';

const TIMEOUT = { timeout: 180_000 };
const ROOT = new URL('../../../', import.meta.url);
const RESULTS = fileURLToPath(new URL('../../test-results/', import.meta.url));
const READMES = ['README.md', 'www/README.md'];
const PHONE = { width: 390, height: 844 };
// The URLs a snippet names its files by: where an author copied the site,
// a server's root, a notebook's server.
const SITE_URLS = /https:\/\/your\.site\/a2c\/|http:\/\/localhost:8000\/|(?<=")(?:_static\/)?a2c\//g;

// The built site, and one browser in which each render opens a context of its own at its size.
const site = { server: null, browser: null };
before(async () => { [site.server, site.browser] = await Promise.all([serve(), launchBrowser()]); });
after(async () => { await site.browser?.close(); await site.server?.close(); });

// The snippets of a README's course section: {name, size: {width, height},
// code}; a snippet whose paragraph states no size is {name, size: null}.
async function snippets(readme) {
  const text = await readFile(new URL(readme, ROOT), 'utf8');
  const start = text.search(/^#+ .*Use it in a course/m);
  const rest = text.slice(start);
  const body = rest.indexOf('\n');
  const end = rest.slice(body).search(/^#{1,2} /m);
  const section = end < 0 ? rest : rest.slice(0, body + end);
  const found = [];
  let last = 0;
  for (const m of section.matchAll(/^(`{3,})[^\n]*\n([\s\S]*?)^\1$/gm)) {
    const before = section.slice(last, m.index);
    last = m.index + m[0].length;
    const size = before.match(/(\d{3,4}) × (\d{3,4})/);
    const name = `${readme.replace(/\W+/g, '-')}-${found.length + 1}`;
    // A raw block of Quarto or MyST: the HTML inside it.
    const code = m[2].replace(/^```.*\n/gm, '');
    found.push({ name, code, size: size && { width: Number(size[1]), height: Number(size[2]) } });
  }
  return found;
}

const singleFile = await readFile(new URL('www/dist/a2c-playground.html', ROOT), 'utf8');
const escapeAttribute = (text) => text.replace(/&/g, '&amp;').replace(/</g, '&lt;').replace(/>/g, '&gt;').replace(/"/g, '&quot;').replace(/'/g, '&#x27;');

// The page a snippet is put in: an area of its size, the snippet inside, its
// URLs pointing at the served site. A notebook's IFrame(url, height) is the iframe it makes.
function pageOf(code, { width, height }, base) {
  let html = code.replace(SITE_URLS, base);
  const notebook = html.match(/IFrame\("([^"]+)", width="100%", height=(\d+)\)/);
  if (notebook) html = `<iframe src="${notebook[1]}" width="100%" height="${notebook[2]}"></iframe>`;
  // HTML(f'<iframe srcdoc="{escape(page)}" …>') with page the single file: that iframe, the file escaped in.
  const srcdoc = html.match(/HTML\(f'(<iframe srcdoc=")\{escape\(page\)\}("[^']*)'\)/);
  if (srcdoc) html = `${srcdoc[1]}${escapeAttribute(singleFile)}${srcdoc[2]}`;
  // reveal.js itself is not here: its two events are enough for the snippet.
  const reveal = '<script>window.Reveal = { on: (name, f) => name === "ready" && addEventListener("load", () => f({ currentSlide: document.querySelector("section") })) };</script>';
  return `<!doctype html><html lang="en"><head><meta charset="utf-8"><meta name="color-scheme" content="light dark">${reveal}
<style>body { margin: 0; font: 16px/1.5 system-ui, sans-serif; } #area { width: ${width}px; height: ${height}px; overflow: hidden; }
iframe { border: 0; display: block; } @media (prefers-color-scheme: dark) { body { background: #12161d; color: #e4e8ef; } }</style></head>
<body><div id="area">${html}</div></body></html>`;
}

// The boxes of the views shown in `frame` (a page or an iframe), relative to its viewport.
function viewBoxes(frame) {
  return frame.evaluate(() => {
    const shown = (el) => el.getClientRects().length > 0;
    const boxes = [];
    for (const el of document.querySelectorAll('a2c-figure, a2c-run')) {
      if (shown(el)) boxes.push({ name: el.getAttribute('show') ?? `${el.localName} bar`, ...el.getBoundingClientRect().toJSON() });
    }
    for (const el of document.querySelectorAll('a2c-playground')) {
      for (const panel of el.shadowRoot.querySelectorAll('[data-panel]')) {
        if (shown(panel) && !panel.parentElement.closest('[data-panel]')) boxes.push({ name: panel.dataset.panel, ...panel.getBoundingClientRect().toJSON() });
      }
    }
    return { boxes, scroll: { width: document.documentElement.scrollWidth, height: document.documentElement.scrollHeight } };
  });
}

// Resolves once every run of `frame` has its first run in place.
function started(frame) {
  return frame.waitForFunction(() => {
    const els = [...document.querySelectorAll('a2c-run, a2c-playground, a2c-figure:not([run])')];
    return els.length > 0 && els.every((el) => el.config);
  }, null, { timeout: LOAD_TIMEOUT_MS });
}

// The frame the views are in: the snippet's iframe, or the page itself.
async function viewsFrame(page) {
  const iframe = await page.$('#area iframe');
  return iframe ? iframe.contentFrame() : page.mainFrame();
}

async function render(context, { name, code, size }, label, checkFit) {
  const url = `${site.server.url}course-${name}.html`;
  await context.route(url, (route) => route.fulfill({ contentType: 'text/html', body: pageOf(code, size, site.server.url) }));
  const { page, problems } = await openPage(context, url);
  const frame = await viewsFrame(page);
  await started(frame);
  await page.waitForTimeout(1500);
  await page.locator('#area').screenshot({ path: `${RESULTS}course-${name}-${label}.png` });
  const { boxes, scroll } = await viewBoxes(frame);
  assert.ok(boxes.length > 0, `${name}: no view shown`);
  const area = frame === page.mainFrame() ? await page.locator('#area').boundingBox() : { x: 0, y: 0, ...size, height: (await page.locator('#area iframe').boundingBox()).height };
  const outside = boxes.filter((b) => b.left < area.x - 0.5 || b.right > area.x + area.width + 0.5 || (checkFit && (b.top < area.y - 0.5 || b.bottom > area.y + area.height + 0.5)));
  assert.deepEqual(outside.map((b) => `${b.name} ${Math.round(b.left)},${Math.round(b.top)} to ${Math.round(b.right)},${Math.round(b.bottom)}`), [], `${name} ${label}: views outside the ${area.width} × ${area.height} area`);
  if (checkFit && frame !== page.mainFrame()) assert.ok(scroll.height <= area.height + 1, `${name} ${label}: the frame scrolls (${scroll.height} px of ${area.height})`);
  assert.deepEqual(problems, []);
  await page.close();
  return boxes;
}

const all = (await Promise.all(READMES.map(snippets))).flat();

test('every course snippet states the size it is for', () => {
  assert.deepEqual(all.filter((s) => !s.size).map((s) => s.name), []);
});

// Layout only, nothing timed: the snippets render side by side.
describe('the course snippets at their sizes', { concurrency: 2 }, () => {
  for (const snippet of all.filter((s) => s.size)) {
    test(`${snippet.name}: every view lies inside its ${snippet.size.width} × ${snippet.size.height} area, light and dark`, TIMEOUT, async () => {
      await mkdir(RESULTS, { recursive: true });
      const light = await site.browser.context({ width: snippet.size.width + 40, height: snippet.size.height + 40 });
      const dark = await site.browser.context({ width: snippet.size.width + 40, height: snippet.size.height + 40, colorScheme: 'dark' });
      try {
        await Promise.all([render(light, snippet, 'desktop', true), render(dark, snippet, 'dark', true)]);
      } finally {
        await light.close();
        await dark.close();
      }
    });

    test(`${snippet.name}: on a phone, no view is wider than the screen`, TIMEOUT, async () => {
      const phone = await site.browser.context(PHONE);
      try {
        await render(phone, { ...snippet, size: { width: PHONE.width, height: PHONE.height } }, 'phone', false);
      } finally {
        await phone.close();
      }
    });
  }
});
