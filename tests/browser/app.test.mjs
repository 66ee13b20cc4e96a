// The web build in headless Chromium (Debian's chromium, driven by
// playwright-core): the page starts, the canvas shows the quadcopter, its
// thrust arrows and the plots, getState() reports time advancing,
// setConfig() with a new tilt changes the thrust direction reported, bad
// input is refused by name, and the browser computes what the native build
// computes. Frame figures are printed (the 300-frame ones come from
// scripts/frame_bench.mjs).
// The wgpu backend comes from TILTLAB_BACKEND (webgl2 or webgpu; see harness.mjs).
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { execFileSync } from 'node:child_process';
import { root, out, BACKEND, EXPECTED_BACKEND, serveDist, launch, openApp, measureFrames, screenshotInPage } from './harness.mjs';

// The native CLI of the same checkout (cargo's target directory may be elsewhere).
const cargoTarget = process.env.CARGO_TARGET_DIR ? path.resolve(root, process.env.CARGO_TARGET_DIR) : path.join(root, 'target');
// Screenshots and figures per backend.
const suffix = BACKEND === 'webgl2' ? '' : `-${BACKEND}`;

let server, browser, page, url;

before(async () => {
  ({ server, url } = await serveDist());
  browser = await launch();
  page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
  page.on('console', (m) => { if (m.type() === 'error') console.log('[page]', m.text()); });
  page.on('pageerror', (e) => console.log('[page error]', e.message));
  await page.goto(url);
  await page.waitForFunction(() => window.tiltlab && window.tiltlab.firstFrameMs !== null, null, { timeout: 60000 });
  await page.evaluate(() => window.tiltlab.showHelp(false));
});

after(async () => {
  await browser?.close();
  server?.close();
});

// Counts the pixels of a screenshot decoded in the page (`screenshotInPage`) by class.
async function pixelClasses() {
  return page.evaluate(() => {
    const d = window.tiltlabShot.data;
    let yellow = 0, magenta = 0, orange = 0, teal = 0, nonBg = 0;
    const colours = new Set();
    for (let i = 0; i < d.length; i += 4) {
      const [r, g, b] = [d[i], d[i + 1], d[i + 2]];
      if (r > 120 && g > 100 && b < 60 && Math.abs(r - g) < 70) yellow++;
      if (r > 150 && b > 150 && g < 90) magenta++;
      if (r > 150 && g > 60 && g < 150 && b < 60) orange++;
      if (r < 60 && g > 100 && b > 100) teal++;
      if (Math.abs(r - 24) + Math.abs(g - 26) + Math.abs(b - 32) > 40) nonBg++;
      if (i % 64 === 0) colours.add((r >> 4) * 256 + (g >> 4) * 16 + (b >> 4));
    }
    return { yellow, magenta, orange, teal, nonBg, colours: colours.size, total: d.length / 4 };
  });
}

test('the page title names Tiltlab', async () => {
  assert.match(await page.title(), /Tiltlab/);
});

test('the canvas shows the quadcopter, thrust arrows and plots', async () => {
  await page.waitForTimeout(1000);
  await screenshotInPage(page, { path: path.join(out, `browser${suffix}.png`) });
  const px = await pixelClasses();
  console.log('pixels', JSON.stringify(px));
  // A blank canvas is the background colour alone; the text, widgets, plot
  // grids and lines and the vehicle cover about 10 % of the page in other
  // colours, so 5 % means drawn.
  assert.ok(px.nonBg > px.total * 0.05, `mostly blank: ${px.nonBg} of ${px.total}`);
  assert.ok(px.yellow > 200, `thrust arrows: ${px.yellow} yellow pixels`);
  assert.ok(px.magenta > 50, `resultant arrow: ${px.magenta} magenta pixels`);
  assert.ok(px.orange > 200 && px.teal > 200, `rotor discs: ${px.orange} orange, ${px.teal} teal`);
  assert.ok(px.colours > 40, `plots and panels: only ${px.colours} colours`);
});

// The WebGL2 surface presents by drawing one triangle over the canvas
// (vendor/wgpu-hal/PATCH.md), which flips rows with its texture coordinates:
// a wrong coordinate shows as a picture upside down or a pixel off. egui's
// 1-pixel lines under the menu bar and at the side panel's right edge lie
// where the app's layout says, once each.
test('the frame is presented upright and in place', async () => {
  const layout = await page.evaluate(() => window.tiltlab.layout());
  const side = layout.side_panel;
  await screenshotInPage(page);
  const lines = await page.evaluate((side) => {
    const { width, height, data: d } = window.tiltlabShot;
    const at = (x, y) => { const i = 4 * (y * width + x); return [d[i], d[i + 1], d[i + 2]]; };
    const fill = at(3, 5);
    const differs = (p) => Math.abs(p[0] - fill[0]) + Math.abs(p[1] - fill[1]) + Math.abs(p[2] - fill[2]) > 12;
    // Column 3 (left of every widget) from top to bottom; the row through
    // the side panel's middle from its left edge into the 3D view.
    const rows = [];
    for (let y = 0; y < height; y++) if (differs(at(3, y))) rows.push(y);
    const y = Math.round((side[1] + side[3]) / 2);
    let edge = null;
    for (let x = Math.round(side[2]) - 12; x < Math.round(side[2]) + 12 && edge === null; x++) if (differs(at(x, y))) edge = x;
    return { rows, edge, fill, height };
  }, side);
  console.log('presented lines', JSON.stringify({ side, ...lines }));
  assert.equal(lines.rows.length, 1, `one line across column 3 (the menu bar's), found rows ${JSON.stringify(lines.rows)}`);
  // egui strokes a panel's edge half a pixel inside it: the last row (column)
  // of the panel, at device pixel ratio 1.
  assert.equal(lines.rows[0], Math.round(side[1]) - 1, `the menu bar's line at row ${lines.rows[0]}, its panel ends at ${side[1]}`);
  assert.equal(lines.edge, Math.round(side[2]) - 1, `the side panel's edge line at column ${lines.edge}, the panel ends at ${side[2]}`);
});

// WebGL2 draws each frame into the canvas's own framebuffer (rows bottom to
// top) and shows the canvas flipped by CSS, instead of drawing into a texture
// and copying it (vendor/wgpu-hal/PATCH.md; issue 13 part 5). The picture
// must equal the copy's: the same paused state in a second page opened with
// `?present=copy` (upstream's copy) gives the same pixels, 3D view (its depth
// test on the canvas's own depth buffer), text and plots. WebGPU draws into
// the canvas's texture upright: no transform.
test('the canvas is drawn into directly and shows what the copy showed', async () => {
  const transform = (p) => p.evaluate(() => getComputedStyle(document.getElementById('tiltlab_canvas')).transform);
  if (BACKEND !== 'webgl2') {
    assert.equal(await transform(page), 'none');
    return;
  }
  assert.equal(await transform(page), 'matrix(1, 0, 0, -1, 0, 0)');
  const copy = await browser.newPage({ viewport: { width: 1280, height: 800 } });
  try {
    await openApp(copy, `${url}?present=copy`, []);
    assert.equal(await transform(copy), 'none', 'the copy is not flipped');
    const shots = [];
    for (const p of [page, copy]) {
      await p.evaluate(() => window.tiltlab.setConfig({ preset: 'vtail', trim: true, reset: true, paused: true }));
      await p.waitForTimeout(1500);
      await screenshotInPage(p);
      shots.push(await p.evaluate(() => {
        const { width, height, data } = window.tiltlabShot;
        // 8-bit grey of every pixel, and how many are not the background's (27).
        const grey = new Array(width * height);
        let drawn = 0;
        for (let i = 0; i < width * height; i++) {
          grey[i] = Math.round((data[4 * i] + data[4 * i + 1] + data[4 * i + 2]) / 3);
          if (Math.abs(grey[i] - 27) > 3) drawn++;
        }
        return { width, height, grey, drawn };
      }));
    }
    const [a, b] = shots;
    assert.equal(a.width, b.width);
    assert.equal(a.height, b.height);
    let differ = 0;
    for (let i = 0; i < a.grey.length; i++) if (Math.abs(a.grey[i] - b.grey[i]) > 24) differ++;
    console.log('direct vs copy', JSON.stringify({ differ, drawn: [a.drawn, b.drawn], total: a.grey.length }));
    assert.ok(a.drawn > 0.05 * a.grey.length, `the direct page shows a drawn frame (${a.drawn} pixels off the panel grey)`);
    // The same frame to within a few glyph edges (the pages' clocks differ).
    assert.ok(differ < 0.002 * a.grey.length, `${differ} pixels differ between the direct and the copied present`);
  } finally {
    await copy.close();
    // The tests after this one expect the flight running.
    await page.evaluate(() => window.tiltlab.setConfig({ paused: false }));
  }
});

// The window has one background colour, (24, 26, 32) (`style::BACKGROUND`),
// and only the frame's clear paints it: the panels, the 3D view and the plots
// draw no fill of their own (issue 13 part 5: every pixel a frame covers
// costs a software rasteriser). A clear in another colour, or a fill of a
// panel's, the view's or the plots' own in another, changes the colour most
// of that region holds.
test('the panels, the 3D view and the plots show the window background', async () => {
  const layout = await page.evaluate(() => window.tiltlab.layout());
  await screenshotInPage(page);
  const common = await page.evaluate((layout) => {
    const { width, data: d } = window.tiltlabShot;
    const mostCommon = ([x0, y0, x1, y1]) => {
      const counts = new Map();
      let n = 0;
      for (let y = Math.ceil(y0) + 2; y < Math.floor(y1) - 2; y += 2) {
        for (let x = Math.ceil(x0) + 2; x < Math.floor(x1) - 2; x += 2) {
          const i = 4 * (y * width + x);
          const key = `${d[i]},${d[i + 1]},${d[i + 2]}`;
          counts.set(key, (counts.get(key) || 0) + 1);
          n++;
        }
      }
      const [key, count] = [...counts].sort((a, b) => b[1] - a[1])[0];
      return { rgb: key.split(',').map(Number), share: count / n };
    };
    const menu = [0, 0, layout.window[2], layout.side_panel[1]];
    return { menu: mostCommon(menu), side: mostCommon(layout.side_panel), view: mostCommon(layout.view), plots: mostCommon(layout.plots) };
  }, layout);
  console.log('background colours', JSON.stringify(common));
  const near = (a, b) => a.every((v, k) => Math.abs(v - b[k]) <= 1);
  for (const region of ['menu', 'side', 'view', 'plots']) {
    assert.ok(near(common[region].rgb, [24, 26, 32]), `${region}: ${JSON.stringify(common[region])}`);
    assert.ok(common[region].share > 0.3, `${region}: ${JSON.stringify(common[region])}`);
  }
  assert.ok(common.view.share > 0.5, `view: ${JSON.stringify(common.view)}`);
});

test('getState reports time advancing and the documented fields', async () => {
  const s0 = await page.evaluate(() => window.tiltlab.getState());
  await page.waitForTimeout(700);
  const s1 = await page.evaluate(() => window.tiltlab.getState());
  for (const k of ['t', 'roll', 'pitch', 'yaw', 'p', 'q', 'r', 'rpm', 'tilt_deg', 'thrust_n', 'preset', 'backend']) {
    assert.ok(k in s1, `missing ${k}`);
  }
  assert.equal(s1.rpm.length, 4);
  assert.ok(s1.t > s0.t + 0.2, `t ${s0.t} -> ${s1.t}`);
  assert.equal(s1.backend, EXPECTED_BACKEND, `TILTLAB_BACKEND=${BACKEND}`);
});

test('getState takes the moment apart: per motor and mechanism, adding to the total', async () => {
  await page.evaluate(() => window.tiltlab.setConfig({ preset: 'vtail', trim: true, reset: true, paused: true }));
  // A roll offset on one motor: the body turns, so every mechanism is at work.
  await page.evaluate(() => window.tiltlab.setConfig({ rpm: [5400, 5694, 5192, 5694], paused: false }));
  await page.waitForTimeout(400);
  const s = await page.evaluate(() => window.tiltlab.getState());
  const m = s.moment_parts;
  assert.ok(m, 'moment_parts missing');
  for (const axis of ['roll', 'pitch', 'yaw']) {
    const a = m[axis];
    assert.equal(a.per_motor.length, 4);
    let sum = a.other;
    for (const p of a.per_motor) sum += p.thrust_lever + p.drag_torque + p.gyroscopic;
    const scale = Math.max(1e-9, Math.abs(a.total), ...a.per_motor.map((p) => Math.abs(p.thrust_lever) + Math.abs(p.drag_torque)));
    assert.ok(Math.abs(sum - a.total) <= 1e-12 * scale, `${axis}: parts ${sum} vs total ${a.total}`);
  }
  // The V-tail's rear motors (M2, M4) yaw by their side force: a thrust-lever yaw the front ones have not.
  assert.ok(Math.abs(m.yaw.per_motor[1].thrust_lever) > 1e-3, JSON.stringify(m.yaw.per_motor[1]));
  assert.equal(m.yaw.per_motor[0].thrust_lever, 0);
});

test('setConfig with a new tilt changes the thrust direction reported', async () => {
  await page.evaluate(() => window.tiltlab.setConfig({ tilt_deg: [[0, 0], [25, 0], [0, 0], [-25, 0]] }));
  const s = await page.evaluate(() => window.tiltlab.getState());
  assert.deepEqual(s.tilt_deg[1], [25, 0]);
  assert.ok(Math.abs(s.thrust_dir_body[1][1] - Math.sin(25 * Math.PI / 180)) < 1e-12, JSON.stringify(s.thrust_dir_body));
  assert.equal(s.preset, 'custom');
});

test('bad setConfig input is refused by name and changes nothing', async () => {
  const before = await page.evaluate(() => window.tiltlab.getState());
  const err = await page.evaluate(() => {
    try { window.tiltlab.setConfig({ tilt_deg: [[0, 0], [90, 0], [0, 0], [0, 0]] }); return null; } catch (e) { return String(e); }
  });
  assert.match(err, /tilt_deg\[0\]/);
  const after = await page.evaluate(() => window.tiltlab.getState());
  assert.deepEqual(after.tilt_deg, before.tilt_deg);
});

test('the browser computes the native numbers (reference V-tail yaw manoeuvre)', async () => {
  // Native reference: the CLI's paper run, read from its CSV.
  const csvDir = path.join(out, 'browser-ref');
  const native = JSON.parse(execFileSync(path.join(cargoTarget, 'debug/tiltlab'), ['paper', '--json', '--out', csvDir]).toString());
  await page.evaluate(() => window.tiltlab.setConfig({ preset: 'vtail', paused: false, time_scale: 4 }));
  await page.evaluate(() => window.tiltlab.startManoeuvre('yaw'));
  await page.waitForFunction(() => window.tiltlab.getState().last_peak !== null, null, { timeout: 30000 });
  const s = await page.evaluate(() => window.tiltlab.getState());
  const browserPeak = s.last_peak.peak_rate_rad_s;
  const nativePeak = native.peak_rate_rad_s['vtail-yaw'];
  // Same IEEE-754 double operations in the same order; the only libm calls
  // (tan, sqrt, atan2 in the set-up and outputs) may differ in the last bit
  // between the wasm and native maths libraries, and 1500 steps of RK4 on an
  // uncontrolled trajectory can grow a 1e-16 difference to about 1e-12
  // relative. We allow 1e-9 relative.
  assert.ok(Math.abs(browserPeak - nativePeak) <= 1e-9 * nativePeak, `browser ${browserPeak} vs native ${nativePeak}`);
});

// Issue 13's figures: presented frames per second (requestAnimationFrame
// callbacks and the app's own count), update + paint median and p95, over at
// least 300 frames with the physics running. Printed and written, not
// asserted against the targets (timings depend on the machine).
// The frame figures themselves (300 frames or more, issue 13 part 5) are a
// benchmark: scripts/frame_bench.mjs. Here: frameStats() reports them, and
// frames keep coming with the physics running.
test('frame statistics are reported while the physics runs', async () => {
  const figures = await measureFrames(page, 20);
  const wasmSteps = await page.evaluate(() => window.tiltlab.benchStepsPerSecond(200000));
  console.log('frames', JSON.stringify({ ...figures, wasm_steps_per_s: wasmSteps }));
  assert.ok(figures.frames >= 20 && figures.raf_frames >= 20, JSON.stringify(figures));
  assert.ok(figures.app_fps > 0 && figures.presented_fps > 0, JSON.stringify(figures));
  assert.ok(Number.isFinite(figures.frame_median_ms) && Number.isFinite(figures.frame_p95_ms), JSON.stringify(figures));
  assert.ok(figures.frame_p95_ms >= figures.frame_median_ms, JSON.stringify(figures));
  assert.ok(figures.first_frame_ms > 0, JSON.stringify(figures));
  assert.ok(wasmSteps > 1e5, `wasm steps/s ${wasmSteps}`);
});

// Opens a page in the same browser context (same localStorage) and waits for its first frame.
async function openPage(ctx, href) {
  const p = await ctx.newPage();
  p.on('pageerror', (e) => console.log('[page error]', e.message));
  await p.goto(href);
  await p.waitForFunction(() => window.tiltlab && window.tiltlab.firstFrameMs !== null, null, { timeout: 60000 });
  await p.evaluate(() => window.tiltlab.showHelp(false));
  return p;
}

test('the stabilising controller holds the V-tail level from setConfig', async () => {
  await page.evaluate(() => window.tiltlab.setConfig({ preset: 'vtail', trim: true, reset: true, paused: false, time_scale: 1 }));
  await page.evaluate(() => window.tiltlab.setConfig({ stabilised: true, sticks: [0, 0, 0, 0] }));
  await page.waitForTimeout(2000);
  const s = await page.evaluate(() => window.tiltlab.getState());
  assert.equal(s.stabilised, true);
  assert.ok(Math.abs(s.roll) < 0.01 && Math.abs(s.pitch) < 0.01, `roll ${s.roll} pitch ${s.pitch}`);
  await page.evaluate(() => window.tiltlab.setConfig({ stabilised: false }));
});

test('an edited configuration survives a reload', async () => {
  await page.evaluate(() => window.tiltlab.setConfig({ tilt_deg: [[0, 0], [12, 0], [0, 0], [-12, 0]] }));
  // The address bar holds the configuration from the next frame on.
  await page.waitForFunction(() => decodeURIComponent(window.location.hash).includes('[12.0,0.0]'), null, { timeout: 10000 });
  await page.reload();
  await page.waitForFunction(() => window.tiltlab && window.tiltlab.firstFrameMs !== null, null, { timeout: 60000 });
  const s = await page.evaluate(() => window.tiltlab.getState());
  assert.deepEqual(s.tilt_deg[1], [12, 0]);
  assert.deepEqual(s.tilt_deg[3], [-12, 0]);
});

// Pages that share storage live in one context of their own (the main page has its own).
let shared;
async function sharedContext() {
  shared = shared || await browser.newContext({ viewport: { width: 1280, height: 800 } });
  return shared;
}

/// Kills page `p`'s renderer process outright (no unload handlers run) and closes it.
async function crash(ctx, p) {
  const cdp = await ctx.newCDPSession(p);
  const crashed = new Promise((resolve) => p.once('crash', () => resolve(true)));
  cdp.send('Page.crash').catch(() => {});
  const didCrash = await Promise.race([crashed, new Promise((r) => setTimeout(() => r(false), 10000))]);
  assert.ok(didCrash, 'the page did not crash');
  await Promise.race([p.close().catch(() => {}), new Promise((r) => setTimeout(r, 5000))]);
}

test('an edited configuration survives a crash of the page', async () => {
  // Two cores and software rendering: the main page rests while others run.
  await page.evaluate(() => window.tiltlab.setConfig({ paused: true }));
  const ctx = await sharedContext();
  const p = await openPage(ctx, url);
  await p.evaluate(() => window.tiltlab.setConfig({ tilt_deg: [[0, 0], [17, 0], [0, 0], [-17, 0]] }));
  // The app saves every 2 s; then the renderer process is killed outright (no unload handlers run).
  await p.waitForTimeout(2600);
  await crash(ctx, p);
  // A fresh tab at the bare address (no fragment): the session comes back from storage.
  const q = await openPage(ctx, url);
  const s = await q.evaluate(() => window.tiltlab.getState());
  assert.deepEqual(s.tilt_deg[1], [17, 0], JSON.stringify(s.tilt_deg));
  await q.close();
});

test('a share link opens its configuration; a malformed one is refused and changes nothing', async () => {
  const ctx = await sharedContext();
  const p = await openPage(ctx, url);
  await p.evaluate(() => window.tiltlab.setConfig({ tilt_deg: [[0, 0], [22, 0], [0, 0], [-22, 0]] }));
  // The address bar follows the configuration from the next frame on.
  await p.waitForFunction(() => decodeURIComponent(window.location.hash).includes('[22.0,0.0]'), null, { timeout: 10000 });
  const link = p.url();
  assert.match(link, /#config=/);
  await p.evaluate(() => window.tiltlab.setConfig({ paused: true }));
  // The link in another tab of a fresh browser context (no saved session) opens the configuration.
  const fresh = await browser.newContext({ viewport: { width: 1280, height: 800 } });
  const shared = await openPage(fresh, link);
  const s = await shared.evaluate(() => window.tiltlab.getState());
  assert.deepEqual(s.tilt_deg[1], [22, 0]);
  await fresh.close();
  await p.evaluate(() => window.tiltlab.setConfig({ paused: false }));
  // A malformed link pasted into the address bar (same document, only the fragment changes).
  const before = await p.evaluate(() => window.tiltlab.getState());
  await p.evaluate(() => { window.location.hash = 'config=%7B%22preset%22%3A%22vtail%22%2C%22mass_kg%22%3A-1'; });
  await p.waitForFunction(() => (window.tiltlab.getState().notice || '').includes('share link'), null, { timeout: 10000 });
  const after = await p.evaluate(() => window.tiltlab.getState());
  assert.deepEqual(after.tilt_deg, before.tilt_deg);
  assert.equal(after.mass_kg, before.mass_kg);
  // The address bar shows the configuration in use again.
  await p.waitForFunction(() => decodeURIComponent(window.location.hash).includes('[22.0,0.0]'), null, { timeout: 10000 });
  // A hostile fragment on a fresh load is refused the same way.
  const hostile = await openPage(ctx, `${url}#config=${'%ZZ'.repeat(10)}`);
  const h = await hostile.evaluate(() => window.tiltlab.getState());
  assert.match(h.notice || '', /share link/);
  assert.deepEqual(h.tilt_deg[1], [22, 0], 'the saved session stays');
  await hostile.close();
  await p.close();
});

test('an edit made while paused is saved at once: it survives a crash of the page', async () => {
  const ctx = await sharedContext();
  const p = await openPage(ctx, url);
  // eframe saves every 2 s: two edits in quick succession would leave the
  // second one unsaved unless an edit is saved in the frame that makes it.
  await p.evaluate(() => window.tiltlab.setConfig({ paused: true }));
  for (const tilt of [12, 13]) {
    await p.evaluate((t) => window.tiltlab.setConfig({ tilt_deg: [[0, 0], [t, 0], [0, 0], [-t, 0]] }), tilt);
    await p.waitForFunction((t) => decodeURIComponent(window.location.hash).includes(`[${t}.0,0.0]`), tilt, { timeout: 10000 });
  }
  // An edit the share link does not carry (the input sequences), twice:
  // each is applied at once and saved in the next frame (two animation
  // frames on, the frame has run).
  const frame = () => p.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
  for (const amplitude of [0.01, 0.03]) {
    await p.evaluate((a) => window.tiltlab.setConfig({
      sequences: { doublets: [{ axis: 'yaw', start_s: 0.1, duration_s: 0.4, amplitude_n_m: a }] },
    }), amplitude);
    await frame();
  }
  // At once, with no frame in between: a crash saves nothing more.
  await crash(ctx, p);
  const q = await openPage(ctx, url);
  const s = await q.evaluate(() => window.tiltlab.getState());
  assert.deepEqual(s.tilt_deg[1], [13, 0], JSON.stringify(s.tilt_deg));
  assert.equal(s.sequences.count, 1, JSON.stringify(s.sequences));
  assert.equal(s.sequences.tables.doublets[0].amplitude_n_m, 0.03, JSON.stringify(s.sequences));
  await q.close();
});

test('a gamepad flies the stabilised V-tail (right stick rolls)', async () => {
  await page.evaluate(() => window.tiltlab.setConfig({ preset: 'vtail', trim: true, reset: true, paused: false, time_scale: 1, stabilised: true, sticks: [0, 0, 0, 0] }));
  // A standard-mapping pad with the right stick pushed half right; the app reads it every frame.
  await page.evaluate(() => {
    navigator.getGamepads = () => [null, { connected: true, id: 'test pad', mapping: 'standard', axes: [0, 0, 0.5, 0], buttons: [] }];
  });
  await page.waitForTimeout(1500);
  const s = await page.evaluate(() => window.tiltlab.getState());
  assert.equal(s.sticks[0], 0.5, JSON.stringify(s.sticks));
  // Half stick asks for half the 30 deg tilt limit.
  assert.ok(Math.abs(s.roll - 15 * Math.PI / 180) < 0.03, `roll ${s.roll}`);
  // Unplugged: the stick centres and the vehicle levels.
  await page.evaluate(() => { navigator.getGamepads = () => []; });
  await page.waitForTimeout(1500);
  const t = await page.evaluate(() => window.tiltlab.getState());
  assert.equal(t.sticks[0], 0);
  assert.ok(Math.abs(t.roll) < 0.02, `roll ${t.roll}`);
  await page.evaluate(() => window.tiltlab.setConfig({ stabilised: false }));
});
