// Seeded random inputs for the JavaScript fuzzers: JS values of every type
// (NaN, ±∞, -0, BigInt, symbols, functions, typed arrays, objects with an
// own __proto__ key), near-miss names, prototype keys, huge and empty text,
// and mutations of valid inputs and of their text. Each case has its own
// stream, so any one case replays alone from its number.

// Numbers at the edges of what some field or type accepts.
const EDGE_NUMBERS = [
  0, -0, 1, -1, 0.5, 2, 7, 8, 1.5, 0.99, 1.0000001, 0.9999999, 1e-8, 1e-5, 3e-4, 1e-45, 5e-324, -5e-324,
  1e-300, 1e38, 3.4028234663852886e38, 3.4028235677973366e38, 1e39, 1e300, Number.MAX_VALUE, -Number.MAX_VALUE,
  2 ** 53 - 1, 2 ** 53, 2 ** 53 + 2, 2 ** 63, 2 ** 64, 64, 65, 100, 101, 255, 256, 257, 1024, 1025, 2048, 2049,
  16384, 1e6, NaN, Infinity, -Infinity,
];

// Names every JS object inherits, which a careless obj[key] reads or sets.
export const PROTOTYPE_KEYS = ['__proto__', 'constructor', 'prototype', 'toString', 'hasOwnProperty', 'valueOf', '__defineGetter__'];

const EDGE_STRINGS = [
  '', ' ', 'adam', 'rmsprop', 'Adam', 'adam ', 'shared', 'separate', 'hybrid', 'relu', 'tanh', 'fast', 'seed', 'sb3',
  'online', 'entropy-collapse', '8', '0.5', ' 8 ', 'true', 'false', 'True', 'null', 'off', 'NaN', 'Infinity', '-1',
  '1e400', '0x10', '1_000', '\u0000', 'é', '🙂', '\u202ex', '"', '\\', '{}', '[]', '&', '=', '#', '%', '%zz', '+',
];

// obj[key] = value that also works for "__proto__", which as a plain
// assignment would set the prototype instead of adding a key.
export function setOwn(obj, key, value) {
  Object.defineProperty(obj, key, { value, enumerable: true, writable: true, configurable: true });
  return obj;
}

// The JSON text of a generated value (a BigInt in it becomes its number).
export function jsonText(value) {
  return JSON.stringify(value, (_, v) => (typeof v === 'bigint' ? Number(v) : v)) ?? 'undefined';
}

export class Gen {
  constructor(seed, stream) {
    // splitmix32 of the seed and stream gives the state of a mulberry32.
    let h = (Math.imul(seed | 0, 0x9e3779b9) ^ Math.imul(stream | 0, 0x85ebca6b) ^ 0x6a09e667) >>> 0;
    h = Math.imul(h ^ (h >>> 16), 0x21f0aaad);
    h = Math.imul(h ^ (h >>> 15), 0x735a2d97);
    this.state = (h ^ (h >>> 15)) >>> 0;
  }

  u32() {
    this.state = (this.state + 0x6d2b79f5) >>> 0;
    let t = this.state;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return (t ^ (t >>> 14)) >>> 0;
  }

  below(n) {
    return n > 0 ? this.u32() % n : 0;
  }

  chance(p) {
    return this.u32() / 2 ** 32 < p;
  }

  pick(xs) {
    return xs[this.below(xs.length)];
  }

  uniform(lo, hi) {
    return lo + (hi - lo) * (this.u32() / 2 ** 32);
  }

  // An edge number, a small integer, a plain number or any magnitude.
  number() {
    switch (this.below(5)) {
      case 0: case 1: return this.pick(EDGE_NUMBERS);
      case 2: return this.below(3000);
      case 3: return this.uniform(-10, 10);
      default: return (this.chance(0.5) ? 1 : -1) * 10 ** this.uniform(-320, 308);
    }
  }

  string() {
    switch (this.below(4)) {
      case 0: case 1: return this.pick(EDGE_STRINGS);
      case 2: return Array.from({ length: this.below(12) }, () => String.fromCharCode(32 + this.below(95))).join('');
      default: return 'x'.repeat(this.pick([100, 1000, 20000]));
    }
  }

  // One of names, a near miss of one, a prototype key or any string.
  key(names) {
    switch (this.below(6)) {
      case 0: case 1: return this.pick(names);
      case 2: return this.nearMiss(this.pick(names));
      case 3: return this.pick(PROTOTYPE_KEYS);
      default: return this.string();
    }
  }

  nearMiss(name) {
    if (name.length < 2) return `${name}x`;
    const i = this.below(name.length - 1);
    switch (this.below(5)) {
      case 0: return name.slice(0, i) + name.slice(i + 1);
      case 1: return name.slice(0, i) + name[i + 1] + name[i] + name.slice(i + 2);
      case 2: return name.slice(0, i) + name[i] + name.slice(i);
      case 3: return name.slice(0, i) + name[i].toUpperCase() + name.slice(i + 1);
      default: return name.replaceAll('_', '-');
    }
  }

  // Any JS value, nested at most `depth` deep.
  value(depth = 2) {
    switch (this.below(depth > 0 ? 14 : 9)) {
      case 0: return undefined;
      case 1: return null;
      case 2: return this.chance(0.5);
      case 3: case 4: return this.number();
      case 5: return this.string();
      case 6: return this.pick([10n, () => 1, Symbol('s'), new Date(0), /x/]);
      case 7: return new (this.pick([Float32Array, Float64Array, Int32Array, Uint8Array]))(this.below(6)).map(() => this.number());
      case 8: return new Number(this.number());
      case 9: case 10: return Array.from({ length: this.below(5) }, () => this.value(depth - 1));
      default: return this.object(EDGE_STRINGS, depth - 1);
    }
  }

  // A plain object of 0–5 keys from names (and others), values of any type.
  object(names, depth = 1) {
    const obj = {};
    for (let i = this.below(6); i > 0; i--) setOwn(obj, this.key(names), this.value(depth));
    return obj;
  }

  // A value for a key whose valid value is `like`: mostly one of its own
  // type at an edge, else any value.
  valueLike(like) {
    if (this.chance(0.3)) return this.value(1);
    if (typeof like === 'boolean') return this.chance(0.5);
    if (typeof like === 'string') return this.string();
    return this.chance(0.1) ? null : this.number();
  }

  // text with a few edits: a cut, a deleted, inserted or replaced
  // character, or a repeated slice.
  mutateText(text) {
    const INSERTS = '{}[]",:09e-.n\\ é&=#%+';
    let chars = [...text];
    for (let k = 1 + this.below(3); k > 0; k--) {
      const i = this.below(chars.length + 1);
      switch (this.below(5)) {
        case 0: chars = chars.slice(0, i); break;
        case 1: chars.splice(i, 1); break;
        case 2: chars.splice(i, 0, this.pick(INSERTS)); break;
        case 3: if (i < chars.length) chars[i] = this.pick(INSERTS); break;
        default: chars.splice(i, 0, ...chars.slice(i, i + this.below(20)));
      }
    }
    return chars.join('');
  }
}
