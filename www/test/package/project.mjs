// A course author's fresh project that installs the package tarball, with
// nothing from the network: `npm ci --offline` against a lock file that pins
// the tarball and the Vite of www's own lock file, whose packages www's own
// install has put into npm's cache.

import { execFileSync } from 'node:child_process';
import { createHash } from 'node:crypto';
import { cpSync, mkdtempSync, readFileSync, writeFileSync, readdirSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { basename, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const WWW = fileURLToPath(new URL('../../', import.meta.url));
export const PACKAGE_DIR = join(WWW, 'dist-package');

// The tarball `make package` wrote (www/a2c-playground-<version>.tgz).
export function tarball() {
  const { version } = JSON.parse(readFileSync(join(PACKAGE_DIR, 'package.json'), 'utf8'));
  const file = join(WWW, `a2c-playground-${version}.tgz`);
  if (!readdirSync(WWW).includes(basename(file))) throw new Error(`${file} is missing: run make package`);
  return file;
}

// www's lock file entries for `name` and everything it needs, as npm ci wants them.
function lockClosure(name) {
  const { packages } = JSON.parse(readFileSync(join(WWW, 'package-lock.json'), 'utf8'));
  const chosen = {};
  const visit = (dep) => {
    const key = `node_modules/${dep}`;
    if (chosen[key] || !packages[key]) return;
    chosen[key] = packages[key];
    const p = packages[key];
    for (const d of Object.keys({ ...p.dependencies, ...p.optionalDependencies, ...p.peerDependencies })) visit(d);
  };
  visit(name);
  return chosen;
}

// Makes a project in a new temporary directory with `files` ({path: text})
// and installs vite and the tarball into it; returns its directory.
export function makeProject(files) {
  const dir = mkdtempSync(join(tmpdir(), 'a2c-course-'));
  const tgz = tarball();
  cpSync(tgz, join(dir, basename(tgz)));
  const vite = lockClosure('vite');
  const viteVersion = vite['node_modules/vite'].version;
  const spec = `file:${basename(tgz)}`;
  const manifest = { name: 'course', private: true, type: 'module', dependencies: { 'a2c-playground': spec }, devDependencies: { vite: viteVersion } };
  const { version } = JSON.parse(readFileSync(join(PACKAGE_DIR, 'package.json'), 'utf8'));
  const integrity = `sha512-${createHash('sha512').update(readFileSync(tgz)).digest('base64')}`;
  const lock = {
    name: 'course',
    lockfileVersion: 3,
    requires: true,
    packages: {
      '': { name: 'course', dependencies: manifest.dependencies, devDependencies: manifest.devDependencies },
      'node_modules/a2c-playground': { version, resolved: spec, integrity, license: 'MIT' },
      ...vite,
    },
  };
  writeFileSync(join(dir, 'package.json'), JSON.stringify(manifest, null, 2));
  writeFileSync(join(dir, 'package-lock.json'), JSON.stringify(lock, null, 2));
  for (const [path, text] of Object.entries(files)) writeFileSync(join(dir, path), text);
  try {
    execFileSync('npm', ['ci', '--offline', '--no-audit', '--no-fund', '--loglevel=error'], { cwd: dir, stdio: ['ignore', 'inherit', 'inherit'] });
  } catch (error) {
    throw new Error(`npm ci --offline failed in ${dir} (above). If npm's cache lacks Vite's packages (a cleaned cache), \`rm -rf www/node_modules && npm --prefix www ci\` fills it again.`, { cause: error });
  }
  return dir;
}
