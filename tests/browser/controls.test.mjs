// Presses every control of the web app in headless Chromium with real mouse
// and keyboard input, on the backend TILTLAB_BACKEND names (webgl2 or webgpu),
// so that a control whose action panics in the browser fails this test.
//
// The controls come from window.tiltlab.controls() (egui's AccessKit tree of
// the last frame: role, label, section path, rect in CSS pixels, state). The
// walker re-reads them after every press (sections open, presets change the
// layout), presses the first one not pressed yet (known by role, section
// path, row label, label and order), scrolling the side panel with the mouse
// wheel when it lies outside the viewport, and after each press checks that
// the app has not panicked, the page threw nothing, and frames keep coming.
// Collapsing sections are clicked (and clicked again if that closed them), so
// every nested section ends up open and its controls are pressed too.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { root, out, BACKEND, EXPECTED_BACKEND, serveDist, launch, openApp, closeAll, sleep } from './harness.mjs';

// Hard bounds: a walk that does not end is a failure, not a hang. The time
// bound is a hang guard, not a speed target: software rendering draws 3 to 8
// frames a second here, each press waits for frames, and the walk's time is
// printed (walk_s) and recorded in the README. (At 14 minutes it failed a
// complete walk: 364 presses in 865 s, on a day this VM ran the app at 3
// frames a second.)
const MAX_PRESSES = 800;
const WALK_BUDGET_MS = 20 * 60 * 1000;
// TILTLAB_WALK_VERBOSE=1 prints each press.
const verbose = !!process.env.TILTLAB_WALK_VERBOSE;
// Controls not pressed on purpose, by role + label; each with its reason.
// (None are expected: nothing in the app leaves the page or opens an OS dialog.)
const SKIP = [
  { role: 'link', reason: 'a hyperlink leaves the page' },
  // The result card appears when a manoeuvre ends and goes when one of its
  // buttons is pressed, taking the others with it.
  ...['Fly it again', 'Keep flying', 'Close window'].map((label) => ({
    role: 'button', label, reason: 'closes its window (the manoeuvre result card, the validation replay) and the window\'s other controls with it; first_use.test.mjs clicks each',
  })),
  // It appears only when open-loop flight has tumbled or flown off, which the
  // walk may or may not bring about.
  { role: 'button', label: 'Back to trim', reason: 'on the runaway card, shown only after a tumble; first_use.test.mjs clicks it' },
  // The lesson list closes when a lesson starts, taking the other Start
  // buttons with it; Back leaves the step that showed it.
  { role: 'button', prefix: 'Start: ', reason: 'starts its lesson and closes the list with the other Start buttons; lessons.test.mjs clicks every one' },
  { role: 'button', label: 'Back', reason: 'goes to the step before, where it is not shown on the first; lessons.test.mjs clicks it' },
];

// Smaller than the app tests' 1280 x 800: SwiftShader draws about twice as
// many frames a second, and the walk is bound by frames (each press waits
// for the frames that handle its input). The side panel then scrolls more.
const viewport = { w: 960, h: 640 };

let server, browser, context, page, url;
const pageErrors = [];
const downloads = [];
const choosers = [];
const popups = [];

before(async () => {
  ({ server, url } = await serveDist());
  browser = await launch();
  context = await browser.newContext({ viewport: { width: viewport.w, height: viewport.h }, acceptDownloads: true });
  await context.grantPermissions(['clipboard-read', 'clipboard-write'], { origin: url.replace(/\/$/, '') });
  page = await context.newPage();
  page.on('download', (d) => { downloads.push(d.suggestedFilename()); });
  page.on('dialog', (d) => d.dismiss().catch(() => {}));
  // View > Present opens a follower window: noted and closed (present.test.mjs
  // checks that it follows; a second page would halve the frame rate here).
  page.on('popup', (p) => { popups.push(p.url()); p.close().catch(() => {}); });
  // "Open a file…" opens the browser's file chooser: hand it the example
  // flight log, which the app then reads as a dropped one.
  page.on('filechooser', (fc) => {
    choosers.push(fc.isMultiple() ? 'multiple' : 'single');
    fc.setFiles(path.join(root, 'assets/validation/log_mismatch.csv')).catch((e) => console.log('filechooser', e.message));
  });
  await openApp(page, url, pageErrors);
});

after(() => closeAll(browser, server));
const keyOf = (c) => `${c.role}|${c.path.join(' / ')}|${c.context}|${c.label}|${c.index}`;
const describe = (c) => `${c.role} "${c.label || c.context || '(unlabelled)'}"${c.path.length ? ` in ${c.path.join(' > ')}` : ''}${c.index ? ` #${c.index + 1}` : ''}`;
const centre = (c) => [(c.rect[0] + c.rect[2]) / 2, (c.rect[1] + c.rect[3]) / 2];

// One round trip: the app's panic message (or the page's error text), the
// frames drawn so far, and (when asked) the controls of the last frame.
async function probe(withControls) {
  return page.evaluate((wc) => {
    const status = document.getElementById('tiltlab_status');
    const t = window.tiltlab;
    const crash = !t ? 'no window.tiltlab' : t.panicked() || (status && status.className === 'error' ? status.textContent : null);
    if (crash) return { crash };
    t.requestRepaint();
    const r = wc ? t.controls() : null;
    return { crash: null, frames: t.frameStats().frames_drawn, trees: r ? r.trees : null, controls: r ? r.controls : null };
  }, withControls);
}

// Waits until `n` more frames have been drawn (asking for them), or throws:
// the app panicked, or frames stopped coming.
async function frames(n, what) {
  const t0 = Date.now();
  const first = await probe(false);
  if (first.crash) throw new Error(`${what}: the app panicked: ${first.crash}`);
  for (;;) {
    await sleep(20);
    const p = await probe(false);
    if (p.crash) throw new Error(`${what}: the app panicked: ${p.crash}`);
    if (p.frames >= first.frames + n) return;
    if (Date.now() - t0 > 10000) throw new Error(`${what}: frames stopped (${first.frames} -> ${p.frames} in 10 s)`);
  }
}

// The controls of a frame drawn after this call (so after the last input):
// also the check that frames keep coming and the app has not panicked. Waits
// on the cheap frame counter and reads the list once (building it costs).
async function controls(what = 'reading the controls') {
  await frames(1, what);
  const p = await probe(true);
  if (p.crash) throw new Error(`${what}: the app panicked: ${p.crash}`);
  return p.controls;
}

// The top of the side panel (below the menu bar), CSS px: read at the start.
let panelTop = 0;
const visible = (c) => {
  if (!c.rect) return false;
  const [x, y] = centre(c);
  // Clear of the bottom edge, where the side panel's sideways scroll bar lies
  // over the last row (a press there would drag the bar, not the control),
  // and, for a control of a section, of the menu bar the panel scrolls under.
  const top = c.path.length ? panelTop + 6 : 6;
  return x > 2 && x < viewport.w - 2 && y > top && y < viewport.h - 18;
};

// Scrolls (mouse wheel over the control's column) until the control's centre
// is in the viewport; returns the control as it now is, or null when gone.
// A control that three wheel turns in a row leave where it was lies where the
// wheel does not reach (a window's hidden part, the far side of a clipped
// row): given up at once, as after the 25 turns this used to take (a minute
// each on software rendering; the outcome, "vanished", is the same).
// egui smooths a wheel turn over a few frames (by time, so over more of them
// when frames come fast), so after a turn the control is returned only once
// it stays put from one frame to the next: a press on a panel still
// scrolling lands beside the control it aimed at.
async function reveal(c, find) {
  let stuck = 0;
  let scrolled = false;
  for (let i = 0; i < 25 && stuck < 3; i++) {
    if (visible(c)) {
      if (!scrolled) return c;
      c = await settle(c, find, `scrolling to ${describe(c)}`);
      if (!c) return null;
      scrolled = false;
      if (visible(c)) return c;
      continue;
    }
    const [x, y] = centre(c);
    const dy = Math.max(-600, Math.min(600, y - viewport.h / 2));
    await page.mouse.move(Math.max(5, Math.min(viewport.w - 5, x)), viewport.h / 2);
    await page.mouse.wheel(0, dy);
    scrolled = true;
    await frames(2, `scrolling to ${describe(c)}`);
    const was = c.rect;
    c = find(await controls(`scrolling to ${describe(c)}`));
    if (!c) return null;
    stuck = c.rect && was && sameRect(c.rect, was) ? stuck + 1 : 0;
  }
  return visible(c) ? c : null;
}

const sameRect = (a, b) => !!a && !!b && a.every((v, k) => Math.abs(v - b[k]) < 0.5);

// The control once its rect is the same in two frames running (at most 10
// frames), or null when it went.
async function settle(c, find, what) {
  for (let i = 0; i < 10; i++) {
    const now = find(await controls(what));
    if (!now) return null;
    if (sameRect(now.rect, c.rect)) return now;
    c = now;
  }
  return c;
}

// Real mouse input. A click's press and release may land in one frame (egui
// tells a click from its events, as from a fast person); a drag's press and
// moves come in one frame and its release in the next, so that egui sees the
// pointer held down and moved. The caller's next controls() read waits for
// the frame that handles the release.
async function click(c) {
  const [x, y] = centre(c);
  await page.mouse.move(x, y);
  await page.mouse.down();
  await page.mouse.up();
}

async function drag(c, dx, dy, what) {
  const [x, y] = centre(c);
  await page.mouse.move(x, y);
  await page.mouse.down();
  await page.mouse.move(x + dx / 2, y + dy / 2);
  await page.mouse.move(x + dx, y + dy);
  await frames(1, what);
  await page.mouse.up();
}

test(`every control can be pressed without a crash (${BACKEND})`, { timeout: WALK_BUDGET_MS + 60000 }, async () => {
  const s = await page.evaluate(() => window.tiltlab.getState());
  assert.equal(s.backend, EXPECTED_BACKEND, `TILTLAB_BACKEND=${BACKEND}`);
  const started = Date.now();
  panelTop = (await page.evaluate(() => window.tiltlab.layout())).side_panel[1];
  // The first call switches the AccessKit tree on.
  await page.evaluate(() => window.tiltlab.controls());
  await frames(2, 'switching the control tree on');

  const found = new Map(); // key -> control as first seen
  const pressed = new Map(); // key -> { how, effect }
  const skipped = new Map(); // key -> reason
  const pressedDisabled = [];
  const noEffect = [];
  const refused = [];
  let presses = 0;
  let list = await controls();
  const note = (l) => { for (const c of l) if (!found.has(keyOf(c))) found.set(keyOf(c), c); };
  note(list);

  // Presses one control; returns what was done, whether it had the effect
  // its input should have, and the controls of the frame after it.
  async function press(c) {
    const key = keyOf(c);
    const find = (l) => l.find((d) => keyOf(d) === key);
    const what = `pressing ${describe(c)}`;
    const seen = await reveal(c, find);
    if (!seen) return { how: 'vanished', list: await controls(what) };
    c = seen;
    const before = c;
    switch (c.role) {
      case 'slider':
      case 'drag_value': {
        // Right, then (at the top of its range) left. A drag that did
        // neither is tried once more from a settled layout: a notice that
        // came or went, or a slow frame, can move the row under the pointer
        // between the read and the press (then egui sees a click, and a drag
        // value opens for typing: Escape closes it). A widget that does not
        // take drags fails all of them.
        const w = c.rect[2] - c.rect[0];
        let list, now = c;
        for (let attempt = 0; attempt < 2 && now; attempt++) {
          if (attempt) {
            console.log(`  ${describe(c)} did not move: once more`);
            await page.keyboard.press('Escape');
            now = await settle(now, find, what);
            now = now && await reveal(now, find);
            if (!now) break;
          }
          await drag(now, Math.min(30, Math.max(10, w / 4)), 0, what);
          list = await controls(what);
          now = find(list);
          if (now && now.numeric === before.numeric) {
            // At the top of its range: the other way.
            await drag(now, -Math.min(60, Math.max(20, w / 2)), 0, what);
            list = await controls(what);
            now = find(list);
          }
          if (!now || now.numeric !== before.numeric) break;
        }
        list = list || await controls(what);
        return { how: 'dragged', effect: !now || now.numeric !== before.numeric, list };
      }
      case 'text_field': {
        // Typed into; once more from a settled layout if the text did not
        // change (as for a drag above).
        let list, now = c;
        for (let attempt = 0; attempt < 2 && now; attempt++) {
          if (attempt) {
            console.log(`  ${describe(c)} took no text: once more`);
            now = await settle(now, find, what);
            now = now && await reveal(now, find);
            if (!now) break;
          }
          await click(now);
          await frames(1, what);
          await page.keyboard.type('1');
          await page.keyboard.press('Enter');
          await frames(1, what);
          await page.keyboard.press('Tab');
          await frames(1, what);
          // Focus off the field (the flight keys must reach the app again).
          await page.keyboard.press('Escape');
          list = await controls(what);
          now = find(list);
          if (!now || now.value !== before.value) break;
        }
        list = list || await controls(what);
        return { how: 'typed', effect: !now || now.value !== before.value, list };
      }
      case 'splitter':
      case 'scroll_bar':
      case 'area': {
        const sideways = c.role === 'splitter' ? (c.rect[2] - c.rect[0] < c.rect[3] - c.rect[1]) : true;
        if (c.role === 'splitter') await drag(c, sideways ? 12 : 0, sideways ? 0 : -12, what);
        else await drag(c, 14, 10, what);
        return { how: 'dragged', effect: true, list: await controls(what) };
      }
      case 'collapsing_header': {
        await click(c);
        let list = await controls(what);
        let now = find(list);
        if (now && now.expanded === before.expanded) {
          // The layout moved under the pointer (a notice came or went): once more.
          now = await reveal(now, find);
          if (now) {
            await click(now);
            list = await controls(what);
            now = find(list);
          }
        }
        const effect = !now || now.expanded !== before.expanded;
        if (now && now.expanded === false) {
          // That closed it: open it again, so that its controls are pressed too.
          now = await reveal(now, find);
          if (now) {
            await click(now);
            list = await controls(what);
          }
        }
        return { how: 'clicked', effect, list };
      }
      case 'combo_box': {
        const shut = new Set((await controls(what)).map(keyOf));
        await click(c);
        const opened = await controls(what);
        // Its options: what opening it showed (egui's selectable labels in the popup).
        const options = opened.filter((d) => (d.role === 'option' || d.role === 'selectable') && !shut.has(keyOf(d)));
        note(opened);
        for (const o of options) {
          // Each option from a freshly opened list.
          let l = await controls(what);
          const cb = find(l);
          if (!l.some((d) => keyOf(d) === keyOf(o)) && cb) {
            await click(cb);
            l = await controls(what);
          }
          const o2 = l.find((d) => keyOf(d) === keyOf(o));
          if (o2 && visible(o2)) {
            await click(o2);
            pressed.set(keyOf(o), { how: 'chosen', effect: true });
            presses++;
          }
        }
        await page.keyboard.press('Escape');
        return { how: 'opened', effect: options.length > 0, list: await controls(what) };
      }
      default: {
        // button, selectable, checkbox, radio, option, tab, ...
        await click(c);
        const list = await controls(what);
        const now = find(list);
        const toggles = c.role === 'checkbox';
        return { how: 'clicked', effect: !toggles || !now || now.toggled !== before.toggled, list };
      }
    }
  }

  // The same control under another row label or index (a row whose label changed).
  // The same control of another motor counts too (M6's slider when a
  // six-motor frame was shown for a while and M1's was pressed).
  const sameControl = (k) => k.split('|').filter((_, i) => i !== 2 && i !== 4).join('|').replace(/\bM\d+\b/g, 'M#');
  const skipReason = (c) => SKIP.find((s) => s.role === c.role && (!s.label || s.label === c.label) && (!s.prefix || (c.label || '').startsWith(s.prefix)))?.reason;
  // Radios pressed earlier and now off: pressing one again may enable controls
  // that a mode disabled (the motor sliders under the stabilised mode).
  const retried = new Map(); // radio key -> times pressed again
  let presetPressed = false;
  let overflowSeen = '';
  const groups = [];
  for (;;) {
    assert.ok(Date.now() - started < WALK_BUDGET_MS, `the walk took over ${WALK_BUDGET_MS / 1000} s (${presses} presses)`);
    assert.ok(presses < MAX_PRESSES, `over ${MAX_PRESSES} presses: the walk does not end`);
    const pending = (c) => !pressed.has(keyOf(c)) && !skipped.has(keyOf(c));
    // What a press revealed is pressed next, before another press can take it
    // away again (a ghost's "remove" comes before the ghost's legend entries
    // and options), and last first for the same reason; then the rest in
    // layout order.
    let next = null;
    while (!next && groups.length) {
      const top = groups[groups.length - 1];
      const ready = list.filter((c) => top.has(keyOf(c)) && pending(c) && c.enabled);
      if (ready.length) next = ready[ready.length - 1];
      else groups.pop();
    }
    next = next || list.find((c) => pending(c) && c.enabled);
    if (!next) {
      const disabled = list.filter((c) => !pressed.has(keyOf(c)) && !skipped.has(keyOf(c)));
      // Controls seen before and gone now, unpressed: a mode that showed them
      // was left (a gain the controller cannot fly with turns stabilised
      // flight off, and its panel with it).
      const inList = new Set(list.map(keyOf));
      const pressedAs = new Set([...pressed.keys()].map(sameControl));
      const gone = [...found.keys()].filter((k) => !inList.has(k) && !pressed.has(k) && !skipped.has(k) && !pressedAs.has(sameControl(k)));
      const waiting = disabled.length ? disabled.map(describe) : gone;
      if (waiting.length === 0) break;
      const radio = list.find((c) => c.role === 'radio' && c.enabled && c.toggled === 'false' && pressed.has(keyOf(c)) && (retried.get(keyOf(c)) || 0) < 5);
      // A mode the app refuses twice (the controller cannot fly the frame the
      // geometry editor left): back to a preset with its button, once, and
      // the mode again.
      const preset = !presetPressed && radio && (retried.get(keyOf(radio)) || 0) >= 2
        ? list.find((c) => c.role === 'selectable' && c.label === 'Normal' && c.path.length === 0 && c.enabled) : null;
      if (preset) {
        presetPressed = true;
        console.log(`  ${describe(radio)} pressed twice again, ${waiting.length} still waiting: pressing ${describe(preset)} first`);
        next = preset;
      } else if (radio) {
        retried.set(keyOf(radio), (retried.get(keyOf(radio)) || 0) + 1);
        console.log(`  ${waiting.length} ${disabled.length ? 'disabled' : 'gone'} (${waiting[0]}...): pressing ${describe(radio)} again`);
        next = radio;
      } else if (!disabled.length) {
        break;
      } else {
        // Nothing enables them: press them as they are (a click on a disabled control).
        next = disabled[0];
        pressedDisabled.push(describe(next));
      }
    }
    const reason = skipReason(next);
    if (reason) {
      skipped.set(keyOf(next), reason);
      continue;
    }
    const errorsBefore = pageErrors.length;
    let result;
    try {
      result = await press(next);
    } catch (e) {
      throw new Error(`${e.message}; page errors: ${JSON.stringify(pageErrors.slice(errorsBefore))}`);
    }
    presses++;
    if (verbose) console.log(`  ${((Date.now() - started) / 1000).toFixed(1)} s: ${result.how} ${describe(next)}`);
    if (!pressed.has(keyOf(next))) pressed.set(keyOf(next), { how: result.how, effect: result.effect });
    // Sections open and close, values move, text arrives: else the input did
    // not reach the widget. (A checkbox may be refused by the app, e.g. a
    // third compared configuration: reported, not asserted.)
    if (result.effect === false && next.enabled) {
      const inert = ['collapsing_header', 'slider', 'drag_value', 'text_field'].includes(next.role);
      (inert ? noEffect : refused).push(describe(next));
      // What the page looked like then, for whoever reads the failure.
      if (inert) {
        fs.mkdirSync(out, { recursive: true });
        await page.screenshot({ path: path.join(out, `walk-no-effect-${BACKEND}-${noEffect.length}.png`) });
        console.log(`  no effect: ${describe(next)} at ${JSON.stringify(next.rect)}; screenshot walk-no-effect-${BACKEND}-${noEffect.length}.png`);
      }
    }
    assert.deepEqual(pageErrors.slice(errorsBefore), [], `pressing ${describe(next)}: the page threw`);
    // Controls of the side panel that now reach past its right edge (where
    // they are clipped): said once, with the press after which they appeared.
    {
      const side = (await page.evaluate(() => window.tiltlab.layout())).side_panel;
      const past = result.list.filter((c) => c.rect && c.rect[0] < side[2] - 2 && c.rect[0] >= side[0] && c.rect[2] > side[2] + 1 && c.role !== 'splitter' && c.role !== 'scroll_bar');
      const now = past.map(describe).sort().join(', ');
      if (now !== overflowSeen) {
        if (now) console.log(`  after ${describe(next)}: past the side panel's edge (${side[2].toFixed(0)} px): ${now}`);
        overflowSeen = now;
      }
    }
    // press() read the controls of a frame after the input: frames keep coming.
    list = result.list;
    const revealed = new Set(list.map(keyOf).filter((k) => !found.has(k)));
    if (revealed.size) groups.push(revealed);
    note(list);
  }
  const ms = Date.now() - started;

  // Every control found was pressed, or skipped with its reason. A control
  // that left the layout before its turn (a row whose label changed, a ghost
  // removed) counts when the same control (role, section and label) was
  // pressed under its other name; it is listed.
  const pressedSame = new Set([...pressed.keys()].map(sameControl));
  const left = [...found.keys()].filter((k) => !pressed.has(k) && !skipped.has(k));
  const equivalent = left.filter((k) => pressedSame.has(sameControl(k)));
  const notPressed = left.filter((k) => !pressedSame.has(sameControl(k)));
  const vanished = [...pressed.entries()].filter(([, r]) => r.how === 'vanished').map(([k]) => k);
  const byRole = {};
  for (const [k, r] of pressed) {
    if (r.how === 'vanished') continue;
    const role = found.get(k)?.role || k.split('|')[0];
    byRole[role] = (byRole[role] || 0) + 1;
  }
  const total = Object.values(byRole).reduce((a, b) => a + b, 0);
  // "Copy share link" wrote the clipboard (permission granted above); logged, as
  // a headless clipboard read is not always allowed.
  const clipboard = await page.evaluate(() => navigator.clipboard.readText().catch((e) => `unreadable: ${e.message}`));
  const summary = {
    backend: BACKEND, found: found.size, pressed: total, presses, skipped: Object.fromEntries(skipped),
    vanished_before_pressed: vanished, left_before_their_turn_same_control_pressed: equivalent, pressed_while_disabled: pressedDisabled, no_visible_effect: noEffect, toggle_refused_by_app: refused,
    by_role: byRole, downloads, file_choosers: choosers, popups, clipboard: clipboard.slice(0, 60), walk_s: +(ms / 1000).toFixed(1),
  };
  console.log('controls', JSON.stringify(summary, null, 1));
  fs.mkdirSync(out, { recursive: true });
  fs.writeFileSync(path.join(out, `browser-controls-${BACKEND}.json`), JSON.stringify(summary, null, 2));

  assert.deepEqual(notPressed, [], 'controls found but not pressed');
  assert.equal(total + skipped.size + vanished.length + equivalent.length, found.size);
  // A control seen once that disappeared before its turn (a label that changed) must be rare.
  assert.ok(vanished.length <= found.size / 10, `too many controls vanished before their turn: ${vanished.join(', ')}`);
  assert.ok(total > 50, `only ${total} controls pressed`);
  for (const role of ['button', 'checkbox', 'radio', 'slider', 'drag_value', 'text_field', 'collapsing_header', 'selectable']) {
    assert.ok(byRole[role] > 0, `no ${role} pressed`);
  }
  // Real input reached the widgets: checkboxes toggled, sections opened and closed, values moved.
  assert.deepEqual(noEffect, [], 'pressed without the effect the input should have');
  const said = await page.evaluate(() => { const s = window.tiltlab.getState(); return { notice: s.notice, info: s.info }; });
  assert.ok(downloads.length >= 2, `downloads: ${JSON.stringify(downloads)}; the app said ${JSON.stringify(said)}`);
  // Both "Open a file…" buttons opened the browser's chooser.
  assert.ok(choosers.length >= 2, `file choosers: ${JSON.stringify(choosers)}`);
  // View > Present opened the follower window.
  assert.ok(popups.some((u) => u.includes('?follow')), `popups: ${JSON.stringify(popups)}`);
});
