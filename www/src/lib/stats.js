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
