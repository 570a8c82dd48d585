import { test } from 'node:test';
import assert from 'node:assert/strict';
import { normalizeField, normalizeNote } from '../src/worker/catalog.js';

test('field types spelled as JSON Schema map to the four short names', () => {
  assert.equal(normalizeField({ name: 'n_envs', type: 'integer' }).type, 'int');
  assert.equal(normalizeField({ name: 'lr', type: 'number' }).type, 'float');
  assert.equal(normalizeField({ name: 'x', type: 'boolean' }).type, 'bool');
  assert.equal(normalizeField({ name: 'optimizer', type: 'string', choices: ['adam'] }).type, 'choice');
  assert.equal(normalizeField({ name: 'lr', type: 'float' }).type, 'float');
  assert.throws(() => normalizeField({ name: 'label', type: 'string' }), /label.*choices/);
});

test("a nested lesson: only the failure preset offers its remedy", () => {
  const lesson = { symptom: 's', cause: 'c', remedy: 'r', remedy_shows: 'shows', failure_preset: 'critic-too-slow', remedy_preset: 'critic-too-slow-fixed' };
  const failure = normalizeNote({ name: 'critic-too-slow', title: 'Critic too slow', summary: 'sum', lesson });
  assert.equal(failure.remedy_preset, 'critic-too-slow-fixed');
  assert.equal(failure.symptom, 's');
  assert.equal(failure.summary, 'sum');
  const remedy = normalizeNote({ name: 'critic-too-slow-fixed', title: 'Remedied', summary: 'sum', lesson });
  assert.equal(remedy.remedy_preset, null);
  assert.equal(remedy.cause, 'c');
  assert.equal(remedy.symptom, 'shows', "the remedy's note says what the remedy shows");
  assert.equal(failure.failure_preset, 'critic-too-slow');
  assert.equal(remedy.failure_preset, 'critic-too-slow', 'both notes name the preset that shows the failure');
});

test('a general preset has a title and maybe a summary, no failure text', () => {
  assert.deepEqual(normalizeNote({ name: 'fast', title: 'Fast', summary: '', lesson: null }),
    { name: 'fast', title: 'Fast', summary: null, symptom: null, cause: null, remedy: null, failure_preset: null, remedy_preset: null });
});
