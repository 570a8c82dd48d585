import { defineConfig } from 'vite';

// base './' makes every URL in the built site relative, so www/dist works from
// any static server and any sub-path.
export default defineConfig({
  base: './',
  build: {
    outDir: 'dist',
    emptyOutDir: true,
    target: 'es2022',
  },
  worker: {
    format: 'es',
  },
  server: {
    host: '127.0.0.1',
  },
});
