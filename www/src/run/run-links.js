// A run's settings as text: the host's attributes, a link's hash (with
// sync-hash, the page's own) and the link that replays the run. All go into
// the settings form (settings/settings-form.js) as the user's edits would.

import { isConfigName, unknownAttributes, unknownAttributesMessage } from '../settings/pairs.js';
import { encodeRun, decodePairs, LINK_KEYS, unknownLinkKeys, unknownLinkKeysMessage, partialLinkNote } from '../share/link-hash.js';
import { compareText } from '../compare/comparisons.js';

// The playground page, which reads a run from its hash: index.html next to
// the element's module once built, the site's root in the dev server.
const PLAYGROUND_PAGE = new URL(import.meta.env.DEV ? '../../index.html' : './index.html', import.meta.url);

export class RunLinks {
  constructor(run) {
    this.run = run;
    this.hashWritten = null;
    // A `seeds` count given before any figure shows the seeds panel.
    this.seedsText = null;
    this.onHash = () => this.onHashChange();
  }

  get syncHash() {
    return this.run.host.hasAttribute('sync-hash');
  }

  connect() {
    if (this.syncHash) addEventListener('hashchange', this.onHash);
  }

  disconnect() {
    removeEventListener('hashchange', this.onHash);
  }

  // The first run, from the page's hash (with sync-hash) or the attributes;
  // then: the action once the settings are valid.
  start(then) {
    this.reportUnknown(this.run.host.getAttributeNames());
    const fromHash = this.syncHash ? decodePairs(location.hash) : [];
    if (fromHash.length > 0) this.applyLink(fromHash, then);
    else this.applySettings(this.attributePairs(), { base: true, then });
  }

  attributePairs() {
    const host = this.run.host;
    return host.getAttributeNames().map((name) => [name, host.getAttribute(name)]);
  }

  // Attributes set before the element is on a page are read when it connects.
  onAttributes(names) {
    const { run } = this;
    // Speed applies at once; the worker queues it until it has loaded.
    if (names.has('speed')) run.setSpeed(run.host.getAttribute('speed') ?? 'max');
    if (!run.catalog) return;
    this.reportUnknown([...names]);
    const fieldNames = run.catalog.fields.map((f) => f.name);
    const settings = [...names].filter((n) => LINK_KEYS.includes(n) || isConfigName(n, fieldNames));
    if (settings.length === 0) return;
    // A new preset replaces every field, and the field attributes apply on top of it.
    const pairs = names.has('preset') ? this.attributePairs() : settings.map((n) => [n, run.host.getAttribute(n)]);
    this.applySettings(pairs, { base: names.has('preset'), then: null });
  }

  // Attributes the host does not take are named, in an a2c-error as each
  // is set and on the status line while any is there; nothing else comes of them.
  reportUnknown(changed) {
    const { run } = this;
    const { host, catalog } = run;
    const table = host.constructor.attributeTable;
    const unknown = unknownAttributes(host.getAttributeNames(), table, catalog.fields.map((f) => f.name));
    run.own.attributeWarning = unknown.length > 0 ? unknownAttributesMessage(host.localName, unknown, table) : null;
    const fresh = unknown.filter((name) => changed.includes(name));
    if (fresh.length > 0) run.emitError(unknownAttributesMessage(host.localName, fresh, table));
    run.refresh();
  }

  onHashChange() {
    const pairs = decodePairs(location.hash);
    if (pairs.length > 0 && this.run.catalog && location.hash.slice(1) !== this.hashWritten) this.applyLink(pairs, 'reset');
  }

  // A link's settings (the page's hash) into the form, then `then`. A link
  // with a key that is no setting starts nothing and says which; one that
  // names only some fields starts them on today's preset, and says so.
  applyLink(pairs, then) {
    const { run } = this;
    const { fields, presetsVersion } = run.catalog;
    const unknown = unknownLinkKeys(pairs, fields);
    run.own.linkWarning = unknown.length > 0 ? unknownLinkKeysMessage(unknown, fields) : null;
    if (run.own.linkWarning) run.emitError(run.own.linkWarning);
    this.applySettings(pairs, { base: true, then: run.own.linkWarning ? null : then, note: partialLinkNote(pairs, fields, presetsVersion) });
  }

  // Settings as name → text pairs (attributes, URL parameters, a link's hash)
  // into the form (SettingsForm.applyPairs); a pair whose text is null
  // removes that setting. then: the action (act()) once every pair is
  // valid, or null; note: what the status line says of the run it starts.
  async applySettings(pairs, { base, then, note = null }) {
    const { run } = this;
    const present = pairs.filter(([, text]) => text !== null);
    const removed = pairs.filter(([, text]) => text === null).map(([name]) => name);
    const compare = present.find(([name]) => name === 'compare');
    if (compare || removed.includes('compare')) run.compare.set(compare ? compare[1] : null, false);
    const seeds = present.find(([name]) => name === 'seeds');
    if (seeds || removed.includes('seeds')) this.setSeeds(seeds ? seeds[1] : null);
    const given = run.settings.applyPairs(present, removed, base);
    // The validator's messages for the settings as given (a typo in a
    // number, an unknown name) go to the host page as a2c-error.
    let errors;
    try {
      ({ errors } = await run.check(given));
    } catch (error) {
      errors = { '': error.message };
    }
    // A wrong preset makes every field's check fail with the same message.
    for (const message of new Set(Object.values(errors))) run.emitError(message);
    if (!then || Object.keys(errors).length > 0) return;
    run.own.nextRunNotice = note;
    run.act(then);
  }

  // How many seeds "Run N seeds" trains, as text (null: 1): the seeds
  // panel's, once a figure shows one.
  setSeeds(text) {
    const panel = this.run.seeds;
    if (panel) panel.setCount(text);
    else this.seedsText = text;
  }

  // A figure with a seeds panel takes a count given before it came.
  seedsShown(display) {
    if (display.seeds && display.seeds === this.run.seeds && this.seedsText !== null) {
      display.seeds.setCount(this.seedsText);
      this.seedsText = null;
    }
  }

  // A link that replays the run bit for bit, or null before the first run:
  // to the playground page, or opened from disk, where only the single file
  // runs, to that file itself, which reads the same settings from its query.
  get shareLink() {
    const { run, catalog } = this.run;
    if (!run) return null;
    const count = this.run.seeds?.count ?? 1;
    const settings = encodeRun(run.config, run.preset, catalog.fields, { compare: compareText(this.run.compare.choice), seeds: count > 1 ? count : null });
    if (location.protocol === 'file:') {
      const file = new URL(location.href);
      file.search = settings;
      file.hash = '';
      return file.href;
    }
    const page = this.syncHash ? new URL(location.href) : new URL(PLAYGROUND_PAGE);
    page.hash = settings;
    return page.href;
  }

  writeHash() {
    if (!this.syncHash || !this.run.run) return;
    const link = new URL(this.shareLink);
    this.hashWritten = link.hash.slice(1);
    history.replaceState(history.state, '', link.hash);
  }
}
