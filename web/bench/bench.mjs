#!/usr/bin/env node
// Decoding in WebAssembly: this package against draco3d's WASM decoder (npm), on the same
// meshes at the same quantization, in Node.
//
//   node bench/bench.mjs [--runs N] [--rate BYTES_PER_S] [--bits B] [MESH ...] [ASSET.gltf|.glb ...]
//
// Each mesh (.obj/.off/.ply/.stl; default: a set from ../shared/corpus/classic) is encoded
// with the native `gltf-transcode encode IN OUT.wmz --position-bits B` and, from the mesh
// that stream decodes to, with draco3d's encoder (Edgebreaker, positions only, B bits; speed
// 3 and 0, as Draco's cl7 and cl10). Printed per mesh: bytes, median decode time of each
// (positions and indices copied out to JS typed arrays) and the ratio Wavemesh / Draco, then
// over a connection throttled to --rate (server.mjs on 127.0.0.1): the time to the first
// level and to the complete mesh with Wavemesh (levels fetched by ranges and fed to the
// incremental decoder), and to the complete mesh with Draco (one fetch, one decode).
// glTF assets (default: a set from ../shared/corpus/gltf) are encoded with
// `gltf-transcode encode IN OUT.glb`; every primitive's stream is decoded, and Draco gets
// each decoded primitive (positions and triangles, as the stream holds) the same way; the
// row is the sum over the asset's primitives. Draco's encoder merges vertices of equal
// position (a positions-only stream has no seams to keep), so its mesh can have fewer
// vertices: the row shows both counts, and only where they agree are sizes like for like.
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { basename, join, resolve } from 'node:path';
import { performance } from 'node:perf_hooks';
import { fileURLToPath } from 'node:url';

import draco3d from 'draco3d';
import { createModule } from '../index.js';
import { corpus, runTranscoder } from '../demo/prepare.mjs';
import { readGltf } from '../test/gltf-read.mjs';
import { startServer } from '../server.mjs';
import { fetchRange } from '../three/index.js';

const repo = resolve(fileURLToPath(new URL('../..', import.meta.url)));
const args = process.argv.slice(2);
const option = (name, fallback) => {
  const i = args.indexOf(name);
  if (i < 0) return fallback;
  const v = args[i + 1];
  args.splice(i, 2);
  return v;
};
const runs = Number(option('--runs', 11));
const rate = Number(option('--rate', 262144));
const bits = Number(option('--bits', 14));
const classic = resolve(repo, '..', 'shared', 'corpus', 'classic');
const isGltf = (p) => /\.(gltf|glb)$/i.test(p);
const gltfAssets = args.length ? args.filter(isGltf) : ['Duck/Duck.glb', 'Avocado/Avocado.gltf', 'CesiumMan/CesiumMan.glb', 'Fox/Fox.gltf',
  '2CylinderEngine/2CylinderEngine.glb', 'BoomBoxWithAxes/BoomBoxWithAxes.gltf', 'SheenChair/SheenChair.gltf', 'ToyCar/ToyCar.gltf',
  'Lantern/Lantern.gltf', 'CesiumMilkTruck/CesiumMilkTruck.gltf', 'NormalTangentMirrorTest/NormalTangentMirrorTest.glb'].map((f) => join(corpus, f));
const meshes = args.length ? args.filter((p) => !isGltf(p)) : ['bunny-34834.off', 'horse-48485.ply', 'fandisk-7229.off', 'venus-original-50002.off', 'igea-8268.off',
  'dino.off', 'camel.off', 'elephant.obj'].map((f) => join(classic, f));

const median = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];
function time(fn) {
  const t = [];
  let out = fn();  // warm-up
  fn();
  for (let r = 0; r < runs; r++) {
    const s = performance.now();
    out = fn();
    t.push(performance.now() - s);
  }
  return { ms: median(t), out };
}

const encoderModule = await draco3d.createEncoderModule({});
const decoderModule = await draco3d.createDecoderModule({});

function dracoEncode(positions, indices, speed) {
  const m = encoderModule;
  const encoder = new m.Encoder();
  const builder = new m.MeshBuilder();
  const mesh = new m.Mesh();
  builder.AddFacesToMesh(mesh, indices.length / 3, indices);
  builder.AddFloatAttributeToMesh(mesh, m.POSITION, positions.length / 3, 3, positions);
  encoder.SetAttributeQuantization(m.POSITION, bits);
  encoder.SetSpeedOptions(speed, speed);
  encoder.SetEncodingMethod(m.MESH_EDGEBREAKER_ENCODING);
  const array = new m.DracoInt8Array();
  const length = encoder.EncodeMeshToDracoBuffer(mesh, array);
  if (length <= 0) throw new Error('draco3d could not encode the mesh');
  const bytes = new Uint8Array(length);
  for (let i = 0; i < length; i++) bytes[i] = array.GetValue(i);
  for (const o of [array, mesh, builder, encoder]) m.destroy(o);
  return bytes;
}

// Decodes a Draco stream to positions and indices in JS typed arrays.
function dracoDecode(bytes) {
  const m = decoderModule;
  const decoder = new m.Decoder();
  const mesh = new m.Mesh();
  const status = decoder.DecodeArrayToMesh(bytes, bytes.length, mesh);
  if (!status.ok()) throw new Error(`draco3d: ${status.error_msg()}`);
  const points = mesh.num_points();
  const faces = mesh.num_faces();
  const attribute = decoder.GetAttribute(mesh, decoder.GetAttributeId(mesh, m.POSITION));
  const pBytes = points * 12;
  const pPtr = m._malloc(pBytes);
  decoder.GetAttributeDataArrayForAllPoints(mesh, attribute, m.DT_FLOAT32, pBytes, pPtr);
  const positions = new Float32Array(m.HEAPF32.buffer, pPtr, points * 3).slice();
  m._free(pPtr);
  const iBytes = faces * 12;
  const iPtr = m._malloc(iBytes);
  decoder.GetTrianglesUInt32Array(mesh, iBytes, iPtr);
  const indices = new Uint32Array(m.HEAPU32.buffer, iPtr, faces * 3).slice();
  m._free(iPtr);
  m.destroy(mesh);
  m.destroy(decoder);
  return { positions, indices };
}

const dir = mkdtempSync(join(tmpdir(), 'wavemesh-web-bench-'));
const server = await startServer({ port: 0, assets: dir });
const wasm = await createModule();
await (await fetch(`${server.url}/__log`)).text();  // the first fetch of a process sets up its HTTP client
const rows = [];
const gltfRows = [];
try {
  for (const path of meshes) {
    const name = basename(path).replace(/\.[^.]+$/, '');
    runTranscoder(['encode', path, join(dir, `${name}.wmz`), '--position-bits', String(bits)]);
    const stream = new Uint8Array(readFileSync(join(dir, `${name}.wmz`)));
    const info = wasm.readInfo(stream);
    const full = wasm.decode(stream);
    const draco7 = dracoEncode(full.positions, full.indices, 3);
    const draco10 = dracoEncode(full.positions, full.indices, 0);
    writeFileSync(join(dir, `${name}.drc`), draco10);
    const wm = time(() => wasm.decode(stream));
    const d7 = time(() => dracoDecode(draco7));
    const d10 = time(() => dracoDecode(draco10));
    if (d10.out.indices.length !== full.indices.length) throw new Error(`${name}: Draco decoded ${d10.out.indices.length / 3} triangles, expected ${full.triangleCount}`);

    // Over the throttled connection.
    const url = `${server.url}/throttle/${rate}/assets/${name}.wmz`;
    const t0 = performance.now();
    const decoder = wasm.createStreamDecoder();
    let first = null;
    // As the plugin does: level k + 1 is requested while level k is decoded.
    const starts = info.levels.map((_, k) => info.levels.slice(0, k).reduce((a, l) => a + l.bytes, 0));
    const range = (k) => fetchRange(url, starts[k], starts[k] + info.levels[k].bytes);
    let next = range(0);
    for (let k = 0; k < info.levels.length; k++) {
      const bytes = await next;
      if (k + 1 < info.levels.length) next = range(k + 1);
      const levels = decoder.feed(bytes);
      if (first === null && levels.length) first = performance.now() - t0;
    }
    decoder.finish();
    const complete = performance.now() - t0;
    decoder.dispose();
    const t1 = performance.now();
    const drc = new Uint8Array(await (await fetch(`${server.url}/throttle/${rate}/assets/${name}.drc`)).arrayBuffer());
    dracoDecode(drc);
    const dracoComplete = performance.now() - t1;
    rows.push({
      name, vertices: full.vertexCount, triangles: full.triangleCount, levels: info.levels.length,
      bytes: stream.length, draco7: draco7.length, draco10: draco10.length,
      wmMs: wm.ms, d7Ms: d7.ms, d10Ms: d10.ms, first, complete, dracoComplete, level0: info.levels[0].bytes,
    });
    const r = rows.at(-1);
    console.log(`${name.padEnd(24)} ${String(r.vertices).padStart(7)} v ${String(r.levels).padStart(3)} levels | bytes wm ${String(r.bytes).padStart(7)} `
      + `draco cl7 ${String(r.draco7).padStart(7)} cl10 ${String(r.draco10).padStart(7)} (${(r.bytes / r.draco10).toFixed(3)}) | decode ms wm ${r.wmMs.toFixed(2)} `
      + `draco cl7 ${r.d7Ms.toFixed(2)} cl10 ${r.d10Ms.toFixed(2)} ratio wm/cl7 ${(r.wmMs / r.d7Ms).toFixed(2)} wm/cl10 ${(r.wmMs / r.d10Ms).toFixed(2)} | `
      + `@${(rate / 1024).toFixed(0)} KB/s first level ${r.first.toFixed(0)} ms (${r.level0} B), complete ${r.complete.toFixed(0)} ms; draco complete ${r.dracoComplete.toFixed(0)} ms`);
  }
  for (const path of gltfAssets) {
    const name = basename(path).replace(/\.[^.]+$/, '');
    runTranscoder(['encode', path, join(dir, `${name}.glb`), '--position-bits', String(bits)]);
    const gltf = readGltf(join(dir, `${name}.glb`));
    const streams = [];
    for (const m of gltf.json.meshes ?? []) {
      for (const p of m.primitives) {
        const e = p.extensions?.EXT_wavemesh_compression;
        if (!e) continue;
        const v = gltf.json.bufferViews[e.bufferView];
        const b = gltf.buffers[v.buffer];
        streams.push(new Uint8Array(b.buffer, b.byteOffset + (v.byteOffset ?? 0), v.byteLength).slice());
      }
    }
    const decoded = streams.map((st) => wasm.decode(st));
    const d7 = decoded.map((d) => dracoEncode(d.positions, d.indices, 3));
    const d10 = decoded.map((d) => dracoEncode(d.positions, d.indices, 0));
    const sum = (xs) => xs.reduce((a, b) => a + b, 0);
    const wm = time(() => streams.map((st) => wasm.decode(st)));
    const t7 = time(() => d7.map(dracoDecode));
    const t10 = time(() => d10.map(dracoDecode));
    const r = {
      name, gltf: true, primitives: streams.length, vertices: sum(decoded.map((d) => d.vertexCount)),
      bytes: sum(streams.map((x) => x.length)), draco7: sum(d7.map((x) => x.length)), draco10: sum(d10.map((x) => x.length)),
      wmMs: wm.ms, d7Ms: t7.ms, d10Ms: t10.ms, dracoVertices: sum(t10.out.map((d) => d.positions.length / 3)),
    };
    gltfRows.push(r);
    console.log(`${name.padEnd(24)} ${String(r.vertices).padStart(7)} v (Draco ${r.dracoVertices}) ${String(r.primitives).padStart(3)} prims | bytes wm ${String(r.bytes).padStart(7)} `
      + `draco cl7 ${String(r.draco7).padStart(7)} cl10 ${String(r.draco10).padStart(7)} (${(r.bytes / r.draco10).toFixed(3)}) | decode ms wm ${r.wmMs.toFixed(2)} `
      + `draco cl7 ${r.d7Ms.toFixed(2)} cl10 ${r.d10Ms.toFixed(2)} ratio wm/cl7 ${(r.wmMs / r.d7Ms).toFixed(2)} wm/cl10 ${(r.wmMs / r.d10Ms).toFixed(2)}`);
  }
} finally {
  await server.close();
  rmSync(dir, { recursive: true, force: true });
}
const geo = (f, list = rows) => Math.exp(list.reduce((s, r) => s + Math.log(f(r)), 0) / list.length);
if (gltfRows.length) {
  console.log(`geomean over ${gltfRows.length} glTF assets: decode time wm/draco-cl7 ${geo((r) => r.wmMs / r.d7Ms, gltfRows).toFixed(3)}, `
    + `wm/draco-cl10 ${geo((r) => r.wmMs / r.d10Ms, gltfRows).toFixed(3)}; size wm/draco-cl10 ${geo((r) => r.bytes / r.draco10, gltfRows).toFixed(3)}`);
}
if (rows.length) console.log(`geomean over ${rows.length} meshes (${bits} bits, median of ${runs} runs): decode time wm/draco-cl7 ${geo((r) => r.wmMs / r.d7Ms).toFixed(3)}, `
  + `wm/draco-cl10 ${geo((r) => r.wmMs / r.d10Ms).toFixed(3)}; size wm/draco-cl10 ${geo((r) => r.bytes / r.draco10).toFixed(3)}; `
  + `@${(rate / 1024).toFixed(0)} KB/s first level / complete ${geo((r) => r.first / r.complete).toFixed(3)}, wm complete / draco complete ${geo((r) => r.complete / r.dracoComplete).toFixed(3)}`);
if (process.env.BENCH_JSON) writeFileSync(process.env.BENCH_JSON, JSON.stringify({ bits, runs, rate, rows, gltfRows }, null, 2));
