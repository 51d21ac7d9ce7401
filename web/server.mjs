#!/usr/bin/env node
// A small static file server for the demo and the browser tests: answers Range requests
// (one range per request), throttles on demand and logs every byte range it serves.
//
//   node server.mjs [--port 8080] [--host 127.0.0.1] [--assets DIR]
//
//   /...                      files of this package (the demo is at /demo/)
//   /assets/...               files of DIR (default: build/demo-assets, made by demo/prepare.mjs)
//   /throttle/<B>/<path>      <path> served at B bytes per second (B = 0: unthrottled)
//   GET /__log                the requests served so far (JSON: path, start, end, status, bytes)
//   POST /__log/clear         forget them
import { createServer } from 'node:http';
import { open, stat } from 'node:fs/promises';
import { extname, join, resolve, sep } from 'node:path';
import { fileURLToPath } from 'node:url';

const here = fileURLToPath(new URL('.', import.meta.url));

const TYPES = {
  '.html': 'text/html; charset=utf-8', '.js': 'text/javascript', '.mjs': 'text/javascript', '.css': 'text/css',
  '.json': 'application/json', '.wasm': 'application/wasm', '.gltf': 'model/gltf+json', '.glb': 'model/gltf-binary',
  '.bin': 'application/octet-stream', '.png': 'image/png', '.jpg': 'image/jpeg', '.jpeg': 'image/jpeg',
  '.ktx2': 'image/ktx2', '.map': 'application/json', '.ts': 'text/plain',
};

// Parses a Range header against a file size: [start, end) or null (no usable range) or
// 'unsatisfiable'.
export function parseRange(header, size) {
  const m = /^bytes=(\d*)-(\d*)$/.exec(header?.trim() ?? '');
  if (!m || (m[1] === '' && m[2] === '')) return null;
  let start;
  let end;
  if (m[1] === '') {  // the last N bytes
    const n = Number(m[2]);
    if (n === 0) return 'unsatisfiable';
    start = Math.max(0, size - n);
    end = size;
  } else {
    start = Number(m[1]);
    end = m[2] === '' ? size : Math.min(size, Number(m[2]) + 1);
    if (m[2] !== '' && Number(m[2]) < start) return null;
  }
  if (start >= size) return 'unsatisfiable';
  return [start, end];
}

function inside(root, path) {
  const full = resolve(root, '.' + sep + path);
  return full === root || full.startsWith(root + sep) ? full : null;
}

/** Starts the server; resolves to { url, port, log, close() }. */
export async function startServer({ port = 8080, host = '127.0.0.1', assets = join(here, 'build', 'demo-assets'), quiet = true } = {}) {
  const roots = { package: resolve(here), assets: resolve(assets) };
  const log = [];
  const server = createServer(async (req, res) => {
    try {
      const url = new URL(req.url, 'http://localhost');
      let path = decodeURIComponent(url.pathname);
      if (path === '/__log') {
        res.writeHead(200, { 'Content-Type': 'application/json', 'Cache-Control': 'no-store' });
        return res.end(JSON.stringify(log));
      }
      if (path === '/__log/clear' && req.method === 'POST') {
        log.length = 0;
        res.writeHead(204);
        return res.end();
      }
      let rate = 0;
      const t = /^\/throttle\/(\d+)(\/.*)$/.exec(path);
      if (t) { rate = Number(t[1]); path = t[2]; }
      if (req.method !== 'GET' && req.method !== 'HEAD') { res.writeHead(405); return res.end(); }
      let file = path.startsWith('/assets/') ? inside(roots.assets, path.slice('/assets/'.length)) : inside(roots.package, path);
      if (path === '/') { res.writeHead(302, { Location: '/demo/' }); return res.end(); }
      if (file && path.endsWith('/')) file = join(file, 'index.html');
      const info = file && (await stat(file).catch(() => null));
      if (!info || !info.isFile()) {
        res.writeHead(404, { 'Content-Type': 'text/plain' });
        return res.end(`not found: ${path}\n`);
      }
      const size = info.size;
      const range = parseRange(req.headers.range, size);
      const headers = {
        'Content-Type': TYPES[extname(file).toLowerCase()] ?? 'application/octet-stream',
        'Accept-Ranges': 'bytes', 'Cache-Control': 'no-store',
      };
      if (range === 'unsatisfiable') {
        log.push({ path, start: null, end: null, status: 416, bytes: 0 });
        res.writeHead(416, { ...headers, 'Content-Range': `bytes */${size}` });
        return res.end();
      }
      const [start, end] = range ?? [0, size];
      const status = range ? 206 : 200;
      if (range) headers['Content-Range'] = `bytes ${start}-${end - 1}/${size}`;
      headers['Content-Length'] = String(end - start);
      log.push({ path, start, end, status, bytes: end - start, range: req.headers.range ?? null });
      if (!quiet) console.log(`${status} ${path} ${range ? `${start}-${end - 1}` : ''} ${rate ? `@${rate} B/s` : ''}`);
      res.writeHead(status, headers);
      if (req.method === 'HEAD') return res.end();
      const fh = await open(file, 'r');
      try {
        const piece = rate > 0 ? Math.max(256, Math.floor(rate / 20)) : 1 << 20;
        for (let at = start; at < end && !res.destroyed;) {
          const n = Math.min(piece, end - at);
          const buf = Buffer.alloc(n);
          await fh.read(buf, 0, n, at);
          at += n;
          if (!res.write(buf)) await new Promise((r) => res.once('drain', r));
          // Every piece takes its time on the line, the last one too: a request of n bytes
          // lasts n / rate seconds.
          if (rate > 0) await new Promise((r) => setTimeout(r, (1000 * n) / rate));
        }
      } finally {
        await fh.close();
      }
      res.end();
    } catch (e) {
      if (!res.headersSent) res.writeHead(500, { 'Content-Type': 'text/plain' });
      res.end(String(e));
    }
  });
  await new Promise((ok, fail) => { server.once('error', fail); server.listen(port, host, ok); });
  const actual = server.address().port;
  return {
    url: `http://${host}:${actual}`,
    port: actual,
    log,
    close: () => new Promise((ok) => { server.closeAllConnections?.(); server.close(() => ok()); }),
  };
}

if (process.argv[1] && resolve(process.argv[1]) === fileURLToPath(import.meta.url)) {
  const args = process.argv.slice(2);
  const opt = (name, fallback) => { const i = args.indexOf(name); return i >= 0 ? args[i + 1] : fallback; };
  const s = await startServer({
    port: Number(opt('--port', process.env.PORT ?? 8080)), host: opt('--host', '127.0.0.1'),
    assets: opt('--assets', undefined), quiet: !args.includes('--verbose'),
  });
  console.log(`wavemesh demo: ${s.url}/demo/  (assets from ${opt('--assets', 'build/demo-assets')}; Ctrl-C stops)`);
}
