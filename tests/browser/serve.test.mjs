// `cargo xtask serve` as a visitor's browser meets it: the precompressed
// Brotli files are served to a browser that takes them (Content-Encoding:
// br), the page starts from them, a fetched propeller table arrives the
// same way, and the bytes transferred are printed and written to
// target/test-images/served-bytes.json.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { spawn } from 'node:child_process';
import { root, out, launch, waitForFirstFrame, sleep } from './harness.mjs';

let server, browser;
const port = 18000 + Math.floor(Math.random() * 2000);
const url = `http://127.0.0.1:${port}/`;

before(async () => {
  server = spawn('cargo', ['xtask', 'serve', '--no-build', '--port', String(port)], { cwd: root, stdio: ['ignore', 'ignore', 'pipe'] });
  let log = '';
  server.stderr.on('data', (d) => { log += d; });
  for (let i = 0; i < 600 && !log.includes('serving'); i++) await sleep(100);
  assert.ok(log.includes('serving'), `xtask serve did not start: ${log}`);
  browser = await launch();
});

after(async () => {
  await browser?.close();
  server?.kill();
});

test('xtask serve sends Brotli to a browser that takes it, and the app runs from it', async () => {
  const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
  const responses = [];
  page.on('response', (r) => responses.push(r));
  await page.goto(url);
  await waitForFirstFrame(page);
  await page.evaluate(() => window.tiltlab.setConfig({ propeller: 'apc-12x4.5mr' }));
  await page.waitForFunction(() => window.tiltlab.getState().motors.every((m) => m.propeller === 'apc-12x4.5mr'), null, { timeout: 30000 });
  const byName = {};
  for (const r of responses) {
    const name = new URL(r.url()).pathname.replace(/^\//, '') || 'index.html';
    byName[name] = { encoding: (await r.allHeaders())['content-encoding'] || null, bytes: Number((await r.allHeaders())['content-length']) };
  }
  for (const name of ['index.html', 'tiltlab_page.js', 'tiltlab.js', 'tiltlab_bg.wasm', 'assets/propellers/apc_12x4.5mr.csv']) {
    assert.equal(byName[name]?.encoding, 'br', `${name}: ${JSON.stringify(byName[name])}`);
  }
  const page_bytes = ['index.html', 'tiltlab_page.js', 'tiltlab.js', 'tiltlab_bg.wasm'].reduce((a, n) => a + byName[n].bytes, 0);
  const size = JSON.parse(fs.readFileSync(path.join(root, 'dist/size.json'), 'utf8'));
  assert.equal(page_bytes, size.brotli_bytes, 'the bytes served are the Brotli files xtask wrote');
  console.log('served', JSON.stringify({ page_bytes, gzip_bytes: size.gzip_bytes, raw_bytes: size.raw_bytes, files: byName }));
  fs.mkdirSync(out, { recursive: true });
  fs.writeFileSync(path.join(out, 'served-bytes.json'), JSON.stringify({ page_bytes, ...size, files: byName }, null, 2));
  await page.close();
});
