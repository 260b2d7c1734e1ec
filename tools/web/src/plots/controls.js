// Small DOM helpers shared by the plot tools.
import { coordinateName } from './labels.js';
import { muscleLabel } from '../names.js';

export function h(tag, attrs = {}, ...children) {
  const el = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (v == null || v === false) continue;
    if (k === 'class') el.className = v;
    else if (k === 'text') el.textContent = v;
    else if (k.startsWith('on')) el.addEventListener(k.slice(2), v);
    else if (v === true) el.setAttribute(k, '');
    else el.setAttribute(k, v);
  }
  for (const c of children.flat()) if (c != null) el.append(c);
  return el;
}

export function field(labelText, control, hint) {
  return h('label', { class: 'plots-field' }, h('span', { class: 'plots-field-label', text: labelText }), control,
    hint ? h('span', { class: 'plots-hint', text: hint }) : null);
}

/** Fills a <select> keeping the chosen value when it still exists. options: [{value, text}] */
export function fillSelect(select, options, wanted) {
  const keep = wanted !== undefined ? wanted : select.value;
  select.replaceChildren(...options.map((o) => h('option', { value: o.value, text: o.text })));
  if (options.some((o) => o.value === keep)) select.value = keep;
  return select.value;
}

export function coordinateOptions(model) {
  return (model.coordinates || []).map((c) => ({
    value: c.name,
    text: `${coordinateName(c.name)}${c.locked ? ' (locked)' : ''}`,
  }));
}

export function coordinateOf(model, name) {
  return (model.coordinates || []).find((c) => c.name === name);
}

/**
 * A multiple <select> of muscle groups ("group:NAME", as the sweep API takes them) and muscles.
 * chosen: the values to select; kept where they still exist.
 */
export function fillMusclePicker(select, model, chosen) {
  const keep = new Set(chosen || Array.from(select.selectedOptions, (o) => o.value));
  const groups = h('optgroup', { label: 'Groups (by function)' },
    (model.groups || []).map((g) => h('option', { value: `group:${g.name}`,
      text: `${g.name.replace(/_/g, ' ')} (${g.muscles.length})` })));
  const muscles = h('optgroup', { label: 'Muscles' },
    (model.muscles || []).map((m) => h('option', { value: m.name, text: muscleText(m.name) })));
  select.replaceChildren(groups, muscles);
  for (const o of select.options) o.selected = keep.has(o.value);
}

/** "Soleus · soleus_r": the anatomical name, and the identifier the plans and the legend use. */
export function muscleText(name) {
  const label = muscleLabel(name);
  return label && label.toLowerCase() !== name.toLowerCase() ? `${label} · ${name}` : name;
}

export function selectedValues(select) {
  return Array.from(select.selectedOptions, (o) => o.value);
}

export function setSelected(select, values) {
  const want = new Set(values);
  for (const o of select.options) o.selected = want.has(o.value);
}

/** Calls fn at most once per `ms`, and once more after the last call (so the final state is sent). */
export function throttle(fn, ms) {
  let last = 0;
  let timer = null;
  let pending = null;
  const run = () => {
    last = performance.now();
    timer = null;
    const args = pending;
    pending = null;
    fn(...args);
  };
  const throttled = (...args) => {
    pending = args;
    const wait = ms - (performance.now() - last);
    if (wait <= 0 && !timer) run();
    else if (!timer) timer = setTimeout(run, Math.max(0, wait));
  };
  throttled.flush = () => {
    if (timer) {
      clearTimeout(timer);
      run();
    }
  };
  return throttled;
}

export function debounce(fn, ms) {
  let timer = null;
  return (...args) => {
    clearTimeout(timer);
    timer = setTimeout(() => fn(...args), ms);
  };
}

/** The other coordinates' pose for a sweep along x: display units, x itself left out. */
export function poseWithout(pose, x) {
  const out = {};
  for (const [k, v] of Object.entries(pose || {})) if (k !== x && Number.isFinite(v)) out[k] = v;
  return out;
}
