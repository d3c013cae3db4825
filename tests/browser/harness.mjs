// harness.mjs: starts gyrorts-sim and gyrorts serve on ephemeral loopback ports for the browser
// test, waits for their start lines, and stops them (and only them) however the test ends.

import {spawn} from 'node:child_process';
import {mkdtempSync, readFileSync, rmSync, writeFileSync} from 'node:fs';
import {join} from 'node:path';

const children = new Set();

// Stops every child still running: SIGTERM, then SIGKILL after `graceMs`. Answers how each
// ended: {name: exit code or signal name}.
export async function stopAll(graceMs = 5000) {
  const list = [...children];
  const codes = await Promise.all(list.map((child) => stopChild(child, graceMs)));
  return Object.fromEntries(list.map((child, i) => [child.gyrortsName, codes[i]]));
}

function stopChild(child, graceMs) {
  if (child.exitCode !== null || child.signalCode !== null) {
    children.delete(child);
    return Promise.resolve(child.exitCode);
  }
  return new Promise((resolve) => {
    const timer = setTimeout(() => child.kill('SIGKILL'), graceMs);
    child.once('exit', (code, signal) => {
      clearTimeout(timer);
      children.delete(child);
      resolve(code ?? signal);
    });
    child.kill('SIGTERM');
  });
}

// Last resort when node itself is leaving (an uncaught error, a signal): no waiting possible.
function killAllNow() {
  for (const child of children) {
    try {
      child.kill('SIGKILL');
    } catch {
      // already gone
    }
  }
}
process.on('exit', killAllNow);
for (const sig of ['SIGINT', 'SIGTERM', 'SIGHUP']) {
  process.on(sig, () => {
    killAllNow();
    process.exit(130);
  });
}

// Spawns `file args` in `cwd`, keeps its stdout/stderr in `logDir/<name>.{out,err}` when it
// ends; `line` resolves with the first line (of either stream) matching `ready`, or rejects.
export function start(name, file, args, {cwd, env, ready, timeoutMs, logDir}) {
  const child =
      spawn(file, args, {cwd, env: {...process.env, ...env}, stdio: ['ignore', 'pipe', 'pipe']});
  child.gyrortsName = name;
  children.add(child);
  let out = '';
  let err = '';
  child.stdout.setEncoding('utf8');
  child.stderr.setEncoding('utf8');
  let onLine = () => {};
  child.stderr.on('data', (d) => {
    err += d;
    if (err.length > 4e6) err = err.slice(-2e6);
    onLine(d);
  });
  child.on('exit', () => {
    if (logDir) {
      writeFileSync(join(logDir, `${name}.out`), out);
      writeFileSync(join(logDir, `${name}.err`), err);
    }
  });
  const line = new Promise((resolve, reject) => {
    const timer = setTimeout(
        () => reject(
            new Error(`${name}: no start line in ${timeoutMs} ms; stderr: ${err.slice(-800)}`)),
        timeoutMs);
    let pending = '';
    let done = false;
    // The start line may come on either stream (a program logs on stderr, answers on stdout).
    const scan = (d) => {
      if (done) return;
      pending += d;
      const lines = pending.split('\n');
      pending = lines.pop();
      for (const l of lines) {
        const m = ready.exec(l);
        if (m) {
          done = true;
          clearTimeout(timer);
          resolve(m);
          return;
        }
      }
    };
    onLine = scan;
    child.stdout.on('data', (d) => {
      out += d;
      scan(d);
    });
    child.once('exit', (code, signal) => {
      clearTimeout(timer);
      reject(new Error(
          `${name} exited (${code ?? signal}) before it was ready; stderr: ${err.slice(-800)}`));
    });
    child.once('error', (e) => {
      clearTimeout(timer);
      reject(new Error(`${name}: ${e.message}`));
    });
  });
  return {child, line, stderr: () => err};
}

// Starts the simulator with `scene` and the service with `config`, both on port 0. `stations`:
// the config's station ids, each connected to the scene's station of the same id (a scene of one
// station: to its only port). `editScene(scene)`, when given, changes a copy of the scene first.
export async function startSystem({
  gyrorts,
  sim,
  scene,
  config,
  dashboardDir,
  outDir,
  stations = ['rts-1'],
  editScene,
  serveArgs = [],
  timeoutMs = 60000
}) {
  const work = mkdtempSync(join(outDir, 'run-'));
  let sceneFile = scene;
  if (editScene) {
    const copy = JSON.parse(readFileSync(scene, 'utf8'));
    editScene(copy);
    sceneFile = join(work, 'scene.json');
    writeFileSync(sceneFile, JSON.stringify(copy, null, 1));
  }
  const listen = stations.flatMap(() => ['--listen', '127.0.0.1:0']);
  const s =
      start('gyrorts-sim', sim, ['--scene', sceneFile, ...listen, '--control', '127.0.0.1:0'], {
        cwd: work,
        ready: /^\s*(\{.*"geocom_port".*\})\s*$/,
        timeoutMs,
        logDir: work,
      });
  const ports = JSON.parse((await s.line)[1]);
  const instruments = stations.flatMap((id) => {
    const port = ports.geocom_ports?.[id] ?? (stations.length === 1 ? ports.geocom_port : null);
    if (!port) throw new Error(`the simulator has no station ${id}: ${JSON.stringify(ports)}`);
    return ['--instrument', `${id}=127.0.0.1:${port}`];
  });
  const g = start(
      'gyrorts', gyrorts,
      [
        'serve',
        '--config',
        config,
        '--listen',
        '127.0.0.1:0',
        ...instruments,
        // This run's own journal: the shipped config's is beside it, shared by every run.
        '--journal',
        join(work, 'journal'),
        ...serveArgs,
      ],
      {
        cwd: work,
        env: {GYRORTS_DASHBOARD_DIR: dashboardDir},
        ready: /gyrorts (?:api|serve): listening on (?:http:\/\/)?127\.0\.0\.1:(\d+)/,
        timeoutMs,
        logDir: work,
      });
  const port = Number((await g.line)[1]);
  return {
    work,
    base: `http://127.0.0.1:${port}`,
    simControl: `http://127.0.0.1:${ports.control_port}`,
    geocomPorts: ports.geocom_ports,
    service: g,
    simulator: s,
    cleanup: () => rmSync(work, {recursive: true, force: true}),
  };
}

// GET/POST on the service with a bearer token; answers {status, body}.
export async function call(base, method, path, token, body) {
  const headers = {Authorization: `Bearer ${token}`};
  if (body !== undefined) headers['Content-Type'] = 'application/json';
  const res = await fetch(
      base + path, {method, headers, body: body === undefined ? undefined : JSON.stringify(body)});
  const text = await res.text();
  let parsed = text;
  try {
    parsed = JSON.parse(text);
  } catch {
    // not JSON: kept as text
  }
  return {status: res.status, body: parsed};
}

// Polls `probe` (async, answers a truthy value when done) every `everyMs` until `timeoutMs`.
export async function until(what, probe, {timeoutMs = 30000, everyMs = 200} = {}) {
  const end = Date.now() + timeoutMs;
  let last;
  while (Date.now() < end) {
    try {
      last = await probe();
      if (last) return last;
    } catch (e) {
      last = e;
    }
    await new Promise((r) => setTimeout(r, everyMs));
  }
  throw new Error(`timed out after ${timeoutMs} ms waiting for ${what} (last: ${
      last instanceof Error ? last.message : JSON.stringify(last)})`);
}
