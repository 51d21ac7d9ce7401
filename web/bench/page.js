// The page side of `bench.mjs --browser chromium`. Loads both decoders: draco3d's (its
// draco_decoder_nodejs.js, which takes the browser path outside Node and defines the global
// DracoDecoderModule, given draco_decoder.wasm's bytes) and this package's (index.js, which
// fetches dist/wavemesh_decoder.wasm). window.benchReady resolves once both are in.
//
// window.bench(job) fetches the job's streams from the bench server and times their decode
// with bench/decoders.js, as the Node mode does:
//   job = { runs, wm: [url, ...], d7: [{ url, wanted }, ...], d10: [{ url, wanted }, ...] }
// Each of wm, d7, d10 is one asset: one call decodes all its streams. Returns per codec the
// median ms, every time, and the shape of the last decode's output (for bench.mjs's checks).
import { createModule } from '../index.js';
import { dracoDecode, shape, timeInterleaved } from './decoders.js';

const bytesOf = async (url) => {
  const response = await fetch(url);
  if (!response.ok) throw new Error(`${url}: HTTP ${response.status}`);
  return new Uint8Array(await response.arrayBuffer());
};

window.benchReady = (async () => {
  const draco = await globalThis.DracoDecoderModule({ wasmBinary: await bytesOf('/node_modules/draco3d/draco_decoder.wasm') });
  const wasm = await createModule();
  window.bench = async (job) => {
    const wm = await Promise.all(job.wm.map(bytesOf));
    const streams = async (list) => Promise.all(list.map(async ({ url, wanted }) => ({ bytes: await bytesOf(url), wanted })));
    const d7 = await streams(job.d7);
    const d10 = await streams(job.d10);
    const [a, b, c] = timeInterleaved([
      () => wm.map((s) => wasm.decode(s)),
      () => d7.map((s) => dracoDecode(draco, s)),
      () => d10.map((s) => dracoDecode(draco, s)),
    ], job.runs);
    const result = (t) => ({ ms: t.ms, times: t.times, shape: shape(t.out) });
    return { wm: result(a), d7: result(b), d10: result(c) };
  };
  return { crossOriginIsolated: globalThis.crossOriginIsolated, userAgent: navigator.userAgent };
})();
