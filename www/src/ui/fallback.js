// A part of the figure that cannot work in this browser (the chart library,
// a canvas): one line where it would be, and the rest carries on.

// el: the part's canvas, which the line replaces, or its slot, which the line fills.
export function showFallback(el, what, error) {
  const line = document.createElement('p');
  line.className = 'fallback';
  line.setAttribute('role', 'note');
  line.textContent = `${what} cannot be shown in this browser (${error?.message ?? error}); training goes on.`;
  if (el instanceof HTMLCanvasElement) el.replaceWith(line);
  else el.replaceChildren(line);
}
