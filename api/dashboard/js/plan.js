// plan.js: the plan view of the face in grid coordinates (SVG, northing up, easting right):
// grid, target corridors, control points, stations, lines of sight, trails, fused tracks, error
// ellipses, markers, north arrow, scale bar. World coordinates are turned into pixels here, in
// double precision.

import {coord, length, mm, niceCeil, niceFloor, svg} from './format.js';

const MIN_SPAN_M = 20;
const ELLIPSE_PX = 16;      // the largest sigma of the latest fixes is drawn about this big
const TRAIL_ELLIPSES = 24;  // faint ellipses along each trail at most

export class PlanView {
  constructor(root, model, {exaggeration = 0} = {}) {
    this.root = root;
    this.model = model;
    this.fixedExaggeration = exaggeration;
    this.exaggeration = exaggeration || 100;
    this.showEllipses = true;
    this.auto = true;  // follow the content until the operator pans or zooms
    this.view = {n: 0, e: 0, scale: 1};
    this.width = 800;
    this.height = 500;
    this.layers = {};
    for (const name
             of ['grid', 'regions', 'statics', 'sight', 'trails', 'ellipses', 'markers',
                 'overlay']) {
      this.layers[name] = svg('g', {class: `layer-${name}`});
      root.appendChild(this.layers[name]);
    }
    this.resize();
    new ResizeObserver(() => {
      this.resize();
      this.model.dirty.plan = true;
    }).observe(root);
    this.bindPointer();
  }

  resize() {
    const r = this.root.getBoundingClientRect();
    this.width = Math.max(200, r.width);
    this.height = Math.max(200, r.height);
    this.root.setAttribute('viewBox', `0 0 ${this.width} ${this.height}`);
  }

  x(e) { return this.width / 2 + (e - this.view.e) * this.view.scale; }

  y(n) { return this.height / 2 - (n - this.view.n) * this.view.scale; }

  // Everything that should be in view: [minE, minN, maxE, maxN] or null.
  bounds() {
    const b = [Infinity, Infinity, -Infinity, -Infinity];
    const add = (e, n) => {
      if (!Number.isFinite(e) || !Number.isFinite(n)) return;
      b[0] = Math.min(b[0], e);
      b[1] = Math.min(b[1], n);
      b[2] = Math.max(b[2], e);
      b[3] = Math.max(b[3], n);
    };
    for (const cp of this.model.controlPoints) add(cp.easting, cp.northing);
    for (const t of this.model.targets.values()) {
      if (t.region) {
        add(t.region.from_easting, t.region.from_northing);
        add(t.region.to_easting, t.region.to_northing);
      }
      if (t.expected) add(t.expected.easting, t.expected.northing);
    }
    for (const s of this.model.stations.values())
      if (s.setup) add(s.setup.easting, s.setup.northing);
    for (const trail of this.model.trails.values()) {
      const p = trail.points[trail.points.length - 1];
      if (p) add(p.e, p.n);
    }
    for (const track of this.model.fused.values()) {
      const p = track.points[track.points.length - 1];
      if (p) add(p.e, p.n);
    }
    return Number.isFinite(b[0]) ? b : null;
  }

  fit() {
    const b = this.bounds();
    if (!b) return;
    const spanE = Math.max(MIN_SPAN_M, b[2] - b[0]);
    const spanN = Math.max(MIN_SPAN_M, b[3] - b[1]);
    this.view = {
      e: (b[0] + b[2]) / 2,
      n: (b[1] + b[3]) / 2,
      scale: Math.min((this.width - 120) / spanE, (this.height - 110) / spanN),
    };
  }

  // In automatic mode, refit when something leaves the view or the content shrank a lot.
  follow() {
    if (!this.auto) return;
    const b = this.bounds();
    if (!b) return;
    const margin = 40;
    const inside = this.x(b[0]) > margin && this.x(b[2]) < this.width - margin &&
        this.y(b[3]) > margin && this.y(b[1]) < this.height - margin;
    const used = Math.max(
        ((b[2] - b[0]) * this.view.scale) / this.width,
        ((b[3] - b[1]) * this.view.scale) / this.height,
    );
    if (!inside || used < 0.45) this.fit();
  }

  zoom(factor, px = this.width / 2, py = this.height / 2) {
    const e = this.view.e + (px - this.width / 2) / this.view.scale;
    const n = this.view.n - (py - this.height / 2) / this.view.scale;
    const scale = Math.min(5000, Math.max(0.01, this.view.scale * factor));
    this.view = {
      scale,
      e: e - (px - this.width / 2) / scale,
      n: n + (py - this.height / 2) / scale
    };
    this.auto = false;
    this.model.dirty.plan = true;
  }

  pan(dxPx, dyPx) {
    this.view.e -= dxPx / this.view.scale;
    this.view.n += dyPx / this.view.scale;
    this.auto = false;
    this.model.dirty.plan = true;
  }

  resetView() {
    this.auto = true;
    this.fit();
    this.model.dirty.plan = true;
  }

  bindPointer() {
    let drag = null;
    this.root.addEventListener('wheel', (ev) => {
      ev.preventDefault();
      const r = this.root.getBoundingClientRect();
      this.zoom(ev.deltaY < 0 ? 1.2 : 1 / 1.2, ev.clientX - r.left, ev.clientY - r.top);
    }, {passive: false});
    this.root.addEventListener('pointerdown', (ev) => {
      drag = {x: ev.clientX, y: ev.clientY};
      this.root.setPointerCapture(ev.pointerId);
    });
    this.root.addEventListener('pointermove', (ev) => {
      if (!drag) return;
      this.pan(ev.clientX - drag.x, ev.clientY - drag.y);
      drag = {x: ev.clientX, y: ev.clientY};
    });
    const end = () => (drag = null);
    this.root.addEventListener('pointerup', end);
    this.root.addEventListener('pointercancel', end);
    this.root.addEventListener('dblclick', () => this.resetView());
  }

  // The ellipse exaggeration: fixed by the URL, or a 1-2-5 step that draws the largest sigma of
  // the latest fixes about ELLIPSE_PX big (kept until it is off by more than a factor of 2.5).
  chooseExaggeration() {
    if (this.fixedExaggeration) return this.fixedExaggeration;
    let sigma = 0;
    for (const trail of [...this.model.trails.values(), ...this.model.fused.values()]) {
      const p = trail.points[trail.points.length - 1];
      if (p) sigma = Math.max(sigma, p.sn, p.se);
    }
    if (!(sigma > 0)) return this.exaggeration;
    const ideal = Math.max(1, niceFloor(ELLIPSE_PX / (sigma * this.view.scale)));
    const ratio = ideal / this.exaggeration;
    if (ratio > 2.5 || ratio < 0.4) this.exaggeration = ideal;
    return this.exaggeration;
  }

  render() {
    this.follow();
    if (!Number.isFinite(this.view.scale) || this.view.scale <= 0) this.fit();
    const k = this.chooseExaggeration();
    this.renderGrid();
    this.renderStatics();
    this.renderTrails(k);
    this.renderFused(k);
    this.renderOverlay(k);
  }

  renderGrid() {
    const g = this.layers.grid;
    g.replaceChildren();
    const step = niceCeil(95 / this.view.scale);  // labels need about 90 px
    const e0 = this.view.e - this.width / 2 / this.view.scale;
    const n0 = this.view.n - this.height / 2 / this.view.scale;
    const e1 = this.view.e + this.width / 2 / this.view.scale;
    const n1 = this.view.n + this.height / 2 / this.view.scale;
    for (let e = Math.ceil(e0 / step) * step; e <= e1; e += step) {
      const x = this.x(e);
      g.appendChild(svg('line', {x1: x, y1: 0, x2: x, y2: this.height, class: 'grid-line'}));
      if (x > 24 && x < this.width - 70) {
        g.appendChild(
            svg('text', {x: x + 3, y: this.height - 6, class: 'grid-label'}, `E ${coord(e, 0)}`));
      }
    }
    for (let n = Math.ceil(n0 / step) * step; n <= n1; n += step) {
      const y = this.y(n);
      g.appendChild(svg('line', {x1: 0, y1: y, x2: this.width, y2: y, class: 'grid-line'}));
      if (y > 80 && y < this.height - 24) {
        // Along the left edge, reading upwards, as on a map sheet.
        g.appendChild(svg(
            'text', {x: 12, y: y - 3, class: 'grid-label', transform: `rotate(-90 12 ${y - 3})`},
            `N ${coord(n, 0)}`));
      }
    }
  }

  renderStatics() {
    const regions = this.layers.regions;
    const statics = this.layers.statics;
    const sight = this.layers.sight;
    regions.replaceChildren();
    statics.replaceChildren();
    sight.replaceChildren();
    const measured = new Set(
        [...this.model.trails.values()].filter((t) => t.points.length).map((t) => t.target));
    for (const t of this.model.targets.values()) {
      const r = t.region;
      if (r) {
        const x1 = this.x(r.from_easting), y1 = this.y(r.from_northing);
        const x2 = this.x(r.to_easting), y2 = this.y(r.to_northing);
        const hw = Math.max(1, r.half_width * this.view.scale);
        const len = Math.hypot(x2 - x1, y2 - y1);
        let node;
        if (len < 0.5) {
          node = svg('circle', {cx: x1, cy: y1, r: hw, class: 'region'});
        } else {
          // The corridor: a band of half_width either side of the line from -> to.
          const ox = (-(y2 - y1) / len) * hw, oy = ((x2 - x1) / len) * hw;
          const pts =
              [[x1 + ox, y1 + oy], [x2 + ox, y2 + oy], [x2 - ox, y2 - oy], [x1 - ox, y1 - oy]];
          node = svg('polygon', {
            points: pts.map((p) => p.map((v) => v.toFixed(1)).join(',')).join(' '),
            class: 'region'
          });
          regions.appendChild(svg('line', {x1, y1, x2, y2, class: 'corridor-axis'}));
        }
        const off = t.corridor?.offset;
        const moved = off ? `, moved ${Math.hypot(off.northing, off.easting).toFixed(2)} m` : '';
        node.appendChild(
            svg('title', {}, `search corridor of ${t.id} (half width ${r.half_width} m${moved})`));
        // Where the corridor is drawn, in grid coordinates (read by the browser test).
        node.dataset.target = t.id;
        node.dataset.fromNorthing = String(r.from_northing);
        node.dataset.fromEasting = String(r.from_easting);
        regions.appendChild(node);
      }
      if (t.expected) {
        const x = this.x(t.expected.easting), y = this.y(t.expected.northing);
        statics.appendChild(
            svg('path', {d: `M${x - 5},${y}h10M${x},${y - 5}v10`, class: 'expected'}));
        // A target with a trail is named at its marker.
        if (!measured.has(t.id))
          statics.appendChild(svg('text', {x: x + 7, y: y + 14, class: 'label dim'}, t.id));
      }
    }
    for (const cp of this.model.controlPoints) {
      const x = this.x(cp.easting), y = this.y(cp.northing);
      const tri = svg('path', {
        d: `M${x},${y - 7}L${x + 6.5},${y + 4.5}L${x - 6.5},${y + 4.5}Z`,
        class: 'control-point'
      });
      tri.appendChild(
          svg('title', {},
              `control point ${cp.id}: N ${coord(cp.northing)} E ${coord(cp.easting)} H ${
                  coord(cp.height)}`));
      statics.appendChild(tri);
      statics.appendChild(svg('text', {x: x + 9, y: y + 4, class: 'label'}, cp.id));
    }
    for (const s of this.model.stations.values()) {
      if (!s.setup) continue;
      const x = this.x(s.setup.easting), y = this.y(s.setup.northing);
      // The line of sight to the station's own latest fix, in its colour; dotted once it lost the
      // target (to where it saw it last).
      const fix = s.lastFix;
      if (fix && (s.state === 'tracking' || s.state === 'target_lost')) {
        const lost = s.state !== 'tracking';
        const line = svg('line', {
          x1: x,
          y1: y,
          x2: this.x(fix.easting),
          y2: this.y(fix.northing),
          class: lost ? 'sight lost' : 'sight',
          stroke: s.color,
          'data-station': s.id,
          'data-state': s.state,
        });
        line.appendChild(
            svg('title', {},
                `${s.id} ${lost ? 'lost' : 'tracks'} ${fix.target}${
                    lost ? ` (last seen #${fix.seq})` : ''}`));
        sight.appendChild(line);
      }
      const g = svg('g', {class: 'station', 'data-station': s.id});
      g.appendChild(
          svg('circle', {cx: x, cy: y, r: 9, fill: 'none', stroke: s.color, 'stroke-width': 2}));
      g.appendChild(svg('circle', {cx: x, cy: y, r: 2.5, fill: s.color}));
      g.appendChild(
          svg('title', {},
              `station ${s.id}: N ${coord(s.setup.northing)} E ${coord(s.setup.easting)}`));
      statics.appendChild(g);
      statics.appendChild(
          svg('text', {x: x + 12, y: y - 10, class: 'label station-label', fill: s.color}, s.id));
    }
  }

  renderTrails(k) {
    const trails = this.layers.trails;
    const ellipses = this.layers.ellipses;
    const markers = this.layers.markers;
    trails.replaceChildren();
    ellipses.replaceChildren();
    markers.replaceChildren();
    // A target with a fused track is named at the fused marker only.
    const fused = new Set();
    for (const track of this.model.fused.values())
      if (track.points.length) fused.add(track.target);
    for (const trail of this.model.trails.values()) {
      const pts = trail.points;
      if (!pts.length) continue;
      const color = this.model.station(trail.station).color;
      trails.appendChild(svg('path', {
        d: this.pathOf(pts),
        class: 'trail',
        stroke: color,
        'data-key': trail.key,
        'data-points': pts.length,
        'data-first-seq': pts[0].seq,
        'data-last-seq': pts[pts.length - 1].seq,
      }));
      if (this.showEllipses) {
        const every = Math.max(1, Math.ceil(pts.length / TRAIL_ELLIPSES));
        for (let i = pts.length - 1 - every; i >= 0; i -= every)
          ellipses.appendChild(this.ellipseOf(pts[i], k, 'ellipse faint', color));
      }
      const p = pts[pts.length - 1];
      const x = this.x(p.e), y = this.y(p.n);
      if (this.showEllipses) ellipses.appendChild(this.ellipseOf(p, k, 'ellipse', color));
      const marker = svg('g', {
        class: `target-marker${p.q ? ' flagged' : ''}`,
        'data-target': trail.target,
        'data-station': trail.station,
        'data-seq': p.seq,
        'data-northing': p.n,
        'data-easting': p.e,
      });
      marker.appendChild(svg('circle', {cx: x, cy: y, r: 5.5, fill: color}));
      marker.appendChild(
          svg('title', {},
              `${trail.target} (${trail.station}) #${p.seq}: N ${coord(p.n)} E ${coord(p.e)}${
                  p.q ? ` [${p.q}]` : ''}`));
      markers.appendChild(marker);
      if (!fused.has(trail.target)) {
        markers.appendChild(
            svg('text', {x: x + 9, y: y - 8, class: 'label target-label'}, trail.target));
      }
    }
  }

  // Each target's fused track (several stations on one target): its own trail, ellipses and a
  // diamond marker, drawn over the stations' trails.
  renderFused(k) {
    const {trails, ellipses, markers} = this.layers;
    for (const track of this.model.fused.values()) {
      const pts = track.points;
      if (!pts.length) continue;
      trails.appendChild(svg('path', {
        d: this.pathOf(pts),
        class: 'fused-trail',
        'data-target': track.target,
        'data-points': pts.length,
        'data-first-seq': pts[0].seq,
        'data-last-seq': pts[pts.length - 1].seq,
      }));
      const p = pts[pts.length - 1];
      const x = this.x(p.e), y = this.y(p.n);
      if (this.showEllipses) {
        const every = Math.max(1, Math.ceil(pts.length / TRAIL_ELLIPSES));
        for (let i = pts.length - 1 - every; i >= 0; i -= every)
          ellipses.appendChild(this.ellipseOf(pts[i], k, 'ellipse fused faint'));
        ellipses.appendChild(this.ellipseOf(p, k, 'ellipse fused'));
      }
      const last = track.last;
      const stations = last.stations ?? [];
      const marker = svg('g', {
        class: 'fused-marker',
        'data-target': track.target,
        'data-seq': p.seq,
        'data-t': last.t,
        'data-northing': p.n,
        'data-easting': p.e,
        'data-sigma-h': last.sigma?.horizontal ?? '',
        'data-stations': stations.join(','),
      });
      marker.appendChild(
          svg('path', {d: `M${x},${y - 7}L${x + 7},${y}L${x},${y + 7}L${x - 7},${y}Z`}));
      const sh = last.sigma?.horizontal;
      marker.appendChild(
          svg('title', {},
              `${track.target} fused from ${stations.join(', ') || 'no station'} #${p.seq}: N ${
                  coord(p.n)} E ${coord(p.e)}${Number.isFinite(sh) ? ` σh ${mm(sh)} mm` : ''}`));
      markers.appendChild(marker);
      markers.appendChild(
          svg('text', {x: x + 10, y: y - 9, class: 'label target-label'}, track.target));
    }
  }

  // The SVG path of a trail; points closer than half a pixel to the previous one add nothing.
  pathOf(pts) {
    let d = '';
    let lastX = NaN, lastY = NaN;
    for (const p of pts) {
      const x = this.x(p.e), y = this.y(p.n);
      if (d && Math.abs(x - lastX) < 0.5 && Math.abs(y - lastY) < 0.5) continue;
      d += `${d ? 'L' : 'M'}${x.toFixed(1)},${y.toFixed(1)}`;
      lastX = x;
      lastY = y;
    }
    return d;
  }

  ellipseOf(p, k, cls, stroke) {
    const attrs = {
      cx: this.x(p.e),
      cy: this.y(p.n),
      rx: Math.max(0.5, p.se * k * this.view.scale),
      ry: Math.max(0.5, p.sn * k * this.view.scale),
      class: cls,
    };
    if (stroke) attrs.stroke = stroke;
    return svg('ellipse', attrs);
  }

  renderOverlay(k) {
    const g = this.layers.overlay;
    g.replaceChildren();
    // North arrow (grid north is up).
    const ax = this.width - 42, ay = 26;
    const arrow = svg('g', {class: 'north-arrow', transform: `translate(${ax},${ay})`});
    arrow.appendChild(svg('circle', {cx: 0, cy: 26, r: 22, class: 'compass'}));
    arrow.appendChild(svg('path', {d: 'M0,6L9,38L0,31Z', class: 'north-fill'}));
    arrow.appendChild(svg('path', {d: 'M0,6L-9,38L0,31Z', class: 'north-hollow'}));
    arrow.appendChild(svg('text', {x: 0, y: 0, class: 'north-label'}, 'N'));
    arrow.appendChild(svg('title', {}, 'grid north'));
    g.appendChild(arrow);
    // Scale bar: a 1-2-5 length about 140 px long, in four alternating parts.
    const meters = niceFloor(140 / this.view.scale);
    const w = meters * this.view.scale;
    const bx = 30, by = this.height - 42;
    const bar =
        svg('g', {class: 'scale-bar', transform: `translate(${bx},${by})`, 'data-metres': meters});
    bar.appendChild(svg('rect', {x: -8, y: -22, width: w + 16, height: 34, class: 'overlay-box'}));
    for (let i = 0; i < 4; ++i) {
      bar.appendChild(svg('rect', {
        x: (i * w) / 4,
        y: 0,
        width: w / 4,
        height: 5,
        class: i % 2 ? 'bar-light' : 'bar-dark'
      }));
    }
    bar.appendChild(svg('text', {x: 0, y: -7, class: 'scale-label'}, '0'));
    bar.appendChild(svg('text', {x: w, y: -7, class: 'scale-label end'}, length(meters)));
    g.appendChild(bar);
    // Legend of the ellipses.
    if (this.showEllipses) {
      g.appendChild(svg(
          'text',
          {x: this.width - 14, y: this.height - 24, class: 'legend end', 'data-exaggeration': k},
          `error ellipses 1\u03c3 \u00d7 ${k}`));
    }
    if (!this.auto) {
      g.appendChild(
          svg('text', {x: this.width - 14, y: this.height - 40, class: 'legend end'},
              'view fixed: press F to follow'));
    }
  }
}
