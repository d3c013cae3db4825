// session.js: the access token, the URL options and each station's stream position, kept in
// sessionStorage (per browser tab: a reload keeps them, closing the tab forgets them).

const TOKEN_KEY = 'gyrorts.token';
const SEQ_PREFIX = 'gyrorts.stream.';

function storage() {
  try {
    return window.sessionStorage;
  } catch {
    return null;  // storage disabled: the page still works, a reload just starts afresh
  }
}

// Reads the options from the URL once, moves `access_token` into sessionStorage and removes it
// from the address bar (and so from the history and from anything that logs the URL).
export function readUrlOptions() {
  const url = new URL(window.location.href);
  const params = url.searchParams;
  const token = params.get('access_token');
  if (token !== null) {
    if (token) setToken(token);
    params.delete('access_token');
    const rest = params.toString();
    window.history.replaceState(null, '', url.pathname + (rest ? `?${rest}` : '') + url.hash);
  }
  const number = (name, fallback, min, max) => {
    const v = Number(params.get(name));
    return params.has(name) && Number.isFinite(v) && v >= min && v <= max ? v : fallback;
  };
  const list = (name) => (params.get(name) ?? '').split(',').map((s) => s.trim()).filter(Boolean);
  return {
    trailMinutes: number('trail', 10, 0.1, 240),
    trailCap: Math.round(number('trail_points', 3000, 2, 50000)),
    exaggeration: number('exaggeration', 0, 0, 1e6),  // 0: chosen from the view
    stations: list('stations'),
    theme: params.get('theme') === 'light' ? 'light' : 'dark',
  };
}

export function getToken() { return storage()?.getItem(TOKEN_KEY) ?? ''; }

export function setToken(token) {
  const s = storage();
  if (!s) return;
  if (token) {
    s.setItem(TOKEN_KEY, token);
  } else {
    s.removeItem(TOKEN_KEY);
  }
}

// A station's stream position: `last` the newest seq the page has taken in, `from` the oldest seq
// its trails still show (the reload replays from there), `epoch` the server's newest seq when the
// position was saved (a smaller one later means the service started afresh).
export function loadPosition(station) {
  const raw = storage()?.getItem(SEQ_PREFIX + station);
  if (!raw) return null;
  try {
    const p = JSON.parse(raw);
    if (Number.isSafeInteger(p.last) && p.last >= 0 && Number.isSafeInteger(p.from)) return p;
  } catch {
    // a damaged entry is forgotten below
  }
  storage()?.removeItem(SEQ_PREFIX + station);
  return null;
}

export function savePosition(station, position) {
  try {
    storage()?.setItem(SEQ_PREFIX + station, JSON.stringify(position));
  } catch {
    // storage full or disabled: the next reload replays less
  }
}

export function forgetPosition(station) { storage()?.removeItem(SEQ_PREFIX + station); }

export function forgetAllPositions() {
  const s = storage();
  if (!s) return;
  const keys = [];
  for (let i = 0; i < s.length; ++i) {
    const k = s.key(i);
    if (k && k.startsWith(SEQ_PREFIX)) keys.push(k);
  }
  keys.forEach((k) => s.removeItem(k));
}
