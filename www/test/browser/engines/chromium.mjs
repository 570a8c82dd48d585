// Chromium through playwright-core (the same launch as the Chromium-only tests).

import { launch as launchChromium } from '../browser.mjs';
import { pageSession } from './page.mjs';

export async function launch({ width, height }) {
  const browser = await launchChromium({ width, height });
  return pageSession({
    newPage: () => browser.context.newPage(),
    setViewport: (page, w, h) => page.setViewportSize({ width: w, height: h }),
    close: () => browser.close(),
  });
}
