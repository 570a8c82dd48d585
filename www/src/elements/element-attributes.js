// The attributes of <a2c-playground>, <a2c-run> and <a2c-figure> besides
// the config fields (which each takes by their own names), each with the
// values it accepts and what it does: the package's type declarations
// document them from these tables, and the course snippets in the READMEs
// are checked against them.

import { CHARTS, PANELS, CONTROLS } from './layout.js';
import { MAX_SEEDS } from '../seeds/seed-counts.js';
import { VIEW_NAMES } from '../figure/views.js';
import { SPEEDS } from '../worker/protocol.js';
import { COMPARISONS } from '../compare/comparisons.js';

// values: the words accepted (a comma list of them where `list`), or null for
// free text; flag: present or absent.
export const ELEMENT_ATTRIBUTES = [
  { name: 'preset', values: null, doc: 'The named settings the config-field attributes override (default "fast"); one of the presets, e.g. "seed" (the tutorial\'s), "sb3", "entropy-collapse".' },
  { name: 'seed', values: null, doc: 'An integer: the same seed and settings give the same run on every machine.' },
  { name: 'speed', values: Object.keys(SPEEDS), doc: 'Env steps shown per second: "1" is real time, "max" (default) trains flat out.' },
  { name: 'autoplay', flag: true, doc: 'Present: start training as soon as the figure has loaded.' },
  { name: 'controls', values: CONTROLS, doc: '"full" (default), "minimal" (Train/Pause and Reset, nothing else) or "none".' },
  { name: 'charts', values: CHARTS, list: true, doc: 'Comma list of the views to show (default: all).' },
  { name: 'hide', values: null, list: true, doc: `Comma list of config fields or panels to leave out; panels: ${PANELS.join(', ')}.` },
  { name: 'compare', values: null, doc: `The comparison: ${COMPARISONS.map((c) => `"${c.name}" (${c.menu})`).join(', ')}, or a number of A3C workers (as "a3c", with that many). A3C trains beside this run at equal env steps; every choice trains each of its settings on the same seeds in "Run N seeds" (compareSeedRuns). Absent, "none" or 0: none.` },
  { name: 'seeds', values: null, doc: `How many seeds "Run N seeds" trains, the seed and the ones after it, each in a worker of its own: 1 (default) to ${MAX_SEEDS}.` },
  { name: 'sync-hash', flag: true, doc: 'Present: keep the run\'s settings in the page\'s URL hash and start from it.' },
];

// A run's settings, which <a2c-run> and a figure with a run of its own take as <a2c-playground> does.
export const RUN_SETTINGS = ELEMENT_ATTRIBUTES.filter((a) => !['controls', 'charts', 'hide'].includes(a.name));

export const RUN_ATTRIBUTES = [
  ...RUN_SETTINGS,
  { name: 'controls', values: CONTROLS, doc: 'The run\'s own bar: "full" (Train/Pause, Step, Reset and the speed), "minimal" (Train/Pause and Reset) or "none" (default: the run draws nothing).' },
];

export const FIGURE_ATTRIBUTES = [
  { name: 'show', values: VIEW_NAMES, doc: 'The view the figure shows (read when it first connects).' },
  { name: 'run', values: null, doc: 'The id of the <a2c-run> whose run the figure shows (read when it first connects); the run\'s settings are then that element\'s, and one set on the figure is refused. Absent: the figure trains a run of its own, from its own attributes, as <a2c-run> takes them.' },
  ...RUN_SETTINGS,
  { name: 'controls', values: CONTROLS, doc: '"full" (default) or "minimal" (Train/Pause and Reset, nothing else) for the controls the view holds; "none": none.' },
];
