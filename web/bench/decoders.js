// What bench.mjs times, shared by its Node mode and the page of its Chromium mode
// (bench/page.js), so that both run the same code: the Draco decode as three.js's
// DRACOLoader does it, and the interleaved median timing. No Node or DOM APIs here.

const TYPED = { 5120: Int8Array, 5121: Uint8Array, 5122: Int16Array, 5123: Uint16Array, 5125: Uint32Array, 5126: Float32Array };

export const median = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];

/**
 * Decodes a Draco stream with the draco3d decoder module `m` to positions, indices and the
 * attributes `wanted` ({ uniqueId, componentType, components }, as bench.mjs's dracoEncode
 * returns them) in JS typed arrays of their component types, as three.js's DRACOLoader
 * does (GetAttributeByUniqueId, GetAttributeDataArrayForAllPoints).
 */
export function dracoDecode(m, { bytes, wanted = [] }) {
  const decoder = new m.Decoder();
  const mesh = new m.Mesh();
  const status = decoder.DecodeArrayToMesh(bytes, bytes.length, mesh);
  if (!status.ok()) throw new Error(`draco3d: ${status.error_msg()}`);
  const points = mesh.num_points();
  const faces = mesh.num_faces();
  const dataType = { 5120: m.DT_INT8, 5121: m.DT_UINT8, 5122: m.DT_INT16, 5123: m.DT_UINT16, 5125: m.DT_UINT32, 5126: m.DT_FLOAT32 };
  const read = (attribute, componentType, components) => {
    const Type = TYPED[componentType];
    const values = points * components;
    const byteLength = values * Type.BYTES_PER_ELEMENT;
    const ptr = m._malloc(byteLength);
    decoder.GetAttributeDataArrayForAllPoints(mesh, attribute, dataType[componentType], byteLength, ptr);
    const array = new Type(m.HEAPU8.buffer, ptr, values).slice();
    m._free(ptr);
    return array;
  };
  const positions = read(decoder.GetAttribute(mesh, decoder.GetAttributeId(mesh, m.POSITION)), 5126, 3);
  const attributes = wanted.map((f) => {
    const attribute = decoder.GetAttributeByUniqueId(mesh, f.uniqueId);
    if (attribute.num_components() !== f.components) throw new Error(`draco3d: attribute ${f.uniqueId} has ${attribute.num_components()} components, not ${f.components}`);
    return read(attribute, f.componentType, f.components);
  });
  const iBytes = faces * 12;
  const iPtr = m._malloc(iBytes);
  decoder.GetTrianglesUInt32Array(mesh, iBytes, iPtr);
  const indices = new Uint32Array(m.HEAPU32.buffer, iPtr, faces * 3).slice();
  m._free(iPtr);
  m.destroy(mesh);
  m.destroy(decoder);
  return { positions, indices, attributes };
}

/**
 * Times each of `fns` (functions of no argument) `runs` times, interleaved: warm-up rounds
 * calling each once (at least three, and until 300 ms have passed: V8 compiles the hot wasm
 * functions with its optimizing tier in background threads, late on a busy machine, and the
 * first decodes can take several times as long), then round r calls every function once,
 * starting with function r mod n, so that a noisy stretch of the machine hits every codec
 * alike. Returns, per function, the median in ms, every time (in call order) and the output
 * of its last call.
 */
export function timeInterleaved(fns, runs) {
  let outs;
  const start = performance.now();
  for (let w = 0; w < 3 || performance.now() - start < 300; w++) outs = fns.map((f) => f());
  const times = fns.map(() => []);
  for (let r = 0; r < runs; r++) {
    for (let j = 0; j < fns.length; j++) {
      const k = (r + j) % fns.length;
      const s = performance.now();
      outs[k] = fns[k]();
      times[k].push(performance.now() - s);
    }
  }
  return times.map((t, k) => ({ ms: median(t), times: t, out: outs[k] }));
}

/** What a decode's output is checked by: per primitive, vertices, triangles, attributes. */
export const shape = (outs) => outs.map((o) => ({
  vertices: o.positions.length / 3, triangles: o.indices.length / 3, attributes: o.attributes.length,
}));
