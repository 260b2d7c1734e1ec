// The state every tool shares (tools/web/CONTRACT.md): the session's model, the current pose, the
// selected muscle, and a tiny event bus so that tools never call each other directly.

export function createApp(api) {
  const listeners = new Map();
  const plots = new Map();

  const app = {
    api,
    model: null,
    pose: {},
    selectedMuscle: null,
    // Muscles the list's filter leaves in view (a Set), or null for all; event 'muscles-shown'.
    shownMuscles: null,
    // Index into the selected muscle's path of the point the editor and the 3D handles work on.
    selectedPoint: 0,
    // The coordinate whose value a person changed last: the moment plot is drawn about it.
    lastCoordinate: null,
    // Last POST /api/pose answer drawn by the view (segment R,p and muscle points, ground frame).
    geometry: null,

    on(event, fn) {
      if (!listeners.has(event)) listeners.set(event, new Set());
      listeners.get(event).add(fn);
      return () => listeners.get(event).delete(fn);
    },
    emit(event, ...args) {
      for (const fn of [...(listeners.get(event) ?? [])]) {
        try {
          fn(...args);
        } catch (err) {
          console.error(`sinew: a '${event}' listener failed`, err);
        }
      }
    },

    setPose(name, value) {
      if (!(name in app.pose)) throw new Error(`unknown coordinate ${name}`);
      app.pose[name] = clampToRange(app.coordinate(name), Number(value));
      app.lastCoordinate = name;
      app.emit('pose', app.pose, { coordinate: name, source: 'coordinate' });
    },
    // Several coordinates at once (motion playback, reset): one 'pose' event, so one request.
    setPoses(values, { source = 'program' } = {}) {
      let changed = null;
      for (const [name, value] of Object.entries(values)) {
        if (!(name in app.pose) || !Number.isFinite(Number(value))) continue;
        app.pose[name] = clampToRange(app.coordinate(name), Number(value));
        changed = name;
      }
      if (changed !== null) app.emit('pose', app.pose, { coordinate: null, source });
    },
    resetPose() {
      const defaults = {};
      for (const c of app.model?.coordinates ?? []) defaults[c.name] = c.default;
      app.setPoses(defaults, { source: 'reset' });
    },

    selectMuscle(name) {
      if (name !== null && !app.muscle(name)) return;
      if (app.selectedMuscle === name) return;
      app.selectedMuscle = name;
      app.selectedPoint = 0;
      app.emit('muscle-selected', name);
    },
    selectPoint(index) {
      app.selectedPoint = index;
      app.emit('point-selected', index);
    },

    async reloadModel() {
      const model = await api.get('/api/model');
      app.model = model;
      const pose = {};
      for (const c of model.coordinates) pose[c.name] = c.name in app.pose ? app.pose[c.name] : c.default;
      app.pose = pose;
      if (app.lastCoordinate && !(app.lastCoordinate in pose)) app.lastCoordinate = null;
      if (app.selectedMuscle && !app.muscle(app.selectedMuscle)) app.selectedMuscle = null;
      app.emit('model-changed', model);
      return model;
    },

    coordinate(name) {
      return app.model?.coordinates.find((c) => c.name === name) ?? null;
    },
    muscle(name) {
      return app.model?.muscles.find((m) => m.name === name) ?? null;
    },

    // Plot registry behind window.sinewDebug.plot(id): a tool registers a getter that returns what it
    // draws now, {x: [...], series: [{name, values}]}, so tests read the numbers, not the pixels.
    registerPlot(id, getter) {
      plots.set(id, getter);
    },
    plotData(id) {
      const getter = plots.get(id);
      return getter ? getter() : null;
    },
    plotIds() {
      return [...plots.keys()];
    },

    // A failure a person should see (the status bar shows it); tools still throw for their own flow.
    report(err, context = '') {
      const message = err instanceof Error ? err.message : String(err);
      app.emit('error', context ? `${context}: ${message}` : message);
    },
    status(message) {
      app.emit('status', message);
    },
  };
  return app;
}

function clampToRange(coordinate, value) {
  if (!coordinate || !Number.isFinite(value)) return value;
  return Math.min(coordinate.max, Math.max(coordinate.min, value));
}
