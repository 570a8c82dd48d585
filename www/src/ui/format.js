// Numbers as the page prints them.

// 12345 → "12.3k", 0.000123 → "1.23e-4", 1e-12 → "1e-12": short enough for
// an axis (a log axis's decades among them), with no trailing zeros.
export function formatNumber(v) {
  const a = Math.abs(v);
  if (a >= 1e6) return `${+(v / 1e6).toPrecision(3)}M`;
  if (a >= 1e4) return `${+(v / 1e3).toPrecision(3)}k`;
  if (a !== 0 && a < 1e-3) return v.toExponential(2).replace(/\.?0+e/, 'e');
  return String(+v.toPrecision(3));
}

// v with `digits` decimals, "—" when it is missing or not finite; a value
// that rounds to zero prints without a sign ("0.00", never "−0.00").
export function fixed(v, digits) {
  if (v == null || !Number.isFinite(v)) return '—';
  const text = v.toFixed(digits);
  return Number(text) === 0 ? (0).toFixed(digits) : text;
}

// A whole number with thousands separators: 45384 → "45,384".
export function thousands(v) {
  return Math.round(v).toLocaleString('en-US');
}

// Names as a sentence says them: "a", "a and b", "a, b and c".
export function andList(names) {
  return names.length < 2 ? names.join('') : `${names.slice(0, -1).join(', ')} and ${names.at(-1)}`;
}
