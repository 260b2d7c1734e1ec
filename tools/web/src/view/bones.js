// Bones: one three.js group per segment, placed each pose with the segment's R,p from POST /api/pose,
// holding that segment's meshes (GET /api/mesh, segment frame) or, where none is available, a stand-in.

import * as THREE from 'three';

const BONE = new THREE.MeshPhongMaterial({ color: 0xe6dcc3, specular: 0x2a2a2a, shininess: 18 });
// A stand-in must not be mistaken for anatomy: flat grey and see-through.
const STAND_IN = new THREE.MeshPhongMaterial({ color: 0x8d97a5, transparent: true, opacity: 0.6, shininess: 5 });

export function createSkeleton(stage, app) {
  const root = new THREE.Group();
  root.name = 'skeleton';
  stage.scene.add(root);

  const meshCache = new Map(); // file -> Promise<BufferGeometry | null>
  let segments = new Map(); // name -> {group, spec, hasMesh, standIn}
  let signature = '';
  let loading = Promise.resolve();

  function loadMesh(file) {
    if (!meshCache.has(file)) {
      meshCache.set(file, app.api.get(`/api/mesh?file=${encodeURIComponent(file)}`)
        .then(toGeometry)
        .catch((err) => {
          // A missing mesh is expected (404): the segment gets a stand-in; anything else is worth a line.
          if (err.status !== 404) console.warn(`sinew: mesh ${file}: ${err.message}`);
          return null;
        }));
    }
    return meshCache.get(file);
  }

  // Rebuilds only when the segments or their meshes differ: a muscle edit reloads the model but
  // leaves the bones alone.
  function setModel(model) {
    const sig = JSON.stringify(model.segments.map((s) => [s.name, s.parent, (s.meshes ?? []).map((m) => [m.file, m.available])]));
    if (sig === signature) return loading;
    signature = sig;
    for (const seg of segments.values()) root.remove(seg.group);
    segments = new Map();
    const jobs = [];
    for (const spec of model.segments) {
      const group = new THREE.Group();
      group.name = spec.name;
      group.matrixAutoUpdate = false;
      group.visible = false; // until its first pose
      root.add(group);
      const seg = { group, spec, hasMesh: false, standIn: null, meshes: [] };
      segments.set(spec.name, seg);
      for (const m of spec.meshes ?? []) {
        if (m.available === false) continue;
        jobs.push(loadMesh(m.file).then((geometry) => {
          if (!geometry) return;
          const mesh = new THREE.Mesh(geometry, BONE);
          mesh.name = m.file;
          mesh.userData.segment = spec.name;
          group.add(mesh);
          seg.meshes.push(mesh);
          seg.hasMesh = true;
        }));
      }
    }
    loading = Promise.all(jobs).then(() => stage.requestRender());
    return loading;
  }

  const m4 = new THREE.Matrix4();
  function applyPose(geometry) {
    for (const [name, seg] of segments) {
      const t = geometry.segments?.[name];
      if (!t) continue;
      const R = t.R;
      const p = t.p;
      m4.set(R[0], R[1], R[2], p[0], R[3], R[4], R[5], p[1], R[6], R[7], R[8], p[2], 0, 0, 0, 1);
      seg.group.matrix.copy(m4);
      seg.group.matrixWorldNeedsUpdate = true;
      seg.group.visible = true;
    }
    ensureStandIns(geometry);
  }

  // A capsule from the segment's origin to its first child's origin (the bone's long axis), or a
  // 3 cm box for a leaf; drawn in the segment frame, from the first pose's relative placement.
  function ensureStandIns(geometry) {
    for (const [name, seg] of segments) {
      if (seg.hasMesh || seg.standIn || !geometry.segments?.[name]) continue;
      if (seg.spec.meshes?.some((m) => m.available !== false) && !meshesSettled(seg)) continue;
      const child = [...segments.values()].find((s) => s.spec.parent === name && geometry.segments?.[s.spec.name]);
      let shape;
      if (child) {
        const a = geometry.segments[name];
        const b = geometry.segments[child.spec.name];
        const d = new THREE.Vector3(b.p[0] - a.p[0], b.p[1] - a.p[1], b.p[2] - a.p[2]);
        // into the segment frame: R^T d (R is row-major, segment to ground)
        const R = a.R;
        const local = new THREE.Vector3(
          R[0] * d.x + R[3] * d.y + R[6] * d.z,
          R[1] * d.x + R[4] * d.y + R[7] * d.z,
          R[2] * d.x + R[5] * d.y + R[8] * d.z);
        const len = local.length();
        if (len > 0.02) {
          const radius = Math.min(0.02, Math.max(0.008, 0.06 * len));
          shape = new THREE.Mesh(new THREE.CapsuleGeometry(radius, Math.max(0.001, len - 2 * radius), 4, 12), STAND_IN);
          shape.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0), local.clone().normalize());
          shape.position.copy(local).multiplyScalar(0.5);
        }
      }
      if (!shape) shape = new THREE.Mesh(new THREE.BoxGeometry(0.03, 0.03, 0.03), STAND_IN);
      shape.name = `${name} (stand-in)`;
      shape.userData.segment = name;
      shape.userData.standIn = true;
      seg.group.add(shape);
      seg.standIn = shape;
    }
  }

  function meshesSettled(seg) {
    return seg.settled === true;
  }

  // Stand-ins are decided once every mesh request has answered.
  async function settle() {
    await loading;
    for (const seg of segments.values()) seg.settled = true;
    if (app.geometry) ensureStandIns(app.geometry);
    stage.requestRender();
  }

  function boundingBox() {
    root.updateMatrixWorld(true);
    return new THREE.Box3().setFromObject(root);
  }

  function segmentTransform(name) {
    return app.geometry?.segments?.[name] ?? null;
  }

  function pickables() {
    return [...segments.values()].flatMap((s) => [...s.meshes, ...(s.standIn ? [s.standIn] : [])]);
  }

  function summary() {
    return [...segments.values()].map((s) => ({
      segment: s.spec.name,
      meshes: s.meshes.map((m) => m.name),
      // vertices and triangles drawn from the meshes (GET /api/mesh), so a test can compare them
      vertices: s.meshes.reduce((n, m) => n + m.geometry.getAttribute('position').count, 0),
      triangles: s.meshes.reduce((n, m) => n + (m.geometry.index ? m.geometry.index.count / 3 : m.geometry.getAttribute('position').count / 3), 0),
      standIn: !!s.standIn,
      visible: s.group.visible,
    }));
  }

  return { root, setModel, settle, applyPose, boundingBox, segmentTransform, pickables, summary };
}

function toGeometry(data) {
  if (!data || !Array.isArray(data.positions) || data.positions.length < 9) return null;
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.Float32BufferAttribute(data.positions, 3));
  if (Array.isArray(data.triangles) && data.triangles.length) {
    const n = data.positions.length / 3;
    g.setIndex(n > 65535 ? new THREE.Uint32BufferAttribute(data.triangles, 1) : new THREE.Uint16BufferAttribute(data.triangles, 1));
  }
  if (Array.isArray(data.normals) && data.normals.length === data.positions.length) {
    g.setAttribute('normal', new THREE.Float32BufferAttribute(data.normals, 3));
  } else {
    g.computeVertexNormals();
  }
  g.computeBoundingSphere();
  return g;
}
