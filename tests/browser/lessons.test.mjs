// The guided lessons in the browser, on the backend TILTLAB_BACKEND names: a
// lesson link (#lesson=vtail-yaw&step=2) opens the step; the student answers
// by clicking a choice, presses "Run it", and the reveal's numbers are the
// native CLI's (`tiltlab paper --json`, relative 1e-9); Next moves on, the URL
// follows, a reload comes back to the same step; the Lessons list starts a
// lesson; a lesson file opened through the browser's file chooser plays; bad
// links and lessonGo calls are refused by name.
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
  page = await context.newPage();
  await openApp(page, `${url}#lesson=vtail-yaw&step=2`, pageErrors, { keepWelcome: true });
});

after(() => closeAll(browser, server));
const lesson = () => page.evaluate(() => window.tiltlab.lesson());

async function until(what, check, ms = 60000) {
  const t0 = Date.now();
  for (;;) {
    const l = await lesson();
    if (check(l)) return l;
    if (Date.now() - t0 > ms) throw new Error(`timed out waiting for ${what}: ${JSON.stringify(l)}`);
    await sleep(100);
  }
}

test('a lesson link opens its step; answer, run, and the reveal holds the CLI\'s figures', async () => {
  let l = await until('the link opens the lesson', (l) => l.id === 'vtail-yaw');
  assert.equal(l.step, 2);
  // As many steps as the lesson file has.
  const file = fs.readFileSync(path.join(root, 'assets/lessons/vtail-yaw.toml'), 'utf8');
  assert.equal(l.steps, file.split('\n').filter((line) => line.trim() === '[[step]]').length);
  assert.equal(l.phase, 'ready');
  assert.ok(l.lessons.length >= 6, JSON.stringify(l.lessons));
  // The step set the V-tail with the plain quad beside it, and the welcome is closed.
  const s = await page.evaluate(() => window.tiltlab.getState());
  assert.equal(s.preset, 'vtail');
  assert.deepEqual(s.ghosts.map((g) => g.label), ['Normal']);
  assert.equal((await page.evaluate(() => window.tiltlab.layout())).help_open, false);
  // "Run it" waits for an answer.
  assert.equal((await findControl(page, 'Run it')).enabled, false);
  await clickControl(page, 'About five times as fast');
  l = await until('the answer is kept', (l) => l.answered['2'] === 2);
  await until('Run it is enabled', async () => true);
  assert.equal((await findControl(page, 'Run it')).enabled, true);
  await clickControl(page, 'Run it');
  l = await until('the reveal', (l) => l.phase === 'revealed', 120000);
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'tiltlab-paper-'));
  const native = JSON.parse(execFileSync(path.join(cargoTarget, 'debug/tiltlab'), ['paper', '--json', '--out', dir]).toString());
  const rel = (a, b) => Math.abs(a - b) / Math.abs(b);
  const want = native.peak_rate_rad_s['vtail-yaw'];
  assert.ok(rel(l.values.peak_rate_rad_s, want) < 1e-9, `${l.values.peak_rate_rad_s} vs ${want}`);
  assert.ok(rel(l.values['preset_peak_rad_s:normal'], native.peak_rate_rad_s['normal-yaw']) < 1e-9);
  assert.ok(rel(l.values['ratio_to_preset:normal'], native.yaw_rate_ratio_vtail_normal) < 1e-9);
  fs.mkdirSync(path.join(root, 'target/test-images'), { recursive: true });
  await page.screenshot({ path: path.join(root, 'target/test-images/lesson-reveal.png') });
  // Next: the URL follows, and a reload comes back to that step.
  await clickControl(page, 'Next');
  l = await until('step 3', (l) => l.step === 3);
  for (let i = 0; i < 50 && await page.evaluate(() => window.location.hash) !== '#lesson=vtail-yaw&step=3'; i++) await sleep(100);
  assert.equal(await page.evaluate(() => window.location.hash), '#lesson=vtail-yaw&step=3', 'the address follows the lesson');
  await sleep(2500); // the session is saved every 2 s
  await page.reload();
  await page.waitForFunction(() => window.tiltlab && window.tiltlab.firstFrameMs !== null, null, { timeout: 60000 });
  l = await until('the same step after a reload', (l) => l.id === 'vtail-yaw' && l.step === 3);
  assert.equal(l.answered['2'], 2, 'the answer is kept with the session');
  assert.deepEqual(pageErrors, []);
});

// Opens the Lessons list and presses the lesson's button ("Start",
// "Continue" or "Again", by where the student is in it).
async function startLesson(title) {
  await clickControl(page, 'Lessons', { role: 'button' });
  let button;
  for (let k = 0; k < 100 && !button; k++) {
    await sleep(100);
    button = (await page.evaluate(() => window.tiltlab.controls())).controls
      .find((c) => c.role === 'button' && /^(Start|Continue|Again): /.test(c.label || '') && c.label.endsWith(`: ${title}`));
  }
  assert.ok(button, `no Start button for ${title}`);
  await clickControl(page, button.label);
}

test('every Start button of the Lessons list starts its lesson; Back goes back', async () => {
  const { lessons, titles } = await lesson();
  for (let i = 0; i < lessons.length; i++) {
    await startLesson(titles[i]);
    await until(`${lessons[i]} opens`, (l) => l.id === lessons[i]);
  }
  // Back: from step 2 to step 1.
  await page.evaluate(() => window.tiltlab.lessonGo('dihedral', 2));
  await clickControl(page, 'Back');
  await until('back to step 1', (l) => l.id === 'dihedral' && l.step === 1);
  assert.deepEqual(pageErrors, []);
});

test('the Lessons list starts a lesson, and Finish ends it', async () => {
  await startLesson('The cost of tilt: lift and hover power');
  let l = await until('the lesson opens', (l) => l.id === 'cost-of-tilt' && l.step === 1);
  // A prediction without a flight: answer, then "Show me".
  await clickControl(page, 'About 12 %');
  await until('answered', (l) => l.answered['1'] === 1);
  await clickControl(page, 'Show me');
  l = await until('revealed', (l) => l.phase === 'revealed');
  assert.ok(l.values.extra_power_pct > 10 && l.values.extra_power_pct < 14, JSON.stringify(l.values));
  await clickControl(page, 'Next');
  await until('step 2', (l) => l.step === 2);
  await clickControl(page, 'Finish');
  l = await until('closed', (l) => l.id === null);
  assert.deepEqual(pageErrors, []);
});

test('a lesson file opened through the file chooser plays; bad links and calls are refused by name', async () => {
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'tiltlab-lesson-'));
  const file = path.join(dir, 'mine.toml');
  const text = fs.readFileSync(path.join(root, 'assets/lessons/dihedral.toml'), 'utf8')
    .replace('id = "dihedral"', 'id = "my-dihedral"').replace('title = "The dihedral: every motor tilted in"', 'title = "My dihedral"');
  fs.writeFileSync(file, text);
  await page.evaluate(() => window.tiltlab.showHelp(false));
  const chosen = new Promise((resolve) => page.once('filechooser', (fc) => fc.setFiles(file).then(() => resolve(true), () => resolve(false))));
  await clickControl(page, 'Share and keep');
  await clickControl(page, 'Open a file…');
  assert.ok(await Promise.race([chosen, sleep(10000).then(() => false)]), 'no file chooser');
  const l = await until('the opened lesson', (l) => l.id === 'my-dihedral' && l.step === 1);
  assert.ok(l.lessons.includes('my-dihedral'));
  // lessonGo refuses what does not exist, naming it; nothing changes.
  const err = (f) => page.evaluate(f).then(() => null, (e) => String(e.message || e));
  assert.match(await err(() => window.tiltlab.lessonGo('nope', 1)), /lesson.*nope/);
  assert.match(await err(() => window.tiltlab.lessonGo('dihedral', 99)), /lesson step/);
  assert.equal((await lesson()).id, 'my-dihedral');
  // A hostile fragment: refused with a notice naming the link's part.
  await page.evaluate(() => { window.location.hash = '#lesson=%3Cscript%3E&step=1'; });
  await sleep(500);
  const s = await page.evaluate(() => window.tiltlab.getState());
  assert.match(s.notice || '', /lesson link/);
  await page.evaluate(() => window.tiltlab.lessonGo('dihedral', 2));
  assert.equal((await lesson()).step, 2);
  assert.deepEqual(pageErrors, []);
});

// A lesson file's steps as the buttons need them: whether the step has an
// action, and its prediction's choices and the model's answer.
function stepsOf(id) {
  const text = fs.readFileSync(path.join(root, `assets/lessons/${id}.toml`), 'utf8');
  return text.split(/^\[\[step\]\]\s*$/m).slice(1).map((p) => {
    const m = p.match(/^\[step\.predict\][\s\S]*?choices\s*=\s*\[([\s\S]*?)\]\s*\nanswer\s*=\s*(\d+)/m);
    return {
      action: /^action\s*=/m.test(p),
      choices: m ? [...m[1].matchAll(/"((?:[^"\\]|\\.)*)"/g)].map((c) => c[1]) : null,
      answer: m ? Number(m[2]) : null,
    };
  });
}

test('every shipped lesson plays to its end by its buttons', { timeout: 15 * 60 * 1000 }, async () => {
  const { lessons } = await lesson();
  // The shipped ones (a lesson opened from a file earlier in this page is not).
  const shipped = fs.readdirSync(path.join(root, 'assets/lessons')).filter((f) => f.endsWith('.toml')).map((f) => f.slice(0, -5));
  assert.ok(shipped.length >= 6, JSON.stringify(shipped));
  for (const id of shipped) {
    assert.ok(lessons.includes(id), `${id} is not in the app's list: ${JSON.stringify(lessons)}`);
    const steps = stepsOf(id);
    await page.evaluate((id) => window.tiltlab.lessonGo(id, 1), id);
    await until(`${id} opens`, (l) => l.id === id && l.step === 1 && l.steps === steps.length);
    for (let s = 0; s < steps.length; s++) {
      const st = steps[s];
      await until(`${id} step ${s + 1}`, (l) => l.step === s + 1);
      if (st.choices) {
        await clickControl(page, st.choices[st.answer], { role: 'radio' });
        await until(`${id} step ${s + 1} answered`, (l) => l.answered[String(s + 1)] === st.answer);
      }
      if (st.action || st.choices) {
        await clickControl(page, st.action ? 'Run it' : 'Show me');
        const l = await until(`${id} step ${s + 1} revealed`, (l) => l.phase === 'revealed', 120000);
        for (const [k, v] of Object.entries(l.values)) assert.ok(Number.isFinite(v), `${id} step ${s + 1}: {${k}} = ${v}`);
      }
      await clickControl(page, s + 1 < steps.length ? 'Next' : 'Finish');
    }
    await until(`${id} finished`, (l) => l.id === null);
  }
  assert.deepEqual(pageErrors, []);
});
