// Module Web Worker that runs the WebAssembly decoder for the three.js plugin.
// Messages in:  { req, op: 'open', id } | { req, op: 'feed', id, bytes } | { req, op: 'close', id }
// Messages out: { req, levels: [mesh...], complete } | { req, error: { code, message } } | { req, done: true }
// (`id` names a stream decoder, `req` the request the answer is for.)
import { createModule, StatusCode } from '../index.js';

let module = null;
const decoders = new Map();

async function wasm() {
  if (!module || module.dead) module = await createModule();
  return module;
}

function transferables(meshes) {
  const list = [];
  for (const m of meshes) {
    list.push(m.positions.buffer, m.indices.buffer, m.gridPositions.buffer);
    for (const a of m.attributes) list.push(a.array.buffer);
  }
  return list;
}

function errorOf(e) {
  return { code: typeof e?.code === 'number' ? e.code : StatusCode.INTERNAL, message: e?.detail ?? e?.message ?? String(e) };
}

async function handle(msg) {
  const { op, id, req } = msg;
  try {
    if (op === 'open') {
      decoders.set(id, (await wasm()).createStreamDecoder());
      postMessage({ req, done: true });
    } else if (op === 'feed') {
      const d = decoders.get(id);
      if (!d) throw new Error(`no decoder ${id}`);
      const levels = d.feed(msg.bytes);
      postMessage({ req, levels, complete: d.complete, levelCount: d.levelCount }, transferables(levels));
    } else if (op === 'close') {
      decoders.get(id)?.dispose();
      decoders.delete(id);
      postMessage({ req, done: true });
    } else {
      throw new Error(`unknown operation ${op}`);
    }
  } catch (e) {
    if (op !== 'open') { try { decoders.get(id)?.dispose(); } catch { /* the module may be gone */ } decoders.delete(id); }
    postMessage({ req, error: errorOf(e) });
  }
}

// Messages are handled one at a time, in order.
let queue = Promise.resolve();
self.onmessage = (event) => { queue = queue.then(() => handle(event.data)); };
