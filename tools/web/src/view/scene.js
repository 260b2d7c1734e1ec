// The three.js stage: renderer, camera, mouse orbit (rotate, zoom, pan), lights and a floor grid.
// Frames are drawn on demand (after a pose, an orbit step or a resize), not continuously: with software
// GL a continuous loop would compete with the page for the CPU, and the frame counter then measures what
// a person sees change.

import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';

export function createStage(container) {
  // Multisampling costs a software rasterizer (SwiftShader, llvmpipe: headless Chromium without a GPU)
  // about half its frame rate; there the edges stay jagged and the view stays live. ?aa=0|1 overrides.
  const gpu = describeGpu();
  const aa = new URLSearchParams(window.location.search).get('aa');
  const antialias = aa === null ? !gpu.software : aa !== '0';
  const renderer = new THREE.WebGLRenderer({ antialias });
  // A software rasterizer's cost is its fill rate: frames drawn while the pose or the camera keeps
  // changing (a dragged slider, an orbit) use half the pixels in each direction, a quarter of the
  // work, and one full-resolution frame follows once the view has rested for 200 ms (the adaptive
  // resolution of CAD and point-cloud viewers). With a GPU every frame is drawn at
  // full resolution.
  const fullRatio = gpu.software ? 1 : Math.min(window.devicePixelRatio || 1, 2);
  const lowres = new URLSearchParams(window.location.search).get('lowres');  // ?lowres=0|1 overrides
  const movingRatio = (lowres === null ? gpu.software : lowres !== '0') ? 0.5 * fullRatio : fullRatio;
  renderer.setPixelRatio(fullRatio);
  renderer.outputColorSpace = THREE.SRGBColorSpace;
  container.appendChild(renderer.domElement);

  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0x1d2430);

  // Metres: the leg is about 1 m tall, so near/far planes for a 1 cm to 20 m range.
  const camera = new THREE.PerspectiveCamera(35, 1, 0.01, 20);
  camera.position.set(1.4, 0.1, 1.6);

  const controls = new OrbitControls(camera, renderer.domElement);
  controls.target.set(0, -0.45, 0);
  controls.enableDamping = false;
  controls.screenSpacePanning = true;
  controls.update();

  scene.add(new THREE.HemisphereLight(0xf4f1ea, 0x3a3f48, 1.6));
  const key = new THREE.DirectionalLight(0xffffff, 1.6);
  key.position.set(2, 3, 2.5);
  scene.add(key);
  const fill = new THREE.DirectionalLight(0xdfe7ff, 0.7);
  fill.position.set(-2.5, 1, -1.5);
  scene.add(fill);

  // The floor at the foot's level in the default pose (set by frameModel); 10 cm squares.
  const grid = new THREE.GridHelper(2, 20, 0x56606f, 0x343c48);
  grid.position.y = -0.95;
  scene.add(grid);

  const axes = createAxesGizmo();
  scene.add(axes);

  const stats = { frames: 0, times: [], reducedFrames: 0 };
  let pending = false;
  const beforeRender = new Set();
  let ratio = fullRatio;
  let lastFrame = -Infinity;
  let restTimer = null;

  function setRatio(r) {
    if (r === ratio) return;
    ratio = r;
    renderer.setPixelRatio(r);
    renderer.setSize(Math.max(1, container.clientWidth), Math.max(1, container.clientHeight), false);
  }

  function render() {
    pending = false;
    const now0 = performance.now();
    // Moving: this frame follows the previous one closely.
    if (movingRatio !== fullRatio) {
      const moving = now0 - lastFrame < 150;
      setRatio(moving ? movingRatio : fullRatio);
      if (moving) stats.reducedFrames += 1;
      clearTimeout(restTimer);
      if (moving) restTimer = setTimeout(() => { lastFrame = -Infinity; requestRender(); }, 200);
    }
    lastFrame = now0;
    for (const fn of beforeRender) fn();
    renderer.render(scene, camera);
    stats.frames += 1;
    const now = performance.now();
    stats.times.push(now);
    while (stats.times.length && now - stats.times[0] > 2000) stats.times.shift();
  }
  function requestRender() {
    if (pending) return;
    pending = true;
    requestAnimationFrame(render);
  }
  controls.addEventListener('change', requestRender);

  function resize() {
    const w = Math.max(1, container.clientWidth);
    const h = Math.max(1, container.clientHeight);
    renderer.setSize(w, h, false);  // at the current pixel ratio
    renderer.domElement.style.width = `${w}px`;
    renderer.domElement.style.height = `${h}px`;
    camera.aspect = w / h;
    camera.updateProjectionMatrix();
    requestRender();
  }
  new ResizeObserver(resize).observe(container);
  resize();

  // Frames per second over the last second, from the frames actually drawn.
  function fps() {
    const now = performance.now();
    const recent = stats.times.filter((t) => now - t <= 1000);
    return recent.length;
  }

  // Point the camera at a box from one of the anatomical directions (model axes: x anterior, y up,
  // z lateral for the right leg).
  function frameBox(box, direction = 'oblique') {
    if (box.isEmpty()) return;
    const centre = box.getCenter(new THREE.Vector3());
    const dirs = {
      oblique: new THREE.Vector3(0.75, 0.15, 0.65),
      anterior: new THREE.Vector3(1, 0, 0),
      lateral: new THREE.Vector3(0, 0, 1),
      medial: new THREE.Vector3(0, 0, -1),
      posterior: new THREE.Vector3(-1, 0, 0),
      superior: new THREE.Vector3(0.001, 1, 0),
    };
    const dir = (dirs[direction] ?? dirs.oblique).clone().normalize();
    // The distance at which every corner of the box is inside the frustum, with a 6 % margin: a
    // bounding sphere would leave a long, thin leg small in the middle of the view.
    const right = new THREE.Vector3().crossVectors(new THREE.Vector3(0, 1, 0), dir).normalize();
    const up = new THREE.Vector3().crossVectors(dir, right);
    const tanV = Math.tan(THREE.MathUtils.degToRad(camera.fov / 2)) * 0.94;
    const tanH = tanV * camera.aspect;
    let dist = 0;
    for (let i = 0; i < 8; i++) {
      const c = new THREE.Vector3(i & 1 ? box.max.x : box.min.x, i & 2 ? box.max.y : box.min.y, i & 4 ? box.max.z : box.min.z).sub(centre);
      const toward = c.dot(dir);
      dist = Math.max(dist, toward + Math.abs(c.dot(up)) / tanV, toward + Math.abs(c.dot(right)) / tanH);
    }
    controls.target.copy(centre);
    camera.position.copy(centre).addScaledVector(dir, dist);
    camera.up.set(0, 1, 0);
    camera.lookAt(centre);
    controls.update();
    grid.position.y = box.min.y - 0.002;
    grid.position.x = centre.x;
    grid.position.z = centre.z;
    axes.position.set(box.min.x - 0.08, box.min.y, box.min.z - 0.08);
    requestRender();
  }

  return { THREE, renderer, scene, camera, controls, requestRender, frameBox, fps, stats, beforeRender, grid, gpu: { ...gpu, antialias } };
}

function describeGpu() {
  try {
    const gl = document.createElement('canvas').getContext('webgl2') || document.createElement('canvas').getContext('webgl');
    if (!gl) return { renderer: 'none', software: true };
    const ext = gl.getExtension('WEBGL_debug_renderer_info');
    const name = String(ext ? gl.getParameter(ext.UNMASKED_RENDERER_WEBGL) : gl.getParameter(gl.RENDERER));
    gl.getExtension('WEBGL_lose_context')?.loseContext();
    return { renderer: name, software: /swiftshader|llvmpipe|softpipe|software/i.test(name) };
  } catch {
    return { renderer: 'unknown', software: false };
  }
}

// Ground axes, 8 cm long: red x (anterior), green y (up), blue z (lateral), so a person can read
// the model's frame and the orientation of any edit in x, y and z.
function createAxesGizmo() {
  const group = new THREE.Group();
  const colors = [0xe0524a, 0x5cbf60, 0x4a8fe0];
  const dirs = [new THREE.Vector3(1, 0, 0), new THREE.Vector3(0, 1, 0), new THREE.Vector3(0, 0, 1)];
  dirs.forEach((d, i) => {
    group.add(new THREE.ArrowHelper(d, new THREE.Vector3(), 0.08, colors[i], 0.016, 0.01));
    const label = makeTextSprite('xyz'[i], colors[i]);
    label.position.copy(d).multiplyScalar(0.1);
    group.add(label);
  });
  return group;
}

function makeTextSprite(text, color) {
  const canvas = document.createElement('canvas');
  canvas.width = 64;
  canvas.height = 64;
  const ctx = canvas.getContext('2d');
  ctx.font = 'bold 44px sans-serif';
  ctx.textAlign = 'center';
  ctx.textBaseline = 'middle';
  ctx.fillStyle = `#${color.toString(16).padStart(6, '0')}`;
  ctx.fillText(text, 32, 34);
  const sprite = new THREE.Sprite(new THREE.SpriteMaterial({ map: new THREE.CanvasTexture(canvas), depthTest: false }));
  sprite.scale.set(0.028, 0.028, 0.028);
  return sprite;
}
