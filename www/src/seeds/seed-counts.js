// How many seeds "Run N seeds" trains (the `seeds` attribute), and the env
// steps each trains: each returns {value} or {error} naming what it reads.
export const MAX_SEEDS = 16;
export const SEED_BUDGET = { min: 1000, max: 10_000_000, initial: 50_000 };

export function parseSeedCount(text) {
  return wholeNumber(text, 1, MAX_SEEDS, 'seeds: expected how many seeds to run');
}

export function parseSeedBudget(text) {
  return wholeNumber(text, SEED_BUDGET.min, SEED_BUDGET.max, 'env steps per seed: expected how many each seed trains');
}

function wholeNumber(text, min, max, what) {
  const trimmed = String(text).trim().replaceAll(',', '');
  const value = /^\d+$/.test(trimmed) ? Number(trimmed) : NaN;
  if (value >= min && value <= max) return { value };
  return { error: `${what}, a whole number from ${min.toLocaleString('en-US')} to ${max.toLocaleString('en-US')}, got "${text}"` };
}
