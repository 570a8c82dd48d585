import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { TARGET, metricFieldsModule } from '../scripts/metric-fields.mjs';
import { METRIC_COLUMNS } from '../src/worker/protocol.js';
import { CHARTS } from '../src/charts/chart-specs.js';
import { METRIC_FIELDS } from '../src/worker/metric-fields.js';

test("the page's metric rows are the learner's (make metric-fields writes them)", () => {
  assert.equal(readFileSync(TARGET, 'utf8'), metricFieldsModule());
});

test('every metric a row puts on a chart is a chart column and drawn on that chart', () => {
  const charted = METRIC_FIELDS.filter((f) => f.chart !== null);
  assert.deepEqual(METRIC_COLUMNS, [...charted.map((f) => f.name), 'sps']);
  for (const f of charted) {
    const chart = CHARTS.find((c) => c.id === f.chart);
    assert.ok(chart, `${f.name}'s chart ${f.chart} exists`);
    assert.ok(chart.series.some((s) => s.col === f.name), `${f.chart} draws ${f.name}`);
  }
});
