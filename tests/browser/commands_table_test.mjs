// commands_table_test.mjs: the dashboard's command table (api/dashboard/js/commands.js) against
// the station's transition table in service/station/state_machine.{hpp,cpp}, read from the C++
// source, and the command names the API accepts (api/station_handlers.cpp).

import assert from 'node:assert/strict';
import {readFileSync} from 'node:fs';
import {join, resolve} from 'node:path';
import {test} from 'node:test';
import {pathToFileURL} from 'node:url';

const source = process.env.GYRORTS_SOURCE_DIR ?? resolve(import.meta.dirname, '../..');
const read = (p) => readFileSync(join(source, p), 'utf8');
const page = await import(pathToFileURL(join(source, 'api/dashboard/js/commands.js')).href);

// The C++ side: enum order, names, rows.
const header = read('service/station/state_machine.hpp');
const impl = read('service/station/state_machine.cpp');

function enumMembers(name) {
  const body = new RegExp(`enum class ${name}[^{]*\\{([^}]*)\\}`).exec(header)[1];
  return body.split('\n')
      .map((l) => l.replace(/\/\/.*$/, '').trim())
      .join(' ')
      .split(',')
      .map((s) => s.trim())
      .filter(Boolean);
}

function stringArray(name) {
  const body = new RegExp(`${name}\\{([^;]*)\\};`).exec(impl)[1];
  return [...body.matchAll(/"([^"]+)"/g)].map((m) => m[1]);
}

const states = enumMembers('station_state');
const events = enumMembers('station_event_kind');
const stateNames = stringArray('state_names');
const eventNames = stringArray('event_names');
// Instructions are the events up to and including `reset` (state_machine.cpp: is_instruction).
const instructions = events.slice(0, events.indexOf('reset') + 1);
const apiName = (member) => eventNames[events.indexOf(member)];
const stateName = (member) => stateNames[states.indexOf(member)];

const rows = [...impl.matchAll(/transition_row\{s::(\w+), e::(\w+), s::(\w+)\}/g)].map(
    (m) => ({
      from: stateName(m[1]),
      event: m[2],
      to: stateName(m[3]),
    }));

test('the C++ source was read', () => {
  assert.equal(states.length, stateNames.length);
  assert.equal(events.length, eventNames.length);
  assert.ok(rows.length > 20, `only ${rows.length} rows found`);
  assert.ok(rows.every((r) => r.from && r.to), 'every row names known states');
});

test(
    'the page knows every state, in the same order',
    () => { assert.deepEqual([...page.STATES], stateNames); });

test('each state offers exactly the instructions of the transition table', () => {
  for (const state of stateNames) {
    const expected = rows.filter((r) => r.from === state && instructions.includes(r.event))
                         .map((r) => `${apiName(r.event)} -> ${r.to}`)
                         .sort();
    const shown = page.INSTRUCTIONS[state].map(([c, next]) => `${c} -> ${next}`).sort();
    assert.deepEqual(shown, expected, `state ${state}`);
  }
});

test('validCommands adds the mode switch and isValid agrees with the table', () => {
  for (const state of stateNames) {
    const auto = page.validCommands(state, true).map((c) => c.command);
    const manual = page.validCommands(state, false).map((c) => c.command);
    assert.equal(auto.at(-1), 'manual');
    assert.equal(manual.at(-1), 'auto');
    for (const member of instructions) {
      const name = apiName(member);
      const inTable = rows.some((r) => r.from === state && r.event === member);
      assert.equal(page.isValid(state, name), inTable, `${name} in ${state}`);
      assert.equal(auto.includes(name), inTable, `${name} offered in ${state}`);
    }
  }
});

test('every command the API accepts has a description on the page', () => {
  const handlers = read('api/station_handlers.cpp');
  const list = /known_commands\{([^;]*)\};/.exec(handlers)[1];
  const accepted = [...list.matchAll(/"([^"]+)"/g)].map((m) => m[1]).sort();
  const expected = [...instructions.map(apiName), 'auto', 'manual'].sort();
  assert.deepEqual(accepted, expected, 'the API accepts the instructions and the mode switch');
  for (const c of accepted) assert.ok(page.DESCRIPTIONS[c], `description of ${c}`);
});

test('stateClass gives every state a colour class', () => {
  const classes = new Set(['off', 'setup', 'ready', 'busy', 'ok', 'warn', 'alarm']);
  for (const state of stateNames) assert.ok(classes.has(page.stateClass(state)), state);
  assert.equal(page.stateClass('tracking'), 'ok');
  assert.equal(page.humanState('set_up'), 'set up');
});
