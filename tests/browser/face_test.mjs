// face_test.mjs: the dashboard on the whole face in headless Debian Chromium (playwright-core):
// two stations on one shearer (config/scenes/face-300m-two-stations.json), their glyphs, lines
// of sight and trails, the fused track against the simulator's truth, and one station losing it.
// Usage: node face_test.mjs --gyrorts BIN --sim BIN --source DIR --out DIR

import {statSync} from 'node:fs';
import {join} from 'node:path';

import {browserRun} from './browser_run.mjs';
import {call, startSystem, until} from './harness.mjs';

const TOKEN = 'demo-operator';
const STATIONS = ['face-1', 'face-2'];  // config/face-300m-two-stations.json's station ids
const TARGET = 'shearer-1';
const DB_URL = process.env.GYRORTS_TEST_DB_URL;
if (!DB_URL) {
  console.error('face_test: GYRORTS_TEST_DB_URL is not set (scripts/test sets it)');
  process.exit(1);
}
const TOLERANCE_M = 0.03;  // fused marker against the truth, horizontally
const run = await browserRun('face_test', 150000);
const {args, check} = run;

// What the plan draws, read from its data attributes.
const drawn = (page) => page.evaluate(() => {
  const q = (sel) => [...document.querySelectorAll(sel)];
  return {
    glyphs: q('#plan g.station').map((g) => g.dataset.station),
    sights: q('#plan line.sight').map((l) => ({
                                        station: l.dataset.station,
                                        state: l.dataset.state,
                                        lost: l.classList.contains('lost'),
                                      })),
    trails: Object.fromEntries(q('#plan path.trail').map((p) => [p.dataset.key, {
                                                           points: Number(p.dataset.points),
                                                           last: Number(p.dataset.lastSeq),
                                                         }])),
    fused: q('#plan path.fused-trail').map((p) => ({
                                             target: p.dataset.target,
                                             points: Number(p.dataset.points),
                                             first: Number(p.dataset.firstSeq),
                                             last: Number(p.dataset.lastSeq),
                                           })),
    markers:
        q('#plan g.fused-marker').map((m) => ({
                                        target: m.dataset.target,
                                        seq: Number(m.dataset.seq),
                                        t: m.dataset.t,
                                        n: Number(m.dataset.northing),
                                        e: Number(m.dataset.easting),
                                        stations: m.dataset.stations.split(',').filter(Boolean),
                                      })),
  };
});

let system;
try {
  system = await startSystem({
    gyrorts: args.gyrorts,
    sim: args.sim,
    scene: join(args.source, 'config/scenes/face-300m-two-stations.json'),
    config: join(args.source, 'config/face-300m-two-stations.json'),
    dashboardDir: join(args.source, 'api/dashboard'),
    outDir: args.out,
    stations: STATIONS,
    // The availability needs the stored fixes: the test database scripts/test starts.
    serveArgs: ['--db', DB_URL],
    editScene: (scene) => {
      // The north seek (300 s) and the levelling (60 s) in well under a second each.
      scene.time_scale = 1000;
      // The shearer starts mid-face (u = 140 m, heading for the headgate), where both stations
      // find it at once: from its start at u = 40 m the tailgate station's search keeps finding
      // the headgate's control point CP-H1 behind it for a minute or two. Neither station's legs
      // hide it before u = 168.7 m, some two minutes later.
      scene.targets[0].path.start_m = 140;
    },
  });
  console.log(`service at ${system.base}, simulator control at ${system.simControl}`);
  const ids =
      (await call(system.base, 'GET', '/api/v1/stations', TOKEN)).body.stations.map((s) => s.id);
  check('the service runs both stations', STATIONS.every((id) => ids.includes(id)), ids.join(' '));

  const page = await run.launch();
  const pageErrors = [];
  page.on('pageerror', (e) => pageErrors.push(e.message));
  await page.goto(`${system.base}/?access_token=${TOKEN}`);
  await page.waitForSelector('body[data-ready="true"]', {timeout: 30000});

  // 1. Both stations tracking (REST), then drawn: a glyph and a line of sight each.
  await until('both stations tracking', async () => {
    const states = await Promise.all(STATIONS.map(
        async (id) => (await call(system.base, 'GET', `/api/v1/stations/${id}`, TOKEN)).body));
    return states.every((s) => s.state === 'tracking' && s.target === TARGET);
  }, {timeoutMs: 90000, everyMs: 250});
  console.log(`both stations tracking after ${run.seconds()}`);
  const both = await until('two glyphs and two lines of sight on the page', async () => {
    const d = await drawn(page);
    const tracking = d.sights.filter((l) => l.state === 'tracking').map((l) => l.station);
    return STATIONS.every((id) => d.glyphs.includes(id) && tracking.includes(id)) ? d : null;
  }, {timeoutMs: 15000});
  check('two station glyphs', both.glyphs.length === 2, both.glyphs.join(' '));
  check(
      'a line of sight per tracking station', both.sights.length === 2,
      both.sights.map((l) => `${l.station}:${l.state}`).join(' '));

  // 2. Each station's trail grows.
  const keys = STATIONS.map((id) => `${id}/${TARGET}`);
  const before = await until('both stations\' trails', async () => {
    const d = await drawn(page);
    return keys.every((k) => d.trails[k]?.points > 0) ? d : null;
  });
  const grown = await until('both trails growing', async () => {
    const d = await drawn(page);
    return keys.every((k) => d.trails[k].last > before.trails[k].last + 5) ? d : null;
  }, {timeoutMs: 20000});
  for (const k of keys) {
    check(
        `the trail of ${k} grows`, grown.trails[k].points > before.trails[k].points,
        `${before.trails[k].points} -> ${grown.trails[k].points} points`);
  }

  // 3. The fused track: a trail of its own and a marker holding both stations.
  const fused = await until('a fused marker holding both stations', async () => {
    const d = await drawn(page);
    const m = d.markers.find((x) => x.target === TARGET);
    return m && STATIONS.every((id) => m.stations.includes(id)) ? d : null;
  }, {timeoutMs: 20000});
  const track = fused.fused.find((f) => f.target === TARGET);
  check('the fused trail is drawn', track?.points > 1, `${track?.points} points`);
  // Each station's stream brings every fused update: the page keeps each one once.
  check(
      'the fused trail holds each update once', track.points <= track.last - track.first + 1,
      `${track.points} points for #${track.first}..#${track.last}`);
  const card = page.locator(`.target-card[data-target="${TARGET}"]`);
  const cardStations =
      (await card.locator('[data-field="fused-stations"]').getAttribute('data-stations'))
          .split(',');
  check(
      'the target card names both stations', STATIONS.every((id) => cardStations.includes(id)),
      cardStations.join(' '));

  // 4. The fused marker against the simulator's truth at the marker's epoch (three samples).
  const errors = [];
  let lastSeq = 0;
  for (let i = 0; i < 3; ++i) {
    const m = await until('a newer fused update', async () => {
      const x = (await drawn(page)).markers.find((y) => y.target === TARGET);
      return x && x.seq > lastSeq ? x : null;
    });
    lastSeq = m.seq;
    const res = await fetch(`${system.simControl}/truth?t=${encodeURIComponent(m.t)}`);
    const truth = (await res.json()).targets.find((t) => t.id === TARGET);
    errors.push(Math.hypot(m.n - truth.northing, m.e - truth.easting));
    await page.waitForTimeout(700);
  }
  const worst = Math.max(...errors);
  check(
      `the fused marker within ${TOLERANCE_M * 100} cm of the truth`, worst < TOLERANCE_M,
      errors.map((e) => `${(e * 1000).toFixed(1)} mm`).join(', '));

  // 5. An obstacle hides the shearer from face-2 for good: the fused track goes on with face-1
  // alone, and face-2's line of sight, once it gives up, is drawn as lost.
  const truthNow = await (await fetch(`${system.simControl}/truth`)).json();
  const st2 = truthNow.stations.find((x) => x.id === 'face-2');
  const shearer = truthNow.targets.find((x) => x.id === TARGET);
  const dist = Math.hypot(shearer.northing - st2.northing, shearer.easting - st2.easting);
  const scene = await (await fetch(`${system.simControl}/scene`)).json();
  const hide = {
    id: 'test-crate',
    northing: st2.northing + (8 * (shearer.northing - st2.northing)) / dist,
    easting: st2.easting + (8 * (shearer.easting - st2.easting)) / dist,
    radius_m: 1.5,
  };
  const patched = await fetch(`${system.simControl}/params`, {
    method: 'POST',
    body: JSON.stringify({occlusions: [...scene.occlusions, hide]}),
  });
  check(
      'the simulator hides the shearer from face-2', patched.status === 200,
      `${patched.status} ${(await patched.text()).trim()}`);
  const alone = await until('the fused marker holding face-1 alone', async () => {
    const m = (await drawn(page)).markers.find((x) => x.target === TARGET);
    return m && m.stations.join(',') === 'face-1' ? m : null;
  }, {timeoutMs: 20000});
  check(
      'the fused track goes on with one station', alone.stations.length === 1,
      `#${alone.seq} from ${alone.stations.join(',')}`);
  const lost = await until('face-2\'s sight drawn as lost', async () => {
    const state = (await call(system.base, 'GET', '/api/v1/stations/face-2', TOKEN)).body.state;
    const d = await drawn(page);
    const line = d.sights.find((l) => l.station === 'face-2');
    return state === 'target_lost' && line?.state === 'target_lost' ? line : null;
  }, {timeoutMs: 90000, everyMs: 250});
  check('a lost station\'s line of sight is drawn as lost', lost.lost, JSON.stringify(lost));
  console.log(`face-2 lost the shearer after ${run.seconds()}`);

  const other = (await drawn(page)).sights.find((l) => l.station === 'face-1');
  check('the other station\'s line of sight is not', other && !other.lost, JSON.stringify(other));

  const shot = join(args.out, 'face.png');
  await page.screenshot({path: shot});
  check('screenshot written', statSync(shot).size > 10000, shot);
  // 6. The availability as the service gives it: the page's figures against
  // GET /targets/{id}/availability over the window the page asked for (the page computes none of
  // its own): since the first fix, this run being shorter than the page's hour.
  const fusedFigure = card.locator('[data-field="availability-fused"]');
  await until('the fused availability on the page', async () => {
    await page.evaluate(() => window.gyrorts.pollAvailability());
    return (await fusedFigure.count()) > 0;
  }, {timeoutMs: 30000, everyMs: 1000});
  const shown = Number(await fusedFigure.getAttribute('data-fraction'));
  const from = await card.locator('[data-role="availability"]').getAttribute('data-from');
  const first = await call(
      system.base, 'GET',
      `/api/v1/tracks?target=${TARGET}&from=${
          encodeURIComponent(new Date(Date.now() - 3600000).toISOString())}&limit=1`,
      TOKEN);
  check(
      'the window starts at the first fix of the last hour',
      first.status === 200 && Date.parse(first.body.fixes[0].t) === Date.parse(from),
      `${from} against ${JSON.stringify(first.body.fixes?.[0]?.t)}`);
  const rest = await call(
      system.base, 'GET', `/api/v1/targets/${TARGET}/availability?from=${encodeURIComponent(from)}`,
      TOKEN);
  check(
      'the page shows the service\'s fused availability',
      rest.status === 200 && rest.body.fused && Math.abs(rest.body.fused.fraction - shown) < 0.02,
      `page ${shown}, service ${JSON.stringify(rest.body.fused?.fraction)}`);
  const stationFigures = await Promise.all(STATIONS.map(
      (id) => card.locator(`[data-field="availability-${id}"]`).getAttribute('data-fraction')));
  check(
      'and each station\'s', STATIONS.every((id, k) => {
        const mine = rest.body.stations?.find((x) => x.source === id);
        return mine && Math.abs(mine.fraction - Number(stationFigures[k])) < 0.02;
      }),
      `page ${stationFigures.join(' ')}, service ${
          (rest.body.stations ?? []).map((x) => `${x.source}=${x.fraction}`).join(' ')}`);
  check('the block is visible', await card.locator('[data-role="availability"]').isVisible());

  check('no script errors on the page', pageErrors.length === 0, pageErrors.join('; '));
} catch (e) {
  run.failed(e, system);
} finally {
  await run.finish(system);
}
