// The error box: what failed, in words, and, where starting the worker
// afresh can help (it had loaded, then stopped or crashed), a Restart button.

export function showFailure(box, message, restart) {
  const text = document.createElement('span');
  text.textContent = message;
  box.replaceChildren(text);
  if (restart) {
    const button = document.createElement('button');
    button.type = 'button';
    button.dataset.ref = 'restart';
    button.textContent = 'Restart';
    button.addEventListener('click', restart, { once: true });
    box.append(' ', button);
  }
  box.hidden = false;
}
