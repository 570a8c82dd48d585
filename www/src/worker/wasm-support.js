// What the trainer needs of the browser's WebAssembly, checked before
// loading it so a missing piece is named rather than reported as a compile
// error: WebAssembly itself, and SIMD (the package is built with simd128,
// .cargo/config.toml).

// A module with one function using v128 (i8x16.splat, i8x16.popcnt).
const SIMD_PROBE = new Uint8Array([0, 97, 115, 109, 1, 0, 0, 0, 1, 5, 1, 96, 0, 1, 123, 3, 2, 1, 0, 10, 10, 1, 8, 0, 65, 0, 253, 15, 253, 98, 11]);

const ENGINES = 'A current Chrome, Edge, Firefox or Safari runs it';

// Throws an Error saying what is missing; returns nothing when all is there.
export function checkWasmSupport(wasm = globalThis.WebAssembly) {
  if (typeof wasm !== 'object' || wasm === null) {
    throw new Error(`this browser does not run WebAssembly (it is missing or switched off), and the trainer is WebAssembly. ${ENGINES}`);
  }
  if (!wasm.validate(SIMD_PROBE)) {
    throw new Error(`this browser's WebAssembly has no SIMD (128-bit vector instructions), which the trainer is built with. ${ENGINES}`);
  }
}

// A page whose Content-Security-Policy forbids compiling wasm gets a
// CompileError whose text is about eval; say what the host must allow.
export function explainLoadError(error) {
  if (typeof WebAssembly === 'object' && error instanceof WebAssembly.CompileError && /unsafe-eval|Content Security Policy|CSP/i.test(error.message)) {
    return new Error(`this page's Content-Security-Policy does not let WebAssembly run; it needs script-src 'wasm-unsafe-eval' (${error.message})`);
  }
  return error;
}
