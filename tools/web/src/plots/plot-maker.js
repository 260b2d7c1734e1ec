// The plot maker (Delp et al. 1990's fourth tool): any muscle quantity against one coordinate, the
// others held at the slider pose or at angles typed in, overlaid, with the previous curves held dashed.
import { Chart, HELD_DASH, registerPlot, fileStem } from './chart.js';
import {
  QUANTITIES, coordinateAxisLabel, coordinateName, quantityDisplay, quantityInfo, muscleName, plotSubject,
} from './labels.js';
import { coordinateLabel, muscleLabel } from '../names.js';
import {
  h, field, fillSelect, coordinateOptions, coordinateOf, fillMusclePicker, selectedValues, setSelected,
  debounce, poseWithout,
} from './controls.js';

const POINTS = 100;

function defaultMuscles(model) {
  const names = (model.groups || []).map((g) => g.name);
  if (names.includes('knee_extensors')) return ['group:knee_extensors'];
  if (names.length) return [`group:${names[0]}`];
  return model.muscles && model.muscles.length ? [model.muscles[0].name] : [];
}

function defaultX(model) {
  const names = (model.coordinates || []).map((c) => c.name);
  return names.find((n) => n.startsWith('knee_angle')) || names[0] || '';
}

export function mountPlotMaker(el, app) {
  el.classList.add('plots-tool');
  const quantity = h('select', { id: 'plot-quantity' });
  const xSelect = h('select', { id: 'plot-x' });
  const about = h('select', { id: 'plot-about' });
  const muscles = h('select', { id: 'plot-muscles', multiple: true, size: 9 });
  const total = h('input', { type: 'checkbox', id: 'plot-total' });
  const activation = h('input', { type: 'number', id: 'plot-activation', min: 0, max: 1, step: 0.05,
    placeholder: 'as set' });
  const xMin = h('input', { type: 'number', id: 'plot-x-min', step: 'any' });
  const xMax = h('input', { type: 'number', id: 'plot-x-max', step: 'any' });
  const followPose = h('input', { type: 'radio', name: 'plot-pose', id: 'plot-pose-follow', value: 'follow', checked: true });
  const fixedPose = h('input', { type: 'radio', name: 'plot-pose', id: 'plot-pose-fixed', value: 'fixed' });
  const poseFields = h('div', { class: 'plots-pose-fields', id: 'plot-pose-fields', hidden: true });
  const run = h('button', { type: 'button', id: 'plot-run', class: 'primary', text: 'Plot' });
  const addSelected = h('button', { type: 'button', id: 'plot-add-selected', text: 'Add the selected muscle', disabled: true,
    title: 'Adds the muscle picked in the list or the 3D view to the curves' });
  const hold = h('button', { type: 'button', id: 'plot-hold', text: 'Hold curves',
    title: 'Keep the curves shown now, dashed, to compare with the next ones' });
  const clearHeld = h('button', { type: 'button', id: 'plot-clear-held', text: 'Clear held', disabled: true });
  const exportCsv = h('button', { type: 'button', id: 'plot-export-csv', text: 'Export CSV' });
  const exportPng = h('button', { type: 'button', id: 'plot-export-png', text: 'Export PNG' });
  const status = h('div', { class: 'plots-status', id: 'plot-status', role: 'status' });

  fillSelect(quantity, QUANTITIES.map((q) => ({ value: q.value, text: q.text })), 'moment');

  const aboutField = field('About', about);
  about.title = 'The coordinate the moment or moment arm is taken about';
  activation.title = 'Blank: each muscle’s own activation (muscle editor)';
  muscles.title = 'Ctrl/⌘-click or Shift-click to choose several';
  el.append(
    h('div', { class: 'plots-row plots-row-3' },
      field('Quantity (y)', quantity),
      field('Coordinate (x)', xSelect),
      aboutField),
    h('div', { class: 'plots-row' },
      h('div', { class: 'plots-range' }, field('From', xMin), field('to', xMax)),
      field('Activation', activation),
      h('label', { class: 'plots-check' }, total, ' Sum (total)')),
    h('div', { class: 'plots-row plots-row-split' },
      h('div', { class: 'plots-column' }, field('Muscles or groups', muscles, 'Ctrl/⌘-click to choose several'), addSelected),
      h('fieldset', { class: 'plots-pose' },
        h('legend', { text: 'Other joints' }),
        h('label', { class: 'plots-check' }, followPose, ' at the slider pose'),
        h('label', { class: 'plots-check' }, fixedPose, ' at these angles:'),
        poseFields)),
    h('div', { class: 'plots-actions' }, run, hold, clearHeld, exportCsv, exportPng),
    status,
  );
  const chart = new Chart(el, { title: '', height: 320 });

  let current = null; // {request, xName, yLabel, xLabel, series: [{name, x, values, key}]}
  let held = null;
  let sequence = 0;
  let lastPoseKey = '';
  let userRange = false;

  function model() {
    return app.model || { coordinates: [], muscles: [], groups: [] };
  }

  function syncAbout() {
    const q = quantityInfo(quantity.value);
    aboutField.hidden = !q.needsAbout;
  }

  function setRangeFromCoordinate() {
    const c = coordinateOf(model(), xSelect.value);
    if (!c) return;
    xMin.value = String(Math.round(c.min * 1000) / 1000);
    xMax.value = String(Math.round(c.max * 1000) / 1000);
    const unit = c.unit || '';
    xMin.title = xMax.title = unit;
  }

  function buildPoseFields() {
    const values = {};
    for (const input of poseFields.querySelectorAll('input')) values[input.dataset.poseCoordinate] = input.value;
    poseFields.replaceChildren(...(model().coordinates || []).filter((c) => !c.locked).map((c) => {
      const input = h('input', { type: 'number', step: 'any', 'data-pose-coordinate': c.name,
        value: values[c.name] !== undefined ? values[c.name] : String(app.pose?.[c.name] ?? c.default ?? 0) });
      input.addEventListener('change', () => plot());
      return field(`${coordinateLabel(c.name)} (${c.unit === 'deg' ? '°' : c.unit || ''})`, input);
    }));
    for (const input of poseFields.querySelectorAll('input')) {
      input.disabled = input.dataset.poseCoordinate === xSelect.value;
    }
  }

  function otherPose() {
    if (fixedPose.checked) {
      const pose = {};
      for (const input of poseFields.querySelectorAll('input')) {
        const v = parseFloat(input.value);
        if (Number.isFinite(v)) pose[input.dataset.poseCoordinate] = v;
      }
      return poseWithout(pose, xSelect.value);
    }
    return poseWithout(app.pose, xSelect.value);
  }

  function refreshControls() {
    const m = model();
    const coords = coordinateOptions(m);
    const hadX = xSelect.value;
    fillSelect(xSelect, coords, hadX || defaultX(m));
    fillSelect(about, coords, about.value || xSelect.value);
    const chosen = selectedValues(muscles);
    fillMusclePicker(muscles, m, chosen.length ? chosen : defaultMuscles(m));
    if (!userRange || hadX !== xSelect.value) setRangeFromCoordinate();
    buildPoseFields();
    syncAbout();
  }

  function request() {
    const q = quantity.value;
    const body = {
      x: xSelect.value,
      points: POINTS,
      quantity: q,
      muscles: selectedValues(muscles).join(','),
      total: total.checked,
      pose: otherPose(),
      model: 'current',
    };
    const lo = parseFloat(xMin.value);
    const hi = parseFloat(xMax.value);
    if (Number.isFinite(lo) && Number.isFinite(hi) && lo < hi) body.range = [lo, hi];
    if (quantityInfo(q).needsAbout) body.about = about.value || xSelect.value;
    const a = parseFloat(activation.value);
    if (activation.value !== '' && Number.isFinite(a)) body.activation = a;
    return body;
  }

  function draw() {
    if (!current) return;
    const series = current.series.slice();
    let note = '';
    if (held) {
      if (held.xName === current.xName && held.yLabel === current.yLabel) {
        series.unshift(...held.series);
      } else {
        note = ` Held curves (${held.yLabel} against ${coordinateName(held.xName)}) are not shown: another quantity or coordinate.`;
      }
    }
    chart.set({ title: current.title, xLabel: current.xLabel, yLabel: current.yLabel, series });
    chart.setMarker(app.pose?.[current.xName]);
    const heldCount = held && !note ? held.series.length : 0;
    status.textContent = `${current.summary}${heldCount ? ` ${heldCount} held (dashed).` : ''}${note}`;
  }

  async function plot() {
    if (!xSelect.value) return;
    const body = request();
    if (!body.muscles) {
      chart.set({ title: '', xLabel: '', yLabel: '', series: [] });
      status.textContent = 'Choose at least one muscle or group.';
      return;
    }
    const mine = ++sequence;
    status.textContent = 'Computing…';
    const t0 = performance.now();
    let result;
    try {
      result = await app.api.post('/api/sweep', body);
    } catch (err) {
      if (mine !== sequence) return;
      status.textContent = '';
      chart.showMessage(`Sweep failed: ${err.message}`, true);
      return;
    }
    if (mine !== sequence) return;
    const ms = performance.now() - t0;
    const aboutName = body.about || body.x;
    const display = quantityDisplay(body.quantity, result.y && result.y.unit, aboutName);
    const xs = result.x.values;
    const scale = (v) => (v == null ? null : v * display.scale);
    const series = result.series.map((s) => ({ name: s.name, key: s.name, x: xs, values: s.values.map(scale) }));
    if (result.total) series.push({ name: 'total', key: 'total', x: xs, values: result.total.values.map(scale), width: 3 });
    const xLabel = coordinateAxisLabel(result.x.name, result.x.unit);
    const who = selectedValues(muscles).map(muscleName).join(', ');
    current = {
      xName: result.x.name,
      xLabel,
      yLabel: display.label,
      title: `${plotSubject(body.quantity, aboutName, result.x.name)}: ${who}`,
      series,
      summary: `${series.length} curve${series.length === 1 ? '' : 's'}, ${xs.length} poses, ${ms.toFixed(0)} ms.`,
    };
    lastPoseKey = JSON.stringify(body.pose);
    draw();
  }

  quantity.addEventListener('change', () => { syncAbout(); plot(); });
  xSelect.addEventListener('change', () => {
    userRange = false;
    setRangeFromCoordinate();
    if (quantityInfo(quantity.value).needsAbout) about.value = xSelect.value;
    buildPoseFields();
    plot();
  });
  about.addEventListener('change', () => plot());
  muscles.addEventListener('change', () => plot());
  total.addEventListener('change', () => plot());
  activation.addEventListener('change', () => plot());
  for (const input of [xMin, xMax]) input.addEventListener('change', () => { userRange = true; plot(); });
  for (const r of [followPose, fixedPose]) {
    r.addEventListener('change', () => {
      poseFields.hidden = !fixedPose.checked;
      if (fixedPose.checked) {
        // Start from the pose the sliders show, which is what was plotted until now.
        for (const input of poseFields.querySelectorAll('input')) {
          const v = app.pose?.[input.dataset.poseCoordinate];
          if (Number.isFinite(v)) input.value = String(Math.round(v * 100) / 100);
        }
      }
      plot();
    });
  }
  run.addEventListener('click', () => plot());
  const syncAddSelected = () => {
    const name = app.selectedMuscle;
    addSelected.disabled = !name || selectedValues(muscles).includes(name);
    addSelected.textContent = name ? `Add ${muscleLabel(name)}` : 'Add the selected muscle';
  };
  app.on('muscle-selected', syncAddSelected);
  muscles.addEventListener('change', syncAddSelected);
  addSelected.addEventListener('click', () => {
    const name = app.selectedMuscle;
    if (!name) return;
    setSelected(muscles, [...selectedValues(muscles), name]);
    syncAddSelected();
    plot();
  });
  hold.addEventListener('click', () => {
    if (!current) return;
    held = {
      xName: current.xName,
      yLabel: current.yLabel,
      series: current.series.map((s) => ({ ...s, name: `${s.name} (held)`, dash: HELD_DASH, width: 1.5 })),
    };
    clearHeld.disabled = false;
    draw();
  });
  clearHeld.addEventListener('click', () => {
    held = null;
    clearHeld.disabled = true;
    draw();
  });
  exportCsv.addEventListener('click', () => chart.downloadCSV(`${fileStem(current ? current.title : 'plot')}.csv`));
  exportPng.addEventListener('click', () => chart.downloadPNG(`${fileStem(current ? current.title : 'plot')}.png`));

  // The sliders moved another joint: the curve belongs to the pose shown, so follow it (not while the
  // slider of x itself moves, which changes nothing here).
  const onPose = debounce(() => {
    if (!followPose.checked || !current) return;
    if (JSON.stringify(otherPose()) !== lastPoseKey) plot();
  }, 250);
  app.on('pose', (pose, info) => {
    if (current) chart.setMarker(pose?.[current.xName]);
    if (info && info.coordinate && info.coordinate === xSelect.value) return;
    onPose();
  });
  app.on('model-changed', () => {
    refreshControls();
    plot();
  });

  // main.js emits 'model-changed' once every tool is mounted: the first plot is drawn then.
  registerPlot(app, 'plot-maker', () => chart.data());
  return { plot, chart, hold: () => hold.click() };
}
