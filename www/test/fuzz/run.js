// Running fuzz cases and reporting them, for both JavaScript fuzzers. A case
// answers 'accepted' or 'rejected', or throws: a Broken for a property it
// found broken, anything else is the harness's own error, counted as broken.
import { Gen } from './gen.js';

export class Broken extends Error {}

// A wasm trap (or a panic's message) where a JS Error was due.
export class Trap extends Error {}

// --cases N --seed S --only NAME from the command line.
export function options(argv, defaultCases) {
  const opts = { cases: defaultCases, seed: 0, only: null };
  for (let i = 0; i < argv.length; i += 2) {
    const [flag, value] = [argv[i], argv[i + 1]];
    if (flag === '--cases' && /^\d+$/.test(value ?? '')) opts.cases = Number(value);
    else if (flag === '--seed' && /^\d+$/.test(value ?? '')) opts.seed = Number(value);
    else if (flag === '--only' && value) opts.only = value;
    else throw new Error(`usage: [--cases N] [--seed S] [--only ENTRY_POINT]; got ${flag} ${value ?? ''}`);
  }
  return opts;
}

// Rejected, if `error` is a JS Error (not a wasm trap) whose message names
// one of `names`.
export function rejectedNaming(error, names) {
  if (error instanceof WebAssembly.RuntimeError) throw new Trap(error.message);
  if (!(error instanceof Error)) throw new Broken(`threw a non-Error: ${String(error)}`);
  const message = error.message;
  if (!names.some((n) => message.includes(n) || message.includes(JSON.stringify(n)))) {
    throw new Broken(`the error names none of ${JSON.stringify(names.map(clip))}: ${clip(message)}`);
  }
  return 'rejected';
}

export function clip(text) {
  return String(text).slice(0, 300);
}

// Runs each of targets ([name, share, (gen) => outcome or its promise]) on its share of
// `cases`, prints a row per entry point and a total, and returns whether
// every case held.
export async function fuzz(title, targets, { cases, seed, only }, onTrapCheck = () => 0) {
  const chosen = targets.map((t, i) => [i, ...t]).filter(([, name]) => !only || name.startsWith(only));
  if (chosen.length === 0) throw new Error(`--only: no entry point starts with "${only}"`);
  const shares = chosen.reduce((sum, [, , share]) => sum + share, 0);
  const pad = (x, n) => String(x).padStart(n);
  const row = (name, t, seconds) => console.log(`${name.padEnd(42)} ${pad(t.cases, 8)} ${pad(t.accepted, 8)} ${pad(t.rejected, 8)} ${pad(t.traps, 6)} ${pad(t.broken, 6)} ${pad(seconds.toFixed(1), 7)}`);
  console.log(`${title.padEnd(42)} ${pad('cases', 8)} ${pad('accepted', 8)} ${pad('rejected', 8)} ${pad('traps', 6)} ${pad('broken', 6)} ${pad('seconds', 7)}`);
  const total = { cases: 0, accepted: 0, rejected: 0, traps: 0, broken: 0 };
  const start = performance.now();
  for (const [index, name, share, target] of chosen) {
    const n = Math.ceil((cases * share) / shares);
    const t = { cases: 0, accepted: 0, rejected: 0, traps: 0, broken: 0 };
    const begun = performance.now();
    let shown = 0;
    const fail = (kind, message, c) => {
      t[kind] += 1;
      if (shown++ < 5) console.error(`${name}, case ${c} (--seed ${seed}): ${message}`);
    };
    for (let c = 0; c < n; c++) {
      t.cases += 1;
      try {
        t[await target(new Gen(seed + index * 1_000_003, c))] += 1;
      } catch (e) {
        if (e instanceof Trap) fail('traps', `trapped: ${e.message}`, c);
        else fail('broken', e instanceof Broken ? e.message : `the harness threw: ${e?.stack ?? e}`, c);
      }
      // A panic prints before its trap; one that a catch hid still counts.
      const panics = onTrapCheck();
      if (panics > 0) fail('traps', `${panics} panic message(s) printed`, c);
    }
    row(name, t, (performance.now() - begun) / 1000);
    for (const k of Object.keys(total)) total[k] += t[k];
  }
  row('total', total, (performance.now() - start) / 1000);
  return total.traps + total.broken === 0;
}
