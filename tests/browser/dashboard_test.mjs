// dashboard_test.mjs: the dashboard in headless Debian Chromium (playwright-core) against a real
// gyrorts serve and gyrorts-sim on the paper's scene: load, fixes, state changes, operator
// commands, a refused command's 409 message, a reload resuming the trail, a screenshot.
// Usage: node dashboard_test.mjs --gyrorts BIN --sim BIN --source DIR --out DIR

import {statSync} from 'node:fs';
import {join} from 'node:path';

import {browserRun} from './browser_run.mjs';
import {call, startSystem, until} from './harness.mjs';

const OPERATOR = 'demo-operator';
const STATION = 'rts-1';
const run = await browserRun('dashboard_test', 240000);
const {args, check} = run;

const card = (page) => page.locator(`.station-card[data-station="${STATION}"]`);
const badgeState = (page) => card(page).locator('[data-role="state"]').getAttribute('data-state');
const fixCount = async (page) =>
    Number(await card(page).locator('[data-role="fix-count"]').getAttribute('data-count'));
const marker = (page) => page.locator(`#plan .target-marker[data-station="${STATION}"]`).last();
const trail = (page) => page.evaluate(() => {
  const paths = [...document.querySelectorAll('#plan path.trail')];
  return {
    points: paths.reduce((n, p) => n + Number(p.dataset.points), 0),
    first: Math.min(...paths.map((p) => Number(p.dataset.firstSeq))),
    keys: paths.map((p) => p.dataset.key),
  };
});

let system;
try {
  system = await startSystem({
    gyrorts: args.gyrorts,
    sim: args.sim,
    scene: join(args.source, 'config/scenes/paper-2023.json'),
    config: join(args.source, 'config/paper-2023.json'),
    dashboardDir: join(args.source, 'api/dashboard'),
    outDir: args.out,
  });
  console.log(`service at ${system.base}, simulator control at ${system.simControl}`);

  const page = await run.launch();
  const pageErrors = [];
  page.on('pageerror', (e) => pageErrors.push(e.message));

  // 1. The page loads; the token moves from the URL into session storage.
  // A short trail cap: the reload below must bring back a trail that starts after seq 1.
  await page.goto(`${system.base}/?access_token=${OPERATOR}&trail=10&trail_points=5`);
  await page.waitForSelector('body[data-ready="true"]', {timeout: 30000});
  check('page loads', (await page.title()).includes('gyrorts'));
  check('token removed from the URL', !page.url().includes('access_token'), page.url());
  check(
      'token kept in sessionStorage',
      (await page.evaluate(() => sessionStorage.getItem('gyrorts.token'))) === OPERATOR);
  check('operator role recognised', (await page.locator('#role').textContent()) === 'operator');
  const eventsStatus = await page.locator('[data-role="events-status"]').textContent();
  check(
      'no database: the event history says so', /database is away/.test(eventsStatus),
      eventsStatus);

  // 2. A state change shows: the service starts with the station set up by the automatic mode,
  // so the page sees it move (levelling, orienting, ...) until it is tracking.
  const seen = new Set();
  await until('the station tracking on the page', async () => {
    seen.add(await badgeState(page));
    return seen.has('tracking');
  }, {timeoutMs: 120000, everyMs: 100});
  check('state changes show', seen.size >= 2, [...seen].join(' -> '));
  await until(
      'a "tracking" row in the event log',
      async () => (await page.locator('#events tbody tr').allTextContents())
                      .some((t) => t.includes('tracking')));
  check('the event log shows the change to tracking', true);

  // 3. Fixes arrive and move the target marker.
  await until(
      'a target marker', async () => (await page.locator('#plan .target-marker').count()) > 0);
  const before = {
    count: await fixCount(page),
    seq: Number(await marker(page).getAttribute('data-seq')),
    n: await marker(page).getAttribute('data-northing'),
    e: await marker(page).getAttribute('data-easting')
  };
  await until('more fixes', async () => (await fixCount(page)) >= before.count + 6);
  const after = {
    count: await fixCount(page),
    seq: Number(await marker(page).getAttribute('data-seq')),
    n: await marker(page).getAttribute('data-northing'),
    e: await marker(page).getAttribute('data-easting')
  };
  check('the fix counter grows', after.count > before.count, `${before.count} -> ${after.count}`);
  check('the marker takes newer fixes', after.seq > before.seq, `#${before.seq} -> #${after.seq}`);
  check(
      'the marker moves', after.n !== before.n || after.e !== before.e,
      `N ${before.n} -> ${after.n}`);
  const server = (await call(system.base, 'GET', `/api/v1/stations/${STATION}`, OPERATOR)).body;
  const shown = Number((await card(page).locator('[data-field="fix-northing"]').textContent())
                           .replace(/[^\d.]/g, ''));
  check(
      'the last fix shown is the station\'s', Math.abs(shown - server.last_fix.northing) < 0.5,
      `${shown} vs ${server.last_fix.northing}`);
  const rate = Number.parseFloat(await card(page).locator('[data-role="rate"]').textContent());
  check('the fix rate is shown', rate > 0, `${rate} Hz`);
  await page.waitForTimeout(1500);  // let the trail and the ellipses grow a little for the picture
  const shot = join(args.out, 'dashboard.png');
  await page.screenshot({path: shot});
  check('screenshot written', statSync(shot).size > 10000, shot);

  // 4. An operator command from the page: manual, then stop -> set_up.
  await card(page).locator('button[data-command="manual"]').click();
  await until(
      'manual mode on the page',
      async () => (await card(page).locator('.mode-badge').textContent()) === 'manual');
  await card(page).locator('button[data-command="stop"]').click();
  await until('set_up on the page', async () => (await badgeState(page)) === 'set_up');
  const confirmed = (await call(system.base, 'GET', `/api/v1/stations/${STATION}`, OPERATOR)).body;
  check(
      'stop from the page: the station is set up',
      confirmed.state === 'set_up' && confirmed.automatic === false,
      `${confirmed.state}, automatic ${confirmed.automatic}`);
  const buttons =
      await card(page).locator('button.cmd').evaluateAll((bs) => bs.map((b) => b.dataset.command));
  check(
      'set_up offers its instructions',
      ['search_target', 'search_control_point', 'moved', 'reset',
       'auto'].every((c) => buttons.includes(c)) &&
          !buttons.includes('stop'),
      buttons.join(' '));

  // The gyro calibration block offers its button in set_up; this service has no database, so the
  // server refuses the calibration (503, it would not be stored) and the card says why.
  await card(page).locator('button[data-command="calibrate_gyro"]').click();
  const calibrationNotice = await until('the calibration answer on the page', async () => {
    const t = await card(page).locator('[data-role="notice"]').textContent();
    return t.includes('would not be stored') ? t : null;
  }, {timeoutMs: 10000});
  check(
      'calibrate gyro from the page: refused without a database',
      calibrationNotice.startsWith('db_unavailable'), calibrationNotice);

  // 5. A reload resumes the trail (no fixes arrive in set_up: only `since` can bring it back).
  await page.waitForTimeout(1200);  // the page saves its stream position every second
  const beforeReload = await trail(page);
  check('a trail is drawn', beforeReload.points > 0, `${beforeReload.points} points`);
  await page.reload();
  await page.waitForSelector('body[data-ready="true"]', {timeout: 30000});
  const afterReload = await until('the trail back after the reload', async () => {
    const t = await trail(page);
    return t.points >= beforeReload.points ? t : null;
  }, {timeoutMs: 15000});
  check(
      'the reload resumes the trail',
      afterReload.points >= beforeReload.points && afterReload.first <= beforeReload.first,
      `${beforeReload.points} points from #${beforeReload.first} -> ${afterReload.points} from #${
          afterReload.first}`);
  check(
      'still signed in after the reload',
      (await page.locator('#role').textContent()) === 'operator');

  // 6. A refused command shows the server's 409 message. A second page whose stream loses the
  // state messages keeps showing set_up while the station moves on (search_target over REST).
  const stale = await run.context.newPage();
  await stale.routeWebSocket(/\/api\/v1\/stream/, (ws) => {
    const upstream = ws.connectToServer();
    upstream.onMessage((m) => {
      if (!String(m).includes('"type":"state"')) ws.send(m);
    });
  });
  // sessionStorage belongs to one tab: a new tab without the token is asked to sign in.
  await stale.goto(`${system.base}/`);
  await stale.waitForSelector('#signin:not([hidden])', {timeout: 30000});
  check(
      'a new tab without a token asks for one',
      /needs a token/.test(await stale.locator('#signin-message').textContent()));
  await stale.fill('#token', OPERATOR);
  await stale.click('#signin button[type="submit"]');
  await stale.waitForSelector('body[data-ready="true"]', {timeout: 30000});
  check(
      'signed in from the sign-in field',
      (await stale.locator('#role').textContent()) === 'operator');
  check('set_up shown on the second page', (await badgeState(stale)) === 'set_up');
  const target = confirmed.target ?? '508-1';
  const moved = await call(
      system.base, 'POST', `/api/v1/stations/${STATION}/commands`, OPERATOR,
      {command: 'search_target', target});
  check('search_target over REST', moved.status === 200, JSON.stringify(moved.body));
  await card(stale).locator('button[data-command="search_control_point"]').click();
  const notice = card(stale).locator('[data-role="notice"]');
  await until(
      'the refusal on the page', async () => (await notice.getAttribute('data-kind')) === 'error');
  const text = await notice.textContent();
  check('the 409 message is shown', /Refused: station rts-1 is in state/.test(text), text);
  await stale.close();

  // 7. A first visit whose trail reaches back to the station's first fix replays seq 1 as well
  // (the stream's since=0 replays from the first fix; only a stream without since is live only).
  const whole = await run.context.newPage();
  whole.on('pageerror', (e) => pageErrors.push(e.message));
  await whole.goto(`${system.base}/?access_token=${OPERATOR}&trail=240&trail_points=50000`);
  await whole.waitForSelector('body[data-ready="true"]', {timeout: 30000});
  const fromTheStart = await until('the whole trail on a first visit', async () => {
    const t = await trail(whole);
    return t.points > 0 ? t : null;
  }, {timeoutMs: 15000});
  check(
      'a trail that starts at the first fix comes back whole', fromTheStart.first === 1,
      `${fromTheStart.points} points from #${fromTheStart.first}`);
  await whole.close();

  // 8. The support advances: after the station's next set-up the corridor (which follows the
  // station) is drawn where GET /targets puts it, moved from where the page first drew it.
  const corridor = page.locator('#plan .region[data-target]').first();
  const drawnBefore = Number(await corridor.getAttribute('data-from-northing'));
  // The operator stopped the automatic mode above; back in it, the station tracks, sees the
  // support move (a tilt jump) and sets up again by itself.
  const resumed = await call(
      system.base, 'POST', `/api/v1/stations/${STATION}/commands`, OPERATOR, {command: 'auto'});
  check('automatic mode again', resumed.status === 200, JSON.stringify(resumed.body));
  await until('tracking again', async () => {
    const s = (await call(system.base, 'GET', `/api/v1/stations/${STATION}`, OPERATOR)).body;
    return s.state === 'tracking' ? s : null;
  }, {timeoutMs: 60000, everyMs: 250});
  const advanced =
      await fetch(`${system.simControl}/station/advance`, {method: 'POST', body: '{}'});
  check('the simulator advances the support', advanced.status === 200, String(advanced.status));
  const movedRegion = await until('the corridor moved in GET /targets', async () => {
    const t = (await call(system.base, 'GET', '/api/v1/targets', OPERATOR)).body.targets[0];
    return Math.abs(t.region.from_northing - drawnBefore) > 0.1 ? t.region : null;
  }, {timeoutMs: 90000, everyMs: 500});
  await until(
      'the page drawing the moved corridor',
      async () => Math.abs(
                      Number(await corridor.getAttribute('data-from-northing')) -
                      movedRegion.from_northing) < 1e-6,
      {timeoutMs: 15000});
  check(
      'the dashboard draws the moved corridor', true,
      `from_northing ${drawnBefore.toFixed(3)} -> ${movedRegion.from_northing.toFixed(3)}`);

  check('no script errors on the page', pageErrors.length === 0, pageErrors.join('; '));
} catch (e) {
  run.failed(e, system);
} finally {
  await run.finish(system);
}
