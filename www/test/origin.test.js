import { test } from 'node:test';
import assert from 'node:assert/strict';
import { originProblem } from '../src/run/origin.js';
import { checkWasmSupport } from '../src/worker/wasm-support.js';

test('a page from disk or with an opaque origin is told to use the single file', () => {
  assert.equal(originProblem({ origin: 'https://course.example', protocol: 'https:' }), null);
  assert.match(originProblem({ origin: 'null', protocol: 'file:' }), /file:\/\/.*a2c-playground\.html/);
  assert.match(originProblem({ origin: 'null', protocol: 'https:' }), /opaque origin.*allow-same-origin.*a2c-playground\.html/);
});

test('missing WebAssembly or SIMD is named', () => {
  assert.doesNotThrow(() => checkWasmSupport());
  assert.throws(() => checkWasmSupport(null), /does not run WebAssembly/);
  assert.throws(() => checkWasmSupport({ validate: () => false }), /no SIMD/);
});
