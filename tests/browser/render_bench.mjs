// render_bench.mjs: how long the dashboard takes to draw at 20 Hz with several targets: feeds
// synthetic fixes into the page's model (6 trails of 3000 points, 20 Hz each, and a fused track of
// 3000 points per pair of them, each update twice as from two stations' streams) for 10 s in
// headless Chromium and reports the frame intervals and the time of each plan redraw.
// Usage: node render_bench.mjs --gyrorts BIN --sim BIN [--source DIR] [--out DIR]

import {mkdirSync, mkdtempSync, rmSync} from 'node:fs';
import {join, resolve} from 'node:path';
import {parseArgs} from 'node:util';
import {chromium} from 'playwright-core';

import {startSystem, stopAll} from './harness.mjs';

const {values: args} = parseArgs({
  options: {
    gyrorts: {type: 'string'},
    sim: {type: 'string'},
    source: {type: 'string', default: resolve(import.meta.dirname, '../..')},
    out: {type: 'string', default: process.cwd()},
    targets: {type: 'string', default: '6'},
    hz: {type: 'string', default: '20'},
    seconds: {type: 'string', default: '10'},
    fused: {type: 'string', default: 'true'},
  },
});
mkdirSync(args.out, {recursive: true});
const profile = mkdtempSync(join(args.out, 'chromium-profile-'));
let system;
let context;
try {
  system = await startSystem({
    gyrorts: args.gyrorts,
    sim: args.sim,
    outDir: args.out,
    scene: join(args.source, 'config/scenes/paper-2023.json'),
    config: join(args.source, 'config/paper-2023.json'),
    dashboardDir: join(args.source, 'api/dashboard'),
  });
  context = await chromium.launchPersistentContext(profile, {
    executablePath: '/usr/bin/chromium',
    headless: true,
    viewport: {width: 1500, height: 900},
    args: [
      '--headless', '--no-sandbox', '--disable-gpu', '--no-first-run',
      '--disable-background-networking'
    ],
  });
  const page = context.pages()[0] ?? (await context.newPage());
  await page.goto(`${system.base}/?access_token=demo-viewer&trail_points=3000&trail=30`);
  await page.waitForSelector('body[data-ready="true"]');
  const result = await page.evaluate(async ({targets, hz, seconds, withFused}) => {
    const {model, plan} = window.gyrorts;
    const renders = [];
    const original = plan.render.bind(plan);
    plan.render = () => {
      const t0 = performance.now();
      original();
      renders.push(performance.now() - t0);
    };
    const t0 = Date.now() - 3000 * (1000 / hz);
    const fix = (k, i, t) => ({
      type: 'fix',
      station: `bench-${k}`,
      target: `bench-target-${k}`,
      seq: i + 1,
      setup: 1,
      t: new Date(t).toISOString(),
      northing: 3787640 + k * 6 + 4 * Math.sin(i / 200),
      easting: 513200 + (i % 3000) * 0.03,
      height: 34.6,
      quality: [],
      sigma: {northing: 0.004, easting: 0.003, height: 0.002},
      velocity: {northing: 0, easting: 0.6, height: 0},
    });
    // The fused track of trails k and k + 1, fed like the page is: once per station's stream.
    const fusedOf = (k, i, t) => ({
      type: 'target',
      target: `bench-target-${k}`,
      seq: i + 1,
      t: new Date(t).toISOString(),
      northing: 3787643 + k * 6 + 4 * Math.sin(i / 200),
      easting: 513200 + (i % 3000) * 0.03,
      height: 34.6,
      sigma: {northing: 0.002, easting: 0.002, height: 0.001, horizontal: 0.0028},
      stations: [`bench-${k}`, `bench-${k + 1}`],
      updated_by: `bench-${k}`,
    });
    const feedFused = (i, t) => {
      if (!withFused) return;
      for (let k = 0; k + 1 < targets; k += 2) {
        const m = fusedOf(k, i, t);
        model.addTargetFix(m);
        model.addTargetFix(m);
      }
    };
    for (let k = 0; k < targets; ++k)
      for (let i = 0; i < 3000; ++i)
        model.addFix(fix(k, i, t0 + (i * 1000) / hz), Date.now(), false);
    for (let i = 0; i < 3000; ++i) feedFused(i, t0 + (i * 1000) / hz);
    renders.length = 0;
    const frames = [];
    let last = performance.now();
    let running = true;
    const tick = () => {
      const now = performance.now();
      frames.push(now - last);
      last = now;
      if (running) requestAnimationFrame(tick);
    };
    requestAnimationFrame(tick);
    let i = 3000;
    const timer = setInterval(() => {
      const now = Date.now();
      for (let k = 0; k < targets; ++k) model.addFix(fix(k, i, now));
      feedFused(i, now);
      ++i;
    }, 1000 / hz);
    await new Promise((r) => setTimeout(r, seconds * 1000));
    clearInterval(timer);
    running = false;
    const q =
        (a, p) => [...a].sort((x, y) => x - y)[Math.min(a.length - 1, Math.floor(p * a.length))];
    return {
      fixes: (i - 3000) * targets,
      points: model.trailPointCount(),
      renders: renders.length,
      render_ms: {p50: q(renders, 0.5), p95: q(renders, 0.95), max: Math.max(...renders)},
      frame_ms: {p50: q(frames, 0.5), p95: q(frames, 0.95), max: Math.max(...frames)},
    };
  }, {
    targets: Number(args.targets),
    hz: Number(args.hz),
    seconds: Number(args.seconds),
    withFused: args.fused !== 'false'
  });
  console.log(JSON.stringify(result));
} finally {
  if (context) await context.close().catch(() => {});
  await stopAll();
  rmSync(profile, {recursive: true, force: true});
  system?.cleanup();
}
