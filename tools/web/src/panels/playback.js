// Motion playback: a .mot/.sto/.csv listed by the model (GET /api/motion) or uploaded (POST /api/motion),
// played against the wall clock with a timeline. Poses between frames are interpolated linearly; the
// view's pose stream drops the poses it cannot draw in time, so playback never lags behind the clock.

export function mountPlayback(el, app) {
  el.innerHTML = `
    <div class="playback-bar">
      <label class="field-inline">Motion
        <select id="motion-file" aria-label="Motion file"><option value="">— choose a motion —</option></select>
      </label>
      <label class="file-button" title="Open a .mot, .sto or .csv file (OpenSim, or a sinew simulate states.sto)">Open file…
        <input type="file" id="motion-upload" accept=".mot,.sto,.csv" hidden>
      </label>
      <button type="button" id="motion-play" disabled aria-label="Play">▶ Play</button>
      <span class="motion-readout">t = – s</span>
      <label class="field-inline">Speed
        <select id="motion-speed"><option value="0.25">0.25×</option><option value="0.5">0.5×</option><option value="1" selected>1×</option><option value="2">2×</option></select>
      </label>
    </div>
    <div class="timeline">
      <span class="timeline-label">Time</span>
      <input type="range" id="motion-time" min="0" max="1" step="0.001" value="0" disabled aria-label="Time (s)">
      <label class="field-inline"><input type="checkbox" id="motion-loop" checked> Loop</label>
    </div>
    <div class="motion-info"></div>`;

  const fileSelect = el.querySelector('#motion-file');
  const upload = el.querySelector('#motion-upload');
  const play = el.querySelector('#motion-play');
  const slider = el.querySelector('#motion-time');
  const readout = el.querySelector('.motion-readout');
  const info = el.querySelector('.motion-info');
  const speed = el.querySelector('#motion-speed');
  const loop = el.querySelector('#motion-loop');

  let motion = null; // {name, time, coordinates}
  let playing = false;
  let t = 0;
  let last = 0;

  function listMotions(model) {
    const keep = fileSelect.value;
    fileSelect.innerHTML = '<option value="">— choose a motion —</option>';
    for (const m of model.motions ?? []) {
      const o = document.createElement('option');
      o.value = m;
      o.textContent = m;
      fileSelect.appendChild(o);
    }
    if (motion?.uploaded) {
      const o = document.createElement('option');
      o.value = `upload:${motion.name}`;
      o.textContent = `${motion.name} (opened)`;
      fileSelect.appendChild(o);
    }
    if ([...fileSelect.options].some((o) => o.value === keep)) fileSelect.value = keep;
  }

  function load(data, name, uploaded) {
    const names = Object.keys(data.coordinates ?? {}).filter((c) => app.coordinate(c));
    if (!data.time?.length || !names.length) throw new Error(`${name}: no frames of this model's coordinates`);
    motion = { name, uploaded, time: data.time, coordinates: data.coordinates, names };
    stop();
    slider.min = data.time[0];
    slider.max = data.time[data.time.length - 1];
    slider.value = data.time[0];
    slider.disabled = false;
    play.disabled = false;
    t = data.time[0];
    const duration = data.time[data.time.length - 1] - data.time[0];
    const clamped = (data.out_of_range ?? []).filter((c) => names.includes(c));
    info.textContent = `${name}: ${data.time.length} frames, ${duration.toFixed(2)} s; drives ${names.join(', ')}`
      + (clamped.length ? `. Held at their range: ${clamped.join(', ')}` : '')
      + (data.ignored?.length ? `. Not in this model: ${data.ignored.length} column${data.ignored.length === 1 ? '' : 's'}` : '');
    info.title = data.ignored?.length ? `Ignored: ${data.ignored.join(', ')}` : '';
    info.classList.remove('error');
    listMotions(app.model);
    fileSelect.value = uploaded ? `upload:${name}` : name;
    show(t);
  }

  function fail(err) {
    info.textContent = err.message;
    info.classList.add('error');
  }

  fileSelect.addEventListener('change', async () => {
    const v = fileSelect.value;
    if (!v || v.startsWith('upload:')) return;
    try {
      load(await app.api.get(`/api/motion?file=${encodeURIComponent(v)}`), v, false);
    } catch (err) {
      fail(err);
    }
  });

  upload.addEventListener('change', async () => {
    const file = upload.files?.[0];
    if (!file) return;
    try {
      const text = await file.text();
      load(await app.api.post('/api/motion', { text, name: file.name }), file.name, true);
    } catch (err) {
      fail(err);
    } finally {
      upload.value = '';
    }
  });

  function poseAt(time) {
    const ts = motion.time;
    let i = 0;
    let lo = 0;
    let hi = ts.length - 1;
    if (time <= ts[0]) hi = 0;
    else if (time >= ts[hi]) lo = hi;
    else {
      while (hi - lo > 1) {
        const mid = (lo + hi) >> 1;
        if (ts[mid] <= time) lo = mid;
        else hi = mid;
      }
    }
    i = lo;
    const j = hi;
    const w = j > i ? (time - ts[i]) / (ts[j] - ts[i]) : 0;
    const pose = {};
    for (const c of motion.names) {
      const v = motion.coordinates[c];
      pose[c] = v[i] + w * (v[j] - v[i]);
    }
    return pose;
  }

  function show(time) {
    if (!motion) return;
    const end = motion.time[motion.time.length - 1];
    readout.textContent = `t = ${time.toFixed(3)} s / ${end.toFixed(3)} s`;
    if (document.activeElement !== slider || !playing) slider.value = time;
    app.setPoses(poseAt(time), { source: 'playback' });
  }

  function tick(now) {
    if (!playing) return;
    const dt = (now - last) / 1000;
    last = now;
    const t0 = motion.time[0];
    const t1 = motion.time[motion.time.length - 1];
    t += dt * Number(speed.value);
    if (t > t1) {
      if (loop.checked && t1 > t0) t = t0 + ((t - t0) % (t1 - t0));
      else {
        t = t1;
        show(t);
        stop();
        return;
      }
    }
    show(t);
    requestAnimationFrame(tick);
  }

  function start() {
    if (!motion) return;
    if (t >= motion.time[motion.time.length - 1]) t = motion.time[0];
    playing = true;
    play.textContent = '❚❚ Pause';
    play.setAttribute('aria-label', 'Pause');
    el.dataset.playing = 'true';
    last = performance.now();
    requestAnimationFrame(tick);
  }
  function stop() {
    playing = false;
    play.textContent = '▶ Play';
    play.setAttribute('aria-label', 'Play');
    el.dataset.playing = 'false';
  }

  play.addEventListener('click', () => (playing ? stop() : start()));
  slider.addEventListener('input', () => {
    t = Number(slider.value);
    show(t);
  });

  app.on('model-changed', listMotions);
  if (app.model) listMotions(app.model);
}
