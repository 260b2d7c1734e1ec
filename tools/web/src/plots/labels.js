// Words a surgeon reads on an axis, from the engine's names. The API speaks SI (metres) and degrees;
// lengths and moment arms are shown in millimetres, as the muscle editor and the surgery plans state them.

// Sign conventions of the Delp 1990 / OpenSim lower-limb coordinates: a bare "knee angle" axis does not say
// that flexion is negative, and a moment's sign means nothing without it.
const SIGN_HINTS = {
  hip_flexion: { axis: 'flexion +', moment: '+ flexion' },
  hip_adduction: { axis: 'adduction +', moment: '+ adduction' },
  hip_rotation: { axis: 'internal +', moment: '+ internal rotation' },
  knee_angle: { axis: 'flexion −', moment: '+ extension' },
  ankle_angle: { axis: 'dorsiflexion +', moment: '+ dorsiflexion' },
  subtalar_angle: { axis: 'inversion +', moment: '+ inversion' },
  mtp_angle: { axis: 'extension +', moment: '+ extension' },
};

function splitSide(name) {
  const m = /^(.*)_(r|l)$/.exec(name);
  if (!m) return { base: name, side: '' };
  return { base: m[1], side: m[2] === 'r' ? 'right' : 'left' };
}

/** "knee_angle_r" → "Knee angle, right". */
export function coordinateName(name) {
  const { base, side } = splitSide(name);
  const words = base.replace(/_/g, ' ');
  const text = words.charAt(0).toUpperCase() + words.slice(1);
  return side ? `${text}, ${side}` : text;
}

/** Axis label of a coordinate: "Knee angle, right (deg; flexion −)". */
export function coordinateAxisLabel(name, unit) {
  const hint = SIGN_HINTS[splitSide(name).base];
  const inner = [unit, hint && hint.axis].filter(Boolean).join('; ');
  return inner ? `${coordinateName(name)} (${inner})` : coordinateName(name);
}

// text: the menu entry and titles; axis: the y-axis label, short enough to stand beside a plot 250 px high.
export const QUANTITIES = [
  { value: 'moment', text: 'Joint moment', axis: 'Moment', needsAbout: true },
  { value: 'tendon_force', text: 'Tendon force', axis: 'Tendon force' },
  { value: 'active_fiber_force', text: 'Active fiber force', axis: 'Active fiber force' },
  { value: 'passive_fiber_force', text: 'Passive fiber force', axis: 'Passive fiber force' },
  { value: 'moment_arm', text: 'Moment arm', axis: 'Moment arm', needsAbout: true },
  { value: 'length', text: 'Musculotendon length', axis: 'Musculotendon length' },
  { value: 'fiber_length', text: 'Fiber length', axis: 'Fiber length' },
  { value: 'normalized_fiber_length', text: 'Normalized fiber length', axis: 'Fiber length' },
];

export function quantityInfo(quantity) {
  return QUANTITIES.find((q) => q.value === quantity) || { value: quantity, text: quantity };
}

/**
 * How a quantity is shown: its label, display unit and the factor from the server's unit.
 * serverUnit is what the sweep response named; only metres are rescaled.
 */
export function quantityDisplay(quantity, serverUnit, about) {
  const info = quantityInfo(quantity);
  let unit = serverUnit || '';
  let scale = 1;
  if (unit === 'm') {
    unit = 'mm';
    scale = 1000;
  }
  if (quantity === 'normalized_fiber_length') unit = 'l / l₀';
  let hint = '';
  let short = info.text;
  if (info.needsAbout && about) {
    const h = SIGN_HINTS[splitSide(about).base];
    if (h) hint = h.moment;
    short = `${info.text} about ${coordinateName(about).toLowerCase()}`;
  }
  const inner = [unit, hint].filter(Boolean).join('; ');
  const axis = info.axis || info.text;
  return { label: inner ? `${axis} (${inner})` : axis, unit, scale, short };
}

export function muscleName(name) {
  return name.startsWith('group:') ? `${name.slice(6).replace(/_/g, ' ')} (group)` : name;
}

/** "Joint moment about ankle angle, right vs ankle angle, right" said once: "Joint moment vs ankle angle, right". */
export function plotSubject(quantity, about, x) {
  const info = quantityInfo(quantity);
  const xs = coordinateName(x).toLowerCase();
  if (info.needsAbout && about && about !== x) return `${info.text} about ${coordinateName(about).toLowerCase()} vs ${xs}`;
  return `${info.text} vs ${xs}`;
}
