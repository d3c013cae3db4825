// format.js: numbers, times and small DOM helpers shared by the views.

export const SVG_NS = 'http://www.w3.org/2000/svg';

export function el(tag, attrs = {}, text) {
  const node = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (v === undefined || v === null || v === false) continue;
    if (k === 'class')
      node.className = v;
    else
      node.setAttribute(k, v === true ? '' : String(v));
  }
  if (text !== undefined) node.textContent = text;
  return node;
}

export function svg(tag, attrs = {}, text) {
  const node = document.createElementNS(SVG_NS, tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (v !== undefined && v !== null) node.setAttribute(k, String(v));
  }
  if (text !== undefined) node.textContent = text;
  return node;
}

// Grid coordinates with mm resolution: 3787643.1786 -> "3 787 643.179".
export function coord(v, digits = 3) {
  if (!Number.isFinite(v)) return '—';
  const [int, frac] = Math.abs(v).toFixed(digits).split('.');
  const grouped = int.replace(/\B(?=(\d{3})+(?!\d))/g, '\u2009');
  return (v < 0 ? '\u2212' : '') + grouped + (frac ? `.${frac}` : '');
}

// Metres to millimetres: 0.0035 -> "3.5".
export function mm(v, digits = 1) { return Number.isFinite(v) ? (v * 1000).toFixed(digits) : '—'; }

export function fixed(v, digits = 1) { return Number.isFinite(v) ? v.toFixed(digits) : '—'; }

// Milliseconds as "12 ms", "1.4 s".
export function duration(ms) {
  if (!Number.isFinite(ms)) return '—';
  if (ms < 1000) return `${Math.round(ms)} ms`;
  if (ms < 60000) return `${(ms / 1000).toFixed(1)} s`;
  return `${Math.floor(ms / 60000)} min ${Math.round((ms % 60000) / 1000)} s`;
}

// "2024-05-01T08:30:00.123456Z" -> "08:30:00.123" (UTC, as the service writes it).
export function clock(iso) {
  if (!iso) return '—';
  const m = /T(\d\d:\d\d:\d\d(?:\.\d{1,3})?)/.exec(iso);
  return m ? m[1] : iso;
}

// The largest of 1, 2, 5 x 10^k not above `v`.
export function niceFloor(v) {
  if (!(v > 0)) return 1;
  const p = 10 ** Math.floor(Math.log10(v));
  const f = v / p;
  return (f >= 5 ? 5 : f >= 2 ? 2 : 1) * p;
}

// The smallest of 1, 2, 5 x 10^k not below `v`.
export function niceCeil(v) {
  const f = niceFloor(v);
  if (f >= v) return f;
  const p = 10 ** Math.floor(Math.log10(f));
  const m = f / p;
  return (m === 1 ? 2 : m === 2 ? 5 : 10) * p;
}

// Metres as "50 m", "500 mm", "1.2 km".
export function length(m) {
  if (m >= 1000) return `${+ (m / 1000).toFixed(2)} km`;
  if (m >= 1) return `${+ m.toFixed(2)} m`;
  return `${+ (m * 1000).toFixed(1)} mm`;
}
