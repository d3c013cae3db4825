// model.js: what the page knows (stations, control points, targets, trails, fused tracks,
// availability, events) and what changed since the last frame; the stream and REST callbacks
// write here, the renderer reads.

const RATE_WINDOW_MS = 10000;  // fix rate over the last 10 s of measurement epochs
const STALE_MS = 3000;         // no fix for this long: the rate shows 0
const EVENT_CAP = 200;
const LATENCY_SAMPLES = 40;

// Station colours in the order the stations come; amber and yellow last: they are the corridors'
// and the warnings' colours.
export const PALETTE = ['#38bdf8', '#f472b6', '#34d399', '#a78bfa', '#f59e0b', '#facc15'];

export function trailKey(station, target) { return `${station}/${target}`; }

// Whether a fused-track frame is one the page has not taken in yet: every station's stream brings
// the same frame once. Newer seq, or a later epoch (the seq starts at 1 again when the service
// restarts).
export function isNewTargetFix(last, msg) {
  if (!last) return true;
  return msg.seq > last.seq || Date.parse(msg.t) > last.t;
}

function median(values) {
  if (!values.length) return NaN;
  const s = [...values].sort((a, b) => a - b);
  const m = s.length >> 1;
  return s.length % 2 ? s[m] : (s[m - 1] + s[m]) / 2;
}

// The figures a target card shows from the service's availability answer
// (GET /targets/{id}/availability, docs/api.md): {fused, stations: {id: ...}}, each
// {fraction, longest_gap_s}; null when the answer has no source (no fix in the window).
export function availabilityFigures(answer) {
  const figure = (source) => ({
    fraction: Number(source.fraction),
    longest_gap_s: source.longest_gap ? Number(source.longest_gap.duration_s) : 0,
  });
  const stations = {};
  for (const s of answer?.stations ?? []) stations[s.source] = figure(s);
  const fused = answer?.fused ? figure(answer.fused) : null;
  if (!fused && !Object.keys(stations).length) return null;
  return {fused, stations};
}

export class Model {
  constructor({trailMinutes, trailCap}) {
    this.trailMs = trailMinutes * 60000;
    this.trailCap = trailCap;
    this.stations = new Map();
    this.controlPoints = [];
    this.targets = new Map();
    this.trails = new Map();
    this.fused = new Map();         // target id -> {target, points, last}: the fused tracks
    this.availability = new Map();  // target id -> figures, once the service gives them
    this.events = [];
    this.health = null;
    this.publishLatency = NaN;  // s, from the service's histogram
    this.dirty = {
      plan: true,
      stations: new Set(),
      targets: new Set(),
      events: true,
      header: true,
      layout: true
    };
  }

  station(id) {
    let s = this.stations.get(id);
    if (!s) {
      s = {
        id,
        color: PALETTE[this.stations.size % PALETTE.length],
        state: 'disconnected',
        automatic: false,
        target: null,
        setup: null,
        instrument: null,
        lastFix: null,
        fixCount: 0,
        epochs: [],
        lastArrival: 0,
        latencies: [],
        stream: {phase: 'idle', detail: '', retryAt: 0},
        notice: null,
        busy: false,
      };
      this.stations.set(id, s);
      this.dirty.layout = true;
    }
    return s;
  }

  markStation(id) { this.dirty.stations.add(id); }

  setStationView(view) {
    const s = this.station(view.id);
    s.state = view.state;
    s.automatic = Boolean(view.automatic);
    s.target = view.target ?? null;
    s.setup = view.setup ?? null;
    s.instrument = view.instrument ?? null;
    s.calibration = view.calibration ?? null;
    if (view.last_fix && (!s.lastFix || view.last_fix.seq > s.lastFix.seq))
      s.lastFix = view.last_fix;
    this.markStation(s.id);
    this.dirty.plan = true;
    this.dirty.header = true;
  }

  setControlPoints(list) {
    this.controlPoints = list;
    this.dirty.plan = true;
  }

  setTargets(list) {
    this.targets = new Map(list.map((t) => [t.id, t]));
    this.dirty.plan = true;
  }

  // A fix from the stream; `live` false for a replayed one (it says nothing of the latency).
  addFix(fix, now = Date.now(), live = true) {
    const s = this.station(fix.station);
    const t = Date.parse(fix.t);
    if (!s.lastFix || fix.seq > s.lastFix.seq) s.lastFix = fix;
    s.fixCount += 1;
    s.lastArrival = now;
    s.epochs.push(t);
    while (s.epochs.length > 1 && s.epochs[0] < t - RATE_WINDOW_MS) s.epochs.shift();
    if (s.epochs.length > 1000) s.epochs.splice(0, s.epochs.length - 1000);
    const age = now - t;
    if (live && age >= 0 && age < 30000) {
      s.latencies.push(age);
      if (s.latencies.length > LATENCY_SAMPLES) s.latencies.shift();
    }
    const key = trailKey(fix.station, fix.target);
    let trail = this.trails.get(key);
    if (!trail) {
      trail = {key, station: fix.station, target: fix.target, points: []};
      this.trails.set(key, trail);
    }
    trail.points.push({
      seq: fix.seq,
      t,
      n: fix.northing,
      e: fix.easting,
      sn: fix.sigma?.northing ?? 0,
      se: fix.sigma?.easting ?? 0,
      q: fix.quality?.length ? fix.quality.join(',') : '',
    });
    this.trimTrail(trail);
    this.markStation(s.id);
    this.dirty.plan = true;
  }

  // A fused-track frame ({"type": "target", ...}, docs/api.md "Fused tracks") from any station's
  // stream; answers false for one already taken in (it comes once per open stream).
  addTargetFix(msg) {
    if (typeof msg.target !== 'string' || !Number.isSafeInteger(msg.seq)) return false;
    const t = Date.parse(msg.t);
    if (!Number.isFinite(t)) return false;
    let track = this.fused.get(msg.target);
    if (!track) {
      track = {target: msg.target, points: [], last: null, lastT: 0};
      this.fused.set(msg.target, track);
    }
    const newest = track.last ? {seq: track.last.seq, t: track.lastT} : null;
    if (!isNewTargetFix(newest, msg)) return false;
    track.last = msg;
    track.lastT = t;
    track.points.push({
      seq: msg.seq,
      t,
      n: msg.northing,
      e: msg.easting,
      sn: msg.sigma?.northing ?? 0,
      se: msg.sigma?.easting ?? 0,
    });
    this.trimTrail(track);
    this.dirty.targets.add(msg.target);
    this.dirty.plan = true;
    return true;
  }

  // The availability figures of a target: {fused: {fraction, longest_gap_s}, stations: {id:
  // {fraction, longest_gap_s}}} (fraction 0..1 of the time with a fix of horizontal σ ≤ 1 cm).
  setAvailability(target, figures) {
    this.availability.set(target, figures);
    this.dirty.targets.add(target);
  }

  trimTrail(trail) {
    const pts = trail.points;
    const newest = pts[pts.length - 1].t;
    let drop = Math.max(0, pts.length - this.trailCap);
    while (drop < pts.length - 1 && pts[drop].t < newest - this.trailMs) ++drop;
    if (drop > 0) pts.splice(0, drop);
  }

  // Drops every trail of a station (the service started afresh).
  forgetTrails(station) {
    for (const [key, trail] of this.trails)
      if (trail.station === station) this.trails.delete(key);
    this.dirty.plan = true;
  }

  // The oldest seq a station's trails still show (0: none).
  trailFromSeq(station) {
    let from = 0;
    for (const trail of this.trails.values()) {
      if (trail.station !== station || !trail.points.length) continue;
      const first = trail.points[0].seq;
      if (!from || first < from) from = first;
    }
    return from;
  }

  trailPointCount() {
    let n = 0;
    for (const trail of this.trails.values()) n += trail.points.length;
    return n;
  }

  addStateMessage(msg) {
    const s = this.station(msg.station);
    const before = s.state;
    const changed = before !== msg.state;
    s.state = msg.state;
    const reason = msg.reason ?? '';
    // An instruction comes twice, as the command ("accept") and as the change it made
    // ("accept (auto)"), microseconds apart: one row says it all.
    const prev = this.events[0];
    if (prev && prev.station === msg.station && prev.state === msg.state &&
        Math.abs(Date.parse(prev.t) - Date.parse(msg.t)) < 50 &&
        (reason.startsWith(prev.reason) || prev.reason.startsWith(reason))) {
      if (reason.length > prev.reason.length) prev.reason = reason;
      this.dirty.events = true;
    } else {
      this.addEvent({
        ...msg,
        reason,
        from: changed ? before : undefined,
        kind: changed ? 'state_change' : 'event'
      });
    }
    this.markStation(s.id);
    this.dirty.plan = true;
    this.dirty.header = true;
  }

  addEvent(e) {
    this.events.unshift(e);
    if (this.events.length > EVENT_CAP) this.events.length = EVENT_CAP;
    this.dirty.events = true;
  }

  // Fixes per second over the last 10 s of epochs, 0 when the station has gone quiet.
  fixRate(s, now = Date.now()) {
    if (s.epochs.length < 2 || now - s.lastArrival > STALE_MS) return 0;
    const span = s.epochs[s.epochs.length - 1] - s.epochs[0];
    return span > 0 ? ((s.epochs.length - 1) * 1000) / span : 0;
  }

  pageLatency(s) { return median(s.latencies); }
}
