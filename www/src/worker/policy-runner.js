// Watch and play, in the worker: the current policy run at real time, or a
// fraction of it, on CartPoles of its own (policy.js), with no learning; its
// env-0 rows go to the session's frame, so the page draws them as it draws
// training.

import * as wasm from '../../pkg/a2c_playground.js';
import { PolicyPlayer } from './policy.js';
import { Pacer } from './pace.js';
import { playPace, REAL_TIME } from './protocol.js';

export class PolicyRunner {
  // post(message): to the page; fail(prefix, error): stop everything and
  // say why; flush(): send the frame, if the page has asked for one.
  constructor({ post, fail, flush }) {
    this.post = post;
    this.fail = fail;
    this.flush = flush;
    this.player = null;
    this.session = null;
    this.pace = 1;
    this.pacer = new Pacer(REAL_TIME);
    this.timer = null;
    this.suspended = false;
  }

  // A new run: watch and play restart from its seed.
  reset() {
    this.stop();
    this.player?.env.free();
    this.player?.agentEnv.free();
    this.player = null;
  }

  // pace: a fraction of real time (PLAY_PACES).
  start(session, mode, greedy, pace) {
    this.pace = playPace(pace);
    this.pacer = new Pacer(REAL_TIME * this.pace);
    this.session = session;
    // Fresh envs per run, seeded from it so a session can be replayed.
    const { seed } = session.described().config;
    this.player ??= new PolicyPlayer({
      env: new wasm.CartPole(seed),
      agentEnv: new wasm.CartPole(seed),
      forward: (obs) => this.session.forward(obs),
      maxSteps: wasm.maxEpisodeSteps(),
    });
    this.player.start(mode, greedy);
    this.pacer.restart(performance.now());
    this.post({ type: 'policy', mode, greedy, pace: this.pace, ended: null });
    this.schedule();
  }

  stop() {
    clearTimeout(this.timer);
    if (!this.player?.mode) return;
    this.player.mode = null;
    this.post({ type: 'policy', mode: null, greedy: this.player.greedy, pace: this.pace, ended: null });
  }

  // After a pause or a suspension: no burst to catch up.
  restartClock(now) {
    this.pacer.restart(now);
  }

  suspend(on) {
    this.suspended = on;
    this.schedule();
  }

  setKey(action) {
    this.player?.setKey(action);
  }

  poke(direction) {
    if (this.player?.mode) this.player.poke(direction);
  }

  schedule() {
    clearTimeout(this.timer);
    if (!this.player?.mode || this.suspended) return;
    this.timer = setTimeout(() => this.tick(), this.pacer.wait(performance.now()));
  }

  tick() {
    if (!this.player?.mode || this.suspended) return;
    let due = this.pacer.due(performance.now(), 1);
    try {
      while (due-- > 0) {
        const { row, ended } = this.player.step();
        this.session.addTrace(row);
        this.pacer.consume(1);
        if (ended) this.post({ type: 'policy', mode: this.player.mode, greedy: this.player.greedy, pace: this.pace, ended });
      }
    } catch (error) {
      this.fail('The policy could not be run', error);
      return;
    }
    this.flush();
    this.schedule();
  }
}
