#!/usr/bin/env node
// Runs the Khronos glTF-Validator (npm package gltf-validator) on each file
// given and prints one summary line per file, plus its errors and warnings.
// Exit status: 0 when no file has errors, 1 when some file has, 2 on a usage or
// read error, 3 when the validator package is not installed.
//
//   node scripts/ci/validate_gltf.mjs [--quiet] FILE...
//
// The package is looked for in $VOLSKIN_VALIDATOR_DIR/node_modules, default
// build/tools/validator/node_modules (scripts/dev/install_validator.sh puts it there).
import fs from 'node:fs';
import path from 'node:path';
import { createRequire } from 'node:module';
import { fileURLToPath } from 'node:url';

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..', '..');
const dir = process.env.VOLSKIN_VALIDATOR_DIR || path.join(root, 'build', 'tools', 'validator');

const args = process.argv.slice(2);
const quiet = args[0] === '--quiet';
const files = quiet ? args.slice(1) : args;
if (!files.length) {
  console.error('usage: node scripts/ci/validate_gltf.mjs [--quiet] FILE...');
  process.exit(2);
}

let validator;
try {
  validator = createRequire(path.join(path.resolve(dir), 'package.json'))('gltf-validator');
} catch (e) {
  console.error(`gltf-validator is not installed in ${dir}/node_modules ` +
                '(run scripts/dev/install_validator.sh or set VOLSKIN_VALIDATOR_DIR)');
  process.exit(3);
}

let failed = false;
for (const file of files) {
  let bytes;
  try {
    bytes = new Uint8Array(fs.readFileSync(file));
  } catch (e) {
    console.error(`${file}: cannot read: ${e.message}`);
    process.exit(2);
  }
  const report = await validator.validateBytes(bytes, {
    uri: path.basename(file),
    maxIssues: 0,  // no limit: count every error
    writeTimestamp: false,
    externalResourceFunction: (uri) =>
      fs.promises.readFile(path.join(path.dirname(file), decodeURIComponent(uri))),
  }).catch((e) => ({ rejected: e }));
  if (report.rejected) {
    console.log(`${file}: REJECTED: ${report.rejected}`);
    failed = true;
    continue;
  }
  const i = report.issues;
  console.log(`${file}: errors ${i.numErrors}, warnings ${i.numWarnings}, infos ${i.numInfos}, ` +
              `hints ${i.numHints}`);
  if (i.numErrors > 0) failed = true;
  if (quiet) continue;
  const counts = new Map();
  for (const m of i.messages) {
    if (m.severity > 1) continue;  // 0 error, 1 warning
    const key = `${m.severity === 0 ? 'error' : 'warning'} ${m.code}`;
    const seen = counts.get(key) || 0;
    counts.set(key, seen + 1);
    if (seen < 5) console.log(`  ${key} at ${m.pointer || m.offset || ''}: ${m.message}`);
  }
  for (const [key, n] of counts) if (n > 5) console.log(`  ... ${key}: ${n} in all`);
}
process.exit(failed ? 1 : 0);
