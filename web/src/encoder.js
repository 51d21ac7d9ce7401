// The JavaScript side of the WebAssembly encoder (dist/wavemesh_encoder.*, C ABI in
// src/wasm_encoder_api.cpp). The encoder module links the decoder's C ABI too, so this class
// also decodes (WavemeshModule's methods). Environment-neutral like decoder.js.
import { StatusCode, WavemeshError, WavemeshModule } from './decoder.js';

/** AttributeQuantization of wavemesh.h. */
export const Quantization = Object.freeze({ EXACT: 0, GRID: 1, OCTAHEDRAL: 2, WEIGHTS: 3 });

const arrayTypes = {
  5120: Int8Array, 5121: Uint8Array, 5122: Int16Array, 5123: Uint16Array, 5125: Uint32Array, 5126: Float32Array,
};

function invalid(message) {
  return new WavemeshError(StatusCode.INVALID_ARGUMENT, message);
}

function bytesOf(array) {
  return new Uint8Array(array.buffer, array.byteOffset, array.byteLength);
}

// Checks one attribute of encode()'s input and returns its values as bytes.
function attributeBytes(a, index, vertexCount) {
  const where = `attributes[${index}]`;
  if (!a || typeof a !== 'object') throw invalid(`${where} is not an object`);
  for (const key of ['id', 'componentType', 'components']) {
    if (!Number.isInteger(a[key]) || a[key] < 0) throw invalid(`${where}.${key} must be a non-negative integer`);
  }
  if (a.id > 0xffffffff) throw invalid(`${where}.id must be below 2^32`);
  const Type = arrayTypes[a.componentType];
  if (!Type) throw invalid(`${where}.componentType ${a.componentType} is not a glTF vertex component type`);
  if (a.components < 1 || a.components > 4) throw invalid(`${where}.components must be 1 to 4, not ${a.components}`);
  const quantization = a.quantization ?? Quantization.EXACT;
  if (!Number.isInteger(quantization) || quantization < 0 || quantization > 3)
    throw invalid(`${where}.quantization must be 0 (exact), 1 (grid), 2 (octahedral) or 3 (weights)`);
  const bits = a.bits ?? 0;
  if (!Number.isInteger(bits) || bits < 0 || bits > 255) throw invalid(`${where}.bits must be an integer in 0..255`);
  if (!(a.array instanceof Type))
    throw invalid(`${where}.array must be a ${Type.name} for componentType ${a.componentType}`);
  if (a.array.length !== vertexCount * a.components)
    throw invalid(`${where}.array has ${a.array.length} values; ${vertexCount} vertices of ${a.components} need ${vertexCount * a.components}`);
  return { bytes: bytesOf(a.array), quantization, bits, normalized: !!a.normalized };
}

/** An instance of the encoder module: encode(), and everything WavemeshModule decodes. */
export class WavemeshEncoderModule extends WavemeshModule {
  static async create(factory, wasmBinary) {
    const base = await WavemeshModule.create(factory, wasmBinary);
    const w = new WavemeshEncoderModule(base._m);
    w._aborted = base._aborted;
    return w;
  }

  /**
   * Encodes a triangle mesh. `mesh.positions`: Float32Array, xyz per vertex; `mesh.indices`:
   * Uint32Array (or any integer array), 3 per triangle; `mesh.attributes`: [{id,
   * componentType, components, normalized, quantization, bits, array}]. Options:
   * positionBits (8..24, default 14), weld (default true).
   */
  encode(mesh, { positionBits = 14, weld = true } = {}) {
    if (!mesh || typeof mesh !== 'object') throw invalid('encode() takes {positions, indices, attributes}');
    const { positions, attributes = [] } = mesh;
    let { indices } = mesh;
    if (!(positions instanceof Float32Array)) throw invalid('positions must be a Float32Array');
    if (positions.length % 3 !== 0) throw invalid(`positions has ${positions.length} values, not 3 per vertex`);
    if (!(indices instanceof Uint32Array)) {
      if (!ArrayBuffer.isView(indices) && !Array.isArray(indices)) throw invalid('indices must be a Uint32Array');
      indices = Uint32Array.from(indices);
    }
    if (!Array.isArray(attributes)) throw invalid('attributes must be an array');
    if (!Number.isInteger(positionBits)) throw invalid('positionBits must be an integer');
    const vertexCount = positions.length / 3;
    const checked = attributes.map((a, i) => attributeBytes(a, i, vertexCount));
    return this._call((m) => {
      const e = m._wm_encoder_new();
      const message = () => this._message(m, m._wm_encoder_message(e));
      try {
        const p = this._copyIn(m, bytesOf(positions));
        const q = this._copyIn(m, bytesOf(indices));
        m._wm_encoder_set_geometry(e, p, vertexCount, q, indices.length);
        m._wm_free(p);
        m._wm_free(q);
        for (let i = 0; i < attributes.length; i++) {
          const a = attributes[i];
          const c = checked[i];
          const d = this._copyIn(m, c.bytes);
          const status = m._wm_encoder_add_attribute(e, a.id >>> 0, a.componentType, a.components, c.normalized ? 1 : 0,
            c.quantization, c.bits, d, c.bytes.length);
          m._wm_free(d);
          if (status !== 0) throw new WavemeshError(status, message());
        }
        const status = m._wm_encoder_run(e, positionBits, weld ? 1 : 0);
        if (status !== 0) throw new WavemeshError(status, message());
        const ptr = m._wm_encoder_bytes(e);
        const bytes = new Uint8Array(m.HEAPU8.buffer.slice(ptr, ptr + m._wm_encoder_byte_length(e)));
        const levels = [];
        for (let k = 0, n = m._wm_encoder_level_count(e); k < n; k++) {
          levels.push({
            byteLength: m._wm_encoder_level_bytes(e, k),
            vertices: m._wm_encoder_level_vertices(e, k),
            triangles: m._wm_encoder_level_triangles(e, k),
          });
        }
        return { bytes, levels };
      } finally {
        m._wm_encoder_free(e);
      }
    });
  }
}
