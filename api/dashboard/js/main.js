// main.js: the dashboard's wiring: sign-in, REST loads, one stream per station, polling of health
// and metrics, keyboard, and one requestAnimationFrame loop that draws whatever changed.

import * as api from './api.js';
import {humanState} from './commands.js';
import {duration} from './format.js';
import {availabilityFigures, Model} from './model.js';
import {EventLog, StationCard, TargetCard} from './panels.js';
import {PlanView} from './plan.js';
import * as session from './session.js';
import {StationStream} from './stream.js';

const opts = session.readUrlOptions();
document.documentElement.dataset.theme = opts.theme;
const model = new Model(opts);
const plan = new PlanView(document.getElementById('plan'), model, opts);
const events = new EventLog(document.getElementById('events'));
const REWIND_MARGIN = 100;
const cards = new Map();
const targetCards = new Map();
const streams = new Map();
let role = 'anonymous';
const $ = (sel) => document.querySelector(sel);

function setPill(node, text, kind) {
  node.textContent = text;
  node.className = `pill ${kind}`;
  node.dataset.kind = kind;
}

// --- sign-in ---------------------------------------------------------------------------------
function showSignIn(message) {
  $('#signin-message').textContent = message ?? '';
  $('#signin').hidden = false;
  $('#signed-in').hidden = true;
}

function showSignedIn() {
  $('#signin').hidden = true;
  $('#signed-in').hidden = false;
  setPill($('#role'), role, role === 'operator' ? 'ok' : 'info');
}

$('#signin').addEventListener('submit', (ev) => {
  ev.preventDefault();
  const token = $('#token').value.trim();
  if (!token) return;
  session.setToken(token);
  window.location.reload();
});

$('#signout').addEventListener('click', () => {
  session.setToken('');
  window.location.reload();
});

// --- loading ---------------------------------------------------------------------------------
async function load() {
  let stations;
  try {
    stations = await api.getStations();
  } catch (e) {
    if (e.status === 401) {
      showSignIn(
          session.getToken() ? 'The service refused this token.' :
                               'This service needs a token to read.');
      if (session.getToken()) session.setToken('');
      return;  // signing in reloads the page
    }
    $('#plan-status').textContent = `cannot load the stations: ${e.message}; retrying`;
    setTimeout(load, 5000);
    return;
  }
  $('#plan-status').textContent = '';
  if (opts.stations.length) stations = stations.filter((s) => opts.stations.includes(s.id));
  const [cps, targets] = await Promise.allSettled([api.getControlPoints(), api.getTargets()]);
  if (cps.status === 'fulfilled') model.setControlPoints(cps.value);
  if (targets.status === 'fulfilled') model.setTargets(targets.value);
  try {
    role = stations.length ? await api.probeRole(stations[0].id) : 'anonymous';
  } catch {
    role = 'anonymous';
  }
  if (role === 'anonymous')
    showSignIn('Anonymous reading: sign in to give commands.');
  else
    showSignedIn();
  for (const view of stations) startStation(view);
  loadEvents(stations.map((s) => s.id));
  pollAvailability();
  document.body.dataset.ready = 'true';
}

function startStation(view) {
  model.setStationView(view);
  const s = model.station(view.id);
  const card = new StationCard(s, {onCommand: command});
  cards.set(view.id, card);
  $('#stations').appendChild(card.node);
  const serverLast = view.last_fix?.seq ?? 0;
  let pos = session.loadPosition(view.id);
  if (pos && pos.last > serverLast) {
    session.forgetPosition(view.id);  // the service started afresh: its seqs went back
    pos = null;
  }
  let since = null;  // live only
  let fallback = serverLast;
  if (pos) {
    since = Math.max(0, pos.from - 1);  // the whole trail again (0: from the first fix)
    fallback = pos.last;
  } else if (serverLast > 0) {
    since = Math.max(0, serverLast - opts.trailCap);  // show the recent trail at once
  }
  const stream = new StationStream(view.id, {
    startSince: since,
    fallbackSince: fallback,
    onFix: (fix, live) => model.addFix(fix, Date.now(), live),
    // Every station's stream brings each fused-track frame: the model keeps the first.
    onTarget: (msg) => model.addTargetFix(msg),
    onState: (msg) => {
      model.addStateMessage(msg);
      refreshStation(msg.station);
      // A new set-up: the corridors that follow the station have moved with it.
      if (msg.state === 'set_up')
        api.getTargets().then((list) => model.setTargets(list)).catch(() => {});
    },
    onRewind: () => {
      model.forgetTrails(view.id);
      session.forgetPosition(view.id);
      model.addEvent({
        t: new Date().toISOString(),
        station: view.id,
        state: s.state,
        kind: 'event',
        reason: 'the service started afresh: trail cleared'
      });
    },
    onStatus: (st) => {
      s.stream = st;
      model.markStation(view.id);
      model.dirty.header = true;
      if (st.phase === 'reconnecting') refreshStation(view.id);
    },
  });
  streams.set(view.id, stream);
  stream.start();
}

async function loadEvents(ids) {
  const results = await Promise.allSettled(ids.map((id) => api.getEvents(id, 30)));
  const failed = results.find((r) => r.status === 'rejected');
  if (failed) {
    const e = failed.reason;
    events.setStatus(
        e.code === 'db_unavailable' ?
            'Event history unavailable: the database is away. Live events below.' :
            `Event history unavailable: ${e.message}`,
        'warn');
  } else {
    events.setStatus('');
  }
  const all = results.flatMap((r) => (r.status === 'fulfilled' ? r.value : []));
  all.sort((a, b) => Date.parse(a.t) - Date.parse(b.t));
  for (const e of all) model.addEvent(e);
}

const refreshTimers = new Map();
function refreshStation(id) {
  clearTimeout(refreshTimers.get(id));
  refreshTimers.set(id, setTimeout(async () => {
                      try {
                        const view = await api.getStation(id);
                        const stream = streams.get(id);
                        const last = view.last_fix?.seq ?? 0;
                        // A service that started afresh numbers from 1 again (a few fixes of
                        // margin: the stream may be ahead of this answer).
                        if (stream && stream.lastSeq > last + REWIND_MARGIN) {
                          model.forgetTrails(id);
                          session.forgetPosition(id);
                          model.station(id).lastFix = null;
                          stream.resetPosition(0);
                          stream.restart();
                        }
                        model.setStationView(view);
                      } catch {
                        // the health pill already says the service is away
                      }
                    }, 250));
}

// --- commands --------------------------------------------------------------------------------
async function command(id, cmd, target) {
  const s = model.station(id);
  const card = cards.get(id);
  s.busy = true;
  model.markStation(id);
  card.showNotice(`${cmd.replaceAll('_', ' ')}…`, 'info');
  try {
    const res = await api.sendCommand(id, cmd, target);
    s.state = res.state;
    if (cmd === 'auto' || cmd === 'manual') s.automatic = cmd === 'auto';
    card.showNotice(`${cmd.replaceAll('_', ' ')}: now ${humanState(res.state)}`, 'ok');
  } catch (e) {
    const why = e.status === 409 ? `Refused: ${e.message}` : `${e.code}: ${e.message}`;
    card.showNotice(why, 'error');
  } finally {
    s.busy = false;
    model.markStation(id);
    model.dirty.plan = true;
    refreshStation(id);
  }
}

// --- polling ---------------------------------------------------------------------------------
const AVAILABILITY_WINDOW_MS = 3600000;  // the last hour

// Each target's availability over the last hour, or since its first fix when that is later (a
// service that started a few minutes ago is judged on those minutes); without a database (503) or
// fixes the card shows none.
async function pollAvailability() {
  const hour = new Date(Date.now() - AVAILABILITY_WINDOW_MS).toISOString();
  await Promise.allSettled([...model.targets.keys()].map(async (id) => {
    const from = await api.getFirstFixTime(id, hour);
    if (!from) return;
    const answer = await api.getAvailability(id, from);
    const figures = availabilityFigures(answer);
    if (figures)
      model.setAvailability(id, {...figures, from: answer.from, window_s: answer.window_s});
  }));
}

async function pollHealth() {
  try {
    const h = await api.getHealth();
    model.health = h;
    setPill($('#service'), 'service reachable', 'ok');
    setPill(
        $('#database'),
        h.database.up ? 'database up' : `database away (queue ${h.database.queue_depth})`,
        h.database.up ? 'ok' : 'warn');
  } catch (e) {
    model.health = null;
    setPill($('#service'), `service unreachable (${e.message})`, 'error');
    setPill($('#database'), 'database ?', 'info');
  }
}

let lastLatency = null;
async function pollMetrics() {
  if (!streams.size) return;
  try {
    const m = api.parseMetrics(await api.getMetrics());
    const sum = m.gyrorts_fix_latency_seconds_sum?.[0]?.value;
    const count = m.gyrorts_fix_latency_seconds_count?.[0]?.value;
    if (Number.isFinite(sum) && Number.isFinite(count)) {
      if (lastLatency && count > lastLatency.count) {
        model.publishLatency = (sum - lastLatency.sum) / (count - lastLatency.count);
      }
      lastLatency = {sum, count};
    }
  } catch {
    model.publishLatency = NaN;
  }
  model.dirty.header = true;
}

function savePositions() {
  for (const [id, stream] of streams) {
    if (!stream.lastSeq) continue;
    session.savePosition(
        id, {last: stream.lastSeq, from: model.trailFromSeq(id) || stream.lastSeq});
  }
}

// --- drawing ---------------------------------------------------------------------------------
// A target's card, made when its first fused update or its availability comes.
function targetCard(id) {
  let card = targetCards.get(id);
  if (!card) {
    card = new TargetCard(id);
    targetCards.set(id, card);
    $('#targets').appendChild(card.node);
  }
  return card;
}

function renderHeader() {
  const phases = [...model.stations.values()].map((s) => s.stream.phase);
  const live = phases.filter((p) => p === 'live').length;
  const kind = !phases.length ? 'info' : live === phases.length ? 'ok' : live ? 'warn' : 'error';
  setPill($('#streams'), `streams ${live}/${phases.length} live`, kind);
  $('#latency').textContent = Number.isFinite(model.publishLatency) ?
      `publish latency ${duration(model.publishLatency * 1000)}` :
      'publish latency —';
  const n = model.trailPointCount();
  const info = $('#trail-info');
  info.textContent = `trail ${opts.trailMinutes} min · ${n} points`;
  info.dataset.points = String(n);
}

function frame() {
  const now = Date.now();
  const targets = [...model.targets.keys()];
  if (model.dirty.plan) {
    plan.render();
    model.dirty.plan = false;
  }
  for (const id of model.dirty.stations)
    cards.get(id)?.update(model.station(id), model, role, targets, now);
  for (const id of model.dirty.targets) targetCard(id).update(model, now);
  model.dirty.targets.clear();
  if (model.dirty.stations.size) model.dirty.header = true;
  model.dirty.stations.clear();
  if (model.dirty.events) {
    events.render(model.events);
    model.dirty.events = false;
  }
  if (model.dirty.header) {
    renderHeader();
    model.dirty.header = false;
  }
  requestAnimationFrame(frame);
}

// --- keyboard --------------------------------------------------------------------------------
document.addEventListener('keydown', (ev) => {
  if (ev.target instanceof HTMLInputElement || ev.target instanceof HTMLSelectElement) return;
  if (ev.ctrlKey || ev.metaKey || ev.altKey) return;
  const step = 60;
  const actions = {
    f: () => plan.resetView(),
    '+': () => plan.zoom(1.25),
    '=': () => plan.zoom(1.25),
    '-': () => plan.zoom(0.8),
    ArrowLeft: () => plan.pan(step, 0),
    ArrowRight: () => plan.pan(-step, 0),
    ArrowUp: () => plan.pan(0, step),
    ArrowDown: () => plan.pan(0, -step),
    e: () => {
      plan.showEllipses = !plan.showEllipses;
      model.dirty.plan = true;
    },
    '?': () => ($('#help').hidden = !$('#help').hidden),
    Escape: () => ($('#help').hidden = true),
  };
  const act = actions[ev.key] ?? actions[ev.key.toLowerCase()];
  if (act) {
    act();
    ev.preventDefault();
  }
});
$('#help-button').addEventListener('click', () => ($('#help').hidden = !$('#help').hidden));
$('#fit-button').addEventListener('click', () => plan.resetView());

window.addEventListener('pagehide', savePositions);
setInterval(savePositions, 1000);
setInterval(() => {
  for (const id of model.stations.keys()) model.markStation(id);  // rate staleness, countdowns
  for (const id of targetCards.keys()) model.dirty.targets.add(id);
}, 1000);
setInterval(pollHealth, 5000);
setInterval(pollAvailability, 30000);
setInterval(pollMetrics, 5000);
setInterval(() => model.stations.forEach((s) => refreshStation(s.id)), 15000);
// For diagnostics from the browser console and for tests/browser/render_bench.mjs.
window.gyrorts = Object.freeze({model, plan, streams, pollAvailability});
pollHealth();
load().then(pollMetrics);
requestAnimationFrame(frame);
