// Starts the Tiltlab wasm app and exposes the embedding API as window.tiltlab.
import init, { WebHandle } from './tiltlab.js';

const status = document.getElementById('tiltlab_status');
const canvas = document.getElementById('tiltlab_canvas');

function showError(title, detail) {
  status.className = 'error';
  status.textContent = `${title}\n\n${detail}\n\nReload the page to start again; your last configuration is kept.`;
  status.style.display = 'block';
}

async function main() {
  const t0 = performance.now();
  await init();
  const handle = new WebHandle();
  const call = (f) => {
    if (handle.hasPanicked()) throw new Error(`Tiltlab crashed: ${handle.panicMessage()}`);
    return f();
  };
  window.tiltlab = {
    getState: () => call(() => JSON.parse(handle.getState())),
    setConfig: (config) => call(() => handle.setConfig(typeof config === 'string' ? config : JSON.stringify(config))),
    frameStats: () => call(() => JSON.parse(handle.frameStats())),
    resetFrameStats: () => call(() => handle.resetFrameStats()),
    scenarioToml: () => call(() => handle.scenarioToml()),
    startManoeuvre: (name) => call(() => handle.startManoeuvre(name)),
    benchStepsPerSecond: (steps) => WebHandle.benchStepsPerSecond(steps || 2000000),
    // For the browser tests: the last frame's controls, rects in CSS pixels
    // of the page (the first call switches egui's AccessKit tree on, so it
    // returns none until the next frame), { trees, controls: [...] }.
    controls: () => call(() => {
      const r = JSON.parse(handle.controls());
      const b = canvas.getBoundingClientRect();
      for (const c of r.controls) {
        if (c.rect) c.rect = [c.rect[0] + b.left, c.rect[1] + b.top, c.rect[2] + b.left, c.rect[3] + b.top];
      }
      return r;
    }),
    requestRepaint: () => call(() => handle.requestRepaint()),
    // Opens (true) or closes (false) the welcome.
    showHelp: (open) => call(() => handle.showHelp(!!open)),
    // The link "Copy share link" copies.
    shareLink: () => call(() => handle.shareLink()),
    // Where the last frame put the side panel, 3D view and plots, in CSS pixels of the canvas.
    layout: () => call(() => JSON.parse(handle.layout())),
    // The open lesson: { id, step (from 1), steps, answered, phase, values, lessons }.
    lesson: () => call(() => JSON.parse(handle.lesson())),
    // Opens lesson `id` at `step` (from 1); throws naming what is wrong.
    lessonGo: (id, step) => call(() => handle.lessonGo(String(id), Number(step) || 1)),
    // The panic message once the app has panicked, else null.
    panicked: () => (handle.hasPanicked() ? (handle.panicMessage() || 'unknown panic') : null),
    startedMs: null,
    firstFrameMs: null,
  };
  // `?present=copy`: WebGL2 draws each frame into a texture and copies it into
  // the canvas, as upstream wgpu does, instead of drawing into the canvas
  // itself (vendor/wgpu-hal/PATCH.md); for comparing the two.
  if (new URLSearchParams(window.location.search).get('present') === 'copy') canvas.dataset.present = 'copy';
  await handle.start(canvas);
  // A share link pasted into the address bar changes only the fragment: open it.
  window.addEventListener('hashchange', () => {
    try { if (!handle.hasPanicked()) handle.openFragment(window.location.hash); } catch (e) { /* shown by the app */ }
  });
  // Present mode: a tab opened with `?follow` follows another tab of this
  // browser (BroadcastChannel): the same configuration, flight, camera and
  // lesson step. The presenting tab sends ten frames a second while a
  // follower has said hello in the last 5 s.
  const following = new URLSearchParams(window.location.search).has('follow');
  window.tiltlab.following = () => call(() => handle.following());
  if ('BroadcastChannel' in window) {
    const channel = new BroadcastChannel('tiltlab-present');
    if (following) {
      channel.onmessage = (e) => {
        if (e.data && e.data.kind === 'frame' && !handle.hasPanicked()) {
          try { handle.follow(e.data.frame); } catch (err) { console.warn('present mode:', String(err)); }
        }
      };
      const hello = () => channel.postMessage({ kind: 'hello' });
      hello();
      setInterval(hello, 2000);
    } else {
      let heard = -Infinity;
      channel.onmessage = (e) => { if (e.data && e.data.kind === 'hello') heard = performance.now(); };
      setInterval(() => {
        if (performance.now() - heard < 5000 && !handle.hasPanicked()) {
          try { channel.postMessage({ kind: 'frame', frame: handle.presentFrame() }); } catch (err) { /* shown by the app */ }
        }
      }, 100);
    }
  }
  window.tiltlab.startedMs = performance.now() - t0;
  status.style.display = 'none';
  // First frame: poll until the app reports a drawn frame.
  const poll = () => {
    try {
      if (JSON.parse(handle.frameStats()).frames_drawn > 0) {
        window.tiltlab.firstFrameMs = performance.now();
        return;
      }
    } catch (e) { /* not started yet */ }
    requestAnimationFrame(poll);
  };
  requestAnimationFrame(poll);
  // A panic shows a readable message instead of a frozen canvas.
  const watch = setInterval(() => {
    if (handle.hasPanicked()) {
      clearInterval(watch);
      showError('Tiltlab stopped with an error.', handle.panicMessage() || 'unknown error');
    }
  }, 250);
}

main().catch((e) => showError('Tiltlab could not start.', String(e && e.message ? e.message : e)));
