// The build's own steps (vite.config.js uses them): a guard on uPlot's
// locale, the classic script that explains an opaque origin, and the
// single-file page.

import { readFile } from 'node:fs/promises';
import { originProblem } from './src/run/origin.js';

// uPlot builds a number formatter for navigator.language when its module
// loads; where that is no language tag Intl accepts (WebKitGTK under the C
// locale says "C"), the RangeError would stop the charts from loading at all.
// The guard falls back to Intl's default locale. A uPlot whose code no longer
// matches fails the build here, rather than in a C-locale browser.
const UPLOT_FORMATTER = "new Intl.NumberFormat(domEnv ? nav.language : 'en-US')";

export function uplotLocaleGuard() {
  return {
    name: 'a2c-uplot-locale-guard',
    transform(code, id) {
      if (!/[\\/]uplot[\\/]dist[\\/]uPlot\.esm\.js$/.test(id)) return null;
      if (!code.includes(UPLOT_FORMATTER)) this.error(`uPlot's locale guard: "${UPLOT_FORMATTER}" is not in ${id} any more; update vite-plugins.js`);
      const guarded = `(() => { try { return ${UPLOT_FORMATTER}; } catch { return new Intl.NumberFormat(); } })()`;
      return { code: code.replace(UPLOT_FORMATTER, guarded), map: null };
    },
  };
}

// A page opened from disk or in an opaque origin cannot load its module
// scripts, so the element never runs to say why. A classic script can (it is
// fetched without CORS): origin-check.js, loaded first by index.html and
// embed.html, puts src/run/origin.js's explanation at the top of the page. A
// file, not inline, so a strict CSP (script-src 'self') allows it.
const ORIGIN_CHECK = 'origin-check.js';
const ORIGIN_CHECK_SOURCE = `// Says why the figure cannot load here, where its module scripts are blocked.
(function () {
  var problem = (${originProblem})({ origin: self.origin, protocol: location.protocol });
  if (!problem) return;
  function show() {
    var line = document.createElement('p');
    line.setAttribute('role', 'alert');
    line.className = 'a2c-origin-problem';
    line.style.cssText = 'margin: 12px; padding: 8px 12px; border: 1px solid #b42318; border-radius: 6px; color: #b42318; font: 15px/1.4 system-ui, sans-serif';
    line.textContent = problem;
    document.body.prepend(line);
  }
  if (document.body) show();
  else document.addEventListener('DOMContentLoaded', show);
})();
`;

export function originCheck() {
  return {
    name: 'a2c-origin-check',
    transformIndexHtml: {
      order: 'post',
      handler: () => [{ tag: 'script', attrs: { src: `./${ORIGIN_CHECK}` }, injectTo: 'head-prepend' }],
    },
    generateBundle() {
      this.emitFile({ type: 'asset', fileName: ORIGIN_CHECK, source: ORIGIN_CHECK_SOURCE });
    },
    configureServer(server) {
      server.middlewares.use((req, res, next) => {
        if (req.url === `/${ORIGIN_CHECK}`) res.writeHead(200, { 'content-type': 'text/javascript' }).end(ORIGIN_CHECK_SOURCE);
        else next();
      });
    },
  };
}

// The single-file page: the bundle of src/single.js (embed.js with the worker
// and wasm inline) and its styles, written into one HTML file; nothing else
// of that build is written.
export function singleFile(fileName) {
  return {
    name: 'a2c-single-file',
    // After Vite's own steps have finished the chunk's code.
    enforce: 'post',
    generateBundle(options, bundle) {
      const files = Object.values(bundle);
      const entries = files.filter((f) => f.type === 'chunk' && f.isEntry);
      if (entries.length !== 1 || files.some((f) => f.type === 'chunk' && !f.isEntry)) {
        this.error(`the single-file build must make one chunk, got ${files.filter((f) => f.type === 'chunk').map((f) => f.fileName).join(', ')}`);
      }
      const css = files.filter((f) => f.type === 'asset' && f.fileName.endsWith('.css')).map((f) => String(f.source)).join('\n');
      for (const name of Object.keys(bundle)) delete bundle[name];
      // With no code splitting, Vite leaves the marker of the chart library's
      // dynamic import in place of its preload list: there is nothing to preload.
      const code = entries[0].code.replace(/__VITE_PRELOAD__[\da-f]*/g, 'void 0');
      this.emitFile({ type: 'asset', fileName, source: singlePage(inlineScript(code), inlineStyle(css)) });
    },
  };
}

// In an inline <script>, "</script" would end it and "<!--" can change how
// the rest is parsed; both occur only inside string and template literals
// and regular expressions, where "<\/" and "<\!" mean the same.
function inlineScript(code) {
  return code.replace(/<\/(script)/gi, '<\\/$1').replace(/<!--/g, '<\\!--');
}

function inlineStyle(css) {
  return css.replace(/<\/(style)/gi, '<\\/$1');
}

function singlePage(script, style) {
  return `<!doctype html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<meta name="color-scheme" content="light dark">
<title>A2C playground (single file)</title>
<style>${style}</style>
<script type="module">${script}</script>
</head>
<body class="embed">
<noscript>This figure trains a neural network in your browser and needs JavaScript.</noscript>
</body>
</html>
`;
}

// `virtual:a2c-wasm-base64`: the trainer's wasm as base64 text, for the
// single file's worker (src/single/inline-wasm.js).
const WASM_MODULE = 'virtual:a2c-wasm-base64';

export function inlineWasm(wasmPath) {
  return {
    name: 'a2c-inline-wasm',
    resolveId: (id) => (id === WASM_MODULE ? `\0${WASM_MODULE}` : null),
    async load(id) {
      if (id !== `\0${WASM_MODULE}`) return null;
      this.addWatchFile(wasmPath);
      return `export default ${JSON.stringify((await readFile(wasmPath)).toString('base64'))};`;
    },
  };
}
