// Small statistics the page shows next to its charts.

// 1 - Var(G - V) / Var(G): 1 for a perfect critic, 0 for one no better than
// the mean return, negative for a worse one; NaN when G does not vary.
export function explainedVariance(returns, values) {
  const n = returns.length;
  if (n < 2) return NaN;
  let sumG = 0, sumD = 0;
  for (let i = 0; i < n; i++) {
    sumG += returns[i];
    sumD += returns[i] - values[i];
  }
  const meanG = sumG / n, meanD = sumD / n;
  let varG = 0, varD = 0;
  for (let i = 0; i < n; i++) {
    varG += (returns[i] - meanG) ** 2;
    varD += (returns[i] - values[i] - meanD) ** 2;
  }
  return varG === 0 ? NaN : 1 - varD / varG;
}
