// wavemesh-web: the Wavemesh decoder in WebAssembly, for Node and browsers (also inside a
// Web Worker). See index.d.ts for the API.
import createWavemeshModule from './dist/wavemesh_decoder.mjs';
import { StatusCode, StreamDecoder, WavemeshError, WavemeshModule } from './src/decoder.js';

export { StatusCode, StreamDecoder, WavemeshError, WavemeshModule };

const wasmUrl = new URL('./dist/wavemesh_decoder.wasm', import.meta.url);
const isNode = typeof process === 'object' && typeof process.versions?.node === 'string' && typeof window === 'undefined'
  && typeof importScripts === 'undefined' && wasmUrl.protocol === 'file:';

/** The .wasm bytes: read from disk in Node, fetched beside this file in a browser. */
export async function loadWasmBinary() {
  if (isNode) {
    const { readFile } = await import('node:fs/promises');
    return new Uint8Array(await readFile(wasmUrl));
  }
  const response = await fetch(wasmUrl);
  if (!response.ok) throw new WavemeshError(StatusCode.INTERNAL, `cannot fetch ${wasmUrl}: HTTP ${response.status}`);
  return new Uint8Array(await response.arrayBuffer());
}

let binary = null;
let shared = null;

/** A new instance of the decoder module (each has its own memory). */
export async function createModule({ wasmBinary } = {}) {
  if (!wasmBinary) wasmBinary = binary ??= await loadWasmBinary();
  return WavemeshModule.create(createWavemeshModule, wasmBinary);
}

/** The module the functions below use; replaced after a trap. */
export async function getModule() {
  if (!shared || (await shared).dead) shared = createModule();
  try {
    return await shared;
  } catch (e) {
    shared = null;
    throw e;
  }
}

/** Decodes a whole stream, or up to `options.level`. */
export async function decode(data, options) {
  return (await getModule()).decode(data, options);
}

/** The stream's header and level table. */
export async function readInfo(data) {
  return (await getModule()).readInfo(data);
}

/** An incremental decoder: feed() bytes, get each level as it completes. */
export async function createStreamDecoder() {
  return (await getModule()).createStreamDecoder();
}

// ---- the encoder (a module of its own, dist/wavemesh_encoder.*, loaded on first use) ----

const encoderWasmUrl = new URL('./dist/wavemesh_encoder.wasm', import.meta.url);
let encoderBinary = null;
let sharedEncoder = null;

async function loadEncoderBinary() {
  if (isNode) {
    const { readFile } = await import('node:fs/promises');
    return new Uint8Array(await readFile(encoderWasmUrl));
  }
  const response = await fetch(encoderWasmUrl);
  if (!response.ok) throw new WavemeshError(StatusCode.INTERNAL, `cannot fetch ${encoderWasmUrl}: HTTP ${response.status}`);
  return new Uint8Array(await response.arrayBuffer());
}

/** A new instance of the encoder module (it decodes too). */
export async function createEncoderModule({ wasmBinary } = {}) {
  const [{ default: factory }, { WavemeshEncoderModule }] = await Promise.all([
    import('./dist/wavemesh_encoder.mjs'), import('./src/encoder.js')]);
  if (!wasmBinary) wasmBinary = encoderBinary ??= await loadEncoderBinary();
  return WavemeshEncoderModule.create(factory, wasmBinary);
}

/** The encoder module encode() uses; replaced after a trap. */
export async function getEncoderModule() {
  if (!sharedEncoder || (await sharedEncoder).dead) sharedEncoder = createEncoderModule();
  try {
    return await sharedEncoder;
  } catch (e) {
    sharedEncoder = null;
    throw e;
  }
}

/** Encodes a triangle mesh into a stream: { bytes, levels: [{ byteLength, vertices, triangles }] }. */
export async function encode(mesh, options) {
  return (await getEncoderModule()).encode(mesh, options);
}

export { Quantization } from './src/encoder.js';
