// The lesson's captions quote their figures' settings: each <span
// data-field="name"> in a figure's caption shows that field of the run the
// figure shows (the <a2c-run>, <a2c-playground> or runless <a2c-figure> it
// holds, else the run its first <a2c-figure run="…"> names), so a caption
// stays true when a preset changes.

for (const figure of document.querySelectorAll('figure')) {
  const slots = figure.querySelectorAll('figcaption [data-field]');
  const el = slots.length > 0 ? runOf(figure) : null;
  if (!el) continue;
  const fill = (config) => {
    for (const slot of slots) slot.textContent = quoted(config[slot.dataset.field]);
  };
  el.addEventListener('a2c-run', (e) => fill(e.detail));
  if (el.config) fill(el.config);
}

function runOf(figure) {
  const own = figure.querySelector('a2c-run, a2c-playground, a2c-figure:not([run])');
  if (own) return own;
  const id = figure.querySelector('a2c-figure[run]')?.getAttribute('run');
  return id ? document.getElementById(id) : null;
}

// 200000 → "200,000", 0.015 → "0.015", "tanh" → "tanh".
function quoted(value) {
  if (typeof value !== 'number') return String(value);
  return Number.isInteger(value) && Math.abs(value) >= 10_000 ? value.toLocaleString('en-US') : String(value);
}
