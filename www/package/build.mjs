// Assembles the npm package `a2c-playground` in www/dist-package/ from the
// built site (www/dist) and the wasm package (www/pkg); `npm pack` makes the
// tarball of it (make package). Its name, version, description and licence
// are the crate's (Cargo.toml), as wasm-pack copied them into pkg/package.json.
//
// The package is the whole built site, so an iframe can point at its
// embed.html or its single-file page, plus:
//   core/            the wasm JS API (Trainer, CartPole, Network, configFields, …)
//   *.d.ts           type declarations, generated (types.mjs)
//   README.md        how to use it (package/README.md)

import { cpSync, existsSync, mkdirSync, readFileSync, readdirSync, rmSync, writeFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { writeTypes } from './types.mjs';

const www = (path) => fileURLToPath(new URL(`../${path}`, import.meta.url));
export const PACKAGE_DIR = www('dist-package');
const DIST = www('dist');
const PKG = www('pkg');

if (!existsSync(`${DIST}/a2c-playground.js`)) throw new Error(`${DIST} has no a2c-playground.js: build the site first (make dist)`);

const crate = JSON.parse(readFileSync(`${PKG}/package.json`, 'utf8'));

rmSync(PACKAGE_DIR, { recursive: true, force: true });
cpSync(DIST, PACKAGE_DIR, { recursive: true });
plainUrls(`${PACKAGE_DIR}/a2c-playground.js`);
for (const f of readdirSync(`${PACKAGE_DIR}/assets`).filter((f) => /^worker-.*\.js$/.test(f))) plainUrls(`${PACKAGE_DIR}/assets/${f}`);
// core/ shares the site's copy of the wasm (its name hashed by the build)
// rather than carrying a second one: the glue's default URL is pointed at it.
const wasm = readdirSync(`${DIST}/assets`).find((f) => /^a2c_playground_bg-.*\.wasm$/.test(f));
const GLUE_URL = "new URL('a2c_playground_bg.wasm', import.meta.url)";
const glue = readFileSync(`${PKG}/a2c_playground.js`, 'utf8');
if (!wasm || !glue.includes(GLUE_URL)) throw new Error(`expected ${DIST}/assets/a2c_playground_bg-*.wasm and ${GLUE_URL} in wasm-bindgen's glue`);
mkdirSync(`${PACKAGE_DIR}/core`);
writeFileSync(`${PACKAGE_DIR}/core/a2c_playground.js`, glue.replace(GLUE_URL, `new URL('../assets/${wasm}', import.meta.url)`));
cpSync(www('package/README.md'), `${PACKAGE_DIR}/README.md`);
await writeTypes(PKG, PACKAGE_DIR);

const pkg = {
  name: 'a2c-playground',
  version: crate.version,
  description: crate.description,
  license: crate.license,
  type: 'module',
  keywords: ['reinforcement-learning', 'actor-critic', 'a2c', 'cartpole', 'webassembly', 'web-component', 'teaching'],
  // Importing the element defines <a2c-playground>, <a2c-run> and <a2c-figure>.
  sideEffects: ['./a2c-playground.js'],
  exports: {
    '.': { types: './a2c-playground.d.ts', default: './a2c-playground.js' },
    './core': { types: './core/a2c_playground.d.ts', default: './core/a2c_playground.js' },
    './core.wasm': `./assets/${wasm}`,
    './*.html': './*.html',
    './package.json': './package.json',
  },
  types: './a2c-playground.d.ts',
};
writeFileSync(`${PACKAGE_DIR}/package.json`, `${JSON.stringify(pkg, null, 2)}\n`);
console.log(`  package a2c-playground@${pkg.version} in ${PACKAGE_DIR}`);

// Vite writes the worker's and the wasm's URLs as new URL(new URL(`x`,
// import.meta.url).href, ``+import.meta.url): the same URL, but a bundler
// that builds the package into a project recognises only the plain
// new URL('x', import.meta.url) (and new Worker(new URL(…)) as a worker to
// bundle, with its wasm), so the package's files get that form.
function plainUrls(file) {
  const code = readFileSync(file, 'utf8');
  const wrapped = /new URL\(new URL\(`([^`$]+)`,import\.meta\.url\)\.href,``\+import\.meta\.url\)/g;
  if (!wrapped.test(code)) throw new Error(`${file}: no new URL(new URL(…).href, …) to make plain; has Vite changed how it writes URLs?`);
  writeFileSync(file, code.replace(wrapped, (_, url) => `new URL('./${url}',import.meta.url)`));
}
