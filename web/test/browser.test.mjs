// Browser tests: Debian's headless Chromium (playwright-core, WebGL through SwiftShader)
// loads corpus assets, encoded here with the native gltf-transcode, through the three.js
// plugin on the demo page, served by server.mjs. Checked: every level of every primitive
// decodes to what `gltf-transcode decode --level K` writes; stopping at level K requests
// the stream bytes of levels 0..K and nothing more; the canvas shows the mesh; bad streams
// give an error the page shows, and the page goes on working.
import assert from 'node:assert/strict';
import { copyFileSync, existsSync, mkdirSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { after, before, describe, test } from 'node:test';

import { corpus, encodeAsset, runTranscoder } from '../demo/prepare.mjs';
import { startServer } from '../server.mjs';
import { CHROMIUM, launch, openPage } from './browser.mjs';
import { accessorValues, readGltf } from './gltf-read.mjs';

const required = process.env.WAVEMESH_REQUIRE_CORPUS === '1' || process.env.CI === 'true';
const missing = !existsSync(corpus) ? `no corpus at ${corpus}` : !existsSync(CHROMIUM) ? `no ${CHROMIUM}` : null;
if (missing && required) throw new Error(`browser tests need ${missing}`);
const skip = missing ? `skipped: ${missing}` : false;

// Assets compared level by level: skinned, morphed, vertex colours, two UV sets, several
// primitives, .glb and .gltf with an external buffer.
const COMPARED = [
  ['Duck', 'Duck.glb'],
  ['Avocado', 'Avocado.gltf'],
  ['BoxTextured', 'BoxTextured.glb'],
  ['CesiumMan', 'CesiumMan.glb'],
  ['AnimatedMorphCube', 'AnimatedMorphCube.gltf'],
  ['MorphPrimitivesTest', 'MorphPrimitivesTest.glb'],
  ['VertexColorTest', 'VertexColorTest.gltf'],
  ['MultiUVTest', 'MultiUVTest.gltf'],
  ['Fox', 'Fox.gltf'],
  ['2CylinderEngine', '2CylinderEngine.glb'],
];

const THREE_NAMES = {
  POSITION: 'position', NORMAL: 'normal', TANGENT: 'tangent', TEXCOORD_0: 'uv', TEXCOORD_1: 'uv1', TEXCOORD_2: 'uv2',
  TEXCOORD_3: 'uv3', COLOR_0: 'color', WEIGHTS_0: 'skinWeight', JOINTS_0: 'skinIndex',
};
const threeName = (s) => THREE_NAMES[s] ?? s.toLowerCase();
const ARRAYS = { Int8Array, Uint8Array, Int16Array, Uint16Array, Uint32Array, Float32Array };

function unpack(captured) {
  const bytes = Buffer.from(captured.data, 'base64');
  const Type = ARRAYS[captured.type];
  return new Type(bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength));
}

// What SkinnedMesh.normalizeSkinWeights (which GLTFLoader applies) makes of skin weights:
// each vertex's weights divided by their sum, (1, 0, 0, 0) where they are all zero.
function threeSkinWeights(values) {
  const max = { Float32Array: 1, Uint8Array: 255, Uint16Array: 65535 }[values.constructor.name];
  const out = values.slice();
  for (let i = 0; i < values.length; i += 4) {
    const v = [0, 1, 2, 3].map((c) => values[i + c] / max);
    const scale = 1 / (Math.abs(v[0]) + Math.abs(v[1]) + Math.abs(v[2]) + Math.abs(v[3]));
    const w = scale !== Infinity ? v.map((x) => x * scale) : [1, 0, 0, 0];
    for (let c = 0; c < 4; c++) out[i + c] = max === 1 ? w[c] : Math.round(w[c] * max);
  }
  return out;
}

function sameValues(actual, expected, what, { tolerance = 0 } = {}) {
  assert.equal(actual.length, expected.length, `${what}: ${actual.length} values, expected ${expected.length}`);
  for (let i = 0; i < expected.length; i++) {
    if (actual[i] === expected[i] || Math.abs(actual[i] - expected[i]) <= tolerance) continue;
    assert.fail(`${what}: value ${i} is ${actual[i]}, expected ${expected[i]}`);
  }
}

let dir;
let server;
let browser;
let page;
const encoded = {};  // name -> path relative to dir

async function load(url, options = {}) {
  return page.evaluate(([u, o]) => window.wavemeshDemo.load(u, o), [url, options]);
}

// Where a stream view lies in the file a client requests: [start, end) and the level ends.
function streamWindow(path, meshIndex = 0, primitiveIndex = 0) {
  const gltf = readGltf(path);
  const p = gltf.json.meshes[meshIndex].primitives[primitiveIndex];
  const e = p.extensions.EXT_wavemesh_compression;
  const view = gltf.json.bufferViews[e.bufferView];
  let base = 0;
  const file = readFileSync(path);
  if (file.readUInt32LE(0) === 0x46546c67) base = 20 + file.readUInt32LE(12) + 8;
  const start = base + (view.byteOffset ?? 0);
  const ends = [];
  let sum = 0;
  for (const l of e.levels) ends.push(start + (sum += l.byteLength));
  const buffer = gltf.json.buffers[view.buffer];
  return { start, end: start + view.byteLength, ends, uri: buffer.uri, levels: e.levels.length };
}

describe('in the browser', { skip, timeout: 15 * 60 * 1000 }, () => {
  before(async () => {
    dir = mkdtempSync(join(tmpdir(), 'wavemesh-web-browser-'));
    for (const [name, file] of COMPARED) encoded[name] = encodeAsset(dir, name, file);
    encoded.fallback = encodeAsset(dir, 'Duck', 'Duck.glb', { fallback: true });
    writeFileSync(join(dir, 'index.json'), JSON.stringify(Object.entries(encoded).map(([n, u]) => ({ name: n, url: `/assets/${u}` }))));
    server = await startServer({ port: 0, assets: dir });
    browser = await launch();
    page = await openPage(browser, `${server.url}/demo/?noload`);
  });
  after(async () => {
    await browser?.close();
    await server?.close();
    if (dir) rmSync(dir, { recursive: true, force: true });
  });

  for (const [name] of COMPARED) {
    test(`${name}: every level of every primitive is the native decoder's`, async (t) => {
      const path = join(dir, encoded[name]);
      const result = await load(`/assets/${encoded[name]}`, { capture: true });
      assert.equal(result.error, null);
      const native = new Map();
      const decoded = (level) => {
        if (!native.has(level)) {
          const out = join(dir, `${name}-level${level}`);
          mkdirSync(out, { recursive: true });
          runTranscoder(['decode', path, join(out, 'out.gltf'), '--level', String(level)]);
          native.set(level, readGltf(join(out, 'out.gltf')));
        }
        return native.get(level);
      };
      const source = readGltf(path);
      let checked = 0;
      const approximate = [];
      for (const r of result.levels) {
        const what = `${name} mesh ${r.mesh} primitive ${r.primitive} level ${r.level}`;
        const e = source.json.meshes[r.mesh].primitives[r.primitive].extensions.EXT_wavemesh_compression;
        assert.equal(r.triangles, e.levels[r.level].triangles, what);
        assert.equal(r.vertices, e.levels[r.level].vertices, what);
        const gltf = decoded(r.level);
        const p = gltf.json.meshes[r.mesh].primitives[r.primitive];
        const g = r.geometry;
        assert.deepEqual(Object.keys(g.attributes).sort(), Object.keys(p.attributes).map(threeName).sort(), `${what}: attribute names`);
        // Where the native decoder does not take the attributes of a coarse level from the
        // first vertices of the full level (streams whose side data merges copies of
        // non-manifold vertices: it matches them by position against the full level, which
        // a progressive client does not have), the plugin's attributes at that level are
        // the identity reading of the spec's Implementation Notes; they are compared with
        // the identity reading instead, and the case is counted.
        const last = e.levels.length - 1;
        let reference = gltf;
        if (r.level < last) {
          const full = decoded(last);
          const fp = full.json.meshes[r.mesh].primitives[r.primitive];
          const identity = Object.entries(p.attributes).every(([s, a]) => {
            if (s in e.attributes) return true;  // from the stream: per level, no mapping
            const coarse = accessorValues(gltf, a);
            const whole = accessorValues(full, fp.attributes[s]);
            return coarse.every((v, i) => v === whole[i]);
          });
          if (!identity) { approximate.push(r.level); reference = null; }
        }
        for (const [semantic, accessor] of Object.entries(p.attributes)) {
          const name3 = threeName(semantic);
          if (!reference && !(semantic in e.attributes)) {
            const fp = decoded(last).json.meshes[r.mesh].primitives[r.primitive];
            const whole = accessorValues(decoded(last), fp.attributes[semantic]);
            const n = r.vertices * (whole.length / e.levels[last].vertices);
            const expected = whole.subarray(0, n);
            sameValues(unpack(g.attributes[name3]), semantic === 'WEIGHTS_0' ? threeSkinWeights(expected) : expected,
              `${what} ${semantic} (identity reading)`);
            continue;
          }
          const expected = accessorValues(gltf, accessor);
          sameValues(unpack(g.attributes[name3]), semantic === 'WEIGHTS_0' ? threeSkinWeights(expected) : expected, `${what} ${semantic}`);
        }
        sameValues(unpack(g.index), Uint32Array.from(accessorValues(gltf, p.indices)), `${what} indices`);
        (p.targets ?? []).forEach((target, t) => {
          for (const [semantic, accessor] of Object.entries(target)) {
            if (!reference && !(semantic in (e.targets?.[t] ?? {}))) continue;
            const list = g.morph[{ POSITION: 'position', NORMAL: 'normal', COLOR_0: 'color' }[semantic]];
            if (!list) continue;  // GLTFLoader loads POSITION, NORMAL and COLOR_0 targets only
            sameValues(unpack(list[t]), accessorValues(gltf, accessor), `${what} target ${t} ${semantic}`);
          }
        });
        checked++;
      }
      // Every level of every compressed primitive was shown once.
      const expected = source.json.meshes.flatMap((m) => m.primitives.map((p) => p.extensions?.EXT_wavemesh_compression?.levels.length ?? 0))
        .reduce((a, b) => a + b, 0);
      assert.equal(checked, expected);
      assert.deepEqual(page.problems, []);
      if (approximate.length)
        t.diagnostic(`${name}: ${approximate.length} coarse primitive-levels where the native decoder maps vertices by position (non-manifold merges); attributes compared with the identity reading there`);
    });
  }

  for (const [asset, stops] of [['Duck', [0, 3, null]], ['Avocado', [0, 2, null]]]) {
    test(`${asset}: stopping at level K requests the stream's levels 0..K and nothing more`, async () => {
      const path = join(dir, encoded[asset]);
      const w = streamWindow(path);
      const served = w.uri ? `/assets/${asset}/${w.uri}` : `/assets/${encoded[asset]}`;
      for (const stop of stops) {
        const K = stop ?? w.levels - 1;
        await fetch(`${server.url}/__log/clear`, { method: 'POST' });
        const result = await load(`/assets/${encoded[asset]}`, { maxLevel: stop ?? undefined });
        assert.equal(result.error, null);
        assert.equal(result.levels.at(-1).level, K);
        const log = await (await fetch(`${server.url}/__log`)).json();
        const mine = log.filter((r) => r.path === served);
        assert.ok(mine.every((r) => r.status === 206), `${served} is read by ranges only: ${JSON.stringify(mine)}`);
        const inStream = mine.filter((r) => r.start < w.end && r.end > w.start).map((r) => [r.start, r.end]).sort((a, b) => a[0] - b[0]);
        const expected = w.ends.slice(0, K + 1).map((end, k) => [k === 0 ? w.start : w.ends[k - 1], end]);
        assert.deepEqual(inStream, expected, `stream ranges when stopping at level ${K}`);
      }
    });
  }

  test('a --fallback file never fetches its fallback buffer', async () => {
    await fetch(`${server.url}/__log/clear`, { method: 'POST' });
    const result = await load(`/assets/${encoded.fallback}`);
    assert.equal(result.error, null);
    assert.equal(result.levels.at(-1).final, true);
    const log = await (await fetch(`${server.url}/__log`)).json();
    assert.ok(log.length > 0);
    assert.deepEqual(log.filter((r) => r.path.includes('fallback.bin')), []);
  });

  test('the canvas shows the mesh at level 0 and at the last level', async () => {
    for (const maxLevel of [0, undefined]) {
      const result = await load(`/assets/${encoded.Duck}`, { maxLevel });
      assert.equal(result.error, null);
      const { covered, total } = await page.evaluate(() => window.wavemeshDemo.coveredPixels());
      assert.ok(covered > total * 0.05, `level ${maxLevel ?? 'last'}: ${covered} of ${total} pixels show the mesh`);
    }
  });

  test('progressive: level 0 is shown before the rest arrives over a slow connection', async () => {
    const result = await load(`/assets/${encoded.Duck}`, { throttle: 16384 });
    assert.equal(result.error, null);
    assert.equal(result.levels[0].level, 0);
    assert.ok(result.levels.length >= 3);
    // Level 0 (2.3 kB) arrives long before the last level (about 7 kB more at 16 kB/s).
    assert.ok(result.levels.at(-1).ms - result.levels[0].ms > 200, JSON.stringify(result.levels.map((l) => l.ms)));
  });

  test('corrupt and truncated streams give an error the page shows, and the page goes on working', async () => {
    const duck = join(dir, encoded.Duck);
    const w = streamWindow(duck);
    const bytes = readFileSync(duck);
    // The base mesh corrupted: the load fails.
    const bad0 = Buffer.from(bytes);
    for (let i = w.start + 30; i < w.ends[0]; i += 5) bad0[i] ^= 0x5a;
    writeFileSync(join(dir, 'Duck', 'bad-base.glb'), bad0);
    // The last level corrupted: the coarse levels show, then the error.
    const badLast = Buffer.from(bytes);
    for (let i = w.ends.at(-2) + 8; i < w.end; i += 5) badLast[i] ^= 0x5a;
    writeFileSync(join(dir, 'Duck', 'bad-last.glb'), badLast);
    // A .gltf whose external buffer ends inside the stream's last level.
    const av = streamWindow(join(dir, encoded.Avocado));
    mkdirSync(join(dir, 'Cut'), { recursive: true });
    const json = JSON.parse(readFileSync(join(dir, encoded.Avocado), 'utf8'));
    json.images = [];
    json.textures = [];
    json.materials = [{}];
    writeFileSync(join(dir, 'Cut', 'cut.gltf'), JSON.stringify(json));
    writeFileSync(join(dir, 'Cut', av.uri), readFileSync(join(dir, 'Avocado', av.uri)).subarray(0, av.end - 100));

    for (const [file, shown] of [['Duck/bad-base.glb', false], ['Duck/bad-last.glb', true], ['Cut/cut.gltf', true]]) {
      const result = await load(`/assets/${file}`);
      assert.ok(result.error, `${file}: an error`);
      assert.ok(Number.isInteger(result.code) && result.code !== 0 && result.code !== 100, `${file}: a codec status, got ${result.code}: ${result.error}`);
      assert.match(result.error, /wavemesh/i);
      assert.equal(result.levels.length > 0, shown, `${file}: coarse levels shown`);
      const text = await page.textContent('#error');
      assert.match(text, /Error: .*wavemesh/i, `${file}: the page shows the error`);
      // The page (and its worker) still load a good asset.
      const good = await load(`/assets/${encoded.Duck}`);
      assert.equal(good.error, null);
      assert.equal(await page.textContent('#error'), '');
      const { covered } = await page.evaluate(() => window.wavemeshDemo.coveredPixels());
      assert.ok(covered > 1000);
    }
    assert.deepEqual(page.problems.filter((p) => !/Failed to load resource/.test(p)), []);
  });
});
