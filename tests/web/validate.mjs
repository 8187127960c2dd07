#!/usr/bin/env node
// The Khronos glTF validator (npm gltf-validator, a library) on glb/gltf
// files: one JSON line per file, exit 1 when any file has an error or a
// warning (infos and hints are counted, not failed: the validator reports
// e.g. every extension it cannot check, such as Draco and meshopt, as info).
//
//   node validate.mjs FILE.glb|FILE.gltf...
//
// Also a module: run_checks.mjs calls validateFile() in-process.
import { readFile } from 'node:fs/promises';
import path from 'node:path';
import { pathToFileURL } from 'node:url';
import * as validator from 'gltf-validator';

const FIRST_MESSAGES = 5; // how many of the errors/warnings a result line quotes

// External resources (a .gltf's .bin, images) are read beside the file, as a
// viewer would fetch them; a missing one is the validator's IO error.
function resourcesBeside(file) {
  return async (uri) => readFile(path.resolve(path.dirname(file), decodeURIComponent(uri)));
}

export async function validateFile(file) {
  const bytes = new Uint8Array(await readFile(file));
  const report = await validator.validateBytes(bytes, {
    uri: path.basename(file),
    maxIssues: 0, // all of them: the counts must be the true ones
    writeTimestamp: false, // deterministic reports
    externalResourceFunction: resourcesBeside(file),
  });
  const issues = report.issues;
  const serious = issues.messages.filter((m) => m.severity <= 1); // 0 error, 1 warning
  return {
    file,
    errors: issues.numErrors,
    warnings: issues.numWarnings,
    infos: issues.numInfos,
    hints: issues.numHints,
    triangles: report.info ? report.info.totalTriangleCount ?? null : null,
    extensionsUsed: report.info ? report.info.extensionsUsed ?? [] : [],
    messages: serious.slice(0, FIRST_MESSAGES).map((m) =>
      `${m.severity === 0 ? 'error' : 'warning'} ${m.code}${m.pointer ? ' at ' + m.pointer : ''}` +
      `${m.offset !== undefined ? ' at byte ' + m.offset : ''}: ${m.message}`),
  };
}

async function main(files) {
  if (files.length === 0) {
    console.error('usage: node validate.mjs FILE.glb|FILE.gltf...');
    return 2;
  }
  let failed = false;
  for (const file of files) {
    let result;
    try {
      result = await validateFile(file);
    } catch (e) {
      // The validator rejects what it cannot even parse (not glTF/glb at all).
      result = { file, errors: 1, warnings: 0, messages: [`error: ${e && e.message ? e.message : e}`] };
    }
    if (result.errors > 0 || result.warnings > 0) failed = true;
    console.log(JSON.stringify(result));
  }
  return failed ? 1 : 0;
}

if (import.meta.url === pathToFileURL(process.argv[1]).href) {
  process.exitCode = await main(process.argv.slice(2));
}
