// Motion-capture markers in the view: the model's own (GET /api/model `markers`, in segment frames, placed
// with each pose's segment transforms) and, when a .trc is loaded beside a motion, the experimental ones
// (GET/POST /api/markers, in ground) at the playback time. As in OpenSim's viewer the model's markers are
// pink and the experimental ones blue; a fixed model marker (one marker placement leaves alone) is an
// orange cube, so that it reads without colour too. Each kind is one instanced mesh: one draw call, as
// the muscles are, because a software rasterizer pays per call. A marker not seen in a frame is hidden.

import * as THREE from 'three';
import { frameBracket } from '../timeline.js';

const MODEL_RADIUS = 0.009;
const EXPERIMENTAL_RADIUS = 0.007;

export const MARKER_COLOURS = { free: '#ff5fa2', fixed: '#ffa23d', experimental: '#4aa8ff' };

function instanced(geometry, colour, capacity, root) {
  const mesh = new THREE.InstancedMesh(geometry, new THREE.MeshPhongMaterial({ color: colour, shininess: 40 }), capacity);
  mesh.count = 0;
  mesh.frustumCulled = false;
  mesh.renderOrder = 5;
  root.add(mesh);
  return mesh;
}

export function createMarkerLayer(stage, app) {
  const root = new THREE.Group();
  root.name = 'markers';
  stage.scene.add(root);

  const sphere = new THREE.SphereGeometry(MODEL_RADIUS, 16, 12);
  const cube = new THREE.BoxGeometry(1.6 * MODEL_RADIUS, 1.6 * MODEL_RADIUS, 1.6 * MODEL_RADIUS);
  const small = new THREE.SphereGeometry(EXPERIMENTAL_RADIUS, 12, 8);
  let free = instanced(sphere, MARKER_COLOURS.free, 1, root);
  let fixed = instanced(cube, MARKER_COLOURS.fixed, 1, root);
  let measured = instanced(small, MARKER_COLOURS.experimental, 1, root);

  let modelMarkers = [];     // [{name, segment, location, fixed}] of app.model
  let drawnModel = [];       // [{name, segment, fixed, position | null}] as drawn, in model order
  let trial = null;          // {file, names, time, positions: [frame][marker] → [x,y,z] | null}
  let trialTime = null;      // the time experimental markers are drawn at
  let drawnTrial = [];       // [{name, position | null}]
  let shown = true;

  // A mesh holds at most its capacity: grow it (new buffers) when a model or trial needs more.
  function ensure(mesh, n, geometry, colour) {
    if (n <= mesh.instanceMatrix.count) return mesh;
    root.remove(mesh);
    mesh.dispose();
    return instanced(geometry, colour, Math.max(n, 2 * mesh.instanceMatrix.count), root);
  }

  const m4 = new THREE.Matrix4();
  const hidden = new THREE.Matrix4().makeScale(0, 0, 0);

  function groundOf(marker) {
    if (marker.segment === 'ground') return [...marker.location];
    const t = app.geometry?.segments?.[marker.segment];
    if (!t) return null;
    const [x, y, z] = marker.location;
    const R = t.R;
    return [R[0] * x + R[1] * y + R[2] * z + t.p[0], R[3] * x + R[4] * y + R[5] * z + t.p[1], R[6] * x + R[7] * y + R[8] * z + t.p[2]];
  }

  function setModel(model) {
    modelMarkers = model?.markers ?? [];
    const nFixed = modelMarkers.filter((k) => k.fixed).length;
    free = ensure(free, modelMarkers.length - nFixed, sphere, MARKER_COLOURS.free);
    fixed = ensure(fixed, nFixed, cube, MARKER_COLOURS.fixed);
    applyPose();
  }

  // Places the model's markers with the segment transforms of the pose drawn now (app.geometry).
  function applyPose() {
    drawnModel = [];
    let nf = 0;
    let nx = 0;
    for (const k of modelMarkers) {
      const p = groundOf(k);
      drawnModel.push({ name: k.name, segment: k.segment, fixed: !!k.fixed, position: p });
      const mesh = k.fixed ? fixed : free;
      const i = k.fixed ? nx++ : nf++;
      mesh.setMatrixAt(i, p ? m4.makeTranslation(p[0], p[1], p[2]) : hidden);
    }
    free.count = nf;
    fixed.count = nx;
    for (const mesh of [free, fixed]) {
      mesh.instanceMatrix.needsUpdate = true;
      mesh.computeBoundingSphere();
    }
    stage.requestRender();
  }

  // The experimental markers at `time`: linear between the two frames around it when the marker is in
  // both, else the nearer frame's (hidden when it is missing there).
  function positionsAt(time) {
    const { lo, hi, w } = frameBracket(trial.time, time);
    return trial.names.map((name, m) => {
      const a = trial.positions[lo][m];
      const b = trial.positions[hi][m];
      if (a && b) return { name, position: a.map((v, c) => v + w * (b[c] - v)) };
      const nearest = w < 0.5 ? a : b;
      return { name, position: nearest ? [...nearest] : null };
    });
  }

  function drawTrial() {
    drawnTrial = trial && trialTime != null ? positionsAt(trialTime) : [];
    measured = ensure(measured, drawnTrial.length, small, MARKER_COLOURS.experimental);
    drawnTrial.forEach((k, i) => {
      const p = k.position;
      measured.setMatrixAt(i, p ? m4.makeTranslation(p[0], p[1], p[2]) : hidden);
    });
    measured.count = drawnTrial.length;
    measured.instanceMatrix.needsUpdate = true;
    if (drawnTrial.length) measured.computeBoundingSphere();
    stage.requestRender();
  }

  function setTrial(data) {
    trial = data && data.time?.length ? data : null;
    trialTime = trial ? trial.time[0] : null;
    drawTrial();
  }

  function setTime(time) {
    if (!trial) return;
    trialTime = time;
    drawTrial();
  }

  function setShown(on) {
    shown = !!on;
    root.visible = shown;
    stage.requestRender();
  }

  // The marker under a picking ray, or null: {kind: 'model'|'experimental', name, ...}.
  function pick(raycaster) {
    if (!shown) return null;
    const hits = raycaster.intersectObjects([free, fixed, measured], false).filter((h) => h.instanceId != null);
    if (!hits.length) return null;
    const { object, instanceId } = hits[0];
    if (object === measured) {
      const k = drawnTrial[instanceId];
      return k?.position ? { kind: 'experimental', name: k.name, file: trial.file, time: trialTime } : null;
    }
    const list = drawnModel.filter((k) => k.fixed === (object === fixed));
    const k = list[instanceId];
    return k?.position ? { kind: 'model', ...k } : null;
  }

  // Hover names the marker under the mouse in the view's corner (after the muscles' own hover, which
  // this overrides when a marker is hit).
  const raycaster = new THREE.Raycaster();
  const ndc = new THREE.Vector2();
  const canvas = stage.renderer.domElement;
  canvas.addEventListener('pointermove', (event) => {
    if (event.buttons) return;
    const rect = canvas.getBoundingClientRect();
    ndc.set(((event.clientX - rect.left) / rect.width) * 2 - 1, -((event.clientY - rect.top) / rect.height) * 2 + 1);
    raycaster.setFromCamera(ndc, stage.camera);
    const k = pick(raycaster);
    if (!k) return;
    app.emit('hover', k.kind === 'model'
      ? `${k.name} · model marker on ${k.segment}${k.fixed ? ' · fixed (marker placement leaves it)' : ''}`
      : `${k.name} · experimental marker · ${k.file} at ${k.time.toFixed(3)} s`);
  });

  // Where a drawn marker is on the page (client pixels), for tests; null when it is not drawn.
  function screenPosition(name, kind = 'model') {
    const k = (kind === 'model' ? drawnModel : drawnTrial).find((d) => d.name === name);
    if (!k?.position) return null;
    const rect = canvas.getBoundingClientRect();
    const v = new THREE.Vector3(...k.position).project(stage.camera);
    return { x: rect.left + ((v.x + 1) / 2) * rect.width, y: rect.top + ((1 - v.y) / 2) * rect.height };
  }

  // What is drawn now, as a test reads it.
  function summary() {
    return {
      shown,
      model: drawnModel.map((k) => ({ ...k, style: k.fixed ? 'fixed' : 'free' })),
      experimental: { file: trial?.file ?? null, time: trialTime, markers: drawnTrial },
      drawn: { free: free.count, fixed: fixed.count, experimental: measured.count },
      colours: MARKER_COLOURS,
    };
  }

  return { setModel, applyPose, setTrial, setTime, setShown, pick, screenPosition, summary, get shown() { return shown; } };
}
