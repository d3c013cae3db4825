// model_test.mjs: the dashboard's Model (api/dashboard/js/model.js) on fused tracks: each update
// kept once whichever station's stream brings it, a service that numbers from 1 again, the trail
// trimmed like the stations' trails, and the availability figures kept as given.

import assert from 'node:assert/strict';
import {join, resolve} from 'node:path';
import {test} from 'node:test';
import {pathToFileURL} from 'node:url';

const source = process.env.GYRORTS_SOURCE_DIR ?? resolve(import.meta.dirname, '../..');
const {availabilityFigures, Model} =
    await import(pathToFileURL(join(source, 'api/dashboard/js/model.js')).href);

const T0 = Date.parse('2026-01-01T00:00:00Z');
function update(seq, ms, extra = {}) {
  return {
    type: 'target',
    target: 'shearer-1',
    seq,
    t: new Date(T0 + ms).toISOString(),
    northing: 100 + seq,
    easting: 200,
    height: 0,
    sigma: {northing: 0.002, easting: 0.003, height: 0.001, horizontal: 0.0036},
    stations: ['face-1', 'face-2'],
    ...extra,
  };
}

test('an update brought by two streams is kept once, an older one not at all', () => {
  const model = new Model({trailMinutes: 10, trailCap: 100});
  const kept = [];
  for (const [seq, ms] of [[1, 0], [1, 0], [2, 100], [3, 200], [2, 100], [3, 200], [4, 300]])
    kept.push(model.addTargetFix(update(seq, ms)));
  assert.deepEqual(kept, [true, false, true, true, false, false, true]);
  const track = model.fused.get('shearer-1');
  assert.deepEqual(track.points.map((p) => p.seq), [1, 2, 3, 4]);
  assert.equal(track.last.seq, 4);
  assert.ok(model.dirty.targets.has('shearer-1'));
});

test('a service that started afresh (seq from 1, later epochs) goes on with the trail', () => {
  const model = new Model({trailMinutes: 10, trailCap: 100});
  model.addTargetFix(update(5000, 0));
  assert.equal(model.addTargetFix(update(1, 60000)), true);
  assert.equal(model.addTargetFix(update(1, 60000)), false);
  assert.equal(model.addTargetFix(update(2, 60100)), true);
  assert.deepEqual(model.fused.get('shearer-1').points.map((p) => p.seq), [5000, 1, 2]);
});

test('the fused trail is trimmed in points and in time', () => {
  const capped = new Model({trailMinutes: 10, trailCap: 3});
  for (let i = 1; i <= 5; ++i) capped.addTargetFix(update(i, i * 100));
  assert.deepEqual(capped.fused.get('shearer-1').points.map((p) => p.seq), [3, 4, 5]);
  const short = new Model({trailMinutes: 1, trailCap: 100});
  short.addTargetFix(update(1, 0));
  short.addTargetFix(update(2, 30000));
  short.addTargetFix(update(3, 90000));
  assert.deepEqual(short.fused.get('shearer-1').points.map((p) => p.seq), [2, 3]);
});

test('a frame without a target, seq or epoch is ignored', () => {
  const model = new Model({trailMinutes: 10, trailCap: 100});
  assert.equal(model.addTargetFix(update(1, 0, {target: undefined})), false);
  assert.equal(model.addTargetFix(update(1.5, 0)), false);
  assert.equal(model.addTargetFix(update(1, 0, {t: 'never'})), false);
  assert.equal(model.fused.get('shearer-1'), undefined);
});

test('availability figures are kept as given and mark the target', () => {
  const model = new Model({trailMinutes: 10, trailCap: 100});
  const figures = {fused: {fraction: 0.998, longest_gap_s: 2}, stations: {}};
  model.setAvailability('shearer-1', figures);
  assert.equal(model.availability.get('shearer-1'), figures);
  assert.ok(model.dirty.targets.has('shearer-1'));
});

test('the availability answer of the service becomes the card figures', () => {
  const gap = (s) => ({start: '', end: '', duration_s: s, cause: 'occlusion', seconds: {}});
  const answer = {
    target: 'shearer-1',
    window_s: 600,
    stations: [
      {source: 'face-1', fraction: 0.9, longest_gap: gap(42.5)},
      {source: 'face-2', fraction: 1, longest_gap: null},
    ],
    fused: {source: 'fused', fraction: 0.9975, longest_gap: gap(1.5)},
  };
  assert.deepEqual(availabilityFigures(answer), {
    fused: {fraction: 0.9975, longest_gap_s: 1.5},
    stations:
        {'face-1': {fraction: 0.9, longest_gap_s: 42.5}, 'face-2': {fraction: 1, longest_gap_s: 0}},
  });
  // One station, no fused track: the station's figures only.
  assert.deepEqual(
      availabilityFigures({stations: [answer.stations[0]], fused: null}),
      {fused: null, stations: {'face-1': {fraction: 0.9, longest_gap_s: 42.5}}});
  // No fix in the window: nothing to show.
  assert.equal(availabilityFigures({stations: [], fused: null}), null);
});
