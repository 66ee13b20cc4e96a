// The browser's physics against native, in one run: alternately the native
// `tiltlab bench --json` (release build) and the web build's
// benchStepsPerSecond in headless Chromium (the same benchmark code,
// src/studies/bench.rs), three rounds, then the ratio of the medians.
// Usage: cargo build --release --no-default-features --features cli &&
//        cargo xtask web && node scripts/wasm_bench.mjs
// Figures depend on what else runs: compare only figures of one run.
import { execFileSync } from 'node:child_process';
import path from 'node:path';
import { serveDist, launch, openApp, cargoTarget } from '../tests/browser/harness.mjs';

const native = path.join(cargoTarget, 'release/tiltlab');
const median = (xs) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];
const { server, url } = await serveDist();
const browser = await launch();
const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
await openApp(page, url, []);
// Paused, the app draws no frames: the native runs get the machine to
// themselves (a software-rendered frame loop would take both cores).
await page.evaluate(() => window.tiltlab.setConfig({ paused: true }));
await new Promise((r) => setTimeout(r, 1000));
const n = [], w = [];
for (let round = 0; round < 3; round++) {
  n.push(JSON.parse(execFileSync(native, ['bench', '--json', '--threads', '1']).toString()).steps_per_s);
  w.push(await page.evaluate(() => window.tiltlab.benchStepsPerSecond(2000000)));
  console.log(`round ${round + 1}: native ${(n[round] / 1e6).toFixed(2)} M steps/s, browser ${(w[round] / 1e6).toFixed(2)} M steps/s`);
}
console.log(`median: native ${(median(n) / 1e6).toFixed(2)} M, browser ${(median(w) / 1e6).toFixed(2)} M, ratio ${(median(w) / median(n)).toFixed(2)}`);
await browser.close();
server.close();
