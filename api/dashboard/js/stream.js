// stream.js: one WebSocket per station on /api/v1/stream with `since`, so a reload or a dropped
// link loses no fix; reconnects by itself with exponential backoff and jitter.

import {streamUrl} from './api.js';

const BACKOFF_MIN_MS = 500;
const BACKOFF_MAX_MS = 15000;
const REPLAY_FAILED = 1011;  // the server could not replay (e.g. the database is away)
const REWIND_AFTER = 30;     // this many old seqs in a row: the numbering started again

// Callbacks: onFix(fix, live) (live: false for what looks like the replay burst), onState(message),
// onTarget(message) for a fused track's update (every station's stream brings it: the caller drops
// the copies),
// onStatus({phase, detail, retryAt}), onRewind() when the service's sequence numbers went back (it
// started afresh without a database). `startSince` is where the first connection replays from
// (the fixes with a greater seq; null: live only);
// later ones resume after the newest seq taken in. Duplicates (seq not above the newest) are
// dropped here.
export class StationStream {
  constructor(
      station,
      {startSince = null, fallbackSince = null, onFix, onState, onTarget, onStatus, onRewind}) {
    this.station = station;
    this.lastSeq = 0;
    this.nextSince = startSince;
    this.fallbackSince = fallbackSince;
    this.onFix = onFix;
    this.onState = onState;
    this.onTarget = onTarget;
    this.onStatus = onStatus;
    this.onRewind = onRewind;
    this.note = '';  // kept in the live status: what the replay could not bring back
    this.stale = 0;
    this.ws = null;
    this.attempt = 0;
    this.timer = null;
    this.stopped = false;
    this.frames = 0;
    this.opened = 0;
    this.lastArrival = 0;
    this.phase = 'idle';
  }

  start() {
    this.stopped = false;
    this.connect();
  }

  stop() {
    this.stopped = true;
    clearTimeout(this.timer);
    if (this.ws) this.ws.close(1000, 'page closed');
    this.ws = null;
  }

  // The service started afresh (its sequence numbers went back): forget where we were.
  resetPosition(since = 0) {
    this.lastSeq = 0;
    this.nextSince = since;
  }

  // Reconnect now (after a sign-in or a reset), whatever the backoff says.
  restart() {
    clearTimeout(this.timer);
    this.attempt = 0;
    if (this.ws) {
      const old = this.ws;
      this.ws = null;
      old.onclose = null;
      old.close(1000, 'restart');
    }
    if (!this.stopped) this.connect();
  }

  status(phase, detail = '', retryAt = 0) {
    this.phase = phase;
    this.onStatus?.({phase, detail, retryAt});
  }

  connect() {
    const since = this.lastSeq > 0 ? this.lastSeq : this.nextSince;
    let ws;
    try {
      ws = new WebSocket(streamUrl(this.station, since));
    } catch {
      this.scheduleRetry('cannot open the stream');
      return;
    }
    this.ws = ws;
    this.status('connecting', since !== null ? `replay after #${since}` : 'live');
    ws.onopen = () => {
      if (ws !== this.ws) return;
      this.opened = performance.now();
      this.attempt = 0;
      const what = since !== null ? `resumed after #${since}` : '';
      this.status('live', [what, this.note].filter(Boolean).join(' · '));
    };
    ws.onmessage = (ev) => {
      if (ws !== this.ws) return;
      let msg;
      try {
        msg = JSON.parse(ev.data);
      } catch {
        return;
      }
      this.frames += 1;
      if (msg.type === 'fix') {
        if (!Number.isSafeInteger(msg.seq)) return;
        if (msg.seq <= this.lastSeq) {
          if (++this.stale >= REWIND_AFTER) {
            this.stale = 0;
            this.lastSeq = 0;
            this.onRewind?.();
          }
          return;
        }
        this.stale = 0;
        this.lastSeq = msg.seq;
        // The replay arrives as one burst right after the upgrade; live fixes come one by one.
        const now = performance.now();
        const live = now - this.opened > 1000 && now - this.lastArrival > 5;
        this.lastArrival = now;
        this.onFix?.(msg, live);
      } else if (msg.type === 'state') {
        this.onState?.(msg);
      } else if (msg.type === 'target') {
        this.onTarget?.(msg);
      }
    };
    ws.onclose = (ev) => {
      if (ws !== this.ws) return;
      this.ws = null;
      if (this.stopped) return;
      if (ev.code === REPLAY_FAILED && this.lastSeq === 0 &&
          this.nextSince !== this.fallbackSince) {
        // The replay reached further back than the service can serve: resume from what it
        // still holds in memory.
        this.nextSince = this.fallbackSince;
        this.note = 'older fixes not replayed';
        this.status('degraded', `replay failed (${ev.reason || 'database away'}): resuming live`);
        this.timer = setTimeout(() => this.connect(), BACKOFF_MIN_MS);
        return;
      }
      this.scheduleRetry(describeClose(ev));
    };
    ws.onerror = () => {
      // Always followed by a close event, which decides what to do.
    };
  }

  scheduleRetry(detail) {
    const base = Math.min(BACKOFF_MAX_MS, BACKOFF_MIN_MS * 2 ** this.attempt);
    const delay = Math.round(base * (0.75 + Math.random() * 0.5));
    this.attempt = Math.min(this.attempt + 1, 10);
    const retryAt = Date.now() + delay;
    this.status('reconnecting', detail, retryAt);
    this.timer = setTimeout(() => this.connect(), delay);
  }
}

function describeClose(ev) {
  switch (ev.code) {
    case 1001:
      return 'the service is shutting down';
    case 1006:
      return 'connection lost';
    case 1008:
      return 'dropped as too slow';
    case 1011:
      return `replay failed${ev.reason ? `: ${ev.reason}` : ''}`;
    default:
      return ev.reason ? `closed (${ev.code}: ${ev.reason})` : `closed (${ev.code})`;
  }
}
