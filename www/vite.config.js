import { defineConfig } from 'vite';
import { readdir, readFile } from 'node:fs/promises';
import { fileURLToPath } from 'node:url';
import { uplotLocaleGuard, originCheck, singleFile, inlineWasm } from './vite-plugins.js';

const here = (path) => fileURLToPath(new URL(path, import.meta.url));

// The embeddable element: one module at a fixed, unhashed name next to
// index.html, which finds its worker and wasm by URLs relative to itself.
const ELEMENT = 'a2c-playground';

// www/examples/ is copied into dist/examples/ byte for byte: a lesson page
// shows a course author exactly what to write, a <script> pointing at
// ../a2c-playground.js, so it must not be rewritten by the bundler. In the
// dev server that URL redirects to the element's source (a redirect, so the
// module's own URL, which it resolves its worker against, is the source's).
function examples() {
  return {
    name: 'a2c-examples',
    async generateBundle() {
      for (const name of await readdir(here('examples'))) {
        this.emitFile({ type: 'asset', fileName: `examples/${name}`, source: await readFile(here(`examples/${name}`)) });
      }
    },
    configureServer(server) {
      server.middlewares.use((req, res, next) => {
        if (req.url === `/${ELEMENT}.js`) res.writeHead(302, { location: '/src/element.js' }).end();
        else next();
      });
    },
  };
}

// The single file, built by a second pass (`vite build --mode single`):
// embed.html's page as one HTML file with every script, style, the worker and
// the wasm inline, for file:// and sandboxed iframes. Only the worker's and
// the wasm's sources differ from the site's.
const SINGLE_FILE = `${ELEMENT}.html`;
const single = {
  base: './',
  plugins: [uplotLocaleGuard(), singleFile(SINGLE_FILE)],
  resolve: {
    alias: [
      { find: /^\.\/worker-source\.js$/, replacement: here('src/single/inline-worker.js') },
      { find: /^\.\/wasm-source\.js$/, replacement: here('src/single/inline-wasm.js') },
    ],
  },
  build: {
    outDir: 'dist',
    // Written after the site's pass, beside it.
    emptyOutDir: false,
    target: 'es2022',
    modulePreload: false,
    cssCodeSplit: false,
    rollupOptions: {
      input: here('src/single.js'),
      output: { codeSplitting: false },
    },
  },
  // A classic worker: Chromium will not start a module worker from a blob
  // made in a file:// page, but starts a classic one.
  worker: { format: 'iife', plugins: () => [inlineWasm(here('pkg/a2c_playground_bg.wasm'))] },
};

// base './' makes every URL in the built site relative, so www/dist works from
// any static server and any sub-path.
const site = {
  base: './',
  plugins: [examples(), uplotLocaleGuard(), originCheck()],
  build: {
    outDir: 'dist',
    emptyOutDir: true,
    target: 'es2022',
    // The polyfill is for browsers without modulepreload, none of which run
    // the element's module workers anyway.
    modulePreload: { polyfill: false },
    rollupOptions: {
      input: { index: here('index.html'), embed: here('embed.html'), [ELEMENT]: here('src/element.js') },
      output: {
        entryFileNames: (chunk) => (chunk.name === ELEMENT ? `${ELEMENT}.js` : 'assets/[name]-[hash].js'),
      },
    },
  },
  worker: {
    format: 'es',
  },
  server: {
    host: '127.0.0.1',
  },
};

export default defineConfig(({ mode }) => (mode === 'single' ? single : site));
