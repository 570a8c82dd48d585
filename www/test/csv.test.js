import { test } from 'node:test';
import assert from 'node:assert/strict';
import { MetricsLog } from '../src/lib/csv.js';

const metrics = (u) => ({ entropy: 0.5, updates: u, global_step: 40 * u, mean_reward: u === 1 ? null : 20, layer_grad_norms: { 'shared.0': 1.5, actor_head: 0.25 } });

test('the CSV header is the metric names, one row per update, null as an empty cell', () => {
  const log = new MetricsLog();
  log.push(metrics(1));
  log.push(metrics(2));
  assert.equal(log.toCsv(), [
    'updates,global_step,entropy,mean_reward,layer_grad_norms.shared.0,layer_grad_norms.actor_head',
    '1,40,0.5,,1.5,0.25',
    '2,80,0.5,20,1.5,0.25',
    '',
  ].join('\n'));
});

test('a long run keeps evenly spaced exact rows in bounded memory', () => {
  const log = new MetricsLog(8);
  for (let u = 0; u < 100; u++) log.push({ updates: u, loss: u / 7 });
  assert.ok(log.length < 8, `${log.length} rows`);
  const rows = log.toCsv().trim().split('\n').slice(1).map((line) => line.split(',').map(Number));
  const gaps = new Set(rows.slice(1).map((r, i) => r[0] - rows[i][0]));
  assert.equal(gaps.size, 1, `spacing ${[...gaps]}`);
  assert.equal(rows[0][0], 0);
  for (const [u, loss] of rows) assert.equal(loss, u / 7);
});

test('a name with a comma or quote is quoted', () => {
  const log = new MetricsLog();
  log.push({ updates: 1, layer_grad_norms: { 'a,"b"': 1 } });
  assert.equal(log.toCsv().split('\n')[0], 'updates,"layer_grad_norms.a,""b"""');
  assert.equal(new MetricsLog().toCsv(), '');
  assert.throws(() => new MetricsLog(3), /capacity must be an even integer/);
});
