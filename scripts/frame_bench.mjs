// Frame figures of the web build (issue 13 part 5), a benchmark and not a
// test: headless Chromium on software rendering, 1280 x 800, default panels,
// the default vehicle hovering under the controller (physics running),
// measured over at least 300 frames, on the backend TILTLAB_BACKEND names
// (webgl2, the default, or webgpu). Prints and writes
// target/test-images/browser-figures[-webgpu].json: presented frames per
// second (counted with requestAnimationFrame), the app's own fps, update +
// paint median and p95, first frame, the browser's physics steps/s and the
// download size.
// Usage: cargo xtask web && node scripts/frame_bench.mjs [frames]
//        TILTLAB_BACKEND=webgpu node scripts/frame_bench.mjs
//        TILTLAB_PRESENT=copy node scripts/frame_bench.mjs   (WebGL2's upstream present)
// Figures depend on what else runs on the machine: say so when you record them.
import fs from 'node:fs';
import path from 'node:path';
import { BACKEND, dist, out, serveDist, launch, openApp, measureFrames } from '../tests/browser/harness.mjs';

const frames = Math.max(300, Number(process.argv[2] || 300));
const { server, url } = await serveDist();
const browser = await launch();
try {
  const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
  // TILTLAB_PRESENT=copy: WebGL2 presents by a copy, as upstream wgpu does.
  const present = process.env.TILTLAB_PRESENT === 'copy' ? 'copy' : 'direct';
  await openApp(page, present === 'copy' ? `${url}?present=copy` : url, []);
  const figures = await measureFrames(page, frames);
  figures.wasm_steps_per_s = await page.evaluate(() => window.tiltlab.benchStepsPerSecond(1000000));
  const size = JSON.parse(fs.readFileSync(path.join(dist, 'size.json')));
  figures.present = BACKEND === 'webgl2' ? present : 'webgpu';
  Object.assign(figures, { download_raw_bytes: size.raw_bytes, download_gzip_bytes: size.gzip_bytes });
  console.log(JSON.stringify(figures, null, 1));
  fs.mkdirSync(out, { recursive: true });
  const suffix = BACKEND === 'webgl2' ? '' : `-${BACKEND}`;
  fs.writeFileSync(path.join(out, `browser-figures${suffix}.json`), JSON.stringify(figures, null, 2));
} finally {
  await browser.close();
  server.close();
}
