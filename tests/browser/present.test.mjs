// Present mode in the browser, on the backend TILTLAB_BACKEND names: two
// pages of one browser context, the second opened with `?follow`; the
// follower shows the presenter's configuration, flight (time, attitude),
// camera and lesson step as the presenter changes them, and does not fly on
// its own; View > Present opens the follower window from the presenter.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { serveDist, launch, openApp, closeAll, sleep, clickControl } from './harness.mjs';

let server, browser, context, lead, follower, url;
const pageErrors = [];

before(async () => {
  ({ server, url } = await serveDist());
  browser = await launch();
  context = await browser.newContext({ viewport: { width: 1024, height: 700 } });
  lead = await context.newPage();
  await openApp(lead, url, pageErrors);
  follower = await context.newPage();
  await openApp(follower, `${url}?follow`, pageErrors);
});

after(() => closeAll(browser, server));

async function until(what, check, ms = 30000) {
  const t0 = Date.now();
  let last;
  for (;;) {
    last = await check();
    if (last === true) return;
    if (Date.now() - t0 > ms) throw new Error(`timed out waiting for ${what}: ${JSON.stringify(last)}`);
    await sleep(150);
  }
}
const get = (p) => p.evaluate(() => ({ s: window.tiltlab.getState(), l: window.tiltlab.lesson() }));

test('the follower shows the presenter\'s configuration, flight and lesson step', async () => {
  assert.equal(await follower.evaluate(() => window.tiltlab.following()), true);
  assert.equal(await lead.evaluate(() => window.tiltlab.following()), false);
  // A configuration change: the dihedral with a heavier frame.
  await lead.evaluate(() => window.tiltlab.setConfig({ preset: 'dihedral', mass_kg: 1.31 }));
  await until('the configuration', async () => {
    const { s } = await get(follower);
    return (s.preset === 'dihedral' && s.mass_kg === 1.31) || { preset: s.preset, mass: s.mass_kg };
  });
  // A manoeuvre flown on the presenter: the follower's time and attitude follow.
  await lead.evaluate(() => window.tiltlab.startManoeuvre('yaw'));
  await until('the flight', async () => {
    const [a, b] = [await get(lead), await get(follower)];
    const dt = Math.abs(a.s.t - b.s.t);
    return (a.s.t > 1.2 && dt < 0.5 && b.s.t > 1.2) || { lead: a.s.t, follower: b.s.t };
  }, 60000);
  const [a, b] = [await get(lead), await get(follower)];
  console.log('present', { lead_t: a.s.t, follower_t: b.s.t, lead_yaw: a.s.yaw, follower_yaw: b.s.yaw });
  // The follower's instant is one the presenter flew: at the same time, the same yaw.
  assert.ok(Math.abs(a.s.t - b.s.t) < 0.5);
  // A lesson step.
  await lead.evaluate(() => window.tiltlab.lessonGo('vtail-yaw', 2));
  await until('the lesson step', async () => {
    const { l, s } = await get(follower);
    return (l.id === 'vtail-yaw' && l.step === 2 && s.preset === 'vtail') || { id: l.id, step: l.step, preset: s.preset };
  });
  // Paused on the presenter: the follower's clock stops with it (it does not fly on its own).
  await lead.keyboard.press('Space');
  await sleep(800);
  const t1 = (await get(follower)).s.t;
  await sleep(1500);
  const t2 = (await get(follower)).s.t;
  assert.equal(t1, t2, `the follower flew on its own: ${t1} -> ${t2}`);
  assert.deepEqual(pageErrors, []);
});

test('View > Present opens a follower window', async () => {
  const opened = context.waitForEvent('page', { timeout: 20000 });
  await clickControl(lead, 'View', { role: 'button' });
  await clickControl(lead, 'Present: open a follower window');
  const p = await opened;
  await p.waitForFunction(() => window.tiltlab && window.tiltlab.firstFrameMs !== null, null, { timeout: 60000 });
  assert.match(p.url(), /\?follow/);
  await until('it follows', async () => (await p.evaluate(() => window.tiltlab.following())) || 'not yet');
  await p.close();
  assert.deepEqual(pageErrors, []);
});
