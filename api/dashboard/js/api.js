// api.js: the REST calls the page makes (docs/api.md), with the bearer token and the server's
// error form {"error": {"code", "message"}} turned into an ApiError.

import {getToken} from './session.js';

export const BASE = '/api/v1';

export class ApiError extends Error {
  constructor(status, code, message) {
    super(message || code || `HTTP ${status}`);
    this.status = status;
    this.code = code || (status === 0 ? 'network' : `http_${status}`);
  }
}

async function request(method, path, body, {timeoutMs = 10000} = {}) {
  const headers = {Accept: 'application/json'};
  const token = getToken();
  if (token) headers.Authorization = `Bearer ${token}`;
  if (body !== undefined) headers['Content-Type'] = 'application/json';
  const controller = new AbortController();
  const timer = setTimeout(() => controller.abort(), timeoutMs);
  let res;
  try {
    res = await fetch(BASE + path, {
      method,
      headers,
      body: body === undefined ? undefined : JSON.stringify(body),
      cache: 'no-store',
      signal: controller.signal,
    });
  } catch (e) {
    throw new ApiError(
        0, 'network', e.name === 'AbortError' ? 'no answer in time' : 'service unreachable');
  } finally {
    clearTimeout(timer);
  }
  const text = await res.text();
  const type = res.headers.get('Content-Type') ?? '';
  let data = text;
  if (type.includes('json') && text) {
    try {
      data = JSON.parse(text);
    } catch {
      throw new ApiError(res.status, 'bad_reply', 'the service sent invalid JSON');
    }
  }
  if (!res.ok) {
    const err = data && typeof data === 'object' ? data.error : null;
    throw new ApiError(res.status, err?.code, err?.message);
  }
  return data;
}

export const getHealth = () => request('GET', '/health');
export const getStations = () => request('GET', '/stations').then((d) => d.stations ?? []);
export const getStation = (id) => request('GET', `/stations/${encodeURIComponent(id)}`);
export const getControlPoints = () =>
    request('GET', '/control_points').then((d) => d.control_points ?? []);
export const getTargets = () => request('GET', '/targets').then((d) => d.targets ?? []);
// The epoch of a target's first stored fix since `from` (an ISO 8601 time), or null.
export const getFirstFixTime = (target, from) =>
    request(
        'GET',
        `/tracks?target=${encodeURIComponent(target)}&from=${encodeURIComponent(from)}&limit=1`)
        .then((d) => d.fixes?.[0]?.t ?? null);
// The availability of a target since `from` (an ISO 8601 time), docs/analysis.md.
export const getAvailability = (target, from) => request(
    'GET', `/targets/${encodeURIComponent(target)}/availability?from=${encodeURIComponent(from)}`);
export const getEvents = (id, limit = 30) =>
    request('GET', `/stations/${encodeURIComponent(id)}/events?limit=${limit}`)
        .then(
            (d) => d.events ?? [],
        );
export const getMetrics = () => request('GET', '/metrics');

// POST /stations/{id}/commands; answers {"station", "command", "state"}.
export function sendCommand(id, command, target) {
  const body = {command};
  if (target) body.target = target;
  return request('POST', `/stations/${encodeURIComponent(id)}/commands`, body);
}

// Gyro calibrations (docs/api.md, "Gyro calibrations").
export const startCalibration = (id, runs) =>
    request('POST', `/stations/${encodeURIComponent(id)}/gyro_calibrations`, {runs});
export const getCalibrations = (id) =>
    request('GET', `/stations/${encodeURIComponent(id)}/gyro_calibrations`)
        .then((d) => d.gyro_calibrations ?? []);
export const acceptCalibration = (id, n) => request(
    'POST',
    `/stations/${encodeURIComponent(id)}/gyro_calibrations/${encodeURIComponent(n)}/accept`);

// The token's role, found without side effects: an empty command body is refused as malformed
// (400) after the access check, so an operator gets 400 and a viewer 403. Answers 'operator',
// 'viewer', 'anonymous' (no token) or throws ApiError (401 for an unknown token).
export async function probeRole(stationId) {
  if (!getToken()) return 'anonymous';
  try {
    await request('POST', `/stations/${encodeURIComponent(stationId)}/commands`, {});
    return 'operator';  // not expected: the server refuses an empty command
  } catch (e) {
    if (!(e instanceof ApiError)) throw e;
    if (e.status === 400 || e.status === 422) return 'operator';
    if (e.status === 403) return 'viewer';
    throw e;
  }
}

// The URL of the stream of one station, replaying the fixes after `since` (0: from the first;
// null: live only).
export function streamUrl(station, since) {
  const proto = window.location.protocol === 'https:' ? 'wss:' : 'ws:';
  const q = new URLSearchParams({station});
  if (since !== null && since !== undefined) q.set('since', String(since));
  const token = getToken();
  if (token) q.set('access_token', token);
  return `${proto}//${window.location.host}${BASE}/stream?${q}`;
}

// The Prometheus text as {name: [{labels, value}]}, for the few series the page shows.
export function parseMetrics(text) {
  const out = {};
  for (const line of String(text).split('\n')) {
    if (!line || line.startsWith('#')) continue;
    const m = /^([a-zA-Z_:][\w:]*)(\{([^}]*)\})?\s+(\S+)/.exec(line);
    if (!m) continue;
    const labels = {};
    for (const pair of (m[3] ?? '').matchAll(/(\w+)="((?:[^"\\]|\\.)*)"/g))
      labels[pair[1]] = pair[2];
    (out[m[1]] ??= []).push({labels, value: Number(m[4])});
  }
  return out;
}
