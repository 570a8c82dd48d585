// Firefox ESR through puppeteer-core over WebDriver BiDi: Debian's
// /usr/bin/firefox-esr (never a downloaded browser), a fresh profile each time.

import puppeteer from 'puppeteer-core';
import { pageSession } from './page.mjs';

export const FIREFOX = process.env.FIREFOX ?? '/usr/bin/firefox-esr';

export async function launch({ width, height }) {
  const browser = await puppeteer.launch({
    browser: 'firefox',
    executablePath: FIREFOX,
    headless: true,
    defaultViewport: { width, height },
    // Nothing that talks to the network on its own.
    extraPrefsFirefox: {
      'app.update.enabled': false,
      'browser.safebrowsing.malware.enabled': false,
      'browser.safebrowsing.phishing.enabled': false,
      'datareporting.policy.dataSubmissionEnabled': false,
      'network.captive-portal-service.enabled': false,
    },
  });
  return pageSession({
    newPage: () => browser.newPage(),
    setViewport: (page, w, h) => page.setViewport({ width: w, height: h }),
    close: () => browser.close(),
  });
}
