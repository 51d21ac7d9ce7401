// The Chromium side of `bench.mjs --browser chromium`: a static server of its own and Debian's
// headless Chromium (playwright-core, launched as the browser tests launch it) on
// bench/page.html.
//
// The server sends Cross-Origin-Opener-Policy and Cross-Origin-Embedder-Policy, so that the
// page is cross-origin isolated: performance.now() then has Chromium's fine resolution (5 us)
// instead of the coarse one (100 us) that would quantize sub-millisecond decodes. server.mjs
// does not send them (and needs no change for the demo or the tests).
import { createServer } from 'node:http';
import { readFile } from 'node:fs/promises';
import { extname, resolve, sep } from 'node:path';
import { fileURLToPath } from 'node:url';

import { CHROMIUM, launch } from '../test/browser.mjs';

const root = resolve(fileURLToPath(new URL('..', import.meta.url)));
const TYPES = { '.html': 'text/html; charset=utf-8', '.js': 'text/javascript', '.mjs': 'text/javascript', '.wasm': 'application/wasm' };

// Files of the package (web/) at /..., files of `assets` at /assets/...; GET only.
function startIsolatedServer(assets) {
  const inside = (base, path) => {
    const full = resolve(base, '.' + sep + path);
    return full.startsWith(base + sep) ? full : null;
  };
  const server = createServer(async (req, res) => {
    const path = decodeURIComponent(new URL(req.url, 'http://localhost').pathname);
    const file = path.startsWith('/assets/') ? inside(resolve(assets), path.slice('/assets/'.length)) : inside(root, path);
    const body = req.method === 'GET' && file ? await readFile(file).catch(() => null) : null;
    if (!body) {
      res.writeHead(404, { 'Content-Type': 'text/plain' });
      return res.end(`not found: ${path}\n`);
    }
    res.writeHead(200, {
      'Content-Type': TYPES[extname(file)] ?? 'application/octet-stream', 'Content-Length': body.length, 'Cache-Control': 'no-store',
      'Cross-Origin-Opener-Policy': 'same-origin', 'Cross-Origin-Embedder-Policy': 'require-corp',
    });
    res.end(body);
  });
  return new Promise((ok, fail) => {
    server.once('error', fail);
    server.listen(0, '127.0.0.1', () => ok({
      url: `http://127.0.0.1:${server.address().port}`,
      close: () => new Promise((done) => { server.closeAllConnections?.(); server.close(() => done()); }),
    }));
  });
}

/**
 * Starts the server on `assets` (the bench's temporary folder) and Chromium on the bench page.
 * Resolves to { version, measure(job), close() }; measure takes the page's job (see page.js)
 * with paths relative to `assets` and returns what window.bench returns.
 */
export async function startChromium(assets) {
  const server = await startIsolatedServer(assets);
  let browser;
  try {
    browser = await launch();
    const page = await browser.newPage();
    const problems = [];
    page.on('pageerror', (e) => problems.push(`pageerror: ${e.message}`));
    page.on('console', (m) => { if (m.type() === 'error' && !/Failed to load resource/.test(m.text())) problems.push(`console: ${m.text()}`); });
    page.on('response', (r) => { if (r.status() >= 400) problems.push(`HTTP ${r.status()}: ${r.url()}`); });
    await page.goto(`${server.url}/bench/page.html`);
    const ready = await page.evaluate(() => window.benchReady);
    if (problems.length) throw new Error(`bench page: ${problems.join('; ')}`);
    if (!ready.crossOriginIsolated) throw new Error('bench page is not cross-origin isolated: performance.now() would be coarse');
    const url = (p) => `/assets/${p}`;
    return {
      version: `Chromium ${browser.version()} (${CHROMIUM}, headless)`,
      measure: async ({ runs, wm, d7, d10 }) => {
        const job = {
          runs, wm: wm.map(url),
          d7: d7.map((s) => ({ url: url(s.path), wanted: s.wanted })), d10: d10.map((s) => ({ url: url(s.path), wanted: s.wanted })),
        };
        const out = await page.evaluate((j) => window.bench(j), job);
        if (problems.length) throw new Error(`bench page: ${problems.join('; ')}`);
        return out;
      },
      close: async () => { await browser.close(); await server.close(); },
    };
  } catch (e) {
    await browser?.close();
    await server.close();
    throw e;
  }
}
