// A config file for the gltf-transform CLI (@gltf-transform/cli 4): adds EXT_wavemesh_compression
// to the extensions it reads and writes, and a `wavemesh` command.
//
//   gltf-transform --config node_modules/wavemesh-web/gltf-transform/config.mjs wavemesh in.glb out.glb
//   gltf-transform --config .../config.mjs inspect out.glb          (any command reads the extension)
//   gltf-transform --config .../config.mjs copy out.glb plain.glb   (writes it again, recompressed)
//
// The CLI replaces its default `extensions` (and `dependencies`) by the config's: this file
// lists all of glTF-Transform's extensions plus this one, exports no `dependencies` (so the
// CLI keeps its Draco and Meshopt modules) and registers the Wavemesh modules on the CLI's io
// in onProgramReady.
import { ALL_EXTENSIONS } from '@gltf-transform/extensions';
import { checkWavemeshOptions, EXTWavemeshCompression, WAVEMESH_DEFAULTS, wavemesh, wavemeshDependencies } from './index.js';

const number = (value, name) => {
  const n = typeof value === 'number' ? value : Number(value);
  if (!Number.isInteger(n)) throw new Error(`wavemesh: --${name} takes an integer, not "${value}"`);
  return n;
};

export default {
  extensions: [...ALL_EXTENSIONS, EXTWavemeshCompression],
  onProgramReady: async ({ program, io, Session }) => {
    io.registerDependencies(await wavemeshDependencies());
    program
      .command('wavemesh', 'Compress geometry with Wavemesh (EXT_wavemesh_compression)')
      .help(`
Compress every triangle primitive, with all its vertex attributes and morph targets, into a
progressive lossless Wavemesh stream (EXT_wavemesh_compression), as \`gltf-transcode encode\`
does: positions on a grid of --position-bits bits per coordinate, NORMAL and TANGENT in
octahedral coordinates, other float attributes on a grid; 0 bits keep a kind exactly. Points
and lines stay as they are. Without --fallback the extension is required.
`.trim())
      .argument('<input>', 'Path to read glTF 2.0 (.glb, .gltf) model')
      .argument('<output>', 'Path to write output')
      .option('--position-bits <bits>', 'Bits per coordinate of the position grid, 8..24', { default: WAVEMESH_DEFAULTS.positionBits })
      .option('--normal-bits <bits>', 'NORMAL, TANGENT: 0 (exact) or 2..16', { default: WAVEMESH_DEFAULTS.normalBits })
      .option('--texcoord-bits <bits>', 'TEXCOORD_n: 0 (exact) or 1..24', { default: WAVEMESH_DEFAULTS.texcoordBits })
      .option('--color-bits <bits>', 'COLOR_n: 0 (exact) or 1..24', { default: WAVEMESH_DEFAULTS.colorBits })
      .option('--generic-bits <bits>', 'WEIGHTS_n, custom attributes, morph targets: 0 (exact) or 1..24', { default: WAVEMESH_DEFAULTS.genericBits })
      .option('--fallback', 'Keep uncompressed accessors (the decoded mesh) for loaders without the extension', { default: false })
      .action(({ args, options, logger }) => {
        const o = checkWavemeshOptions({
          positionBits: number(options.positionBits, 'position-bits'),
          normalBits: number(options.normalBits, 'normal-bits'),
          texcoordBits: number(options.texcoordBits, 'texcoord-bits'),
          colorBits: number(options.colorBits, 'color-bits'),
          genericBits: number(options.genericBits, 'generic-bits'),
          fallback: !!options.fallback,
        });
        return Session.create(io, logger, args.input, args.output).transform(wavemesh(o));
      });
  },
};
