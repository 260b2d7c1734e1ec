// Muscle paths drawn as tubes: a cylinder per span between active points and a sphere at each point,
// so that they read at any zoom, unlike 1-pixel WebGL lines. All spans share two instanced meshes (one
// draw call each): with a software rasterizer a draw call per span halved the frame rate. The selected
// muscle has its own pair, drawn thicker, in the highlight colour and through the bones.

import * as THREE from 'three';
import { SCALES, HIGHLIGHT, colorFor } from './colors.js';

const RADIUS = 0.0032;
const SELECTED_RADIUS = 0.0055;
const UP = new THREE.Vector3(0, 1, 0);

class TubeBatch {
  constructor(root, material, renderOrder = 0) {
    this.root = root;
    this.material = material;
    this.renderOrder = renderOrder;
    this.capacity = 0;
    this.owners = { span: [], joint: [] };
    this.allocate(512);
  }

  allocate(capacity) {
    if (this.spans) {
      this.root.remove(this.spans, this.joints);
      this.spans.dispose();
      this.joints.dispose();
    }
    this.capacity = capacity;
    this.spans = new THREE.InstancedMesh(new THREE.CylinderGeometry(1, 1, 1, 6, 1, true), this.material, capacity);
    this.joints = new THREE.InstancedMesh(new THREE.SphereGeometry(1, 6, 4), this.material, capacity);
    for (const m of [this.spans, this.joints]) {
      m.instanceMatrix.setUsage(THREE.DynamicDrawUsage);
      m.setColorAt(0, new THREE.Color());
      m.instanceColor.setUsage(THREE.DynamicDrawUsage);
      m.renderOrder = this.renderOrder;
      m.frustumCulled = false;
      m.count = 0;
      this.root.add(m);
    }
  }

  // muscles: [{name, points, radius, color}]
  fill(muscles) {
    const needed = muscles.reduce((n, m) => n + m.points.length, 0);
    if (needed > this.capacity) this.allocate(Math.max(needed, 2 * this.capacity));
    const mat = new THREE.Matrix4();
    const q = new THREE.Quaternion();
    const a = new THREE.Vector3();
    const b = new THREE.Vector3();
    const d = new THREE.Vector3();
    const mid = new THREE.Vector3();
    const s = new THREE.Vector3();
    let ns = 0;
    let nj = 0;
    this.owners.span.length = 0;
    this.owners.joint.length = 0;
    for (const m of muscles) {
      const r = m.radius;
      m.points.forEach((p, i) => {
        a.fromArray(p);
        mat.compose(a, q.identity(), s.set(r * 1.15, r * 1.15, r * 1.15));
        this.joints.setMatrixAt(nj, mat);
        this.joints.setColorAt(nj, m.color);
        this.owners.joint[nj] = m.name;
        nj += 1;
        if (i + 1 >= m.points.length) return;
        b.fromArray(m.points[i + 1]);
        d.subVectors(b, a);
        const len = d.length();
        if (len < 1e-9) return;
        q.setFromUnitVectors(UP, d.divideScalar(len));
        mat.compose(mid.addVectors(a, b).multiplyScalar(0.5), q, s.set(r, len, r));
        this.spans.setMatrixAt(ns, mat);
        this.spans.setColorAt(ns, m.color);
        this.owners.span[ns] = m.name;
        ns += 1;
      });
    }
    this.spans.count = ns;
    this.joints.count = nj;
    for (const m of [this.spans, this.joints]) {
      m.instanceMatrix.needsUpdate = true;
      m.instanceColor.needsUpdate = true;
      m.computeBoundingSphere();
    }
  }

  ownerOf(hit) {
    if (hit.instanceId === undefined) return null;
    return (hit.object === this.spans ? this.owners.span : this.owners.joint)[hit.instanceId] ?? null;
  }
}

export function createMuscleLayer(stage, app) {
  const root = new THREE.Group();
  root.name = 'muscles';
  stage.scene.add(root);

  const normal = new TubeBatch(root, new THREE.MeshPhongMaterial({ color: 0xffffff, shininess: 30 }));
  const selected = new TubeBatch(root, new THREE.MeshPhongMaterial({
    color: 0xffffff, emissive: 0x40103c, shininess: 40, depthTest: false, transparent: true, opacity: 0.95,
  }), 5);

  const muscles = new Map(); // name -> {points, state}
  const drawnColors = new Map(); // name -> '#rrggbb' of the tube drawn last (the highlight when selected)
  let scaleName = 'force';

  function rebuild() {
    const scale = SCALES[scaleName];
    const list = [];
    const highlight = [];
    drawnColors.clear();
    for (const [name, e] of muscles) {
      if (app.shownMuscles && !app.shownMuscles.has(name) && name !== app.selectedMuscle) continue;
      if (name === app.selectedMuscle) {
        highlight.push({ name, points: e.points, radius: SELECTED_RADIUS, color: HIGHLIGHT });
        drawnColors.set(name, `#${HIGHLIGHT.getHexString()}`);
      } else {
        const color = colorFor(scale, e.state ? scale.value(e.state, app.muscle(name)) : NaN);
        list.push({ name, points: e.points, radius: RADIUS, color });
        drawnColors.set(name, `#${color.getHexString()}`);
      }
    }
    normal.fill(list);
    selected.fill(highlight);
    stage.requestRender();
  }

  function applyPose(geometry) {
    const next = new Map();
    for (const [name, m] of Object.entries(geometry.muscles ?? {})) {
      next.set(name, { points: (m.points ?? []).map((p) => [p[0], p[1], p[2]]), state: m });
    }
    muscles.clear();
    for (const [k, v] of next) muscles.set(k, v);
    rebuild();
  }

  // During a 3D drag the dragged point moves before the server answers.
  function drawPoints(name, points) {
    const e = muscles.get(name);
    if (!e) return;
    e.points = points.map((p) => [p[0], p[1], p[2]]);
    rebuild();
  }

  function setScale(name) {
    scaleName = SCALES[name] ? name : 'force';
    rebuild();
  }

  function pick(raycaster) {
    const hits = raycaster.intersectObjects([selected.spans, selected.joints, normal.spans, normal.joints], false);
    for (const hit of hits) {
      const owner = (hit.object === selected.spans || hit.object === selected.joints ? selected : normal).ownerOf(hit);
      if (owner) return owner;
    }
    return null;
  }

  // The colour the current scale gives a muscle, for the list's swatches.
  function colorOf(name) {
    const e = muscles.get(name);
    const scale = SCALES[scaleName];
    return `#${colorFor(scale, e?.state ? scale.value(e.state, app.muscle(name)) : NaN).getHexString()}`;
  }

  return {
    root,
    colorOf,
    applyPose,
    drawPoints,
    setScale,
    get scale() { return scaleName; },
    refreshSelection: rebuild,
    pathPoints: (name) => (muscles.get(name)?.points ?? []).map((p) => [...p]),
    // The colour the muscle's tube was last drawn in ('#rrggbb'), or null when it is not drawn.
    drawnColor: (name) => drawnColors.get(name) ?? null,
    state: (name) => muscles.get(name)?.state ?? null,
    pick,
  };
}
