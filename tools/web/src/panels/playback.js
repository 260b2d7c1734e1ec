// Motion playback: a .mot/.sto/.csv listed by the model (GET /api/motion) or uploaded (POST /api/motion),
// played against the wall clock with a timeline. Poses between frames are interpolated linearly; the
// view's pose stream drops the poses it cannot draw in time, so playback never lags behind the clock.
// Beside the motion, a .trc of experimental markers (GET /api/markers, or POST an opened file): the view
// draws them at the timeline's time (event 'trial-markers' with the file's data, 'motion-time' with t).

import { frameBracket } from '../timeline.js';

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
      <label class="field-inline" title="Experimental markers (.trc) drawn at the motion's time">Markers
        <select id="trc-file" aria-label="Marker file"><option value="">— none —</option></select>
      </label>
      <label class="file-button" title="Open a .trc marker file (OpenSim/Vicon layout)">Open .trc…
        <input type="file" id="trc-upload" accept=".trc" hidden>
      </label>
      <label class="field-inline">Speed
        <select id="motion-speed"><option value="0.25">0.25×</option><option value="0.5">0.5×</option><option value="1" selected>1×</option><option value="2">2×</option></select>
      </label>
    </div>
    <div class="timeline">
      <span class="timeline-label">Time</span>
      <input type="range" id="motion-time" min="0" max="1" step="0.001" value="0" disabled aria-label="Time (s)">
      <label class="field-inline"><input type="checkbox" id="motion-loop" checked> Loop</label>
    </div>
    <div class="motion-info"></div>
    <div class="trc-info"></div>`;

  const fileSelect = el.querySelector('#motion-file');
  const upload = el.querySelector('#motion-upload');
  const play = el.querySelector('#motion-play');
  const slider = el.querySelector('#motion-time');
  const readout = el.querySelector('.motion-readout');
  const info = el.querySelector('.motion-info');
  const speed = el.querySelector('#motion-speed');
  const loop = el.querySelector('#motion-loop');
  const trcSelect = el.querySelector('#trc-file');
  const trcUpload = el.querySelector('#trc-upload');
  const trcInfo = el.querySelector('.trc-info');
  let trial = null; // {name, uploaded, ...GET /api/markers}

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
    listTrials(model);
  }

  function listTrials(model) {
    const keep = trcSelect.value;
    trcSelect.innerHTML = '<option value="">— none —</option>';
    const names = [...(model.marker_files ?? [])];
    for (const name of names) trcSelect.appendChild(new Option(name, name));
    if (trial?.uploaded) trcSelect.appendChild(new Option(`${trial.name} (opened)`, `upload:${trial.name}`));
    if ([...trcSelect.options].some((o) => o.value === keep)) trcSelect.value = keep;
  }

  function loadTrial(data, name, uploaded) {
    if (!data.time?.length) throw new Error(`${name}: no frames`);
    trial = { ...data, name, uploaded };
    const t0 = data.time[0];
    const t1 = data.time[data.time.length - 1];
    trcInfo.textContent = `${name}: ${data.names.length} markers (${data.in_model.length} of them the model's), `
      + `${data.time.length} frames, ${t0.toFixed(2)}–${t1.toFixed(2)} s`
      + (data.never_seen?.length ? `. Never seen: ${data.never_seen.join(', ')}` : '')
      + (motion ? '' : '. Choose a motion to play them with it');
    trcInfo.title = data.not_in_model?.length ? `Not in the model: ${data.not_in_model.join(', ')}` : '';
    trcInfo.classList.remove('error');
    listTrials(app.model);
    trcSelect.value = uploaded ? `upload:${name}` : name;
    app.emit('trial-markers', trial);
    // Drawn at the motion's time when one is loaded; else at the file's first frame.
    app.emit('motion-time', motion ? t : t0);
  }

  function failTrial(err) {
    trcInfo.textContent = err.message;
    trcInfo.classList.add('error');
  }

  trcSelect.addEventListener('change', async () => {
    const v = trcSelect.value;
    if (v.startsWith('upload:')) return;
    if (!v) {
      trial = null;
      trcInfo.textContent = '';
      app.emit('trial-markers', null);
      return;
    }
    try {
      loadTrial(await app.api.get(`/api/markers?file=${encodeURIComponent(v)}`), v, false);
    } catch (err) {
      failTrial(err);
    }
  });

  trcUpload.addEventListener('change', async () => {
    const file = trcUpload.files?.[0];
    if (!file) return;
    try {
      loadTrial(await app.api.post('/api/markers', { text: await file.text(), name: file.name }), file.name, true);
    } catch (err) {
      failTrial(err);
    } finally {
      trcUpload.value = '';
    }
  });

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
    const { lo: i, hi: j, w } = frameBracket(motion.time, time);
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
    app.emit('motion-time', time);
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
