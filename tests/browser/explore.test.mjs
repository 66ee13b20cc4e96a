// Exploring any multirotor in the browser (issue 12): every frame preset
// opens, trims and shows its ACAI; a hexa share link opens with six motors;
// dragging a motor in the top view moves it in getState(); failing a motor
// (right-click in the top view) updates ACAI and the verdict; a propeller
// chosen in the propellers section is fetched (it is not in the page's
// download) and the trim changes; a six-motor scenario file dropped on the
// page opens with six motors, its propeller table fetched first.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { root, serveDist, launch, openApp, closeAll, findControl, clickControl, sleep } from './harness.mjs';

let server, browser, page, url;
const pageErrors = [];
const requests = [];

before(async () => {
  ({ server, url } = await serveDist());
  browser = await launch();
  page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
  page.on('request', (r) => requests.push(r.url()));
  await openApp(page, url, pageErrors);
});

after(() => closeAll(browser, server));

const state = (p = page) => p.evaluate(() => window.tiltlab.getState());

async function until(what, check, ms = 30000) {
  const t0 = Date.now();
  let last;
  while (Date.now() - t0 < ms) {
    last = await state();
    if (check(last)) return last;
    await sleep(100);
  }
  throw new Error(`timed out waiting for ${what}; last state: ${JSON.stringify(last).slice(0, 600)}`);
}

const FRAMES = ['quad-plus', 'hexa-x', 'hexa-x-ppnnpn', 'octo-x', 'y6', 'tricopter', 'hexa-tilted', 'quad-cg-aft'];
const MOTORS = { 'quad-plus': 4, 'hexa-x': 6, 'hexa-x-ppnnpn': 6, 'octo-x': 8, y6: 6, tricopter: 3, 'hexa-tilted': 6, 'quad-cg-aft': 4 };

test('every frame preset opens, trims and shows its ACAI', async () => {
  for (const key of FRAMES) {
    await page.evaluate((k) => window.tiltlab.setConfig({ preset: k, trim: true, reset: true }), key);
    const s = await state();
    assert.equal(s.preset, key);
    assert.equal(s.motors.length, MOTORS[key], `${key}: ${JSON.stringify(s.motors.map((m) => m.position_m))} ${s.notice}`);
    assert.equal(s.rpm.length, MOTORS[key], `${key}: one speed per motor`);
    assert.ok(Array.isArray(s.trim_rpm) && s.trim_rpm.every((r) => r > 1000 && r < 10000), `${key} trim ${s.trim_rpm}`);
    assert.deepEqual(s.rpm_command.map(Math.round), s.trim_rpm.map(Math.round), `${key}: commands at the trim`);
    assert.ok(s.acai && Number.isFinite(s.acai.acai), `${key} acai ${JSON.stringify(s.acai)}`);
    // The tricopter yaws by its tail servo, which ACAI (thrusts only) leaves out: rank 3, 0.
    if (key === 'tricopter') assert.ok(s.acai.rank === 3 && !s.acai.controllable, JSON.stringify(s.acai));
    else assert.ok(s.acai.rank === 4 && s.acai.controllable, `${key}: ${JSON.stringify(s.acai)}`);
    assert.equal(s.notice, null, `${key}: ${s.notice}`);
  }
  assert.deepEqual(pageErrors, []);
});

test('a hexa share link opens with six motors', async () => {
  await page.evaluate(() => window.tiltlab.setConfig({ preset: 'hexa-x', trim: true, paused: true }));
  await page.waitForFunction(() => decodeURIComponent(window.location.hash).includes('hexa-x'), null, { timeout: 10000 });
  const link = page.url();
  const original = await state();
  const ctx = await browser.newContext({ viewport: { width: 1280, height: 800 } });
  const p = await ctx.newPage();
  const errors = [];
  await openApp(p, link, errors);
  const s = await state(p);
  assert.equal(s.preset, 'hexa-x');
  assert.equal(s.motors.length, 6);
  assert.deepEqual(s.motors, original.motors);
  assert.deepEqual(errors, []);
  await ctx.close();
  await page.evaluate(() => window.tiltlab.setConfig({ paused: false }));
});

test('dragging a motor in the top view moves it; a right-click fails it and ACAI follows', async () => {
  await page.evaluate(() => window.tiltlab.setConfig({ preset: 'hexa-x', trim: true, reset: true }));
  await clickControl(page, 'Frame geometry (top view)');
  // Scroll the handle into view, then drag it 40 px to the right (body +y).
  const before = await state();
  let h = await findControl(page, 'M1 in the top view');
  const vp = page.viewportSize();
  for (let i = 0; i < 20 && (h.rect[3] > vp.height - 10 || h.rect[1] < 10); i++) {
    await page.mouse.move(h.rect[0], vp.height / 2);
    await page.mouse.wheel(0, h.rect[1] - vp.height / 2);
    await sleep(200);
    h = await findControl(page, 'M1 in the top view');
  }
  const [x, y] = [(h.rect[0] + h.rect[2]) / 2, (h.rect[1] + h.rect[3]) / 2];
  await page.mouse.move(x, y);
  await sleep(100);
  await page.mouse.down();
  for (let k = 1; k <= 8; k++) {
    await page.mouse.move(x + 5 * k, y);
    await sleep(60);
  }
  await page.mouse.up();
  const moved = await until('M1 to move', (s) => s.motors[0].position_m[1] > before.motors[0].position_m[1] + 0.01);
  // 5 mm snap: the new position is a whole number of millimetres times five.
  const mm = moved.motors[0].position_m[1] * 1000;
  assert.ok(Math.abs(mm / 5 - Math.round(mm / 5)) < 1e-6, `not snapped: ${mm} mm`);
  assert.deepEqual(moved.motors[1].position_m, before.motors[1].position_m, 'only M1 moved (mirroring off)');
  // Back to the preset, then fail motor 1 with a right-click on its handle.
  await page.evaluate(() => window.tiltlab.setConfig({ preset: 'hexa-x', trim: true, reset: true }));
  const healthy = await until('hexa ACAI', (s) => s.acai && s.acai.controllable && s.motors.length === 6);
  assert.ok(healthy.acai.acai > 0);
  h = await findControl(page, 'M1 in the top view');
  await page.mouse.click((h.rect[0] + h.rect[2]) / 2, (h.rect[1] + h.rect[3]) / 2, { button: 'right' });
  const failed = await until('M1 to fail', (s) => s.motors[0].failed);
  // The PNPNPN hexa with a motor out cannot hold hover in every direction (Du et al. 2015).
  assert.ok(failed.acai.acai <= 1e-9 && !failed.acai.controllable, JSON.stringify(failed.acai));
  await page.evaluate(() => window.tiltlab.setConfig({ failed: [false, false, false, false, false, false] }));
  const back = await until('M1 to work again', (s) => !s.motors[0].failed);
  assert.ok(back.acai.controllable);
  assert.deepEqual(pageErrors, []);
});

test('a propeller chosen is fetched and the trim changes', async () => {
  await page.evaluate(() => window.tiltlab.setConfig({ preset: 'normal', trim: true, reset: true }));
  const before = await until('the normal quad trimmed', (s) => s.preset === 'normal' && s.trim_rpm);
  const table = 'assets/propellers/apc_10x4.7sf.csv';
  assert.ok(!requests.some((r) => r.endsWith(table)), 'fetched before it was chosen');
  await clickControl(page, 'Propellers (CT, CP)');
  await clickControl(page, 'propeller');
  await clickControl(page, '10x4.7SF, 0.254 m');
  const after = await until('the 10x4.7SF on every motor', (s) => s.motors.every((m) => m.propeller === 'apc-10x4.7sf') && s.fetching.length === 0);
  assert.ok(requests.some((r) => r.endsWith(table)), `no request for ${table}`);
  assert.ok(after.trim_rpm[0] < 0.95 * before.trim_rpm[0], `trim ${after.trim_rpm[0]} vs ${before.trim_rpm[0]} rpm`);
  assert.deepEqual(after.rpm_command.map(Math.round), after.trim_rpm.map(Math.round), 'commands follow the new trim');
  assert.equal(after.notice, null);
  // The measured points are labelled as measured (UIUC has this propeller).
  const r = await page.evaluate(() => window.tiltlab.controls());
  assert.ok(JSON.stringify(r).includes('CT measured (UIUC)'), 'no measured points in the legend');
  // setConfig with another table not fetched yet waits for it, then applies.
  await page.evaluate(() => window.tiltlab.setConfig({ propeller: 'apc-11x4.5mr', trim: true }));
  const eleven = await until('the 11x4.5MR', (s) => s.motors.every((m) => m.propeller === 'apc-11x4.5mr'));
  assert.ok(eleven.trim_rpm[0] < after.trim_rpm[0]);
  assert.deepEqual(pageErrors, []);
});

test('a six-motor scenario file dropped opens with six motors', async () => {
  const text = fs.readFileSync(path.join(root, 'scenarios/hexa_motor_failure.toml'), 'utf8')
    .replace('data = "apc-9x4.5mr"', 'data = "apc-10x4.5mr"');
  await page.evaluate(() => window.tiltlab.setConfig({ preset: 'normal', reset: true }));
  await page.evaluate((t) => {
    const dt = new DataTransfer();
    dt.items.add(new File([t], 'hexa_10in.toml', { type: 'text/plain' }));
    const canvas = document.querySelector('canvas');
    for (const type of ['dragenter', 'dragover', 'drop']) {
      canvas.dispatchEvent(new DragEvent(type, { dataTransfer: dt, bubbles: true, cancelable: true }));
    }
  }, text);
  const s = await until('six motors', (st) => st.motors.length === 6);
  assert.ok(s.motors.every((m) => m.propeller === 'apc-10x4.5mr'), JSON.stringify(s.motors.map((m) => m.propeller)));
  assert.deepEqual(s.motors.map((m) => m.spin), ['ccw', 'ccw', 'cw', 'cw', 'ccw', 'cw']);
  assert.deepEqual(s.motors[1].position_m, [0, 0.282842712475, 0]);
  assert.ok(requests.some((r) => r.endsWith('assets/propellers/apc_10x4.5mr.csv')));
  assert.equal(s.notice, null, s.notice);
  assert.deepEqual(pageErrors, []);
});
