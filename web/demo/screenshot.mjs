#!/usr/bin/env node
// Takes demo/screenshot.png: the demo page in headless Chromium streaming an asset over a
// throttled connection, shot while it streams, once level AT_LEVEL shows. Needs the demo
// assets (node demo/prepare.mjs).
//   node demo/screenshot.mjs [ASSET_URL] [BYTES_PER_S] [AT_LEVEL]
import { fileURLToPath } from 'node:url';
import { startServer } from '../server.mjs';
import { launch, openPage } from '../test/browser.mjs';

const [asset = '/assets/Duck/Duck.wavemesh.glb', rate = '4096', atLevel = '3'] = process.argv.slice(2);
const server = await startServer({ port: 0 });
const browser = await launch();
try {
  const page = await openPage(browser, `${server.url}/demo/?noload`, { width: 880, height: 460 });
  await page.selectOption('#throttle', rate);
  await page.evaluate(([u, t]) => { window.loading = window.wavemeshDemo.load(u, { throttle: t }); }, [asset, Number(rate)]);
  await page.waitForFunction((k) => window.wavemeshDemo.state.level >= k, Number(atLevel), { timeout: 120000 });
  const out = fileURLToPath(new URL('./screenshot.png', import.meta.url));
  await page.screenshot({ path: out });
  const r = await page.evaluate(() => window.loading);
  if (r.error) throw new Error(r.error);
  console.log(`${out}: shot at level ${atLevel}; ${r.levels.length} levels in ${r.completeMs.toFixed(0)} ms`);
} finally {
  await browser.close();
  await server.close();
}
