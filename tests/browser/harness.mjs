// What the browser tests share: the static server for dist/, and headless
// Chromium started for one wgpu backend.
//
// TILTLAB_BACKEND picks it: `webgl2` (the default; Chromium here has no
// WebGPU adapter, so wgpu falls back to WebGL2 on ANGLE/SwiftShader) or
// `webgpu` (SwiftShader's Vulkan under Chromium's WebGPU, with the flags that
// also composite the canvas; see /work/shared/TOOLCHAIN.md).
import assert from 'node:assert/strict';
import http from 'node:http';
import fs from 'node:fs';
import path from 'node:path';
import { chromium } from 'playwright-core';

export const root = path.resolve(path.dirname(new URL(import.meta.url).pathname), '../..');
// TILTLAB_DIST: another built site (default dist/).
export const dist = process.env.TILTLAB_DIST ? path.resolve(process.env.TILTLAB_DIST) : path.join(root, 'dist');
export const out = path.join(root, 'target/test-images');
// Where cargo put the native build (`tiltlab paper --json` gives the reference figures).
export const cargoTarget = process.env.CARGO_TARGET_DIR ? path.resolve(root, process.env.CARGO_TARGET_DIR) : path.join(root, 'target');

export const BACKEND = (process.env.TILTLAB_BACKEND || 'webgl2').toLowerCase();
if (!['webgl2', 'webgpu'].includes(BACKEND)) {
  throw new Error(`TILTLAB_BACKEND must be webgl2 or webgpu, not ${BACKEND}`);
}
/// The backend string getState() reports: wgpu's Backend in lower case.
export const EXPECTED_BACKEND = BACKEND === 'webgpu' ? 'browserwebgpu' : 'gl';

const COMMON = ['--no-sandbox', '--disable-background-networking', '--disable-component-update', '--disable-sync',
  '--no-first-run', '--disable-quic', '--enable-unsafe-swiftshader'];
const BACKEND_ARGS = {
  webgl2: ['--use-angle=swiftshader'],
  webgpu: ['--enable-unsafe-webgpu', '--enable-gpu-rasterization', '--use-angle=vulkan',
    '--enable-features=Vulkan', '--use-vulkan=swiftshader'],
};

const types = { '.html': 'text/html', '.js': 'text/javascript', '.wasm': 'application/wasm', '.json': 'application/json' };

/// Serves dist/ on 127.0.0.1 (a secure context); resolves to { server, url }.
export async function serveDist() {
  assert.ok(fs.existsSync(path.join(dist, 'index.html')), 'dist/ is missing: run `cargo xtask web` first');
  fs.mkdirSync(out, { recursive: true });
  const server = http.createServer((req, res) => {
    const rel = decodeURIComponent(req.url.split('?')[0]).replace(/^\/+/, '') || 'index.html';
    const file = path.join(dist, rel);
    if (!file.startsWith(dist) || !fs.existsSync(file)) { res.writeHead(404); res.end(); return; }
    res.writeHead(200, { 'Content-Type': types[path.extname(file)] || 'application/octet-stream' });
    res.end(fs.readFileSync(file));
  });
  await new Promise((r) => server.listen(0, '127.0.0.1', r));
  return { server, url: `http://127.0.0.1:${server.address().port}/` };
}

/// Headless Chromium for the chosen backend.
/// `extraArgs`: more Chromium flags (e.g. `--force-device-scale-factor=1.5`, a
/// display at 150 %, as browser zoom gives; Playwright's `deviceScaleFactor`
/// emulation reports the canvas's device-pixel size as its CSS size, so eframe
/// would scale twice).
export function launch(extraArgs = []) {
  return chromium.launch({
    executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
    args: [...COMMON, ...BACKEND_ARGS[BACKEND], ...extraArgs],
  });
}

/// Waits for the app's first drawn frame.
export async function waitForFirstFrame(page) {
  await page.waitForFunction(() => window.tiltlab && window.tiltlab.firstFrameMs !== null, null, { timeout: 60000 });
}

export const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

/// Opens the app in `page` with its errors collected into `pageErrors`
/// (and printed), and waits for the first frame.
export async function openApp(page, url, pageErrors, { keepWelcome = false } = {}) {
  page.on('console', (m) => { if (m.type() === 'error') console.log('[page]', m.text()); });
  page.on('pageerror', (e) => { pageErrors.push(e.message); console.log('[page error]', e.message); });
  await page.goto(url);
  await waitForFirstFrame(page);
  // A fresh profile shows the welcome; tests that are not about it close it
  // (first_use.test.mjs closes it with its button, as a person does).
  if (!keepWelcome) await page.evaluate(() => window.tiltlab.showHelp(false));
}

/// Closes the browser and the server (an `after` hook).
export async function closeAll(browser, server) {
  await browser?.close();
  server?.close();
}

/// The control labelled `label` (exactly) in a frame drawn after this call.
// `role` picks one of several controls of one label (the View menu and the View section).
export async function findControl(page, label, { role } = {}) {
  for (let i = 0; i < 100; i++) {
    // The controls of a frame drawn after this call (frames can be slow in software rendering).
    const f0 = await page.evaluate(() => { window.tiltlab.requestRepaint(); return window.tiltlab.frameStats().frames_drawn; });
    for (let k = 0; k < 200; k++) {
      if (await page.evaluate((f) => { window.tiltlab.requestRepaint(); return window.tiltlab.frameStats().frames_drawn > f; }, f0)) break;
      await sleep(20);
    }
    const r = await page.evaluate(() => window.tiltlab.controls());
    const c = (r.controls || []).find((c) => c.label === label && c.rect && (!role || c.role === role));
    if (c) return c;
    await sleep(50);
  }
  throw new Error(`no control "${label}" on the page`);
}

/// Clicks the control labelled `label` with the mouse, scrolling it into view with the wheel.
export async function clickControl(page, label, opts = {}) {
  const vp = page.viewportSize() || await page.evaluate(() => ({ width: innerWidth, height: innerHeight }));
  for (let i = 0; i < 60; i++) {
    const c = await findControl(page, label, opts);
    const [x, y] = [(c.rect[0] + c.rect[2]) / 2, (c.rect[1] + c.rect[3]) / 2];
    // Still moving (a smooth scroll): look again.
    const again = await findControl(page, label, opts);
    if (Math.abs(again.rect[1] - c.rect[1]) > 0.5) continue;
    if (y > 6 && y < vp.height - 6) {
      // Hover first, for a frame, as a hand does; then press and release.
      await page.mouse.move(x, y);
      await sleep(100);
      await page.mouse.down();
      await page.mouse.up();
      return;
    }
    await page.mouse.move(Math.max(5, x), vp.height / 2);
    await page.mouse.wheel(0, Math.max(-500, Math.min(500, y - vp.height / 2)));
    await sleep(150);
  }
  throw new Error(`"${label}" did not scroll into view`);
}

/// The default vehicle hovering under the controller for `n` frames (both
/// requestAnimationFrame callbacks and the app's own frames): what the page
/// presented and what the app measured. (scripts/frame_bench.mjs: 300 or more; app.test.mjs: a few.)
export async function measureFrames(page, n) {
  await page.evaluate(() => window.tiltlab.setConfig({ preset: 'normal', trim: true, stabilised: true, sticks: [0, 0, 0, 0], paused: false, time_scale: 1 }));
  await page.waitForTimeout(1000);
  const measured = await page.evaluate(async (count) => {
    window.tiltlab.resetFrameStats();
    const t0 = performance.now();
    let raf = 0;
    await new Promise((done) => {
      const tick = () => {
        raf++;
        const s = window.tiltlab.frameStats();
        if ((s.frames >= count && raf >= count) || performance.now() - t0 > 240000) done();
        else requestAnimationFrame(tick);
      };
      requestAnimationFrame(tick);
    });
    return { raf, raf_fps: raf / ((performance.now() - t0) / 1000), seconds: (performance.now() - t0) / 1000 };
  }, n);
  const stats = await page.evaluate(() => window.tiltlab.frameStats());
  const first = await page.evaluate(() => window.tiltlab.firstFrameMs);
  return {
    backend: BACKEND, presented_fps: measured.raf_fps, app_fps: stats.fps, measured_s: measured.seconds,
    frame_median_ms: stats.median_ms, frame_p95_ms: stats.p95_ms, frames: stats.frames, raf_frames: measured.raf, first_frame_ms: first,
  };
}

/// Takes a screenshot (playwright's `options`, e.g. `path`) and decodes it
/// in the page, where the pixel checks that follow read it:
/// `window.tiltlabShot` holds `width`, `height` and the RGBA `data`. Returns
/// the PNG.
export async function screenshotInPage(page, options = {}) {
  const png = await page.screenshot(options);
  await page.evaluate(async (b64) => {
    const img = new Image();
    img.src = `data:image/png;base64,${b64}`;
    await img.decode();
    const c = document.createElement('canvas');
    c.width = img.width; c.height = img.height;
    const ctx = c.getContext('2d');
    ctx.drawImage(img, 0, 0);
    window.tiltlabShot = { width: img.width, height: img.height, data: ctx.getImageData(0, 0, img.width, img.height).data };
  }, png.toString('base64'));
  return png;
}
