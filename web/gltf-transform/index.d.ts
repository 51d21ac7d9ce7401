// wavemesh-web/gltf-transform: EXT_wavemesh_compression for glTF-Transform (@gltf-transform/core 4).
import type { Extension, PropertyType, ReaderContext, Transform, WriterContext } from '@gltf-transform/core';
import type { QuantizationValue, WavemeshEncoderModule, WavemeshModule } from '../index.js';

/** Encoder options, gltf-transcode encode's (bits 0: that kind of attribute is stored exactly). */
export interface WavemeshOptions {
  /** Bits per coordinate of each primitive's position grid, 8..24 (default 14). */
  positionBits?: number;
  /** NORMAL, TANGENT (octahedral) and their morph targets: 0 or 2..16 (default 10). */
  normalBits?: number;
  /** TEXCOORD_n: 0 or 1..24 (default 12). */
  texcoordBits?: number;
  /** COLOR_n: 0 or 1..24 (default 8). */
  colorBits?: number;
  /** WEIGHTS_n, custom attributes, morph target positions: 0 or 1..24 (default 12). */
  genericBits?: number;
  /** Keep the decoded mesh in the accessors too (extension used, not required). Default false. */
  fallback?: boolean;
}

export declare const WAVEMESH_DEFAULTS: Readonly<Required<WavemeshOptions>>;

/** Checks options (throws an Error naming the bad one) and fills in the defaults. */
export declare function checkWavemeshOptions(options?: WavemeshOptions): Required<WavemeshOptions>;

/** The quantization gltf-transcode encode gives one attribute. */
export declare function chooseQuantization(semantic: string, target: boolean, componentType: number, components: number,
  weightSets: number, options: Required<WavemeshOptions>): { quantization: QuantizationValue; bits: number };

/**
 * EXT_wavemesh_compression. Reading decodes every compressed primitive into plain accessors
 * (needs 'wavemesh.decoder' or 'wavemesh.encoder'); writing compresses every triangle
 * primitive (needs 'wavemesh.encoder'; wavemesh() installs it).
 */
export declare class EXTWavemeshCompression extends Extension {
  static readonly EXTENSION_NAME: 'EXT_wavemesh_compression';
  readonly extensionName: 'EXT_wavemesh_compression';
  readonly prereadTypes: PropertyType[];
  readonly prewriteTypes: PropertyType[];
  readonly readDependencies: string[];
  readonly writeDependencies: string[];
  install(key: string, dependency: unknown): this;
  setEncoderOptions(options: WavemeshOptions): this;
  getEncoderOptions(): Required<WavemeshOptions>;
  preread(context: ReaderContext, propertyType: PropertyType): this;
  read(context: ReaderContext): this;
  prewrite(context: WriterContext, propertyType: PropertyType): this;
  write(context: WriterContext): this;
}

/** { 'wavemesh.decoder', 'wavemesh.encoder' } for io.registerDependencies(). */
export declare function wavemeshDependencies(): Promise<{ 'wavemesh.decoder': WavemeshModule; 'wavemesh.encoder': WavemeshEncoderModule }>;

/** Adds EXT_wavemesh_compression with these options (and drops KHR_draco_mesh_compression); the primitives are compressed when the document is written. */
export declare function wavemesh(options?: WavemeshOptions): Transform;
