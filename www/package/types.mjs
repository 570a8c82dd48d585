// Writes the npm package's type declarations from what the learner itself
// reports, so they cannot drift from it: the config object from
// configFields(), the metrics object from metricNames(), the element's
// attributes from src/elements/element-attributes.js and the config fields,
// and the core API from wasm-bindgen's own declarations with its `any`s
// refined.
//
// writeTypes(pkgDir, outDir): pkgDir is wasm-pack's output (www/pkg); outDir
// gets a2c-playground.d.ts (the element) and core/a2c_playground.d.ts (the
// wasm API). build.mjs calls it.

import { readFileSync, writeFileSync, mkdirSync } from 'node:fs';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';
import { ELEMENT_ATTRIBUTES, RUN_ATTRIBUTES, FIGURE_ATTRIBUTES } from '../src/elements/element-attributes.js';
import { REFINE, SHAPES, shapeDocs, shapeKeys } from './shapes.mjs';

// The learner as loaded by writeTypes, which the writers below read.
let core, pkgDir, fields, metricNames, presets;

export async function writeTypes(pkg, outDir) {
  pkgDir = pkg;
  core = await import(pathToFileURL(join(pkgDir, 'a2c_playground.js')).href);
  core.initSync({ module: readFileSync(join(pkgDir, 'a2c_playground_bg.wasm')) });
  fields = core.configFields();
  metricNames = core.metricNames();
  presets = core.presetNames();
  mkdirSync(join(outDir, 'core'), { recursive: true });
  writeFileSync(join(outDir, 'core', 'a2c_playground.d.ts'), coreDeclarations());
  writeFileSync(join(outDir, 'a2c-playground.d.ts'), elementDeclarations());
  console.log(`  types: ${fields.length} config fields, ${metricNames.length} metrics, ${ELEMENT_ATTRIBUTES.length} element attributes`);
}

// A doc comment, indented.
function doc(text, indent = '  ') {
  const lines = text.split('\n');
  if (lines.length === 1) return `${indent}/** ${text} */\n`;
  return `${indent}/**\n${lines.map((l) => `${indent} * ${l}`.trimEnd()).join('\n')}\n${indent} */\n`;
}

const literal = (v) => JSON.stringify(v);
const union = (values) => values.map(literal).join(' | ');

function fieldType(f) {
  const base = f.type === 'boolean' ? 'boolean' : f.type === 'string' ? union(f.choices) : 'number';
  return f.nullable ? `${base} | null` : base;
}

function fieldDoc(f) {
  return `${f.doc}\nAccepts ${f.accepts}; default ${literal(f.default)}.`;
}

// --- the core API -----------------------------------------------------------

function configTypes() {
  let out = '';
  out += doc('A preset\'s name (presetNames()).', '');
  out += `export type PresetName = ${union(presets)};\n\n`;
  out += doc('A whole config, as trainer.config() and validateConfig() return it: every field of configFields().', '');
  out += 'export interface Config {\n';
  for (const f of fields) out += doc(fieldDoc(f)) + `  ${f.name}: ${fieldType(f)};\n`;
  out += '}\n\n';
  out += doc('What a Trainer (and validateConfig) takes: a preset to start from, and any fields to override it.', '');
  out += 'export type ConfigInput = Partial<Config> & {\n  /** The preset the other fields override (default "fast"). */\n  preset?: PresetName;\n};\n\n';
  out += doc('One entry of configFields(): how a config field is checked and documented.', '');
  out += 'export interface ConfigField {\n  name: keyof Config;\n  type: "integer" | "number" | "boolean" | "string";\n  default: number | boolean | string | null;\n  min?: number;\n  max?: number;\n  choices?: string[];\n  nullable: boolean;\n  accepts: string;\n  doc: string;\n}\n\n';
  return out;
}

// Docs of the metrics object's per-layer entries (objects by layer name).
const LAYER_DOCS = {
  layer_grad_norms: 'The gradient norm of each layer in the last update\'s last gradient step (with critic_updates > 1 the policy step,\nwhere the critic\'s own layers are 0), by layer name ({} before the first update).',
  value_layer_grad_norms: 'With critic_updates > 1, the gradient norm of each layer in the last update\'s last value step (the actor\'s\nown layers are 0), by layer name, in the order of layer_grad_norms; {} with one gradient step per update.',
};

function metricsTypes() {
  const trainer = new core.Trainer({ preset: 'fast', seed: 0 });
  const sample = trainer.update();
  trainer.free();
  // Besides the scalars of metricNames(), the metrics object has per-layer
  // entries; each must be an object of numbers by layer name.
  const layered = Object.keys(sample).filter((k) => !metricNames.includes(k));
  for (const key of layered) {
    const values = Object.values(sample[key] ?? {});
    if (typeof sample[key] !== 'object' || values.some((v) => typeof v !== 'number')) throw new Error(`metrics.${key} is neither in metricNames() nor an object of numbers by layer`);
  }
  let out = doc('The name of a scalar metric (metricNames()).', '');
  out += `export type MetricName = ${union(metricNames)};\n\n`;
  out += doc('The metrics of the latest update, in the learner\'s names (trainer.metrics(), the element\'s `metrics`\nand its a2c-update event). null: no value yet (e.g. mean_reward before the first episode).', '');
  out += 'export interface Metrics {\n';
  for (const name of metricNames) out += `  ${name}: number | null;\n`;
  for (const key of layered) out += doc(LAYER_DOCS[key] ?? 'A number for each layer, by layer name.') + `  ${key}: Record<string, number>;\n`;
  return `${out}}\n\n`;
}

// A live sample of each shape whose method exists, to check its keys
// against the documented ones; a shape whose method is missing from this
// build is declared as documented.
function shapeTypes() {
  const trainer = new core.Trainer({ preset: 'fast', seed: 0 });
  trainer.update();
  // A session with a companion, so that described().compare is a run, and an update, so that it has a frame.
  const session = new core.Session({ preset: 'fast', seed: 0 }, 2);
  session.step();
  const samples = {
    trainer,
    layout: core.frameLayout(),
    frame: session.frame(),
    described: session.described(),
    trained: session.train(1, 0, () => 0),
  };
  let out = '';
  for (const shape of SHAPES) {
    const sample = shape.sample(samples);
    if (sample !== undefined) {
      const keys = Object.keys(sample).sort();
      const documented = shapeKeys(shape).sort();
      if (keys.join() !== documented.join()) {
        throw new Error(`${shape.name}: the learner returns keys ${keys.join(', ')}, but package/shapes.mjs documents ${documented.join(', ')}`);
      }
    }
    out += shapeDocs(shape);
  }
  trainer.free();
  session.free();
  return out;
}

// wasm-bindgen's declarations with the `any`s of REFINE replaced. Each
// refinement must find its method, so none is left behind by a rename.
function refinedCore() {
  let text = readFileSync(join(pkgDir, 'a2c_playground.d.ts'), 'utf8');
  let scope = '';
  const used = new Set();
  text = text.split('\n').map((line) => {
    const cls = line.match(/^export class (\w+)/);
    if (cls) scope = `${cls[1]}.`;
    else if (line.startsWith('}')) scope = '';
    const fn = line.match(/^(\s*(?:export function |static )?)(\w+)\((.*)\): (.*);$/) ?? line.match(/^(\s*)(constructor)\((.*)\)();$/);
    if (!fn) return line;
    const [, head, name, params, ret] = fn;
    const key = `${scope}${name}`;
    const r = REFINE[key];
    if (!r) return line;
    used.add(key);
    const newParams = r.params ?? params;
    return name === 'constructor' ? `${head}constructor(${newParams});` : `${head}${name}(${newParams}): ${r.returns ?? ret};`;
  }).join('\n');
  const optional = new Set(SHAPES.filter((s) => s.method).map((s) => s.method));
  // wasm-bindgen also declares [Symbol.dispose](), which compiles only with
  // TypeScript's esnext library; free() stays, and does the same.
  text = text.replace(/^ *\[Symbol\.dispose\]\(\): void;\n/gm, '');
  const missing = Object.keys(REFINE).filter((k) => !used.has(k) && !optional.has(k));
  if (missing.length > 0) throw new Error(`package/shapes.mjs refines ${missing.join(', ')}, which ${pkgDir}/a2c_playground.d.ts does not declare`);
  // A method the contract promises but this build lacks is declared from its documented shape.
  for (const key of optional) {
    if (used.has(key) || !REFINE[key]) continue;
    const [cls, name] = key.split('.');
    console.warn(`  types: ${key} is not in this build of the learner; declared as package/shapes.mjs documents it`);
    text = text.replace(new RegExp(`(export class ${cls} \\{\\n)`), `$1  ${name}(${REFINE[key].params ?? ''}): ${REFINE[key].returns};\n`);
  }
  return text;
}

function coreDeclarations() {
  return `// Generated by package/types.mjs from the learner's field table and metric
// names and wasm-bindgen's declarations: edit those, not this file.

${configTypes()}${metricsTypes()}${shapeTypes()}${refinedCore()}`;
}

// --- the element -------------------------------------------------------------

// An element's attributes (a table of src/elements/element-attributes.js), then every config field by its name.
function attributes(table) {
  let attrs = '';
  for (const a of table) {
    const type = a.flag ? '"" | boolean' : a.values && !a.list ? `${union(a.values)}` : 'string';
    attrs += doc(a.values && a.list ? `${a.doc}\nAccepted: ${a.values.join(', ')}.` : a.doc) + `  ${literal(a.name)}?: ${type};\n`;
  }
  const own = new Set(table.map((a) => a.name));
  for (const f of fields.filter((f) => !own.has(f.name))) attrs += doc(fieldDoc(f)) + `  ${f.name}?: string;\n`;
  return attrs;
}

function elementDeclarations() {
  return `// Generated by package/types.mjs from the learner's field table and the
// element's attribute table: edit those, not this file.

import type { Metrics, ConfigInput } from './core/a2c_playground.js';
export type { Metrics, Config, ConfigInput, PresetName, LastUpdate } from './core/a2c_playground.js';

/**
 * The attributes of <a2c-playground>, as text (the element reads them with
 * getAttribute): its own, then every config field by its name. For JSX, Vue
 * or Svelte typings of the tag.
 */
export interface A2cPlaygroundAttributes {
${attributes(ELEMENT_ATTRIBUTES)}}

/** The attributes of <a2c-run id="…">, as text: the run's settings and its bar. */
export interface A2cRunAttributes {
${attributes(RUN_ATTRIBUTES)}}

/** The attributes of <a2c-figure run="…" show="…">, as text; without run, those of a run of its own too. */
export interface A2cFigureAttributes {
${attributes(FIGURE_ATTRIBUTES)}}

/** The events of <a2c-playground>. */
export interface A2cPlaygroundEventMap extends HTMLElementEventMap {
  /** After each update that brought new metrics, at most once per animation frame. */
  'a2c-update': CustomEvent<Metrics>;
  /** A setting that was refused, or the trainer failing: the message names the field and what is accepted. */
  'a2c-error': CustomEvent<string>;
}

/**
 * A live, training A2C figure: \`<a2c-playground preset="seed" seed="3"></a2c-playground>\`.
 * Importing the package defines it; the class itself is not exported, so get
 * one from the page (document.querySelector, document.createElement).
 */
export interface A2cPlayground extends HTMLElement {
  /** The latest metrics, in the learner's names; null before the first run. */
  readonly metrics: Metrics | null;
  /** A link to the playground page that replays this run bit for bit; null before the first run. */
  readonly shareLink: string | null;
  /** Train until paused. */
  play(): void;
  pause(): void;
  /** A fresh run with the settings shown. */
  reset(): void;
  /** One update: n_steps steps in each env (a whole episode in each with advantage mc or mc_baseline), then its gradient steps. */
  step(): void;
  /** Run the current policy in real time, without learning (greedy: the likelier action). */
  watch(options?: { greedy?: boolean }): void;
  /** Push the cart yourself with the arrow keys or the on-screen buttons, at pace × real time (0.5 by default). */
  playYourself(options?: { pace?: 0.5 | 1 }): void;
  /** Back to training after watch() or playYourself(). */
  stopPolicy(): void;
  /** Push the pole while a policy runs: +1 to the right, −1 to the left. */
  poke(direction: number): void;
  /** π(·|s) and V(s) of the current network for a batch of observations (N×4). */
  forward(obs: ArrayLike<number>): Promise<{ probs: Float32Array; values: Float32Array }>;
  /** The network's weights as PyTorch-state_dict-shaped JSON text. */
  exportWeights(): Promise<string>;
  /** Weights saved from a run with the same network settings; all or nothing. */
  importWeights(json: string): Promise<void>;
  /** Settings, seed, every state needed to resume exactly and the charts as drawn, as JSON text. */
  exportRun(): Promise<string>;
  /** Resume a run saved by exportRun() (or a Trainer's checkpoint()) exactly where it was saved, its charts redrawn as they were; resolves to what of a file of an older version starts afresh, or null. */
  importRun(json: string): Promise<string | null>;
  /** The last "Run N seeds": one entry per seed in seed order, each seed's latest metrics (null before it starts); null before any. */
  readonly seedRuns: { seed: number; metrics: Metrics | null }[] | null;
  /** The last "Run N seeds" when the compare attribute chose a comparison: one entry per setting, the current settings first (their runs are seedRuns), each with the same seeds; null otherwise. */
  readonly compareSeedRuns: { label: string; settings: ConfigInput; runs: { seed: number; metrics: Metrics | null }[] }[] | null;
  /** Trains seeds seed … seed + N − 1 (N: the seeds attribute), each to \`steps\` env steps in a worker of its own; resolves to seedRuns. */
  runSeeds(options?: { steps?: number }): Promise<{ seed: number; metrics: Metrics | null }[]>;
  /** Stops a run of seeds. */
  stopSeeds(): void;
  /** Every update's metrics, one column per metric. */
  metricsCsv(): Promise<string>;
  addEventListener<K extends keyof A2cPlaygroundEventMap>(type: K, listener: (this: A2cPlayground, ev: A2cPlaygroundEventMap[K]) => any, options?: boolean | AddEventListenerOptions): void;
  addEventListener(type: string, listener: EventListenerOrEventListenerObject, options?: boolean | AddEventListenerOptions): void;
  removeEventListener<K extends keyof A2cPlaygroundEventMap>(type: K, listener: (this: A2cPlayground, ev: A2cPlaygroundEventMap[K]) => any, options?: boolean | EventListenerOptions): void;
  removeEventListener(type: string, listener: EventListenerOrEventListenerObject, options?: boolean | EventListenerOptions): void;
}

/**
 * One training run in one worker, for figures to show: \`<a2c-run id="r" preset="seed"></a2c-run>\`.
 * It draws nothing (with controls, a small bar); its events are <a2c-playground>'s.
 */
export interface A2cRun extends HTMLElement {
  /** The latest metrics, in the learner's names; null before the first run. */
  readonly metrics: Metrics | null;
  play(): void;
  pause(): void;
  reset(): void;
  step(): void;
  addEventListener<K extends keyof A2cPlaygroundEventMap>(type: K, listener: (this: A2cRun, ev: A2cPlaygroundEventMap[K]) => any, options?: boolean | AddEventListenerOptions): void;
  addEventListener(type: string, listener: EventListenerOrEventListenerObject, options?: boolean | AddEventListenerOptions): void;
}

/**
 * One view of a run anywhere on the page: \`<a2c-figure run="r" show="reward"></a2c-figure>\`;
 * without run, a run of its own. Its methods and metrics are its run's.
 */
export interface A2cFigure extends HTMLElement {
  readonly metrics: Metrics | null;
  play(): void;
  pause(): void;
  reset(): void;
  step(): void;
}

declare global {
  interface HTMLElementTagNameMap {
    'a2c-playground': A2cPlayground;
    'a2c-run': A2cRun;
    'a2c-figure': A2cFigure;
  }
}
`;
}

