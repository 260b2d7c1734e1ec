// Muscle paths drawn as tubes: a cylinder per span between active points and a small octahedron at
// each point, so that they read at any zoom, unlike 1-pixel WebGL lines. Every muscle's tubes are one
// mesh (one draw call): with a software rasterizer a draw call per span halved the frame rate. The
// selected muscle has its own mesh, drawn thicker, in the highlight colour and through the bones.

import * as THREE from 'three';
import { SCALES, HIGHLIGHT, colorFor } from './colors.js';

const RADIUS = 0.0032;
const SELECTED_RADIUS = 0.0055;

const SIDES = 6;

// One mesh of every muscle's tubes: a six-sided open cylinder per span and an octahedron at each
// point, written into one indexed geometry with vertex colours and drawn in one call. Instanced meshes
// (a cylinder and a sphere instanced per span and point) were the first version: on a software
// rasterizer they cost the view more than the bones did (49 frames/s without them against 28 with).
class TubeBatch {
  constructor(root, material, renderOrder = 0) {
    this.root = root;
    this.material = material;
    this.material.vertexColors = true;
    this.renderOrder = renderOrder;
    this.owners = [];   // muscle name per triangle, for picking
    this.mesh = null;
    this.allocate(4096, 8192);
  }

  allocate(vertices, triangles) {
    if (this.mesh) {
      this.root.remove(this.mesh);
      this.mesh.geometry.dispose();
    }
    const g = new THREE.BufferGeometry();
    for (const name of ['position', 'normal', 'color']) {
      g.setAttribute(name, new THREE.BufferAttribute(new Float32Array(3 * vertices), 3).setUsage(THREE.DynamicDrawUsage));
    }
    g.setIndex(new THREE.BufferAttribute(new Uint32Array(3 * triangles), 1).setUsage(THREE.DynamicDrawUsage));
    g.setDrawRange(0, 0);
    this.vertexCapacity = vertices;
    this.triangleCapacity = triangles;
    this.mesh = new THREE.Mesh(g, this.material);
    this.mesh.renderOrder = this.renderOrder;
    this.mesh.frustumCulled = false;
    this.root.add(this.mesh);
  }

  // muscles: [{name, points, radius, color}]
  fill(muscles) {
    let nv = 0;
    let nt = 0;
    for (const m of muscles) {
      nv += 6 * m.points.length + 2 * SIDES * Math.max(0, m.points.length - 1);
      nt += 8 * m.points.length + 2 * SIDES * Math.max(0, m.points.length - 1);
    }
    if (nv > this.vertexCapacity || nt > this.triangleCapacity) {
      this.allocate(Math.max(nv, 2 * this.vertexCapacity), Math.max(nt, 2 * this.triangleCapacity));
    }
    const g = this.mesh.geometry;
    const pos = g.attributes.position.array;
    const nor = g.attributes.normal.array;
    const col = g.attributes.color.array;
    const idx = g.index.array;
    let v = 0;
    let t = 0;
    this.owners.length = 0;
    const vertex = (x, y, z, nx, ny, nz, c) => {
      const k = 3 * v;
      pos[k] = x; pos[k + 1] = y; pos[k + 2] = z;
      nor[k] = nx; nor[k + 1] = ny; nor[k + 2] = nz;
      col[k] = c.r; col[k + 1] = c.g; col[k + 2] = c.b;
      return v++;
    };
    const triangle = (a, b, c, owner) => {
      idx[3 * t] = a; idx[3 * t + 1] = b; idx[3 * t + 2] = c;
      this.owners[t] = owner;
      t += 1;
    };
    for (const m of muscles) {
      const r = m.radius;
      const pts = m.points;
      for (let i = 0; i < pts.length; i++) {
        const [x, y, z] = pts[i];
        // Octahedron: +x -x +y -y +z -z; one face per octant, wound outwards.
        const rj = 1.15 * r;
        const o = v;
        vertex(x + rj, y, z, 1, 0, 0, m.color); vertex(x - rj, y, z, -1, 0, 0, m.color);
        vertex(x, y + rj, z, 0, 1, 0, m.color); vertex(x, y - rj, z, 0, -1, 0, m.color);
        vertex(x, y, z + rj, 0, 0, 1, m.color); vertex(x, y, z - rj, 0, 0, -1, m.color);
        for (let sx = 0; sx < 2; sx++) for (let sy = 0; sy < 2; sy++) for (let sz = 0; sz < 2; sz++) {
          const a = o + sx, b = o + 2 + sy, c = o + 4 + sz;
          if ((sx + sy + sz) % 2 === 0) triangle(a, b, c, m.name);
          else triangle(a, c, b, m.name);
        }
        if (i + 1 >= pts.length) continue;
        // Open cylinder from a to b: rings of SIDES vertices about the unit direction d, with u, v, d
        // right-handed, so that (ring k, ring k+1, far ring k) is counter-clockwise seen from outside.
        const [bx, by, bz] = pts[i + 1];
        let dx = bx - x, dy = by - y, dz = bz - z;
        const len = Math.hypot(dx, dy, dz);
        if (len < 1e-9) continue;
        dx /= len; dy /= len; dz /= len;
        // u = unit(d x h), h the axis least aligned with d; v = d x u.
        const ax = Math.abs(dx), ay = Math.abs(dy), az = Math.abs(dz);
        const hx = ax <= ay && ax <= az ? 1 : 0, hy = hx === 0 && ay <= az ? 1 : 0, hz = hx === 0 && hy === 0 ? 1 : 0;
        let ux = dy * hz - dz * hy, uy = dz * hx - dx * hz, uz = dx * hy - dy * hx;
        const ul = Math.hypot(ux, uy, uz);
        ux /= ul; uy /= ul; uz /= ul;
        const vx = dy * uz - dz * uy, vy = dz * ux - dx * uz, vz = dx * uy - dy * ux;
        const base = v;
        for (let ring = 0; ring < 2; ring++) {
          const [px, py, pz] = ring === 0 ? [x, y, z] : [bx, by, bz];
          for (let k = 0; k < SIDES; k++) {
            const th = (2 * Math.PI * k) / SIDES;
            const c = Math.cos(th), sn = Math.sin(th);
            const nx = c * ux + sn * vx, ny = c * uy + sn * vy, nz = c * uz + sn * vz;
            vertex(px + r * nx, py + r * ny, pz + r * nz, nx, ny, nz, m.color);
          }
        }
        for (let k = 0; k < SIDES; k++) {
          const i0 = base + k, i1 = base + ((k + 1) % SIDES), j0 = i0 + SIDES, j1 = i1 + SIDES;
          triangle(i0, i1, j0, m.name);
          triangle(i1, j1, j0, m.name);
        }
      }
    }
    g.setDrawRange(0, 3 * t);
    for (const name of ['position', 'normal', 'color']) {
      const a = g.attributes[name];
      a.clearUpdateRanges();
      a.addUpdateRange(0, 3 * v);
      a.needsUpdate = true;
    }
    g.index.clearUpdateRanges();
    g.index.addUpdateRange(0, 3 * t);
    g.index.needsUpdate = true;
    // Raycasting tests the bounding sphere first; the unused tail of the buffers is zeros.
    g.computeBoundingSphere();
  }

  ownerOf(hit) {
    if (hit.object !== this.mesh || hit.faceIndex === undefined) return null;
    return this.owners[hit.faceIndex] ?? null;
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
    const hits = raycaster.intersectObjects([selected.mesh, normal.mesh], false);
    for (const hit of hits) {
      const owner = (hit.object === selected.mesh ? selected : normal).ownerOf(hit);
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
