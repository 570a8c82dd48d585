// The form greys out the settings that the chosen advantage makes moot, as
// the learner's configFields() says.
import test from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { mootFields } from '../src/settings/moot.js';
import { initSync, configFields } from '../pkg/a2c_playground.js';

initSync({ module: readFileSync(new URL('../pkg/a2c_playground_bg.wasm', import.meta.url)) });
const fields = configFields();

test('the mc modes make n_steps and gae_lambda moot, gae none', () => {
  assert.deepEqual([...mootFields({ advantage: 'gae', n_steps: 5 }, fields).keys()], []);
  for (const advantage of ['mc', 'mc_baseline']) {
    const moot = mootFields({ advantage }, fields);
    assert.deepEqual([...moot.keys()], ['n_steps', 'gae_lambda']);
    assert.match(moot.get('n_steps'), new RegExp(`advantage "${advantage}" learns from one whole episode per env`));
  }
});
