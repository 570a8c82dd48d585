// The "Use it in a course" snippets of README.md and www/README.md still
// point at files the package holds and use attributes the element has, with
// values the learner accepts: each file named (src, href, IFrame, open) must
// be in www/dist-package, each attribute of <a2c-playground>, <a2c-run> and
// <a2c-figure> and each URL parameter of embed.html must be an attribute of
// its element, a figure's run must be a run of the snippet, and the
// settings they give must pass validateConfig.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { existsSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { ELEMENT_ATTRIBUTES, RUN_ATTRIBUTES, FIGURE_ATTRIBUTES } from '../../src/elements/element-attributes.js';
import { configFromPairs } from '../../src/settings/pairs.js';
import { layoutFrom } from '../../src/elements/layout.js';
import { normalizeField } from '../../src/worker/catalog.js';
import { speedRate } from '../../src/worker/protocol.js';
import { PACKAGE_DIR } from './project.mjs';

const ROOT = fileURLToPath(new URL('../../../', import.meta.url));
const READMES = ['README.md', 'www/README.md'];
// HTML's own attributes a snippet may give the element.
const GLOBAL_ATTRIBUTES = ['id', 'class', 'hidden', 'title', 'lang'];
// The single-file page comes from its own build step; a build without it
// says so in the test's output instead of failing.
const SINGLE_FILE = 'a2c-playground.html';

const core = await import(join(PACKAGE_DIR, 'core/a2c_playground.js'));
const { exports } = JSON.parse(readFileSync(join(PACKAGE_DIR, 'package.json'), 'utf8'));
core.initSync({ module: readFileSync(join(PACKAGE_DIR, exports['./core.wasm'])) });
const fields = core.configFields().map(normalizeField);
const attributesOf = (table) => new Set([...table.map((a) => a.name), ...fields.map((f) => f.name), ...GLOBAL_ATTRIBUTES]);
const ATTRIBUTES = { 'a2c-playground': attributesOf(ELEMENT_ATTRIBUTES), 'a2c-run': attributesOf(RUN_ATTRIBUTES), 'a2c-figure': attributesOf(FIGURE_ATTRIBUTES) };
const VIEWS = FIGURE_ATTRIBUTES.find((a) => a.name === 'show').values;

// The code blocks of the section headed "Use it in a course".
function snippets(readme) {
  const text = readFileSync(join(ROOT, readme), 'utf8');
  const start = text.search(/^#+ .*Use it in a course/m);
  assert.ok(start >= 0, `${readme} has no "Use it in a course" section`);
  const rest = text.slice(start);
  const body = rest.indexOf('\n');
  const next = rest.slice(body).search(/^#{1,2} /m);
  const section = next < 0 ? rest : rest.slice(0, body + next);
  return [...section.matchAll(/^(`{3,})[^\n]*\n([\s\S]*?)^\1$/gm)].map((m) => m[2]);
}

// The file a URL in a snippet names, inside the package: the part after the
// folder the package was copied to ("a2c/"), or after a server's root.
function packagePath(url) {
  const path = url.replace(/^https?:\/\/[^/]+\//, '').replace(/[?#].*$/, '');
  const parts = path.split('/');
  const folder = parts.lastIndexOf('a2c');
  return parts.slice(folder + 1).join('/');
}

function urls(code) {
  const quoted = [...code.matchAll(/(?:src|href)="([^"]+)"|(?:IFrame|open)\("([^"]+)"/g)].map((m) => m[1] ?? m[2]);
  return quoted.filter((u) => !u.startsWith('data:'));
}

// {tag, pairs: [name, value]}: each element's attributes, and each page
// URL's parameters: embed.html's are <a2c-playground>'s, or with `show` (a
// comma list of views) <a2c-run>'s.
function settings(code) {
  const sets = [];
  for (const [, tag, attrs] of code.matchAll(/<(a2c-playground|a2c-run|a2c-figure)\b([^>]*)>/g)) {
    sets.push({ tag, pairs: [...attrs.matchAll(/([\w-]+)(?:="([^"]*)")?/g)].map((m) => [m[1], m[2] ?? '']) });
  }
  for (const url of urls(code)) {
    if (!/\.html\?/.test(url)) continue;
    const pairs = [...new URL(url, 'http://x/').searchParams];
    const show = pairs.find(([name]) => name === 'show');
    if (!show) sets.push({ tag: 'a2c-playground', pairs });
    else {
      for (const view of show[1].split(',')) assert.ok(VIEWS.includes(view), `${url}: show="${view}" is not a view`);
      sets.push({ tag: 'a2c-run', pairs: pairs.filter((pair) => pair !== show) });
    }
  }
  return sets;
}

function check({ tag, pairs }, code) {
  const wrong = pairs.filter(([name]) => !ATTRIBUTES[tag].has(name)).map(([name]) => name);
  assert.deepEqual(wrong, [], `not attributes of <${tag}>: ${wrong}`);
  const get = (name) => pairs.find(([n]) => n === name)?.[1] ?? null;
  if (tag === 'a2c-figure') {
    assert.ok(VIEWS.includes(get('show')), `<a2c-figure show="${get('show')}">: not a view`);
    // A figure of another run takes the run's settings, not its own.
    if (get('run') !== null) {
      assert.match(code, new RegExp(`<a2c-run\\b[^>]*\\bid="${get('run')}"`), `<a2c-figure run="${get('run')}">: no such <a2c-run> in the snippet`);
      return;
    }
  }
  const { errors } = layoutFrom({ controls: get('controls'), charts: get('charts'), hide: get('hide') }, fields.map((f) => f.name));
  assert.deepEqual(errors, []);
  if (get('speed') !== null) speedRate(get('speed'));
  const config = configFromPairs(pairs, fields);
  if (get('seed') !== null) config.seed = Number(get('seed'));
  core.validateConfig(config);
}

for (const readme of READMES) {
  test(`${readme}: the course snippets name real files and real attributes`, (t) => {
    const blocks = snippets(readme);
    assert.ok(blocks.length >= (readme === 'README.md' ? 1 : 7), `${readme}: only ${blocks.length} snippets`);
    let checked = 0;
    for (const code of blocks) {
      for (const url of urls(code)) {
        const file = packagePath(url);
        if (file === SINGLE_FILE && !existsSync(join(PACKAGE_DIR, file))) {
          t.diagnostic(`${readme}: "${url}" not checked: this build makes no ${SINGLE_FILE}`);
          continue;
        }
        assert.ok(existsSync(join(PACKAGE_DIR, file)), `${readme}: "${url}" names ${file}, which the package does not hold`);
        checked += 1;
      }
      for (const set of settings(code)) check(set, code);
    }
    assert.ok(checked > 0, `${readme}: no file checked`);
  });
}
