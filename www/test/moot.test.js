// The form greys out the settings that the chosen advantage makes moot.
import test from 'node:test';
import assert from 'node:assert/strict';
import { mootFields } from '../src/lib/moot.js';

test('the mc modes make n_steps and gae_lambda moot, gae none', () => {
  assert.deepEqual([...mootFields({ advantage: 'gae', n_steps: 5 }).keys()], []);
  for (const advantage of ['mc', 'mc_baseline']) {
    const moot = mootFields({ advantage });
    assert.deepEqual([...moot.keys()], ['n_steps', 'gae_lambda']);
    assert.match(moot.get('n_steps'), new RegExp(`advantage "${advantage}" learns from one whole episode per env`));
  }
});
