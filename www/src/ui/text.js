// Writing readouts that change every frame.

export function setMeter(meter, bar, text, p) {
  const shown = p.toFixed(2);
  if (text.textContent === shown) return;
  bar.style.transform = `scaleX(${shown})`;
  meter.setAttribute('aria-valuenow', shown);
  // The template's "not known yet" stands until the first value.
  meter.removeAttribute('aria-valuetext');
  text.textContent = shown;
}

// Text that changes every frame is only written when it differs, so an
// unchanged readout costs no style or layout work. A readout this figure
// does not show (el undefined) is skipped.
export function setText(el, text) {
  if (el && el.textContent !== text) el.textContent = text;
}

