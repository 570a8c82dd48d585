// A small static file server for the built site (www/dist), on 127.0.0.1 and
// a free port. Used by the browser tests and the bench; run it by hand with
// `node test/browser/serve.mjs [dir] [port]`.

import { createServer } from 'node:http';
import { readFile, stat } from 'node:fs/promises';
import { extname, join, normalize, resolve, sep } from 'node:path';
import { fileURLToPath } from 'node:url';

const TYPES = {
  '.html': 'text/html; charset=utf-8',
  '.js': 'text/javascript; charset=utf-8',
  '.mjs': 'text/javascript; charset=utf-8',
  '.css': 'text/css; charset=utf-8',
  '.json': 'application/json',
  '.wasm': 'application/wasm',
  '.svg': 'image/svg+xml',
  '.png': 'image/png',
  '.ico': 'image/x-icon',
  '.txt': 'text/plain; charset=utf-8',
};

// A2C_DIST serves another build (e.g. one made with a different base).
export const DIST = process.env.A2C_DIST ?? fileURLToPath(new URL('../../dist/', import.meta.url));

// Serves `root` under the URL path `prefix` (e.g. "/course/a2c/", to check
// that the site works from a sub-path); resolves to {url, close()}. headers
// are added to every response (e.g. a Content-Security-Policy); types
// overrides content types by extension (e.g. {'.wasm': 'application/octet-stream'},
// as a misconfigured server sends it).
export async function serve(root = DIST, { port = 0, prefix = '/', headers = {}, types = {} } = {}) {
  const base = resolve(root);
  await stat(join(base, 'index.html')).catch(() => {
    throw new Error(`${join(base, 'index.html')} is missing: build the site first (npm run build)`);
  });
  const server = createServer(async (req, res) => {
    const path = decodeURIComponent(new URL(req.url, 'http://x').pathname);
    if (!path.startsWith(prefix)) {
      res.writeHead(404, { 'content-type': 'text/plain' }).end(`not found: ${path}`);
      return;
    }
    let file = normalize(join(base, path.slice(prefix.length)));
    if (file !== base && !file.startsWith(base + sep)) {
      res.writeHead(403).end('forbidden');
      return;
    }
    try {
      if ((await stat(file)).isDirectory()) file = join(file, 'index.html');
      const body = await readFile(file);
      const type = types[extname(file)] ?? TYPES[extname(file)] ?? 'application/octet-stream';
      res.writeHead(200, { 'content-type': type, 'cache-control': 'no-store', ...headers });
      res.end(body);
    } catch {
      res.writeHead(404, { 'content-type': 'text/plain' }).end(`not found: ${path}`);
    }
  });
  await new Promise((ok, fail) => server.once('error', fail).listen(port, '127.0.0.1', ok));
  const url = `http://127.0.0.1:${server.address().port}${prefix}`;
  // Closing also ends connections a browser keeps alive, which would otherwise hold it open.
  return { url, close: () => new Promise((ok) => { server.close(ok); server.closeAllConnections(); }) };
}

if (process.argv[1] === fileURLToPath(import.meta.url)) {
  const { url } = await serve(process.argv[2] ?? DIST, { port: Number(process.argv[3] ?? 0) });
  console.log(`serving ${process.argv[2] ?? DIST} at ${url} (Ctrl-C stops it)`);
}
