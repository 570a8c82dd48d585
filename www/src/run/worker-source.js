// The training worker: worker/worker.js. A worker starts only from the
// page's own origin, so where the page has none it would fail with a bare
// SecurityError; this says what the author can do instead. (The single-file
// build starts it from a blob instead: single/inline-worker.js.)

import { originProblem } from './origin.js';

export function createWorker() {
  const problem = originProblem({ origin: globalThis.origin, protocol: globalThis.location?.protocol });
  if (problem) throw new Error(problem);
  return new Worker(new URL('../worker/worker.js', import.meta.url), { type: 'module' });
}
