// The single-file build's training worker: its code is inline and started
// from a blob URL, which works from disk and in an opaque origin.

import TrainingWorker from '../worker/worker.js?worker&inline';

export function createWorker() {
  return new TrainingWorker();
}
