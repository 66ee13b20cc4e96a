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
import { root, cargoTarget, serveDist, launch, openApp, closeAll, sleep, findControl, clickControl } from './harness.mjs';

let server, browser, context, page, url;
const pageErrors = [];

before(async () => {
  ({ server, url } = await serveDist());
  browser = await launch();
  context = await browser.newContext({ viewport: { width: 1280, height: 800 } });
  await context.grantPermissions(['clipboard-read', 'clipboard-write'], { origin: url.replace(/\/$/, '') });
  page = await context.newPage();
  // A fresh profile: the welcome is up, as a first-time user sees it.
  await openApp(page, url, pageErrors, { keepWelcome: true });
});

after(() => closeAll(browser, server));
const state = () => page.evaluate(() => window.tiltlab.getState());

// The harness's findControl and clickControl, with this test's page by default.
const find = (label, p = page) => findControl(p, label);
const click = (label, p = page) => clickControl(p, label);

// Opens a side-panel section (a click only when it is closed).
// A click that lands as the layout moves (a notice, a smooth scroll) is tried again, as a person would.
async function openSection(label, p = page) {
  for (let attempt = 0; attempt < 3; attempt++) {
    if ((await find(label, p)).expanded === true) return;
    await click(label, p);
    for (let i = 0; i < 20; i++) {
      if ((await find(label, p)).expanded === true) return;
      await sleep(50);
    }
  }
  throw new Error(`section "${label}" did not open`);
}

// On a failure, what the page showed.
async function shot(name) {
  fs.mkdirSync(path.join(root, 'target/test-images'), { recursive: true });
  await page.screenshot({ path: path.join(root, `target/test-images/first_use-${name}.png`) });
}

async function until(what, f, timeout = 60000) {
  const t0 = Date.now();
  for (;;) {
    const s = await state();
    if (await f(s)) return s;
    if (Date.now() - t0 > timeout) throw new Error(`${what}: not within ${timeout} ms: ${JSON.stringify(s).slice(0, 400)}`);
    await sleep(100);
  }
}

test('the welcome greets a first-time user, closes with its button and comes back with ?', async () => {
  let l = await page.evaluate(() => window.tiltlab.layout());
  assert.equal(l.help_open, true, 'a fresh profile shows the welcome');
  await click('Start exploring');
  await until('the welcome closes', async () => !(await page.evaluate(() => window.tiltlab.layout())).help_open);
  await page.mouse.move(900, 300);
  await page.keyboard.type('?');
  await until('? opens it again', async () => (await page.evaluate(() => window.tiltlab.layout())).help_open);
  await page.keyboard.type('?');
  await until('? closes it', async () => !(await page.evaluate(() => window.tiltlab.layout())).help_open);
  // And from the Help menu.
  await click('Help');
  await click('Welcome and shortcuts (?)');
  await until('Help > Welcome opens it', async () => (await page.evaluate(() => window.tiltlab.layout())).help_open);
  await click('Start exploring');
  await until('closed again', async () => !(await page.evaluate(() => window.tiltlab.layout())).help_open);
  await page.keyboard.press('Escape');
});

test('Open a file… opens a scenario through the browser\'s file chooser', async () => {
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'tiltlab-open-'));
  const file = path.join(dir, 'heavier.toml');
  const toml = await page.evaluate(() => window.tiltlab.scenarioToml());
  fs.writeFileSync(file, toml.replace(/mass_kg = [0-9.]+/, 'mass_kg = 1.37'));
  await openSection('Share and keep');
  const chosen = new Promise((resolve) => page.once('filechooser', (fc) => {
    fc.setFiles(file).then(() => resolve(true), (e) => { console.log('setFiles', e.message); resolve(false); });
  }));
  await click('Open a file…');
  const opened = await Promise.race([chosen, sleep(10000).then(() => false)]);
  if (!opened) await shot('open-file');
  assert.ok(opened, `no file chooser opened: ${JSON.stringify((await state()).notice)}`);
  const s = await until('the file opens', (s) => s.mass_kg === 1.37);
  assert.equal(s.notice, null);
});

test('choosing a preset trims it and says so', async () => {
  await page.evaluate(() => window.tiltlab.setConfig({ preset: 'vtail', trim: true, reset: true, paused: false, time_scale: 1 }));
  await click('Normal');
  const s = await until('the normal quad is chosen', (s) => s.preset === 'normal');
  assert.match(s.info || '', /Normal: trimmed to \d+, \d+, \d+, \d+ rpm/);
  const spread = Math.max(...s.rpm_command) - Math.min(...s.rpm_command);
  assert.ok(spread < 1e-6, `trimmed alike: ${s.rpm_command}`);
  await sleep(1000);
  const later = await state();
  assert.ok(Math.abs(later.roll) < 1e-6 && Math.abs(later.pitch) < 1e-6, `it hovers level: ${later.roll} ${later.pitch}`);
});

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

test('a copied share link carries the flight mode, compared presets, camera and open sections', async () => {
  // Paused: the camera follows the vehicle, and the link carries its target,
  // so a flying vehicle (drifting by 1e-13 m at trim) would change the link
  // between the copy and the comparison below.
  await page.evaluate(() => window.tiltlab.setConfig({ preset: 'vtail', trim: true, reset: true, paused: true, stabilised: true, compare: ['normal', 'dihedral'] }));
  await openSection('Share and keep');
  await click('Copy share link');
  const s = await until('the copy is confirmed', (s) => (s.info || '').includes('share link copied'));
  assert.equal(s.notice, null);
  const link = await page.evaluate(() => navigator.clipboard.readText());
  assert.match(link, /#config=.*&view=/);
  assert.equal(link, await page.evaluate(() => window.tiltlab.shareLink()));
  // Opened in a fresh profile (no saved session).
  const fresh = await browser.newContext({ viewport: { width: 1280, height: 800 } });
  const p = await fresh.newPage();
  const errors = [];
  await openApp(p, link, errors);
  const o = await p.evaluate(() => window.tiltlab.getState());
  assert.equal(o.stabilised, true, 'the flight mode comes with the link');
  assert.deepEqual(o.ghosts.map((g) => g.label), ['Normal', 'Dihedral']);
  const share = await find('Share and keep', p);
  const open = (await p.evaluate(() => window.tiltlab.controls())).controls
    .filter((c) => c.role === 'collapsing_header' && c.expanded === true).map((c) => c.label);
  assert.equal(share.expanded, true, `open sections: ${open}`);
  assert.deepEqual(errors, []);
  await fresh.close();
  await page.evaluate(() => window.tiltlab.setConfig({ stabilised: false, compare: [] }));
});

test('the validation replay warns of the wrong vehicle, loads the log\'s, and pauses the live flight', async () => {
  await page.evaluate(() => window.tiltlab.setConfig({ preset: 'normal', trim: true, reset: true, paused: false }));
  await openSection('Validation replay (flight log)').catch(async (e) => { await shot('validation-section'); throw e; });
  await click('Load the example').catch(async (e) => { await shot('validation'); throw e; });
  await click('Load the log\'s vehicle');
  await until('the V-tail is loaded', (s) => Math.abs(s.tilt_deg[1][0] - 30) < 1e-9 && Math.abs(s.tilt_deg[3][0] + 30) < 1e-9);
  // The warning and its button are gone now that the vehicles match.
  let still = true;
  for (let i = 0; i < 50 && still; i++) {
    await sleep(100);
    still = (await page.evaluate(() => { window.tiltlab.requestRepaint(); return window.tiltlab.controls(); }))
      .controls.some((c) => c.label === "Load the log's vehicle");
  }
  assert.equal(still, false, 'the mismatch warning stays after loading the log\'s vehicle');
  await click('Replay');
  const s = await until('the replay pauses the live flight', (s) => s.paused);
  assert.equal(s.notice, null);
  // The result window's close button: the window goes, the flight stays paused.
  await click('Close window');
  await sleep(300);
  assert.equal((await state()).paused, true);
  assert.deepEqual(pageErrors, []);
});
