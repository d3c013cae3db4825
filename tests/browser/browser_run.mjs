// browser_run.mjs: the frame of a browser test: its command line, playwright's Chromium, the
// checks it counts, an overall time limit below ctest's, and its end (the children stopped, the
// logs kept when it failed, the summary and the exit status).

import {mkdirSync, mkdtempSync, rmSync} from 'node:fs';
import {join, resolve} from 'node:path';
import {parseArgs} from 'node:util';

import {stopAll} from './harness.mjs';

// Reads the command line (--gyrorts BIN --sim BIN [--source DIR] [--out DIR] [--chromium BIN])
// and loads playwright-core; exits 2 on bad usage, 1 without playwright-core.
export async function browserRun(name, limitMs) {
  const {values: args} = parseArgs({
    options: {
      gyrorts: {type: 'string', default: process.env.GYRORTS_BIN},
      sim: {type: 'string', default: process.env.GYRORTS_SIM_BIN},
      source: {type: 'string', default: resolve(import.meta.dirname, '../..')},
      out: {type: 'string', default: process.env.GYRORTS_BROWSER_OUT ?? process.cwd()},
      chromium: {type: 'string', default: process.env.GYRORTS_CHROMIUM ?? '/usr/bin/chromium'},
    },
  });
  if (!args.gyrorts || !args.sim) {
    console.error(`usage: node ${name}.mjs --gyrorts BIN --sim BIN [--source DIR] [--out DIR]`);
    process.exit(2);
  }
  let chromium;
  try {
    ({chromium} = await import('playwright-core'));
  } catch {
    console.error(
        'playwright-core is not installed: run scripts/bootstrap (npm ci in tests/browser)');
    process.exit(1);
  }
  return new BrowserRun(name, limitMs, args, chromium);
}

class BrowserRun {
  constructor(name, limitMs, args, chromium) {
    this.name = name;
    this.args = args;
    this.chromium = chromium;
    this.started = Date.now();
    this.results = [];
    // Below ctest's TIMEOUT, so the children are stopped by us, not left behind.
    this.overall = setTimeout(() => {
      console.error(`${name}: overall time limit (${limitMs / 1000} s) reached`);
      stopAll(1000).finally(() => process.exit(1));
    }, limitMs);
    mkdirSync(args.out, {recursive: true});
    this.profile = mkdtempSync(join(args.out, 'chromium-profile-'));
    this.context = null;
    this.check = this.check.bind(this);
  }

  check(name, ok, detail = '') {
    this.results.push({name, ok});
    console.log(`${ok ? 'ok' : 'FAIL'} - ${name}${detail ? `: ${detail}` : ''}`);
    if (!ok) throw new Error(`check failed: ${name}${detail ? ` (${detail})` : ''}`);
  }

  seconds() { return `${((Date.now() - this.started) / 1000).toFixed(1)} s`; }

  // Headless Chromium on its own profile; answers its first page.
  async launch() {
    this.context = await this.chromium.launchPersistentContext(this.profile, {
      executablePath: this.args.chromium,
      headless: true,
      args: [
        '--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
        '--disable-background-networking', '--disable-component-update', '--disable-sync'
      ],
      viewport: {width: 1500, height: 900},
    });
    return this.context.pages()[0] ?? (await this.context.newPage());
  }

  // An error outside a check (a timeout, a crash): the test fails, the service's last words shown.
  failed(e, system) {
    this.status = 1;
    console.error(`${this.name}: ${e.stack ?? e.message}`);
    if (system) console.error(`service stderr (tail):\n${system.service.stderr().slice(-2000)}`);
  }

  // Stops everything, keeps the logs of a failed run, prints the summary and exits.
  async finish(system) {
    const status = this.status ?? 0;
    clearTimeout(this.overall);
    if (this.context) await this.context.close().catch(() => {});
    // How they ended (SIGTERM: both exit 0; a sanitizer report would make it non-zero).
    console.log(`stopped: ${JSON.stringify(await stopAll())}`);
    rmSync(this.profile, {recursive: true, force: true});
    if (system && status === 0)
      system.cleanup();
    else if (system)
      console.error(`logs kept in ${system.work}`);
    const passed = this.results.filter((r) => r.ok).length;
    // An error outside a check counts as one more failure.
    const failed =
        this.results.length - passed + (status && passed === this.results.length ? 1 : 0);
    console.log(`${this.name}: ${this.seconds()}`);
    console.log(`${passed} passed, ${failed} failed`);
    process.exit(status);
  }
}
