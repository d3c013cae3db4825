// commands.js: which operator instructions are valid in which station state (mirrors the
// instruction rows of service/station/state_machine.cpp; the server stays the judge: it answers
// 409 invalid_in_state when the table here and the station disagree).

// state -> [[instruction, next state], ...], in the order the buttons are shown.
export const INSTRUCTIONS = Object.freeze({
  disconnected: [],
  idle: [
    ['level', 'levelling'],
    ['orient', 'orienting'],
    ['moved', 'levelling'],
  ],
  levelling: [['reset', 'idle']],
  orienting: [['reset', 'idle']],
  ready_for_control_point: [
    ['search_control_point', 'searching_control_point'],
    ['orient', 'orienting'],
    ['register', 'registering_control_point'],
    ['moved', 'levelling'],
    ['reset', 'idle'],
  ],
  searching_control_point: [
    ['stop', 'ready_for_control_point'],
    ['reset', 'idle'],
  ],
  control_point_found: [
    ['accept', 'registering_control_point'],
    ['refuse', 'ready_for_control_point'],
    ['moved', 'levelling'],
    ['reset', 'idle'],
  ],
  registering_control_point: [['reset', 'idle']],
  set_up: [
    ['search_target', 'searching_target'],
    ['search_control_point', 'searching_control_point'],
    ['moved', 'levelling'],
    ['reset', 'idle'],
  ],
  searching_target: [
    ['stop', 'set_up'],
    ['moved', 'levelling'],
    ['reset', 'idle'],
  ],
  target_found: [
    ['accept', 'tracking'],
    ['track', 'tracking'],
    ['refuse', 'set_up'],
    ['moved', 'levelling'],
    ['reset', 'idle'],
  ],
  tracking: [
    ['stop', 'set_up'],
    ['moved', 'levelling'],
    ['reset', 'idle'],
  ],
  target_lost: [
    ['search_target', 'searching_target'],
    ['stop', 'set_up'],
    ['moved', 'levelling'],
    ['reset', 'idle'],
  ],
  alert: [
    ['level', 'levelling'],
    ['moved', 'levelling'],
    ['reset', 'idle'],
  ],
  calibrating_gyro: [
    ['stop', 'set_up'],
    ['moved', 'levelling'],
    ['reset', 'idle'],
  ],
});

// The states a gyro calibration starts from (POST /stations/{id}/gyro_calibrations; the set-up
// must also be a free station on two control points or more: the server says so otherwise).
export const CALIBRATION_STATES = Object.freeze(new Set(['set_up', 'tracking', 'target_lost']));

// Every state the station can be in, in the order of the paper's Fig. 4.
export const STATES = Object.freeze(Object.keys(INSTRUCTIONS));

// What each button says when hovered.
export const DESCRIPTIONS = Object.freeze({
  level: 'Level: run the levelling device, or read the compensator when there is none',
  orient: 'Gyro north seek (orientation)',
  search_control_point: 'Search the control point (ATR / PowerSearch)',
  accept: 'Accept the prism found',
  refuse: 'Refuse the prism found',
  register: 'Compute the set-up from the control points registered so far',
  search_target: 'Search the target',
  track: 'Start the tracking-measuring loop on the prism found',
  stop: 'Stop searching, tracking or calibrating (a calibration stopped stores nothing)',
  moved: 'The support advanced: set up again from levelling',
  reset: 'Start again from scratch (keeps the link)',
  auto: 'Automatic mode: the station gives its own instructions',
  manual: 'Manual mode: only the operator gives instructions',
});

// Instructions that need a confirmation click: they throw away the set-up.
export const DESTRUCTIVE = Object.freeze(new Set(['moved', 'reset']));

// The instructions valid in `state`, as [{command, next}], followed by the mode switch
// ("manual" while automatic, "auto" while manual), which the station takes in every state.
export function validCommands(state, automatic) {
  const rows = INSTRUCTIONS[state] ?? [];
  const out = rows.map(([command, next]) => ({command, next}));
  out.push({command: automatic ? 'manual' : 'auto', next: state});
  return out;
}

// True when `command` is an instruction valid in `state` (the mode switch always is).
export function isValid(state, command) {
  if (command === 'auto' || command === 'manual') return true;
  return (INSTRUCTIONS[state] ?? []).some(([c]) => c === command);
}

// The broad class of a state, for its colour: 'off', 'setup', 'ready', 'busy', 'ok', 'warn',
// 'alarm'.
export function stateClass(state) {
  switch (state) {
    case 'disconnected':
      return 'off';
    case 'idle':
    case 'ready_for_control_point':
    case 'control_point_found':
      return 'setup';
    case 'levelling':
    case 'orienting':
    case 'searching_control_point':
    case 'registering_control_point':
    case 'searching_target':
    case 'calibrating_gyro':
      return 'busy';
    case 'set_up':
    case 'target_found':
      return 'ready';
    case 'tracking':
      return 'ok';
    case 'target_lost':
      return 'warn';
    case 'alert':
      return 'alarm';
    default:
      return 'off';
  }
}

// "searching_control_point" -> "searching control point".
export function humanState(state) { return String(state ?? 'unknown').replaceAll('_', ' '); }
