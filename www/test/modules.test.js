// How www/src is laid out: a folder per owner, whose modules import
// downwards only (a part's module never imports the element or the panel
// that uses it, so no folder imports one that imports it back), files small
// enough to read, and each base name once, so a file's name finds it.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readdirSync, readFileSync, existsSync } from 'node:fs';
import { join, dirname, basename } from 'node:path';
import { fileURLToPath } from 'node:url';

const SRC = fileURLToPath(new URL('../src/', import.meta.url));
const MAX_LINES = 500;
const MAX_ELEMENT_LINES = 400;

const files = readdirSync(SRC, { recursive: true }).filter((f) => f.endsWith('.js')).map((f) => f.split('\\').join('/')).sort();
const sources = new Map(files.map((f) => [f, readFileSync(join(SRC, f), 'utf8')]));

// The files inside www/src a module loads: by static and dynamic imports,
// and (the worker) by URL. The wasm package, outside, is left out.
const SPECIFIERS = [/\bfrom\s+'([^']+)'/g, /\bimport\s+'([^']+)'/g, /\bimport\('([^']+)'\)/g, /new URL\('([^']+)', import\.meta\.url\)/g];

function importsOf(file) {
  const specs = SPECIFIERS.flatMap((re) => [...sources.get(file).matchAll(re)].map((m) => m[1]));
  return specs
    .filter((s) => s.startsWith('.'))
    .map((s) => ({ spec: s, target: join(dirname(file), s.replace(/\?.*$/, '')).split('\\').join('/') }))
    .filter(({ target }) => !target.startsWith('..'));
}

const graph = new Map(files.map((f) => [f, importsOf(f).map((i) => i.target).filter((t) => t.endsWith('.js'))]));

const folderOf = (file) => (file.includes('/') ? file.slice(0, file.lastIndexOf('/')) : '.');

// A cycle of `edges` (node → nodes) as [a, b, ..., a], or null.
function findCycle(edges) {
  const state = new Map();
  const path = [];
  const visit = (node) => {
    state.set(node, 'open');
    path.push(node);
    for (const next of edges.get(node) ?? []) {
      if (state.get(next) === 'open') return [...path.slice(path.indexOf(next)), next];
      if (!state.has(next)) {
        const found = visit(next);
        if (found) return found;
      }
    }
    path.pop();
    state.set(node, 'done');
    return null;
  };
  for (const node of edges.keys()) {
    if (state.has(node)) continue;
    const found = visit(node);
    if (found) return found;
  }
  return null;
}

test('every relative import in www/src names a file that is there', () => {
  for (const file of files) {
    for (const { spec, target } of importsOf(file)) {
      assert.ok(existsSync(join(SRC, target)), `${file} imports ${spec}, which is not there`);
    }
  }
});

test('no module of www/src imports itself back, directly or through others', () => {
  const cycle = findCycle(graph);
  assert.equal(cycle, null, `import cycle: ${cycle?.join(' → ')}`);
});

test('no folder of www/src imports from a folder that imports from it', () => {
  const folders = new Map();
  for (const [file, targets] of graph) {
    const from = folderOf(file);
    if (!folders.has(from)) folders.set(from, new Set());
    for (const target of targets) if (folderOf(target) !== from) folders.get(from).add(folderOf(target));
  }
  const cycle = findCycle(folders);
  assert.equal(cycle, null, `folders that import each other: ${cycle?.join(' → ')}`);
});

test('no two files of www/src share a base name', () => {
  const seen = new Map();
  for (const file of files) {
    const name = basename(file);
    assert.ok(!seen.has(name), `${file} and ${seen.get(name)}`);
    seen.set(name, file);
  }
});

test(`no file of www/src is over ${MAX_LINES} lines, no custom element's over ${MAX_ELEMENT_LINES}`, () => {
  for (const [file, text] of sources) {
    const lines = text.split('\n').length - (text.endsWith('\n') ? 1 : 0);
    const element = /\bextends HTMLElement\b|customElements\.define\(/.test(text);
    const limit = element ? MAX_ELEMENT_LINES : MAX_LINES;
    assert.ok(lines <= limit, `${file}: ${lines} lines, more than ${limit}`);
  }
});
