// A uPlot chart with labelled axes, a legend, and CSV and PNG export of exactly what is drawn.
import uPlot from 'uplot';
import 'uplot/dist/uPlot.min.css';
import './plots.css';

// Okabe–Ito first (distinguishable with the common colour-vision deficiencies), then darker extras.
export const PALETTE = ['#0072B2', '#D55E00', '#009E73', '#CC79A7', '#E69F00', '#56B4E9', '#000000',
  '#8C564B', '#7F7F7F', '#A6761D', '#17BECF', '#B8860B'];

export const HELD_DASH = [8, 5];

const FONT_FAMILY = 'system-ui, -apple-system, "Segoe UI", Roboto, "DejaVu Sans", sans-serif';
const AXIS_FONT = `12px ${FONT_FAMILY}`;
const LABEL_FONT = `600 13px ${FONT_FAMILY}`;

function formatNumber(v) {
  if (v == null || !Number.isFinite(v)) return '—';
  const a = Math.abs(v);
  if (a !== 0 && (a < 0.01 || a >= 1e5)) return v.toExponential(2);
  return a >= 100 ? v.toFixed(0) : a >= 10 ? v.toFixed(1) : v.toFixed(2);
}

/** Tick labels with the decimals their spacing needs: "20", "0", "-20", not "20.0", "0.00". */
function tickValues(u, vals) {
  const step = vals.length > 1 ? Math.abs(vals[1] - vals[0]) : 1;
  if (!(step > 0)) return vals.map((v) => formatNumber(v));
  const decimals = Math.max(0, Math.min(6, -Math.floor(Math.log10(step) + 1e-9)));
  return vals.map((v) => (v == null ? '' : (Math.abs(v) < step * 1e-9 ? 0 : v).toFixed(decimals)));
}

function csvField(text) {
  const s = String(text);
  return /[",\n]/.test(s) ? `"${s.replace(/"/g, '""')}"` : s;
}

function sameArray(a, b) {
  if (a === b) return true;
  if (!a || !b || a.length !== b.length) return false;
  for (let i = 0; i < a.length; i++) if (a[i] !== b[i]) return false;
  return true;
}

/**
 * Puts series sampled at different x (a held curve of another range, say) on one x axis.
 * Values missing at an x become null; uPlot's spanGaps joins the points either side.
 */
export function alignSeries(series) {
  if (series.length === 0) return { x: [], columns: [] };
  const first = series[0].x;
  if (series.every((s) => sameArray(s.x, first))) {
    return { x: first.slice(), columns: series.map((s) => s.values.slice()) };
  }
  const all = Array.from(new Set(series.flatMap((s) => s.x))).sort((a, b) => a - b);
  const index = new Map(all.map((v, i) => [v, i]));
  const columns = series.map((s) => {
    const col = new Array(all.length).fill(null);
    s.x.forEach((xv, i) => { col[index.get(xv)] = s.values[i]; });
    return col;
  });
  return { x: all, columns };
}

export function triggerDownload(filename, href) {
  const a = document.createElement('a');
  a.href = href;
  a.download = filename;
  document.body.appendChild(a);
  a.click();
  a.remove();
}

export class Chart {
  /**
   * container: the element the chart fills (its width); options.title is drawn above the plot and
   * into the PNG.
   */
  constructor(container, { title = '', height = 300, emptyText = 'Nothing plotted yet.' } = {}) {
    this.root = document.createElement('div');
    this.root.className = 'sinew-chart';
    this.titleEl = document.createElement('div');
    this.titleEl.className = 'sinew-chart-title';
    this.plotEl = document.createElement('div');
    this.plotEl.className = 'sinew-chart-plot';
    this.messageEl = document.createElement('div');
    this.messageEl.className = 'sinew-chart-message';
    this.root.append(this.titleEl, this.plotEl, this.messageEl);
    container.appendChild(this.root);
    this.height = height;
    this.title = title;
    this.titleEl.textContent = title;
    this.state = null;
    this.u = null;
    this.marker = null;
    this.showMessage(emptyText);
    this.resizeObserver = new ResizeObserver(() => this.fitWidth());
    this.resizeObserver.observe(this.root);
    // A dragged slider moves the marker of every tool's plot at every input event, and each redraw
    // takes the main thread from the 3D view: a plot scrolled out of view is redrawn only when it
    // comes back (tools/web/README.md, speed).
    this.visible = true;
    this.stale = false;
    this.redrawQueued = false;
    this.visibilityObserver = new IntersectionObserver((entries) => {
      this.visible = entries[entries.length - 1].isIntersecting;
      if (this.visible && this.stale) this.redrawSoon();
    });
    this.visibilityObserver.observe(this.root);
  }

  /** Redraws at most once per animation frame, and not while out of view. */
  redrawSoon() {
    if (!this.u) return;
    if (!this.visible) {
      this.stale = true;
      return;
    }
    this.stale = false;
    if (this.redrawQueued) return;
    this.redrawQueued = true;
    requestAnimationFrame(() => {
      this.redrawQueued = false;
      this.u?.redraw(false, false);
    });
  }

  width() {
    return Math.max(320, Math.floor(this.root.clientWidth || 600));
  }

  fitWidth() {
    if (this.u) {
      const w = this.width();
      if (Math.abs(w - this.u.width) > 1) this.u.setSize({ width: w, height: this.height });
    }
  }

  showMessage(text, isError = false) {
    this.messageEl.textContent = text || '';
    this.messageEl.hidden = !text;
    this.messageEl.classList.toggle('error', !!isError);
  }

  setTitle(title) {
    this.title = title;
    this.titleEl.textContent = title;
  }

  /**
   * series: [{name, x: [...], values: [...], key (colour key, default name), dash, width}]
   * xLabel, yLabel: axis labels with units.
   */
  set({ title, xLabel, yLabel, series }) {
    if (title !== undefined) this.setTitle(title);
    const { x, columns } = alignSeries(series);
    const colours = new Map();
    const colourOf = (key) => {
      if (!colours.has(key)) colours.set(key, PALETTE[colours.size % PALETTE.length]);
      return colours.get(key);
    };
    const styled = series.map((s) => ({
      name: s.name,
      colour: s.colour || colourOf(s.key || s.name),
      dash: s.dash || null,
      width: s.width || 2,
    }));
    this.state = { xLabel, yLabel, x, columns, styled };
    this.render();
    this.showMessage(series.length ? '' : 'No curve: choose at least one muscle.');
  }

  render() {
    if (this.u) {
      this.u.destroy();
      this.u = null;
    }
    this.u = new uPlot(this.options(1, this.width(), true), this.alignedData(), this.plotEl);
  }

  alignedData() {
    return [this.state.x, ...this.state.columns];
  }

  /** A vertical line at x (the pose the sliders show), or null for none. */
  setMarker(x) {
    const value = Number.isFinite(x) ? x : null;
    if (value === this.marker) return;
    this.marker = value;
    this.redrawSoon();
  }

  /**
   * uPlot options at k times the size (fonts, lines, gaps): k = 1 on screen; the PNG export draws
   * at k = 2 so that a printed figure stays sharp.
   */
  options(k, width, interactive) {
    const { xLabel, yLabel, styled } = this.state;
    const font = (f) => f.replace(/(\d+)px/, (m, px) => `${Math.round(Number(px) * k)}px`);
    const axis = (label, extra) => ({
      label,
      labelFont: font(LABEL_FONT),
      labelSize: 22 * k,
      labelGap: 2 * k,
      font: font(AXIS_FONT),
      stroke: '#1d1d1f',
      gap: 5 * k,
      grid: { stroke: '#e3e6ea', width: k },
      ticks: { stroke: '#b8bec6', width: k, size: 8 * k },
      values: tickValues,
      ...extra,
    });
    const chart = this;
    return {
      width: width * k,
      height: this.height * k,
      pxAlign: false,
      // The sweep's ends carry float noise (-29.999999999999996 for -30 deg); rounded, the end ticks show.
      scales: { x: { time: false, range: (u, min, max) => [Math.round(min * 1e6) / 1e6, Math.round(max * 1e6) / 1e6] } },
      axes: [axis(xLabel, { size: 44 * k, space: 50 * k }), axis(yLabel, { size: 64 * k, space: 30 * k })],
      series: [
        { label: xLabel.replace(/\s*\(.*$/, ''), value: (u, v) => formatNumber(v) },
        ...styled.map((s) => ({
          label: s.name,
          stroke: s.colour,
          width: s.width * k,
          dash: s.dash ? s.dash.map((d) => d * k) : undefined,
          spanGaps: true,
          points: { show: false },
          value: (u, v) => formatNumber(v),
        })),
      ],
      legend: {
        show: interactive,
        live: true,
        markers: { width: 2, dash: (u, i) => (u.series[i].dash ? 'dashed' : 'solid') },
      },
      cursor: interactive ? { drag: { x: true, y: false, setScale: true } } : { show: false },
      hooks: {
        draw: [(u) => {
          if (chart.marker == null) return;
          const [lo, hi] = [u.scales.x.min, u.scales.x.max];
          if (!(chart.marker >= lo && chart.marker <= hi)) return;
          const px = u.ctx.canvas.width / u.width; // device pixels per CSS pixel
          const xPos = u.valToPos(chart.marker, 'x', true);
          const { ctx } = u;
          ctx.save();
          ctx.strokeStyle = '#b00020';
          ctx.lineWidth = 1.25 * k * px;
          ctx.setLineDash([4 * k * px, 3 * k * px]);
          ctx.beginPath();
          ctx.moveTo(xPos, u.bbox.top);
          ctx.lineTo(xPos, u.bbox.top + u.bbox.height);
          ctx.stroke();
          ctx.setLineDash([]);
          ctx.fillStyle = '#b00020';
          ctx.font = font(`11px ${FONT_FAMILY}`).replace(/(\d+)px/, (m, p) => `${Math.round(Number(p) * px)}px`);
          ctx.textAlign = xPos > u.bbox.left + u.bbox.width * 0.8 ? 'right' : 'left';
          ctx.textBaseline = 'top';
          ctx.fillText(` pose: ${chart.marker.toFixed(1)} `, xPos, u.bbox.top + 2 * k * px);
          ctx.restore();
        }],
      },
    };
  }

  /** What is plotted, in display units: {x, series: [{name, values}], xLabel, yLabel}. */
  data() {
    if (!this.state) return null;
    const { x, columns, styled, xLabel, yLabel } = this.state;
    return {
      x: x.slice(),
      series: styled.map((s, i) => ({ name: s.name, values: columns[i].slice() })),
      xLabel,
      yLabel,
    };
  }

  csv() {
    if (!this.state) return '';
    const { x, columns, styled, xLabel, yLabel } = this.state;
    const unit = /\(([^;)]*)/.exec(yLabel);
    const header = [xLabel, ...styled.map((s) => `${s.name}${unit ? ` (${unit[1]})` : ''}`)];
    const lines = [`# ${this.title ? `${this.title}: ` : ''}${yLabel}`, header.map(csvField).join(',')];
    for (let i = 0; i < x.length; i++) {
      lines.push([x[i], ...columns.map((c) => (c[i] == null ? '' : c[i]))].join(','));
    }
    return `${lines.join('\n')}\n`;
  }

  /**
   * The chart as a PNG data URL: title, the plot with its axes and their labels, and a legend, drawn
   * again off screen at twice the size so that a printed figure stays sharp.
   */
  async pngDataURL() {
    if (!this.u || !this.state) return null;
    const base = this.u.width;
    const k = Math.max(1, 2 / (window.devicePixelRatio || 1));
    const host = document.createElement('div');
    host.style.cssText = 'position:absolute;left:-100000px;top:0;';
    document.body.appendChild(host);
    const opts = this.options(k, base, false);
    // uPlot sizes and draws its canvas after the constructor returns: wait for the first draw.
    let drawn;
    const ready = new Promise((resolve) => { drawn = resolve; });
    opts.hooks.draw.push(() => drawn());
    const off = new uPlot(opts, this.alignedData(), host);
    try {
      await Promise.race([ready, new Promise((resolve) => setTimeout(resolve, 2000))]);
      return this.compose(off.ctx.canvas, off.ctx.canvas.width / base);
    } finally {
      off.destroy();
      host.remove();
    }
  }

  /** src: the drawn plot; ratio: its pixels per CSS pixel of the chart on screen. */
  compose(src, ratio) {
    const pad = 12 * ratio;
    const titleHeight = this.title ? 28 * ratio : 0;
    const rowHeight = 20 * ratio;
    const ctx0 = document.createElement('canvas').getContext('2d');
    ctx0.font = `${13 * ratio}px ${FONT_FAMILY}`;
    const sample = 28 * ratio;
    const items = this.state.styled.map((s) => ({ ...s, w: sample + 8 * ratio + ctx0.measureText(s.name).width + 18 * ratio }));
    const rows = [];
    let row = [];
    let rowWidth = 0;
    for (const it of items) {
      if (row.length && rowWidth + it.w > src.width - 2 * pad) {
        rows.push(row);
        row = [];
        rowWidth = 0;
      }
      row.push(it);
      rowWidth += it.w;
    }
    if (row.length) rows.push(row);
    const canvas = document.createElement('canvas');
    canvas.width = src.width + 2 * pad;
    canvas.height = pad + titleHeight + src.height + rows.length * rowHeight + pad;
    const ctx = canvas.getContext('2d');
    ctx.fillStyle = '#ffffff';
    ctx.fillRect(0, 0, canvas.width, canvas.height);
    if (this.title) {
      ctx.fillStyle = '#1d1d1f';
      let size = 15;
      ctx.font = `600 ${size * ratio}px ${FONT_FAMILY}`;
      // A long title shrinks to the image's width rather than run off it.
      while (size > 9 && ctx.measureText(this.title).width > canvas.width - 2 * pad) {
        size -= 1;
        ctx.font = `600 ${size * ratio}px ${FONT_FAMILY}`;
      }
      ctx.textAlign = 'center';
      ctx.textBaseline = 'middle';
      ctx.fillText(this.title, canvas.width / 2, pad + titleHeight / 2);
    }
    ctx.drawImage(src, pad, pad + titleHeight);
    ctx.font = `${13 * ratio}px ${FONT_FAMILY}`;
    ctx.textAlign = 'left';
    ctx.textBaseline = 'middle';
    rows.forEach((r, ri) => {
      let xPos = pad;
      const y = pad + titleHeight + src.height + ri * rowHeight + rowHeight / 2;
      for (const it of r) {
        ctx.strokeStyle = it.colour;
        ctx.lineWidth = it.width * ratio;
        ctx.setLineDash(it.dash ? it.dash.map((d) => d * ratio) : []);
        ctx.beginPath();
        ctx.moveTo(xPos, y);
        ctx.lineTo(xPos + sample, y);
        ctx.stroke();
        ctx.setLineDash([]);
        ctx.fillStyle = '#1d1d1f';
        ctx.fillText(it.name, xPos + sample + 8 * ratio, y);
        xPos += it.w;
      }
    });
    return canvas.toDataURL('image/png');
  }

  downloadCSV(filename) {
    const blob = new Blob([this.csv()], { type: 'text/csv' });
    const url = URL.createObjectURL(blob);
    triggerDownload(filename, url);
    setTimeout(() => URL.revokeObjectURL(url), 10000);
  }

  async downloadPNG(filename) {
    const url = await this.pngDataURL();
    if (url) triggerDownload(filename, url);
  }
}

/**
 * Makes a plot's data readable by the end-to-end tests (window.sinewDebug.plot(id), CONTRACT.md),
 * through the shell's registry when it has one.
 */
export function registerPlot(app, id, getter) {
  if (app && typeof app.registerPlot === 'function') {
    app.registerPlot(id, getter);
    return;
  }
  const debug = (window.sinewDebug = window.sinewDebug || {});
  debug.plots = debug.plots || {};
  debug.plots[id] = getter;
  if (typeof debug.plot !== 'function') {
    debug.plot = (name) => (debug.plots[name] ? debug.plots[name]() : null);
  }
}

/** Safe file name from a plot's subject. */
export function fileStem(text) {
  return String(text).toLowerCase().replace(/[^a-z0-9]+/g, '-').replace(/^-+|-+$/g, '') || 'plot';
}
