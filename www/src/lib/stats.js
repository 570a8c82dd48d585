// Small statistics the page shows next to its charts.

// 1 - Var(G - V) / Var(G): 1 for a perfect critic, 0 for one no better than
// the mean return, negative for a worse one; NaN when G does not vary.
// `pick(i)` chooses which of the n points count.
export function explainedVariance(returns, values, n = returns.length, pick = () => true) {
  let count = 0, sumG = 0, sumD = 0;
  for (let i = 0; i < n; i++) {
    if (!pick(i)) continue;
    count += 1;
    sumG += returns[i];
    sumD += returns[i] - values[i];
  }
  if (count < 2) return NaN;
  const meanG = sumG / count, meanD = sumD / count;
  let varG = 0, varD = 0;
  for (let i = 0; i < n; i++) {
    if (!pick(i)) continue;
    varG += (returns[i] - meanG) ** 2;
    varD += (returns[i] - values[i] - meanD) ** 2;
  }
  return varG === 0 ? NaN : 1 - varD / varG;
}

// Mean of the last `window` values pushed: the 100-episode mean reward line.
export class RollingMean {
  constructor(window) {
    this.buf = new Float64Array(window);
    this.clear();
  }

  clear() {
    this.count = 0;
    this.sum = 0;
    this.buf.fill(0);
  }

  push(v) {
    const slot = this.count % this.buf.length;
    this.sum += v - this.buf[slot];
    this.buf[slot] = v;
    this.count += 1;
    return this.mean();
  }

  mean() {
    const n = Math.min(this.count, this.buf.length);
    return n === 0 ? NaN : this.sum / n;
  }
}
