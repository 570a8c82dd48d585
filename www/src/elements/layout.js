// The element's layout attributes: which parts it shows (controls, charts,
// hide), as the parts to hide and error messages.

// What the `charts` attribute can list, and what `hide` can hide besides fields.
export const CHARTS = ['cartpole', 'reward', 'seeds', 'losses', 'entropy', 'grad_norm', 'sps', 'scatter', 'diagnostics', 'compare', 'maps', 'update'];
export const PANELS = [...CHARTS, 'controls', 'stats', 'policy', 'notes', 'share', 'settings', 'differences'];
export const CONTROLS = ['full', 'minimal', 'none'];

// A comma list of names from `allowed`. Returns {names: Set} or {error}.
export function parseList(text, allowed, what) {
  const names = text.split(',').map((s) => s.trim()).filter((s) => s !== '');
  const wrong = names.filter((n) => !allowed.includes(n));
  if (wrong.length > 0) {
    return { error: `${what}: ${wrong.map((n) => `"${n}"`).join(', ')} ${wrong.length > 1 ? 'are' : 'is'} not one of ${allowed.join(', ')}` };
  }
  return { names: new Set(names) };
}

// The parts of the element to hide for its controls, charts and hide
// attributes (null when absent). Returns {panels: Set, fields: Set, errors:
// [message]}. The minimal level keeps the bar, trimmed to Train and Reset by
// the stylesheet, since without it nothing could start a run.
export function layoutFrom({ controls, charts, hide }, fieldNames) {
  const panels = new Set();
  const fields = new Set();
  const errors = [];
  const level = controls ?? 'full';
  if (!CONTROLS.includes(level)) errors.push(`controls must be one of ${CONTROLS.map((c) => `"${c}"`).join(', ')}, got "${controls}"`);
  if (level === 'minimal') for (const p of ['settings', 'share', 'policy', 'differences']) panels.add(p);
  if (level === 'none') for (const p of ['controls', 'settings', 'share', 'policy', 'differences']) panels.add(p);
  if (charts != null) {
    const shown = parseList(charts, CHARTS, 'charts');
    if (shown.error) errors.push(shown.error);
    else for (const c of CHARTS) if (!shown.names.has(c)) panels.add(c);
  }
  if (hide != null) {
    const hidden = parseList(hide, [...PANELS, ...fieldNames], 'hide (config fields or panels)');
    if (hidden.error) errors.push(hidden.error);
    else for (const name of hidden.names) (PANELS.includes(name) ? panels : fields).add(name);
  }
  return { panels, fields, errors };
}
