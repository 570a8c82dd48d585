// Where the figure cannot fetch its own files: a page opened from disk
// (file://) or one with an opaque origin (an <iframe sandbox> without
// allow-same-origin), since browsers start a worker, and fetch a module, only
// from the page's own origin. The single-file version (everything inline,
// the worker from a blob) works in both. This function is also the body of
// the classic script the built pages load first (vite.config.js), which runs
// where the element's module is blocked: keep it self-contained.

export function originProblem({ origin, protocol }) {
  const single = 'a2c-playground.html (the single-file version, beside the site\'s index.html)';
  if (protocol === 'file:') {
    return `This page was opened from disk (file://), where the browser does not let it start the figure's worker. Serve the folder over http (e.g. python3 -m http.server), or open ${single}, which works from disk.`;
  }
  if (origin === 'null') {
    return `This page has an opaque origin (an <iframe sandbox> without allow-same-origin), so the browser blocks the figure's own files. Add allow-same-origin to the iframe's sandbox attribute, or embed ${single}, which works in any sandbox that allows scripts.`;
  }
  return null;
}
