// A first use in the browser, on the backend TILTLAB_BACKEND names: the
// V-tail yaw manoeuvre ends 3 s after its input with a result card whose
// figures are the native CLI's (`tiltlab paper --json`), its buttons work
// when clicked (fly it again, keep flying: the user's mass comes back), and
// open-loop flight that tumbles pauses with a "Back to trim" button that works.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { execFileSync } from 'node:child_process';
import { root, serveDist, launch, openApp, closeAll, sleep } from './harness.mjs';

const cargoTarget = process.env.CARGO_TARGET_DIR ? path.resolve(root, process.env.CARGO_TARGET_DIR) : path.join(root, 'target');

let server, browser, page, url;
const pageErrors = [];

before(async () => {
  ({ server, url } = await serveDist());
  browser = await launch();
  page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
  await openApp(page, url, pageErrors);
});

after(() => closeAll(browser, server));
const state = () => page.evaluate(() => window.tiltlab.getState());

// The control labelled `label` (exactly), as the app drew it in a frame after this call.
async function find(label) {
  for (let i = 0; i < 100; i++) {
    const r = await page.evaluate(() => { window.tiltlab.requestRepaint(); return window.tiltlab.controls(); });
    const c = (r.controls || []).find((c) => c.label === label && c.rect);
    if (c) return c;
    await sleep(50);
  }
  throw new Error(`no control "${label}" on the page`);
}

async function click(label) {
  const c = await find(label);
  const [x, y] = [(c.rect[0] + c.rect[2]) / 2, (c.rect[1] + c.rect[3]) / 2];
  await page.mouse.move(x, y);
  await page.mouse.down();
  await page.mouse.up();
}

async function until(what, f, timeout = 60000) {
  const t0 = Date.now();
  for (;;) {
    const s = await state();
    if (f(s)) return s;
    if (Date.now() - t0 > timeout) throw new Error(`${what}: not within ${timeout} ms: ${JSON.stringify(s).slice(0, 400)}`);
    await sleep(100);
  }
}

test('a manoeuvre ends with a result card that holds the native figures', async () => {
  await page.evaluate(() => window.tiltlab.setConfig({ preset: 'vtail', mass_kg: 1.3, trim: true, reset: true, paused: false, time_scale: 4 }));
  await page.evaluate(() => window.tiltlab.startManoeuvre('yaw'));
  let s = await state();
  assert.equal(s.manoeuvre.name, 'yaw');
  assert.equal(s.manoeuvre.done, false);
  assert.match(s.info, /1\.5 kg \(yours: 1\.3 kg\)/);
  s = await until('the manoeuvre ends', (s) => s.manoeuvre && s.manoeuvre.done);
  // 1 s to the input, 0.06 s of it, 3 s watched.
  assert.ok(Math.abs(s.t - 4.06) < 1e-6, `t = ${s.t}`);
  assert.equal(s.paused, true);
  const r = s.result;
  assert.equal(r.experiment, 'yaw');
  assert.equal(r.axis, 'yaw');
  const csvDir = fs.mkdtempSync(path.join(os.tmpdir(), 'tiltlab-paper-'));
  const native = JSON.parse(execFileSync(path.join(cargoTarget, 'debug/tiltlab'), ['paper', '--json', '--out', csvDir]).toString());
  const peaks = Object.fromEntries(r.presets.map((p) => [p.preset, p.peak_rate_rad_s]));
  // The same manoeuvre on each preset from its own trim, as the CLI flies it
  // (both are the same f64 computation; 1e-9 allows for the printing).
  const ratio = peaks.vtail / peaks.normal;
  const rel = Math.abs(ratio - native.yaw_rate_ratio_vtail_normal) / native.yaw_rate_ratio_vtail_normal;
  assert.ok(rel < 1e-9, `V-tail/normal ${ratio} vs native ${native.yaw_rate_ratio_vtail_normal}`);
  assert.ok(Math.abs(r.peak_rate_rad_s - peaks.vtail) <= 1e-9 * peaks.vtail, `${r.peak_rate_rad_s} vs ${peaks.vtail}`);
  // Held: the time does not move while the card is up.
  await sleep(500);
  assert.equal((await state()).t, s.t);

  await click('Fly it again');
  s = await until('flying it again', (s) => s.manoeuvre && !s.manoeuvre.done && s.t < 4);
  s = await until('the second one ends', (s) => s.manoeuvre && s.manoeuvre.done);
  assert.ok(Math.abs(s.result.peak_rate_rad_s - r.peak_rate_rad_s) <= 1e-12 * r.peak_rate_rad_s);

  // The card's close button closes it and leaves the result held.
  await click('Close window');
  s = await until('the card closes', (s) => s.result === null);
  assert.equal(s.manoeuvre.done, true);
  await page.evaluate(() => window.tiltlab.startManoeuvre('yaw'));
  await until('the third one ends', (s) => s.manoeuvre && s.manoeuvre.done && s.result !== null);

  await click('Keep flying');
  s = await until('keep flying', (s) => s.manoeuvre === null && !s.paused);
  assert.equal(s.mass_kg, 1.3, 'the user\'s mass comes back');
  assert.equal(s.result, null);
  assert.deepEqual(pageErrors, []);
});

test('open-loop flight that tumbles pauses, and Back to trim brings it home', async () => {
  await page.evaluate(() => window.tiltlab.setConfig({ preset: 'normal', reset: true, paused: false, time_scale: 4, rpm: [7000, 4000, 4000, 4000] }));
  let s = await until('the tumble is caught', (s) => s.runaway !== null);
  assert.match(s.runaway, /tumbled/);
  assert.equal(s.paused, true);
  await click('Back to trim');
  s = await until('back to trim', (s) => s.runaway === null);
  assert.ok(s.t < 0.5, `t = ${s.t}`);
  const spread = Math.max(...s.rpm_command) - Math.min(...s.rpm_command);
  assert.ok(spread < 1e-6, `the normal quad trims all motors alike: ${s.rpm_command}`);
  assert.deepEqual(pageErrors, []);
});
