// make test-browser-stress: the whole browser suite three times in a row
// while two busy processes load the machine, to show the tests wait on
// conditions, not on the machine being idle. Stops at the first failing round.
//   node test/stress.mjs [rounds] [busy processes]

import { spawn } from 'node:child_process';

const ROUNDS = Number(process.argv[2] ?? 3);
const BUSY = Number(process.argv[3] ?? 2);

function run(command, args) {
  return new Promise((resolve) => {
    spawn(command, args, { stdio: 'inherit' }).once('exit', (code) => resolve(code));
  });
}

// Spinning Node processes, one core's worth of work each.
const busy = Array.from({ length: BUSY }, () => spawn(process.execPath, ['-e', 'for (;;) {}'], { stdio: 'ignore' }));
const stopBusy = () => { for (const p of busy) p.kill(); };
process.once('SIGINT', () => { stopBusy(); process.exit(130); });

let failed = 0;
const times = [];
try {
  for (let round = 1; round <= ROUNDS; round++) {
    console.log(`\n==> stress round ${round} of ${ROUNDS}, ${BUSY} busy processes beside it`);
    const start = Date.now();
    const code = await run('npm', ['run', '--silent', 'test:browser']);
    times.push(((Date.now() - start) / 1000).toFixed(0));
    if (code !== 0) {
      failed = round;
      break;
    }
  }
} finally {
  stopBusy();
}
console.log(failed ? `\nstress: round ${failed} failed (rounds took ${times.join(', ')} s)` : `\nstress: ${ROUNDS} rounds passed under load (${times.join(', ')} s)`);
process.exit(failed ? 1 : 0);
