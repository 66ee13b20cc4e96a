// The layout at the sizes a lecturer and a student meet: 1024x768,
// 1280x800, 1920x1080, and 1280x800 at 150 % browser zoom (a CSS viewport
// of 853x533 at 1.5 device pixels per CSS pixel, in a browser started at
// that scale), then the app's own UI
// scale at 150 %. At each, with the welcome up and with sections opened:
// the 3D view keeps at least half the width, the side panel does not grow
// as sections open, the plots sit below the view without overlapping it.
// Screenshots go to target/test-images/layout-*.png (looked at by a person
// when the layout changes).
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { out, BACKEND, serveDist, launch, openApp, closeAll, sleep, clickControl } from './harness.mjs';

let server, browser, zoomed, url;

before(async () => {
  ({ server, url } = await serveDist());
  browser = await launch();
  zoomed = await launch(['--force-device-scale-factor=1.5', '--window-size=853,533']);
});

after(async () => {
  await zoomed?.close();
  await closeAll(browser, server);
});

const SIZES = [
  { name: '1024x768', width: 1024, height: 768, scale: 1 },
  { name: '1280x800', width: 1280, height: 800, scale: 1 },
  { name: '1920x1080', width: 1920, height: 1080, scale: 1 },
  { name: '1280x800-zoom150', width: 853, height: 533, scale: 1.5 },
];

const width = (r) => r[2] - r[0];
// The overlap of two rects, less a 2 px band where panels meet (the separator line).
const overlap = (a, b) => {
  const w = Math.min(a[2], b[2]) - Math.max(a[0], b[0]);
  const h = Math.min(a[3], b[3]) - Math.max(a[1], b[1]);
  return w > 2 && h > 2 ? w * h : 0;
};

function check(l, what) {
  const w = width(l.window);
  assert.ok(width(l.view) >= 0.5 * w - 1, `${what}: the 3D view is ${width(l.view)} of ${w} CSS px`);
  assert.ok(width(l.side_panel) <= 0.45 * w + 2, `${what}: the side panel is ${width(l.side_panel)} of ${w}`);
  assert.equal(overlap(l.view, l.side_panel), 0, `${what}: the view and the side panel overlap`);
  assert.equal(overlap(l.view, l.plots), 0, `${what}: the view and the plots overlap`);
  assert.ok(l.plots[3] - l.plots[1] > 150, `${what}: the plots are ${l.plots[3] - l.plots[1]} px high: ${JSON.stringify(l)}`);
}

for (const size of SIZES) {
  test(`layout at ${size.name} (${BACKEND})`, async () => {
    const b = size.scale === 1 ? browser : zoomed;
    // The zoomed browser's window is the viewport (no emulation: its own scale).
    const context = await b.newContext(size.scale === 1 ? { viewport: { width: size.width, height: size.height } } : { viewport: null });
    const page = await context.newPage();
    const errors = [];
    await openApp(page, url, errors, { keepWelcome: true });
    await sleep(300);
    let l = await page.evaluate(() => window.tiltlab.layout());
    assert.equal(l.help_open, true);
    const dpr = await page.evaluate(() => window.devicePixelRatio);
    assert.equal(dpr, size.scale, 'the display scale');
    // egui's points are CSS pixels at UI scale 100 %.
    const inner = await page.evaluate(() => window.innerWidth);
    assert.ok(Math.abs(width(l.window) - inner) < 2, `egui sees ${width(l.window)} of ${inner} CSS px`);
    check(l, `${size.name}, welcome up`);
    fs.mkdirSync(out, { recursive: true });
    await page.screenshot({ path: path.join(out, `layout-${size.name}-${BACKEND}.png`) });
    await clickControl(page, 'Start exploring');
    const before = width((await page.evaluate(() => window.tiltlab.layout())).side_panel);
    for (const section of ['Manoeuvres (paper, from trim)', 'Motor speeds', 'Vehicle', 'Control effectiveness', 'Compare configurations']) {
      await clickControl(page, section);
      await sleep(100);
    }
    await sleep(300);
    l = await page.evaluate(() => window.tiltlab.layout());
    check(l, `${size.name}, sections open`);
    assert.ok(Math.abs(width(l.side_panel) - before) <= 1, `${size.name}: the side panel grew from ${before} to ${width(l.side_panel)} as sections opened`);
    await page.screenshot({ path: path.join(out, `layout-${size.name}-open-${BACKEND}.png`) });
    assert.deepEqual(errors, []);
    await context.close();
  });
}

test(`the View menu's UI scale at 150 % keeps the layout (${BACKEND})`, async () => {
  const context = await browser.newContext({ viewport: { width: 1280, height: 800 } });
  const page = await context.newPage();
  const errors = [];
  await openApp(page, url, errors);
  await clickControl(page, 'View');
  await clickControl(page, '150 %');
  await page.keyboard.press('Escape');
  await page.mouse.click(900, 300);
  await sleep(300);
  const l = await page.evaluate(() => window.tiltlab.layout());
  assert.ok(Math.abs(l.ui_scale - 1.5) < 1e-6, `ui scale ${l.ui_scale}`);
  check(l, 'UI scale 150 %');
  await page.screenshot({ path: path.join(out, `layout-uiscale150-${BACKEND}.png`) });
  // Kept with the session: a reload comes back at 150 %.
  await sleep(2500);
  await page.reload();
  await page.waitForFunction(() => window.tiltlab && window.tiltlab.firstFrameMs !== null, null, { timeout: 60000 });
  await sleep(300);
  const again = await page.evaluate(() => window.tiltlab.layout());
  assert.ok(Math.abs(again.ui_scale - 1.5) < 1e-6, `after a reload: ui scale ${again.ui_scale}`);
  assert.deepEqual(errors, []);
  await context.close();
});

// A UI scale of 200 % halves the window in points, which clamps the side
// panel; back at 100 % the panel is as wide as the user had it, not as
// narrow as the clamp left it (which would clip its rows).
test(`the side panel's width comes back after a large UI scale (${BACKEND})`, async () => {
  const context = await browser.newContext({ viewport: { width: 960, height: 640 } });
  const page = await context.newPage();
  const errors = [];
  await openApp(page, url, errors);
  const before = width((await page.evaluate(() => window.tiltlab.layout())).side_panel);
  assert.ok(before > 280, `the side panel starts ${before} CSS px wide`);
  // The new scale's first frames lay out fonts afresh (slow in software
  // rendering): wait for the layout to report it.
  const scaled = async (z) => {
    let l;
    for (let i = 0; i < 100; i++) {
      l = await page.evaluate(() => window.tiltlab.layout());
      if (Math.abs(l.ui_scale - z) < 1e-6) break;
      await sleep(100);
    }
    assert.ok(Math.abs(l.ui_scale - z) < 1e-6, `ui scale ${l.ui_scale}, not ${z}`);
    await sleep(300);
    return page.evaluate(() => window.tiltlab.layout());
  };
  await clickControl(page, 'View');
  await clickControl(page, '200 %');
  const big = await scaled(2);
  check(big, 'UI scale 200 %');
  await clickControl(page, 'Reset to 100 %');
  await page.keyboard.press('Escape');
  const l = await scaled(1);
  assert.ok(Math.abs(width(l.side_panel) - before) <= 1, `the side panel is ${width(l.side_panel)} CSS px wide after 200 % and back, was ${before}`);
  assert.deepEqual(errors, []);
  await context.close();
});
