// The README's pictures can be made from the built site, and are small
// enough to commit (make pictures writes them into docs/).

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { fileURLToPath } from 'node:url';
import { takePictures, PICTURES } from './pictures.mjs';

const MAX_BYTES = 150 * 1024;

test('the playground mid-training and the lesson, as pictures under 150 KB', { timeout: 180_000 }, async (t) => {
  const shots = await takePictures(fileURLToPath(new URL('../../test-results/', import.meta.url)));
  assert.deepEqual(shots.map((s) => s.file.split('/').pop()), PICTURES);
  for (const { file, bytes } of shots) {
    t.diagnostic(`${file}: ${Math.round(bytes / 1024)} KB`);
    // A blank page compresses to a few KB; a page with charts and text does not.
    assert.ok(bytes > 20 * 1024 && bytes <= MAX_BYTES, `${file} is ${bytes} bytes`);
  }
});
