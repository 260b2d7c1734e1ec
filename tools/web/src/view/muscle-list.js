// The muscles grouped by function. A muscle in several groups is listed once, under its first group
// (its primary action); the other groups are named on the item.

import { muscleLabel, groupLabel } from '../names.js';

export function primaryGroups(model) {
  const primary = new Map(); // muscle -> group
  for (const g of model.groups ?? []) for (const m of g.muscles) if (!primary.has(m)) primary.set(m, g.name);
  const groups = (model.groups ?? []).map((g) => ({ name: g.name, muscles: g.muscles.filter((m) => primary.get(m) === g.name) }));
  const rest = model.muscles.map((m) => m.name).filter((m) => !primary.has(m));
  if (rest.length) groups.push({ name: 'other', muscles: rest });
  return groups.filter((g) => g.muscles.length);
}

export function mountMuscleList(el, app, { colorOf } = {}) {
  el.innerHTML = `<div class="list-filter"><input type="search" id="muscle-filter" placeholder="Filter muscles or groups (also in 3D)" aria-label="Filter muscles"></div><div id="muscle-list" role="listbox" aria-label="Muscles"></div>`;
  const list = el.querySelector('#muscle-list');
  const filter = el.querySelector('#muscle-filter');
  const items = new Map();
  let signature = '';

  function build(model) {
    const sig = JSON.stringify([model.groups, model.muscles.map((m) => m.name)]);
    if (sig === signature) return;
    signature = sig;
    list.innerHTML = '';
    items.clear();
    const all = new Map();
    for (const g of model.groups ?? []) for (const m of g.muscles) all.set(m, [...(all.get(m) ?? []), g.name]);
    for (const g of primaryGroups(model)) {
      const section = document.createElement('div');
      section.className = 'muscle-group';
      const head = document.createElement('div');
      head.className = 'group-head';
      head.dataset.group = g.name;
      head.textContent = groupLabel(g.name);
      head.title = `${g.name}: ${g.muscles.length} muscle${g.muscles.length === 1 ? '' : 's'} listed here`;
      section.appendChild(head);
      for (const name of g.muscles) {
        const item = document.createElement('div');
        item.className = 'muscle-item';
        item.dataset.muscle = name;
        item.dataset.groups = (all.get(name) ?? [g.name]).map(groupLabel).join(' ').toLowerCase();
        item.setAttribute('role', 'option');
        item.tabIndex = 0;
        const also = (all.get(name) ?? []).filter((x) => x !== g.name).map(groupLabel);
        item.title = `${name}${also.length ? `; also in: ${also.join(', ')}` : ''}`;
        item.innerHTML = `<span class="swatch" title="Colour in the 3D view"></span><span class="muscle-name">${muscleLabel(name)}</span><span class="muscle-id">${name}</span><span class="muscle-force" title="Tendon force at the current pose"></span>`;
        item.addEventListener('click', () => app.selectMuscle(app.selectedMuscle === name ? null : name));
        item.addEventListener('keydown', (e) => { if (e.key === 'Enter' || e.key === ' ') { e.preventDefault(); item.click(); } });
        section.appendChild(item);
        items.set(name, item);
      }
      list.appendChild(section);
    }
    markSelected();
    applyFilter();
  }

  function markSelected() {
    for (const [name, item] of items) {
      const on = name === app.selectedMuscle;
      item.classList.toggle('selected', on);
      item.setAttribute('aria-selected', on ? 'true' : 'false');
    }
    // scroll the list only, never the panel around it (scrollIntoView would move both)
    const sel = items.get(app.selectedMuscle);
    if (sel && !sel.hidden) {
      const box = list.getBoundingClientRect();
      const r = sel.getBoundingClientRect();
      const head = 26; // the sticky group heading
      if (r.top - box.top < head) list.scrollTop += r.top - box.top - head;
      else if (r.bottom > box.bottom) list.scrollTop += r.bottom - box.bottom;
    }
  }

  // The filter also thins the 3D view: a person looking for the hamstrings sees only them.
  function applyFilter() {
    const q = filter.value.trim().toLowerCase();
    const shown = new Set();
    for (const section of list.children) {
      let visible = 0;
      for (const item of section.querySelectorAll('.muscle-item')) {
        const show = !q || item.textContent.toLowerCase().includes(q) || item.dataset.groups.includes(q);
        item.hidden = !show;
        if (show) {
          visible += 1;
          shown.add(item.dataset.muscle);
        }
      }
      section.hidden = visible === 0;
    }
    app.shownMuscles = q ? shown : null;
    app.emit('muscles-shown', app.shownMuscles);
  }
  filter.addEventListener('input', applyFilter);

  app.on('model-changed', build);
  app.on('muscle-selected', markSelected);
  // Forces are read, not watched: four updates a second leave the frame budget to the 3D view.
  let forceTimer = null;
  app.on('geometry', () => {
    if (forceTimer) return;
    forceTimer = setTimeout(() => {
      forceTimer = null;
      const g = app.geometry;
      for (const [name, item] of items) {
        const m = g?.muscles?.[name];
        const text = m ? `${m.tendon_force.toFixed(0)} N` : '';
        const cell = item.querySelector('.muscle-force');
        if (cell.textContent !== text) cell.textContent = text;
        if (colorOf) item.querySelector('.swatch').style.background = colorOf(name);
      }
    }, 250);
  });
  if (app.model) build(app.model);
}
