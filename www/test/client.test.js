import { test } from 'node:test';
import assert from 'node:assert/strict';
import { WorkerClient } from '../src/run/client.js';

// A stand-in for the module worker: records what is posted, and lets the
// test answer as the worker would.
class FakeWorker {
  constructor() {
    this.posted = [];
    FakeWorker.last = this;
  }
  postMessage(message) { this.posted.push(message); }
  terminate() { this.terminated = true; }
  send(message) { this.onmessage({ data: message }); }
}
globalThis.Worker = FakeWorker;

function client() {
  const pushes = [];
  const c = new WorkerClient((m) => pushes.push(m));
  c.start();
  return { c, pushes, worker: FakeWorker.last };
}

test('a request is a promise its reply resolves or rejects', async () => {
  const { c, worker } = client();
  const seed = c.request('randomSeed');
  const csv = c.request('metricsCsv');
  const [first, second] = worker.posted;
  assert.deepEqual(first, { type: 'call', id: first.id, method: 'randomSeed', arg: undefined });
  worker.send({ type: 'reply', id: second.id, ok: false, message: 'metricsCsv: there is no run yet' });
  worker.send({ type: 'reply', id: first.id, ok: true, value: 42 });
  assert.equal(await seed, 42);
  await assert.rejects(csv, /^Error: metricsCsv: there is no run yet$/);
});

test('notices are posted as they are, pushes reach onPush', () => {
  const { c, pushes, worker } = client();
  c.notice('poke', { direction: -1 });
  assert.deepEqual(worker.posted, [{ type: 'poke', direction: -1 }]);
  worker.send({ type: 'running', running: true });
  worker.send({ type: 'nonsense' });
  assert.deepEqual(pushes, [{ type: 'running', running: true }, { type: 'error', message: 'Unexpected message from the worker: nonsense' }]);
});

test('a name the protocol does not have is a mistake in the page', () => {
  const { c } = client();
  assert.throws(() => c.request('learn'), /unknown request "learn"/);
  assert.throws(() => c.notice('reset'), /unknown notice "reset"/);
});

test('stopping rejects what is still waiting, and what is asked later', async () => {
  const { c, worker } = client();
  const waiting = c.request('exportRun');
  c.stop('the element was removed from the page');
  assert.equal(worker.terminated, true);
  await assert.rejects(waiting, /a2c-playground: the element was removed from the page/);
  await assert.rejects(c.request('exportRun'), /exportRun: the trainer is not running \(the element was removed from the page\)/);
});

test('a worker that fails after loading is ended, and the failure is a crash, not a failed load', async () => {
  const { c, pushes, worker } = client();
  worker.send({ type: 'loaded' });
  const waiting = c.request('exportRun');
  worker.onerror({ message: 'Uncaught Error: boom', preventDefault() {} });
  assert.equal(worker.terminated, true);
  assert.deepEqual(pushes.at(-1), { type: 'error', message: 'The training worker stopped: Uncaught Error: boom' });
  await assert.rejects(waiting, /a2c-playground: The training worker stopped/);
});
