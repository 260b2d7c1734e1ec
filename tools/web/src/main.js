// Sinew's browser front end: opens a session, loads the model, mounts the shell's panels, the 3D view
// and the plot tools (tools/web/CONTRACT.md), and exposes window.sinewDebug for the end-to-end tests.

import 'uplot/dist/uPlot.min.css';
import './style.css';
import { createApi } from './api.js';
import { createApp } from './app.js';
import { mountView } from './view/index.js';
import { mountMuscleList } from './view/muscle-list.js';
import { mountCoordinates, mountMomentPlot } from './panels/coordinates.js';
import { mountMuscleEditor } from './panels/muscle-editor.js';
import { mountPlayback } from './panels/playback.js';

// The plot tools live in src/plots/ (their own owner); a build without them still runs, with a note
// where each tool would be.
const plotTools = import.meta.glob(['./plots/plot-maker.js', './plots/joint-editor.js', './plots/surgery.js'], { eager: true });

const api = createApi();
const app = createApp(api);

const debug = {
  ready: false,
  frames: 0,
  pathPoints: () => [],
  plot: (id) => app.plotData(id),
  plots: () => app.plotIds(),
  app,
};
window.sinewDebug = debug;

function mountStatus() {
  const el = document.getElementById('status');
  let timer = null;
  const show = (text, isError) => {
    el.textContent = text;
    el.classList.toggle('error', isError);
    el.hidden = !text;
    clearTimeout(timer);
    timer = setTimeout(() => { el.hidden = true; }, isError ? 12000 : 6000);
  };
  app.on('status', (t) => show(t, false));
  app.on('error', (t) => show(t, true));
  el.hidden = true;
}

// The server keeps the 32 sessions used last. When it dropped this tab's, api.js opened a new one,
// which holds the model as loaded: say so where it cannot be missed, and reload the model so that
// what the page shows is what the new session has.
const SESSION_DROPPED = "The server dropped this tab's session (more than 32 open); the model was reloaded as loaded, and your edits here are gone.";

function mountSessionBanner() {
  const banner = document.createElement('div');
  banner.id = 'session-banner';
  banner.className = 'session-banner';
  banner.setAttribute('role', 'alert');
  banner.hidden = true;
  banner.innerHTML = '<span class="session-banner-text"></span><button type="button" class="session-banner-close" aria-label="Dismiss">×</button>';
  banner.querySelector('button').addEventListener('click', () => { banner.hidden = true; });
  document.body.appendChild(banner);
  debug.sessionRenewals = 0;
  api.onRenewed(() => {
    debug.sessionRenewals += 1;
    banner.querySelector('.session-banner-text').textContent = SESSION_DROPPED;
    banner.hidden = false;
    app.report(SESSION_DROPPED);
    app.emit('session-renewed', api.session);
    // not awaited: the request that found the session gone retries once this returns
    if (app.model) app.reloadModel().catch((err) => app.report(err, 'reload after the session was dropped'));
  });
}

function mountTool(file, fnName, id) {
  const el = document.getElementById(id);
  const mod = plotTools[file];
  if (!mod || typeof mod[fnName] !== 'function') {
    el.innerHTML = `<p class="hint">This build has no ${file.replace('./plots/', 'src/plots/')}.</p>`;
    return;
  }
  try {
    mod[fnName](el, app);
  } catch (err) {
    console.error(err);
    el.innerHTML = `<p class="error">${id} failed to start: ${err.message}</p>`;
  }
}

function mountHeader() {
  const download = document.getElementById('download-model');
  download.href = api.url('/api/model.yaml');
  // the session may have been replaced since (an expired one is renewed by api.js)
  download.addEventListener('click', () => { download.href = api.url('/api/model.yaml'); });
  download.setAttribute('download', `${app.model.name}-edited.yaml`);
  document.getElementById('model-name').innerHTML = `<b>${app.model.name}</b> · ${app.model.muscles.length} muscles · ${app.model.coordinates.length} coordinates`;
  document.getElementById('save-model').addEventListener('click', async () => {
    const name = window.prompt('Save the edited model as (letters, digits, - and _):', `${app.model.name}-edited`);
    if (!name) return;
    try {
      const r = await api.post('/api/save', { name });
      app.status(`Saved ${r.path}`);
    } catch (err) {
      app.report(err, 'save');
    }
  });
  // The jump bar marks the tool at the top of the column.
  const column = document.querySelector('.right-panel');
  const tabs = [...document.querySelectorAll('.tool-tabs a')];
  const markTab = () => {
    const top = column.getBoundingClientRect().top + 48;
    let current = tabs[0];
    for (const a of tabs) {
      const section = document.querySelector(a.getAttribute('href'));
      if (section && section.getBoundingClientRect().top <= top) current = a;
    }
    for (const a of tabs) a.classList.toggle('active', a === current);
  };
  column.addEventListener('scroll', markTab, { passive: true });
  markTab();
  // the jump bar opens a collapsed tool before scrolling to it
  document.querySelectorAll('.tool-tabs a').forEach((a) => a.addEventListener('click', (e) => {
    const target = document.querySelector(a.getAttribute('href'));
    if (!target) return;
    e.preventDefault();
    target.open = true;
    target.scrollIntoView({ behavior: 'smooth', block: 'start' });
  }));
}

async function main() {
  mountStatus();
  mountSessionBanner();
  await api.open();
  const view = mountView(document.getElementById('view'), app);
  Object.defineProperty(debug, 'frames', { get: () => view.stage.stats.frames, enumerable: true });
  debug.pathPoints = (name) => view.pathPoints(name);
  debug.fps = () => view.stage.fps();
  debug.poseUpdatesPerSecond = () => view.stream.updatesPerSecond();
  debug.poseStats = () => ({ ...view.stream.stats, times: undefined });
  debug.idle = () => view.stream.idle();
  debug.bones = () => view.skeleton.summary();
  debug.markers = () => view.markers.summary();
  debug.markerScreenPosition = (name, kind) => view.markers.screenPosition(name, kind);
  // '#rrggbb' of a muscle's tube as drawn now (by the colour scale of select#muscle-color; the
  // highlight for the selected muscle), or null when it is not drawn
  debug.muscleColour = (name) => view.muscles.drawnColor(name);
  // The selected muscle's path point `i` handle on the page: {x, y (client px), inCanvas, draggable,
  // ground}, or null
  debug.handleScreenPosition = (i) => view.handles.screenPosition(i);
  // The app's HTTP client (session header included) and the session id, for tests that ask the server
  debug.api = api;
  Object.defineProperty(debug, 'session', { get: () => api.session, enumerable: true });
  debug.view = view;
  // A hand on a slider, from inside the page: one input event per animation frame sweeping the
  // coordinate through its range and back (a Playwright mouse.move per step would measure the
  // DevTools round trip instead). Resolves to the frames drawn and pose answers per second.
  debug.measureDrag = async (coordinate = 'knee_angle_r', seconds = 4) => {
    const slider = document.querySelector(`input[type=range][data-coordinate="${coordinate}"]`);
    const c = app.coordinate(coordinate);
    if (!slider || !c) throw new Error(`no slider for ${coordinate}`);
    const f0 = view.stage.stats.frames;
    const p0 = view.stream.stats.applied;
    const t0 = performance.now();
    let events = 0;
    await new Promise((resolve) => {
      const step = () => {
        const t = (performance.now() - t0) / 1000;
        if (t >= seconds) return resolve();
        const phase = 0.5 - 0.5 * Math.cos((2 * Math.PI * t) / 2); // 2 s per sweep
        slider.value = c.min + phase * (c.max - c.min);
        slider.dispatchEvent(new Event('input', { bubbles: true }));
        events += 1;
        requestAnimationFrame(step);
      };
      step();
    });
    const elapsed = (performance.now() - t0) / 1000;
    await view.stream.idle();
    const all = view.stream.stats.latencies; // the last 200 answers
    const n = Math.min(view.stream.stats.applied - p0, all.length);
    const lat = n > 0 ? all.slice(-n) : [];
    return {
      seconds: elapsed,
      inputEventsPerSecond: events / elapsed,
      framesPerSecond: (view.stage.stats.frames - f0) / elapsed,
      poseAnswersPerSecond: (view.stream.stats.applied - p0) / elapsed,
      meanPoseRoundTripMs: lat.length ? lat.reduce((a, b) => a + b, 0) / lat.length : NaN,
    };
  };
  debug.gpu = view.stage.gpu;

  await app.reloadModel();
  mountHeader();
  mountCoordinates(document.getElementById('coordinates'), app);
  mountMomentPlot(document.getElementById('coordinate-moment'), app);
  mountMuscleList(document.getElementById('muscles'), app, { colorOf: (name) => view.muscles.colorOf(name) });
  mountMuscleEditor(document.getElementById('muscle-editor'), app);
  mountPlayback(document.getElementById('playback'), app);
  mountTool('./plots/plot-maker.js', 'mountPlotMaker', 'plot-maker');
  mountTool('./plots/joint-editor.js', 'mountJointEditor', 'joint-editor');
  mountTool('./plots/surgery.js', 'mountSurgery', 'surgery');
  // Tools are mounted with app.model set; a tool that only listens for 'model-changed' draws now too.
  app.emit('model-changed', app.model);

  await view.start();
  debug.ready = true;
  document.body.dataset.ready = 'true';
}

main().catch((err) => {
  console.error(err);
  document.getElementById('model-name').textContent = 'not connected';
  app.report(err, 'start');
  const view = document.getElementById('view');
  const p = document.createElement('p');
  p.className = 'fatal';
  p.textContent = `Could not load the model from the server: ${err.message}`;
  view.appendChild(p);
});
