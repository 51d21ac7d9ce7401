// Node tests of the glTF-Transform extension (gltf-transform/index.js) against the native
// gltf-transcode, on the samples of samples/gltf and every asset of the shared glTF corpus
// (../shared/corpus/gltf or $WAVEMESH_CORPUS/gltf; skipped with a message when absent, unless
// WAVEMESH_REQUIRE_CORPUS=1):
//   (a) a file gltf-transcode encode wrote, read by glTF-Transform with the extension, has the
//       triangles and attributes (exactly) of gltf-transcode decode's output of that file;
//   (b) the input read plain and written with wavemesh() holds the same streams, byte for
//       byte, as gltf-transcode encode writes, and gltf-transcode decode gives the same data;
//   (c) prune(), dedup(), resample(), then wavemesh(): the Khronos validator (tools/validator)
//       finds no error the input lacks.
// Plus the encode() API and the extension's errors on bad input.
import assert from 'node:assert/strict';
import { execFileSync, spawnSync } from 'node:child_process';
import { existsSync, mkdirSync, mkdtempSync, readdirSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { basename, extname, join, resolve } from 'node:path';
import { after, before, describe, test } from 'node:test';
import { fileURLToPath } from 'node:url';

import { Logger, NodeIO } from '@gltf-transform/core';
import { ALL_EXTENSIONS } from '@gltf-transform/extensions';
import { dedup, prune, resample } from '@gltf-transform/functions';
import draco3d from 'draco3d';

import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';

import { decode, encode, Quantization, WavemeshError } from '../index.js';
import { WavemeshExtension } from '../three/index.js';
import { EXTWavemeshCompression, wavemesh, wavemeshDependencies } from '../gltf-transform/index.js';
import { transcoder } from '../demo/prepare.mjs';
import { readGltf } from './gltf-read.mjs';

const repo = resolve(fileURLToPath(new URL('../..', import.meta.url)));
const corpus = join(process.env.WAVEMESH_CORPUS ?? join(repo, '..', 'shared', 'corpus'), 'gltf');
const validatorDir = join(repo, 'tools', 'validator');
const NAME = 'EXT_wavemesh_compression';

function inputs() {
  const list = [];
  const samples = join(repo, 'samples', 'gltf');
  for (const f of readdirSync(samples).sort()) if (/\.(gltf|glb)$/.test(f)) list.push(join(samples, f));
  if (existsSync(corpus)) {
    for (const d of readdirSync(corpus).sort()) {
      const dir = join(corpus, d);
      if (!existsSync(dir) || !readdirSync(dir).length) continue;
      for (const f of readdirSync(dir).sort()) if (/\.(gltf|glb)$/.test(f)) list.push(join(dir, f));
    }
  } else if (process.env.WAVEMESH_REQUIRE_CORPUS === '1') {
    throw new Error(`the glTF corpus is missing at ${corpus} and WAVEMESH_REQUIRE_CORPUS=1`);
  } else {
    console.log(`# gltf-transform tests: no glTF corpus at ${corpus}; the samples only`);
  }
  return list;
}

const haveTranscoder = existsSync(transcoder);
if (!haveTranscoder) console.log(`# gltf-transform tests: ${transcoder} is missing; the tests against it are skipped`);
const assets = inputs();

let dir;
let io; // with the extension (and every extension glTF-Transform knows)
let plain; // every extension but this one
const logger = new Logger(Logger.Verbosity.ERROR);

function transcode(...args) {
  execFileSync(transcoder, [...args, '--quiet'], { stdio: ['ignore', 'ignore', 'pipe'] });
}

// Every primitive's data: [{ where, mode, indices, attributes: {semantic: array}, targets }].
function primitives(doc) {
  const out = [];
  doc.getRoot().listMeshes().forEach((mesh, m) => {
    mesh.listPrimitives().forEach((prim, p) => {
      const data = (a) => (a ? Array.from(a.getArray()) : null);
      out.push({
        where: `/meshes/${m}/primitives/${p}`,
        mode: prim.getMode(),
        indices: data(prim.getIndices()),
        attributes: Object.fromEntries(prim.listSemantics().map((s) => [s, {
          componentType: prim.getAttribute(s).getComponentType(),
          normalized: prim.getAttribute(s).getNormalized(),
          type: prim.getAttribute(s).getType(),
          array: prim.getAttribute(s).getArray(),
        }])),
        targets: prim.listTargets().map((t) => Object.fromEntries(t.listSemantics().map((s) => [s, t.getAttribute(s).getArray()]))),
      });
    });
  });
  return out;
}

function assertSamePrimitives(actual, expected, what) {
  assert.equal(actual.length, expected.length, `${what}: primitive count`);
  for (let i = 0; i < actual.length; i++) {
    const a = actual[i];
    const e = expected[i];
    const where = `${what} ${e.where}`;
    assert.equal(a.mode, e.mode, `${where}: mode`);
    assert.deepEqual(a.indices, e.indices, `${where}: indices`);
    assert.deepEqual(Object.keys(a.attributes).sort(), Object.keys(e.attributes).sort(), `${where}: semantics`);
    for (const [s, x] of Object.entries(e.attributes)) {
      const y = a.attributes[s];
      assert.equal(y.componentType, x.componentType, `${where} ${s}: componentType`);
      assert.equal(y.normalized, x.normalized, `${where} ${s}: normalized`);
      assert.equal(y.type, x.type, `${where} ${s}: type`);
      assert.ok(Buffer.from(y.array.buffer, y.array.byteOffset, y.array.byteLength)
        .equals(Buffer.from(x.array.buffer, x.array.byteOffset, x.array.byteLength)), `${where} ${s}: values`);
    }
    assert.equal(a.targets.length, e.targets.length, `${where}: targets`);
    e.targets.forEach((t, k) => {
      assert.deepEqual(Object.keys(a.targets[k]).sort(), Object.keys(t).sort(), `${where} target ${k}: semantics`);
      for (const [s, x] of Object.entries(t)) {
        const y = a.targets[k][s];
        assert.ok(Buffer.from(y.buffer, y.byteOffset, y.byteLength).equals(Buffer.from(x.buffer, x.byteOffset, x.byteLength)),
          `${where} target ${k} ${s}: values`);
      }
    });
  }
}

// The streams of a .glb / .gltf gltf-transcode or this extension wrote, primitive by primitive.
function streams(path) {
  const g = readGltf(path);
  const out = [];
  for (const mesh of g.json.meshes ?? []) {
    for (const p of mesh.primitives) {
      const ext = p.extensions?.[NAME];
      if (!ext) { out.push(null); continue; }
      const v = g.json.bufferViews[ext.bufferView];
      const b = g.buffers[v.buffer];
      out.push({ bytes: Buffer.from(b.subarray(v.byteOffset ?? 0, (v.byteOffset ?? 0) + v.byteLength)), ext });
    }
  }
  return { json: g.json, list: out };
}

// A 1x1 PNG for the images the corpus leaves out (every missing one is a .png).
const PLACEHOLDER_PNG = Buffer.from('iVBORw0KGgoAAAANSUhEUgAAAAEAAAABCAQAAAC1HAwCAAAAC0lEQVR42mNkYAAAAAYAAjCB0C8AAAAASUVORK5CYII=', 'base64');

// Reads an input asset with `reader`; images missing from the corpus become a 1x1 PNG.
async function readInput(reader, path) {
  const jsonDoc = await reader.readAsJSON(path);
  for (const image of jsonDoc.json.images ?? []) {
    if (image.uri && jsonDoc.resources[image.uri] === null) jsonDoc.resources[image.uri] = new Uint8Array(PLACEHOLDER_PNG);
  }
  return reader.readJSON(jsonDoc);
}

// Whether glTF-Transform reads the input at all (it does not read every corpus asset); the
// reason when it does not.
const unreadable = new Map();
async function cannotRead(input) {
  if (!unreadable.has(input)) {
    try {
      await readInput(plain, input);
      unreadable.set(input, null);
    } catch (e) {
      unreadable.set(input, `glTF-Transform cannot read this input itself: ${e.message}`);
      console.log(`# gltf-transform tests: ${input}: ${unreadable.get(input)}`);
    }
  }
  return unreadable.get(input);
}

// .glb unless the document has several buffers (a GLB holds one).
const outputExtension = (doc) => (doc.getRoot().listBuffers().length > 1 ? 'gltf' : 'glb');

// A name for the outputs of one input.
const stem = (input, i) => `${i}-${basename(input, extname(input))}`;

before(async () => {
  dir = mkdtempSync(join(tmpdir(), 'wavemesh-gltf-transform-'));
  const dependencies = {
    ...(await wavemeshDependencies()),
    'draco3d.decoder': await draco3d.createDecoderModule(),
  };
  io = new NodeIO().setLogger(logger).setStrictResources(false)
    .registerExtensions([...ALL_EXTENSIONS, EXTWavemeshCompression]).registerDependencies(dependencies);
  plain = new NodeIO().setLogger(logger).setStrictResources(false)
    .registerExtensions(ALL_EXTENSIONS).registerDependencies(dependencies);
});
after(() => rmSync(dir, { recursive: true, force: true }));

describe('encode()', () => {
  const positions = new Float32Array([0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1]);
  const indices = new Uint32Array([0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3]);

  test('encodes a tetrahedron with an attribute, and the stream decodes to it', async () => {
    const uv = new Float32Array([0, 0, 1, 0, 0, 1, 1, 1]);
    const normal = new Float32Array([0, 0, 1, 1, 0, 0, 0, 1, 0, 0, 0, -1]);
    const r = await encode({
      positions, indices, attributes: [
        { id: 1, componentType: 5126, components: 2, quantization: Quantization.EXACT, array: uv },
        { id: 7, componentType: 5126, components: 3, quantization: Quantization.OCTAHEDRAL, bits: 12, array: normal },
      ],
    }, { positionBits: 16 });
    assert.ok(r.bytes instanceof Uint8Array);
    assert.equal(r.levels.reduce((s, l) => s + l.byteLength, 0), r.bytes.length);
    assert.equal(r.levels.at(-1).vertices, 4);
    assert.equal(r.levels.at(-1).triangles, 4);
    const d = await decode(r.bytes);
    assert.equal(d.vertexCount, 4);
    assert.deepEqual(d.attributes.map((a) => a.id), [1, 7]);
    // Exact attribute: the same set of (position, uv) pairs.
    const pairs = (p, t) => Array.from({ length: 4 }, (_, i) => `${p[3 * i]},${p[3 * i + 1]},${p[3 * i + 2]}:${t[2 * i]},${t[2 * i + 1]}`).sort();
    assert.deepEqual(pairs(d.positions, d.attributes[0].array), pairs(positions, uv));
  });

  test('bad input gives a WavemeshError with the codec status, never a trap', async () => {
    const bad = async (mesh, options, pattern) => {
      await assert.rejects(encode(mesh, options), (e) => e instanceof WavemeshError && e.codeName === 'INVALID_ARGUMENT' && pattern.test(e.message));
    };
    await bad({ positions, indices: new Uint32Array([0, 1, 9]) }, {}, /vertex 9/);
    await bad({ positions, indices: new Uint32Array([0, 1]) }, {}, /multiple of 3/);
    await bad({ positions, indices: new Uint32Array(0) }, {}, /no triangles/);
    await bad({ positions, indices }, { positionBits: 30 }, /bits/);
    await bad({ positions: [0, 0, 0], indices }, {}, /Float32Array/);
    await bad({ positions: new Float32Array([NaN, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1]), indices }, {}, /finite|NaN/i);
    await bad({ positions, indices, attributes: [{ id: 1, componentType: 5126, components: 3, quantization: 2, bits: 40, array: new Float32Array(12) }] }, {}, /bits/);
    await bad({ positions, indices, attributes: [{ id: 1, componentType: 5126, components: 2, array: new Float32Array(3) }] }, {}, /values/);
    await bad({ positions, indices, attributes: [{ id: 1, componentType: 5121, components: 2, array: new Float32Array(8) }] }, {}, /Uint8Array/);
    await bad({ positions, indices, attributes: [{ id: 1, componentType: 5126, components: 5, array: new Float32Array(20) }] }, {}, /components/);
    const ok = await encode({ positions, indices });
    assert.ok(ok.bytes.length > 0, 'the module still works after the errors');
  });
});

describe('EXTWavemeshCompression errors', () => {
  test('bad options and bad extension objects are reported clearly', async () => {
    assert.throws(() => wavemesh({ positionBits: 30 }), /positionBits must be 8\.\.24, not 30/);
    assert.throws(() => wavemesh({ normalBits: 1 }), /normalBits must be 0 \(exact\) or 2\.\.16/);
    assert.throws(() => wavemesh({ quality: 3 }), /unknown option "quality"/);
    const sample = join(repo, 'samples', 'gltf', 'uv-sphere.gltf');
    const doc = await plain.read(sample);
    await doc.transform(wavemesh());
    const glb = await io.writeBinary(doc);
    const jsonDoc = await io.binaryToJSON(glb);
    const broken = (edit) => {
      const copy = { json: structuredClone(jsonDoc.json), resources: jsonDoc.resources };
      edit(copy.json.meshes[0].primitives[0].extensions[NAME], copy.json);
      return io.readJSON(copy);
    };
    await assert.rejects(broken((e) => { e.bufferView = 99; }), /\/meshes\/0\/primitives\/0\/extensions\/EXT_wavemesh_compression\/bufferView is not a buffer view index/);
    await assert.rejects(broken((e) => { e.attributes.NORMAL = 42; }), /maps to stream id 42, which the stream does not hold/);
    await assert.rejects(broken((e) => { e.levels.pop(); }), /levels has \d+ entries, the stream \d+ levels/);
    await assert.rejects(broken((e, json) => { json.bufferViews[e.bufferView].byteLength -= 7; }), /is truncated: \d+ of \d+ levels are complete/);
    await assert.rejects(broken((e, json) => { json.accessors[json.meshes[0].primitives[0].attributes.NORMAL].componentType = 5121; }), /does not match stream id/);
  });
});

describe('the gltf-transform CLI with gltf-transform/config.mjs', { skip: !haveTranscoder && 'gltf-transcode is not built' }, () => {
  const cli = join(repo, 'web', 'node_modules', '@gltf-transform', 'cli', 'bin', 'cli.js');
  const config = join(repo, 'web', 'gltf-transform', 'config.mjs');
  const run = (...args) => spawnSync(process.execPath, [cli, ...args, '--config', config], { encoding: 'utf8' });

  test('the wavemesh command writes the streams gltf-transcode encode writes', () => {
    const input = join(repo, 'samples', 'gltf', 'morph-blob.glb');
    const out = join(dir, 'cli.glb');
    const native = join(dir, 'cli-native.glb');
    let r = run('wavemesh', input, out, '--position-bits', '12', '--normal-bits', '0');
    assert.equal(r.status, 0, r.stdout + r.stderr);
    transcode('encode', input, native, '--position-bits', '12', '--normal-bits', '0');
    const a = streams(out).list;
    const b = streams(native).list;
    assert.equal(a.length, 1);
    assert.ok(a[0].bytes.equals(b[0].bytes), 'the stream bytes differ');
    assert.ok(streams(out).json.extensionsRequired.includes(NAME));
    // Any command reads the extension: copy decodes and writes it again, here with fallback.
    r = run('copy', out, join(dir, 'cli-copy.glb'));
    assert.equal(r.status, 0, r.stdout + r.stderr);
    assert.ok(streams(join(dir, 'cli-copy.glb')).list[0], 'copy keeps the extension');
    r = run('wavemesh', input, join(dir, 'cli-bad.glb'), '--position-bits', '30');
    assert.notEqual(r.status, 0);
    assert.match(r.stdout + r.stderr, /positionBits must be 8\.\.24, not 30/);
  });
});

describe('the three.js plugin loads what the extension writes', () => {
  // GLTFLoader's FileLoader (data URIs) reports progress with ProgressEvent, which Node lacks.
  globalThis.ProgressEvent ??= class ProgressEvent extends Event {
    constructor(type, init = {}) {
      super(type);
      Object.assign(this, { lengthComputable: false, loaded: 0, total: 0, ...init });
    }
  };
  for (const name of ['morph-blob.glb', 'uv-sphere.gltf']) {
    test(name, async () => {
      const doc = await plain.read(join(repo, 'samples', 'gltf', name));
      await doc.transform(wavemesh());
      const glb = await io.writeBinary(doc);
      const loader = new GLTFLoader();
      let plugin;
      loader.register((parser) => (plugin = new WavemeshExtension(parser, { worker: false })));
      const gltf = await loader.parseAsync(glb.buffer.slice(glb.byteOffset, glb.byteOffset + glb.byteLength), '');
      await plugin.whenComplete();
      let mesh;
      gltf.scene.traverse((o) => { if (o.isMesh) mesh = o; });
      const ext = streams(await (async () => { const f = join(dir, `three-${name}.glb`); await io.write(f, doc); return f; })());
      const decoded = await decode(ext.list[0].bytes);
      assert.deepEqual(Array.from(mesh.geometry.attributes.position.array), Array.from(decoded.positions));
      assert.deepEqual(Array.from(mesh.geometry.index.array), Array.from(decoded.indices));
      const normal = decoded.attributes.find((a) => a.id === ext.list[0].ext.attributes.NORMAL);
      assert.deepEqual(Array.from(mesh.geometry.attributes.normal.array), Array.from(normal.array));
    });
  }
});

describe('glTF-Transform against gltf-transcode', { skip: !haveTranscoder && 'gltf-transcode is not built' }, () => {
  assets.forEach((input, i) => {
    const name = stem(input, i);
    const label = input.startsWith(repo) ? input.slice(repo.length + 1) : input;

    test(`(a) reads what gltf-transcode encode wrote: ${label}`, async (t) => {
      const why = await cannotRead(input);
      if (why) return t.skip(why);
      const encoded = join(dir, `${name}-native.glb`);
      const decoded = join(dir, `${name}-native-decoded.glb`);
      transcode('encode', input, encoded);
      transcode('decode', encoded, decoded);
      const ours = primitives(await io.read(encoded));
      const theirs = primitives(await plain.read(decoded));
      assertSamePrimitives(ours, theirs, label);
    });

    test(`(b) writes the streams gltf-transcode encode writes: ${label}`, async (t) => {
      const why = await cannotRead(input);
      if (why) return t.skip(why);
      // wavemesh() re-encodes every primitive, Draco ones included: gltf-transcode does so
      // with --replace-draco (by default it keeps a Draco primitive that Wavemesh would not
      // make smaller).
      const native = join(dir, `${name}-native-replaced.glb`);
      transcode('encode', input, native, '--replace-draco');
      const doc = await readInput(plain, input);
      await doc.transform(wavemesh());
      const written = join(dir, `${name}-js.${outputExtension(doc)}`);
      await io.write(written, doc);
      const a = streams(written);
      const b = streams(native);
      assert.equal(a.list.length, b.list.length, 'primitive count');
      const different = [];
      for (let k = 0; k < b.list.length; k++) {
        assert.equal(!!a.list[k], !!b.list[k], `primitive ${k}: compressed or not`);
        if (!b.list[k]) continue;
        assert.deepEqual(a.list[k].ext.attributes, b.list[k].ext.attributes, `primitive ${k}: attributes`);
        assert.deepEqual(a.list[k].ext.targets, b.list[k].ext.targets, `primitive ${k}: targets`);
        if (a.list[k].bytes.equals(b.list[k].bytes)) {
          assert.deepEqual(a.list[k].ext.levels, b.list[k].ext.levels, `primitive ${k}: levels`);
        } else {
          different.push(`primitive ${k} (${a.list[k].bytes.length} bytes, ${a.list[k].ext.levels.length} levels; native ${b.list[k].bytes.length} bytes, ${b.list[k].ext.levels.length} levels)`);
        }
      }
      if (b.list.some(Boolean)) {
        assert.ok(a.json.extensionsRequired.includes(NAME), 'the extension is required');
        assert.ok(a.json.extensionsUsed.includes(NAME), 'the extension is used');
      }
      const jsDecoded = join(dir, `${name}-js-decoded.glb`);
      const nativeDecoded = join(dir, `${name}-native-decoded2.glb`);
      transcode('decode', written, jsDecoded);
      transcode('decode', native, nativeDecoded);
      const ours = primitives(await plain.read(jsDecoded));
      const theirs = primitives(await plain.read(nativeDecoded));
      // The encoder makes the same choices in every build (WebAssembly with libc++, native
      // with libstdc++): the streams must be the native ones byte for byte.
      assert.deepEqual(different, [], `streams not byte-identical to gltf-transcode's`);
      assertSamePrimitives(ours, theirs, label);
    });

    test(`(c) prune, dedup, resample, wavemesh: no validator error the input lacks: ${label}`, async (t) => {
      const why = await cannotRead(input);
      if (why) return t.skip(why);
      if (!existsSync(join(validatorDir, 'node_modules', 'gltf-validator'))) {
        return t.skip(`the validator is not installed (cd ${validatorDir} && npm ci)`);
      }
      const out = join(dir, `${name}-c`);
      mkdirSync(out, { recursive: true });
      const write = async (file, ...transforms) => {
        const doc = await readInput(plain, input);
        if (!transforms.length) { // written uncompressed, as wavemesh() drops Draco too
          for (const e of doc.getRoot().listExtensionsUsed()) if (e.extensionName === 'KHR_draco_mesh_compression') e.dispose();
        }
        await doc.transform(prune(), dedup(), resample(), ...transforms);
        const path = join(out, `${file}.${file.endsWith('-gltf') ? 'gltf' : outputExtension(doc)}`);
        await (transforms.length ? io : plain).write(path, doc);
        return path;
      };
      const pipeline = await write(`${name}-pipeline`);
      const files = [await write(`${name}-gltf`, wavemesh()), await write(`${name}`, wavemesh()),
        await write(`${name}-fallback`, wavemesh({ fallback: true }))];
      const validate = (baseline, list) => spawnSync(process.execPath, [join(validatorDir, 'validate.mjs'),
        '--allow-missing-images', '--quiet', '--baseline', baseline, ...list], { encoding: 'utf8' });
      let r = validate(input, files);
      if (r.status !== 0) {
        // Some errors come from the pipeline itself (prune() drops attributes that
        // KHR_texture_transform still names): those that the same pipeline without the
        // extension has too are not this extension's.
        const p = validate(input, [pipeline]);
        assert.notEqual(p.status, 0, `validator (the same pipeline without the extension passes):\n${r.stdout}${r.stderr}`);
        t.diagnostic(`prune/dedup/resample alone add validator errors to this input:\n${p.stdout}`);
        r = validate(pipeline, files);
        assert.equal(r.status, 0, `validator, against the pipeline's output without the extension:\n${r.stdout}${r.stderr}`);
      }
      // The fallback file reads back with the extension to what it holds without it.
      assertSamePrimitives(primitives(await io.read(files[2])), primitives(await plain.read(files[2])), `${label} fallback`);
    });
  });
});
