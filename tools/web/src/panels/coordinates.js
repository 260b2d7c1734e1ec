// One slider per independent coordinate, in display units (degrees; metres for translations, read in
// mm), and the always-visible plot of the total moment about the coordinate moved last.

import uPlot from 'uplot';
import { coordinateLabel, coordinateSign } from '../names.js';

export function mountCoordinates(el, app) {
  el.innerHTML = `
    <div class="coord-list"></div>
    <div class="row-buttons"><button type="button" id="pose-reset" title="Every coordinate to its default">Reset pose</button></div>`;
  const list = el.querySelector('.coord-list');
  const rows = new Map();

  const scaleOf = (c) => (c.unit === 'm' ? 1000 : 1);
  const unitOf = (c) => (c.unit === 'm' ? 'mm' : '°');

  function build(model) {
    list.innerHTML = '';
    rows.clear();
    for (const c of model.coordinates) {
      const row = document.createElement('div');
      row.className = 'coord-row';
      row.dataset.coordinateRow = c.name;
      const id = `coord-${c.name}`;
      const step = c.unit === 'm' ? (c.max - c.min) / 500 : 0.5;
      const k = scaleOf(c);
      const sign = coordinateSign(c.name);
      row.innerHTML = `
        <label for="${id}" title="${c.name}: ${fmt(c.min * k)} to ${fmt(c.max * k)} ${unitOf(c)}">
          <span class="coord-name">${coordinateLabel(c.name)}</span>
        </label>
        <input type="range" id="${id}" data-coordinate="${c.name}" min="${c.min}" max="${c.max}" step="${step}"
               value="${app.pose[c.name]}" ${c.locked ? 'disabled' : ''} aria-label="${c.name} (${unitOf(c)})">
        <span class="coord-readout"><input type="number" data-coordinate-value="${c.name}" step="${c.unit === 'm' ? 0.1 : 0.5}"
               min="${c.min * k}" max="${c.max * k}" aria-label="${c.name} value (${unitOf(c)})"><span class="unit">${unitOf(c)}</span></span>
        <span class="coord-meta"><span class="coord-id">${c.name}</span><span class="coord-range">${sign ? `<span class="coord-sign">${sign}</span> · ` : ''}${fmt(c.min * k)} … ${fmt(c.max * k)} ${unitOf(c)}</span></span>`;
      const slider = row.querySelector('input[type=range]');
      const number = row.querySelector('input[type=number]');
      slider.addEventListener('input', () => app.setPose(c.name, Number(slider.value)));
      number.addEventListener('change', () => {
        const v = Number(number.value);
        if (Number.isFinite(v)) app.setPose(c.name, v / k);
      });
      row.addEventListener('pointerdown', () => list.querySelectorAll('.coord-row.last').forEach((r) => r.classList.remove('last')));
      rows.set(c.name, { row, slider, number, c });
      list.appendChild(row);
    }
    sync();
  }

  // Writes only what changed: each write to a field costs a layout while a slider is dragged.
  function sync() {
    for (const [name, { row, slider, number, c }] of rows) {
      const v = app.pose[name];
      if (document.activeElement !== slider && Number(slider.value) !== v) slider.value = v;
      const text = fmt(v * scaleOf(c));
      if (document.activeElement !== number && number.value !== text) number.value = text;
      const last = name === app.lastCoordinate;
      if (row.classList.contains('last') !== last) row.classList.toggle('last', last);
    }
  }

  el.querySelector('#pose-reset').addEventListener('click', () => app.resetPose());
  app.on('model-changed', (model) => {
    const names = model.coordinates.map((c) => c.name).join();
    if (names !== [...rows.keys()].join()) build(model);
    else sync();
  });
  app.on('pose', sync);
  if (app.model) build(app.model);
}

// Total moment of all muscles about one coordinate against that coordinate, the other coordinates at
// the current pose, with a marker at the current value. Swept by the server (POST /api/sweep).
export function mountMomentPlot(el, app) {
  el.innerHTML = `<div class="plot-title"></div><div class="plot-host"></div><div class="plot-note"></div>`;
  const title = el.querySelector('.plot-title');
  const host = el.querySelector('.plot-host');
  const note = el.querySelector('.plot-note');
  let curve = null; // {coordinate, unit, x, y, key}
  let drawnMarker = null; // {x, y} where the marker was drawn last (the plot's 'marker')
  let plot = null;
  let inFlight = false;
  let stale = false;
  let modelVersion = 0;
  let timer = null;
  new ResizeObserver(() => plot?.setSize(sizeOf(host))).observe(host);

  const POINTS = 61;

  function coordinateNow() {
    return app.lastCoordinate && app.coordinate(app.lastCoordinate)
      ? app.lastCoordinate
      : (app.coordinate('knee_angle_r') ? 'knee_angle_r' : app.model?.coordinates[0]?.name);
  }

  function keyFor(name) {
    const others = { ...app.pose };
    delete others[name];
    return `${modelVersion}|${name}|${JSON.stringify(others)}`;
  }

  async function refresh() {
    const name = coordinateNow();
    if (!name) return;
    if (curve && curve.key === keyFor(name)) {
      plot?.redraw(false, false);
      return;
    }
    if (inFlight) {
      stale = true;
      return;
    }
    inFlight = true;
    stale = false;
    const key = keyFor(name);
    const others = { ...app.pose };
    delete others[name];
    try {
      const r = await app.api.post('/api/sweep', {
        x: name, points: POINTS, quantity: 'moment', about: name, muscles: 'all', total: true, pose: others,
      });
      const y = r.total?.values ?? sumSeries(r.series);
      curve = { coordinate: name, unit: r.x.unit, x: r.x.values, y, key, yUnit: r.y?.unit ?? 'N·m' };
      draw();
    } catch (err) {
      note.textContent = `Moment curve unavailable: ${err.message}`;
    } finally {
      inFlight = false;
      if (stale) setTimeout(refresh, 0);
    }
  }

  function currentMoment() {
    if (!curve) return NaN;
    return interpolate(curve.x, curve.y, app.pose[curve.coordinate]);
  }

  function draw() {
    const xLabel = `${coordinateLabel(curve.coordinate)} (${curve.unit === 'deg' ? '°' : curve.unit})`;
    title.innerHTML = `<b>Joint moment</b> · all muscles about <code>${curve.coordinate}</code>`;
    const data = [curve.x, curve.y];
    // Another coordinate means another axis (label, range): a new plot; the same one only new data.
    if (plot && plot.sinewCoordinate !== curve.coordinate) {
      plot.destroy();
      plot = null;
    }
    if (!plot) {
      plot = new uPlot(plotOptions(xLabel, curve.yUnit), data, host);
      plot.sinewCoordinate = curve.coordinate;
    } else {
      plot.setData(data);
    }
    writeNote();
  }

  function writeNote() {
    if (!curve) return;
    const m = currentMoment();
    const v = app.pose[curve.coordinate];
    note.textContent = `At ${fmt(v)}${curve.unit === 'deg' ? '°' : ' ' + curve.unit}: ${Number.isFinite(m) ? m.toFixed(1) : '–'} ${curve.yUnit}`
;
  }

  function plotOptions(xLabel, yUnit) {
    return {
      ...sizeOf(host),
      legend: { show: false },
      cursor: { drag: { x: false, y: false } },
      scales: { x: { time: false } },
      axes: [
        { label: xLabel, labelSize: 18, size: 34, font: '12px system-ui, sans-serif', labelFont: '12px system-ui, sans-serif', stroke: '#30363f', grid: { stroke: '#e3e6ea' } },
        { label: `Moment (${yUnit})`, labelSize: 18, size: 46, space: 22, font: '12px system-ui, sans-serif', labelFont: '12px system-ui, sans-serif', stroke: '#30363f', grid: { stroke: '#e3e6ea' } },
      ],
      series: [{}, { label: 'total', stroke: '#1f5fae', width: 2 }],
      hooks: {
        draw: [(u) => {
          if (!curve) return;
          const v = app.pose[curve.coordinate];
          const m = currentMoment();
          const ctx = u.ctx;
          const x = u.valToPos(v, 'x', true);
          drawnMarker = { x: v, y: m, coordinate: curve.coordinate };
          ctx.save();
          ctx.strokeStyle = '#d0342c';
          ctx.lineWidth = 1.5 * devicePixelRatio;
          ctx.setLineDash([4 * devicePixelRatio, 3 * devicePixelRatio]);
          ctx.beginPath();
          ctx.moveTo(x, u.bbox.top);
          ctx.lineTo(x, u.bbox.top + u.bbox.height);
          ctx.stroke();
          if (Number.isFinite(m)) {
            ctx.setLineDash([]);
            ctx.fillStyle = '#d0342c';
            ctx.beginPath();
            ctx.arc(x, u.valToPos(m, 'y', true), 4.5 * devicePixelRatio, 0, 2 * Math.PI);
            ctx.fill();
          }
          // zero line: flexor/extensor balance is read against it
          const y0 = u.valToPos(0, 'y', true);
          if (y0 > u.bbox.top && y0 < u.bbox.top + u.bbox.height) {
            ctx.strokeStyle = '#8a929c';
            ctx.lineWidth = devicePixelRatio;
            ctx.setLineDash([]);
            ctx.beginPath();
            ctx.moveTo(u.bbox.left, y0);
            ctx.lineTo(u.bbox.left + u.bbox.width, y0);
            ctx.stroke();
          }
          ctx.restore();
        }],
      },
    };
  }

  // A throttle, not a debounce: while a motion plays the other coordinates change every frame, and the
  // curve must still follow.
  function schedule(delay) {
    if (timer !== null && delay > 0) return;
    clearTimeout(timer);
    timer = setTimeout(() => {
      timer = null;
      refresh();
    }, delay);
  }

  // The marker moves once per animation frame, however fast input events arrive.
  let markerQueued = false;
  function moveMarker() {
    if (markerQueued) return;
    markerQueued = true;
    requestAnimationFrame(() => {
      markerQueued = false;
      plot?.redraw(false, false);
      writeNote();
    });
  }

  app.on('pose', (pose, info) => {
    const name = coordinateNow();
    if (curve && curve.coordinate === name) moveMarker();
    if (!curve || curve.key !== keyFor(name)) schedule(info?.source === 'coordinate' && curve?.coordinate !== name ? 0 : 150);
  });
  app.on('model-changed', () => {
    modelVersion += 1;
    schedule(0);
  });
  app.registerPlot('coordinate-moment', () => (curve
    ? { x: [...curve.x], series: [{ name: 'total', values: [...curve.y] }], coordinate: curve.coordinate, unit: curve.yUnit, marker: drawnMarker?.coordinate === curve.coordinate ? { x: drawnMarker.x, y: drawnMarker.y } : null }
    : null));
  if (app.model) schedule(0);
}

function sizeOf(host) {
  return { width: Math.max(200, host.clientWidth), height: Math.max(120, host.clientHeight) };
}

function sumSeries(series) {
  if (!series?.length) return [];
  return series[0].values.map((_, i) => series.reduce((s, ser) => s + ser.values[i], 0));
}

function interpolate(xs, ys, x) {
  if (!xs?.length) return NaN;
  if (x <= xs[0]) return ys[0];
  for (let i = 1; i < xs.length; i++) {
    if (x <= xs[i]) {
      const t = (x - xs[i - 1]) / (xs[i] - xs[i - 1]);
      return ys[i - 1] + t * (ys[i] - ys[i - 1]);
    }
  }
  return ys[ys.length - 1];
}

function fmt(v) {
  if (!Number.isFinite(v)) return '';
  return Math.abs(v) >= 100 ? v.toFixed(0) : v.toFixed(1);
}
