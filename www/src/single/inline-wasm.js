// The single-file build's WebAssembly: inline, as base64 text (vite-plugins.js).

import base64 from 'virtual:a2c-wasm-base64';

export async function wasmBytes() {
  return Uint8Array.from(atob(base64), (c) => c.charCodeAt(0));
}
