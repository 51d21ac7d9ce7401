// A three.js GLTFLoader plugin for EXT_wavemesh_compression.
//
// Decodes every compressed primitive in a Web Worker (in the calling thread where there is
// no Worker, as in Node), fetches the stream level by level with HTTP range requests using
// the extension's level index, and builds a BufferGeometry with every attribute of the
// primitive: POSITION and the indices (and any semantic the extension's `attributes` maps to
// a stream id) from the stream, every other semantic from its ordinary accessor, cut to the
// vertices of the level shown. In progressive mode a mesh shows level 0 as soon as its bytes
// are in, then each finer level as it completes; `maxLevel` stops early. The uncompressed
// fallback data of `--fallback` files is never fetched.
//
//   loader.register((parser) => new WavemeshExtension(parser, options));   // .gltf, .glb
//   const gltf = await loadWavemeshGLTF(url, options);   // also streams a .glb by ranges
import { BufferAttribute, LoaderUtils } from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
import { StatusCode, WavemeshError } from '../src/decoder.js';

export { StatusCode, WavemeshError };

export const EXTENSION_NAME = 'EXT_wavemesh_compression';

// glTF semantics -> three.js attribute names, as GLTFLoader names them.
const THREE_NAMES = {
  POSITION: 'position', NORMAL: 'normal', TANGENT: 'tangent', TEXCOORD_0: 'uv', TEXCOORD_1: 'uv1',
  TEXCOORD_2: 'uv2', TEXCOORD_3: 'uv3', COLOR_0: 'color', WEIGHTS_0: 'skinWeight', JOINTS_0: 'skinIndex',
};
const threeName = (semantic) => THREE_NAMES[semantic] ?? semantic.toLowerCase();
const MORPH_NAMES = { POSITION: 'position', NORMAL: 'normal', COLOR_0: 'color' };

const GLB_MAGIC = 0x46546c67;
const CHUNK_JSON = 0x4e4f534a;
const CHUNK_BIN = 0x004e4942;

function invalid(message) {
  return new WavemeshError(StatusCode.INVALID_ARGUMENT, message);
}

// ---- decoding: a worker, or the calling thread ----

/**
 * Runs stream decoders in a module Web Worker. One worker serves every load that shares the
 * client; a worker that dies fails its pending requests and is replaced on the next use.
 */
export class WorkerDecoderClient {
  constructor({ workerUrl = new URL('./worker.js', import.meta.url) } = {}) {
    this._url = workerUrl;
    this._worker = null;
    this._pending = new Map();
    this._req = 0;
    this._ids = 0;
  }

  _ensure() {
    if (this._worker) return this._worker;
    const worker = new Worker(this._url, { type: 'module' });
    worker.onmessage = (event) => {
      const { req } = event.data;
      const p = this._pending.get(req);
      if (!p) return;
      this._pending.delete(req);
      if (event.data.error) p.reject(new WavemeshError(event.data.error.code, event.data.error.message));
      else p.resolve(event.data);
    };
    const fail = (why) => {
      const error = new WavemeshError(StatusCode.INTERNAL, `the decoder worker failed: ${why}`);
      for (const p of this._pending.values()) p.reject(error);
      this._pending.clear();
      worker.terminate();
      if (this._worker === worker) this._worker = null;
    };
    worker.onerror = (event) => { event.preventDefault?.(); fail(event.message || 'error'); };
    worker.onmessageerror = () => fail('a message could not be read');
    this._worker = worker;
    return worker;
  }

  _send(message, transfer = []) {
    const worker = this._ensure();
    const req = ++this._req;
    return new Promise((resolve, reject) => {
      this._pending.set(req, { resolve, reject });
      worker.postMessage({ ...message, req }, transfer);
    });
  }

  async open() {
    const id = ++this._ids;
    await this._send({ op: 'open', id });
    return {
      feed: async (bytes) => {
        const copy = bytes.slice();  // the worker takes the copy's buffer
        return (await this._send({ op: 'feed', id, bytes: copy }, [copy.buffer])).levels;
      },
      close: () => this._send({ op: 'close', id }).catch(() => {}),
    };
  }

  /** Ends the worker (pending requests fail). */
  dispose() {
    if (this._worker) this._worker.terminate();
    this._worker = null;
    const error = new WavemeshError(StatusCode.INTERNAL, 'the decoder client was disposed');
    for (const p of this._pending.values()) p.reject(error);
    this._pending.clear();
  }
}

/** Decodes in the calling thread (Node, or `worker: false`). */
export class LocalDecoderClient {
  async open() {
    const { getModule } = await import('../index.js');
    const decoder = (await getModule()).createStreamDecoder();
    return {
      feed: async (bytes) => decoder.feed(bytes),
      close: async () => decoder.dispose(),
    };
  }

  dispose() {}
}

let sharedClient = null;
function defaultClient(worker) {
  if (worker && typeof worker === 'object') return worker;  // a client the caller made
  if (worker === false || typeof Worker === 'undefined') return new LocalDecoderClient();
  return (sharedClient ??= new WorkerDecoderClient());
}

// ---- bytes: ranges of a URL, or of a buffer in memory ----

/** Fetches bytes [start, end) of `url` with a Range request; throws if fewer arrive. */
export async function fetchRange(url, start, end, { fetch: fetchFn = globalThis.fetch, onRequest } = {}) {
  if (end <= start) return new Uint8Array(0);
  onRequest?.({ url, start, end });
  const response = await fetchFn(url, { headers: { Range: `bytes=${start}-${end - 1}` } });
  if (response.status !== 206 && response.status !== 200)
    throw new Error(`EXT_wavemesh_compression: HTTP ${response.status} for bytes ${start}-${end - 1} of ${url}`);
  let bytes = new Uint8Array(await response.arrayBuffer());
  if (response.status === 200) bytes = bytes.subarray(start, end);  // the server ignored the range
  if (bytes.length !== end - start)
    throw new WavemeshError(StatusCode.TRUNCATED,
      `${url} ends early: bytes ${start}-${end - 1} requested, ${bytes.length} received`);
  return bytes;
}

// ---- the plugin ----

/**
 * GLTFLoader plugin for EXT_wavemesh_compression. Options:
 *   progressive  show level 0 first, then every finer level (default true); when false a
 *                mesh appears once its last level (or maxLevel) is decoded
 *   maxLevel     the finest level to fetch and decode (default: the last)
 *   worker       true (default: a shared module Web Worker where there is Worker), false
 *                (decode in this thread) or a client ({ open() }) to share
 *   onLevel      called with a LevelEvent after every level shown
 *   onError      called with (error, { mesh, meshIndex, primitiveIndex }) when a stream fails
 *                after its mesh was handed to the loader (progressive mode)
 *   onRequest    called with { url, start, end } before every range request
 *   fetch        the fetch function to use (default globalThis.fetch)
 *   source       set by loadWavemeshGLTF: { url, binOffset } of a .glb read by ranges
 */
export class WavemeshExtension {
  constructor(parser, options = {}) {
    this.name = EXTENSION_NAME;
    this.parser = parser;
    this.options = { progressive: true, maxLevel: Infinity, worker: true, ...options };
    this.client = defaultClient(this.options.worker);
    this.bytesRequested = 0;
    this.requests = [];
    this._streams = new Map();  // primitive definition -> stream state
    this._all = [];
    this._plan = null;
  }

  /** Resolves when every stream started so far has reached its final level; rejects on an error. */
  whenComplete() {
    return Promise.all(this._all.map((s) => s.done));
  }

  _onRequest = (r) => {
    this.bytesRequested += r.end - r.start;
    this.requests.push(r);
    this.options.onRequest?.(r);
  };

  // Which buffer views the loader must not download: the streams, and the fallback data
  // (views that only accessors the stream replaces use). And which buffers are read by
  // ranges: those holding a stream at a URL, and the BIN chunk of a .glb read by ranges.
  _planOf() {
    if (this._plan) return this._plan;
    const json = this.parser.json;
    const accessors = json.accessors ?? [];
    const replaced = new Set();
    const streamViews = new Set();
    for (const mesh of json.meshes ?? []) {
      for (const p of mesh.primitives ?? []) {
        const e = p.extensions?.[EXTENSION_NAME];
        if (!e) continue;
        if (Number.isInteger(e.bufferView)) streamViews.add(e.bufferView);
        if (p.indices !== undefined) replaced.add(p.indices);
        for (const semantic of Object.keys(e.attributes ?? {})) if (p.attributes?.[semantic] !== undefined) replaced.add(p.attributes[semantic]);
        (e.targets ?? []).forEach((t, i) => {
          for (const semantic of Object.keys(t ?? {})) if (p.targets?.[i]?.[semantic] !== undefined) replaced.add(p.targets[i][semantic]);
        });
      }
    }
    const keptViews = new Set();
    const replacedViews = new Set();
    accessors.forEach((a, i) => {
      const views = [a.bufferView, a.sparse?.indices?.bufferView, a.sparse?.values?.bufferView].filter((v) => v !== undefined);
      for (const v of views) (replaced.has(i) ? replacedViews : keptViews).add(v);
    });
    for (const image of json.images ?? []) if (image.bufferView !== undefined) keptViews.add(image.bufferView);
    const fallbackViews = new Set([...replacedViews].filter((v) => !keptViews.has(v) && !streamViews.has(v)));
    const rangeBuffers = new Map();  // buffer index -> { url, base }
    const source = this.options.source;
    (json.buffers ?? []).forEach((b, i) => {
      if (source && i === 0 && b.uri === undefined) rangeBuffers.set(i, { url: source.url, base: source.binOffset });
    });
    for (const v of streamViews) {
      const b = json.bufferViews?.[v]?.buffer;
      const uri = json.buffers?.[b]?.uri;
      if (uri !== undefined && !uri.startsWith('data:') && !rangeBuffers.has(b))
        rangeBuffers.set(b, { url: LoaderUtils.resolveURL(uri, this.parser.options.path ?? ''), base: 0 });
    }
    this._plan = { streamViews, fallbackViews, rangeBuffers };
    return this._plan;
  }

  loadBufferView(index) {
    const plan = this._planOf();
    const view = this.parser.json.bufferViews?.[index];
    if (!view) return null;
    if (plan.fallbackViews.has(index)) return Promise.resolve(new ArrayBuffer(view.byteLength ?? 0));
    const range = plan.rangeBuffers.get(view.buffer);
    if (!range || plan.streamViews.has(index)) return null;
    const start = range.base + (view.byteOffset ?? 0);
    return fetchRange(range.url, start, start + view.byteLength, { fetch: this.options.fetch, onRequest: this._onRequest })
      .then((bytes) => bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength));
  }

  // Bytes [start, end) of a stream view, by a range request or from the buffer in memory.
  async _viewBytes(viewIndex, start, end) {
    const json = this.parser.json;
    const view = json.bufferViews[viewIndex];
    const range = this._planOf().rangeBuffers.get(view.buffer);
    const offset = view.byteOffset ?? 0;
    if (range) {
      return fetchRange(range.url, range.base + offset + start, range.base + offset + end,
        { fetch: this.options.fetch, onRequest: this._onRequest });
    }
    const buffer = await this.parser.getDependency('buffer', view.buffer);
    if (!buffer || buffer.byteLength < offset + end)
      throw new WavemeshError(StatusCode.TRUNCATED, `buffer ${view.buffer} is shorter than buffer view ${viewIndex}`);
    return new Uint8Array(buffer, offset + start, end - start);
  }

  loadMesh(meshIndex) {
    const json = this.parser.json;
    const meshDef = json.meshes?.[meshIndex];
    if (!meshDef || !meshDef.primitives.some((p) => p.extensions?.[EXTENSION_NAME])) return null;
    const parser = this.parser;
    // The streams start at once, while GLTFLoader builds the mesh as usual (materials, skins,
    // morph targets, the accessors of the attributes the stream does not hold); each decoded
    // level then becomes that mesh's geometry.
    const streams = meshDef.primitives.map((p, i) => (p.extensions?.[EXTENSION_NAME] ? this._streamFor(p, meshIndex, i) : null));
    return parser.loadMesh(meshIndex).then(async (object) => {
      const meshes = object.isGroup ? object.children.filter((c) => parser.associations.get(c)?.primitives !== undefined) : [object];
      for (const mesh of meshes) {
        const stream = streams[parser.associations.get(mesh)?.primitives ?? 0];
        if (!stream) continue;
        // The geometry GLTFLoader made is updated in place at every level, so that the
        // clones GLTFLoader makes of a mesh used by several nodes follow too; its attributes
        // as read from the accessors are kept aside.
        const g = mesh.geometry;
        if (!stream.bases.has(g)) {
          stream.bases.set(g, {
            attributes: { ...g.attributes },
            morphAttributes: Object.fromEntries(Object.entries(g.morphAttributes).map(([k, v]) => [k, [...v]])),
          });
        }
        stream.meshes.add(mesh);
      }
      for (const stream of streams) stream?.baseResolve();
      await Promise.all(streams.filter(Boolean).map((s) => (this.options.progressive ? s.first : s.done)));
      return object;
    }, (error) => {
      for (const stream of streams) stream?.baseReject(error);
      throw error;
    });
  }

  _streamFor(primitive, meshIndex, primitiveIndex) {
    let stream = this._streams.get(primitive);
    if (stream) return stream;
    stream = { bases: new Map(), meshes: new Set(), level: -1 };
    stream.baseReady = new Promise((resolve, reject) => { stream.baseResolve = resolve; stream.baseReject = reject; });
    stream.baseReady.catch(() => {});
    let firstResolve;
    let firstReject;
    stream.first = new Promise((resolve, reject) => { firstResolve = resolve; firstReject = reject; });
    stream.done = this._run(stream, primitive, meshIndex, primitiveIndex, firstResolve).catch((error) => {
      if (stream.level < 0) {
        firstReject(error);
      } else {
        for (const mesh of stream.meshes) {
          mesh.userData.wavemesh = { ...mesh.userData.wavemesh, error };
          this.options.onError?.(error, { mesh, meshIndex, primitiveIndex });
        }
      }
      throw error;
    });
    stream.done.catch(() => {});  // reported through `first`, onError or whenComplete()
    stream.first.catch(() => {});  // awaited in progressive mode only
    this._streams.set(primitive, stream);
    this._all.push(stream);
    return stream;
  }

  async _run(stream, primitive, meshIndex, primitiveIndex, firstResolve) {
    const json = this.parser.json;
    const where = `meshes[${meshIndex}].primitives[${primitiveIndex}].extensions.${EXTENSION_NAME}`;
    const e = primitive.extensions[EXTENSION_NAME];
    const view = json.bufferViews?.[e.bufferView];
    if (!Number.isInteger(e.bufferView) || !view) throw invalid(`${where}.bufferView is not a buffer view index`);
    if (e.attributes?.POSITION !== 0) throw invalid(`${where}.attributes must map POSITION to 0`);
    if (primitive.mode !== undefined && primitive.mode !== 4) throw invalid(`${where}: the primitive's mode must be 4 (TRIANGLES)`);
    const levels = e.levels;
    if (!Array.isArray(levels) || levels.length === 0) throw invalid(`${where}.levels must be a non-empty array`);
    const ends = [];
    let sum = 0;
    for (const [k, l] of levels.entries()) {
      if (!Number.isInteger(l?.byteLength) || l.byteLength <= 0) throw invalid(`${where}.levels[${k}].byteLength must be a positive integer`);
      sum += l.byteLength;
      ends.push(sum);
    }
    if (sum !== view.byteLength)
      throw invalid(`${where}.levels: the byte lengths add up to ${sum}, the buffer view has ${view.byteLength}`);
    const last = levels.length - 1;
    const stop = Math.max(0, Math.min(last, Number.isFinite(this.options.maxLevel) ? Math.floor(this.options.maxLevel) : last));

    const session = await this.client.open();
    try {
      let received = 0;
      let decodedLevel = -1;
      // Level k + 1 is requested while level k is decoded (never beyond the stop level).
      const range = (k) => {
        const p = this._viewBytes(e.bufferView, k === 0 ? 0 : ends[k - 1], ends[k]);
        p.catch(() => {});  // awaited in turn below
        return p;
      };
      let next = range(0);
      for (let k = 0; k <= stop; k++) {
        const bytes = await next;
        if (k < stop) next = range(k + 1);
        received += bytes.length;
        const decoded = await session.feed(bytes);
        for (const mesh of decoded) {
          decodedLevel = mesh.level;
          const entry = levels[mesh.level];
          if (mesh.levelCount !== levels.length || !entry || entry.vertices !== mesh.vertexCount || entry.triangles !== mesh.triangleCount)
            throw new WavemeshError(StatusCode.CORRUPT, `${where}.levels does not match the stream: level ${mesh.level} of ${mesh.levelCount} `
              + `has ${mesh.vertexCount} vertices and ${mesh.triangleCount} triangles, the index says ${levels.length} levels`
              + (entry ? `, ${entry.vertices} vertices and ${entry.triangles} triangles` : ''));
          const final = mesh.level === stop;
          if (!this.options.progressive && !final) continue;
          await stream.baseReady;
          for (const [geometry, base] of stream.bases) {
            replaceGeometry(geometry, this._levelOf(base, e, mesh, last, where));
            geometry.userData.wavemesh = { level: mesh.level, levelCount: levels.length };
          }
          // As GLTFLoader does for the geometry it builds: skin weights summing to 1 exactly.
          for (const m of stream.meshes)
            if (m.isSkinnedMesh && m.geometry.attributes.skinWeight && !m.geometry.attributes.skinWeight.normalized) m.normalizeSkinWeights();
          stream.level = mesh.level;
          const event = {
            meshIndex, primitiveIndex, level: mesh.level, levelCount: levels.length, stopLevel: stop, final,
            vertices: mesh.vertexCount, triangles: mesh.triangleCount, bytesReceived: received, streamBytes: sum,
          };
          for (const m of stream.meshes) m.userData.wavemesh = { ...event };
          if (mesh.level === 0 || (!this.options.progressive && final)) firstResolve();
          for (const m of stream.meshes) this.options.onLevel?.({ ...event, mesh: m });
        }
        if (decodedLevel !== k)
          throw new WavemeshError(StatusCode.CORRUPT, `${where}: level ${k} did not complete with the bytes the level index gives it`);
      }
    } finally {
      session.close();
    }
    return stream.level;
  }

  // The attributes of one decoded level: the stream's positions, indices and attributes,
  // and the other attributes (and morph targets) GLTFLoader read from the accessors, cut to
  // the level's vertices (the first vertices of the full level).
  _levelOf(base, e, mesh, last, where) {
    const n = mesh.vertexCount;
    const full = mesh.level === last;
    const attributes = { position: new BufferAttribute(mesh.positions, 3) };
    const index = new BufferAttribute(mesh.indices, 1);
    const byId = new Map(mesh.attributes.map((a) => [a.id, a]));
    const fromStream = (semantic, id, what) => {
      const a = byId.get(id);
      if (!a) throw new WavemeshError(StatusCode.CORRUPT, `${where}.${what} maps ${semantic} to stream attribute ${id}, which the decoded stream does not hold`);
      if (a.array.length !== n * a.components)
        throw new WavemeshError(StatusCode.CORRUPT, `${where}: stream attribute ${id} has ${a.array.length / a.components} vertices, the mesh ${n}`);
      return new BufferAttribute(a.array, a.components, a.normalized);
    };
    const streamNames = new Set(['position']);
    for (const [semantic, id] of Object.entries(e.attributes)) {
      if (semantic === 'POSITION') continue;
      attributes[threeName(semantic)] = fromStream(semantic, id, 'attributes');
      streamNames.add(threeName(semantic));
    }
    for (const [name, attribute] of Object.entries(base.attributes)) {
      if (streamNames.has(name)) continue;
      if (attribute.count < n || (full && attribute.count !== n))
        throw new WavemeshError(StatusCode.CORRUPT, `${where}: the accessor of '${name}' has ${attribute.count} elements, level ${mesh.level} has ${n} vertices`);
      attributes[name] = full ? attribute : prefix(attribute, n);
    }
    const morphAttributes = {};
    for (const [name, list] of Object.entries(base.morphAttributes))
      morphAttributes[name] = list.map((a) => (full ? a : prefix(a, n)));
    (e.targets ?? []).forEach((target, t) => {
      for (const [semantic, id] of Object.entries(target ?? {})) {
        const name = MORPH_NAMES[semantic] ?? threeName(semantic);
        (morphAttributes[name] ??= [])[t] = fromStream(semantic, id, `targets[${t}]`);
      }
    });
    return { attributes, index, morphAttributes };
  }
}

// Puts a level's attributes into a geometry. dispose() first lets a renderer that has drawn
// the geometry free the GPU buffers of the level it replaces (it uploads the new ones on
// the next frame).
function replaceGeometry(geometry, { attributes, index, morphAttributes }) {
  geometry.dispose();
  for (const name of Object.keys(geometry.attributes)) geometry.deleteAttribute(name);
  for (const [name, attribute] of Object.entries(attributes)) geometry.setAttribute(name, attribute);
  geometry.setIndex(index);
  geometry.morphAttributes = morphAttributes;
  geometry.computeBoundingBox();
  geometry.computeBoundingSphere();
}

// The first n elements of an attribute, as a new tightly packed BufferAttribute.
function prefix(attribute, n) {
  const size = attribute.itemSize;
  if (attribute.isInterleavedBufferAttribute) {
    const src = attribute.data.array;
    const stride = attribute.data.stride;
    const out = new src.constructor(n * size);
    for (let i = 0; i < n; i++) for (let c = 0; c < size; c++) out[i * size + c] = src[i * stride + attribute.offset + c];
    return new BufferAttribute(out, size, attribute.normalized);
  }
  return new BufferAttribute(attribute.array.slice(0, n * size), size, attribute.normalized);
}

// ---- loading a .glb or .gltf with range requests ----

/**
 * Loads a .glb or .gltf with the plugin. A .glb is read by ranges: its header and JSON
 * chunk first, then each buffer view the scene needs, and the streams level by level; a
 * .gltf is fetched whole and its external buffers are read by ranges where they hold a
 * stream. Options: those of WavemeshExtension, plus `loader` (a GLTFLoader to use; its
 * other plugins stay), `manager`. Resolves when every mesh shows level 0 (progressive) or
 * its final level; `gltf.userData.wavemesh` is the plugin: its whenComplete() resolves when
 * every stream is done, bytesRequested and requests count the range requests.
 */
export async function loadWavemeshGLTF(url, options = {}) {
  const fetchFn = options.fetch ?? globalThis.fetch;
  const absolute = new URL(url, globalThis.location?.href ?? 'file:///').href;
  const path = LoaderUtils.extractUrlBase(absolute);
  const requests = [];
  const onRequest = (r) => { requests.push(r); options.onRequest?.(r); };
  const head = await fetchRange(absolute, 0, 20, { fetch: fetchFn, onRequest }).catch((e) => {
    if (e.code === StatusCode.TRUNCATED) return null;  // shorter than a GLB header: a small .gltf
    throw e;
  });
  const loader = options.loader ?? new GLTFLoader(options.manager);
  let extension = null;
  const source = {};
  const register = (parser) => (extension = new WavemeshExtension(parser, { ...options, source: source.url ? source : undefined }));
  loader.register(register);
  let data;
  const view = head && new DataView(head.buffer, head.byteOffset, head.byteLength);
  if (view && view.getUint32(0, true) === GLB_MAGIC) {
    if (view.getUint32(4, true) !== 2) throw invalid(`${url}: GLB version ${view.getUint32(4, true)}, expected 2`);
    const total = view.getUint32(8, true);
    const jsonLength = view.getUint32(12, true);
    if (view.getUint32(16, true) !== CHUNK_JSON || 20 + jsonLength > total) throw invalid(`${url}: the GLB does not start with a JSON chunk`);
    const withBinHeader = Math.min(total, 20 + jsonLength + 8);
    const rest = await fetchRange(absolute, 20, withBinHeader, { fetch: fetchFn, onRequest });
    const glb = new Uint8Array(20 + jsonLength);  // header + JSON chunk, no BIN chunk
    glb.set(head, 0);
    glb.set(rest.subarray(0, jsonLength), 20);
    new DataView(glb.buffer).setUint32(8, glb.length, true);
    if (rest.length === jsonLength + 8) {
      const bin = new DataView(rest.buffer, rest.byteOffset + jsonLength, 8);
      if (bin.getUint32(4, true) === CHUNK_BIN) Object.assign(source, { url: absolute, binOffset: 20 + jsonLength + 8 });
    }
    data = glb.buffer;
  } else {
    onRequest({ url: absolute, start: 0, end: Infinity });
    const response = await fetchFn(absolute);
    if (!response.ok) throw new Error(`HTTP ${response.status} for ${url}`);
    data = await response.text();
  }
  let gltf;
  try {
    gltf = await new Promise((resolve, reject) => loader.parse(data, path, resolve, reject));
  } finally {
    loader.unregister(register);
  }
  extension.requests.unshift(...requests.filter((r) => Number.isFinite(r.end)));
  extension.bytesRequested += requests.reduce((s, r) => s + (Number.isFinite(r.end) ? r.end - r.start : 0), 0);
  gltf.userData.wavemesh = extension;
  return gltf;
}
