// The elements a part's code reaches for, by their data-ref names.

export function refsOf(root) {
  return Object.fromEntries([...root.querySelectorAll('[data-ref]')].map((el) => [el.dataset.ref, el]));
}
