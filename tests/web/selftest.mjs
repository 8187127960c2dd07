#!/usr/bin/env node
// Self-test of the web suite's tools, independent of aamopt: the validator,
// the browser page (three.js with the Draco and meshopt decoders) and the
// blank-frame check, on files of known content (fixture.mjs). When this
// passes and run_checks.mjs fails, the fault is in aamopt's output; and each
// check is shown to fail on a file that must fail.
import { spawnSync } from 'node:child_process';
import { mkdtemp, rm, writeFile } from 'node:fs/promises';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { validateFile } from './validate.mjs';
import { openBrowser } from './browser.mjs';
import { makeGlb, FIXTURE_TRIANGLES } from './fixture.mjs';

const here = path.dirname(fileURLToPath(import.meta.url));
const dir = await mkdtemp(path.join(os.tmpdir(), 'aamopt-web-selftest-'));
const results = [];
const check = (name, ok, detail) => {
  results.push(ok);
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${name}${ok ? '' : ': ' + detail}`);
};
const same = (a, b) => JSON.stringify(a) === JSON.stringify(b);

try {
  const plain = path.join(dir, 'box.glb');
  await writeFile(plain, makeGlb());
  const corrupt = path.join(dir, 'box_corrupt.glb');
  await writeFile(corrupt, makeGlb({ corrupt: true }));
  const empty = path.join(dir, 'empty.glb');
  await writeFile(empty, makeGlb({ empty: true }));
  // Draco by Debian's transcoder (package draco, which setup.sh installs).
  const draco = path.join(dir, 'box_draco.glb');
  const t = spawnSync('draco_transcoder', ['-i', plain, '-o', draco], { encoding: 'utf8' });
  check('draco_transcoder makes the Draco fixture', t.status === 0,
        t.error ? t.error.message : `exit ${t.status}: ${t.stderr}`);
  const meshopt = path.join(here, 'fixtures', 'box_meshopt.glb');

  const good = [[plain, null], [draco, 'KHR_draco_mesh_compression'], [meshopt, 'EXT_meshopt_compression']];
  for (const [file, ext] of good) {
    const v = await validateFile(file).catch((e) => ({ errors: -1, messages: [String(e)] }));
    check(`validator: ${path.basename(file)} has 0 errors, 0 warnings, 13 triangles${ext ? ', ' + ext : ''}`,
          v.errors === 0 && v.warnings === 0 && v.triangles === 13 && (!ext || v.extensionsUsed.includes(ext)),
          JSON.stringify(v));
  }
  const bad = await validateFile(corrupt);
  check('validator: the corrupt fixture has errors', bad.errors > 0, JSON.stringify(bad));

  const session = await openBrowser();
  try {
    for (const [file] of good) {
      const r = await session.load(file);
      check(`three.js: ${path.basename(file)} loads with ${JSON.stringify(FIXTURE_TRIANGLES)} and draws`,
            r.ok && same(r.perNode, FIXTURE_TRIANGLES), JSON.stringify(r));
    }
    const rc = await session.load(corrupt);
    check('three.js: the corrupt fixture fails', !rc.ok && rc.log.some((l) => l.startsWith('error')), JSON.stringify(rc));
    const re = await session.load(empty);
    check('three.js: the empty scene is a blank frame', re.blank && !re.ok && same(re.perNode, {}), JSON.stringify(re));
  } finally {
    await session.close();
  }
} finally {
  await rm(dir, { recursive: true, force: true });
}
const failed = results.filter((ok) => !ok).length;
console.log(`selftest: ${results.length - failed} passed, ${failed} failed`);
process.exitCode = failed ? 1 : 0;
