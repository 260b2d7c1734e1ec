// The muscle editor: pick a muscle from a menu grouped by function, edit F0, l0, lTs, pennation and
// activation, move, add and delete path points, snap a point to bone, restore the muscle as loaded.
// Lengths are shown in mm (the size a surgeon measures); the API takes metres. Every edit is one PATCH,
// then app.reloadModel() so that every plot recomputes ('model-changed').

import { muscleLabel, groupLabel } from '../names.js';
import { primaryGroups } from '../view/muscle-list.js';

// Shown first, in the paper's order, with their symbols.
const MAIN_PARAMETERS = [
  ['max_isometric_force', 'F0', 'Max isometric force'],
  ['optimal_fiber_length', 'l0', 'Optimal fiber length'],
  ['tendon_slack_length', 'lTs', 'Tendon slack length'],
  ['pennation_angle', 'α0', 'Pennation angle at l0'],
];

// Display unit of a parameter by its name: API lengths are m, angles deg, forces N.
function unitOf(key) {
  if (/length|width|radius|distance/.test(key)) return { unit: 'mm', k: 1000, step: 0.1 };
  if (/angle|pennation/.test(key)) return { unit: '°', k: 1, step: 0.1 };
  if (/force/.test(key)) return { unit: 'N', k: 1, step: 1 };
  if (/velocity/.test(key)) return { unit: 'l0/s', k: 1, step: 0.1 };
  if (/time|constant/.test(key)) return { unit: 's', k: 1, step: 0.001 };
  return { unit: '', k: 1, step: 'any' };
}

export function mountMuscleEditor(el, app) {
  el.innerHTML = `
    <div class="editor-head">
      <label class="field-inline">Muscle
        <select id="muscle-select" aria-label="Muscle to edit"><option value="">— choose a muscle —</option></select>
      </label>
      <button type="button" id="restore-muscle" title="Parameters and path back to the model as loaded">Restore original</button>
    </div>
    <div class="editor-body" hidden>
      <div class="editor-caption"></div>
      <fieldset class="param-grid">
        <legend>Musculotendon parameters</legend>
        <div class="params"></div>
      </fieldset>
      <fieldset class="path-box">
        <legend>Path points <span class="legend-note">segment frame: x anterior, y superior, z lateral · mm</span></legend>
        <div class="table-wrap">
          <table class="path-table">
            <thead><tr><th>#</th><th>Point</th><th>Segment</th><th>x</th><th>y</th><th>z</th></tr></thead>
            <tbody></tbody>
          </table>
        </div>
        <div class="row-buttons">
          <button type="button" id="add-point" title="Insert a fixed point after the selected one, halfway to the next">Add point</button>
          <button type="button" id="delete-point" title="Delete the selected point">Delete point</button>
          <button type="button" id="snap-point" title="Move the selected point onto the nearest bone-surface polygon of its segment">Snap to bone</button>
        </div>
        <p class="hint">Select a row, or a handle in the 3D view; drag a white handle to move the point. Yellow: selected; grey: a conditional point not active at this pose; blue: a moving point (follows a coordinate).</p>
      </fieldset>
    </div>
    <div class="editor-status" role="status"></div>`;

  const select = el.querySelector('#muscle-select');
  const body = el.querySelector('.editor-body');
  const caption = el.querySelector('.editor-caption');
  const params = el.querySelector('.params');
  const tbody = el.querySelector('tbody');
  const status = el.querySelector('.editor-status');
  let shownMuscle = null;
  let shownPathSig = '';
  let busy = 0;
  el.dataset.state = 'idle';

  function say(text, isError = false) {
    status.textContent = text;
    status.classList.toggle('error', isError);
  }

  async function edit(label, fn) {
    busy += 1;
    el.dataset.state = 'busy';
    try {
      const result = await fn();
      await app.reloadModel();
      say(label(result));
      return result;
    } catch (err) {
      say(err.message, true);
      // the server changed nothing: put the fields back
      render(true);
      return null;
    } finally {
      busy -= 1;
      if (!busy) el.dataset.state = 'idle';
    }
  }

  const url = (name) => `/api/muscles/${encodeURIComponent(name)}`;

  function buildSelect(model) {
    const keep = select.value;
    select.innerHTML = '<option value="">— choose a muscle —</option>';
    for (const g of primaryGroups(model)) {
      const og = document.createElement('optgroup');
      og.label = groupLabel(g.name);
      for (const name of g.muscles) {
        const o = document.createElement('option');
        o.value = name;
        o.textContent = `${muscleLabel(name)} (${name})`;
        og.appendChild(o);
      }
      select.appendChild(og);
    }
    select.value = app.selectedMuscle ?? keep;
  }

  select.addEventListener('change', () => app.selectMuscle(select.value || null));

  function paramRow(key, symbol, label, value) {
    const { unit, k, step } = key === 'activation' ? { unit: '0–1', k: 1, step: 0.05 } : unitOf(key);
    const row = document.createElement('label');
    row.className = 'param-row';
    row.innerHTML = `<span class="param-symbol">${symbol}</span><span class="param-label">${label}</span>
      <input type="number" data-param="${key}" step="${step}" ${key === 'activation' ? 'min="0" max="1"' : 'min="0"'}>
      <span class="unit">${unit}</span>`;
    const input = row.querySelector('input');
    input.value = fmt(value * k);
    input.dataset.k = k;
    let timer = null;
    // Enter fires both keydown and change: one edit per value
    let sent = null;
    const commit = () => {
      clearTimeout(timer);
      const muscle = app.muscle(shownMuscle);
      if (!muscle) return;
      const v = Number(input.value) / k;
      if (input.value.trim() === '' || !Number.isFinite(v)) {
        say(`${label}: not a number`, true);
        return;
      }
      const now = key === 'activation' ? muscle.activation : muscle.parameters[key];
      if (Math.abs(v - now) <= 1e-12 * Math.max(1, Math.abs(now)) || sent === v) return;
      sent = v;
      const bodyJson = key === 'activation' ? { activation: v } : { parameters: { [key]: v } };
      edit(() => `${muscle.name}: ${label} ${fmt(now * k)} → ${fmt(v * k)} ${unit}`, () => app.api.patch(url(muscle.name), bodyJson))
        .finally(() => { sent = null; });
    };
    input.addEventListener('change', commit);
    input.addEventListener('keydown', (e) => { if (e.key === 'Enter') commit(); });
    // typing without leaving the field still commits, once the person pauses
    input.addEventListener('input', () => { clearTimeout(timer); timer = setTimeout(commit, 700); });
    return row;
  }

  function render(force = false) {
    const muscle = app.selectedMuscle ? app.muscle(app.selectedMuscle) : null;
    if (select.value !== (app.selectedMuscle ?? '')) select.value = app.selectedMuscle ?? '';
    body.hidden = !muscle;
    if (!muscle) {
      shownMuscle = null;
      return;
    }
    const changedMuscle = shownMuscle !== muscle.name;
    shownMuscle = muscle.name;
    caption.innerHTML = `<b>${muscleLabel(muscle.name)}</b> <span class="muscle-id">${muscle.name}</span> · model <code>${muscle.model}</code> · groups: ${muscle.groups?.map(groupLabel).join(', ') || '—'}`;

    if (changedMuscle || force || !params.children.length) {
      params.innerHTML = '';
      for (const [key, symbol, label] of MAIN_PARAMETERS) {
        if (key in muscle.parameters) params.appendChild(paramRow(key, symbol, label, muscle.parameters[key]));
      }
      params.appendChild(paramRow('activation', 'a', 'Activation', muscle.activation ?? 1));
      for (const [key, value] of Object.entries(muscle.parameters)) {
        if (MAIN_PARAMETERS.some(([k]) => k === key) || typeof value !== 'number') continue;
        params.appendChild(paramRow(key, '', key.replace(/_/g, ' '), value));
      }
    } else {
      for (const input of params.querySelectorAll('input[data-param]')) {
        if (document.activeElement === input) continue;
        const key = input.dataset.param;
        const v = key === 'activation' ? muscle.activation : muscle.parameters[key];
        input.value = fmt(v * Number(input.dataset.k));
      }
    }
    renderPath(muscle, changedMuscle || force);
  }

  function renderPath(muscle, force) {
    const sig = JSON.stringify(muscle.path.map((p) => [p.name, p.segment, p.kind]));
    if (app.selectedPoint >= muscle.path.length) app.selectedPoint = muscle.path.length - 1;
    if (force || sig !== shownPathSig) {
      shownPathSig = sig;
      tbody.innerHTML = '';
      muscle.path.forEach((point, i) => tbody.appendChild(pointRow(muscle, point, i)));
    } else {
      muscle.path.forEach((point, i) => {
        const row = tbody.querySelector(`[data-point-index="${i}"]`);
        row.querySelectorAll('input[data-axis]').forEach((input, a) => {
          if (document.activeElement !== input) input.value = fmtMm(point.location[a] * 1000);
        });
      });
    }
    markPoint();
  }

  function pointRow(muscle, point, index) {
    const tr = document.createElement('tr');
    tr.dataset.pointIndex = index;
    const kind = point.kind ?? 'fixed';
    let kindNote = '';
    if (kind === 'conditional') kindNote = `${point.coordinate} ${deg(point.range?.[0])}…${deg(point.range?.[1])}°`;
    if (kind === 'moving') kindNote = `moves with ${point.coordinate ?? 'a coordinate'}`;
    const role = index === 0 ? 'origin' : index === muscle.path.length - 1 ? 'insertion' : 'via';
    const segments = (app.model.segments ?? []).map((s) => `<option value="${s.name}" ${s.name === point.segment ? 'selected' : ''}>${s.name}</option>`).join('');
    tr.innerHTML = `<td class="idx">${index + 1}</td>
      <td class="pname" title="${kind} point${kindNote ? `, active for ${kindNote}` : ''}"><span>${point.name}</span><small>${role}${kind !== 'fixed' ? ` · ${kind}` : ''}${kindNote ? `<br>${kindNote}` : ''}</small></td>
      <td><select data-point-segment aria-label="${point.name} segment">${segments}</select></td>
      ${['x', 'y', 'z'].map((axis, a) => `<td><input type="number" step="0.5" data-axis="${axis}" aria-label="${point.name} ${axis} (mm)" value="${fmtMm(point.location[a] * 1000)}" ${kind === 'moving' ? 'disabled' : ''}></td>`).join('')}`;
    tr.addEventListener('click', () => { if (app.selectedPoint !== index) app.selectPoint(index); });
    tr.addEventListener('focusin', () => { if (app.selectedPoint !== index) app.selectPoint(index); });
    tr.querySelectorAll('input[data-axis]').forEach((input, a) => {
      input.addEventListener('change', () => commitLocation(index, a, Number(input.value) / 1000));
    });
    tr.querySelector('select').addEventListener('change', (e) => moveToSegment(index, e.target.value));
    return tr;
  }

  // Only the edited axis changes: the other two keep their full precision, not the field's rounding.
  function commitLocation(index, axis, value) {
    const muscle = app.muscle(shownMuscle);
    if (!Number.isFinite(value)) {
      say('x, y and z must be numbers (mm)', true);
      return;
    }
    const point = muscle.path[index];
    if (Math.abs(point.location[axis] - value) < 1e-9) return;
    const values = point.location.map((v, a) => (a === axis ? value : v));
    const path = muscle.path.map((p, i) => (i === index ? { ...p, location: values } : p));
    edit(() => `${muscle.name}: ${point.name} at (${values.map((v) => fmt(v * 1000)).join(', ')}) mm in ${point.segment}`,
      () => app.api.patch(url(muscle.name), { path }));
  }

  // Another segment, same place in the ground frame at the current pose.
  function moveToSegment(index, segment) {
    const muscle = app.muscle(shownMuscle);
    const point = muscle.path[index];
    const g = toGround(point.segment, point.location);
    const location = g ? toLocal(segment, g) : point.location;
    const path = muscle.path.map((p, i) => (i === index ? { ...p, segment, location } : p));
    edit(() => `${muscle.name}: ${point.name} now on ${segment}`, () => app.api.patch(url(muscle.name), { path }));
  }

  function toGround(segment, l) {
    const t = app.geometry?.segments?.[segment];
    if (!t) return null;
    const R = t.R;
    return [0, 1, 2].map((r) => R[3 * r] * l[0] + R[3 * r + 1] * l[1] + R[3 * r + 2] * l[2] + t.p[r]);
  }
  function toLocal(segment, g) {
    const t = app.geometry?.segments?.[segment];
    if (!t) return null;
    const R = t.R;
    const d = [g[0] - t.p[0], g[1] - t.p[1], g[2] - t.p[2]];
    return [0, 1, 2].map((c) => R[c] * d[0] + R[3 + c] * d[1] + R[6 + c] * d[2]);
  }

  function markPoint() {
    for (const tr of tbody.children) tr.classList.toggle('selected', Number(tr.dataset.pointIndex) === app.selectedPoint);
  }

  el.querySelector('#add-point').addEventListener('click', () => {
    const muscle = app.muscle(shownMuscle);
    if (!muscle) return;
    const i = Math.max(0, Math.min(app.selectedPoint, muscle.path.length - 1));
    const here = muscle.path[i];
    const next = muscle.path[i + 1] ?? muscle.path[i - 1];
    let location = here.location.map((v) => v + 0.01);
    const a = toGround(here.segment, here.location);
    const b = next ? toGround(next.segment, next.location) : null;
    if (a && b) location = toLocal(here.segment, a.map((v, k) => 0.5 * (v + b[k])));
    const names = new Set(muscle.path.map((p) => p.name));
    let n = muscle.path.length + 1;
    while (names.has(`${muscle.name}-P${n}`)) n += 1;
    const point = { name: `${muscle.name}-P${n}`, kind: 'fixed', segment: here.segment, location };
    const path = [...muscle.path.slice(0, i + 1), point, ...muscle.path.slice(i + 1)];
    edit(() => `${muscle.name}: added ${point.name} on ${point.segment}`, async () => {
      const r = await app.api.patch(url(muscle.name), { path });
      app.selectedPoint = i + 1;
      return r;
    });
  });

  el.querySelector('#delete-point').addEventListener('click', () => {
    const muscle = app.muscle(shownMuscle);
    if (!muscle) return;
    if (muscle.path.length <= 2) {
      say('A path needs an origin and an insertion: at least two points.', true);
      return;
    }
    const i = app.selectedPoint;
    const point = muscle.path[i];
    const path = muscle.path.filter((_, k) => k !== i);
    edit(() => `${muscle.name}: deleted ${point.name}`, async () => {
      const r = await app.api.patch(url(muscle.name), { path });
      app.selectedPoint = Math.max(0, i - 1);
      return r;
    });
  });

  el.querySelector('#snap-point').addEventListener('click', () => {
    const muscle = app.muscle(shownMuscle);
    if (!muscle) return;
    const i = app.selectedPoint;
    const point = muscle.path[i];
    edit((r) => `${muscle.name}: ${point.name} snapped onto ${point.segment}'s surface, moved ${fmt(r.distance * 1000)} mm`,
      () => app.api.post(`${url(muscle.name)}/snap`, { point: i }));
  });

  el.querySelector('#restore-muscle').addEventListener('click', () => {
    const name = shownMuscle;
    if (!name) return;
    edit(() => `${name}: restored as loaded`, () => app.api.post(`${url(name)}/restore`, {}));
  });

  // a 3D drag shows the point's segment-frame coordinates as it goes
  app.on('point-dragging', ({ muscle, index, location }) => {
    if (muscle !== shownMuscle) return;
    const row = tbody.querySelector(`[data-point-index="${index}"]`);
    row?.querySelectorAll('input[data-axis]').forEach((input, a) => { input.value = fmtMm(location[a] * 1000); });
  });

  app.on('model-changed', (model) => {
    buildSelect(model);
    render();
  });
  app.on('muscle-selected', () => render());
  // a new session holds the model as loaded: the last edit's status line no longer holds
  app.on('session-renewed', () => say('The server dropped the session: every muscle is back as loaded.', true));
  app.on('point-selected', markPoint);
  if (app.model) {
    buildSelect(app.model);
    render();
  }
}

function fmt(v) {
  if (!Number.isFinite(v)) return '';
  const r = Math.round(v * 1000) / 1000;
  return String(r);
}

// Path points to 0.1 mm: finer than a surgeon places a suture, coarser than the field's width.
function fmtMm(v) {
  return Number.isFinite(v) ? v.toFixed(1) : '';
}

function deg(v) {
  return Number.isFinite(v) ? v.toFixed(0).replace('-', '−') : '?';
}
