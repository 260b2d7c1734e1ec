// Surgery: apply a plan (shipped or uploaded) to this session's model and overlay the pre- and
// post-operative curves, as Delp et al. (1990, Figure 9) did for the Achilles lengthening with the
// tibialis posterior transfer.
import { Chart, HELD_DASH, registerPlot, fileStem } from './chart.js';
import { QUANTITIES, coordinateAxisLabel, quantityDisplay, quantityInfo, plotSubject } from './labels.js';
import {
  h, field, fillSelect, coordinateOptions, fillMusclePicker, selectedValues, setSelected, poseWithout,
} from './controls.js';

const UPLOADED = '__uploaded__';

// When several coordinates are crossed by as many of the plan's muscles, the sagittal one is the
// one the procedures are judged by (the ankle for a triceps lengthening, not the subtalar joint).
const PREFERRED = ['ankle_angle', 'knee_angle', 'hip_flexion'];

/** The independent coordinates of the joints between a muscle's first and last path segments. */
function coordinatesCrossed(model, muscle) {
  const path = muscle.path || [];
  if (path.length < 2) return [];
  const segments = new Map((model.segments || []).map((s) => [s.name, s]));
  const chain = (name) => {
    const out = [];
    for (let s = segments.get(name); s; s = s.parent ? segments.get(s.parent) : null) out.push(s);
    return out;
  };
  const a = chain(path[0].segment);
  const b = chain(path[path.length - 1].segment);
  const inB = new Set(b.map((s) => s.name));
  const common = a.find((s) => inB.has(s.name));
  const joints = [];
  for (const list of [a, b]) {
    for (const s of list) {
      if (common && s.name === common.name) break;
      if (s.joint) joints.push(s.joint);
    }
  }
  const independent = new Set((model.coordinates || []).filter((c) => !c.locked).map((c) => c.name));
  const jointMap = new Map((model.joints || []).map((j) => [j.name, j]));
  return joints.flatMap((j) => (jointMap.get(j)?.coordinates || []).filter((c) => independent.has(c)));
}

/** The coordinate most of the plan's muscles cross. */
export function planCoordinate(model, muscleNames) {
  const counts = new Map();
  for (const name of muscleNames) {
    const m = (model.muscles || []).find((mm) => mm.name === name);
    if (!m) continue;
    for (const c of new Set(coordinatesCrossed(model, m))) counts.set(c, (counts.get(c) || 0) + 1);
  }
  const order = (model.coordinates || []).map((c) => c.name);
  const rank = (c) => {
    const p = PREFERRED.findIndex((prefix) => c.startsWith(prefix));
    return p < 0 ? PREFERRED.length : p;
  };
  const best = Array.from(counts.keys()).sort((x, y) => (counts.get(y) - counts.get(x))
    || (rank(x) - rank(y)) || (order.indexOf(x) - order.indexOf(y)));
  return best[0] || order[0] || '';
}

function sessionId(app) {
  const api = app.api || {};
  return app.session || app.sessionId || api.session || api.sessionId
    || (typeof api.getSession === 'function' ? api.getSession() : '') || '';
}

export function mountSurgery(el, app) {
  el.classList.add('plots-tool');
  const planSelect = h('select', { id: 'surgery-plan' });
  const fileInput = h('input', { type: 'file', id: 'surgery-file', accept: '.yaml,.yml,text/yaml' });
  const apply = h('button', { type: 'button', id: 'surgery-apply', class: 'primary', text: 'Apply plan' });
  const download = h('a', { id: 'surgery-download', class: 'button disabled', text: 'Download post-operative model',
    'aria-disabled': 'true' });
  // The same model as an OpenSim 4.x file (docs/osim.md, "Writing .osim").
  const downloadOsim = h('a', { id: 'surgery-download-osim', class: 'button disabled', text: '… as .osim (OpenSim)',
    'aria-disabled': 'true' });
  const summary = h('div', { class: 'surgery-summary', id: 'surgery-summary' });
  const operations = h('ol', { id: 'surgery-operations' });
  const quantity = h('select', { id: 'surgery-quantity' });
  const xSelect = h('select', { id: 'surgery-x' });
  const about = h('select', { id: 'surgery-about' });
  const muscles = h('select', { id: 'surgery-muscles', multiple: true, size: 6 });
  const total = h('input', { type: 'checkbox', id: 'surgery-total' });
  const activation = h('input', { type: 'number', id: 'surgery-activation', min: 0, max: 1, step: 0.05, value: 1 });
  const exportCsv = h('button', { type: 'button', id: 'surgery-export-csv', text: 'Export CSV' });
  const exportPng = h('button', { type: 'button', id: 'surgery-export-png', text: 'Export PNG' });
  const status = h('div', { class: 'plots-status', id: 'surgery-status', role: 'status' });

  fillSelect(quantity, QUANTITIES.map((q) => ({ value: q.value, text: q.text })), 'moment');
  const aboutField = field('About', about);
  muscles.title = 'Ctrl/⌘-click to choose several';
  el.append(
    h('div', { class: 'plots-row' },
      h('div', { class: 'plots-grow' }, field('Plan', planSelect)),
      apply,
      download,
      downloadOsim),
    h('div', { class: 'plots-row' }, field('or upload a plan (YAML)', fileInput)),
    h('div', { class: 'surgery-plan-box' }, summary, operations),
    h('div', { class: 'plots-row plots-row-3' },
      field('Quantity (y)', quantity),
      field('Coordinate (x)', xSelect),
      aboutField),
    h('div', { class: 'plots-row plots-row-split' },
      field('Muscles or groups', muscles),
      h('div', { class: 'plots-column' },
        field('Activation', activation),
        h('label', { class: 'plots-check' }, total, ' Sum of the muscles (total)'),
        h('div', { class: 'plots-actions' }, exportCsv, exportPng))),
    status,
  );
  const chart = new Chart(el, { title: '', height: 330, emptyText: 'Apply a plan to compare the muscles before and after.' });

  let uploaded = null; // {name, text}
  let applied = null; // {body, result}
  let sequence = 0;

  function model() {
    return app.model || { coordinates: [], muscles: [], groups: [], surgeries: [] };
  }

  function fillPlans() {
    const options = [{ value: '', text: '— choose a plan —' },
      ...(model().surgeries || []).map((s) => ({ value: s, text: s.replace(/\.ya?ml$/, '') }))];
    if (uploaded) options.push({ value: UPLOADED, text: `uploaded: ${uploaded.name}` });
    fillSelect(planSelect, options);
  }

  function refreshControls() {
    const m = model();
    fillPlans();
    const coords = coordinateOptions(m);
    fillSelect(xSelect, coords);
    fillSelect(about, coords, about.value || xSelect.value);
    fillMusclePicker(muscles, m);
    aboutField.hidden = !quantityInfo(quantity.value).needsAbout;
  }

  function planBody() {
    if (planSelect.value === UPLOADED && uploaded) return { text: uploaded.text };
    if (planSelect.value) return { plan: planSelect.value };
    return null;
  }

  function showPlan(result) {
    summary.replaceChildren(h('strong', { text: result.name || 'plan' }),
      h('span', { class: 'plots-hint', text: ` changes ${(result.muscles || []).join(', ') || 'no muscle'}` }));
    operations.replaceChildren(...(result.operations || []).map((op) => h('li', { text: op })));
    for (const [link, ext] of [[download, 'yaml'], [downloadOsim, 'osim']]) {
      link.href = typeof app.api.url === 'function' ? app.api.url(`/api/surgery/model.${ext}`)
        : `/api/surgery/model.${ext}?session=${encodeURIComponent(sessionId(app))}`;
      link.setAttribute('download', `${fileStem(result.name || 'plan')}-postop.${ext}`);
      link.classList.remove('disabled');
      link.removeAttribute('aria-disabled');
    }
  }

  async function applyPlan({ keepChoices = false } = {}) {
    const body = planBody();
    if (!body) {
      status.textContent = 'Choose a plan or upload one.';
      return;
    }
    status.textContent = 'Applying the plan…';
    status.classList.remove('error');
    let result;
    try {
      result = await app.api.post('/api/surgery', body);
    } catch (err) {
      status.textContent = `Plan refused: ${err.message}`;
      status.classList.add('error');
      return;
    }
    applied = { body, result };
    showPlan(result);
    if (!keepChoices) {
      const m = model();
      const x = planCoordinate(m, result.muscles || []);
      if (x) {
        xSelect.value = x;
        about.value = x;
      }
      quantity.value = 'moment';
      aboutField.hidden = false;
      setSelected(muscles, result.muscles || []);
    }
    app.emit('surgery', result);
    await plot();
  }

  async function plot() {
    if (!applied) return;
    const names = selectedValues(muscles);
    if (!names.length) {
      chart.set({ title: '', xLabel: '', yLabel: '', series: [] });
      return;
    }
    const q = quantity.value;
    const body = {
      x: xSelect.value, points: 100, quantity: q, muscles: names.join(','), total: total.checked,
      pose: poseWithout(app.pose, xSelect.value),
    };
    if (quantityInfo(q).needsAbout) body.about = about.value || xSelect.value;
    const a = parseFloat(activation.value);
    if (activation.value !== '' && Number.isFinite(a)) body.activation = a;
    const mine = ++sequence;
    status.textContent = 'Computing the pre- and post-operative curves…';
    let pre;
    let post;
    try {
      [pre, post] = await Promise.all([
        app.api.post('/api/sweep', { ...body, model: 'current' }),
        app.api.post('/api/sweep', { ...body, model: 'postop' }),
      ]);
    } catch (err) {
      if (mine === sequence) {
        status.textContent = '';
        chart.showMessage(`Sweep failed: ${err.message}`, true);
      }
      return;
    }
    if (mine !== sequence) return;
    const aboutName = body.about || body.x;
    const display = quantityDisplay(q, pre.y && pre.y.unit, aboutName);
    const scale = (vals) => vals.map((v) => (v == null ? null : v * display.scale));
    const series = [];
    const postByName = new Map(post.series.map((s) => [s.name, s]));
    for (const s of pre.series) {
      series.push({ name: `${s.name} pre-op`, key: s.name, x: pre.x.values, values: scale(s.values), dash: HELD_DASH, width: 1.75 });
      const p = postByName.get(s.name);
      if (p) series.push({ name: `${s.name} post-op`, key: s.name, x: post.x.values, values: scale(p.values), width: 2.5 });
    }
    if (pre.total && post.total) {
      series.push({ name: 'total pre-op', key: 'total', x: pre.x.values, values: scale(pre.total.values), dash: HELD_DASH, width: 2 });
      series.push({ name: 'total post-op', key: 'total', x: post.x.values, values: scale(post.total.values), width: 3.5 });
    }
    chart.set({
      title: `${applied.result.name || 'Plan'}: ${plotSubject(q, aboutName, pre.x.name).toLowerCase()}`,
      xLabel: coordinateAxisLabel(pre.x.name, pre.x.unit),
      yLabel: display.label,
      series,
    });
    chart.setMarker(app.pose?.[pre.x.name]);
    status.textContent = `Pre-operative dashed, post-operative solid; other joints at the slider pose${body.activation !== undefined ? `, activation ${body.activation}` : ''}.`;
  }

  fileInput.addEventListener('change', async () => {
    const file = fileInput.files && fileInput.files[0];
    if (!file) return;
    uploaded = { name: file.name, text: await file.text() };
    fillPlans();
    planSelect.value = UPLOADED;
    status.textContent = `${file.name} loaded; press Apply plan.`;
  });
  apply.addEventListener('click', () => applyPlan());
  for (const c of [xSelect, about, muscles, total, activation]) c.addEventListener('change', () => plot());
  quantity.addEventListener('change', () => {
    aboutField.hidden = !quantityInfo(quantity.value).needsAbout;
    plot();
  });
  xSelect.addEventListener('change', () => {
    if (quantityInfo(quantity.value).needsAbout) about.value = xSelect.value;
  }, { capture: true });
  exportCsv.addEventListener('click', () => chart.downloadCSV(`${fileStem(chart.title || 'surgery')}.csv`));
  exportPng.addEventListener('click', () => chart.downloadPNG(`${fileStem(chart.title || 'surgery')}.png`));

  // A muscle or joint edit changes the model the plan was applied to: apply it again, so post-op
  // stays "this model, operated".
  app.on('model-changed', () => {
    refreshControls();
    if (applied) applyPlan({ keepChoices: true });
  });

  app.on('pose', (pose) => chart.setMarker(pose?.[xSelect.value]));
  registerPlot(app, 'surgery', () => chart.data());
  return { chart, applyPlan };
}
