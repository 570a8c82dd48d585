// Every update's metrics, kept for the CSV export in bounded memory: all
// updates until `capacity` rows are held, then every 2nd, 4th, ... update, so
// the rows stay exact and evenly spaced however long the run.

// Nested per-layer norms become one column each, "layer_grad_norms.<layer>".
const NESTED = 'layer_grad_norms';
const FIRST = ['updates', 'global_step', 'episodes'];

export class MetricsLog {
  constructor(capacity = 20_000) {
    if (!Number.isInteger(capacity) || capacity < 2 || capacity % 2 !== 0) throw new Error(`capacity must be an even integer ≥ 2, got ${capacity}`);
    this.capacity = capacity;
    this.clear();
  }

  clear() {
    this.columns = null;
    this.rows = [];
    this.stride = 1;
    this.seen = 0;
  }

  get length() {
    return this.rows.length;
  }

  // metrics: one update's metrics object in the learner's names (numbers or null).
  push(metrics) {
    this.columns ??= columnsOf(metrics);
    const index = this.seen++;
    if (index % this.stride !== 0) return;
    this.rows.push(this.columns.map(([key, layer]) => {
      const v = layer === undefined ? metrics[key] : metrics[key]?.[layer];
      return typeof v === 'number' ? v : null;
    }));
    if (this.rows.length === this.capacity) {
      this.rows = this.rows.filter((_, i) => i % 2 === 0);
      this.stride *= 2;
    }
  }

  // Header of metric names, one row per kept update; null is an empty cell.
  toCsv() {
    if (!this.columns) return '';
    const header = this.columns.map(([key, layer]) => quote(layer === undefined ? key : `${key}.${layer}`)).join(',');
    const lines = this.rows.map((row) => row.map((v) => (v === null ? '' : String(v))).join(','));
    return [header, ...lines].join('\n') + '\n';
  }
}

function columnsOf(metrics) {
  const scalar = Object.keys(metrics).filter((k) => k !== NESTED && (typeof metrics[k] === 'number' || metrics[k] === null));
  const ordered = [...FIRST.filter((k) => scalar.includes(k)), ...scalar.filter((k) => !FIRST.includes(k))];
  const layers = metrics[NESTED] && typeof metrics[NESTED] === 'object' ? Object.keys(metrics[NESTED]) : [];
  return [...ordered.map((k) => [k]), ...layers.map((layer) => [NESTED, layer])];
}

function quote(text) {
  return /[",\n]/.test(text) ? `"${text.replaceAll('"', '""')}"` : text;
}
