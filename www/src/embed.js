// embed.html: a figure filling the frame, configured by the page's URL
// parameters exactly as an element is by its attributes, for platforms that
// only allow iframes. Without `show`, the whole playground:
// embed.html?preset=seed&seed=3&controls=minimal. With `show`, a comma list
// of views, one <a2c-run> of the other parameters and a figure of each
// view, side by side: embed.html?preset=seed&seed=3&controls=minimal&show=cartpole,reward.
// A page put in an iframe's srcdoc (a notebook's) has no address of its own to
// carry parameters, so there they are the frame's name, written the same way:
// <iframe srcdoc="…" name="preset=seed&show=cartpole,reward">.

import './element.js';

const params = [...new URLSearchParams(location.href === 'about:srcdoc' ? window.name : location.search)];
const views = params.find(([name]) => name === 'show')?.[1];
const host = document.querySelector('main') ?? document.body;
const unusable = [];

// setAttribute refuses names no attribute can have ("1x", "a b").
function configure(el, pairs) {
  for (const [name, value] of pairs) {
    try {
      el.setAttribute(name, value);
    } catch {
      unusable.push(name);
    }
  }
}

let el;
if (views === undefined) {
  el = document.createElement('a2c-playground');
  configure(el, params);
  host.append(el);
} else {
  el = document.createElement('a2c-run');
  el.id = 'run';
  configure(el, params.filter(([name]) => name !== 'show'));
  const figures = document.createElement('div');
  figures.className = 'figures';
  const controls = el.getAttribute('controls');
  for (const view of views.split(',').map((v) => v.trim()).filter(Boolean)) {
    const figure = document.createElement('a2c-figure');
    figure.setAttribute('run', 'run');
    figure.setAttribute('show', view);
    if (controls) figure.setAttribute('controls', controls);
    figures.append(figure);
  }
  host.append(el, figures);
}
for (const name of new Set(unusable)) {
  el.dispatchEvent(new CustomEvent('a2c-error', { detail: `URL parameter "${name}" is not a setting of this figure`, bubbles: true }));
}
