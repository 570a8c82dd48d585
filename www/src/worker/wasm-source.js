// The trainer's WebAssembly bytes, fetched from next to the package. Fetched
// as bytes and instantiated from them, so a server that sends .wasm with the
// wrong MIME type (which breaks instantiateStreaming) still works. (The
// single-file build has them inline: single/inline-wasm.js.)

const WASM_URL = new URL('../../pkg/a2c_playground_bg.wasm', import.meta.url);

export async function wasmBytes() {
  const response = await fetch(WASM_URL);
  if (!response.ok) throw new Error(`${WASM_URL.pathname} answered HTTP ${response.status}`);
  return response.arrayBuffer();
}
