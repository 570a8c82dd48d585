// The tutorial's opening argument, checked on the seeds just run: the
// policy gradient's variance, pg_variance, is largest for REINFORCE,
// smaller with a baseline and smaller again with A2C. Whether these seeds
// bear it out is read here, not assumed, so the page says so when they do not.

import { quantile } from './seed-stats.js';
import { andList, formatNumber } from '../ui/format.js';

// The advantage whose variance the others are held against: REINFORCE's.
const REINFORCE = 'mc';
// The preset whose settings show the argument (bench/reinforce.md measures it).
export const VARIANCE_PRESET = 'reinforce';

const median = (values) => (values.length === 0 ? null : quantile([...values].sort((a, b) => a - b), 0.5));

// sets: [{label, settings, runs: [{variance}]}], variance a seed's
// StepCurve of pg_variance readings. Null unless REINFORCE is compared with
// another advantage and every seed has a reading; else {medians (a set's:
// the median over its seeds of each seed's median reading), holds (every
// other set's below REINFORCE's), text}.
export function varianceLesson(sets) {
  const advantage = (set) => set.settings.advantage ?? 'gae';
  const base = sets.findIndex((set) => advantage(set) === REINFORCE);
  if (base < 0 || sets.length < 2) return null;
  const perSeed = sets.map((set) => set.runs.map((run) => median(run.variance.means.map(([, v]) => v))));
  if (perSeed.flat().some((m) => m === null)) return null;
  const medians = perSeed.map(median);
  const above = sets.filter((set, i) => i !== base && !(medians[i] < medians[base])).map((set) => set.label);
  const readings = sets.map((set, i) => `${set.label} ${formatNumber(medians[i])}`).join(', ');
  const measured = `pg_variance, the spread of the policy gradient over four parts of each batch (the median over seeds of each seed's median reading): ${readings}.`;
  const holds = above.length === 0;
  const text = holds
    ? `${measured} Each is below REINFORCE's, as the tutorial argues: a baseline, and then a critic, take variance out of the gradient.`
    : `${measured} Here ${andList(above)} ${above.length === 1 ? 'is' : 'are'} not below REINFORCE's: these seeds and settings do not bear the tutorial's argument out.`;
  return { medians, holds, text };
}
