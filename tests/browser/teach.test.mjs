// Teaching why it turns, in the browser, on the backend TILTLAB_BACKEND
// names: the moment-parts section draws its bars and its parts add to the
// total; the mixer takes a yaw moment typed into its field, gives the motor
// speeds that make it, flies them from trim when "Fly it from trim" is
// pressed (the body turns the way the moment says) and gives the trim back;
// the 3D view draws the lift split and moment arrows and gives the yaw ledger.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { out, BACKEND, serveDist, launch, openApp, closeAll, sleep, findControl, clickControl, screenshotInPage } from './harness.mjs';

let server, browser, page;
const pageErrors = [];

before(async () => {
  let url;
  ({ server, url } = await serveDist());
  browser = await launch();
  const context = await browser.newContext({ viewport: { width: 1280, height: 800 } });
  page = await context.newPage();
  await openApp(page, url, pageErrors);
});

after(() => closeAll(browser, server));
const state = () => page.evaluate(() => window.tiltlab.getState());

async function waitFor(what, check, ms = 60000) {
  const t0 = Date.now();
  for (;;) {
    const s = await state();
    if (check(s)) return s;
    if (Date.now() - t0 > ms) throw new Error(`timed out waiting for ${what}: t = ${s.t}`);
    await sleep(100);
  }
}

// Pixels of the side panel within `tol` of the colour `rgb` (the PNG decoded in the page).
const sidePanelPixels = (rgb, tol = 6) => pixels('side_panel', { rgb, tol });

// Pixels of one of the layout's rects (`side_panel`, `view`) matching
// `rgb` within `tol`, or, with `green`, pixels whose green leads red and
// blue by 60 (the shaded lift arrows: lighting changes their shade).
async function pixels(where, { rgb = [0, 0, 0], tol = 6, green = false }) {
  const side = (await page.evaluate(() => window.tiltlab.layout()))[where];
  await screenshotInPage(page);
  return page.evaluate(({ side, rgb, tol, green }) => {
    const { width, height, data } = window.tiltlabShot;
    const [x0, y0] = [Math.ceil(side[0]), Math.ceil(side[1])];
    const [x1, y1] = [Math.min(width, Math.floor(side[2])), Math.min(height, Math.floor(side[3]))];
    const d = data;
    let n = 0;
    for (let y = y0; y < y1; y++) {
      for (let i = 4 * (y * width + x0); i < 4 * (y * width + x1); i += 4) {
        if (green ? d[i + 1] > 120 && d[i + 1] > d[i] + 60 && d[i + 1] > d[i + 2] + 60
          : Math.abs(d[i] - rgb[0]) <= tol && Math.abs(d[i + 1] - rgb[1]) <= tol && Math.abs(d[i + 2] - rgb[2]) <= tol) n++;
      }
    }
    return n;
  }, { side, rgb, tol, green });
}

test('the moment-parts section draws its bars, and the parts add to the total', async () => {
  await clickControl(page, 'Tilts and spins');
  await clickControl(page, 'Flight mode');
  // The thrust lever's colour (moments.rs MECHANISM_COLOURS[0]): only text before the bars.
  const before = await sidePanelPixels([240, 170, 60]);
  await clickControl(page, 'Why it turns (moment parts)');
  // The bars are under the section's mode row: scrolled up into view, as a reader does.
  for (let i = 0; i < 30; i++) {
    const row = await findControl(page, 'by motor');
    const y = (row.rect[1] + row.rect[3]) / 2;
    if (y > 100 && y < 300) break;
    await page.mouse.move(100, 400);
    await page.mouse.wheel(0, Math.max(-300, Math.min(300, y - 200)));
    await sleep(200);
  }
  await sleep(300);
  const bars = await sidePanelPixels([240, 170, 60]);
  console.log('lever-coloured pixels in the side panel', { before, bars });
  assert.ok(bars > before + 150, `lever bars: ${bars} pixels of its colour, ${before} before`);
  // Per motor.
  await clickControl(page, 'by motor');
  await sleep(300);
  assert.ok(await sidePanelPixels([240, 170, 60]) > before + 150);
  const s = await state();
  for (const axis of ['roll', 'pitch', 'yaw']) {
    const a = s.moment_parts[axis];
    const sum = a.per_motor.reduce((t, m) => t + m.thrust_lever + m.drag_torque + m.gyroscopic, a.other);
    assert.ok(Math.abs(sum - a.total) <= 1e-12 * Math.max(1, Math.abs(a.total)), `${axis}: ${sum} vs ${a.total}`);
  }
  await clickControl(page, 'Why it turns (moment parts)');
  assert.deepEqual(pageErrors, []);
});

test('the mixer takes a typed yaw moment, flies it from trim and gives the trim back', async () => {
  await clickControl(page, 'Mixer (moment to motor speeds)');
  const trimmed = (await state()).rpm_command;
  // The yaw field: the slider's number, typed into as a user does.
  const field = async () => {
    const r = await page.evaluate(() => window.tiltlab.controls());
    const c = r.controls.find((c) => c.role === 'drag_value' && c.label.includes('yaw N') && c.rect);
    assert.ok(c, `no yaw field: ${JSON.stringify(r.controls.filter((c) => c.label.includes('yaw')).map((c) => [c.role, c.label]))}`);
    return c;
  };
  const c = await field();
  await page.mouse.click((c.rect[0] + c.rect[2]) / 2, (c.rect[1] + c.rect[3]) / 2);
  await sleep(200);
  await page.keyboard.press('Control+A');
  await page.keyboard.type('0.02');
  await page.keyboard.press('Enter');
  const asked = await waitFor('the typed request', (s) => s.mixer && s.mixer.request_moment_n_m[2] === 0.02, 20000);
  const m = asked.mixer;
  assert.equal(m.fraction, 1);
  assert.ok(Math.abs(m.moment_n_m[2] - 0.02) < 1e-3, `the speeds make N = ${m.moment_n_m[2]}`);
  assert.ok(m.rpm.some((r, i) => Math.abs(r - trimmed[i]) > 10), `${m.rpm} vs trim ${trimmed}`);
  await clickControl(page, 'Fly it from trim');
  const flying = await waitFor('the mixed input', (s) => s.mixer.flying_until_s !== null, 20000);
  assert.match(flying.info, /mixer/);
  // While it flies: the commands are the mixed speeds, and the body yaws positive.
  const during = await waitFor('a yaw rate', (s) => s.r > 0.05 || s.mixer.flying_until_s === null);
  assert.ok(during.r > 0.05, `r = ${during.r} at t = ${during.t}`);
  const after = await waitFor('the input to end', (s) => s.mixer.flying_until_s === null);
  assert.match(after.info, /back at the trim speeds/);
  after.rpm_command.forEach((r, i) => assert.ok(Math.abs(r - trimmed[i]) < 1e-6, `M${i + 1}: ${r} vs ${trimmed[i]}`));
  await clickControl(page, 'Zero the request');
  await waitFor('the zeroed request', (s) => s.mixer.request_moment_n_m.every((v) => v === 0), 20000);
  assert.deepEqual(pageErrors, []);
});

test('the 3D view shows the lift split, the moment arrows and the yaw ledger', async () => {
  const section = { role: 'collapsing_header' };
  await clickControl(page, 'View', section);
  await clickControl(page, 'body axes'); // the y axis is green too: off
  await sleep(300);
  const before = await pixels('view', { green: true });
  await clickControl(page, 'lift and sideways parts');
  await sleep(500);
  const lift = await pixels('view', { green: true });
  console.log('green pixels in the 3D view', { before, lift });
  assert.ok(lift > before + 100, `lift arrows: ${lift} green pixels, ${before} before`);
  await clickControl(page, 'moment parts at the centre');
  await findControl(page, 'moment m/(N m)');
  await clickControl(page, 'yaw ledger');
  await sleep(300);
  fs.mkdirSync(out, { recursive: true });
  await page.screenshot({ path: path.join(out, `teach-3d-layers-${BACKEND}.png`) });
  // The ledger is the core's: its parts add to the yaw moment, and the
  // V-tail's rear pair is the tilted group.
  const s = await state();
  const l = s.yaw_ledger;
  assert.deepEqual(l.tilted, [false, true, false, true]);
  const sum = l.tilted_sum.sum_n_m + l.upright_sum.sum_n_m + l.other_n_m;
  assert.ok(Math.abs(sum - l.total_n_m) <= 1e-12 * Math.max(1e-3, Math.abs(l.total_n_m)), `${sum} vs ${l.total_n_m}`);
  assert.ok(Math.abs(l.total_n_m - s.moment_parts.yaw.total) <= 1e-15, 'the ledger total is the yaw moment');
  for (const name of ['lift and sideways parts', 'moment parts at the centre', 'yaw ledger', 'body axes']) {
    await clickControl(page, name);
  }
  await clickControl(page, 'View', section);
  assert.deepEqual(pageErrors, []);
});

test('input sequences: added, typed into, drawn, flown from trim, shared and removed', async () => {
  const name = 'Input sequences';
  await clickControl(page, name);
  await page.evaluate(() => window.tiltlab.setConfig({ preset: 'vtail', trim: true, reset: true, paused: false, time_scale: 1 }));
  const trimmed = (await state()).rpm_command;
  // Motor 3's plot colour (plots.rs PLOT_COLOURS[2]) before anything is drawn.
  const green = [110, 200, 110];
  const before = await sidePanelPixels(green);
  await clickControl(page, 'Add doublet');
  await waitFor('a doublet', (s) => s.sequences.count === 1, 20000);
  await clickControl(page, 'Add chirp');
  const two = await waitFor('a chirp', (s) => s.sequences.count === 2, 20000);
  assert.equal(two.sequences.tables.doublets[0].axis, 'roll');
  assert.equal(two.sequences.tables.chirps[0].axis, 'pitch');
  // The doublet on yaw (its channel box), then its amplitude typed in.
  await clickControl(page, 'on', { role: 'combo_box' });
  await clickControl(page, 'yaw', { role: 'selectable' });
  await waitFor('the yaw doublet', (s) => s.sequences.tables.doublets[0].axis === 'yaw', 20000);
  const field = await findControl(page, 'amplitude', { role: 'drag_value' });
  await page.mouse.click((field.rect[0] + field.rect[2]) / 2, (field.rect[1] + field.rect[3]) / 2);
  await sleep(200);
  await page.keyboard.press('Control+A');
  await page.keyboard.type('0.02');
  await page.keyboard.press('Enter');
  await waitFor('the typed amplitude', (s) => s.sequences.tables.doublets[0].amplitude_n_m === 0.02, 20000);
  // Drawn: each motor's speed change in its colour (the plot scrolled into view by its legend).
  for (let i = 0; i < 30; i++) {
    const m3 = await findControl(page, 'M3', { role: 'checkbox' });
    const y = (m3.rect[1] + m3.rect[3]) / 2;
    if (y > 150 && y < 700) break;
    await page.mouse.move(100, 400);
    await page.mouse.wheel(0, Math.max(-300, Math.min(300, y - 500)));
    await sleep(200);
  }
  await sleep(300);
  const drawn = await sidePanelPixels(green);
  console.log('motor-3-coloured pixels in the side panel', { before, drawn });
  assert.ok(drawn > before + 40, `motor 3's line: ${drawn} pixels of its colour, ${before} before`);
  fs.mkdirSync(out, { recursive: true });
  await page.screenshot({ path: path.join(out, `sequences-${BACKEND}.png`) });
  // A share link carries the list; opened again it comes back.
  const link = await page.evaluate(() => window.tiltlab.shareLink());
  const tables = (await state()).sequences.tables;
  // Flown from trim: the yaw doublet turns the body positive first.
  await clickControl(page, 'Fly sequences from trim');
  const flying = await waitFor('the sequences to fly', (s) => s.sequences.playing_s !== null, 20000);
  assert.match(flying.info, /sequences/);
  assert.equal(flying.sequences.playing_until_s, 4.5);
  const turning = await waitFor('a yaw rate', (s) => s.r > 0.05 || s.sequences.playing_s === null);
  assert.ok(turning.r > 0.05, `r = ${turning.r} at t = ${turning.t}`);
  const ended = await waitFor('the sequences to end', (s) => s.sequences.playing_s === null);
  assert.match(ended.info, /ended/);
  ended.rpm_command.forEach((r, i) => assert.ok(Math.abs(r - trimmed[i]) < 1e-6, `M${i + 1}: ${r} vs ${trimmed[i]}`));
  await clickControl(page, 'Remove');
  await waitFor('one left', (s) => s.sequences.count === 1 && s.sequences.tables.chirps.length === 1, 20000);
  await clickControl(page, 'Clear the list');
  await waitFor('an empty list', (s) => s.sequences.count === 0, 20000);
  // Pasted into the address bar, as a user opens a link.
  await page.evaluate((l) => { window.location.hash = l.split('#')[1]; }, link);
  const back = await waitFor('the shared list', (s) => s.sequences.count === 2, 20000);
  assert.deepEqual(back.sequences.tables, tables);
  // A hostile one is refused by name and the list stays.
  const bad = link.replace('%22axis%22%3A%22yaw%22', '%22axis%22%3A%22sideways%22');
  assert.notEqual(bad, link);
  await page.evaluate((l) => { window.location.hash = l.split('#')[1]; }, bad);
  const s = await waitFor('the refusal', (s) => /view\.sequences\.doublets\[0\]\.axis/.test(s.notice || ''), 20000);
  assert.equal(s.sequences.count, 2);
  // Kept with the session: a reload brings the list back.
  await sleep(2500); // the session is saved every 2 s
  await page.reload();
  await page.waitForFunction(() => window.tiltlab && window.tiltlab.firstFrameMs !== null, null, { timeout: 60000 });
  const reloaded = await waitFor('the list after a reload', (s) => s.sequences.count === 2, 20000);
  assert.deepEqual(reloaded.sequences.tables, tables);
  await page.evaluate(() => window.tiltlab.setConfig({ sequences: {} }));
  assert.deepEqual(pageErrors, []);
});
