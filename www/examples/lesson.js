// The lesson's captions quote their figures' settings: each <span
// data-field="name"> in a figure's caption shows that field of the run the
// figure trains (its <a2c-playground>, or the <a2c-run> it holds), so a
// caption stays true when a preset changes.

for (const figure of document.querySelectorAll('figure')) {
  const el = figure.querySelector('a2c-playground, a2c-run');
  if (!el) continue;
  const caption = figure.querySelector('figcaption');
  const fill = (config) => {
    for (const slot of caption.querySelectorAll('[data-field]')) slot.textContent = quoted(config[slot.dataset.field]);
  };
  el.addEventListener('a2c-run', (e) => fill(e.detail));
  if (el.config) fill(el.config);
}

// 200000 → "200,000", 0.015 → "0.015", "tanh" → "tanh".
function quoted(value) {
  if (typeof value !== 'number') return String(value);
  return Number.isInteger(value) && Math.abs(value) >= 10_000 ? value.toLocaleString('en-US') : String(value);
}
