// Muscle paths drawn as tubes (a cylinder per span between active points, a sphere at each point) so
// that they read at any zoom, unlike 1-pixel WebGL lines; coloured by a scale from colors.js.

import * as THREE from 'three';
import { SCALES, HIGHLIGHT, colorFor } from './colors.js';

const RADIUS = 0.0028;
const SELECTED_RADIUS = 0.0048;
const UNIT_CYLINDER = new THREE.CylinderGeometry(1, 1, 1, 10, 1, true);
const UNIT_SPHERE = new THREE.SphereGeometry(1, 10, 8);
const UP = new THREE.Vector3(0, 1, 0);

export function createMuscleLayer(stage, app) {
  const root = new THREE.Group();
  root.name = 'muscles';
  stage.scene.add(root);

  const muscles = new Map(); // name -> {group, material, spans: [], joints: [], points}
  let scaleName = 'force';

  function entry(name) {
    if (!muscles.has(name)) {
      const group = new THREE.Group();
      group.name = name;
      root.add(group);
      const material = new THREE.MeshPhongMaterial({ color: 0xc8453a, shininess: 30 });
      muscles.set(name, { group, material, spans: [], joints: [], points: [], state: null });
    }
    return muscles.get(name);
  }

  const a = new THREE.Vector3();
  const b = new THREE.Vector3();
  const d = new THREE.Vector3();

  function draw(name, points) {
    const e = entry(name);
    e.points = points.map((p) => [p[0], p[1], p[2]]);
    const selected = app.selectedMuscle === name;
    const r = selected ? SELECTED_RADIUS : RADIUS;
    const spans = Math.max(0, points.length - 1);
    while (e.spans.length < spans) {
      const mesh = new THREE.Mesh(UNIT_CYLINDER, e.material);
      mesh.userData.muscle = name;
      e.group.add(mesh);
      e.spans.push(mesh);
    }
    while (e.joints.length < points.length) {
      const mesh = new THREE.Mesh(UNIT_SPHERE, e.material);
      mesh.userData.muscle = name;
      e.group.add(mesh);
      e.joints.push(mesh);
    }
    e.spans.forEach((mesh, i) => {
      mesh.visible = i < spans;
      if (!mesh.visible) return;
      a.fromArray(points[i]);
      b.fromArray(points[i + 1]);
      d.subVectors(b, a);
      const len = d.length();
      mesh.position.addVectors(a, b).multiplyScalar(0.5);
      if (len > 1e-9) mesh.quaternion.setFromUnitVectors(UP, d.divideScalar(len));
      mesh.scale.set(r, Math.max(len, 1e-6), r);
    });
    e.joints.forEach((mesh, i) => {
      mesh.visible = i < points.length;
      if (!mesh.visible) return;
      mesh.position.fromArray(points[i]);
      mesh.scale.setScalar(r * 1.15);
    });
  }

  function recolor(name) {
    const e = muscles.get(name);
    if (!e) return;
    if (app.selectedMuscle === name) {
      e.material.color.copy(HIGHLIGHT);
      e.material.emissive.setHex(0x40103c);
    } else {
      const scale = SCALES[scaleName];
      colorFor(scale, e.state ? scale.value(e.state, app.muscle(name)) : NaN, e.material.color);
      e.material.emissive.setHex(0x000000);
    }
  }

  function applyPose(geometry) {
    const seen = new Set();
    for (const [name, m] of Object.entries(geometry.muscles ?? {})) {
      seen.add(name);
      entry(name).state = m;
      draw(name, m.points ?? []);
      recolor(name);
    }
    for (const [name, e] of muscles) {
      if (!seen.has(name)) {
        root.remove(e.group);
        muscles.delete(name);
      }
    }
  }

  // During a 3D drag the dragged point moves before the server answers.
  function drawPoints(name, points) {
    draw(name, points);
    recolor(name);
    stage.requestRender();
  }

  function setScale(name) {
    scaleName = SCALES[name] ? name : 'force';
    for (const n of muscles.keys()) recolor(n);
    stage.requestRender();
  }

  function refreshSelection() {
    for (const [name, e] of muscles) {
      draw(name, e.points);
      recolor(name);
    }
    stage.requestRender();
  }

  return {
    root,
    applyPose,
    drawPoints,
    setScale,
    get scale() { return scaleName; },
    refreshSelection,
    pathPoints: (name) => (muscles.get(name)?.points ?? []).map((p) => [...p]),
    state: (name) => muscles.get(name)?.state ?? null,
    pickables: () => [...muscles.values()].flatMap((e) => [...e.spans, ...e.joints].filter((m) => m.visible)),
  };
}
