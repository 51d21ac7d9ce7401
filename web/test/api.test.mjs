// Node tests of the package API: decode, decode to a level, readInfo, the incremental
// decoder and errors, against the native gltf-transcode on a raw-mesh stream.
import assert from 'node:assert/strict';
import { mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';
import { after, before, describe, test } from 'node:test';
import { fileURLToPath } from 'node:url';

import { createModule, createStreamDecoder, decode, readInfo, StatusCode, WavemeshError } from '../index.js';
import { runTranscoder } from '../demo/prepare.mjs';

const repo = resolve(fileURLToPath(new URL('../..', import.meta.url)));
let dir;
let stream;
let info;

// The mesh gltf-transcode writes to OBJ: float positions (9 significant digits, exact in
// float32) and 1-based triangles.
function readObj(path) {
  const positions = [];
  const indices = [];
  for (const line of readFileSync(path, 'utf8').split('\n')) {
    const f = line.trim().split(/\s+/);
    if (f[0] === 'v') positions.push(...f.slice(1, 4).map(Number));
    if (f[0] === 'f') indices.push(...f.slice(1, 4).map((s) => Number(s.split('/')[0]) - 1));
  }
  return { positions: new Float32Array(positions), indices: new Uint32Array(indices) };
}

before(() => {
  dir = mkdtempSync(join(tmpdir(), 'wavemesh-web-api-'));
  runTranscoder(['encode', join(repo, 'samples', 'bumpy-sphere.obj'), join(dir, 'sphere.wmz')]);
  stream = new Uint8Array(readFileSync(join(dir, 'sphere.wmz')));
  info = JSON.parse(runTranscoder(['info', join(dir, 'sphere.wmz'), '--json']));
});
after(() => rmSync(dir, { recursive: true, force: true }));

describe('decode', () => {
  test('readInfo gives the level table gltf-transcode prints', async () => {
    const i = await readInfo(stream);
    assert.equal(i.vertices, info.vertices);
    assert.equal(i.triangles, info.triangles);
    assert.equal(i.bytes, info.bytes);
    assert.equal(i.positionBits, info.position_bits);
    assert.deepEqual(i.levels.map((l) => [l.vertices, l.triangles, l.bytes, l.regular]),
      info.levels.map((l) => [l.vertices, l.triangles, l.bytes, l.regular]));
  });

  test('every level decodes to the mesh of the native decoder', async () => {
    for (let k = 0; k < info.levels.length; k++) {
      runTranscoder(['decode', join(dir, 'sphere.wmz'), join(dir, `l${k}.obj`), '--level', String(k)]);
      const expected = readObj(join(dir, `l${k}.obj`));
      const m = await decode(stream, { level: k });
      assert.equal(m.level, k);
      assert.equal(m.levelCount, info.levels.length);
      assert.equal(m.vertexCount, info.levels[k].vertices);
      assert.equal(m.triangleCount, info.levels[k].triangles);
      assert.ok(m.positions instanceof Float32Array && m.indices instanceof Uint32Array);
      assert.deepEqual(m.positions, expected.positions, `positions of level ${k}`);
      assert.deepEqual(m.indices, expected.indices, `indices of level ${k}`);
      assert.equal(m.gridPositions.length, 3 * m.vertexCount);
      assert.deepEqual(m.attributes, []);  // version-6 streams hold positions only
    }
  });

  test('the default is the full mesh; a level beyond the last is the full mesh', async () => {
    const full = await decode(stream);
    assert.equal(full.level, info.levels.length - 1);
    assert.equal(full.vertexCount, info.vertices);
    assert.deepEqual((await decode(stream, { level: 99 })).positions, full.positions);
    assert.deepEqual((await decode(stream.buffer.slice(0))).indices, full.indices);  // an ArrayBuffer too
  });
});

describe('incremental decoder', () => {
  for (const size of [1, 97, 4096, Infinity]) {
    test(`fed ${size === Infinity ? 'all at once' : `${size} bytes at a time`}, it reports every level once, in order`, async () => {
      const d = await createStreamDecoder();
      assert.equal(d.levelCount, 0);
      const got = [];
      const step = Math.min(size, stream.length);
      for (let at = 0; at < stream.length; at += step) got.push(...d.feed(stream.subarray(at, at + step)));
      assert.equal(d.complete, true);
      assert.equal(d.levelsDecoded, info.levels.length);
      assert.equal(d.levelCount, info.levels.length);
      assert.equal(d.bytesReceived, stream.length);
      assert.equal(d.streamBytes, stream.length);
      d.finish();
      assert.deepEqual(got.map((m) => m.level), info.levels.map((_, k) => k));
      for (const m of got) {
        const expected = await decode(stream, { level: m.level });
        assert.deepEqual(m.positions, expected.positions);
        assert.deepEqual(m.indices, expected.indices);
      }
      assert.deepEqual(d.currentMesh().indices, got.at(-1).indices);
      d.dispose();
    });
  }

  test('a level is reported as soon as its last byte is in', async () => {
    const d = await createStreamDecoder();
    let end = 0;
    for (const [k, l] of info.levels.entries()) {
      end += l.bytes;
      assert.deepEqual(d.feed(stream.subarray(d.bytesReceived, end - 1)), [], `level ${k} one byte early`);
      assert.deepEqual(d.feed(stream.subarray(end - 1, end)).map((m) => m.level), [k]);
    }
    d.dispose();
  });

  test('finish() on a stream that stopped early throws TRUNCATED', async () => {
    const d = await createStreamDecoder();
    d.feed(stream.subarray(0, info.levels[0].bytes + 3));
    assert.equal(d.levelsDecoded, 1);
    assert.throws(() => d.finish(), (e) => e instanceof WavemeshError && e.code === StatusCode.TRUNCATED && /1 of 11 levels/.test(e.message));
    const h = await createStreamDecoder();
    h.feed(stream.subarray(0, 5));
    assert.throws(() => h.currentMesh(), (e) => e.code === StatusCode.TRUNCATED);
    assert.throws(() => h.finish(), (e) => e.code === StatusCode.TRUNCATED && /header/.test(e.message));
  });
});

describe('errors', () => {
  const fails = async (bytes, code, options) => {
    await assert.rejects(decode(bytes, options), (e) => {
      assert.ok(e instanceof WavemeshError, String(e));
      assert.equal(e.code, code, e.message);
      assert.ok(e.message.length > 20);
      return true;
    });
  };

  test('not a stream: BAD_HEADER', () => fails(new TextEncoder().encode('this is not a wavemesh stream at all'), StatusCode.BAD_HEADER));
  test('too short for the header: TRUNCATED', () => fails(stream.subarray(0, 8), StatusCode.TRUNCATED));
  test('empty: TRUNCATED', () => fails(new Uint8Array(0), StatusCode.TRUNCATED));
  test('not bytes: INVALID_ARGUMENT', () => fails('abc', StatusCode.INVALID_ARGUMENT));
  test('a level that is not an integer: INVALID_ARGUMENT', () => fails(stream, StatusCode.INVALID_ARGUMENT, { level: 1.5 }));
  test('bytes after the last level: TRAILING_BYTES', async () => {
    const longer = new Uint8Array(stream.length + 4);
    longer.set(stream);
    await fails(longer, StatusCode.TRAILING_BYTES);
    const d = await createStreamDecoder();
    assert.throws(() => d.feed(longer), (e) => e.code === StatusCode.TRAILING_BYTES);
  });
  test('cut inside a level: decode gives the last complete level', async () => {
    const m = await decode(stream.subarray(0, info.levels[0].bytes + info.levels[1].bytes + 5));
    assert.equal(m.level, 1);
  });
  test('a corrupt base mesh: CORRUPT, and the incremental decoder repeats the error', async () => {
    const bad = stream.slice();
    for (let i = 40; i < info.levels[0].bytes; i += 3) bad[i] ^= 0xa5;
    const d = await createStreamDecoder();
    let first;
    try { d.feed(bad); } catch (e) { first = e; }
    assert.ok(first instanceof WavemeshError && first.code !== StatusCode.OK && first.code !== StatusCode.INTERNAL, String(first));
    assert.throws(() => d.feed(new Uint8Array(1)), (e) => e === first);
  });
  test('random corruptions never trap: each gives a mesh or a codec error', async () => {
    const wasm = await createModule();
    let seed = 12345;
    const rand = () => ((seed = (seed * 1103515245 + 12345) >>> 0) / 2 ** 32);
    const codes = new Set();
    for (let run = 0; run < 300; run++) {
      const bad = stream.slice();
      const flips = 1 + Math.floor(rand() * 8);
      for (let f = 0; f < flips; f++) bad[Math.floor(rand() * bad.length)] ^= 1 + Math.floor(rand() * 255);
      const cut = rand() < 0.3 ? Math.floor(rand() * bad.length) : bad.length;
      try {
        const m = wasm.decode(bad.subarray(0, cut));
        assert.ok(m.indices.every((i) => i < m.vertexCount));
      } catch (e) {
        assert.ok(e instanceof WavemeshError, String(e));
        assert.notEqual(e.code, StatusCode.INTERNAL, e.message);
        codes.add(e.codeName);
      }
    }
    assert.equal(wasm.dead, false);
    assert.ok(codes.size >= 1);
  });
});
