// The text alternative of a chart drawn on a canvas: a one-line summary of
// its latest values for screen readers, kept current, and a "Show as table"
// button that shows the last values as a table. Both sit right under the
// chart, so reading the page in order reaches them after its title.

import { formatNumber } from '../ui/format.js';

// Rows the table shows, newest last.
export const TABLE_ROWS = 10;
// A chart redraws many times a second while training; its text need not.
const REFRESH_MS = 1000;

export class ChartText {
  // slot: the element the chart is drawn in; title: what the chart shows.
  // The text goes into a container after the slot, made once and kept when
  // the chart itself is rebuilt (a new colour scheme, a reconnected element).
  constructor(slot, title) {
    this.title = title;
    const existing = slot.nextElementSibling;
    if (existing?.classList.contains('chart-text')) {
      this.box = existing;
    } else {
      this.box = slot.ownerDocument.createElement('div');
      this.box.className = 'chart-text';
      this.box.innerHTML = `<p class="sr-only" data-role="summary"></p>
        <button type="button" class="table-toggle" aria-expanded="false">Show as table</button>
        <table class="values" hidden><caption></caption><thead><tr></tr></thead><tbody></tbody></table>`;
      slot.after(this.box);
    }
    this.summary = this.box.querySelector('[data-role="summary"]');
    this.toggle = this.box.querySelector('.table-toggle');
    this.table = this.box.querySelector('table');
    this.toggle.onclick = () => this.setOpen(this.table.hidden);
    this.shownAt = -Infinity;
    this.timer = null;
    this.last = null;
    this.show([], [], 0);
  }

  setOpen(open) {
    this.table.hidden = !open;
    this.toggle.textContent = open ? 'Hide table' : 'Show as table';
    this.toggle.setAttribute('aria-expanded', String(open));
    if (open) this.fillTable(this.last[0], this.last[1]);
  }

  // columns: the column names, the x axis first; rows: the last TABLE_ROWS
  // rows [x, ...values], oldest first (null where a series has no value);
  // total: how many points the chart has. At most once a second, unless
  // the chart has just been emptied (a new run).
  show(columns, rows, total = rows.length) {
    this.last = [columns, rows, total];
    const wait = this.shownAt + REFRESH_MS - performance.now();
    // Throttled, the latest values still show once the second is up.
    if (total > 0 && wait > 0) {
      this.timer ??= setTimeout(() => this.flush(), wait);
      return;
    }
    this.flush();
  }

  flush() {
    clearTimeout(this.timer);
    this.timer = null;
    this.shownAt = performance.now();
    const [columns, rows, total] = this.last;
    const text = summaryOf(this.title, columns, rows, total);
    if (this.summary.textContent !== text) this.summary.textContent = text;
    if (!this.table.hidden) this.fillTable(columns, rows);
  }

  fillTable(columns, rows) {
    this.table.caption.textContent = rows.length > 0 ? `${this.title}: the last ${rows.length} values` : `${this.title}: no values yet`;
    this.table.tHead.rows[0].replaceChildren(...columns.map((c) => cell('th', c, 'col')));
    this.table.tBodies[0].replaceChildren(...rows.map((row) => {
      const tr = this.table.ownerDocument.createElement('tr');
      tr.append(...row.map((v) => cell('td', formatCell(v))));
      return tr;
    }));
  }
}

// "Episode reward at 12.3k env steps: episode 45, 100-episode mean 38.2 (120 points)."
export function summaryOf(title, columns, rows, total = rows.length) {
  if (rows.length === 0) return `${title}: no data yet.`;
  const [x, ...values] = rows[rows.length - 1];
  const parts = values.map((v, i) => `${columns[i + 1]} ${formatCell(v)}`);
  return `${title} at ${formatCell(x)} ${columns[0]}: ${parts.join(', ')} (${total} points).`;
}

function formatCell(v) {
  return v === null || v === undefined || Number.isNaN(v) ? '—' : typeof v === 'number' ? formatNumber(v) : String(v);
}

function cell(tag, text, scope) {
  const el = document.createElement(tag);
  el.textContent = text;
  if (scope) el.scope = scope;
  return el;
}

// The last TABLE_ROWS rows of columns ([xs, ...series], uPlot's data).
export function lastRows(columns) {
  const n = columns[0].length;
  const rows = [];
  for (let i = Math.max(0, n - TABLE_ROWS); i < n; i++) rows.push(columns.map((col) => col[i]));
  return rows;
}
