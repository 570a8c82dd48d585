// Our side of the PyTorch check, through the JS API exactly as a course author
// would call it: `new Trainer(config)`, `.weights()`, `.updateFromBatch(...)`.
//
// Reads one JSON case from stdin: {config, weights?, batches: [{obs, actions, advantages, returns}, ...]}
// (obs flat, sample after sample; weights, when given, a state_dict JSON string
// for `.loadWeights`). Writes to stdout:
// {initial: <weights JSON>, steps: [{metrics, weights: <weights JSON>}, ...]}.
//
// The wasm package is a `--target nodejs` build, by default target/pkg-check;
// A2C_PKG overrides its directory.
import { createRequire } from "node:module";
import { readFileSync } from "node:fs";
import { dirname, resolve } from "node:path";
import { fileURLToPath } from "node:url";

const here = dirname(fileURLToPath(import.meta.url));
const pkgDir = process.env.A2C_PKG ? resolve(process.env.A2C_PKG) : resolve(here, "../../target/pkg-check");
const { Trainer } = createRequire(import.meta.url)(resolve(pkgDir, "a2c_playground.js"));

const spec = JSON.parse(readFileSync(0, "utf8"));
const trainer = new Trainer(spec.config);
if (spec.weights !== undefined) trainer.loadWeights(spec.weights);
const initial = trainer.weights();
const steps = spec.batches.map((b) => {
  // Float32Array: the numbers the Python side made are f32 values, so they cross unchanged.
  const metrics = trainer.updateFromBatch({
    obs: new Float32Array(b.obs),
    actions: b.actions,
    advantages: new Float32Array(b.advantages),
    returns: new Float32Array(b.returns),
  });
  return { metrics, weights: trainer.weights() };
});
process.stdout.write(JSON.stringify({ initial, steps }));
