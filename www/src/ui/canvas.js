// Canvas sizing shared by the hand-drawn views.

// Each canvas's CSS size, kept by a ResizeObserver: reading clientWidth in
// a frame after the page's text changed would force a layout there and then,
// and the cart is drawn every frame.
const sizes = new WeakMap();
const observer = typeof ResizeObserver === 'function'
  ? new ResizeObserver((entries) => {
    for (const entry of entries) sizes.set(entry.target, { width: entry.contentRect.width, height: entry.contentRect.height });
  })
  : null;

function sizeOf(canvas) {
  let size = sizes.get(canvas);
  if (!size) {
    size = { width: canvas.clientWidth, height: canvas.clientHeight };
    if (observer) {
      sizes.set(canvas, size);
      observer.observe(canvas);
    }
  }
  return size;
}

// What a canvas's picture depends on besides its contents: its CSS size and
// the device's pixel ratio, as one string.
export function sizeKey(canvas) {
  const { width, height } = sizeOf(canvas);
  return `${width}x${height}@${globalThis.devicePixelRatio || 1}`;
}

// Matches the canvas's backing store to its CSS size at the device's pixel
// ratio and returns a context that draws in CSS pixels.
export function fitCanvas(canvas, ctx) {
  const dpr = globalThis.devicePixelRatio || 1;
  const { width, height } = sizeOf(canvas);
  if (canvas.width !== Math.round(width * dpr) || canvas.height !== Math.round(height * dpr)) {
    canvas.width = Math.round(width * dpr);
    canvas.height = Math.round(height * dpr);
  }
  ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  ctx.clearRect(0, 0, width, height);
  return { width, height };
}
