// Runs the Khronos glTF-Validator (npm gltf-validator) on .gltf / .glb files and fails on any
// error. External resources are read relative to each file.
//
//   node tools/validator/validate.mjs [--allow-missing-images] [--quiet] [--baseline IN] FILE...
//
// --allow-missing-images: an image file that does not exist is reported but not counted as
// an error (the shared corpus leaves out large textures that its assets still name; their
// encoded outputs name them too). A missing buffer is always an error.
// --baseline IN: the files after it (up to the next --baseline) were made from IN. IN is
// validated too, and an error of a file counts only if IN does not have at least as many
// errors of that code: errors inherited from the input (some public sample assets have
// them) are listed but do not fail; errors a transcoder adds do.
// Exit status: 0 when no file has an error, 1 otherwise, 2 on a usage error.
import fs from 'node:fs';
import path from 'node:path';
import * as validator from 'gltf-validator';

const args = process.argv.slice(2);
let allowMissingImages = false;
let quiet = false;
const files = [];  // { file, baseline }
let baseline = null;
for (let i = 0; i < args.length; i++) {
  const a = args[i];
  if (a === '--allow-missing-images') allowMissingImages = true;
  else if (a === '--quiet') quiet = true;
  else if (a === '--baseline' && i + 1 < args.length) baseline = args[++i];
  else if (a.startsWith('--')) {
    console.error(`validate.mjs: unknown option ${a}`);
    process.exit(2);
  } else files.push({ file: a, baseline });
}
if (files.length === 0) {
  console.error('usage: node validate.mjs [--allow-missing-images] [--quiet] FILE...');
  process.exit(2);
}

const kSeverity = ['error', 'warning', 'info', 'hint'];
const kImage = /\.(png|jpe?g|webp|ktx2|gif|bmp)$/i;
let failed = 0;

// Validates one file; returns its messages with the severity this script gives them.
async function validate(file) {
  const missingImages = new Set();
  const report = await validator.validateBytes(new Uint8Array(fs.readFileSync(file)), {
    uri: path.basename(file),
    maxIssues: 100000,
    externalResourceFunction: (uri) =>
      new Promise((resolve, reject) => {
        const target = path.join(path.dirname(file), decodeURIComponent(uri));
        try {
          resolve(new Uint8Array(fs.readFileSync(target)));
        } catch (e) {
          if (kImage.test(uri) && !fs.existsSync(target)) missingImages.add(uri);
          reject(e.toString());
        }
      }),
  });
  return report.issues.messages.map((m) => {
    const missing =
      allowMissingImages && m.code === 'IO_ERROR' && /^\/images\//.test(m.pointer || '') &&
      [...missingImages].some((u) => m.message.includes(path.basename(decodeURIComponent(u))));
    return { ...m, severity: missing ? 2 : m.severity, note: missing ? ' (missing image, allowed)' : '' };
  });
}

function errorCounts(messages) {
  const counts = new Map();
  for (const m of messages) if (m.severity === 0) counts.set(m.code, (counts.get(m.code) || 0) + 1);
  return counts;
}

const baselines = new Map();  // file -> error counts by code
for (const { file, baseline: base } of files) {
  let messages;
  try {
    messages = await validate(file);
  } catch (e) {
    console.log(`${file}: the validator failed: ${e}`);
    failed++;
    continue;
  }
  let inherited = new Map();
  if (base) {
    if (!baselines.has(base)) baselines.set(base, errorCounts(await validate(base)));
    inherited = baselines.get(base);
  }
  const counts = errorCounts(messages);
  for (const m of messages) {
    if (m.severity === 0 && (inherited.get(m.code) || 0) >= counts.get(m.code)) {
      m.severity = 1;
      m.note = ' (also in the input: inherited)';
    }
  }
  const errors = messages.filter((m) => m.severity === 0);
  const warnings = messages.filter((m) => m.severity === 1);
  console.log(`${file}: ${errors.length} errors, ${warnings.length} warnings, ` +
              `${messages.length - errors.length - warnings.length} infos/hints`);
  // At most three messages of each code and severity, then a count.
  const shown = new Map();
  for (const m of messages) {
    if (quiet && m.severity > 1) continue;
    const key = `${m.severity} ${m.code}`;
    const n = (shown.get(key) || 0) + 1;
    shown.set(key, n);
    if (n <= 3) console.log(`  ${kSeverity[m.severity]} ${m.code} ${m.pointer || ''}: ${m.message}${m.note}`);
  }
  for (const [key, n] of shown) {
    if (n > 3) console.log(`  ... ${n} ${kSeverity[Number(key.split(' ')[0])]}s ${key.split(' ')[1]} in all`);
  }
  if (errors.length > 0) failed++;
}
console.log(`validated ${files.length} files: ${files.length - failed} passed, ${failed} failed`);
process.exit(failed > 0 ? 1 : 0);
