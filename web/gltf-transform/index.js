// EXT_wavemesh_compression for glTF-Transform (@gltf-transform/core 4): reads primitives
// compressed by gltf-transcode (or by this extension) into plain accessors, and writes every
// triangle primitive as a Wavemesh stream with the choices `gltf-transcode encode` makes
// (stream ids, quantization per semantic, the extension object with its level index, accessors
// without a bufferView unless `fallback`). See ../README.md, "glTF-Transform".
import { Extension, GLB_BUFFER, Primitive, PropertyType } from '@gltf-transform/core';
import { getEncoderModule, getModule, Quantization } from '../index.js';

const NAME = 'EXT_wavemesh_compression';

/** gltf-transcode encode's defaults (bits 0: the semantic's values are stored exactly). */
export const WAVEMESH_DEFAULTS = Object.freeze({
  positionBits: 14,
  normalBits: 10,
  texcoordBits: 12,
  colorBits: 8,
  genericBits: 12,
  fallback: false,
});

const TYPES = { 1: 'SCALAR', 2: 'VEC2', 3: 'VEC3', 4: 'VEC4' };
const COMPONENTS = { SCALAR: 1, VEC2: 2, VEC3: 3, VEC4: 4 };
const ARRAYS = {
  5120: Int8Array, 5121: Uint8Array, 5122: Int16Array, 5123: Uint16Array, 5125: Uint32Array, 5126: Float32Array,
};
const FLOAT = 5126;
const UNSIGNED_BYTE = 5121;
const UNSIGNED_SHORT = 5123;
const UNSIGNED_INT = 5125;
const ARRAY_BUFFER = 34962;
const ELEMENT_ARRAY_BUFFER = 34963;

function fail(message) {
  return new Error(`[${NAME}] ${message}`);
}

/** Checks encoder options (the ranges gltf-transcode accepts) and fills in the defaults. */
export function checkWavemeshOptions(options = {}) {
  if (options === null || typeof options !== 'object') throw fail('options must be an object');
  const o = { ...WAVEMESH_DEFAULTS };
  for (const [key, value] of Object.entries(options)) {
    if (value === undefined) continue;
    if (!(key in WAVEMESH_DEFAULTS)) throw fail(`unknown option "${key}" (known: ${Object.keys(WAVEMESH_DEFAULTS).join(', ')})`);
    o[key] = value;
  }
  const integer = (key, lo, hi, zeroOk) => {
    const v = o[key];
    if (!Number.isInteger(v) || !((v >= lo && v <= hi) || (zeroOk && v === 0)))
      throw fail(`${key} must be ${zeroOk ? `0 (exact) or ${lo}..${hi}` : `${lo}..${hi}`}, not ${v}`);
  };
  integer('positionBits', 8, 24, false);
  integer('normalBits', 2, 16, true);
  integer('texcoordBits', 1, 24, true);
  integer('colorBits', 1, 24, true);
  integer('genericBits', 1, 24, true);
  if (typeof o.fallback !== 'boolean') throw fail('fallback must be true or false');
  return o;
}

/**
 * How the stream stores one attribute, as gltf-transcode encode chooses it: integers exactly;
 * float NORMAL (VEC3) and TANGENT (VEC4) in octahedral coordinates, WEIGHTS_n (the only
 * weight set, 2+ components) as weights, TEXCOORD_n / COLOR_n / others on a grid; morph
 * target attributes on a grid at the bits of their semantic (POSITION: genericBits).
 */
export function chooseQuantization(semantic, target, componentType, components, weightSets, options) {
  const exact = { quantization: Quantization.EXACT, bits: 0 };
  if (componentType !== FLOAT) return exact;
  let bits = options.genericBits;
  let quantization = Quantization.GRID;
  if (target) {
    bits = semantic === 'NORMAL' || semantic === 'TANGENT' ? options.normalBits
      : semantic.startsWith('TEXCOORD_') ? options.texcoordBits
        : semantic.startsWith('COLOR_') ? options.colorBits
          : options.genericBits;
  } else if ((semantic === 'NORMAL' && components === 3) || (semantic === 'TANGENT' && components === 4)) {
    bits = options.normalBits;
    quantization = Quantization.OCTAHEDRAL;
  } else if (semantic.startsWith('TEXCOORD_')) {
    bits = options.texcoordBits;
  } else if (semantic.startsWith('COLOR_')) {
    bits = options.colorBits;
  } else if (semantic.startsWith('WEIGHTS_') && weightSets === 1 && components >= 2) {
    bits = Math.min(options.genericBits, 16);
    quantization = Quantization.WEIGHTS;
  }
  if (bits <= 0) return exact;
  if (quantization !== Quantization.GRID) bits = Math.max(bits, 2);
  return { quantization, bits };
}

// The triangle list of a primitive (strips and fans as gltf-transcode turns them into lists).
function triangleList(prim, vertexCount, where) {
  const indices = prim.getIndices();
  let v;
  if (indices) {
    v = indices.getArray();
    for (let i = 0; i < v.length; i++) {
      if (v[i] >= vertexCount) throw fail(`${where}: index ${i} is ${v[i]}, but POSITION has ${vertexCount} vertices`);
    }
  } else {
    v = new Uint32Array(vertexCount).map((_, i) => i);
  }
  const mode = prim.getMode();
  if (mode === Primitive.Mode.TRIANGLES) {
    if (v.length % 3 !== 0) throw fail(`${where}: ${v.length} indices do not make whole triangles`);
    return Uint32Array.from(v);
  }
  if (v.length < 3) return new Uint32Array(0);
  const out = new Uint32Array(3 * (v.length - 2));
  for (let i = 0; i + 2 < v.length; i++) {
    if (mode === Primitive.Mode.TRIANGLE_STRIP) out.set([v[i], v[i + 1 + (i % 2)], v[i + 2 - (i % 2)]], 3 * i);
    else out.set([v[i + 1], v[i + 2], v[0]], 3 * i);
  }
  return out;
}

// An accessor's elements as floats (normalized integers as their float values).
function floatElements(accessor) {
  if (accessor.getComponentType() === FLOAT) return Float32Array.from(accessor.getArray());
  const n = accessor.getElementSize();
  const out = new Float32Array(accessor.getCount() * n);
  const element = [];
  for (let i = 0; i < accessor.getCount(); i++) out.set(accessor.getElement(i, element), i * n);
  return out;
}

function bounds(array, components) {
  const min = new Array(components).fill(Infinity);
  const max = new Array(components).fill(-Infinity);
  for (let i = 0; i < array.length; i += components) {
    for (let c = 0; c < components; c++) {
      const x = array[i + c];
      if (x < min[c]) min[c] = x;
      if (x > max[c]) max[c] = x;
    }
  }
  return { min: min.map(Math.fround), max: max.map(Math.fround) };
}

function indexComponentType(preferred, vertices) {
  if (preferred === UNSIGNED_BYTE && vertices <= 0xff) return UNSIGNED_BYTE;
  if ((preferred === UNSIGNED_BYTE || preferred === UNSIGNED_SHORT) && vertices <= 0xffff) return UNSIGNED_SHORT;
  return UNSIGNED_INT;
}

// Bytes of a typed array, padded to a multiple of 4 (fallback buffer views stay aligned).
function paddedBytes(array) {
  const bytes = new Uint8Array(array.buffer, array.byteOffset, array.byteLength);
  const out = new Uint8Array(Math.ceil(bytes.length / 4) * 4);
  out.set(bytes);
  return out;
}

/** EXT_wavemesh_compression: progressive lossless mesh compression. */
export class EXTWavemeshCompression extends Extension {
  static EXTENSION_NAME = NAME;

  extensionName = NAME;
  prereadTypes = [PropertyType.PRIMITIVE];
  prewriteTypes = [PropertyType.ACCESSOR];
  readDependencies = ['wavemesh.decoder'];
  writeDependencies = ['wavemesh.encoder'];

  _decoder = null;
  _encoder = null;
  _options = checkWavemeshOptions();

  /** 'wavemesh.decoder': a WavemeshModule (getModule()); 'wavemesh.encoder': a WavemeshEncoderModule (getEncoderModule()). */
  install(key, dependency) {
    if (dependency === undefined || dependency === null) return this;
    if (key === 'wavemesh.decoder') this._decoder = dependency;
    if (key === 'wavemesh.encoder') this._encoder = dependency;
    return this;
  }

  /** Encoder options (WAVEMESH_DEFAULTS for the missing ones). */
  setEncoderOptions(options) {
    this._options = checkWavemeshOptions(options);
    return this;
  }

  getEncoderOptions() {
    return { ...this._options };
  }

  _decoderModule() {
    const m = this._decoder && !this._decoder.dead ? this._decoder : this._encoder;
    if (!m || m.dead) {
      throw fail('no decoder: io.registerDependencies(await wavemeshDependencies()) (or { "wavemesh.decoder": await getModule() }) before reading');
    }
    return m;
  }

  preread(context) {
    const json = context.jsonDoc.json;
    const decoded = new Map(); // bufferView -> decoded mesh
    (json.meshes ?? []).forEach((meshDef, m) => {
      (meshDef.primitives ?? []).forEach((primDef, p) => {
        const ext = primDef.extensions?.[NAME];
        if (ext === undefined) return;
        const where = `/meshes/${m}/primitives/${p}/extensions/${NAME}`;
        this._readPrimitive(context, primDef, ext, where, decoded);
      });
    });
    return this;
  }

  _readPrimitive(context, primDef, ext, where, decoded) {
    const json = context.jsonDoc.json;
    if (!ext || typeof ext !== 'object') throw fail(`${where} is not an object`);
    const views = json.bufferViews ?? [];
    if (!Number.isInteger(ext.bufferView) || ext.bufferView < 0 || ext.bufferView >= views.length)
      throw fail(`${where}/bufferView is not a buffer view index`);
    if (!ext.attributes || typeof ext.attributes !== 'object' || ext.attributes.POSITION !== 0)
      throw fail(`${where}/attributes must map POSITION to 0`);
    if ((primDef.mode ?? 4) !== 4) throw fail(`${where}: the primitive's mode must be 4 (TRIANGLES)`);
    if (primDef.attributes?.POSITION === undefined) throw fail(`${where}: the primitive has no POSITION`);
    if (primDef.indices === undefined) throw fail(`${where}: the primitive has no indices`);
    let mesh = decoded.get(ext.bufferView);
    if (!mesh) {
      const view = views[ext.bufferView];
      const buffer = (json.buffers ?? [])[view.buffer];
      if (!buffer) throw fail(`${where}: buffer view ${ext.bufferView} has no buffer`);
      const resource = context.jsonDoc.resources[buffer.uri ?? GLB_BUFFER];
      if (!resource) throw fail(`${where}: the data of buffer ${view.buffer} is missing`);
      const offset = view.byteOffset ?? 0;
      if (offset + view.byteLength > resource.byteLength)
        throw fail(`${where}: buffer view ${ext.bufferView} ends after its buffer`);
      const bytes = new Uint8Array(resource.buffer, resource.byteOffset + offset, view.byteLength);
      try {
        mesh = this._decoderModule().decode(bytes);
      } catch (e) {
        throw fail(`${where}: the stream in buffer view ${ext.bufferView} does not decode: ${e.message}`);
      }
      if (mesh.level + 1 !== mesh.levelCount)
        throw fail(`${where}: the stream in buffer view ${ext.bufferView} is truncated: ${mesh.level + 1} of ${mesh.levelCount} levels are complete`);
      if (!Array.isArray(ext.levels)) throw fail(`${where}/levels must be an array`);
      if (ext.levels.length !== mesh.levelCount)
        throw fail(`${where}/levels has ${ext.levels.length} entries, the stream ${mesh.levelCount} levels`);
      decoded.set(ext.bufferView, mesh);
    }
    const accessorDef = (index, path) => {
      const def = (json.accessors ?? [])[index];
      if (!def) throw fail(`${where}: ${path} is not an accessor index`);
      return def;
    };
    const set = (index, array, path) => {
      const def = accessorDef(index, path);
      const components = COMPONENTS[def.type];
      if (def.count * components !== array.length)
        throw fail(`${where}: the accessor of ${path} has ${def.count} elements, the decoded stream ${array.length / (components || 1)}`);
      const Type = ARRAYS[def.componentType];
      context.accessors[index].setArray(array instanceof Type ? array : Type.from(array));
    };
    const setAttribute = (semantic, id, accessor, path) => {
      if (accessor === undefined) throw fail(`${where}: ${path} is mapped but the primitive has no such attribute`);
      let record = null;
      for (const a of mesh.attributes) if (a.id === id) record = a; // the last record of an id
      if (!record) throw fail(`${where}: ${path} maps to stream id ${id}, which the stream does not hold`);
      const def = accessorDef(accessor, path);
      if (def.componentType !== record.componentType || COMPONENTS[def.type] !== record.components || !!def.normalized !== record.normalized) {
        throw fail(`${where}: ${path}: the accessor (${def.type}, componentType ${def.componentType}${def.normalized ? ', normalized' : ''}) does not match stream id ${id} (${record.components} components, componentType ${record.componentType}${record.normalized ? ', normalized' : ''})`);
      }
      set(accessor, record.array, path);
    };
    set(primDef.attributes.POSITION, mesh.positions, 'POSITION');
    if (accessorDef(primDef.indices, 'indices').type !== 'SCALAR') throw fail(`${where}: the indices accessor is not SCALAR`);
    const indexType = accessorDef(primDef.indices, 'indices').componentType;
    const largest = { [UNSIGNED_BYTE]: 0xff, [UNSIGNED_SHORT]: 0xffff, [UNSIGNED_INT]: 0xffffffff }[indexType];
    if (largest === undefined) throw fail(`${where}: the indices accessor has componentType ${indexType}, not an unsigned integer type`);
    if (mesh.vertexCount - 1 > largest) throw fail(`${where}: ${mesh.vertexCount} vertices do not fit the indices accessor's componentType ${indexType}`);
    set(primDef.indices, mesh.indices, 'indices');
    for (const [semantic, id] of Object.entries(ext.attributes)) {
      if (semantic === 'POSITION') continue;
      if (!Number.isInteger(id) || id < 0) throw fail(`${where}/attributes/${semantic} is not a stream id`);
      setAttribute(semantic, id, primDef.attributes[semantic], `attributes/${semantic}`);
    }
    if (ext.targets !== undefined) {
      if (!Array.isArray(ext.targets)) throw fail(`${where}/targets must be an array`);
      if (ext.targets.length && ext.targets.length !== (primDef.targets ?? []).length)
        throw fail(`${where}/targets has ${ext.targets.length} entries, the primitive ${(primDef.targets ?? []).length} morph targets`);
      ext.targets.forEach((map, t) => {
        for (const [semantic, id] of Object.entries(map ?? {})) {
          if (!Number.isInteger(id) || id < 0) throw fail(`${where}/targets/${t}/${semantic} is not a stream id`);
          setAttribute(semantic, id, primDef.targets[t][semantic], `targets/${t}/${semantic}`);
        }
      });
    }
  }

  read() {
    return this;
  }

  prewrite(context) {
    const doc = this.document;
    const logger = doc.getLogger();
    const options = this._options;
    const root = doc.getRoot();
    const accessorIndex = new Map(root.listAccessors().map((a, i) => [a, i]));
    const groups = new Map(); // key -> encoded group (or null when it was not compressed)
    const primitiveGroup = new Map(); // Primitive -> encoded group
    const fallbackViews = new Map(); // Buffer -> Uint8Array[]
    const streamViews = new Map(); // Buffer -> Uint8Array[]
    const accessorDefs = context.jsonDoc.json.accessors;
    const push = (map, buffer, data) => {
      if (!map.has(buffer)) map.set(buffer, []);
      map.get(buffer).push(data);
    };

    root.listMeshes().forEach((mesh, m) => {
      mesh.listPrimitives().forEach((prim, p) => {
        const where = `/meshes/${m}/primitives/${p}`;
        const mode = prim.getMode();
        if (mode !== Primitive.Mode.TRIANGLES && mode !== Primitive.Mode.TRIANGLE_STRIP && mode !== Primitive.Mode.TRIANGLE_FAN) return;
        const key = JSON.stringify([
          mode, prim.getIndices() ? accessorIndex.get(prim.getIndices()) : null,
          prim.listSemantics().map((s) => [s, accessorIndex.get(prim.getAttribute(s))]),
          prim.listTargets().map((t) => t.listSemantics().map((s) => [s, accessorIndex.get(t.getAttribute(s))])),
        ]);
        if (!groups.has(key)) {
          let group = null;
          try {
            group = this._encodePrimitive(prim, where, options, context);
          } catch (e) {
            if (!e.skip) throw e;
            logger.warn(`[${NAME}] ${where} is not compressed: ${e.message}`);
          }
          if (group) {
            const buffer = prim.getAttribute('POSITION').getBuffer() ?? root.listBuffers()[0];
            for (const def of group.defs) {
              def.index = accessorDefs.length;
              accessorDefs.push(def.json);
              if (def.fallback) push(fallbackViews, buffer, def.fallback);
            }
            push(streamViews, buffer, group.stream);
          }
          groups.set(key, group);
        }
        if (groups.get(key)) primitiveGroup.set(prim, groups.get(key));
      });
    });

    // Accessors used by compressed primitives only are written here (the core writer skips
    // them); any other use keeps the accessor as it is, for that use.
    const compressed = new Set(primitiveGroup.keys());
    for (const group of new Set(primitiveGroup.values())) {
      for (const [accessor, def] of group.accessorDefs) {
        if (context.accessorIndexMap.has(accessor)) continue;
        const exclusive = accessor.listParents().every((parent) => parent.propertyType === PropertyType.ROOT
          || (parent.propertyType === PropertyType.PRIMITIVE && compressed.has(parent))
          || (parent.propertyType === PropertyType.PRIMITIVE_TARGET
            && parent.listParents().every((q) => q.propertyType === PropertyType.ROOT || compressed.has(q))));
        if (exclusive) context.accessorIndexMap.set(accessor, def.index);
      }
    }
    // Fallback data first, then the streams: the views of the fallback accessors stay
    // 4-byte aligned whatever the stream lengths.
    for (const [buffer, list] of fallbackViews) for (const data of list) push(context.otherBufferViews, buffer, data);
    for (const [buffer, list] of streamViews) for (const data of list) push(context.otherBufferViews, buffer, data);
    context.extensionData[NAME] = { primitiveGroup };
    logger.debug(`[${NAME}] compressed ${new Set(primitiveGroup.values()).size} primitive(s)`);
    return this;
  }

  // Encodes one primitive; returns the stream, the accessor definitions of the decoded mesh
  // and the extension object, or throws (e.skip: the primitive stays uncompressed).
  _encodePrimitive(prim, where, options, context) {
    const skip = (message) => Object.assign(fail(message), { skip: true, message });
    const encoder = this._encoder;
    if (!encoder || encoder.dead) {
      throw fail('no encoder: io.registerDependencies(await wavemeshDependencies()) (or { "wavemesh.encoder": await getEncoderModule() }), or use the wavemesh() transform, before writing');
    }
    const position = prim.getAttribute('POSITION');
    if (!position) throw skip('no POSITION attribute');
    if (position.getType() !== 'VEC3') throw skip('POSITION is not a VEC3 accessor');
    if (position.getSparse && position.getSparse()) throw skip('sparse POSITION');
    const vertexCount = position.getCount();
    const positions = floatElements(position);
    for (let i = 0; i < positions.length; i++) if (!Number.isFinite(positions[i])) throw skip('POSITION has a coordinate that is not finite');
    const check = (accessor, path) => {
      if (accessor.getCount() !== vertexCount) throw fail(`${where}/${path} has ${accessor.getCount()} elements, POSITION has ${vertexCount}`);
    };
    const indices = triangleList(prim, vertexCount, where);
    if (!indices.length) throw skip('no triangles');

    const semantics = prim.listSemantics();
    const weightSets = semantics.filter((s) => s.startsWith('WEIGHTS_')).length;
    const attributes = [];
    const idOf = new Map(); // Accessor -> stream id
    const add = (semantic, accessor, target, path) => {
      check(accessor, path);
      if (idOf.has(accessor)) return;
      const components = accessor.getElementSize();
      if (components > 4) throw skip(`${semantic} is a ${accessor.getType()} accessor; the stream holds SCALAR and VEC2..4 attributes`);
      const componentType = accessor.getComponentType();
      const q = chooseQuantization(semantic, target, componentType, components, weightSets, options);
      const id = attributes.length + 1;
      const Type = ARRAYS[componentType];
      const array = accessor.getArray();
      attributes.push({
        id, componentType, components, normalized: accessor.getNormalized(), ...q,
        array: array instanceof Type ? array : Type.from(array),
        accessor, semantic,
      });
      idOf.set(accessor, id);
    };
    for (const semantic of semantics) if (semantic !== 'POSITION') add(semantic, prim.getAttribute(semantic), false, `attributes/${semantic}`);
    prim.listTargets().forEach((t, k) => {
      for (const semantic of t.listSemantics()) add(semantic, t.getAttribute(semantic), true, `targets/${k}/${semantic}`);
    });

    let stream;
    try {
      stream = encoder.encode({ positions, indices, attributes }, { positionBits: options.positionBits, weld: true });
    } catch (e) {
      if (e.code === 100) throw e; // the module failed: no point going on
      throw skip(`the codec cannot encode it: ${e.message}`);
    }
    const decoded = encoder.decode(stream.bytes);
    const n = decoded.vertexCount;

    // The accessors describe the decoded mesh; with fallback they hold it.
    const defs = [];
    const accessorDefs = new Map(); // Accessor -> def (the first written for it)
    const define = (accessor, array, components, componentType, normalized, withBounds, target) => {
      const json = accessor ? context.createAccessorDef(accessor) : {};
      json.type = TYPES[components];
      json.componentType = componentType;
      json.count = array.length / components;
      if (normalized) json.normalized = true;
      else delete json.normalized;
      delete json.min;
      delete json.max;
      delete json.sparse;
      if (withBounds) Object.assign(json, bounds(array, components));
      const def = { json, fallback: options.fallback ? paddedBytes(array) : null, target, index: -1 };
      defs.push(def);
      if (accessor && !accessorDefs.has(accessor)) accessorDefs.set(accessor, def);
      return def;
    };
    const attributeDefs = {};
    const map = {};
    const positionDef = define(position, decoded.positions, 3, FLOAT, false, true, ARRAY_BUFFER);
    const byId = new Map(); // id -> def, an accessor used twice is written once
    const attributeDef = (semantic, accessor, withBounds) => {
      const id = idOf.get(accessor);
      if (!byId.has(id)) {
        const record = decoded.attributes.find((a) => a.id === id);
        byId.set(id, define(accessor, record.array, record.components, record.componentType, record.normalized, withBounds, ARRAY_BUFFER));
      }
      return byId.get(id);
    };
    for (const semantic of semantics) {
      if (semantic === 'POSITION') {
        attributeDefs[semantic] = positionDef;
        map[semantic] = 0;
      } else {
        attributeDefs[semantic] = attributeDef(semantic, prim.getAttribute(semantic), false);
        map[semantic] = idOf.get(prim.getAttribute(semantic));
      }
    }
    const targetDefs = [];
    const targetMap = [];
    for (const t of prim.listTargets()) {
      const td = {};
      const tm = {};
      for (const semantic of t.listSemantics()) {
        td[semantic] = attributeDef(semantic, t.getAttribute(semantic), semantic === 'POSITION');
        tm[semantic] = idOf.get(t.getAttribute(semantic));
      }
      targetDefs.push(td);
      targetMap.push(tm);
    }
    const original = prim.getIndices();
    const indexType = indexComponentType(original ? original.getComponentType() : UNSIGNED_SHORT, n);
    const indicesDef = define(original, new ARRAYS[indexType](decoded.indices), 1, indexType, false, false, ELEMENT_ARRAY_BUFFER);
    const extension = { bufferView: -1, attributes: map };
    if (targetMap.length) extension.targets = targetMap;
    extension.levels = stream.levels.map((l) => ({ byteLength: l.byteLength, vertices: l.vertices, triangles: l.triangles }));
    return { stream: stream.bytes, defs, accessorDefs, attributeDefs, targetDefs, indicesDef, extension };
  }

  write(context) {
    const data = context.extensionData[NAME];
    const json = context.jsonDoc.json;
    const primitiveGroup = data?.primitiveGroup ?? new Map();
    const done = new Set();
    for (const mesh of this.document.getRoot().listMeshes()) {
      const meshDef = json.meshes[context.meshIndexMap.get(mesh)];
      mesh.listPrimitives().forEach((prim, i) => {
        const group = primitiveGroup.get(prim);
        if (!group) return;
        if (!done.has(group)) {
          done.add(group);
          group.extension.bufferView = context.otherBufferViewsIndexMap.get(group.stream);
          for (const def of group.defs) {
            if (!def.fallback) continue;
            def.json.bufferView = context.otherBufferViewsIndexMap.get(def.fallback);
            json.bufferViews[def.json.bufferView].target = def.target;
          }
        }
        const primDef = meshDef.primitives[i];
        primDef.attributes = Object.fromEntries(Object.entries(group.attributeDefs).map(([s, d]) => [s, d.index]));
        if (group.targetDefs.length) {
          primDef.targets = group.targetDefs.map((t) => Object.fromEntries(Object.entries(t).map(([s, d]) => [s, d.index])));
        }
        primDef.indices = group.indicesDef.index;
        if (primDef.mode !== undefined) primDef.mode = Primitive.Mode.TRIANGLES;
        primDef.extensions = primDef.extensions ?? {};
        primDef.extensions[NAME] = structuredClone(group.extension);
      });
    }
    const list = (name, on) => {
      const names = (json[name] ?? []).filter((n) => n !== NAME);
      if (on) names.push(NAME);
      if (names.length) json[name] = names;
      else delete json[name];
    };
    list('extensionsUsed', done.size > 0);
    list('extensionsRequired', done.size > 0 && !this._options.fallback);
    return this;
  }
}

/** The dependencies to register on an io: io.registerDependencies(await wavemeshDependencies()). */
export async function wavemeshDependencies() {
  const [decoder, encoder] = await Promise.all([getModule(), getEncoderModule()]);
  return { 'wavemesh.decoder': decoder, 'wavemesh.encoder': encoder };
}

/**
 * A document transform, like draco() of @gltf-transform/functions: adds
 * EXT_wavemesh_compression with these encoder options (and the encoder module), required
 * unless `fallback`. The primitives are compressed when the document is written.
 */
export function wavemesh(options = {}) {
  const o = checkWavemeshOptions(options);
  return async function wavemesh(document) {
    const encoder = await getEncoderModule();
    // The primitives get this extension instead (gltf-transcode encode decodes Draco input too).
    for (const extension of document.getRoot().listExtensionsUsed()) {
      if (extension.extensionName === 'KHR_draco_mesh_compression') extension.dispose();
    }
    document.createExtension(EXTWavemeshCompression)
      .setRequired(!o.fallback)
      .setEncoderOptions(o)
      .install('wavemesh.encoder', encoder);
  };
}
