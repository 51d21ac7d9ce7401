// Node tests of the three.js plugin with GLTFLoader in this thread (no Worker): the project's
// own samples, encoded here; semantics the extension maps to stream attributes (stream
// version 8) come from the decoded stream, the others from their accessors; bad extension
// objects give clear errors.
import assert from 'node:assert/strict';
import { mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';
import { after, before, describe, test } from 'node:test';
import { fileURLToPath } from 'node:url';

import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
import { LocalDecoderClient, WavemeshExtension, WavemeshError } from '../three/index.js';
import { runTranscoder } from '../demo/prepare.mjs';

// GLTFLoader's FileLoader (data URIs) reports progress with ProgressEvent, which Node lacks.
globalThis.ProgressEvent ??= class ProgressEvent extends Event {
  constructor(type, init = {}) {
    super(type);
    Object.assign(this, { lengthComputable: false, loaded: 0, total: 0, ...init });
  }
};

const repo = resolve(fileURLToPath(new URL('../..', import.meta.url)));
let dir;
let glb;

// A GLB with its JSON replaced.
function withJson(bytes, edit) {
  const jsonLength = bytes.readUInt32LE(12);
  const json = JSON.parse(bytes.subarray(20, 20 + jsonLength).toString('utf8'));
  edit(json);
  let text = Buffer.from(JSON.stringify(json));
  text = Buffer.concat([text, Buffer.alloc((4 - (text.length % 4)) % 4, 0x20)]);
  const rest = bytes.subarray(20 + jsonLength);
  const head = Buffer.alloc(20);
  head.writeUInt32LE(0x46546c67, 0);
  head.writeUInt32LE(2, 4);
  head.writeUInt32LE(20 + text.length + rest.length, 8);
  head.writeUInt32LE(text.length, 12);
  head.writeUInt32LE(0x4e4f534a, 16);
  const out = Buffer.concat([head, text, rest]);
  return out.buffer.slice(out.byteOffset, out.byteOffset + out.length);
}

async function parse(data, options = {}) {
  const loader = new GLTFLoader();
  let plugin;
  loader.register((parser) => (plugin = new WavemeshExtension(parser, { worker: false, ...options })));
  const gltf = await loader.parseAsync(data, '');
  await plugin.whenComplete();
  let mesh;
  gltf.scene.traverse((o) => { if (o.isMesh) mesh = o; });
  return { gltf, mesh, plugin };
}

// A decoder client that adds stream attributes to every decoded level, as a version-7
// stream would: id 1 = a float VEC3 (x + 1, y + 2, z + 3 of the position), id 5 = a morph
// displacement (the position itself).
class WithAttributes extends LocalDecoderClient {
  async open() {
    const session = await super.open();
    return {
      ...session,
      feed: async (bytes) => (await session.feed(bytes)).map((m) => ({
        ...m,
        attributes: [
          { id: 1, componentType: 5126, components: 3, normalized: false, array: m.positions.map((v, i) => v + 1 + (i % 3)) },
          { id: 5, componentType: 5126, components: 3, normalized: false, array: m.positions.slice() },
        ],
      })),
    };
  }
}

before(() => {
  dir = mkdtempSync(join(tmpdir(), 'wavemesh-web-plugin-'));
  runTranscoder(['encode', join(repo, 'samples', 'gltf', 'uv-sphere.gltf'), join(dir, 'sphere.glb')]);
  runTranscoder(['decode', join(dir, 'sphere.glb'), join(dir, 'full.glb')]);
  glb = readFileSync(join(dir, 'sphere.glb'));
});
after(() => rmSync(dir, { recursive: true, force: true }));

describe('plugin in Node', () => {
  test('a version-6 asset: positions and indices from the stream, NORMAL and TEXCOORD_0 from their accessors', async () => {
    const levels = [];
    const { mesh } = await parse(glb.buffer.slice(glb.byteOffset, glb.byteOffset + glb.length), { onLevel: (e) => levels.push(e.level) });
    const full = await new GLTFLoader().parseAsync(readFileSync(join(dir, 'full.glb')).buffer, '');
    let ref;
    full.scene.traverse((o) => { if (o.isMesh) ref = o; });
    const g = mesh.geometry;
    assert.deepEqual(Object.keys(g.attributes).sort(), ['normal', 'position', 'uv']);
    assert.deepEqual(Array.from(g.attributes.position.array), Array.from(ref.geometry.attributes.position.array));
    assert.deepEqual(Array.from(g.index.array), Array.from(ref.geometry.index.array));
    assert.deepEqual(Array.from(g.attributes.normal.array), Array.from(ref.geometry.attributes.normal.array));
    assert.ok(levels.length > 1 && levels.every((l, i) => l === i), `levels shown: ${levels}`);
    assert.ok(g.boundingSphere.radius > 0);
  });

  test('a .gltf whose buffer is a data URI', async () => {
    const jsonLength = glb.readUInt32LE(12);
    const json = JSON.parse(glb.subarray(20, 20 + jsonLength).toString('utf8'));
    const at = 20 + jsonLength;
    const bin = glb.subarray(at + 8, at + 8 + glb.readUInt32LE(at));
    json.buffers[0].uri = `data:application/octet-stream;base64,${bin.toString('base64')}`;
    const levels = [];
    const { mesh } = await parse(JSON.stringify(json), { onLevel: (e) => levels.push(e.level) });
    const { mesh: fromGlb } = await parse(glb.buffer.slice(glb.byteOffset, glb.byteOffset + glb.length));
    assert.ok(levels.length > 1);
    assert.deepEqual(Array.from(mesh.geometry.index.array), Array.from(fromGlb.geometry.index.array));
    assert.deepEqual(Array.from(mesh.geometry.attributes.uv.array), Array.from(fromGlb.geometry.attributes.uv.array));
  });

  test('maxLevel stops early and non-progressive mode shows the final level only', async () => {
    const levels = [];
    const { mesh } = await parse(glb.buffer.slice(glb.byteOffset, glb.byteOffset + glb.length),
      { maxLevel: 1, progressive: false, onLevel: (e) => levels.push([e.level, e.final]) });
    assert.deepEqual(levels, [[1, true]]);
    assert.equal(mesh.userData.wavemesh.level, 1);
    assert.equal(mesh.geometry.attributes.normal.count, mesh.geometry.attributes.position.count);
  });

  test('semantics the extension maps to stream attributes come from the stream (version 8), others from accessors', async () => {
    const data = withJson(glb, (json) => {
      // The test decoder below replaces the stream's attributes with its own (ids 1 and 5):
      // the extension maps NORMAL to it and leaves TEXCOORD_0 to its accessor.
      const e = json.meshes[0].primitives[0].extensions.EXT_wavemesh_compression;
      e.attributes = { POSITION: 0, NORMAL: 1 };
      e.targets = [{ POSITION: 5 }];
    });
    const { mesh } = await parse(data, { worker: new WithAttributes() });
    const g = mesh.geometry;
    const p = g.attributes.position.array;
    assert.deepEqual(Array.from(g.attributes.normal.array), Array.from(p, (v, i) => Math.fround(v + 1 + (i % 3))));
    assert.equal(g.attributes.uv.count, g.attributes.position.count);  // still from its accessor
    assert.deepEqual(Array.from(g.morphAttributes.position[0].array), Array.from(p));
  });

  test('a semantic mapped to an id the stream does not hold is a clear error', async () => {
    const data = withJson(glb, (json) => { json.meshes[0].primitives[0].extensions.EXT_wavemesh_compression.attributes.NORMAL = 3; });
    await assert.rejects(parse(data), (e) => e instanceof WavemeshError && /NORMAL to stream attribute 3/.test(e.message));
  });

  test('a level index that does not match the buffer view is a clear error', async () => {
    const data = withJson(glb, (json) => { json.meshes[0].primitives[0].extensions.EXT_wavemesh_compression.levels[0].byteLength += 1; });
    await assert.rejects(parse(data), /the byte lengths add up to \d+, the buffer view has \d+/);
    const counts = withJson(glb, (json) => { json.meshes[0].primitives[0].extensions.EXT_wavemesh_compression.levels[0].triangles += 1; });
    await assert.rejects(parse(counts), /levels does not match the stream: level 0 of \d+ has \d+ vertices/);
    const noLevels = withJson(glb, (json) => { delete json.meshes[0].primitives[0].extensions.EXT_wavemesh_compression.levels; });
    await assert.rejects(parse(noLevels), /levels must be a non-empty array/);
  });
});
