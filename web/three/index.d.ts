// wavemesh-web/three: a three.js GLTFLoader plugin for EXT_wavemesh_compression.
import type { GLTF, GLTFLoader, GLTFLoaderPlugin, GLTFParser } from 'three/addons/loaders/GLTFLoader.js';
import type { LoadingManager, Object3D } from 'three';
import type { DecodedMesh } from '../index.js';

export { StatusCode, WavemeshError } from '../index.js';
export declare const EXTENSION_NAME: 'EXT_wavemesh_compression';

/** Runs stream decoders somewhere: a Web Worker, or the calling thread. */
export interface DecoderClient {
  open(): Promise<{ feed(bytes: Uint8Array): Promise<DecodedMesh[]>; close(): Promise<void> }>;
  dispose(): void;
}
export declare class WorkerDecoderClient implements DecoderClient {
  constructor(options?: { workerUrl?: URL | string });
  open(): ReturnType<DecoderClient['open']>;
  dispose(): void;
}
export declare class LocalDecoderClient implements DecoderClient {
  open(): ReturnType<DecoderClient['open']>;
  dispose(): void;
}

/** After every level a mesh shows. */
export interface LevelEvent {
  mesh: Object3D;
  meshIndex: number;
  primitiveIndex: number;
  level: number;
  levelCount: number;
  /** The level this load stops at (maxLevel or the last). */
  stopLevel: number;
  /** level === stopLevel */
  final: boolean;
  vertices: number;
  triangles: number;
  /** Stream bytes of this primitive received so far, and in all. */
  bytesReceived: number;
  streamBytes: number;
}

export interface RangeRequest { url: string; start: number; end: number }

export interface WavemeshOptions {
  /** Show level 0 as soon as it is in, then every finer level (default true). */
  progressive?: boolean;
  /** The finest level to fetch and decode (default: the last). */
  maxLevel?: number;
  /** true (default: a shared module Web Worker where Worker exists), false (this thread), or a client. */
  worker?: boolean | DecoderClient;
  onLevel?: (event: LevelEvent) => void;
  /** A stream that fails after its mesh was handed over (progressive mode). */
  onError?: (error: Error, where: { mesh: Object3D; meshIndex: number; primitiveIndex: number }) => void;
  onRequest?: (request: RangeRequest) => void;
  fetch?: typeof fetch;
}

export declare class WavemeshExtension implements GLTFLoaderPlugin {
  readonly name: 'EXT_wavemesh_compression';
  constructor(parser: GLTFParser, options?: WavemeshOptions);
  /** Resolves when every stream has reached its final level; rejects with the first error. */
  whenComplete(): Promise<number[]>;
  /** Bytes and ranges requested by this load. */
  readonly bytesRequested: number;
  readonly requests: RangeRequest[];
}

/** Fetches bytes [start, end) of url with a Range request. */
export declare function fetchRange(url: string, start: number, end: number,
  options?: { fetch?: typeof fetch; onRequest?: (r: RangeRequest) => void }): Promise<Uint8Array>;

/**
 * Loads a .glb (read by ranges: header, JSON, then the buffer views needed and the streams
 * level by level) or a .gltf with the plugin. gltf.userData.wavemesh is the plugin.
 */
export declare function loadWavemeshGLTF(url: string, options?: WavemeshOptions & { loader?: GLTFLoader; manager?: LoadingManager })
  : Promise<GLTF & { userData: { wavemesh: WavemeshExtension } }>;
