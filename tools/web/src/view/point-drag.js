// The selected muscle's path points as handles in 3D. A handle is dragged on the plane through it that
// faces the camera; on release the ground position goes back into the point's segment frame,
// l = R^T (g - p), and the muscle's path is PATCHed.

import * as THREE from 'three';

const HANDLE = new THREE.SphereGeometry(0.0065, 14, 10);

export function createPointHandles(stage, app, muscles) {
  const root = new THREE.Group();
  root.name = 'path-point-handles';
  root.renderOrder = 10;
  stage.scene.add(root);

  const materials = {
    point: new THREE.MeshBasicMaterial({ color: 0xffffff, depthTest: false, transparent: true, opacity: 0.95 }),
    selected: new THREE.MeshBasicMaterial({ color: 0xffd23d, depthTest: false, transparent: true, opacity: 1 }),
    inactive: new THREE.MeshBasicMaterial({ color: 0x9aa3ad, depthTest: false, transparent: true, opacity: 0.45 }),
    moving: new THREE.MeshBasicMaterial({ color: 0x61d2ff, depthTest: false, transparent: true, opacity: 0.8 }),
  };

  let handles = [];
  let dragging = null;

  function worldOf(point) {
    const t = app.geometry?.segments?.[point.segment];
    if (!t) return null;
    const [x, y, z] = point.location;
    const R = t.R;
    return new THREE.Vector3(
      R[0] * x + R[1] * y + R[2] * z + t.p[0],
      R[3] * x + R[4] * y + R[5] * z + t.p[1],
      R[6] * x + R[7] * y + R[8] * z + t.p[2]);
  }

  function localOf(segment, g) {
    const t = app.geometry.segments[segment];
    const R = t.R;
    const d = [g.x - t.p[0], g.y - t.p[1], g.z - t.p[2]];
    return [
      R[0] * d[0] + R[3] * d[1] + R[6] * d[2],
      R[1] * d[0] + R[4] * d[1] + R[7] * d[2],
      R[2] * d[0] + R[5] * d[1] + R[8] * d[2]];
  }

  function rebuild() {
    if (dragging) return;
    for (const h of handles) root.remove(h);
    handles = [];
    const muscle = app.selectedMuscle ? app.muscle(app.selectedMuscle) : null;
    if (!muscle || !app.geometry) {
      stage.requestRender();
      return;
    }
    const drawn = app.geometry.muscles?.[muscle.name];
    const activeIndices = new Set(drawn?.point_indices ?? []);
    const activeNames = new Set(drawn?.point_names ?? []);
    const isActive = (point, index) => (drawn?.point_indices ? activeIndices.has(index) : activeNames.has(point.name));
    muscle.path.forEach((point, index) => {
      const g = worldOf(point);
      if (!g) return;
      const kind = point.kind ?? 'fixed';
      let material = materials.point;
      if (kind === 'moving') material = materials.moving;
      else if (!isActive(point, index)) material = materials.inactive;
      if (index === app.selectedPoint) material = materials.selected;
      const h = new THREE.Mesh(HANDLE, material);
      h.position.copy(g);
      h.renderOrder = 10;
      h.userData = { index, point, draggable: kind !== 'moving' };
      root.add(h);
      handles.push(h);
    });
    stage.requestRender();
  }

  const raycaster = new THREE.Raycaster();
  const ndc = new THREE.Vector2();
  function ray(event) {
    const rect = stage.renderer.domElement.getBoundingClientRect();
    ndc.set(((event.clientX - rect.left) / rect.width) * 2 - 1, -((event.clientY - rect.top) / rect.height) * 2 + 1);
    raycaster.setFromCamera(ndc, stage.camera);
    return raycaster;
  }

  function hitHandle(event) {
    const hits = ray(event).intersectObjects(handles, false);
    return hits.length ? hits[0].object : null;
  }

  function hitMuscle(event) {
    return muscles.pick(ray(event));
  }

  const canvas = stage.renderer.domElement;
  let down = null;

  canvas.addEventListener('pointerdown', (event) => {
    if (event.button !== 0) return;
    down = { x: event.clientX, y: event.clientY };
    const hit = hitHandle(event);
    if (!hit) return;
    app.selectPoint(hit.userData.index);
    // selecting rebuilds the handles (the selected one turns yellow): drag the new one
    const h = handles.find((hh) => hh.userData.index === hit.userData.index) ?? hit;
    if (!h.userData.draggable) return;
    const normal = stage.camera.getWorldDirection(new THREE.Vector3());
    dragging = { handle: h, plane: new THREE.Plane().setFromNormalAndCoplanarPoint(normal, h.position), moved: false };
    stage.controls.enabled = false;
    canvas.setPointerCapture(event.pointerId);
    event.preventDefault();
  }, { capture: true }); // before OrbitControls' own listener, so that a handle drag never orbits

  canvas.addEventListener('pointermove', (event) => {
    if (!dragging) return;
    const g = new THREE.Vector3();
    if (!ray(event).ray.intersectPlane(dragging.plane, g)) return;
    dragging.handle.position.copy(g);
    dragging.moved = true;
    const { point } = dragging.handle.userData;
    const drawn = app.geometry?.muscles?.[app.selectedMuscle];
    if (drawn) {
      const { index } = dragging.handle.userData;
      const i = drawn.point_indices ? drawn.point_indices.indexOf(index) : (drawn.point_names ?? []).indexOf(point.name);
      if (i >= 0) {
        const pts = drawn.points.map((p) => [...p]);
        pts[i] = [g.x, g.y, g.z];
        muscles.drawPoints(app.selectedMuscle, pts);
      }
    }
    app.emit('point-dragging', { muscle: app.selectedMuscle, index: dragging.handle.userData.index, location: localOf(point.segment, g) });
    stage.requestRender();
  });

  async function endDrag(event) {
    const wasClick = down && event && Math.hypot(event.clientX - down.x, event.clientY - down.y) < 4;
    down = null;
    if (!dragging) {
      if (wasClick) {
        const name = hitMuscle(event);
        if (name) app.selectMuscle(name);
      }
      return;
    }
    const { handle, moved } = dragging;
    dragging = null;
    stage.controls.enabled = true;
    if (!moved) return;
    const muscle = app.muscle(app.selectedMuscle);
    const { index, point } = handle.userData;
    const location = localOf(point.segment, handle.position);
    const path = muscle.path.map((p, i) => (i === index ? { ...p, location } : p));
    try {
      await app.api.patch(`/api/muscles/${encodeURIComponent(muscle.name)}`, { path });
      app.status(`${muscle.name}: moved ${point.name} to (${location.map((v) => (v * 1000).toFixed(1)).join(', ')}) mm in ${point.segment}`);
      await app.reloadModel();
    } catch (err) {
      app.report(err, `move ${point.name}`);
      rebuild();
    }
  }
  canvas.addEventListener('pointerup', endDrag);
  canvas.addEventListener('pointercancel', () => {
    dragging = null;
    stage.controls.enabled = true;
    rebuild();
  });

  // Hover: the muscle under the mouse is named in the view's corner.
  canvas.addEventListener('pointermove', (event) => {
    if (dragging || event.buttons) return;
    const h = hitHandle(event);
    if (h) {
      const p = h.userData.point;
      app.emit('hover', `${p.name} · ${p.kind ?? 'fixed'} point on ${p.segment}${h.userData.draggable ? ' · drag to move' : ''}`);
      canvas.style.cursor = h.userData.draggable ? 'grab' : 'default';
      return;
    }
    canvas.style.cursor = '';
    const name = hitMuscle(event);
    const m = name ? app.geometry?.muscles?.[name] : null;
    app.emit('hover', m
      ? `${name} · tendon force ${m.tendon_force.toFixed(0)} N · l/l0 ${m.normalized_fiber_length.toFixed(2)} · length ${(m.length * 1000).toFixed(0)} mm · click to select`
      : '');
  });

  // Where path point `index`'s handle is on the page (client pixels, as a mouse event's clientX/Y),
  // or null when the selected muscle has no handle for it. `inCanvas`: inside the canvas's rectangle.
  function screenPosition(index) {
    const h = handles.find((hh) => hh.userData.index === index);
    if (!h) return null;
    const rect = canvas.getBoundingClientRect();
    const v = h.position.clone().project(stage.camera);
    const x = rect.left + ((v.x + 1) / 2) * rect.width;
    const y = rect.top + ((1 - v.y) / 2) * rect.height;
    return {
      index,
      x,
      y,
      draggable: h.userData.draggable,
      inCanvas: v.z > -1 && v.z < 1 && x >= rect.left && x <= rect.right && y >= rect.top && y <= rect.bottom,
      ground: h.position.toArray(),
    };
  }

  return { rebuild, screenPosition, get dragging() { return !!dragging; } };
}
