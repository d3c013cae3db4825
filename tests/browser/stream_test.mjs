// stream_test.mjs: the dashboard's StationStream (api/dashboard/js/stream.js) against a scripted
// fake WebSocket: where each connection replays from, the fallback after a failed replay,
// duplicates, reconnection with backoff after the newest seq, a service that started afresh, and
// the fused tracks' frames passed on apart from the fixes.

import assert from 'node:assert/strict';
import {join, resolve} from 'node:path';
import {test} from 'node:test';
import {pathToFileURL} from 'node:url';

const source = process.env.GYRORTS_SOURCE_DIR ?? resolve(import.meta.dirname, '../..');

// The browser globals stream.js and api.js touch.
const store = new Map();
globalThis.window = {
  location: {protocol: 'http:', host: '127.0.0.1:9'},
  sessionStorage: {
    getItem: (k) => (store.has(k) ? store.get(k) : null),
    setItem: (k, v) => store.set(k, String(v)),
    removeItem: (k) => store.delete(k),
  },
};
const sockets = [];
globalThis.WebSocket = class {
  constructor(url) {
    this.url = new URL(url);
    this.closed = null;
    sockets.push(this);
  }
  close(code, reason) { this.closed = {code, reason}; }
  // Test side: what the server would do.
  open() { this.onopen?.(); }
  fix(seq, target = 'T1') {
    this.onmessage?.({data: JSON.stringify({type: 'fix', station: 'S1', target, seq})});
  }
  target(seq) {
    this.onmessage?.({data: JSON.stringify({type: 'target', target: 'T1', seq, stations: ['S1']})});
  }
  drop(code, reason = '') { this.onclose?.({code, reason}); }
};
const {StationStream} =
    await import(pathToFileURL(join(source, 'api/dashboard/js/stream.js')).href);

const since = (ws) => Number(ws.url.searchParams.get('since') ?? 0);
const tick = (ms) => new Promise((r) => setTimeout(r, ms));

function make(options = {}) {
  sockets.length = 0;
  const seen = {fixes: [], targets: [], statuses: [], rewinds: 0};
  const stream = new StationStream('S1', {
    onFix: (f) => seen.fixes.push(f.seq),
    onTarget: (m) => seen.targets.push(m.seq),
    onStatus: (s) => seen.statuses.push(s),
    onRewind: () => ++seen.rewinds,
    ...options,
  });
  return {stream, seen};
}

test('the first connection replays from startSince, with the token on the URL', () => {
  store.set('gyrorts.token', 'tok');
  const {stream} = make({startSince: 41});
  stream.start();
  assert.equal(sockets.length, 1);
  assert.equal(sockets[0].url.pathname, '/api/v1/stream');
  assert.equal(sockets[0].url.searchParams.get('station'), 'S1');
  assert.equal(sockets[0].url.searchParams.get('access_token'), 'tok');
  assert.equal(since(sockets[0]), 41);
  stream.stop();
  store.clear();
});

test('no since asks for the live stream only; since 0 replays from the first fix', () => {
  const live = make({startSince: null});
  live.stream.start();
  assert.equal(sockets[0].url.searchParams.has('since'), false);
  live.stream.stop();
  const all = make({startSince: 0});
  all.stream.start();
  assert.equal(sockets[0].url.searchParams.get('since'), '0');
  all.stream.stop();
});

test('duplicates and older seqs are dropped', () => {
  const {stream, seen} = make({startSince: 10});
  stream.start();
  sockets[0].open();
  for (const s of [11, 12, 12, 11, 13]) sockets[0].fix(s);
  assert.deepEqual(seen.fixes, [11, 12, 13]);
  assert.equal(stream.lastSeq, 13);
  stream.stop();
});

test('a dropped stream reconnects after its newest seq', async () => {
  const {stream, seen} = make({startSince: 5});
  stream.start();
  sockets[0].open();
  sockets[0].fix(6);
  sockets[0].fix(7);
  sockets[0].drop(1006);
  const retry = seen.statuses.at(-1);
  assert.equal(retry.phase, 'reconnecting');
  assert.ok(retry.retryAt > Date.now(), 'a retry time in the future');
  // The first backoff is 0.5 s +-25 %.
  assert.ok(retry.retryAt - Date.now() <= 625, `backoff ${retry.retryAt - Date.now()} ms`);
  await tick(700);
  assert.equal(sockets.length, 2);
  assert.equal(since(sockets[1]), 7);
  stream.stop();
});

test('the backoff doubles while the service stays away', async () => {
  const {stream, seen} = make({startSince: 0});
  stream.start();
  const delays = [];
  for (let i = 0; i < 3; ++i) {
    const before = Date.now();
    sockets.at(-1).drop(1006);
    delays.push(seen.statuses.at(-1).retryAt - before);
    await tick(delays.at(-1) + 60);
  }
  assert.ok(delays[1] > delays[0] * 1.1 && delays[2] > delays[1] * 1.1, delays.join(' '));
  stream.stop();
});

test('a failed replay (1011) before any fix falls back to fallbackSince', async () => {
  const {stream, seen} = make({startSince: 100, fallbackSince: 900});
  stream.start();
  sockets[0].open();
  sockets[0].drop(1011, 'replay failed: no database');
  assert.equal(seen.statuses.at(-1).phase, 'degraded');
  await tick(700);
  assert.equal(since(sockets[1]), 900);
  sockets[1].open();
  assert.match(seen.statuses.at(-1).detail, /older fixes not replayed/);
  stream.stop();
});

test('thirty old seqs in a row: the service started afresh', () => {
  const {stream, seen} = make({startSince: 0});
  stream.start();
  sockets[0].open();
  sockets[0].fix(5000);
  for (let s = 1; s <= 30; ++s) sockets[0].fix(s);
  assert.equal(seen.rewinds, 1);
  sockets[0].fix(31);
  assert.deepEqual(seen.fixes, [5000, 31]);
  stream.stop();
});

test('fused-track frames go to onTarget and leave the fixes\' seq alone', () => {
  const {stream, seen} = make({startSince: 0});
  stream.start();
  sockets[0].open();
  sockets[0].fix(7);
  sockets[0].target(3);
  sockets[0].target(900);
  sockets[0].fix(8);
  assert.deepEqual(seen.fixes, [7, 8]);
  assert.deepEqual(seen.targets, [3, 900]);
  assert.equal(stream.lastSeq, 8);
  stream.stop();
});

test('stop closes the socket and schedules nothing', async () => {
  const {stream} = make({startSince: 0});
  stream.start();
  const ws = sockets[0];
  stream.stop();
  assert.equal(ws.closed.code, 1000);
  ws.drop(1000);
  await tick(700);
  assert.equal(sockets.length, 1);
});
