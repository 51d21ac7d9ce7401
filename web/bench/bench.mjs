#!/usr/bin/env node
// Decoding in WebAssembly: this package against draco3d's WASM decoder (npm), on the same
// meshes at the same quantization, in Node or (--browser chromium) in headless Chromium.
//
//   node bench/bench.mjs [--runs N] [--rate BYTES_PER_S] [--bits B] [--browser chromium] [MESH ...] [ASSET.gltf|.glb ...]
//
// Each mesh (.obj/.off/.ply/.stl; default: a set from ../shared/corpus/classic) is encoded
// with the native `gltf-transcode encode IN OUT.wmz --position-bits B` and, from the mesh
// that stream decodes to, with draco3d's encoder (Edgebreaker, positions only, B bits; speed
// 3 and 0, as Draco's cl7 and cl10). Printed per mesh: bytes, median decode time of each
// (positions and indices copied out to JS typed arrays) and the ratio Wavemesh / Draco, then
// over a connection throttled to --rate (server.mjs on 127.0.0.1): the time to the first
// level and to the complete mesh with Wavemesh (levels fetched by ranges and fed to the
// incremental decoder), and to the complete mesh with Draco (one fetch, one decode).
//
// glTF assets (default: a set from ../shared/corpus/gltf) are encoded with
// `gltf-transcode encode IN OUT.glb` at B position bits and the attribute bits below; every
// primitive's stream is decoded, and Draco gets each decoded primitive with every attribute
// the stream holds (the extension's `attributes` and `targets`; morph target displacements,
// which KHR_draco_mesh_compression cannot hold, go in as GENERIC so that both decoders do the
// same work), quantized as `gltf-transform draco` and gltf-transcode's own Draco path do:
// positions B bits, normals 10, texture coordinates 12, colours 8, everything else (tangents,
// weights, custom attributes) 12 as GENERIC; integer attributes (joints, normalized colours
// and texture coordinates) exactly, in both codecs. Each side's decode copies positions,
// indices and every attribute out to JS typed arrays (Draco's as three.js's DRACOLoader
// does: GetAttributeByUniqueId, GetAttributeDataArrayForAllPoints). The row is the sum over
// the asset's primitives. Draco's encoder merges equal vertices (as its glTF and JavaScript
// encoders do), so its mesh can have fewer vertices: the row shows both counts.
//
// Timing (bench/decoders.js): warm-up decodes of each (3, and 300 ms), then --runs rounds, each
// decoding with Wavemesh, Draco cl7 and Draco cl10 once (the first of them rotating), so that
// the machine's noise hits the three alike; the median of each is printed, and the geomean
// lines add the ratios of the fastest runs.
//
// --browser chromium: the same decode measurements in Debian's headless Chromium
// (/usr/bin/chromium, or $CHROMIUM; driven by playwright-core as test/browser.mjs does),
// on bench/page.html served by bench/chromium.mjs (cross-origin isolated, so that
// performance.now() is fine-grained). The preparation stays in Node as above; the page gets
// the very streams (fetched from the bench's folder) and decodes them with draco3d's
// draco_decoder.wasm and this package's dist/wavemesh_decoder.wasm, timed in the page with
// performance.now() by the same code as the Node mode. The throttled-connection columns are
// measured in the Node mode only. `npm run bench:chromium` runs this mode.
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { basename, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

import draco3d from 'draco3d';
import { createModule } from '../index.js';
import { corpus, runTranscoder } from '../demo/prepare.mjs';
import { readGltf } from '../test/gltf-read.mjs';
import { startServer } from '../server.mjs';
import { startChromium } from './chromium.mjs';
import { fetchRange } from '../three/index.js';
import { dracoDecode as dracoDecodeWith, shape, timeInterleaved } from './decoders.js';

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
const browser = option('--browser', null);
if (browser !== null && browser !== 'chromium') throw new Error(`--browser ${browser}: only chromium is supported`);
const classic = resolve(repo, '..', 'shared', 'corpus', 'classic');
const isGltf = (p) => /\.(gltf|glb)$/i.test(p);
const gltfAssets = args.length ? args.filter(isGltf) : ['Duck/Duck.glb', 'Avocado/Avocado.gltf', 'CesiumMan/CesiumMan.glb', 'Fox/Fox.gltf',
  '2CylinderEngine/2CylinderEngine.glb', 'BoomBoxWithAxes/BoomBoxWithAxes.gltf', 'SheenChair/SheenChair.gltf', 'ToyCar/ToyCar.gltf',
  'Lantern/Lantern.gltf', 'CesiumMilkTruck/CesiumMilkTruck.gltf', 'NormalTangentMirrorTest/NormalTangentMirrorTest.glb'].map((f) => join(corpus, f));
const meshes = args.length ? args.filter((p) => !isGltf(p)) : ['bunny-34834.off', 'horse-48485.ply', 'fandisk-7229.off', 'venus-original-50002.off', 'igea-8268.off',
  'dino.off', 'camel.off', 'elephant.obj'].map((f) => join(classic, f));

const encoderModule = await draco3d.createEncoderModule({});
const decoderModule = await draco3d.createDecoderModule({});

// Attribute quantization bits, the defaults of `gltf-transform draco` and of gltf-transcode
// (passed to gltf-transcode explicitly, so that both codecs use these numbers by construction).
const attributeBits = { normal: 10, texcoord: 12, color: 8, generic: 12 };

// The Draco attribute type of a glTF semantic, as gltf-transcode's Draco bridge and
// glTF-Transform map them; morph targets ("TARGET_...") and everything else are GENERIC.
function dracoSemantic(m, semantic) {
  if (semantic === 'NORMAL') return m.NORMAL;
  if (semantic.startsWith('TEXCOORD_')) return m.TEX_COORD;
  if (semantic.startsWith('COLOR_')) return m.COLOR;
  return m.GENERIC;
}

// Encodes positions, indices and `attributes` ({ semantic, componentType, components,
// normalized, array } as the Wavemesh decoder returns them, plus their glTF semantic) with
// draco3d at `speed`. Returns the stream and, per attribute, what the decoder needs to fetch
// it back ({ uniqueId, componentType, components }).
function dracoEncode(positions, indices, attributes, speed) {
  const m = encoderModule;
  const encoder = new m.Encoder();
  const builder = new m.MeshBuilder();
  const mesh = new m.Mesh();
  const n = positions.length / 3;
  builder.AddFacesToMesh(mesh, indices.length / 3, indices);
  builder.AddFloatAttribute(mesh, m.POSITION, n, 3, positions);
  const add = {
    5120: 'AddInt8Attribute', 5121: 'AddUInt8Attribute', 5122: 'AddInt16Attribute', 5123: 'AddUInt16Attribute',
    5125: 'AddUInt32Attribute', 5126: 'AddFloatAttribute',
  };
  const wanted = attributes.map((a) => {
    const id = builder[add[a.componentType]](mesh, dracoSemantic(m, a.semantic), n, a.components, a.array);
    if (id < 0) throw new Error(`draco3d refused attribute ${a.semantic}`);
    if (a.normalized) builder.SetNormalizedFlagForAttribute(mesh, id, true);
    return { uniqueId: id, componentType: a.componentType, components: a.components };
  });
  encoder.SetAttributeQuantization(m.POSITION, bits);
  encoder.SetAttributeQuantization(m.NORMAL, attributeBits.normal);
  encoder.SetAttributeQuantization(m.TEX_COORD, attributeBits.texcoord);
  encoder.SetAttributeQuantization(m.COLOR, attributeBits.color);
  encoder.SetAttributeQuantization(m.GENERIC, attributeBits.generic);
  encoder.SetSpeedOptions(speed, speed);
  encoder.SetEncodingMethod(m.MESH_EDGEBREAKER_ENCODING);
  const array = new m.DracoInt8Array();
  const length = encoder.EncodeMeshToDracoBuffer(mesh, array);
  if (length <= 0) throw new Error('draco3d could not encode the mesh');
  const bytes = new Uint8Array(length);
  for (let i = 0; i < length; i++) bytes[i] = array.GetValue(i);
  for (const o of [array, mesh, builder, encoder]) m.destroy(o);
  return { bytes, wanted };
}

// Decodes a Draco stream in Node (bench/decoders.js, which the Chromium page runs too).
const dracoDecode = (job) => dracoDecodeWith(decoderModule, job);

// The glTF semantic of every stream attribute id of a primitive's extension object: the
// `attributes` map, and `targets` as TARGET_<k>_<semantic>.
function streamSemantics(extension) {
  const byId = new Map();
  for (const [semantic, id] of Object.entries(extension.attributes ?? {})) byId.set(id, semantic);
  (extension.targets ?? []).forEach((target, k) => {
    for (const [semantic, id] of Object.entries(target)) byId.set(id, `TARGET_${k}_${semantic}`);
  });
  return byId;
}

const dir = mkdtempSync(join(tmpdir(), 'wavemesh-web-bench-'));
const server = await startServer({ port: 0, assets: dir });
const wasm = await createModule();
await (await fetch(`${server.url}/__log`)).text();  // the first fetch of a process sets up its HTTP client

// measure({ name, wm: [stream, ...], d7: [{ bytes, wanted }, ...], d10: [...] }): the
// interleaved median decode times of one asset (one call decodes all its streams) and the
// shape of what each decoder output, here in Node or in the Chromium page.
let chromium = null;
let measure;
let runtime;
if (browser === 'chromium') {
  chromium = await startChromium(dir);
  runtime = chromium.version;
  measure = async ({ name, wm, d7, d10 }) => {
    const put = (suffix) => (s, i) => {
      const path = `${name}.${i}.${suffix}`;
      writeFileSync(join(dir, path), s.bytes ?? s);
      return { path, wanted: s.wanted ?? [] };
    };
    return chromium.measure({ runs, wm: wm.map(put('wm')).map((s) => s.path), d7: d7.map(put('cl7.drc')), d10: d10.map(put('cl10.drc')) });
  };
} else {
  runtime = `Node ${process.version} (V8 ${process.versions.v8})`;
  measure = async ({ wm, d7, d10 }) => {
    const [a, b, c] = timeInterleaved([
      () => wm.map((s) => wasm.decode(s)), () => d7.map(dracoDecode), () => d10.map(dracoDecode)], runs);
    const result = (t) => ({ ms: t.ms, times: t.times, shape: shape(t.out) });
    return { wm: result(a), d7: result(b), d10: result(c) };
  };
}
console.log(`decode times measured in ${runtime}`);
const rows = [];
const gltfRows = [];
try {
  for (const path of meshes) {
    const name = basename(path).replace(/\.[^.]+$/, '');
    runTranscoder(['encode', path, join(dir, `${name}.wmz`), '--position-bits', String(bits)]);
    const stream = new Uint8Array(readFileSync(join(dir, `${name}.wmz`)));
    const info = wasm.readInfo(stream);
    const full = wasm.decode(stream);
    const draco7 = dracoEncode(full.positions, full.indices, [], 3).bytes;
    const draco10 = dracoEncode(full.positions, full.indices, [], 0).bytes;
    writeFileSync(join(dir, `${name}.drc`), draco10);
    const t = await measure({ name, wm: [stream], d7: [{ bytes: draco7 }], d10: [{ bytes: draco10 }] });
    if (t.d10.shape[0].triangles !== full.triangleCount) throw new Error(`${name}: Draco decoded ${t.d10.shape[0].triangles} triangles, expected ${full.triangleCount}`);
    if (t.wm.shape[0].triangles !== full.triangleCount) throw new Error(`${name}: Wavemesh decoded ${t.wm.shape[0].triangles} triangles, expected ${full.triangleCount}`);
    const timing = { wmMs: t.wm.ms, d7Ms: t.d7.ms, d10Ms: t.d10.ms, wmTimes: t.wm.times, d7Times: t.d7.times, d10Times: t.d10.times };
    const base = {
      name, vertices: full.vertexCount, triangles: full.triangleCount, levels: info.levels.length,
      bytes: stream.length, draco7: draco7.length, draco10: draco10.length, ...timing, level0: info.levels[0].bytes,
    };
    const line = (r) => `${name.padEnd(24)} ${String(r.vertices).padStart(7)} v ${String(r.levels).padStart(3)} levels | bytes wm ${String(r.bytes).padStart(7)} `
      + `draco cl7 ${String(r.draco7).padStart(7)} cl10 ${String(r.draco10).padStart(7)} (${(r.bytes / r.draco10).toFixed(3)}) | decode ms wm ${r.wmMs.toFixed(2)} `
      + `draco cl7 ${r.d7Ms.toFixed(2)} cl10 ${r.d10Ms.toFixed(2)} ratio wm/cl7 ${(r.wmMs / r.d7Ms).toFixed(2)} wm/cl10 ${(r.wmMs / r.d10Ms).toFixed(2)}`;
    if (chromium) {
      rows.push(base);
      console.log(line(base));
      continue;
    }

    // Over the throttled connection (Node mode only).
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
    dracoDecode({ bytes: drc });
    const dracoComplete = performance.now() - t1;
    const r = { ...base, first, complete, dracoComplete };
    rows.push(r);
    console.log(`${line(r)} | @${(rate / 1024).toFixed(0)} KB/s first level ${r.first.toFixed(0)} ms (${r.level0} B), complete ${r.complete.toFixed(0)} ms; `
      + `draco complete ${r.dracoComplete.toFixed(0)} ms`);
  }
  for (const path of gltfAssets) {
    const name = basename(path).replace(/\.[^.]+$/, '');
    runTranscoder(['encode', path, join(dir, `${name}.glb`), '--position-bits', String(bits), '--normal-bits', String(attributeBits.normal),
      '--texcoord-bits', String(attributeBits.texcoord), '--color-bits', String(attributeBits.color), '--generic-bits', String(attributeBits.generic)]);
    const gltf = readGltf(join(dir, `${name}.glb`));
    const streams = [];
    for (const m of gltf.json.meshes ?? []) {
      for (const p of m.primitives) {
        const e = p.extensions?.EXT_wavemesh_compression;
        if (!e) continue;
        const v = gltf.json.bufferViews[e.bufferView];
        const b = gltf.buffers[v.buffer];
        streams.push({ bytes: new Uint8Array(b.buffer, b.byteOffset + (v.byteOffset ?? 0), v.byteLength).slice(), semantics: streamSemantics(e) });
      }
    }
    const decoded = streams.map((st) => wasm.decode(st.bytes));
    // Every attribute of every stream, with its semantic (ids the extension does not name are
    // still encoded, as GENERIC: the Wavemesh decoder decodes them too).
    const attributesOf = (d, st) => d.attributes.map((a) => ({ ...a, semantic: st.semantics.get(a.id) ?? `ID_${a.id}` }));
    const inputs = decoded.map((d, i) => attributesOf(d, streams[i]));
    const d7 = decoded.map((d, i) => dracoEncode(d.positions, d.indices, inputs[i], 3));
    const d10 = decoded.map((d, i) => dracoEncode(d.positions, d.indices, inputs[i], 0));
    const sum = (xs) => xs.reduce((a, b) => a + b, 0);
    const t = await measure({ name, wm: streams.map((st) => st.bytes), d7, d10 });
    t.d10.shape.forEach((d, i) => {
      if (d.attributes !== inputs[i].length) throw new Error(`${name}: primitive ${i}: Draco decoded ${d.attributes} attributes, expected ${inputs[i].length}`);
    });
    t.wm.shape.forEach((d, i) => {
      if (d.triangles !== decoded[i].triangleCount || d.attributes !== inputs[i].length) throw new Error(`${name}: primitive ${i}: Wavemesh decoded another mesh`);
    });
    const attributes = [...new Set(inputs.flat().map((a) => a.semantic))].sort();
    const r = {
      name, gltf: true, primitives: streams.length, vertices: sum(decoded.map((d) => d.vertexCount)), attributes,
      bytes: sum(streams.map((x) => x.bytes.length)), draco7: sum(d7.map((x) => x.bytes.length)), draco10: sum(d10.map((x) => x.bytes.length)),
      wmMs: t.wm.ms, d7Ms: t.d7.ms, d10Ms: t.d10.ms, wmTimes: t.wm.times, d7Times: t.d7.times, d10Times: t.d10.times,
      dracoVertices: sum(t.d10.shape.map((d) => d.vertices)),
      triangles: sum(decoded.map((d) => d.triangleCount)), dracoTriangles: sum(t.d10.shape.map((d) => d.triangles)),
    };
    gltfRows.push(r);
    // Draco drops the triangles that are degenerate on its grid; Wavemesh keeps every one.
    const triangles = r.dracoTriangles === r.triangles ? '' : ` ${r.triangles} t (Draco ${r.dracoTriangles})`;
    console.log(`${name.padEnd(24)} ${String(r.vertices).padStart(7)} v (Draco ${r.dracoVertices})${triangles} ${String(r.primitives).padStart(3)} prims | bytes wm ${String(r.bytes).padStart(7)} `
      + `draco cl7 ${String(r.draco7).padStart(7)} cl10 ${String(r.draco10).padStart(7)} (${(r.bytes / r.draco10).toFixed(3)}) | decode ms wm ${r.wmMs.toFixed(2)} `
      + `draco cl7 ${r.d7Ms.toFixed(2)} cl10 ${r.d10Ms.toFixed(2)} ratio wm/cl7 ${(r.wmMs / r.d7Ms).toFixed(2)} wm/cl10 ${(r.wmMs / r.d10Ms).toFixed(2)} | ${['POSITION', ...attributes].join(' ')}`);
  }
} finally {
  await chromium?.close();
  await server.close();
  rmSync(dir, { recursive: true, force: true });
}
const label = `[${chromium ? 'chromium' : 'node'}] `;
const geo = (f, list = rows) => Math.exp(list.reduce((s, r) => s + Math.log(f(r)), 0) / list.length);
// The same ratios of the fastest run of each, a second estimate: on a shared machine a decode
// that is preempted waits whole time slices (milliseconds), so the times of one decode are
// multimodal and a median can land in any mode; the fastest run is the decode unpreempted.
const fastest = (list) => {
  const min = (xs) => Math.min(...xs);
  return `(fastest runs: wm/draco-cl7 ${geo((r) => min(r.wmTimes) / min(r.d7Times), list).toFixed(3)}, wm/draco-cl10 ${geo((r) => min(r.wmTimes) / min(r.d10Times), list).toFixed(3)})`;
};
if (gltfRows.length) {
  console.log(`${label}geomean over ${gltfRows.length} glTF assets (every attribute in both; bits: position ${bits}, normal ${attributeBits.normal}, texcoord ${attributeBits.texcoord}, color ${attributeBits.color}, generic ${attributeBits.generic}; median of ${runs} runs): decode time wm/draco-cl7 ${geo((r) => r.wmMs / r.d7Ms, gltfRows).toFixed(3)}, `
    + `wm/draco-cl10 ${geo((r) => r.wmMs / r.d10Ms, gltfRows).toFixed(3)} ${fastest(gltfRows)}; size wm/draco-cl10 ${geo((r) => r.bytes / r.draco10, gltfRows).toFixed(3)}`);
}
if (rows.length) console.log(`${label}geomean over ${rows.length} meshes (${bits} bits, median of ${runs} runs): decode time wm/draco-cl7 ${geo((r) => r.wmMs / r.d7Ms).toFixed(3)}, `
  + `wm/draco-cl10 ${geo((r) => r.wmMs / r.d10Ms).toFixed(3)} ${fastest(rows)}; size wm/draco-cl10 ${geo((r) => r.bytes / r.draco10).toFixed(3)}`
  + (chromium ? '' : `; @${(rate / 1024).toFixed(0)} KB/s first level / complete ${geo((r) => r.first / r.complete).toFixed(3)}, `
    + `wm complete / draco complete ${geo((r) => r.complete / r.dracoComplete).toFixed(3)}`));
if (process.env.BENCH_JSON) writeFileSync(process.env.BENCH_JSON, JSON.stringify({ runtime, bits, runs, rate, rows, gltfRows }, null, 2));
