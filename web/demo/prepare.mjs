#!/usr/bin/env node
// Encodes corpus assets (../shared/corpus/gltf beside the checkout) with the native
// gltf-transcode into a folder the server serves as /assets/, and writes index.json there.
// Without the corpus it encodes the project's own samples/gltf/uv-sphere.gltf.
//
//   node demo/prepare.mjs [OUT_DIR]        (default build/demo-assets)
// Environment: GLTF_TRANSCODE (default ../build/transcoder/gltf-transcode), WAVEMESH_CORPUS.
import { execFileSync } from 'node:child_process';
import { cpSync, existsSync, mkdirSync, readdirSync, writeFileSync } from 'node:fs';
import { basename, dirname, extname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

const web = resolve(fileURLToPath(new URL('..', import.meta.url)));
const repo = resolve(web, '..');
export const transcoder = process.env.GLTF_TRANSCODE ?? join(repo, 'build', 'transcoder', 'gltf-transcode');
export const corpus = process.env.WAVEMESH_CORPUS ?? resolve(repo, '..', 'shared', 'corpus', 'gltf');

export function runTranscoder(args) {
  if (!existsSync(transcoder)) throw new Error(`${transcoder} is missing: build it (cmake --build build --target gltf-transcode)`);
  return execFileSync(transcoder, args, { encoding: 'utf8', stdio: ['ignore', 'pipe', 'pipe'] });
}

/**
 * Copies a corpus asset's folder into `out/<name>/` (so that its images stay beside it) and
 * encodes `file` there as `<stem>.wavemesh.<ext>` (and with `fallback`, `.fallback` too).
 * Returns the paths written, relative to `out`.
 */
export function encodeAsset(out, name, file, { ext = extname(file), fallback = false, codec = 'wavemesh', suffix } = {}) {
  const from = join(corpus, name);
  const dir = join(out, name);
  mkdirSync(dir, { recursive: true });
  cpSync(from, dir, { recursive: true });
  const stem = basename(file, extname(file));
  const tag = suffix ?? (codec === 'draco' ? 'draco' : fallback ? 'fallback' : 'wavemesh');
  const target = `${stem}.${tag}${ext}`;
  const args = ['encode', join(dir, file), join(dir, target)];
  if (fallback) args.push('--fallback');
  if (codec !== 'wavemesh') args.push('--codec', codec);
  runTranscoder(args);
  return `${name}/${target}`;
}

export const DEMO_ASSETS = [
  ['Duck', 'Duck.glb', {}],
  ['Duck', 'Duck.glb', { fallback: true }],
  ['Avocado', 'Avocado.gltf', {}],
  ['CesiumMan', 'CesiumMan.glb', {}],
  ['Fox', 'Fox.gltf', {}],
  ['2CylinderEngine', '2CylinderEngine.glb', {}],
];

export function prepareDemo(out) {
  mkdirSync(out, { recursive: true });
  const list = [];
  if (existsSync(corpus)) {
    for (const [name, file, options] of DEMO_ASSETS) {
      if (!existsSync(join(corpus, name, file))) continue;
      list.push({ name: `${name}${options.fallback ? ' (fallback)' : ''}`, url: `/assets/${encodeAsset(out, name, file, options)}` });
    }
  } else {
    const dir = join(out, 'uv-sphere');
    mkdirSync(dir, { recursive: true });
    runTranscoder(['encode', join(repo, 'samples', 'gltf', 'uv-sphere.gltf'), join(dir, 'uv-sphere.glb')]);
    list.push({ name: 'uv-sphere', url: '/assets/uv-sphere/uv-sphere.glb' });
  }
  writeFileSync(join(out, 'index.json'), JSON.stringify(list, null, 2));
  return list;
}

if (process.argv[1] && resolve(process.argv[1]) === fileURLToPath(import.meta.url)) {
  const out = resolve(process.argv[2] ?? join(web, 'build', 'demo-assets'));
  const list = prepareDemo(out);
  console.log(`demo assets in ${out}: ${list.map((a) => a.name).join(', ')}`);
}
