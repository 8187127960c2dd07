#!/usr/bin/env node
// The web suite's ctest driver: aamopt's glTF output as a user would see it.
// For every AAM file given (or every .aam in a directory given), in each
// mode (plain, --draco, --meshopt):
//   1. `aamopt convert IN OUT.glb [--draco|--meshopt]`
//   2. the Khronos validator: 0 errors and 0 warnings, the triangle total of
//      `aamopt info --json`, and the mode's extension really used;
//   3. three.js in headless Chromium: loads it, the same triangle count per
//      object (node name) as `aamopt info --json`, and a frame that is not
//      blank (screenshot saved beside the glb).
// One browser for the whole run. One line per file and mode; exit 0 only
// when every one passed, 77 (ctest's SKIP_RETURN_CODE) when --shared names
// a corpus that is absent.
//
//   node run_checks.mjs --aamopt BIN [--out DIR] [--modes plain,draco,meshopt]
//                       [--shared DIR] [FILE.aam|DIR]...
//
// --shared DIR adds DIR/data/aam-real (the project's corpus of real exporter
// files; $AAM_SHARED_DIR, when set, is used instead of DIR, as the C++ tests
// do). --out DIR keeps the outputs there (default: a temporary directory,
// removed afterwards unless something failed).
import { spawnSync } from 'node:child_process';
import { mkdtemp, mkdir, readdir, rm, stat } from 'node:fs/promises';
import os from 'node:os';
import path from 'node:path';
import { validateFile } from './validate.mjs';
import { openBrowser } from './browser.mjs';

const MODES = {
  plain: { flags: [], extension: null },
  draco: { flags: ['--draco'], extension: 'KHR_draco_mesh_compression' },
  meshopt: { flags: ['--meshopt'], extension: 'EXT_meshopt_compression' },
};
const CONVERT_TIMEOUT_MS = 120000;

function usage(msg) {
  console.error(`run_checks: ${msg}\nusage: node run_checks.mjs --aamopt BIN [--out DIR] ` +
                '[--modes plain,draco,meshopt] [--shared DIR] [FILE.aam|DIR]...');
  process.exit(2);
}

function parseArgs(argv) {
  const a = { aamopt: null, out: null, modes: Object.keys(MODES), shared: null, inputs: [] };
  for (let i = 0; i < argv.length; i++) {
    const v = () => (i + 1 < argv.length ? argv[++i] : usage(`${argv[i]} needs a value`));
    switch (argv[i]) {
      case '--aamopt': a.aamopt = v(); break;
      case '--out': a.out = v(); break;
      case '--modes': a.modes = v().split(',').filter(Boolean); break;
      case '--shared': a.shared = v(); break;
      default:
        if (argv[i].startsWith('--')) usage(`unknown option ${argv[i]}`);
        a.inputs.push(argv[i]);
    }
  }
  if (!a.aamopt) usage('--aamopt is required');
  for (const m of a.modes) if (!MODES[m]) usage(`unknown mode ${m} (plain, draco, meshopt)`);
  return a;
}

const isDir = async (p) => (await stat(p).catch(() => null))?.isDirectory() ?? false;

// Files as given; directories give their .aam files (any case), sorted so
// the order of the report is the same on every machine.
async function collect(inputs) {
  const files = [];
  for (const p of inputs) {
    if (await isDir(p)) {
      const names = (await readdir(p)).filter((n) => /\.aam$/i.test(n)).sort();
      files.push(...names.map((n) => path.join(p, n)));
    } else {
      files.push(p);
    }
  }
  return files;
}

function run(bin, args) {
  const r = spawnSync(bin, args, { encoding: 'utf8', timeout: CONVERT_TIMEOUT_MS, maxBuffer: 64 << 20 });
  if (r.error) return { code: -1, stdout: '', stderr: r.error.message };
  return { code: r.status ?? -1, stdout: r.stdout, stderr: r.stderr };
}

const firstLine = (s) => (s || '').trim().split('\n')[0] || '(no message)';
// The line of a failed command's stderr that says why: its first error
// line (warnings may come before it), else its first line.
const why = (s) => (s || '').split('\n').find((l) => /\berror\b/.test(l)) || firstLine(s);

// Triangles per object name (summed when names repeat: the browser only
// sees names), objects without triangles left out: they draw nothing.
function expectedCounts(info) {
  const perName = {};
  for (const o of info.objects || []) {
    if (!o.triangle_count) continue;
    perName[o.name] = (perName[o.name] || 0) + o.triangle_count;
  }
  return perName;
}

// "Box01: aam 12, three.js 10; Box02: missing in three.js" or '' when equal.
function countDifferences(expected, got) {
  const out = [];
  const names = [...new Set([...Object.keys(expected), ...Object.keys(got)])].sort();
  for (const n of names) {
    const e = expected[n] || 0, g = got[n] || 0;
    if (e === g) continue;
    if (!e) out.push(`"${n}": not in the AAM file, ${g} in three.js`);
    else if (!g) out.push(`"${n}": ${e} in the AAM file, no triangles in three.js`);
    else out.push(`"${n}": ${e} in the AAM file, ${g} in three.js`);
  }
  return out.join('; ');
}

async function main() {
  const args = parseArgs(process.argv.slice(2));
  const started = Date.now();
  const inputs = [...args.inputs];
  if (args.shared !== null) {
    const shared = process.env.AAM_SHARED_DIR || args.shared;
    const corpus = path.join(shared, 'data', 'aam-real');
    if (!(await isDir(corpus))) {
      console.log(`run_checks: skipped: the shared corpus ${corpus} is absent ` +
                  '(../shared next to the checkout, or $AAM_SHARED_DIR)');
      return 77;
    }
    inputs.push(corpus);
  }
  const files = await collect(inputs);
  if (files.length === 0) usage('no AAM files given');

  const out = args.out ? path.resolve(args.out) : await mkdtemp(path.join(os.tmpdir(), 'aamopt-web-'));
  await mkdir(out, { recursive: true });

  // Step 1 and 2 for every file and mode, then one browser session for all.
  const cases = [];
  const stems = new Map();
  for (const file of files) {
    let stem = path.basename(file).replace(/\.[^.]*$/, '');
    const seen = stems.get(stem) || 0; // two inputs of one name get distinct outputs
    stems.set(stem, seen + 1);
    if (seen) stem += `-${seen}`;
    const info = run(args.aamopt, ['info', file, '--json']);
    let expected = null, infoError = null;
    if (info.code !== 0) infoError = `aamopt info --json exited ${info.code}: ${why(info.stderr)}`;
    else {
      try { expected = expectedCounts(JSON.parse(info.stdout)); } catch (e) { infoError = `aamopt info --json: ${e.message}`; }
    }
    for (const mode of args.modes) {
      const c = { file, name: path.basename(file), mode, glb: path.join(out, `${stem}.${mode}.glb`),
                  png: path.join(out, `${stem}.${mode}.png`), expected, problems: [] };
      cases.push(c);
      if (infoError) { c.problems.push(infoError); continue; }
      // Never check, or show, a stale output.
      await rm(c.glb, { force: true });
      await rm(c.png, { force: true });
      const conv = run(args.aamopt, ['convert', file, c.glb, ...MODES[mode].flags]);
      if (conv.code !== 0) {
        const cmd = ['aamopt convert', ...MODES[mode].flags].join(' ');
        c.problems.push(`${cmd} exited ${conv.code}: ${why(conv.stderr)}`);
        continue;
      }
      c.converted = true;
      try {
        const v = await validateFile(c.glb);
        c.validator = v;
        if (v.errors || v.warnings) {
          c.problems.push(`validator: ${v.errors} errors, ${v.warnings} warnings: ${v.messages.join(' | ')}`);
        }
        const total = Object.values(expected).reduce((s, n) => s + n, 0);
        if (v.triangles !== null && v.triangles !== total) {
          c.problems.push(`validator counts ${v.triangles} triangles, the AAM file has ${total}`);
        }
        const ext = MODES[mode].extension;
        if (ext && !v.extensionsUsed.includes(ext)) {
          c.problems.push(`${ext} not in extensionsUsed (${v.extensionsUsed.join(', ') || 'none'}): not compressed`);
        }
      } catch (e) {
        c.problems.push(`validator could not read it: ${e && e.message ? e.message : e}`);
      }
    }
  }

  const converted = Date.now();
  const toLoad = cases.filter((c) => c.converted);
  let session = null;
  if (toLoad.length) {
    try {
      session = await openBrowser();
    } catch (e) {
      for (const c of toLoad) c.problems.push(`the browser did not start: ${firstLine(e.message)}`);
    }
  }
  if (session) {
    try {
      for (const c of toLoad) {
        const r = await session.load(c.glb, { screenshot: c.png });
        c.browser = r;
        const errors = r.log.filter((l) => l.startsWith('error'));
        if (errors.length) c.problems.push(`three.js: ${errors.slice(0, 3).join(' | ')}`);
        // Counted and drawn even after an error (a missing texture still
        // leaves the geometry to check).
        const diff = countDifferences(c.expected, r.perNode);
        if (diff) c.problems.push(`triangles per object differ: ${diff}`);
        if (r.blank) c.problems.push(`the frame is blank (${r.drawn} of ${r.pixels} pixels drawn; ${c.png})`);
      }
    } finally {
      await session.close();
    }
  }

  let passed = 0, failed = 0;
  for (const c of cases) {
    if (c.problems.length === 0) {
      passed++;
      const nodes = Object.keys(c.browser.perNode).length;
      const v = c.validator;
      // three.js's console warnings do not fail a file, but are shown.
      const warned = c.browser.log.length ? `; three.js: ${c.browser.log.slice(0, 3).join(' | ')}` : '';
      console.log(`ok   ${c.name} ${c.mode}: ${nodes} object${nodes === 1 ? '' : 's'}, ${c.browser.total} triangles; ` +
                  `validator 0 errors, 0 warnings (${v.infos} infos); ` +
                  `${(100 * c.browser.drawn / c.browser.pixels).toFixed(1)}% of the frame drawn${warned}`);
    } else {
      failed++;
      console.log(`FAIL ${c.file} ${c.mode} (${c.glb}): ${c.problems.join('; ')}`);
    }
  }
  const s = (a, b) => ((b - a) / 1000).toFixed(1);
  const now = Date.now();
  console.log(`files: ${files.length}, modes: ${args.modes.join(', ')}, time: ${s(started, now)} s ` +
              `(convert and validate ${s(started, converted)} s, browser ${s(converted, now)} s)`);
  // A temporary directory goes unless something failed: then it is the evidence.
  if (!args.out && !failed) await rm(out, { recursive: true, force: true });
  else console.log(`outputs and screenshots in ${out}`);
  // The closing line in the form CI reads.
  console.log(`web: ${passed} passed, ${failed} failed`);
  return failed ? 1 : 0;
}

process.exitCode = await main();
