// panels.js: the station cards (state, set-up quality, last fix, rate, latency, stream status,
// command buttons), the target cards (fused track, availability) and the event log.

import * as api from './api.js';
import {CALIBRATION_STATES, DESCRIPTIONS, DESTRUCTIVE, humanState, stateClass, validCommands,} from './commands.js';
import {clock, coord, duration, el, fixed, mm} from './format.js';

function row(dl, name, key) {
  dl.appendChild(el('dt', {}, name));
  const dd = el('dd', {'data-field': key}, '—');
  dl.appendChild(dd);
  return dd;
}

export class StationCard {
  // onCommand(stationId, command, target) returns a promise; the card shows its outcome.
  constructor(station, {onCommand}) {
    this.id = station.id;
    this.onCommand = onCommand;
    this.commandsKey = '';
    this.armed = null;
    this.node = el('section', {class: 'card station-card', 'data-station': station.id});
    const head = el('header', {class: 'card-head'});
    head.appendChild(el('span', {class: 'swatch', style: `background:${station.color}`}));
    head.appendChild(el('h2', {}, station.id));
    this.badge = el('span', {class: 'state-badge', 'data-role': 'state'});
    this.mode = el('span', {class: 'mode-badge'});
    head.append(this.badge, this.mode);
    this.node.appendChild(head);
    this.streamLine = el('div', {class: 'stream-line', 'data-role': 'stream'});
    this.node.appendChild(this.streamLine);

    const setup = el('div', {class: 'block'});
    setup.appendChild(el('h3', {}, 'Set-up'));
    const sdl = el('dl', {class: 'kv'});
    this.f = {
      method: row(sdl, 'method', 'setup-method'),
      quality: row(sdl, 'quality', 'setup-quality'),
      sigma: row(sdl, 'σ N / E / H', 'setup-sigma'),
      omega: row(sdl, 'σ orientation', 'setup-omega'),
      position: row(sdl, 'position', 'setup-position'),
      instrument: row(sdl, 'instrument', 'instrument'),
    };
    setup.appendChild(sdl);
    this.node.appendChild(setup);

    const fix = el('div', {class: 'block'});
    fix.appendChild(el('h3', {}, 'Last fix'));
    const fdl = el('dl', {class: 'kv'});
    Object.assign(this.f, {
      target: row(fdl, 'target', 'fix-target'),
      time: row(fdl, 'epoch (UTC)', 'fix-time'),
      northing: row(fdl, 'northing', 'fix-northing'),
      easting: row(fdl, 'easting', 'fix-easting'),
      height: row(fdl, 'height', 'fix-height'),
      fixSigma: row(fdl, 'σ N / E / H', 'fix-sigma'),
      speed: row(fdl, 'speed', 'fix-speed'),
      flags: row(fdl, 'quality', 'fix-quality'),
    });
    fix.appendChild(fdl);
    this.node.appendChild(fix);

    this.stats = el('div', {class: 'stats'});
    this.rate = el('span', {'data-role': 'rate'});
    this.latency = el('span', {'data-role': 'latency'});
    this.count = el('span', {'data-role': 'fix-count'});
    this.stats.append(this.rate, this.latency, this.count);
    this.node.appendChild(this.stats);

    this.commands = el('div', {class: 'commands', 'data-role': 'commands'});
    this.node.appendChild(this.commands);
    this.calibration = el('div', {class: 'block calibration', 'data-role': 'calibration'});
    this.calibration.appendChild(el('h3', {}, 'Gyro calibration'));
    this.calibrationStatus = el('p', {class: 'hint', 'data-role': 'calibration-status'}, '—');
    this.calibrationControls = el('div', {class: 'commands'});
    this.calibrationList = el('div', {class: 'calibration-list', 'data-role': 'calibrations'});
    this.calibration.append(this.calibrationStatus, this.calibrationControls, this.calibrationList);
    this.node.appendChild(this.calibration);
    this.calibrationKey = '';
    this.notice = el('div', {class: 'notice', role: 'status', 'data-role': 'notice'});
    this.node.appendChild(this.notice);
  }

  update(s, model, role, targets, now = Date.now()) {
    this.badge.textContent = humanState(s.state);
    this.badge.className = `state-badge state-${stateClass(s.state)}`;
    this.badge.dataset.state = s.state;
    this.mode.textContent = s.automatic ? 'automatic' : 'manual';
    this.mode.className = `mode-badge ${s.automatic ? 'auto' : 'manual'}`;
    this.updateStream(s.stream, now);

    const su = s.setup;
    this.f.method.textContent = su ? su.method.replaceAll('_', ' ') : 'not set up';
    this.f.quality.textContent = su ?
        `${su.quality ?? '—'}${Number.isFinite(su.sigma0) ? ` · σ₀ ${fixed(su.sigma0, 2)}` : ''}` :
                                                            '—';
    this.f.quality.className = su && su.quality && su.quality !== 'ok' ? 'warn' : '';
    this.f.sigma.textContent = su?.sigma ?
        `${mm(su.sigma.northing)} / ${mm(su.sigma.easting)} / ${mm(su.sigma.height)} mm` :
        '—';
    this.f.omega.textContent =
        Number.isFinite(su?.sigma?.omega_arcsec) ? `${fixed(su.sigma.omega_arcsec, 1)}″` : '—';
    this.f.position.textContent = su ? `N ${coord(su.northing)}  E ${coord(su.easting)}` : '—';
    this.f.instrument.textContent =
        s.instrument ? `${s.instrument.name} #${s.instrument.serial}` : '—';

    const fx = s.lastFix;
    this.f.target.textContent = fx ? `${fx.target}  #${fx.seq}` : '—';
    this.f.time.textContent = fx ? clock(fx.t) : '—';
    this.f.northing.textContent = fx ? `${coord(fx.northing)} m` : '—';
    this.f.easting.textContent = fx ? `${coord(fx.easting)} m` : '—';
    this.f.height.textContent = fx ? `${coord(fx.height)} m` : '—';
    this.f.fixSigma.textContent = fx?.sigma ?
        `${mm(fx.sigma.northing)} / ${mm(fx.sigma.easting)} / ${mm(fx.sigma.height)} mm` :
        '—';
    const v = fx?.velocity;
    this.f.speed.textContent = v ? `${mm(Math.hypot(v.northing, v.easting))} mm/s` : '—';
    this.f.flags.textContent = fx ? (fx.quality?.length ? fx.quality.join(', ') : 'clean') : '—';
    this.f.flags.className = fx?.quality?.length ? 'warn' : '';

    const rate = model.fixRate(s, now);
    this.rate.textContent = `${fixed(rate, 1)} Hz`;
    this.rate.title = 'fixes per second over the last 10 s of measurement epochs';
    const age = fx ? now - Date.parse(fx.t) : NaN;
    if (age > 3000) {
      this.latency.textContent = `last fix ${duration(age)} ago`;
      this.latency.title = 'no fix has come for a while (target hidden, station stopped?)';
      this.latency.className = 'warn';
    } else {
      this.latency.textContent = `latency ${duration(model.pageLatency(s))}`;
      this.latency.title = 'median time from the measurement epoch to this page (last 40 fixes)';
      this.latency.className = '';
    }
    this.count.textContent = `${s.fixCount} fixes`;
    this.count.dataset.count = String(s.fixCount);
    this.updateCommands(s, role, targets);
    this.updateCalibration(s, role);
  }

  // The constant in use, a calibration's progress, and for an operator: start one, list them and
  // accept one (docs/api.md, "Gyro calibrations").
  updateCalibration(s, role) {
    const c = s.calibration;
    const su = s.setup;
    this.calibrationStatus.textContent = c ?
        `calibrating: ${c.done} of ${c.runs} north seeks (by ${c.by})` :
        su ? `constant ${fixed(su.gyro_constant_arcsec, 2)}″ (${
                 su.gyro_calibration ? `calibration ${su.gyro_calibration}` : 'configured'})` :
                                       '—';
    const key = `${role}|${s.state}|${s.busy}`;
    if (key === this.calibrationKey) return;
    this.calibrationKey = key;
    this.calibrationControls.replaceChildren();
    if (role !== 'operator') return;
    if (CALIBRATION_STATES.has(s.state)) {
      const runs = el('input', {
        type: 'number',
        min: '2',
        max: '50',
        value: '5',
        class: 'runs',
        'aria-label': 'north seeks',
        'data-role': 'calibration-runs',
      });
      const start =
          el('button', {
            type: 'button',
            class: 'cmd',
            'data-command': 'calibrate_gyro',
            disabled: s.busy,
            title:
                'Determine the gyro constant from north seeks on this set-up (free station on two ' +
                'control points or more) → calibrating gyro',
          },
             'calibrate gyro');
      start.addEventListener('click', () => this.startCalibration(Number(runs.value)));
      this.calibrationControls.append(runs, start);
    }
    const list =
        el('button', {type: 'button', class: 'cmd quiet', 'data-command': 'calibrations'},
           'calibrations');
    list.addEventListener('click', () => this.showCalibrations());
    this.calibrationControls.appendChild(list);
  }

  async startCalibration(runs) {
    try {
      const res = await api.startCalibration(this.id, runs);
      this.showNotice(`calibrate gyro: ${runs} north seeks, now ${humanState(res.state)}`, 'ok');
    } catch (e) {
      this.showNotice(
          e.status === 409 ? `Refused: ${e.message}` : `${e.code}: ${e.message}`, 'error');
    }
  }

  async showCalibrations() {
    let list;
    try {
      list = await api.getCalibrations(this.id);
    } catch (e) {
      this.showNotice(`${e.code}: ${e.message}`, 'error');
      return;
    }
    const rows = list.slice(-5).reverse().map((c) => {
      const test = c.outlier_test?.passed ? '' : ` · run ${c.outlier_test?.suspect_run} suspect`;
      const line =
          el('div', {class: 'calibration-row', 'data-calibration': String(c.id)},
             `#${c.id} ${fixed(c.gyro_constant_arcsec, 2)}″ ± ${fixed(c.sigma_mean_arcsec, 2)}″ (${
                 c.runs} runs)${test} `);
      if (c.accepted) {
        line.appendChild(el('span', {class: 'ok'}, `accepted by ${c.accepted_by}`));
      } else {
        const b =
            el('button', {type: 'button', class: 'cmd', 'data-command': 'accept_calibration'},
               'accept');
        b.addEventListener('click', async () => {
          try {
            await api.acceptCalibration(this.id, c.id);
            this.showNotice(`calibration ${c.id} accepted: the next set-ups use it`, 'ok');
          } catch (e) {
            this.showNotice(
                e.status === 409 ? `Refused: ${e.message}` : `${e.code}: ${e.message}`, 'error');
          }
          this.showCalibrations();
        });
        line.appendChild(b);
      }
      return line;
    });
    if (!rows.length) rows.push(el('p', {class: 'hint'}, 'No gyro calibration yet.'));
    this.calibrationList.replaceChildren(...rows);
  }

  updateStream(st, now) {
    let text = st.phase;
    if (st.phase === 'reconnecting' && st.retryAt) {
      text += ` in ${Math.max(0, Math.ceil((st.retryAt - now) / 1000))} s`;
    }
    if (st.detail) text += ` · ${st.detail}`;
    this.streamLine.textContent = `stream: ${text}`;
    this.streamLine.className = `stream-line phase-${st.phase}`;
    this.streamLine.dataset.phase = st.phase;
  }

  updateCommands(s, role, targets) {
    const key =
        `${role}|${s.state}|${s.automatic}|${s.busy}|${this.armed ?? ''}|${targets.join(',')}`;
    if (key === this.commandsKey) return;
    this.commandsKey = key;
    this.commands.replaceChildren();
    if (role !== 'operator') {
      this.commands.appendChild(
          el('p', {class: 'hint'},
             role === 'viewer' ? 'Viewer token: commands need an operator token.' :
                                 'Sign in as an operator to give commands.'));
      return;
    }
    let select = null;
    for (const {command, next} of validCommands(s.state, s.automatic)) {
      const armed = this.armed === command;
      const b =
          el('button', {
            type: 'button',
            class: `cmd${DESTRUCTIVE.has(command) ? ' danger' : ''}${armed ? ' armed' : ''}`,
            'data-command': command,
            disabled: s.busy,
            title: `${DESCRIPTIONS[command] ?? command}${
                next !== s.state ? ` → ${humanState(next)}` : ''}`,
          },
             armed ? `confirm ${command}` : command.replaceAll('_', ' '));
      b.addEventListener('click', () => this.click(command, select));
      this.commands.appendChild(b);
      if (command === 'search_target' && targets.length) {
        select = el('select', {class: 'target-select', 'aria-label': 'target to search'});
        for (const t of targets)
          select.appendChild(el('option', {value: t, selected: t === s.target}, t));
        this.commands.appendChild(select);
      }
    }
  }

  click(command, select) {
    if (DESTRUCTIVE.has(command) && this.armed !== command) {
      this.armed = command;  // a second click within 4 s confirms
      this.commandsKey = '';
      clearTimeout(this.armTimer);
      this.armTimer = setTimeout(() => {
        this.armed = null;
        this.commandsKey = '';
      }, 4000);
      this.showNotice(
          `Click "confirm ${command}" to ${DESCRIPTIONS[command].toLowerCase()}.`, 'info');
      return;
    }
    this.armed = null;
    this.commandsKey = '';
    const target = command === 'search_target' ? select?.value : undefined;
    this.onCommand(this.id, command, target);
  }

  showNotice(text, kind = 'info') {
    this.notice.textContent = text;
    this.notice.className = `notice ${kind}`;
    this.notice.dataset.kind = kind;
  }
}

// One card per target with a fused track or availability figures: the fused track's last update
// (the stations it holds, σh) and the availability, hidden until the service gives it.
export class TargetCard {
  constructor(id) {
    this.id = id;
    this.node = el('section', {class: 'card target-card', 'data-target': id});
    const head = el('header', {class: 'card-head'});
    head.appendChild(el('span', {class: 'swatch fused'}));
    head.appendChild(el('h2', {}, id));
    this.badge = el('span', {class: 'mode-badge', 'data-role': 'fused-state'}, 'no fused track');
    head.appendChild(this.badge);
    this.node.appendChild(head);

    this.fusedBlock = el('div', {class: 'block', 'data-role': 'fused', hidden: true});
    this.fusedBlock.appendChild(el('h3', {}, 'Fused track'));
    const dl = el('dl', {class: 'kv'});
    this.f = {
      stations: row(dl, 'stations', 'fused-stations'),
      update: row(dl, 'update', 'fused-update'),
      time: row(dl, 'epoch (UTC)', 'fused-time'),
      position: row(dl, 'N / E', 'fused-position'),
      height: row(dl, 'height', 'fused-height'),
      sigmaH: row(dl, 'σ horizontal', 'fused-sigma-h'),
      sigma: row(dl, 'σ N / E / H', 'fused-sigma'),
      speed: row(dl, 'speed', 'fused-speed'),
    };
    this.fusedBlock.appendChild(dl);
    this.node.appendChild(this.fusedBlock);

    this.availability = el('div', {class: 'block', 'data-role': 'availability', hidden: true});
    this.availability.appendChild(el('h3', {}, 'Availability'));
    this.availabilityRows = el('dl', {class: 'kv'});
    this.availability.appendChild(this.availabilityRows);
    this.availabilityHint = el('p', {class: 'hint'}, 'time with a fix of σh ≤ 1 cm');
    this.availability.appendChild(this.availabilityHint);
    this.node.appendChild(this.availability);
  }

  update(model, now = Date.now()) {
    const track = model.fused.get(this.id);
    const fx = track?.last;
    this.fusedBlock.hidden = !fx;
    if (fx) {
      const stations = fx.stations ?? [];
      const age = now - track.lastT;
      const stale = age > 3000;
      this.badge.textContent = stale ?
          `fused · no update for ${duration(age)}` :
          `fused · ${stations.length} station${stations.length === 1 ? '' : 's'}`;
      this.badge.className = `mode-badge${stale || stations.length < 2 ? ' manual' : ''}`;
      this.f.stations.textContent = stations.join(', ') || '—';
      this.f.stations.dataset.stations = stations.join(',');
      this.f.update.textContent = `#${fx.seq} by ${fx.updated_by ?? '—'}`;
      this.f.time.textContent = clock(fx.t);
      this.f.position.textContent = `${coord(fx.northing)}  ${coord(fx.easting)}`;
      this.f.height.textContent = `${coord(fx.height)} m`;
      this.f.sigmaH.textContent = `${mm(fx.sigma?.horizontal)} mm`;
      this.f.sigmaH.className = fx.sigma?.horizontal > 0.01 ? 'warn' : '';
      this.f.sigma.textContent = fx.sigma ?
          `${mm(fx.sigma.northing)} / ${mm(fx.sigma.easting)} / ${mm(fx.sigma.height)} mm` :
          '—';
      const v = fx.velocity;
      this.f.speed.textContent = v ? `${mm(Math.hypot(v.northing, v.easting))} mm/s` : '—';
    }
    this.updateAvailability(model.availability.get(this.id));
  }

  // figures: {fused: {fraction, longest_gap_s}, stations: {id: {fraction, longest_gap_s}}}.
  updateAvailability(figures) {
    this.availability.hidden = !figures;
    if (!figures) return;
    const rows = [];
    const add = (name, key, a) => {
      if (!a) return;
      rows.push(el('dt', {}, name));
      const text = `${Number.isFinite(a.fraction) ? fixed(a.fraction * 100, 2) : '—'} %${
          Number.isFinite(a.longest_gap_s) ? ` · longest gap ${fixed(a.longest_gap_s, 1)} s` : ''}`;
      const dd = el('dd', {'data-field': `availability-${key}`}, text);
      if (Number.isFinite(a.fraction)) dd.dataset.fraction = String(a.fraction);
      rows.push(dd);
    };
    add('fused', 'fused', figures.fused);
    for (const [id, a] of Object.entries(figures.stations ?? {})) add(id, id, a);
    this.availabilityRows.replaceChildren(...rows);
    // The window the service judged (the last hour, or since the first fix of it).
    if (figures.from) this.availability.dataset.from = figures.from;
    const minutes = Number(figures.window_s) / 60;
    this.availabilityHint.textContent = Number.isFinite(minutes) ?
        `time with a fix of σh ≤ 1 cm over the last ${fixed(minutes, minutes < 10 ? 1 : 0)} min` :
        'time with a fix of σh ≤ 1 cm';
  }
}

export class EventLog {
  constructor(root) {
    this.root = root;
    this.body = root.querySelector('tbody');
    this.status = root.querySelector('[data-role="events-status"]');
  }

  setStatus(text, kind = '') {
    this.status.textContent = text;
    this.status.className = `events-status ${kind}`;
  }

  render(events) {
    const rows = events.slice(0, 60).map((e) => {
      const tr = el('tr', {class: `ev-${e.kind ?? 'event'}`});
      tr.appendChild(el('td', {class: 'mono'}, clock(e.t)));
      tr.appendChild(el('td', {}, e.station));
      const change = e.from && e.from !== e.state ?
          `${humanState(e.from)} → ${humanState(e.state)}` :
          humanState(e.state);
      tr.appendChild(el('td', {class: `st state-${stateClass(e.state)}`}, change));
      tr.appendChild(
          el('td', {class: 'reason'}, `${e.reason ?? ''}${e.role ? ` (${e.role})` : ''}`));
      return tr;
    });
    if (!rows.length) {
      const tr = el('tr', {class: 'ev-empty'});
      tr.appendChild(
          el('td', {colspan: 4, class: 'hint'}, 'No station events since the page was loaded.'));
      rows.push(tr);
    }
    this.body.replaceChildren(...rows);
  }
}
