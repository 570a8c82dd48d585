// Env 0's cart and pole, drawn from its true state at true proportions.

import { fitCanvas, sizeKey } from '../ui/canvas.js';

// CartPole-v1's track ends at x = ±2.4 m and its pole is 2 × 0.5 m long. The
// cart (0.4 × 0.24 m), the pole's width (0.08 m) and the axle offset are
// Gymnasium's renderer's 50 × 30 px, 10 px and height/4 at its 125 px per m.
export const X_THRESHOLD = 2.4;
export const POLE_LENGTH = 1.0;
const CART_W = 0.4;
const CART_H = 0.24;
const POLE_W = 0.08;
const AXLE_OFFSET = CART_H / 4;
// World width and height shown: the track plus room for a cart at its end.
const VIEW_W = 2 * X_THRESHOLD + CART_W + 0.3;
const VIEW_H = POLE_LENGTH + CART_H + 0.35;

// Where everything goes on a width × height canvas (y down) for cart position
// x and pole angle theta. Positive theta leans the pole to the right
// (clockwise), as Gymnasium draws it; the tip is at axle + L·(sin θ, −cos θ).
export function cartPoleGeometry(x, theta, width, height) {
  const scale = Math.min(width / VIEW_W, height / VIEW_H);
  const trackY = height - 0.22 * scale;
  const cx = width / 2 + x * scale;
  const axle = { x: cx, y: trackY - AXLE_OFFSET * scale };
  return {
    scale,
    trackY,
    trackLeft: width / 2 - X_THRESHOLD * scale,
    trackRight: width / 2 + X_THRESHOLD * scale,
    cart: { x: cx - (CART_W / 2) * scale, y: trackY - (CART_H / 2) * scale, w: CART_W * scale, h: CART_H * scale },
    axle,
    tip: { x: axle.x + POLE_LENGTH * scale * Math.sin(theta), y: axle.y - POLE_LENGTH * scale * Math.cos(theta) },
    poleWidth: POLE_W * scale,
  };
}

export class CartPoleView {
  constructor(canvas) {
    this.canvas = canvas;
    this.ctx = canvas.getContext('2d');
    this.last = null;
  }

  // Draws state (x, theta) and returns the geometry it drew, in CSS pixels.
  // The cart is asked for every frame; a paused run's stays as it was, and
  // drawing the same picture again would keep the page busy for nothing.
  draw(x, theta, colors) {
    const { canvas, ctx, last } = this;
    const size = sizeKey(canvas);
    if (last && last.x === x && last.theta === theta && last.colors === colors && last.size === size) return last.geometry;
    const { width, height } = fitCanvas(canvas, ctx);
    const g = cartPoleGeometry(x, theta, width, height);

    ctx.drawImage(this.trackLayer(g, width, height, colors), 0, 0, width, height);

    ctx.fillStyle = colors.fg;
    ctx.fillRect(g.cart.x, g.cart.y, g.cart.w, g.cart.h);

    ctx.strokeStyle = colors.pole;
    ctx.lineWidth = g.poleWidth;
    ctx.lineCap = 'butt';
    ctx.beginPath();
    ctx.moveTo(g.axle.x, g.axle.y);
    ctx.lineTo(g.tip.x, g.tip.y);
    ctx.stroke();

    ctx.fillStyle = colors.accent;
    ctx.beginPath();
    ctx.arc(g.axle.x, g.axle.y, g.poleWidth / 2, 0, 2 * Math.PI);
    ctx.fill();

    this.last = { x, theta, colors, size, geometry: g };
    return g;
  }

  // The track and its labels, the same every frame, drawn once per size and
  // colours off the page: text drawn on the page's canvas makes the browser
  // bring the page's style and layout up to date first, every frame.
  trackLayer(g, width, height, colors) {
    const dpr = globalThis.devicePixelRatio || 1;
    const key = `${width}x${height}@${dpr} ${colors.muted}`;
    if (this.track?.key === key) return this.track.layer;
    const [w, h] = [Math.round(width * dpr), Math.round(height * dpr)];
    const layer = typeof OffscreenCanvas === 'function' ? new OffscreenCanvas(w, h) : Object.assign(document.createElement('canvas'), { width: w, height: h });
    const ctx = layer.getContext('2d');
    ctx.scale(dpr, dpr);
    ctx.strokeStyle = colors.muted;
    ctx.lineWidth = 1;
    ctx.beginPath();
    ctx.moveTo(g.trackLeft, g.trackY);
    ctx.lineTo(g.trackRight, g.trackY);
    for (const end of [g.trackLeft, g.trackRight]) {
      ctx.moveTo(end, g.trackY - 0.12 * g.scale);
      ctx.lineTo(end, g.trackY + 0.12 * g.scale);
    }
    ctx.stroke();
    ctx.fillStyle = colors.muted;
    ctx.font = '11px system-ui, sans-serif';
    // Under the track, inside the ticks, so no tick crosses them.
    ctx.textBaseline = 'top';
    ctx.textAlign = 'left';
    ctx.fillText('−2.4 m', g.trackLeft + 4, g.trackY + 2);
    ctx.textAlign = 'right';
    ctx.fillText('+2.4 m', g.trackRight - 4, g.trackY + 2);
    this.track = { key, layer };
    return layer;
  }
}
