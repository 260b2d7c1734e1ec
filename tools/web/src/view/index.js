// The 3D view: bones and muscle paths at the app's pose, mouse orbit, colouring legend, anatomical
// camera presets, picking, and the selected muscle's draggable path points.

import { createStage } from './scene.js';
import { createSkeleton } from './bones.js';
import { createMuscleLayer } from './muscles.js';
import { createPoseStream } from './pose-stream.js';
import { createPointHandles } from './point-drag.js';
import { createMarkerLayer, MARKER_COLOURS } from './markers.js';
import * as THREE from 'three';
import { SCALES, cssGradient } from './colors.js';

export function mountView(el, app) {
  el.innerHTML = `
    <div class="view-canvas"></div>
    <div class="view-toolbar" role="toolbar" aria-label="Camera">
      <span class="toolbar-label">View</span>
      <button type="button" data-camera="anterior" title="From the front (+x)">Anterior</button>
      <button type="button" data-camera="lateral" title="From the right side (+z)">Lateral</button>
      <button type="button" data-camera="medial" title="From the left side (−z)">Medial</button>
      <button type="button" data-camera="posterior" title="From behind (−x)">Posterior</button>
      <button type="button" data-camera="oblique" title="Anterolateral, fitted to the bones">Fit</button>
      <label class="marker-toggle" title="The model's markers (pink; fixed ones orange cubes) and a .trc's experimental markers (blue)">
        <input type="checkbox" id="show-markers" checked> Markers
        <span class="marker-key" style="color:${MARKER_COLOURS.free}">●</span><span class="marker-key" style="color:${MARKER_COLOURS.fixed}">■</span><span class="marker-key" style="color:${MARKER_COLOURS.experimental}">●</span>
      </label>
    </div>
    <div class="view-legend" id="muscle-legend">
      <label>Colour muscles by
        <select id="muscle-color">
          <option value="force">Tendon force</option>
          <option value="fiber">Normalized fiber length</option>
          <option value="none">Uniform</option>
        </select>
      </label>
      <div class="legend-title"></div>
      <div class="legend-bar"></div>
      <div class="legend-ticks"></div>
    </div>
    <div class="view-hover" aria-live="polite"></div>
    <div class="view-hud" title="Frames drawn per second, and pose answers per second with the last answer's round trip"></div>
    <div class="view-hint">Drag: rotate · Right-drag or Shift-drag: pan · Wheel: zoom · Click a muscle to select it</div>`;
  let stage;
  try {
    stage = createStage(el.querySelector('.view-canvas'));
  } catch (err) {
    // No WebGL: the panels, plots and editors still work on the server's numbers.
    console.error(err);
    stage = createBlindStage();
    const p = document.createElement('p');
    p.className = 'fatal';
    p.textContent = `The 3D view needs WebGL, which this browser did not give (${err.message}). The other tools work.`;
    el.appendChild(p);
  }
  const skeleton = createSkeleton(stage, app);
  const muscles = createMuscleLayer(stage, app);
  const handles = createPointHandles(stage, app, muscles);
  // After the handles: its hover listener runs after theirs and names a marker under the mouse.
  const markers = createMarkerLayer(stage, app);
  const stream = createPoseStream(app, (geometry) => {
    skeleton.applyPose(geometry);
    muscles.applyPose(geometry);
    markers.applyPose();
    handles.rebuild();
    stage.requestRender();
  });

  const legend = el.querySelector('#muscle-legend');
  function drawLegend() {
    const scale = SCALES[muscles.scale];
    legend.querySelector('.legend-title').textContent = scale.ticks.length ? scale.label : '';
    const bar = legend.querySelector('.legend-bar');
    bar.style.background = cssGradient(scale);
    bar.hidden = !scale.ticks.length;
    const ticks = legend.querySelector('.legend-ticks');
    ticks.innerHTML = '';
    for (const [v, text] of scale.ticks) {
      const s = document.createElement('span');
      s.textContent = text;
      s.style.left = `${(100 * (v - scale.min)) / (scale.max - scale.min)}%`;
      ticks.appendChild(s);
    }
  }
  const markerToggle = el.querySelector('#show-markers');
  markerToggle.addEventListener('change', () => markers.setShown(markerToggle.checked));
  app.on('trial-markers', (data) => markers.setTrial(data));
  app.on('motion-time', (t) => markers.setTime(t));
  legend.querySelector('#muscle-color').addEventListener('change', (e) => {
    muscles.setScale(e.target.value);
    drawLegend();
    if (app.geometry) app.emit('geometry', app.geometry); // the list's swatches follow
  });
  drawLegend();

  // Bones and muscle paths: with stand-ins for missing meshes the muscles reach beyond the bones.
  function modelBox() {
    const box = skeleton.boundingBox();
    const v = new THREE.Vector3();
    for (const m of Object.values(app.geometry?.muscles ?? {})) for (const p of m.points ?? []) box.expandByPoint(v.fromArray(p));
    return box;
  }
  el.querySelectorAll('[data-camera]').forEach((b) => b.addEventListener('click', () => {
    stage.frameBox(modelBox(), b.dataset.camera);
  }));

  const hover = el.querySelector('.view-hover');
  app.on('hover', (text) => { hover.textContent = text; hover.hidden = !text; });
  hover.hidden = true;

  const hud = el.querySelector('.view-hud');
  setInterval(() => {
    const ms = stream.stats.lastMs;
    const fps = stage.fps();
    hud.textContent = fps ? `${fps} fps · ${stream.updatesPerSecond()} poses/s · pose ${ms ? ms.toFixed(0) : '–'} ms` : `idle · pose ${ms ? ms.toFixed(0) : '–'} ms`;
  }, 500);

  app.on('pose', () => stream.request());
  app.on('model-changed', (model) => {
    skeleton.setModel(model);
    markers.setModel(model);
    stream.request();
  });
  app.on('muscle-selected', () => {
    muscles.refreshSelection();
    handles.rebuild();
  });
  app.on('point-selected', () => handles.rebuild());
  app.on('muscles-shown', () => muscles.refreshSelection());

  // The first picture: wait for the meshes and the first pose, then frame the bones.
  async function start() {
    await skeleton.setModel(app.model);
    markers.setModel(app.model);
    stream.request();
    await stream.idle();
    await skeleton.settle();
    stage.frameBox(modelBox(), 'oblique');
  }

  return {
    start,
    stage,
    skeleton,
    muscles,
    stream,
    handles,
    markers,
    pathPoints: (name) => muscles.pathPoints(name),
  };
}

// Stands in for the stage without WebGL: the same objects, never drawn.
function createBlindStage() {
  const camera = new THREE.PerspectiveCamera();
  return {
    THREE,
    renderer: { domElement: document.createElement('canvas') },
    scene: new THREE.Scene(),
    camera,
    controls: { enabled: true, target: new THREE.Vector3(), update() {}, addEventListener() {} },
    requestRender() {},
    frameBox() {},
    fps: () => 0,
    stats: { frames: 0, times: [] },
    beforeRender: new Set(),
    gpu: { renderer: 'none', software: true, antialias: false },
  };
}
