// Reads accessors of a .gltf (external or data-URI buffers) or .glb in Node, for comparing
// what the plugin decoded with what the native gltf-transcode decoded.
import { readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';

const COMPONENTS = { SCALAR: 1, VEC2: 2, VEC3: 3, VEC4: 4, MAT2: 4, MAT3: 9, MAT4: 16 };
const TYPES = { 5120: Int8Array, 5121: Uint8Array, 5122: Int16Array, 5123: Uint16Array, 5125: Uint32Array, 5126: Float32Array };

export function readGltf(path) {
  const file = readFileSync(path);
  let json;
  let bin = null;
  if (file.readUInt32LE(0) === 0x46546c67) {
    const jsonLength = file.readUInt32LE(12);
    json = JSON.parse(file.subarray(20, 20 + jsonLength).toString('utf8'));
    const at = 20 + jsonLength;
    if (at + 8 <= file.length) bin = file.subarray(at + 8, at + 8 + file.readUInt32LE(at));
  } else {
    json = JSON.parse(file.toString('utf8'));
  }
  const buffers = (json.buffers ?? []).map((b, i) => {
    if (b.uri === undefined) return i === 0 ? bin : null;
    if (b.uri.startsWith('data:')) return Buffer.from(b.uri.slice(b.uri.indexOf(',') + 1), 'base64');
    return readFileSync(join(dirname(path), decodeURIComponent(b.uri)));
  });
  return { json, buffers, path };
}

/** The values of accessor `index`, tightly packed, as a typed array of its component type. */
export function accessorValues(gltf, index) {
  const a = gltf.json.accessors[index];
  const Type = TYPES[a.componentType];
  const n = COMPONENTS[a.type];
  const out = new Type(a.count * n);
  if (a.bufferView === undefined) return out;
  const view = gltf.json.bufferViews[a.bufferView];
  const buffer = gltf.buffers[view.buffer];
  const base = (view.byteOffset ?? 0) + (a.byteOffset ?? 0);
  const stride = view.byteStride ?? n * Type.BYTES_PER_ELEMENT;
  const dv = new DataView(buffer.buffer, buffer.byteOffset, buffer.byteLength);
  const get = {
    5120: (o) => dv.getInt8(o), 5121: (o) => dv.getUint8(o), 5122: (o) => dv.getInt16(o, true), 5123: (o) => dv.getUint16(o, true),
    5125: (o) => dv.getUint32(o, true), 5126: (o) => dv.getFloat32(o, true),
  }[a.componentType];
  for (let i = 0; i < a.count; i++) for (let c = 0; c < n; c++) out[i * n + c] = get(base + i * stride + c * Type.BYTES_PER_ELEMENT);
  if (a.sparse) throw new Error('sparse accessors are not read here');
  return out;
}
