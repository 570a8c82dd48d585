// embed.html: one <a2c-playground> filling the frame, configured by the page's
// URL parameters exactly as the element is by its attributes, for platforms
// that only allow iframes: embed.html?preset=seed&seed=3&controls=minimal.

import './element.js';

const el = document.createElement('a2c-playground');
const unusable = [];
for (const [name, value] of new URLSearchParams(location.search)) {
  // setAttribute refuses names no attribute can have ("1x", "a b").
  try {
    el.setAttribute(name, value);
  } catch {
    unusable.push(name);
  }
}
(document.querySelector('main') ?? document.body).append(el);
for (const name of unusable) {
  el.dispatchEvent(new CustomEvent('a2c-error', { detail: `URL parameter "${name}" is not a setting of this figure`, bubbles: true }));
}
