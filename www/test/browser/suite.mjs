// npm run test:browser: every browser test file, two at a time, the
// longest first. Node's own `node --test` starts files in name order, and
// then the longest (every engine at once) began late and ran on alone at
// the end. Arguments, if any, are the files to run instead of all.
//   node test/browser/suite.mjs [file.test.mjs ...]

import { run } from 'node:test';
import { tap } from 'node:test/reporters';
import { readdirSync } from 'node:fs';
import { fileURLToPath } from 'node:url';

const CONCURRENCY = 2;
// The longest files, longest first; the rest follow in name order.
const LONGEST = ['engines.test.mjs', 'course.test.mjs', 'a11y.test.mjs'];

const here = fileURLToPath(new URL('.', import.meta.url));
const rank = (name) => (LONGEST.includes(name) ? LONGEST.indexOf(name) : LONGEST.length);
const names = process.argv.length > 2
  ? process.argv.slice(2).map((f) => f.split('/').pop())
  : readdirSync(here).filter((f) => f.endsWith('.test.mjs')).sort((a, b) => rank(a) - rank(b) || a.localeCompare(b));

const stream = run({ files: names.map((n) => here + n), concurrency: CONCURRENCY });
stream.on('test:fail', () => { process.exitCode = 1; });
stream.compose(tap).pipe(process.stdout);
