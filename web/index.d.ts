// wavemesh-web: the Wavemesh decoder in WebAssembly (Node and browsers, also in a Web Worker).

/** Status codes of wavemesh::StatusCode; INTERNAL (100) is this package's own: the WebAssembly module failed. */
export declare const StatusCode: {
  readonly OK: 0;
  readonly INVALID_ARGUMENT: 1;
  readonly BAD_HEADER: 2;
  readonly UNSUPPORTED_VERSION: 3;
  readonly TRUNCATED: 4;
  readonly CORRUPT: 5;
  readonly TRAILING_BYTES: 6;
  readonly INTERNAL: 100;
};
export type StatusCodeValue = (typeof StatusCode)[keyof typeof StatusCode];

/** Every failure: the codec's status code and message. */
export declare class WavemeshError extends Error {
  readonly name: 'WavemeshError';
  /** The codec's status code (StatusCode). */
  readonly code: StatusCodeValue;
  /** Its name: 'TRUNCATED', 'CORRUPT', ... */
  readonly codeName: string;
  /** The codec's message, without the prefix of `message`. */
  readonly detail: string;
}

/** glTF componentType: 5120 int8, 5121 uint8, 5122 int16, 5123 uint16, 5125 uint32, 5126 float. */
export type ComponentType = 5120 | 5121 | 5122 | 5123 | 5125 | 5126;
export type AttributeArray = Int8Array | Uint8Array | Int16Array | Uint16Array | Uint32Array | Float32Array;

/** A vertex attribute the stream holds (stream version 7 and later); vertex i is vertex i of positions. */
export interface DecodedAttribute {
  /** The stream attribute id (the extension's `attributes` maps glTF semantics to it). */
  id: number;
  componentType: ComponentType;
  /** 1..4 */
  components: number;
  normalized: boolean;
  /** vertexCount * components values of componentType, tightly packed. */
  array: AttributeArray;
}

export interface DecodedMesh {
  /** The level this mesh is (0 = base mesh). */
  level: number;
  /** Levels in the stream, base included. */
  levelCount: number;
  vertexCount: number;
  triangleCount: number;
  /** xyz per vertex. */
  positions: Float32Array;
  /** Three vertex indices per triangle. */
  indices: Uint32Array;
  /** xyz per vertex: the integer grid coordinates. */
  gridPositions: Uint32Array;
  /** Every attribute the stream holds (empty for version-6 streams, which hold positions only). */
  attributes: DecodedAttribute[];
}

export interface LevelInfo {
  vertices: number;
  triangles: number;
  /** Bytes of this level's chunk (level 0: header + base chunk). */
  bytes: number;
  /** An exact 1:4 subdivision. */
  regular: boolean;
}

export interface StreamInfo {
  version: number;
  positionBits: number;
  origin: [number, number, number];
  step: number;
  vertices: number;
  triangles: number;
  bytes: number;
  /** Levels whose chunks are complete in the bytes given. */
  levels: LevelInfo[];
}

export type Bytes = Uint8Array | ArrayBuffer | ArrayBufferView;

export interface DecodeOptions {
  /** Decode up to this level (0 = base mesh); negative or beyond the last: the full mesh (default). */
  level?: number;
}

/** Incremental decoding: feed bytes as they arrive, get each level as soon as its chunk is complete. */
export declare class StreamDecoder {
  /** Appends bytes; returns the levels they completed, coarsest first (possibly none). Throws WavemeshError; after an error every call throws it again. */
  feed(data: Bytes): DecodedMesh[];
  readonly levelsDecoded: number;
  /** Levels in the stream, known once the header is in; 0 before. */
  readonly levelCount: number;
  readonly complete: boolean;
  readonly bytesReceived: number;
  /** Bytes of the whole stream, known once the header is in; 0 before. */
  readonly streamBytes: number;
  /** The finest level decoded so far; throws TRUNCATED before level 0. */
  currentMesh(): DecodedMesh;
  /** Throws TRUNCATED unless every level has been decoded. */
  finish(): void;
  /** Frees the decoder's memory. */
  dispose(): void;
}

/** One instance of the WebAssembly module: synchronous calls. */
export declare class WavemeshModule {
  /** True after the module failed (out of memory); use a new one. */
  readonly dead: boolean;
  decode(data: Bytes, options?: DecodeOptions): DecodedMesh;
  readInfo(data: Bytes): StreamInfo;
  createStreamDecoder(): StreamDecoder;
}

/** The .wasm bytes (read from disk in Node, fetched beside index.js in a browser). */
export declare function loadWasmBinary(): Promise<Uint8Array>;
/** A new module instance, with its own memory. */
export declare function createModule(options?: { wasmBinary?: Uint8Array | ArrayBuffer }): Promise<WavemeshModule>;
/** The shared instance the functions below use (replaced after a failure). */
export declare function getModule(): Promise<WavemeshModule>;
/** Decodes a whole stream, or up to options.level. */
export declare function decode(data: Bytes, options?: DecodeOptions): Promise<DecodedMesh>;
/** The header and level table, without decoding. */
export declare function readInfo(data: Bytes): Promise<StreamInfo>;
/** An incremental decoder on the shared module. */
export declare function createStreamDecoder(): Promise<StreamDecoder>;

// ---- the encoder (dist/wavemesh_encoder.*, loaded on first use) ----

/** How the stream stores an attribute (wavemesh::AttributeQuantization). */
export declare const Quantization: { readonly EXACT: 0; readonly GRID: 1; readonly OCTAHEDRAL: 2; readonly WEIGHTS: 3 };
export type QuantizationValue = (typeof Quantization)[keyof typeof Quantization];

export interface EncodeAttribute {
  /** The stream id (kept in the stream; ids must be distinct). */
  id: number;
  componentType: ComponentType;
  /** 1..4 */
  components: number;
  normalized?: boolean;
  /** Default EXACT. GRID: float components on a grid (bits 1..24); OCTAHEDRAL: unit vectors (bits 2..16); WEIGHTS: skin weights (bits 2..16). */
  quantization?: QuantizationValue;
  bits?: number;
  /** vertexCount * components values, of the typed array type of componentType. */
  array: AttributeArray;
}

export interface EncodeMesh {
  /** xyz per vertex. */
  positions: Float32Array;
  /** Three vertex indices per triangle. */
  indices: Uint32Array | ArrayLike<number>;
  attributes?: EncodeAttribute[];
}

export interface EncodeOptions {
  /** Bits per coordinate of the position grid, 8..24 (default 14). */
  positionBits?: number;
  /** Weld vertices on the same grid point (default true, as gltf-transcode does). */
  weld?: boolean;
}

export interface EncodedLevel {
  /** Bytes of the level's chunk (level 0: header + base chunk). */
  byteLength: number;
  vertices: number;
  triangles: number;
}

export interface EncodedStream {
  bytes: Uint8Array;
  levels: EncodedLevel[];
}

/** The encoder module: encodes, and decodes like WavemeshModule. */
export declare class WavemeshEncoderModule extends WavemeshModule {
  /** Throws WavemeshError (INVALID_ARGUMENT for bad input, with the codec's message). */
  encode(mesh: EncodeMesh, options?: EncodeOptions): EncodedStream;
}

/** A new encoder module instance. */
export declare function createEncoderModule(options?: { wasmBinary?: Uint8Array | ArrayBuffer }): Promise<WavemeshEncoderModule>;
/** The shared encoder instance (replaced after a failure). */
export declare function getEncoderModule(): Promise<WavemeshEncoderModule>;
/** Encodes a triangle mesh. */
export declare function encode(mesh: EncodeMesh, options?: EncodeOptions): Promise<EncodedStream>;
