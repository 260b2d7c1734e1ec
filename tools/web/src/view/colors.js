// Colour scales for muscle paths. Force is read relative to the muscle's own F0, so a small muscle
// at full force looks as loaded as a large one; fiber length diverges about l0 (normalized 1).

import * as THREE from 'three';

export const SCALES = {
  force: {
    label: 'Tendon force (% of F0)',
    min: 0,
    max: 1,
    ticks: [[0, '0'], [0.25, '25'], [0.5, '50'], [0.75, '75'], [1, '≥100']],
    stops: ['#3f6fd8', '#3cb9c8', '#7bd04a', '#f2c230', '#d8342c'],
    value: (m, spec) => (spec ? m.tendon_force / spec.parameters.max_isometric_force : 0),
  },
  fiber: {
    label: 'Normalized fiber length (l / l0)',
    min: 0.5,
    max: 1.5,
    ticks: [[0.5, '≤0.5'], [0.75, '0.75'], [1, '1.0'], [1.25, '1.25'], [1.5, '≥1.5']],
    stops: ['#2f6bd6', '#8fb0e8', '#e6e6e6', '#eb9a80', '#d33a2c'],
    value: (m) => m.normalized_fiber_length,
  },
  none: {
    label: 'Uniform',
    min: 0,
    max: 1,
    ticks: [],
    stops: ['#c8453a', '#c8453a'],
    value: () => 0,
  },
};

export const HIGHLIGHT = new THREE.Color('#ff3df0');

const cache = new Map();
function stopsOf(scale) {
  if (!cache.has(scale)) cache.set(scale, scale.stops.map((s) => new THREE.Color(s)));
  return cache.get(scale);
}

export function colorFor(scale, value, target = new THREE.Color()) {
  const stops = stopsOf(scale);
  if (!Number.isFinite(value)) return target.set('#7d7d7d');
  const t = Math.min(1, Math.max(0, (value - scale.min) / (scale.max - scale.min)));
  const x = t * (stops.length - 1);
  const i = Math.min(stops.length - 2, Math.floor(x));
  return target.copy(stops[i]).lerp(stops[i + 1], x - i);
}

export function cssGradient(scale) {
  return `linear-gradient(to right, ${scale.stops.join(', ')})`;
}
