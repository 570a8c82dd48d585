// The README's two pictures, from the built site (www/dist) in headless
// Chromium: the playground mid-training and the example lesson, as JPEG
// (Chromium's own encoder, so no image tool is needed) small enough for a
// README. `make pictures` writes them into docs/; the browser tests write
// them into www/test-results/.
//
//   node test/browser/pictures.mjs [outDir]

import { mkdir, stat } from 'node:fs/promises';
import { fileURLToPath } from 'node:url';
import { join, resolve } from 'node:path';
import { serve } from './serve.mjs';
import { launch, openPage, until } from './browser.mjs';

export const PICTURES = ['playground.jpg', 'lesson.jpg'];
// JPEG quality: text stays sharp, each picture well under 150 KB.
const QUALITY = 70;
const WIDTH = 1200;

// Resolves to [{file, bytes}].
export async function takePictures(outDir) {
  await mkdir(outDir, { recursive: true });
  const server = await serve();
  const browser = await launch({ width: WIDTH, height: 1000 });
  try {
    const shots = [];
    const shoot = async (page, name, clip) => {
      const file = join(outDir, name);
      await page.screenshot({ path: file, type: 'jpeg', quality: QUALITY, clip });
      shots.push({ file, bytes: (await stat(file)).size });
    };
    // The playground some tens of thousands of env steps into a run.
    const { page } = await openPage(browser.context, server.url);
    await until(page, (s) => s.config !== null, 20_000, 'expected the playground to load');
    await page.locator('a2c-playground button[data-ref="train"]').click();
    await until(page, (s) => s.metrics?.global_step >= 40_000 && s.scatterPoints > 0, 60_000, 'expected training to be under way');
    await page.waitForTimeout(400);
    await shoot(page, PICTURES[0], { x: 0, y: 0, width: WIDTH, height: 900 });
    await page.close();
    // The lesson's first paragraphs and its first figure, training: the
    // tutorial's run, read from that figure's cart.
    const lesson = (await openPage(browser.context, `${server.url}examples/lesson.html`)).page;
    await until(lesson, (s) => s?.metrics?.global_step >= 20_000, 60_000, 'expected the lesson\'s first run to train', 'a2c-figure[run="tutorial"]');
    await lesson.waitForTimeout(400);
    await shoot(lesson, PICTURES[1], { x: 0, y: 0, width: WIDTH, height: 1000 });
    await lesson.close();
    return shots;
  } finally {
    await browser.close();
    await server.close();
  }
}

if (process.argv[1] === fileURLToPath(import.meta.url)) {
  for (const { file, bytes } of await takePictures(resolve(process.argv[2] ?? fileURLToPath(new URL('../../test-results/', import.meta.url))))) {
    console.log(`  ${file}: ${Math.round(bytes / 1024)} KB`);
  }
}
