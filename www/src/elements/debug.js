// What the tests read of a playground: a snapshot of its run and of what
// its parts show.

import { CHART_IDS } from '../charts/chart-specs.js';
import { compareText } from '../compare/comparisons.js';

// session: the run (run/run.js); display: the parts (figure/display.js); panels: the [data-panel] elements.
export function debugState(session, display, panels) {
  const { run, catalog, trainer, data } = session;
  const form = session.settings?.state;
  const drawn = display.cart.view.last;
  const { charts, ui } = display;
  return {
    loaded: catalog !== null,
    running: trainer.running,
    suspended: session.own.suspended,
    error: trainer.error,
    metrics: session.metrics,
    episodes: run?.metrics ? run.metrics.episodes : 0,
    episodesPlotted: charts ? charts.pointCount('reward') : 0,
    chartPoints: charts ? Object.fromEntries(CHART_IDS.map((id) => [id, charts.pointCount(id)])) : {},
    chartRefs: charts ? Object.fromEntries(CHART_IDS.map((id) => [id, charts.refLabels(id)])) : {},
    compareEpisodes: data.compareEpisodes,
    scatterPoints: data.scatterPoints,
    scatterCompleted: data.scatterCompleted,
    mapDraws: display.maps.draws,
    seeds: display.seeds.debugState,
    formErrors: { ...form?.errors },
    changed: [...(form?.changed ?? [])],
    config: run && { ...run.config },
    compare: run?.compare?.workers ?? null,
    compareChoice: compareText(session.compare.choice),
    compareMetrics: run?.compare?.metrics ?? null,
    presets: Object.keys(catalog?.presets ?? {}),
    notes: [...(catalog?.notes.keys() ?? [])],
    note: ui.note.hidden ? null : ui.noteTitle.textContent,
    hidden: panels.filter((p) => p.hidden).map((p) => p.dataset.panel),
    policy: trainer.policy,
    envRow: data.shownRow,
    score: ui.score.textContent,
    layers: Object.keys(run?.metrics?.layer_grad_norms ?? {}),
    cartpole: drawn && { x: drawn.x, theta: drawn.theta, axle: { ...drawn.geometry.axle }, tip: { ...drawn.geometry.tip } },
  };
}
