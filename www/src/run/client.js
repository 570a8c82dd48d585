// The element's end of the conversation with its training worker (the
// messages are listed in worker/protocol.js): request() is a promise of the
// worker's reply, notice() expects none, and pushes go to onPush.

import { CALL, REPLY, REQUESTS, NOTICES, PUSHES } from '../worker/protocol.js';
import { createWorker } from './worker-source.js';

export class WorkerClient {
  // onPush(message): a push from the worker, or an {type: 'error', message}
  // when the worker itself could not be started or failed.
  constructor(onPush) {
    this.onPush = onPush;
    this.worker = null;
    this.calls = new Map();
    this.lastId = 0;
    this.stopped = 'no worker';
    // Whether the worker has said 'loaded': a failure after that is a crash, not a failed load.
    this.loaded = false;
  }

  start() {
    try {
      this.worker = createWorker();
    } catch (error) {
      this.failed(`The training worker could not be created: ${error.message}`);
      return;
    }
    this.worker.onmessage = (e) => this.receive(e.data);
    this.worker.onerror = (e) => {
      e.preventDefault();
      this.failed(this.loaded
        ? `The training worker stopped: ${e.message || 'the browser ended it (out of memory?)'}`
        : `The training worker failed${e.message ? `: ${e.message}` : ' to load'}. Serve this page over http(s) with its built files next to it.`);
    };
  }

  // Ends the worker; every request still waiting is rejected, saying why.
  stop(why) {
    this.worker?.terminate();
    this.worker = null;
    this.stopped = why;
    for (const { reject } of this.calls.values()) reject(new Error(`a2c-playground: ${why}`));
    this.calls.clear();
  }

  // The worker could not start or has failed: it is ended (an uncaught error
  // alone would leave it running, half-broken) and the element told.
  failed(message) {
    this.stop(message);
    this.onPush({ type: 'error', message });
  }

  request(method, arg) {
    if (!REQUESTS.includes(method)) throw new Error(`unknown request "${method}"`);
    if (!this.worker) return Promise.reject(new Error(`${method}: the trainer is not running (${this.stopped})`));
    const id = ++this.lastId;
    return new Promise((resolve, reject) => {
      this.calls.set(id, { resolve, reject });
      this.worker.postMessage({ type: CALL, id, method, arg });
    });
  }

  notice(name, fields = {}) {
    if (!NOTICES.includes(name)) throw new Error(`unknown notice "${name}"`);
    this.worker?.postMessage({ type: name, ...fields });
  }

  receive(message) {
    if (message.type === REPLY) {
      const call = this.calls.get(message.id);
      this.calls.delete(message.id);
      if (message.ok) call?.resolve(message.value);
      else call?.reject(new Error(message.message));
    } else if (PUSHES.includes(message.type)) {
      if (message.type === 'loaded') this.loaded = true;
      this.onPush(message);
    } else {
      this.onPush({ type: 'error', message: `Unexpected message from the worker: ${message.type}` });
    }
  }
}
