// The JavaScript side of the WebAssembly decoder: wraps the C ABI of src/wasm_api.cpp in
// typed arrays and exceptions. Environment-neutral: the caller hands over the emscripten
// factory and the .wasm bytes (index.js does it for Node and browsers).

/** Status codes, as wavemesh::StatusCode; INTERNAL is this package's own (a trap). */
export const StatusCode = Object.freeze({
  OK: 0,
  INVALID_ARGUMENT: 1,
  BAD_HEADER: 2,
  UNSUPPORTED_VERSION: 3,
  TRUNCATED: 4,
  CORRUPT: 5,
  TRAILING_BYTES: 6,
  INTERNAL: 100,
});

const codeNames = Object.fromEntries(Object.entries(StatusCode).map(([k, v]) => [v, k]));

/** An error of the codec (or of this package), with the codec's status code. */
export class WavemeshError extends Error {
  constructor(code, message) {
    const name = codeNames[code] ?? `STATUS_${code}`;
    super(`wavemesh: ${name}: ${message}`);
    this.name = 'WavemeshError';
    this.code = code;
    this.codeName = name;
    this.detail = message;
  }
}

// glTF componentType -> typed array constructor.
const arrayTypes = {
  5120: Int8Array, 5121: Uint8Array, 5122: Int16Array, 5123: Uint16Array, 5125: Uint32Array, 5126: Float32Array,
};

function toBytes(data) {
  if (data instanceof Uint8Array) return data;
  if (data instanceof ArrayBuffer) return new Uint8Array(data);
  if (ArrayBuffer.isView(data)) return new Uint8Array(data.buffer, data.byteOffset, data.byteLength);
  throw new WavemeshError(StatusCode.INVALID_ARGUMENT, 'expected a Uint8Array, an ArrayBuffer or a typed array');
}

/**
 * One instance of the WebAssembly module. After a trap (which the decoder should never
 * cause, but memory can run out) the instance is marked dead and every later call throws;
 * the top-level functions of index.js then make a new one.
 */
export class WavemeshModule {
  constructor(module) {
    this._m = module;
    this.dead = false;
  }

  static async create(factory, wasmBinary) {
    let aborted = null;
    const module = await factory({
      wasmBinary,
      print: () => {},
      printErr: () => {},
      onAbort: (what) => { aborted = what; },
    });
    const w = new WavemeshModule(module);
    w._aborted = () => aborted;
    return w;
  }

  _call(fn) {
    if (this.dead) throw new WavemeshError(StatusCode.INTERNAL, 'the decoder module stopped after an earlier failure');
    try {
      return fn(this._m);
    } catch (e) {
      if (e instanceof WavemeshError) throw e;
      this.dead = true;
      const why = (this._aborted && this._aborted()) || (e && e.message) || String(e);
      throw new WavemeshError(StatusCode.INTERNAL, `the WebAssembly decoder failed: ${why}`);
    }
  }

  _copyIn(m, bytes) {
    const ptr = m._wm_malloc(bytes.length);
    m.HEAPU8.set(bytes, ptr);
    return ptr;
  }

  _message(m, ptr) {
    const heap = m.HEAPU8;
    let end = ptr;
    while (heap[end] !== 0) end++;
    return new TextDecoder().decode(heap.subarray(ptr, end));
  }

  // Copies a WmMesh out of the module's memory (and frees it); throws its error if it has one.
  _takeMesh(m, h) {
    try {
      const status = m._wm_mesh_status(h);
      if (status !== 0) throw new WavemeshError(status, this._message(m, m._wm_mesh_message(h)));
      const vertexCount = m._wm_mesh_vertex_count(h);
      const triangleCount = m._wm_mesh_triangle_count(h);
      const f32 = (ptr, n) => new Float32Array(m.HEAPU8.buffer.slice(ptr, ptr + 4 * n));
      const u32 = (ptr, n) => new Uint32Array(m.HEAPU8.buffer.slice(ptr, ptr + 4 * n));
      const attributes = [];
      const count = m._wm_mesh_attribute_count(h);
      for (let i = 0; i < count; i++) {
        const componentType = m._wm_mesh_attribute_component_type(h, i);
        const Type = arrayTypes[componentType];
        if (!Type) throw new WavemeshError(StatusCode.CORRUPT, `attribute ${i} has component type ${componentType}`);
        const ptr = m._wm_mesh_attribute_data(h, i);
        const length = m._wm_mesh_attribute_byte_length(h, i);
        attributes.push({
          id: m._wm_mesh_attribute_id(h, i),
          componentType,
          components: m._wm_mesh_attribute_components(h, i),
          normalized: m._wm_mesh_attribute_normalized(h, i) !== 0,
          array: new Type(m.HEAPU8.buffer.slice(ptr, ptr + length)),
        });
      }
      return {
        level: m._wm_mesh_level(h),
        levelCount: m._wm_mesh_level_count(h),
        vertexCount,
        triangleCount,
        positions: f32(m._wm_mesh_positions(h), 3 * vertexCount),
        indices: u32(m._wm_mesh_indices(h), 3 * triangleCount),
        gridPositions: u32(m._wm_mesh_grid_positions(h), 3 * vertexCount),
        attributes,
      };
    } finally {
      m._wm_mesh_free(h);
    }
  }

  /** Decodes `data` up to `level` (default: the full mesh). */
  decode(data, { level = -1 } = {}) {
    const bytes = toBytes(data);
    if (!Number.isInteger(level)) throw new WavemeshError(StatusCode.INVALID_ARGUMENT, 'level must be an integer');
    return this._call((m) => {
      const ptr = this._copyIn(m, bytes);
      let h;
      try {
        h = m._wm_decode(ptr, bytes.length, level);
      } finally {
        m._wm_free(ptr);
      }
      return this._takeMesh(m, h);
    });
  }

  /** Reads the header and the level table of a stream without decoding it. */
  readInfo(data) {
    const bytes = toBytes(data);
    return this._call((m) => {
      const ptr = this._copyIn(m, bytes);
      const h = m._wm_read_info(ptr, bytes.length);
      m._wm_free(ptr);
      try {
        const status = m._wm_info_status(h);
        if (status !== 0) throw new WavemeshError(status, this._message(m, m._wm_info_message(h)));
        const levels = [];
        for (let k = 0, n = m._wm_info_level_count(h); k < n; k++) {
          levels.push({
            vertices: m._wm_info_level_vertices(h, k),
            triangles: m._wm_info_level_triangles(h, k),
            bytes: m._wm_info_level_bytes(h, k),
            regular: m._wm_info_level_regular(h, k) !== 0,
          });
        }
        return {
          version: m._wm_info_version(h),
          positionBits: m._wm_info_position_bits(h),
          origin: [0, 1, 2].map((a) => m._wm_info_origin(h, a)),
          step: m._wm_info_step(h),
          vertices: m._wm_info_vertices(h),
          triangles: m._wm_info_triangles(h),
          bytes: m._wm_info_bytes(h),
          levels,
        };
      } finally {
        m._wm_info_free(h);
      }
    });
  }

  /** An incremental decoder on this module. */
  createStreamDecoder() {
    return new StreamDecoder(this);
  }
}

/**
 * Incremental decoding: feed bytes as they arrive; every level is decoded as soon as its
 * chunk is complete and returned by the feed() that completed it, coarsest first.
 */
export class StreamDecoder {
  constructor(wasm) {
    this._w = wasm;
    this._h = wasm._call((m) => m._wm_decoder_new());
    this._error = null;
  }

  _live() {
    if (this._error) throw this._error;
    if (!this._h) throw new WavemeshError(StatusCode.INVALID_ARGUMENT, 'the decoder was disposed');
  }

  /** Appends bytes; returns the meshes of the levels they completed (possibly none). */
  feed(data) {
    this._live();
    const bytes = toBytes(data);
    try {
      return this._w._call((m) => {
        const ptr = this._w._copyIn(m, bytes);
        const status = m._wm_decoder_feed(this._h, ptr, bytes.length);
        m._wm_free(ptr);
        const meshes = [];
        for (let h = m._wm_decoder_take_mesh(this._h); h; h = m._wm_decoder_take_mesh(this._h))
          meshes.push(this._w._takeMesh(m, h));
        if (status !== 0) throw new WavemeshError(status, this._w._message(m, m._wm_decoder_message(this._h)));
        return meshes;
      });
    } catch (e) {
      this._error = e;
      if (e.code === StatusCode.INTERNAL) this._h = 0;
      throw e;
    }
  }

  /** Levels decoded so far (0 before the base mesh is complete). */
  get levelsDecoded() { return this._h ? this._w._call((m) => m._wm_decoder_levels_decoded(this._h)) : 0; }
  /** Levels in the stream (base included), known once the header is in; 0 before. */
  get levelCount() { return this._h ? this._w._call((m) => m._wm_decoder_level_count(this._h)) : 0; }
  /** True once every level has been decoded. */
  get complete() { return this._h ? this._w._call((m) => m._wm_decoder_complete(this._h)) !== 0 : false; }
  /** Bytes fed so far. */
  get bytesReceived() { return this._h ? this._w._call((m) => m._wm_decoder_bytes_received(this._h)) : 0; }
  /** Bytes of the whole stream, known once the header is in; 0 before. */
  get streamBytes() { return this._h ? this._w._call((m) => m._wm_decoder_stream_bytes(this._h)) : 0; }

  /** The finest level decoded so far; throws TRUNCATED before the base mesh is complete. */
  currentMesh() {
    this._live();
    return this._w._call((m) => {
      const h = m._wm_decoder_current_mesh(this._h);
      if (!h) throw new WavemeshError(StatusCode.TRUNCATED, 'no level is complete yet');
      return this._w._takeMesh(m, h);
    });
  }

  /** Throws unless every level has been decoded (the stream ended early: TRUNCATED). */
  finish() {
    this._live();
    if (!this.complete) {
      const n = this.levelCount;
      throw new WavemeshError(StatusCode.TRUNCATED, n
        ? `the stream ended after ${this.levelsDecoded} of ${n} levels (${this.bytesReceived} of ${this.streamBytes} bytes)`
        : `the stream ended inside its header (${this.bytesReceived} bytes)`);
    }
  }

  /** Frees the decoder's memory in the module. */
  dispose() {
    if (this._h && !this._w.dead) this._w._call((m) => m._wm_decoder_free(this._h));
    this._h = 0;
  }
}
