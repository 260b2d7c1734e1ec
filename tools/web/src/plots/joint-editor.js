// The joint editor (Delp et al. 1990's second tool): a joint's six spatial functions of its coordinate,
// drawn with their knots; dragging a knot re-shapes the function, the joint moves with it, and the moment
// arm of a chosen muscle is shown before (as loaded) and after the edit.
import { Chart, HELD_DASH, registerPlot } from './chart.js';
import { coordinateAxisLabel, coordinateName, quantityDisplay } from './labels.js';
import { h, field, fillSelect, throttle, poseWithout, muscleText } from './controls.js';
import { curveFor } from './spline.js';

const SVG_NS = 'http://www.w3.org/2000/svg';
const HEIGHT = 270;
const MARGIN = { left: 70, right: 18, top: 14, bottom: 46 };
const SEND_EVERY_MS = 120;

function svg(tag, attrs = {}) {
  const el = document.createElementNS(SVG_NS, tag);
  for (const [k, v] of Object.entries(attrs)) el.setAttribute(k, String(v));
  return el;
}

/** About 6 round tick values covering [lo, hi]. */
function ticks(lo, hi, count = 6) {
  const span = hi - lo;
  if (!(span > 0)) return [lo];
  const raw = span / count;
  const mag = 10 ** Math.floor(Math.log10(raw));
  const step = [1, 2, 2.5, 5, 10].map((f) => f * mag).find((s) => s >= raw) || 10 * mag;
  const out = [];
  for (let v = Math.ceil(lo / step) * step; v <= hi + step * 1e-9; v += step) out.push(Math.abs(v) < step * 1e-9 ? 0 : v);
  return out;
}

function fmt(v) {
  const a = Math.abs(v);
  return a >= 100 ? v.toFixed(0) : a >= 10 ? v.toFixed(1) : v.toFixed(2);
}

/** Tick text with as many decimals as the step needs ("-20", not "-20.0"). */
function tickText(v, all) {
  const step = all.length > 1 ? Math.abs(all[1] - all[0]) : 1;
  const decimals = Math.max(0, Math.min(4, -Math.floor(Math.log10(step) + 1e-9)));
  return v.toFixed(decimals);
}

function axisName(axis) {
  const names = ['x', 'y', 'z'];
  const i = axis.findIndex((c) => Math.abs(Math.abs(c) - 1) < 1e-9);
  if (i >= 0 && axis.every((c, j) => j === i || Math.abs(c) < 1e-9)) return `${axis[i] < 0 ? '−' : ''}${names[i]}`;
  return `[${axis.map((c) => c.toFixed(3)).join(', ')}]`;
}

/** How a function is named and shown: rotations in degrees, translations in mm. */
function functionInfo(joint, fn) {
  const isRotation = fn.type === 'rotation';
  const what = isRotation ? `rotation about ${axisName(fn.axis)}` : `translation along ${axisName(fn.axis)}`;
  return {
    isRotation,
    scale: isRotation ? 1 : 1000,
    unit: isRotation ? 'deg' : 'mm',
    label: `${joint.child} ${what}`,
    optionText: `${fn.index + 1}. ${what} (${fn.kind}${fn.editable ? '' : ', fixed'})`,
  };
}

function defaultJoint(model) {
  const joints = (model.joints || []).filter((j) => j.functions && j.functions.some((f) => f.editable));
  const knee = joints.find((j) => j.name.startsWith('knee'));
  return (knee || joints[0] || (model.joints || [])[0] || {}).name;
}

export function mountJointEditor(el, app) {
  el.classList.add('plots-tool');
  const jointSelect = h('select', { id: 'joint-select' });
  const functionSelect = h('select', { id: 'function-select' });
  const muscleSelect = h('select', { id: 'joint-muscle' });
  const follow = h('input', { type: 'checkbox', id: 'joint-follow', checked: true });
  const restore = h('button', { type: 'button', id: 'joint-restore', text: 'Restore joint' });
  const knotValue = h('input', { type: 'number', id: 'knot-value', step: 'any', disabled: true });
  const knotLabel = h('span', { class: 'plots-hint', id: 'knot-label', text: 'Drag a knot up or down, or pick one and type its value.' });
  const status = h('div', { class: 'plots-status', id: 'joint-status', role: 'status' });
  const plotBox = h('div', { class: 'joint-function-box' });
  const functionSvg = svg('svg', { class: 'joint-function-plot', height: HEIGHT, role: 'img' });
  plotBox.append(functionSvg);

  el.append(
    h('div', { class: 'plots-row plots-row-2' },
      field('Joint', jointSelect),
      field('Function', functionSelect)),
    plotBox,
    h('div', { class: 'plots-row' },
      field('Knot value', knotValue), knotLabel),
    h('div', { class: 'plots-row' },
      h('label', { class: 'plots-check' }, follow, ' Show the joint at the dragged knot’s angle'),
      restore),
    h('div', { class: 'plots-row' }, field('Moment arm of', muscleSelect)),
    status,
  );
  const chart = new Chart(el, { title: '', height: 300 });

  let joint = null; // the joint as in app.model
  let fn = null; // the chosen function: {index, kind, coordinate, x, y (display units)}
  let knots = null; // {x: [...], y: [...]} in display units (deg, mm)
  let yRange = [0, 1];
  let xRange = [0, 1];
  let dragging = null; // {index, pointerId}
  let selectedKnot = -1;
  let before = null; // {muscle, coordinate, x, values}: the moment arm as loaded
  let maSequence = 0;
  let width = 640;

  function model() {
    return app.model || { joints: [], muscles: [], coordinates: [] };
  }

  function functionCoordinate() {
    if (!joint) return '';
    return (fn && fn.coordinate) || (joint.coordinates || [])[0] || '';
  }

  function fillJoints() {
    const joints = (model().joints || []).filter((j) => j.functions && j.functions.length);
    fillSelect(jointSelect, joints.map((j) => ({ value: j.name,
      text: `${j.name} (${j.parent} → ${j.child})` })), jointSelect.value || defaultJoint(model()));
  }

  function fillFunctions(keepIndex) {
    joint = (model().joints || []).find((j) => j.name === jointSelect.value) || null;
    if (!joint) {
      functionSelect.replaceChildren();
      return;
    }
    const options = joint.functions.map((f) => ({ value: String(f.index), text: functionInfo(joint, f).optionText }));
    const firstEditable = joint.functions.find((f) => f.editable);
    const want = keepIndex !== undefined ? String(keepIndex) : String((firstEditable || joint.functions[0]).index);
    fillSelect(functionSelect, options, want);
    for (const o of functionSelect.options) {
      const f = joint.functions.find((g) => String(g.index) === o.value);
      o.classList.toggle('fixed', !f.editable);
    }
  }

  function fillMuscles() {
    const names = (model().muscles || []).map((m) => m.name);
    // Biceps femoris short head crosses the knee alone and inserts on the shank, so it feels the tibia's
    // translations; rectus femoris pulls through the patella, whose motion is a function of the angle only.
    const preferred = ['bifemsh_r', 'semimem_r', 'rect_fem_r'].find((n) => names.includes(n));
    const want = muscleSelect.value || preferred || app.selectedMuscle || names[0];
    fillSelect(muscleSelect, names.map((n) => ({ value: n, text: muscleText(n) })), want);
  }

  function loadFunction() {
    if (!joint) return;
    const f = joint.functions.find((g) => String(g.index) === functionSelect.value);
    const info = functionInfo(joint, f);
    fn = { ...f, info };
    knots = { x: (f.x || []).slice(), y: (f.y || []).map((v) => v * info.scale) };
    if (!knots.x.length) {
      // A constant or identity function has no knots: draw it over the coordinate's range.
      const c = (model().coordinates || []).find((cc) => cc.name === functionCoordinate());
      const lo = c ? c.min : -1;
      const hi = c ? c.max : 1;
      knots = null;
      fn.preview = { lo, hi };
    }
    fitRanges();
    selectedKnot = -1;
    knotValue.disabled = true;
    knotValue.value = '';
    knotLabel.textContent = fn.editable ? 'Drag a knot up or down, or pick one and type its value.'
      : `A ${fn.kind} function: shown, not editable.`;
    render();
  }

  function evaluate(xv) {
    if (knots) return curveFor(fn.kind, knots.x, knots.y)(xv);
    if (fn.kind === 'constant') return (fn.value ?? (fn.y && fn.y[0]) ?? 0) * fn.info.scale;
    // linear: y = slope x + intercept, in the function's display units (deg, or m per deg)
    return ((fn.slope ?? 1) * xv + (fn.intercept ?? 0)) * fn.info.scale;
  }

  function fitRanges() {
    if (knots && knots.x.length) {
      xRange = [knots.x[0], knots.x[knots.x.length - 1]];
    } else if (fn && fn.preview) {
      xRange = [fn.preview.lo, fn.preview.hi];
    }
    if (!(xRange[1] > xRange[0])) xRange = [xRange[0] - 1, xRange[0] + 1];
    const f = curveFor(fn.kind, knots ? knots.x : [0, 1], knots ? knots.y : [0, 0]);
    let lo = Infinity;
    let hi = -Infinity;
    for (let i = 0; i <= 100; i++) {
      const xv = xRange[0] + ((xRange[1] - xRange[0]) * i) / 100;
      const v = knots ? f(xv) : evaluate(xv);
      lo = Math.min(lo, v);
      hi = Math.max(hi, v);
    }
    // Room to drag: a fifth of the span each way, and at least 5 mm or 5 degrees.
    const pad = Math.max((hi - lo) * 0.2, 5);
    yRange = [lo - pad, hi + pad];
  }

  const sx = (v) => MARGIN.left + ((v - xRange[0]) / (xRange[1] - xRange[0])) * (width - MARGIN.left - MARGIN.right);
  const sy = (v) => MARGIN.top + (1 - (v - yRange[0]) / (yRange[1] - yRange[0])) * (HEIGHT - MARGIN.top - MARGIN.bottom);
  const valueAt = (py) => yRange[0] + (1 - (py - MARGIN.top) / (HEIGHT - MARGIN.top - MARGIN.bottom)) * (yRange[1] - yRange[0]);

  function render() {
    width = Math.max(360, Math.floor(plotBox.clientWidth || 640));
    functionSvg.setAttribute('viewBox', `0 0 ${width} ${HEIGHT}`);
    functionSvg.setAttribute('width', width);
    functionSvg.replaceChildren();
    if (!fn) return;
    const plotRight = width - MARGIN.right;
    const plotBottom = HEIGHT - MARGIN.bottom;
    functionSvg.append(svg('rect', { x: MARGIN.left, y: MARGIN.top, width: plotRight - MARGIN.left,
      height: plotBottom - MARGIN.top, class: 'jf-frame' }));
    const xTicks = ticks(xRange[0], xRange[1]);
    for (const t of xTicks) {
      const x = sx(t);
      functionSvg.append(svg('line', { x1: x, x2: x, y1: MARGIN.top, y2: plotBottom, class: 'jf-grid' }));
      const text = svg('text', { x, y: plotBottom + 16, class: 'jf-tick', 'text-anchor': 'middle' });
      text.textContent = tickText(t, xTicks);
      functionSvg.append(text);
    }
    const yTicks = ticks(yRange[0], yRange[1], 5);
    for (const t of yTicks) {
      const y = sy(t);
      functionSvg.append(svg('line', { x1: MARGIN.left, x2: plotRight, y1: y, y2: y, class: 'jf-grid' }));
      const text = svg('text', { x: MARGIN.left - 6, y: y + 4, class: 'jf-tick', 'text-anchor': 'end' });
      text.textContent = tickText(t, yTicks);
      functionSvg.append(text);
    }
    const coord = functionCoordinate();
    const xl = svg('text', { x: (MARGIN.left + plotRight) / 2, y: HEIGHT - 8, class: 'jf-label', 'text-anchor': 'middle' });
    xl.textContent = coord ? coordinateAxisLabel(coord, 'deg') : 'coordinate';
    const yl = svg('text', { x: 0, y: 0, class: 'jf-label', 'text-anchor': 'middle',
      transform: `translate(16 ${(MARGIN.top + plotBottom) / 2}) rotate(-90)` });
    yl.textContent = `${fn.info.label} (${fn.info.unit})`;
    functionSvg.append(xl, yl);

    const pts = [];
    for (let i = 0; i <= 160; i++) {
      const xv = xRange[0] + ((xRange[1] - xRange[0]) * i) / 160;
      pts.push(`${sx(xv).toFixed(1)},${sy(evaluate(xv)).toFixed(1)}`);
    }
    functionSvg.append(svg('polyline', { points: pts.join(' '), class: 'jf-curve' }));
    if (fn.original) {
      const f0 = curveFor(fn.kind, fn.original.x, fn.original.y);
      const p0 = [];
      for (let i = 0; i <= 160; i++) {
        const xv = xRange[0] + ((xRange[1] - xRange[0]) * i) / 160;
        p0.push(`${sx(xv).toFixed(1)},${sy(f0(xv)).toFixed(1)}`);
      }
      functionSvg.insertBefore(svg('polyline', { points: p0.join(' '), class: 'jf-curve-original' }), functionSvg.lastChild);
    }
    if (knots) {
      knots.x.forEach((xv, i) => {
        const c = svg('circle', { cx: sx(xv), cy: sy(knots.y[i]), r: fn.editable ? 6 : 3.5, 'data-knot': i,
          class: `jf-knot${fn.editable ? ' editable' : ''}${i === selectedKnot ? ' selected' : ''}` });
        const title = svg('title');
        title.textContent = `knot ${i + 1}: ${fmt(xv)} deg, ${fmt(knots.y[i])} ${fn.info.unit}`;
        c.append(title);
        functionSvg.append(c);
      });
    }
    if (fn.original) {
      const key = svg('text', { x: plotRight - 8, y: plotBottom - 8, class: 'jf-note', 'text-anchor': 'end' });
      key.textContent = 'solid: edited · dashed: before the edit';
      functionSvg.append(key);
    }
    if (!fn.editable) {
      const note = svg('text', { x: plotRight - 8, y: MARGIN.top + 18, class: 'jf-note', 'text-anchor': 'end' });
      note.textContent = `${fn.kind}: not editable`;
      functionSvg.append(note);
    }
  }

  // One PUT in flight at a time; while it runs, only the latest knots wait (a drag makes many).
  let inFlight = null;
  let queued = null;
  function send(payload) {
    queued = payload;
    if (!inFlight) inFlight = drain();
    return inFlight;
  }
  async function drain() {
    try {
      while (queued) {
        const p = queued;
        queued = null;
        try {
          await app.api.put(`/api/joints/${encodeURIComponent(p.joint)}/functions/${p.index}`, { x: p.x, y: p.y });
          status.textContent = `${p.joint}: function ${p.index + 1} updated.`;
          status.classList.remove('error');
          if (p.coordinate && app.pose && Number.isFinite(app.pose[p.coordinate])) {
            // The pose is unchanged, but the joint it produces is not: ask the view to draw it again.
            app.setPose(p.coordinate, app.pose[p.coordinate]);
          }
          updateMomentArm();
        } catch (err) {
          status.textContent = `Edit refused: ${err.message}`;
          status.classList.add('error');
          queued = null;
          await app.reloadModel();
          return false;
        }
      }
      return true;
    } finally {
      inFlight = null;
    }
  }

  function payload() {
    return {
      joint: joint.name,
      index: fn.index,
      coordinate: functionCoordinate(),
      x: knots.x.slice(),
      y: knots.y.map((v) => v / fn.info.scale),
    };
  }

  const sendThrottled = throttle(() => send(payload()), SEND_EVERY_MS);

  function pointerValue(ev) {
    const ctm = functionSvg.getScreenCTM();
    const pt = new DOMPoint(ev.clientX, ev.clientY).matrixTransform(ctm.inverse());
    return pt.y;
  }

  function selectKnot(i) {
    selectedKnot = i;
    knotValue.disabled = !fn.editable;
    knotValue.value = fmt(knots.y[i]);
    knotLabel.textContent = `Knot ${i + 1} at ${fmt(knots.x[i])} deg (${fn.info.unit})`;
  }

  functionSvg.addEventListener('pointerdown', (ev) => {
    const target = ev.target.closest('circle[data-knot]');
    if (!target || !fn || !fn.editable || !knots) return;
    ev.preventDefault();
    const index = Number(target.dataset.knot);
    if (!fn.original) fn.original = { x: knots.x.slice(), y: knots.y.slice() };
    dragging = { index, pointerId: ev.pointerId };
    functionSvg.setPointerCapture(ev.pointerId);
    selectKnot(index);
    if (follow.checked && functionCoordinate()) app.setPose(functionCoordinate(), knots.x[index]);
    render();
  });
  functionSvg.addEventListener('pointermove', (ev) => {
    if (!dragging || ev.pointerId !== dragging.pointerId) return;
    const py = Math.min(HEIGHT - MARGIN.bottom, Math.max(MARGIN.top, pointerValue(ev)));
    knots.y[dragging.index] = valueAt(py);
    knotValue.value = fmt(knots.y[dragging.index]);
    render();
    sendThrottled();
  });
  const endDrag = async (ev) => {
    if (!dragging || ev.pointerId !== dragging.pointerId) return;
    dragging = null;
    sendThrottled.flush();
    const ok = await send(payload());
    if (ok) await app.reloadModel();
  };
  functionSvg.addEventListener('pointerup', endDrag);
  functionSvg.addEventListener('pointercancel', endDrag);

  knotValue.addEventListener('change', async () => {
    const v = parseFloat(knotValue.value);
    if (selectedKnot < 0 || !Number.isFinite(v) || !fn.editable) return;
    if (!fn.original) fn.original = { x: knots.x.slice(), y: knots.y.slice() };
    knots.y[selectedKnot] = v;
    fitRanges();
    render();
    const ok = await send(payload());
    if (ok) await app.reloadModel();
  });

  restore.addEventListener('click', async () => {
    if (!joint) return;
    try {
      await app.api.post(`/api/joints/${encodeURIComponent(joint.name)}/restore`, {});
      status.textContent = `${joint.name} restored as loaded.`;
      status.classList.remove('error');
      if (fn) fn.original = null;
      await app.reloadModel();
      const c = functionCoordinate();
      if (c && app.pose && Number.isFinite(app.pose[c])) app.setPose(c, app.pose[c]);
    } catch (err) {
      status.textContent = `Restore failed: ${err.message}`;
      status.classList.add('error');
    }
  });

  async function sweepMomentArm(modelName, muscle, coordinate) {
    return app.api.post('/api/sweep', {
      x: coordinate, about: coordinate, quantity: 'moment_arm', points: 100, muscles: muscle,
      pose: poseWithout(app.pose, coordinate), model: modelName,
    });
  }

  async function updateMomentArm(refreshBefore = false) {
    const muscle = muscleSelect.value;
    const coordinate = functionCoordinate();
    if (!muscle || !coordinate) return;
    const mine = ++maSequence;
    try {
      const needBefore = refreshBefore || !before || before.muscle !== muscle || before.coordinate !== coordinate;
      const [after, original] = await Promise.all([
        sweepMomentArm('current', muscle, coordinate),
        needBefore ? sweepMomentArm('original', muscle, coordinate) : Promise.resolve(null),
      ]);
      if (mine !== maSequence) return;
      const display = quantityDisplay('moment_arm', after.y && after.y.unit, coordinate);
      const values = (r) => (r.series[0] ? r.series[0].values.map((v) => (v == null ? null : v * display.scale)) : []);
      if (original) before = { muscle, coordinate, x: original.x.values, values: values(original) };
      chart.set({
        title: `Moment arm of ${muscle} about ${coordinateName(coordinate).toLowerCase()}`,
        xLabel: coordinateAxisLabel(coordinate, after.x.unit),
        yLabel: display.label,
        series: [
          { name: `${muscle} before (as loaded, dashed)`, key: muscle, x: before.x, values: before.values, dash: HELD_DASH, width: 1.5 },
          { name: `${muscle} after the edit`, key: muscle, x: after.x.values, values: values(after), width: 2.5 },
        ],
      });
      chart.setMarker(app.pose?.[coordinate]);
    } catch (err) {
      if (mine === maSequence) chart.showMessage(`Moment arm: ${err.message}`, true);
    }
  }

  jointSelect.addEventListener('change', () => {
    fillFunctions();
    loadFunction();
    updateMomentArm();
  });
  functionSelect.addEventListener('change', () => {
    loadFunction();
    updateMomentArm();
  });
  muscleSelect.addEventListener('change', () => updateMomentArm());

  function refresh() {
    if (dragging) return;
    const keepIndex = functionSelect.value !== '' ? Number(functionSelect.value) : undefined;
    const keepJoint = jointSelect.value;
    const original = fn && fn.original;
    fillJoints();
    fillFunctions(jointSelect.value === keepJoint ? keepIndex : undefined);
    fillMuscles();
    const knot = selectedKnot;
    const knotCount = knots ? knots.x.length : 0;
    loadFunction();
    if (knot >= 0 && knots && knots.x.length === knotCount && jointSelect.value === keepJoint) {
      selectKnot(knot);
      render();
    }
    // Keep the function as it was before the first drag, drawn faint, until the joint is restored.
    if (fn && original && jointSelect.value === keepJoint && String(keepIndex) === functionSelect.value) {
      const same = original.y.length === knots.y.length && original.y.every((v, i) => Math.abs(v - knots.y[i]) < 1e-9);
      fn.original = same ? null : original;
      render();
    }
    updateMomentArm(true);
  }

  app.on('model-changed', refresh);
  app.on('pose', (pose) => chart.setMarker(pose?.[functionCoordinate()]));
  new ResizeObserver(() => render()).observe(plotBox);
  registerPlot(app, 'joint-moment-arm', () => chart.data());
  return { chart, refresh };
}
