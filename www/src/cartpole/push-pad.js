// Pushing by hand while a policy runs, from a keyboard or a touch screen.
// In "play" the arrow keys (anywhere in the figure but a form field, where
// arrows mean something else) and the two on-screen buttons push the cart
// while held; in "watch" they poke the pole once per press. The pole can
// take focus while a policy runs, so its arrow keys work from Tab alone.

const ARROWS = { ArrowLeft: 0, ArrowRight: 1 };
// Keys that press a focused on-screen button, held like an arrow key.
const PRESS = [' ', 'Enter'];
const LABELS = {
  play: ['◀ push left', 'push right ▶'],
  watch: ['◀ poke left', 'poke right ▶'],
};

export class PushPad {
  // root: the figure's shadow root; ui: its data-ref elements (pad, pushLeft,
  // pushRight, cartpole); hold(action): the action held in "play" (0 left,
  // 1 right, null none); poke(direction): −1 swings the pole left, +1 right.
  constructor(root, ui, { hold, poke }) {
    this.ui = ui;
    this.hooks = { hold, poke };
    this.mode = null;
    this.held = null;
    this.buttons = [ui.pushLeft, ui.pushRight];
    root.addEventListener('keydown', (e) => this.onKey(e, true));
    root.addEventListener('keyup', (e) => this.onKey(e, false));
    // Focus leaving the figure takes the key with it: its keyup never comes here.
    root.host.addEventListener('focusout', (e) => {
      if (!root.host.contains(e.relatedTarget)) this.release();
    });
    this.buttons.forEach((button, action) => {
      button.addEventListener('pointerdown', (e) => {
        if (this.mode !== 'play') return;
        button.setPointerCapture?.(e.pointerId);
        this.press(action);
      });
      for (const end of ['pointerup', 'pointercancel', 'lostpointercapture']) button.addEventListener(end, () => this.release());
      // A click from a keyboard or a screen reader pokes; in "play" the press itself pushed.
      button.addEventListener('click', () => {
        if (this.mode === 'watch') this.hooks.poke(action === 0 ? -1 : 1);
      });
    });
  }

  // The policy mode the worker reports: null (training), "watch" or "play".
  setMode(mode) {
    if (mode === this.mode) return;
    this.release();
    this.mode = mode;
    this.ui.pad.hidden = !mode;
    this.ui.cartpole.tabIndex = mode ? 0 : -1;
    if (mode) this.buttons.forEach((b, i) => (b.textContent = LABELS[mode][i]));
  }

  onKey(event, down) {
    if (!this.mode) return;
    const target = event.composedPath()[0];
    const onButton = this.buttons.indexOf(target);
    let action;
    if (event.key in ARROWS && !isFormField(target)) action = ARROWS[event.key];
    else if (onButton >= 0 && PRESS.includes(event.key) && this.mode === 'play') action = onButton;
    else return;
    event.preventDefault();
    if (this.mode === 'watch') {
      if (down && !event.repeat) this.hooks.poke(action === 0 ? -1 : 1);
    } else if (down) {
      this.press(action);
    } else if (this.held === action) {
      this.release();
    }
  }

  press(action) {
    if (this.held === action) return;
    this.held = action;
    this.hooks.hold(action);
  }

  release() {
    if (this.held === null) return;
    this.held = null;
    this.hooks.hold(null);
  }
}

function isFormField(el) {
  return el instanceof HTMLInputElement || el instanceof HTMLSelectElement || el instanceof HTMLTextAreaElement;
}
