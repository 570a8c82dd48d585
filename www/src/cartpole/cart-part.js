// The cart's view: env 0's cart and pole drawn from the run's playback, the
// episode's readouts and π's bars, and Watch and Play with their push pad.

import { CartPoleView } from './cartpole.js';
import { showFallback } from '../ui/fallback.js';
import { setText, setMeter } from '../ui/text.js';
import { PushPad } from './push-pad.js';
import { fixed } from '../ui/format.js';
import { TRACE, FLAG_TERMINATED } from '../worker/protocol.js';

// How long the "pole fell" / "time limit" marker stays up.
const MARKER_MS = 1200;

// A touch screen and no mouse: the push buttons, not the arrow keys.
const touchFirst = () => globalThis.matchMedia?.('(pointer: coarse)').matches ?? false;

export class CartPart {
  // root: the figure's shadow root; ui: its refs; run: the run (run/run.js).
  constructor(root, ui, run) {
    this.ui = ui;
    this.run = run;
    this.view = new CartPoleView(ui.cartpole);
    this.failed = false;
    this.pad = new PushPad(root, ui, { hold: (action) => run.client.notice('key', { action }), poke: (d) => run.poke(d) });
    ui.watch.addEventListener('click', () => run.watch({ greedy: ui.greedy.value === 'greedy' }));
    ui.greedy.addEventListener('change', () => run.trainer.policy === 'watch' && run.watch({ greedy: ui.greedy.value === 'greedy' }));
    ui.playYourself.addEventListener('click', () => this.playYourself());
    // A new pace while playing starts a new episode at it.
    ui.playPace.addEventListener('change', () => run.trainer.policy === 'play' && this.playYourself());
    ui.stopPolicy.addEventListener('click', () => run.stopPolicy());
    ui.cartpole.addEventListener('click', (e) => this.onCanvasClick(e));
    this.clear();
  }

  clear() {
    this.markerUntil = 0;
    this.ui.marker.textContent = '';
    this.ui.score.textContent = '';
  }

  // pace: a fraction of real time; absent, the pace menu's.
  playYourself(pace = Number(this.ui.playPace.value)) {
    if (!this.run.playYourself({ pace })) return;
    this.ui.playPace.value = String(pace);
    this.ui.cartpole.tabIndex = 0;
    this.ui.cartpole.focus();
  }

  // step: the run's playback this frame ({row, ended}, run-data.js).
  frame(now, { row, ended }, colors) {
    const ui = this.ui;
    if (ended) {
      const fell = ended[TRACE.flag] === FLAG_TERMINATED;
      ui.marker.textContent = `${fell ? 'pole fell' : 'time limit'} (return ${ended[TRACE.ret]})`;
      ui.marker.className = `marker ${fell ? 'fell' : 'time'}`;
      this.markerUntil = now + MARKER_MS;
    } else if (now > this.markerUntil) {
      setText(ui.marker, '');
    }
    if (!row) {
      if (!this.view.last) this.draw(0, 0, colors);
      return;
    }
    this.draw(row[TRACE.x], row[TRACE.theta], colors);
    setText(ui.envEpisode, String(row[TRACE.episode]));
    setText(ui.envReturn, String(row[TRACE.ret]));
    setText(ui.envValue, fixed(row[TRACE.value], 2));
    setMeter(ui.leftMeter, ui.leftBar, ui.leftText, row[TRACE.p_left]);
    setMeter(ui.rightMeter, ui.rightBar, ui.rightText, row[TRACE.p_right]);
  }

  // The cart and pole, unless its canvas has failed: then its place says so
  // and the readouts beside it go on.
  draw(x, theta, colors) {
    if (this.failed) return;
    try {
      this.view.draw(x, theta, colors);
    } catch (error) {
      this.failed = true;
      showFallback(this.ui.cartpole, 'The cart and pole', error);
    }
  }

  refresh({ noRun, policy }) {
    this.ui.watch.disabled = noRun;
    this.ui.playYourself.disabled = noRun;
    this.ui.stopPolicy.hidden = !policy;
  }

  // The worker's word on the policy: watched, played, or back to training.
  policy({ mode, greedy, ended }) {
    const ui = this.ui;
    if (mode !== this.pad.mode) {
      ui.score.textContent = '';
      this.pad.setMode(mode);
    }
    if (mode === 'watch') ui.greedy.value = greedy ? 'greedy' : 'sampled';
    setText(ui.cartTitle, mode === 'watch' ? `Watching the policy (${greedy ? 'greedy' : 'sampled'}, no learning)` : mode === 'play' ? `You are playing: ${touchFirst() ? 'hold ◀ ▶ below to push the cart' : '← → push the cart'}` : 'Env 0');
    if (ended) {
      const how = ended.fell ? 'the pole fell' : 'the time limit';
      ui.score.textContent = ended.agentRet === null
        ? `Episode ${ended.episode}: return ${ended.ret} (${how}).`
        : `You: ${ended.ret} (${how}). The agent from the same start: ${ended.agentRet}.`;
    }
  }

  // A click beside the pole pushes it away from the click.
  onCanvasClick(event) {
    const drawn = this.view.last;
    if (!this.run.trainer.policy || !drawn) return;
    const { axle, tip } = drawn.geometry;
    const rect = this.ui.cartpole.getBoundingClientRect();
    const x = event.clientX - rect.left;
    const y = event.clientY - rect.top;
    const along = axle.y === tip.y ? 0 : Math.min(1, Math.max(0, (axle.y - y) / (axle.y - tip.y)));
    this.run.poke(x > axle.x + along * (tip.x - axle.x) ? -1 : 1);
  }
}
