// End-to-end tests of Sinew's browser front end (issue 8): `sinew serve` on a free port, the page in
// Debian's headless chromium driven by playwright-core, real mouse and keyboard input, and the plotted
// data read back through window.sinewDebug (tools/web/CONTRACT.md). Screenshots go to SINEW_ARTIFACTS.
//
// Environment (ctest sets it; see CMakeLists.txt): SINEW_BIN (the sinew binary), SINEW_MODEL,
// SINEW_WEB_ROOT (tools/web/dist), SINEW_GEOMETRY (used when the folder exists), SINEW_ARTIFACTS,
// SINEW_CHROMIUM (default /usr/bin/chromium).
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { spawn } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';

import { CHROMIUM_FLAGS, bin, chromiumPath, freePort, geometry, here, modelFile, root, sleep, waitForServer,
  webRoot } from './harness.mjs';

const artifacts = process.env.SINEW_ARTIFACTS || path.join(root, 'build/test-artifacts');

// The motion the playback test plays (legacy OpenSim header, degrees): the knee flexes to -90 deg and
// comes back to -30 over 2 s.
const MOTION = { time: [0, 0.5, 1, 1.5, 2], knee: [0, -45, -90, -60, -30] };
const MOTION_FILE = 'e2e-knee-flexion.mot';

// What is missing is named, with the command that installs it: a CI without chromium or the npm
// packages fails here instead of passing by running nothing.
function missingPrerequisites() {
  const problems = [];
  if (!fs.existsSync(chromiumPath)) problems.push(`${chromiumPath} not found (Debian package chromium)`);
  if (!fs.existsSync(path.join(here, 'node_modules/playwright-core/package.json'))) {
    problems.push(`${path.join(here, 'node_modules/playwright-core')} not found (npm ci in tests/e2e)`);
  }
  if (!fs.existsSync(path.join(webRoot, 'index.html'))) problems.push(`${webRoot}/index.html not found (npm run build in tools/web)`);
  if (!fs.existsSync(bin)) problems.push(`${bin} not found (build the sinew target)`);
  if (!fs.existsSync(modelFile)) problems.push(`${modelFile} not found`);
  return problems;
}

const problems = missingPrerequisites();
if (problems.length) {
  test('prerequisites of the browser tests', () => {
    assert.fail(`cannot run the browser tests: ${problems.join('; ')}. Run tools/setup-web.`);
  });
} else {
  defineTests();
}

/** Largest distance (m) between two drawn paths, point by point; Infinity when their counts differ. */
function pathChange(a, b) {
  if (!a || !b || a.length !== b.length) return Infinity;
  let worst = 0;
  a.forEach((p, i) => { worst = Math.max(worst, Math.hypot(p[0] - b[i][0], p[1] - b[i][1], p[2] - b[i][2])); });
  return worst;
}

function seriesNamed(plot, pattern) {
  const s = plot && plot.series.find((ss) => (typeof pattern === 'string' ? ss.name === pattern : pattern.test(ss.name)));
  return s ? s.values : null;
}

function maxAbsDifference(a, b) {
  let worst = 0;
  for (let i = 0; i < Math.min(a.length, b.length); i++) {
    if (a[i] != null && b[i] != null) worst = Math.max(worst, Math.abs(a[i] - b[i]));
  }
  return worst;
}

/** Value of a curve at x (linear interpolation on the plot's x). */
function valueAt(plot, values, x) {
  const xs = plot.x;
  for (let i = 0; i + 1 < xs.length; i++) {
    if ((xs[i] - x) * (xs[i + 1] - x) <= 0 && values[i] != null && values[i + 1] != null) {
      const t = xs[i + 1] === xs[i] ? 0 : (x - xs[i]) / (xs[i + 1] - xs[i]);
      return values[i] + t * (values[i + 1] - values[i]);
    }
  }
  return null;
}

/** Polls check() (async, returns a truthy value when done) until it holds; returns that value. */
async function waitUntil(check, what, timeoutMs = 20000) {
  const t0 = Date.now();
  let last;
  while (Date.now() - t0 < timeoutMs) {
    last = await check();
    if (last) return last;
    await sleep(100);
  }
  throw new Error(`timed out after ${timeoutMs} ms waiting for ${what}`);
}

function motionText() {
  const rows = MOTION.time.map((t, i) => `${t.toFixed(4)}\t${MOTION.knee[i].toFixed(4)}`);
  return [MOTION_FILE.replace('.mot', ''), 'version=1', `nRows=${rows.length}`, 'nColumns=2', 'inDegrees=yes',
    'endheader', 'time\tknee_angle_r', ...rows, ''].join('\n');
}
/** The file's knee angle at time t (linear between rows, as a player should interpolate). */
function motionKneeAt(t) {
  const { time, knee } = MOTION;
  if (t <= time[0]) return knee[0];
  for (let i = 1; i < time.length; i++) {
    if (t <= time[i]) return knee[i - 1] + ((t - time[i - 1]) / (time[i] - time[i - 1])) * (knee[i] - knee[i - 1]);
  }
  return knee[knee.length - 1];
}

/** '#rrggbb' → [r, g, b] in 0..255. */
function rgb(hex) {
  const n = parseInt(hex.slice(1), 16);
  return [(n >> 16) & 255, (n >> 8) & 255, n & 255];
}

function defineTests() {
  let server;
  let serverLog = '';
  let base;
  let context;
  let profile;
  let motionDir;
  const haveGeometry = fs.existsSync(geometry);

  before(async () => {
    fs.mkdirSync(artifacts, { recursive: true });
    motionDir = fs.mkdtempSync(path.join(os.tmpdir(), 'sinew-e2e-motion-'));
    fs.writeFileSync(path.join(motionDir, MOTION_FILE), motionText());
    const port = await freePort();
    base = `http://127.0.0.1:${port}`;
    const args = ['serve', modelFile, '--port', String(port), '--web-root', webRoot,
      '--motion', path.join(motionDir, MOTION_FILE)];
    if (haveGeometry) args.push('--geometry', geometry);
    server = spawn(bin, args, { stdio: ['ignore', 'pipe', 'pipe'] });
    const keep = (d) => { serverLog += d.toString(); };
    server.stdout.on('data', keep);
    server.stderr.on('data', keep);
    await waitForServer(base, server, () => serverLog);

    const { chromium } = await import('playwright-core');
    profile = fs.mkdtempSync(path.join(os.tmpdir(), 'sinew-e2e-chromium-'));
    context = await chromium.launchPersistentContext(profile, {
      executablePath: chromiumPath,
      headless: true,
      args: CHROMIUM_FLAGS,
      viewport: { width: 1600, height: 1000 },
      acceptDownloads: true,
    });
  });

  after(async () => {
    if (context) await context.close().catch(() => {});
    if (server && server.exitCode === null) {
      server.kill('SIGTERM');
      await Promise.race([new Promise((r) => server.once('exit', r)), sleep(5000)]);
      if (server.exitCode === null) server.kill('SIGKILL');
    }
    fs.writeFileSync(path.join(artifacts, 'e2e-serve.log'), serverLog);
    if (profile) fs.rmSync(profile, { recursive: true, force: true });
    if (motionDir) fs.rmSync(motionDir, { recursive: true, force: true });
  });

  /** GET /api/model of the page's own session, asked by the page's api client (session header). */
  const serverModel = (page) => page.evaluate(() => window.sinewDebug.api.get('/api/model'));
  const serverMuscle = async (page, name) => (await serverModel(page)).muscles.find((m) => m.name === name);
  /** What the page's app knows of a muscle (app.model, reloaded after every edit). */
  const appMuscle = (page, name) => page.evaluate((n) => window.sinewDebug.app.muscle(n), name);
  /** Drawn points of a muscle with, for each, the index of the path point it is (-1: wrap tangent). */
  const drawnPath = (page, name) => page.evaluate((n) => ({
    points: window.sinewDebug.pathPoints(n),
    indices: window.sinewDebug.app.geometry?.muscles?.[n]?.point_indices ?? [],
  }), name);
  const editorIdle = (page) => page.waitForFunction(() => document.querySelector('#muscle-editor').dataset.state === 'idle');

  /** A fresh page (its own server session), loaded and ready. */
  async function openPage() {
    const page = await context.newPage();
    const errors = [];
    page.on('pageerror', (e) => errors.push(String(e)));
    page.errors = errors;
    await page.goto(`${base}/`);
    await page.waitForFunction(() => window.sinewDebug && window.sinewDebug.ready === true, null, { timeout: 60000 });
    return page;
  }

  const plot = (page, id) => page.evaluate((name) => window.sinewDebug.plot(name), id);

  /** Waits until plot(id) satisfies check (a function of the plot data, run here). */
  async function waitForPlot(page, id, check, what, timeoutMs = 20000) {
    const t0 = Date.now();
    let last = null;
    while (Date.now() - t0 < timeoutMs) {
      last = await plot(page, id);
      if (last && check(last)) return last;
      await sleep(100);
    }
    throw new Error(`plot '${id}' never showed ${what}; last: ${JSON.stringify(last)?.slice(0, 400)}`);
  }

  async function shot(page, name, selector) {
    const file = path.join(artifacts, `${name}.png`);
    if (selector) {
      // The tools column scrolls inside a 100vh layout: a tool taller than the window is only painted
      // where it shows, so the window grows to hold it for the picture.
      const el = page.locator(selector);
      const size = page.viewportSize();
      const { height } = await el.boundingBox();
      if (height + 120 > size.height) await page.setViewportSize({ width: size.width, height: Math.ceil(height + 160) });
      await el.scrollIntoViewIfNeeded();
      await sleep(300);
      await el.screenshot({ path: file });
      await page.setViewportSize(size);
    } else {
      await page.screenshot({ path: file, fullPage: true });
    }
  }

  test('the page loads with the 3D canvas and the muscle list', async () => {
    const page = await openPage();
    const canvas = page.locator('#view canvas').first();
    await canvas.waitFor({ state: 'visible' });
    const box = await canvas.boundingBox();
    assert.ok(box.width > 200 && box.height > 200, `3D canvas too small: ${JSON.stringify(box)}`);
    // Frames are drawn on demand: rotating the view with the mouse must draw new ones.
    const frames0 = await page.evaluate(() => window.sinewDebug.frames);
    assert.ok(frames0 > 0, `a first frame was drawn (${frames0})`);
    const camera0 = await page.evaluate(() => window.sinewDebug.view.stage.camera.position.toArray());
    const cx = box.x + box.width / 2;
    const cy = box.y + box.height / 2;
    await page.mouse.move(cx, cy);
    await page.mouse.down();
    await page.mouse.move(cx + 120, cy + 20, { steps: 10 });
    await page.mouse.up();
    const frames1 = await waitUntil(async () => {
      const f = await page.evaluate(() => window.sinewDebug.frames);
      return f > frames0 ? f : null;
    }, 'a new frame after rotating the view');
    assert.ok(frames1 > frames0, `a new frame drawn after the orbit drag (${frames0} → ${frames1})`);
    const camera1 = await page.evaluate(() => window.sinewDebug.view.stage.camera.position.toArray());
    assert.ok(Math.hypot(...camera1.map((v, i) => v - camera0[i])) > 0.01, `the drag rotated the camera (${camera0} → ${camera1})`);

    const session = await (await fetch(`${base}/api/sessions`, { method: 'POST', body: '{}',
      headers: { 'Content-Type': 'application/json' } })).json();
    const model = await (await fetch(`${base}/api/model`, { headers: { 'X-Sinew-Session': session.session } })).json();
    const listed = await page.locator('#muscle-list [data-muscle]').evaluateAll((els) => els.map((e) => e.dataset.muscle));
    const unique = new Set(listed);
    assert.equal(unique.size, model.muscles.length, 'every muscle of the model is listed');
    for (const m of ['rect_fem_r', 'soleus_r', 'tib_post_r']) assert.ok(unique.has(m), `${m} listed`);
    assert.ok(await page.locator('#muscle-list [data-group="plantarflexors"]').count() > 0, 'groups shown');
    await shot(page, 'e2e-01-page');
    assert.deepEqual(page.errors, []);
    await page.close();
  });

  test('moving the knee slider moves rectus femoris and the knee moment plot', async () => {
    const page = await openPage();
    const slider = page.locator('input[type=range][data-coordinate="knee_angle_r"]');
    await slider.scrollIntoViewIfNeeded();
    const before = await page.evaluate(() => window.sinewDebug.pathPoints('rect_fem_r'));
    assert.ok(before && before.length >= 2, 'rect_fem_r path drawn');
    const momentBefore = await plot(page, 'coordinate-moment');

    // A real drag of the slider's thumb, from full extension (0 deg, right end) to deep flexion.
    const box = await slider.boundingBox();
    const value0 = Number(await slider.inputValue());
    const min = Number(await slider.getAttribute('min'));
    const max = Number(await slider.getAttribute('max'));
    const xOf = (v) => box.x + 8 + ((v - min) / (max - min)) * (box.width - 16);
    const y = box.y + box.height / 2;
    await page.mouse.move(xOf(value0), y);
    await page.mouse.down();
    await page.mouse.move(xOf(min + 0.25 * (max - min)), y, { steps: 12 });
    await page.mouse.up();
    const value1 = Number(await slider.inputValue());
    assert.ok(value1 < value0 - 30, `slider moved into flexion (${value0} → ${value1} deg)`);

    let after = null;
    for (let i = 0; i < 100; i++) {
      after = await page.evaluate(() => window.sinewDebug.pathPoints('rect_fem_r'));
      if (pathChange(before, after) > 0.01) break;
      await sleep(100);
    }
    assert.ok(pathChange(before, after) > 0.01, `rect_fem_r's drawn path moved by more than 1 cm (${pathChange(before, after)} m)`);
    // The moment plot is against knee angle, over the slider's whole range, with its pose marker
    // drawn at the slider's new value, on the curve.
    const momentAfter = await waitForPlot(page, 'coordinate-moment',
      (p) => p.coordinate === 'knee_angle_r' && p.marker && Math.abs(p.marker.x - value1) < 1e-9 && p.x.length > 1,
      `the marker at the new knee angle ${value1} deg`);
    assert.notDeepEqual(momentAfter.marker, momentBefore?.marker, 'the marker moved');
    assert.equal(momentAfter.coordinate, 'knee_angle_r', 'the curve is against knee angle');
    assert.ok(Math.abs(momentAfter.x[0] - min) < 1e-6 && Math.abs(momentAfter.x[momentAfter.x.length - 1] - max) < 1e-6,
      `the moment plot spans the knee's range ${min}…${max} (x from ${momentAfter.x[0]} to ${momentAfter.x[momentAfter.x.length - 1]})`);
    const onCurve = valueAt(momentAfter, momentAfter.series[0].values, value1);
    assert.ok(Math.abs(momentAfter.marker.y - onCurve) < 1e-6 * Math.max(1, Math.abs(onCurve)),
      `the marker sits on the curve (${momentAfter.marker.y} vs ${onCurve} N·m)`);
    const kneeLabel = await page.locator('#coordinate-moment .plot-title').textContent();
    assert.match(kneeLabel, /knee_angle_r/);
    await shot(page, 'e2e-02-knee-flexed');
    await shot(page, 'e2e-02-coordinate-moment', '#coordinate-moment');
    assert.deepEqual(page.errors, []);
    await page.close();
  });

  test("lengthening soleus's tendon shifts its force curve", async () => {
    const page = await openPage();
    await page.locator('#plot-maker').scrollIntoViewIfNeeded();
    await page.selectOption('#plot-quantity', 'tendon_force');
    await page.selectOption('#plot-x', 'ankle_angle_r');
    await page.selectOption('#plot-muscles', ['soleus_r']);
    const before = await waitForPlot(page, 'plot-maker',
      (p) => p.series.length === 1 && p.series[0].name === 'soleus_r' && Math.min(...p.x) < -25 && Math.max(...p.x) > 25,
      'soleus_r tendon force against ankle angle');
    const forceBefore = seriesNamed(before, 'soleus_r');

    await page.selectOption('#muscle-select', 'soleus_r');
    const field = page.locator('#muscle-editor [data-param="tendon_slack_length"]');
    await field.waitFor();
    const slackMm = Number(await field.inputValue());
    assert.ok(slackMm > 100 && slackMm < 400, `soleus tendon slack length shown in mm (${slackMm})`);
    await field.fill(String(slackMm + 20));
    await field.press('Enter');
    const afterPlot = await waitForPlot(page, 'plot-maker',
      (p) => p.series.length === 1 && maxAbsDifference(seriesNamed(p, 'soleus_r') || [], forceBefore) > 1,
      'a changed soleus_r force curve after the edit');
    const forceAfter = seriesNamed(afterPlot, 'soleus_r');
    // A longer tendon leaves the fibres shorter at every angle: the curve moves towards dorsiflexion,
    // so at each angle the force is no higher, and where the passive fibres pull it is clearly lower.
    for (let i = 0; i < forceAfter.length; i++) {
      assert.ok(forceAfter[i] <= forceBefore[i] + 1e-6 * Math.max(1, forceBefore[i]),
        `force at ${afterPlot.x[i]} deg not higher after lengthening (${forceBefore[i]} → ${forceAfter[i]} N)`);
    }
    const peak = Math.max(...forceBefore);
    assert.ok(maxAbsDifference(forceAfter, forceBefore) > 0.05 * peak,
      `the curve moved by more than 5 % of its peak (${maxAbsDifference(forceAfter, forceBefore)} of ${peak} N)`);
    await shot(page, 'e2e-03-plot-maker-soleus', '#plot-maker');

    // The held curve stays, dashed, beside the new one; the CSV export holds exactly the plotted data.
    await page.click('#plot-hold');
    await field.fill(String(slackMm));
    await field.press('Enter');
    const both = await waitForPlot(page, 'plot-maker', (p) => p.series.length === 2
      && maxAbsDifference(seriesNamed(p, 'soleus_r') || [], forceBefore) < 0.01 * peak, 'the held and the restored curve');
    assert.ok(seriesNamed(both, 'soleus_r (held)'), 'held curve present');
    const [download] = await Promise.all([page.waitForEvent('download'), page.click('#plot-export-csv')]);
    const csv = fs.readFileSync(await download.path(), 'utf8').trim().split('\n');
    fs.copyFileSync(await download.path(), path.join(artifacts, 'e2e-03-plot-maker.csv'));
    const header = csv.find((l) => !l.startsWith('#'));
    assert.match(header, /Ankle angle.*deg/);
    assert.match(header, /soleus_r \(held\) \(N\)/);
    const rows = csv.filter((l) => /^-?\d/.test(l)).map((l) => l.split(',').map(Number));
    assert.equal(rows.length, both.x.length);
    rows.forEach((r, i) => {
      assert.equal(r[0], both.x[i]);
      assert.equal(r[1], both.series[0].values[i]);
    });
    const [png] = await Promise.all([page.waitForEvent('download'), page.click('#plot-export-png')]);
    const bytes = fs.readFileSync(await png.path());
    fs.writeFileSync(path.join(artifacts, 'e2e-03-plot-maker-export.png'), bytes);
    assert.equal(bytes.subarray(1, 4).toString('latin1'), 'PNG');
    assert.ok(bytes.readUInt32BE(16) >= 800 && bytes.readUInt32BE(20) >= 600, `exported PNG drawn at twice the chart size (${bytes.readUInt32BE(16)} x ${bytes.readUInt32BE(20)})`);
    await shot(page, 'e2e-03-plot-maker-held', '#plot-maker');
    assert.deepEqual(page.errors, []);
    await page.close();
  });

  test('dragging a knee spline knot changes the moment-arm plot', async () => {
    const page = await openPage();
    await page.locator('#joint-editor').scrollIntoViewIfNeeded();
    await page.selectOption('#joint-select', 'knee_r');
    const editable = await page.evaluate(() => {
      const sel = document.querySelector('#function-select');
      return Array.from(sel.options).map((o) => ({ value: o.value, text: o.textContent }));
    });
    const translation = editable.find((o) => /translation along x/.test(o.text) && /spline/.test(o.text));
    assert.ok(translation, `a tibial x translation spline is offered: ${JSON.stringify(editable)}`);
    await page.selectOption('#function-select', translation.value);
    const knots = page.locator('#joint-editor circle[data-knot]');
    const count = await knots.count();
    assert.ok(count >= 4, `knots drawn (${count})`);
    const before = await waitForPlot(page, 'joint-moment-arm', (p) => p.series.length === 2 && p.x.length > 50,
      'the moment arm before and after');
    const beforeAfter = before.series[1].values;
    assert.ok(maxAbsDifference(before.series[0].values, beforeAfter) < 1e-9, 'before an edit, after equals before');
    const pathBefore = await page.evaluate(() => window.sinewDebug.pathPoints('bifemsh_r') || window.sinewDebug.pathPoints('semimem_r'));

    // Drag a knot in deep flexion (the tibia slides on the femur there) 60 pixels up, with the mouse.
    const knot = knots.nth(Math.floor(count / 3));
    const cyBefore = Number(await knot.getAttribute('cy'));
    const box = await knot.boundingBox();
    const cx = box.x + box.width / 2;
    const cy = box.y + box.height / 2;
    await page.mouse.move(cx, cy);
    await page.mouse.down();
    await page.mouse.move(cx, cy - 60, { steps: 15 });
    await page.mouse.up();
    const cyAfter = Number(await page.locator('#joint-editor circle[data-knot]').nth(Math.floor(count / 3)).getAttribute('cy'));
    assert.ok(cyBefore - cyAfter > 40, `the knot followed the mouse (${cyBefore} → ${cyAfter})`);

    const after = await waitForPlot(page, 'joint-moment-arm',
      (p) => p.series.length === 2 && maxAbsDifference(p.series[1].values, beforeAfter) > 0.5,
      'a moment arm changed by more than 0.5 mm after the drag');
    assert.ok(maxAbsDifference(after.series[0].values, before.series[0].values) < 1e-9, 'the "before" curve is held');
    assert.ok(maxAbsDifference(after.series[1].values, after.series[0].values) > 0.5, 'after differs from before');
    const pathAfter = await page.evaluate(() => window.sinewDebug.pathPoints('bifemsh_r') || window.sinewDebug.pathPoints('semimem_r'));
    assert.ok(pathChange(pathBefore, pathAfter) > 1e-4, 'the knee moved: a hamstring drawn elsewhere');
    await shot(page, 'e2e-04-joint-editor', '#joint-editor');
    await shot(page, 'e2e-04-page', null);
    assert.deepEqual(page.errors, []);
    await page.close();
  });

  test('the Achilles lengthening with tibialis posterior transfer changes the post-operative curves', async () => {
    const page = await openPage();
    await page.locator('#surgery').scrollIntoViewIfNeeded();
    await page.selectOption('#surgery-plan', 'achilles-lengthening-tp-transfer.yaml');
    await page.click('#surgery-apply');
    const result = await waitForPlot(page, 'surgery',
      (p) => p.series.some((s) => s.name === 'tib_post_r post-op') && p.series.some((s) => s.name === 'tib_post_r pre-op'),
      'pre- and post-operative tibialis posterior curves');
    assert.ok(Math.min(...result.x) <= -25 && Math.max(...result.x) >= 25, 'against ankle angle, over its range');
    const ops = await page.locator('#surgery-operations li').allTextContents();
    assert.equal(ops.length, 2, `two operations listed: ${JSON.stringify(ops)}`);
    // Transferred to the dorsum of the foot, tibialis posterior turns from a plantarflexor into a
    // dorsiflexor (Delp et al. 1990, Figure 9): its ankle moment at neutral changes sign.
    const tpPre = valueAt(result, seriesNamed(result, 'tib_post_r pre-op'), 0);
    const tpPost = valueAt(result, seriesNamed(result, 'tib_post_r post-op'), 0);
    assert.ok(tpPre < -1 && tpPost > 1, `tib_post_r ankle moment at 0 deg: ${tpPre} N·m before, ${tpPost} after`);
    // The 1 cm longer Achilles tendon: soleus develops less plantarflexion moment in plantarflexion.
    const solPre = valueAt(result, seriesNamed(result, 'soleus_r pre-op'), -20);
    const solPost = valueAt(result, seriesNamed(result, 'soleus_r post-op'), -20);
    assert.ok(Math.abs(solPost) < 0.9 * Math.abs(solPre), `soleus at -20 deg: ${solPre} → ${solPost} N·m`);

    const href = await page.getAttribute('#surgery-download', 'href');
    assert.ok(href && href.includes('session='), `download link names the session: ${href}`);
    const yaml = await page.evaluate(async (url) => (await fetch(url)).text(), href);
    assert.match(yaml, /tib_post_r-interosseous/, 'the post-operative model has the rerouted path');
    // The same model for OpenSim (docs/osim.md, "Writing .osim").
    const osimHref = await page.getAttribute('#surgery-download-osim', 'href');
    assert.ok(osimHref && osimHref.includes('model.osim') && osimHref.includes('session='), `.osim link: ${osimHref}`);
    const osim = await page.evaluate(async (url) => (await fetch(url)).text(), osimHref);
    assert.match(osim, /<OpenSimDocument Version="40000">/, 'an OpenSim 4.x document');
    assert.match(osim, /tib_post_r-interosseous/, 'the .osim has the rerouted path too');
    await shot(page, 'e2e-05-surgery', '#surgery');

    // A plan uploaded as a file: the rectus femoris transfer is judged at the knee.
    await page.setInputFiles('#surgery-file', path.join(path.dirname(modelFile), 'surgeries/rectus-femoris-transfer.yaml'));
    await page.click('#surgery-apply');
    const rf = await waitForPlot(page, 'surgery', (p) => p.series.some((s) => s.name === 'rect_fem_r post-op')
      && !p.series.some((s) => s.name.startsWith('tib_post_r')), 'the rectus femoris transfer curves');
    assert.equal(await page.inputValue('#surgery-x'), 'knee_angle_r');
    assert.ok(maxAbsDifference(seriesNamed(rf, 'rect_fem_r pre-op'), seriesNamed(rf, 'rect_fem_r post-op')) > 1,
      'the transfer changes rectus femoris\'s knee moment');
    await shot(page, 'e2e-05-surgery-uploaded', '#surgery');
    assert.deepEqual(page.errors, []);
    await page.close();
  });

  test('the view draws the .vtp bone meshes and colours the muscles by the chosen scale', async () => {
    const page = await openPage();
    const model = await serverModel(page);
    const bones = await page.evaluate(() => window.sinewDebug.bones());
    assert.equal(bones.length, model.segments.length, 'one entry per segment');
    if (haveGeometry) {
      // With the reference geometry folder every segment is drawn from its own .vtp files, none as a
      // stand-in, with exactly the vertices and triangles GET /api/mesh gives.
      for (const spec of model.segments) {
        const drawn = bones.find((b) => b.segment === spec.name);
        const files = (spec.meshes ?? []).filter((m) => m.available).map((m) => m.file);
        assert.ok(files.length > 0, `${spec.name} has a mesh available in ${geometry}`);
        assert.deepEqual([...drawn.meshes].sort(), [...files].sort(), `${spec.name} draws its meshes`);
        assert.equal(drawn.standIn, false, `${spec.name} is not a stand-in`);
        assert.ok(drawn.visible, `${spec.name} placed at the pose`);
        let vertices = 0;
        let triangles = 0;
        for (const f of files) {
          const mesh = await (await fetch(`${base}/api/mesh?file=${encodeURIComponent(f)}`)).json();
          vertices += mesh.positions.length / 3;
          triangles += mesh.triangles.length / 3;
        }
        assert.ok(vertices > 30 && triangles > 30, `${spec.name}: a real surface (${vertices} vertices, ${triangles} triangles)`);
        assert.equal(drawn.vertices, vertices, `${spec.name}: the drawn vertices are the .vtp's`);
        assert.equal(drawn.triangles, triangles, `${spec.name}: the drawn triangles are the .vtp's`);
      }
    } else {
      for (const b of bones) assert.ok(b.standIn && b.meshes.length === 0, `${b.segment}: a stand-in without meshes`);
    }

    // Colour by tendon force (the default), by normalized fiber length, then uniformly: each time a
    // new frame is drawn, the muscles' drawn colours follow the legend's scale.
    const colours = () => page.evaluate(() => {
      const g = window.sinewDebug.app.geometry.muscles;
      const out = {};
      for (const [name, m] of Object.entries(g)) {
        const spec = window.sinewDebug.app.muscle(name);
        out[name] = { colour: window.sinewDebug.muscleColour(name), force: m.tendon_force / spec.parameters.max_isometric_force, fiber: m.normalized_fiber_length };
      }
      return out;
    });
    const byForce = await colours();
    const names = Object.keys(byForce);
    assert.equal(names.length, model.muscles.length, 'every muscle drawn');
    assert.equal(await page.inputValue('#muscle-color'), 'force');
    // stops: blue at 0, red at >= 100 % of F0; blue below l0 (0.5), red above (1.5)
    const checkScale = (table, key, low, high) => {
      let checked = 0;
      for (const [name, e] of Object.entries(table)) {
        const [r, , b] = rgb(e.colour);
        if (e[key] <= low) { assert.ok(b > r, `${name}: ${key} ${e[key].toFixed(2)} drawn bluish (${e.colour})`); checked += 1; }
        if (e[key] >= high) { assert.ok(r > b, `${name}: ${key} ${e[key].toFixed(2)} drawn reddish (${e.colour})`); checked += 1; }
      }
      return checked;
    };
    assert.ok(checkScale(byForce, 'force', 0.3, 0.7) >= 3, 'force scale checked on at least three muscles');

    for (const [scale, key, low, high] of [['fiber', 'fiber', 0.85, 1.15], ['none']]) {
      const frames0 = await page.evaluate(() => window.sinewDebug.frames);
      await page.selectOption('#muscle-color', scale);
      await waitUntil(async () => (await page.evaluate(() => window.sinewDebug.frames)) > frames0, `a frame drawn with the ${scale} scale`);
      const table = await colours();
      const changed = names.filter((n) => table[n].colour !== byForce[n].colour);
      assert.ok(changed.length > names.length / 2, `${scale}: most muscles change colour (${changed.length} of ${names.length})`);
      if (key) {
        assert.ok(checkScale(table, key, low, high) >= 3, `${scale} scale checked on at least three muscles`);
        assert.match(await page.locator('#muscle-legend .legend-title').textContent(), /fiber length/i);
        // the muscle list's swatches follow the scale too
        const probe = names.find((n) => changed.includes(n));
        await waitUntil(() => page.evaluate(({ n, hex }) => {
          const sw = document.querySelector(`#muscle-list [data-muscle="${n}"] .swatch`);
          const [r, g, b] = [1, 3, 5].map((i) => parseInt(hex.slice(i, i + 2), 16));
          return sw && getComputedStyle(sw).backgroundColor === `rgb(${r}, ${g}, ${b})`;
        }, { n: probe, hex: table[probe].colour }), `${probe}'s swatch in the list drawn ${table[probe].colour}`);
        await shot(page, 'e2e-06-fiber-colours');
      } else {
        assert.equal(new Set(names.map((n) => table[n].colour)).size, 1, 'uniform: one colour for all');
      }
    }
    assert.deepEqual(page.errors, []);
    await page.close();
  });

  test('the muscle editor moves, adds, deletes, snaps and restores path points, and drags one in 3D', async () => {
    const page = await openPage();
    const name = 'rect_fem_r';
    await page.locator('#muscle-editor').scrollIntoViewIfNeeded();

    // The menu is grouped by function: one optgroup per group, and rectus femoris under one of its own.
    const groups = await page.evaluate(() => [...document.querySelectorAll('#muscle-select optgroup')]
      .map((g) => ({ label: g.label, muscles: [...g.querySelectorAll('option')].map((o) => o.value) })));
    const model = await serverModel(page);
    assert.ok(groups.length >= 8, `the menu has a group per function (${groups.map((g) => g.label)})`);
    assert.equal(groups.flatMap((g) => g.muscles).length, model.muscles.length, 'every muscle once in the menu');
    const spec = model.muscles.find((m) => m.name === name);
    const home = groups.find((g) => g.muscles.includes(name));
    assert.ok(spec.groups.some((g) => g.replace(/_/g, ' ').toLowerCase() === home.label.toLowerCase()),
      `${name} is under one of its groups (${home.label}; groups ${spec.groups})`);
    for (const g of groups) {
      const group = model.groups.find((mg) => mg.name.replace(/_/g, ' ').toLowerCase() === g.label.toLowerCase());
      if (group) for (const m of g.muscles) assert.ok(group.muscles.includes(m), `${m} belongs to ${group.name}`);
    }

    await page.selectOption('#muscle-select', name);
    await page.waitForFunction((n) => window.sinewDebug.app.selectedMuscle === n, name);
    const rows = page.locator('#muscle-editor tr[data-point-index]');
    await rows.first().waitFor();
    const original = spec.path;
    assert.equal(await rows.count(), original.length, 'one row per path point');
    assert.equal(await page.evaluate((n) => window.sinewDebug.muscleColour(n), name), '#ff3df0', 'drawn highlighted');
    const drawn0 = await drawnPath(page, name);

    // 1. The origin's x field, +10 mm: the point moves 10 mm along the pelvis's x axis in ground.
    const i0 = 0;
    const k0 = drawn0.indices.indexOf(i0);
    assert.ok(k0 >= 0, 'the origin is drawn');
    await rows.nth(i0).locator('td.idx').click();
    const xField = rows.nth(i0).locator('input[data-axis="x"]');
    const x0 = Number(await xField.inputValue());
    assert.ok(Math.abs(x0 - original[i0].location[0] * 1000) < 0.051, `x shown in mm (${x0})`);
    await xField.fill(String(x0 + 10));
    await xField.press('Enter');
    await waitUntil(async () => {
      const m = await appMuscle(page, name);
      return Math.abs(m.path[i0].location[0] - (x0 + 10) / 1000) < 1e-9;
    }, 'the origin x in app.model after the edit');
    const moved = await waitUntil(async () => {
      const d = await drawnPath(page, name);
      return pathChange([d.points[k0]], [drawn0.points[k0]]) > 0.005 ? d : null;
    }, 'the drawn origin to move');
    const R = await page.evaluate((seg) => window.sinewDebug.app.geometry.segments[seg].R, original[i0].segment);
    const expected = drawn0.points[k0].map((v, a) => v + R[3 * a] * 0.01);
    assert.ok(pathChange([moved.points[k0]], [expected]) < 2e-4, `the origin moved 10 mm along the segment's x in ground (${moved.points[k0]} vs ${expected})`);
    moved.points.forEach((p, k) => { if (k !== k0) assert.ok(pathChange([p], [drawn0.points[k]]) < 1e-9, `drawn point ${k} stayed`); });
    const afterX = await serverMuscle(page, name);
    assert.ok(Math.abs(afterX.path[i0].location[0] - (x0 + 10) / 1000) < 1e-9, 'the server has the new x');
    assert.deepEqual(afterX.path[i0].location.slice(1), original[i0].location.slice(1), 'y and z kept at full precision');

    // 2. Add a point after the origin, then delete it: the path, the rows, the drawing and the server agree.
    await editorIdle(page);
    await page.click('#add-point');
    await waitUntil(async () => (await appMuscle(page, name)).path.length === original.length + 1, 'a point added');
    await waitUntil(async () => (await rows.count()) === original.length + 1, 'a row added');
    const added = await serverMuscle(page, name);
    assert.equal(added.path.length, original.length + 1, 'the server has the added point');
    assert.equal(added.path[1].kind, 'fixed');
    const drawnAdded = await waitUntil(async () => {
      const d = await drawnPath(page, name);
      return d.points.length === drawn0.points.length + 1 ? d : null;
    }, 'the added point drawn');
    assert.ok(drawnAdded.indices.includes(1), `the new point (index 1) is drawn: ${drawnAdded.indices}`);
    assert.equal(await page.evaluate(() => window.sinewDebug.app.selectedPoint), 1, 'the new point is selected');
    await editorIdle(page);
    await page.click('#delete-point');
    await waitUntil(async () => (await appMuscle(page, name)).path.length === original.length, 'the point deleted');
    const deleted = await serverMuscle(page, name);
    assert.deepEqual(deleted.path.map((p) => p.name), original.map((p) => p.name), 'the server has the original points again');
    await waitUntil(async () => (await drawnPath(page, name)).points.length === drawn0.points.length, 'the drawing back to its point count');

    // 3. Snap the origin to the pelvis: it moves onto the bone by the distance the status line shows.
    await editorIdle(page);
    await rows.nth(i0).locator('td.idx').click();
    const beforeSnap = (await appMuscle(page, name)).path[i0].location;
    await page.click('#snap-point');
    await editorIdle(page);
    const status = page.locator('#muscle-editor .editor-status');
    if (haveGeometry) {
      const text = await waitUntil(async () => {
        const t = await status.textContent();
        return /snapped/.test(t) ? t : null;
      }, 'the snap status');
      const shown = Number(/moved ([\d.]+) mm/.exec(text)?.[1]);
      const snapped = (await serverMuscle(page, name)).path[i0].location;
      const distance = 1000 * Math.hypot(...snapped.map((v, a) => v - beforeSnap[a]));
      assert.ok(distance > 0.01, `the point moved (${distance} mm)`);
      assert.ok(Math.abs(shown - distance) < 0.002, `the status shows the distance moved (${text}; ${distance} mm)`);
      assert.deepEqual((await appMuscle(page, name)).path[i0].location, snapped, 'the page shows the snapped point');
      // On the surface now: a second snap moves it by (almost) nothing.
      await page.click('#snap-point');
      await editorIdle(page);
      await waitUntil(async () => (await status.textContent()) !== text, 'the second snap status');
      const again = (await serverMuscle(page, name)).path[i0].location;
      assert.ok(1000 * Math.hypot(...again.map((v, a) => v - snapped[a])) < 0.01, 'a snapped point stays');
    } else {
      await waitUntil(async () => page.locator('#muscle-editor .editor-status.error').count(), 'a snap error without meshes');
    }

    // 4. Restore: the path as loaded, on the server, in the page and in the drawing.
    await page.click('#restore-muscle');
    await editorIdle(page);
    await waitUntil(async () => JSON.stringify((await appMuscle(page, name)).path) === JSON.stringify(original), 'the restored path');
    assert.deepEqual((await serverMuscle(page, name)).path, original, 'the server restored the path');
    const restored = await waitUntil(async () => {
      const d = await drawnPath(page, name);
      return pathChange(d.points, drawn0.points) < 1e-9 ? d : null;
    }, 'the drawn path as at the start');
    assert.deepEqual(restored.indices, drawn0.indices);
    assert.equal(Number(await rows.nth(i0).locator('input[data-axis="x"]').inputValue()), x0, 'the field shows the original x');

    // 5. Drag a handle with the mouse: the point follows it, on the plane facing the camera.
    const canvasBox = await page.locator('#view canvas').first().boundingBox();
    const handle = await waitUntil(() => page.evaluate((n) => {
      const d = window.sinewDebug;
      const path = d.app.muscle(n).path;
      const all = path.map((_, i) => d.handleScreenPosition(i)).filter(Boolean);
      const canvas = document.querySelector('#view canvas');
      return all.find((h) => h.draggable && h.inCanvas && document.elementFromPoint(h.x, h.y) === canvas
        && all.every((o) => o === h || Math.hypot(o.x - h.x, o.y - h.y) > 30)) ?? null;
    }, name), 'a handle clear of the others and of the overlays');
    const target = { x: handle.x + 45, y: handle.y - 35 };
    assert.ok(target.x > canvasBox.x && target.x < canvasBox.x + canvasBox.width && target.y > canvasBox.y && target.y < canvasBox.y + canvasBox.height, 'the target is in the view');
    const locationBefore = (await appMuscle(page, name)).path[handle.index].location;
    await page.mouse.move(handle.x, handle.y);
    await page.mouse.down();
    await page.mouse.move(target.x, target.y, { steps: 12 });
    await page.mouse.up();
    await waitUntil(async () => {
      const m = await appMuscle(page, name);
      return Math.hypot(...m.path[handle.index].location.map((v, a) => v - locationBefore[a])) > 0.005;
    }, 'the dragged point to move in the model');
    await page.evaluate(() => window.sinewDebug.idle());
    const landed = await waitUntil(async () => {
      const h = await page.evaluate((i) => window.sinewDebug.handleScreenPosition(i), handle.index);
      return h && Math.hypot(h.x - handle.x, h.y - handle.y) > 20 ? h : null;
    }, 'the handle drawn where it was dropped');
    assert.ok(Math.hypot(landed.x - target.x, landed.y - target.y) < 3, `the handle is under the mouse (${landed.x}, ${landed.y} vs ${target.x}, ${target.y})`);
    const draggedServer = (await serverMuscle(page, name)).path[handle.index].location;
    assert.deepEqual(draggedServer, (await appMuscle(page, name)).path[handle.index].location, 'the server has the dragged point');
    const dragged = await drawnPath(page, name);
    const kd = dragged.indices.indexOf(handle.index);
    assert.ok(kd >= 0 && pathChange([dragged.points[kd]], [landed.ground]) < 1e-6, 'the drawn path goes through the dropped handle');
    await shot(page, 'e2e-07-muscle-editor', '#muscle-editor');
    assert.deepEqual(page.errors, []);
    await page.close();
  });

  test('a motion plays: the knee follows the file, and the timeline poses it', async () => {
    const page = await openPage();
    const knee = page.locator('input[type=range][data-coordinate="knee_angle_r"]');
    const options = await page.locator('#motion-file option').evaluateAll((els) => els.map((o) => o.value));
    assert.ok(options.includes(MOTION_FILE), `the --motion file is offered: ${options}`);
    assert.equal(await page.getAttribute('#motion-upload', 'accept'), '.mot,.sto,.csv');
    await page.locator('#playback').scrollIntoViewIfNeeded();
    await page.selectOption('#motion-file', MOTION_FILE);
    await page.waitForFunction(() => !document.querySelector('#motion-play').disabled);
    assert.equal(Number(await page.getAttribute('#motion-time', 'min')), 0);
    assert.equal(Number(await page.getAttribute('#motion-time', 'max')), 2);
    await page.uncheck('#motion-loop');

    // While it plays, the pose is the file's knee angle at the time the timeline shows.
    const sample = () => page.evaluate(() => ({
      t: Number(document.querySelector('#motion-time').value),
      pose: window.sinewDebug.app.pose.knee_angle_r,
      slider: Number(document.querySelector('input[type=range][data-coordinate="knee_angle_r"]').value),
      playing: document.querySelector('#playback').dataset.playing,
    }));
    await page.click('#motion-play');
    assert.equal(await page.getAttribute('#playback', 'data-playing'), 'true');
    const samples = [];
    while (samples.length < 40) {
      const s = await sample();
      if (s.playing !== 'true') break;
      samples.push(s);
      await sleep(40);
    }
    const distinct = new Set(samples.map((s) => s.t.toFixed(2)));
    assert.ok(distinct.size >= 5, `the timeline advanced while playing (${[...distinct]})`);
    for (const s of samples) {
      assert.ok(Math.abs(s.pose - motionKneeAt(s.t)) < 0.5, `at t = ${s.t} s the knee is ${s.pose} deg, the file says ${motionKneeAt(s.t)}`);
      assert.ok(Math.abs(s.slider - s.pose) <= 0.5, `the knee slider shows the pose (${s.slider} vs ${s.pose})`);
    }
    assert.ok(Math.min(...samples.map((s) => s.pose)) < -30, 'the knee flexed during playback');
    // Without loop it stops at the end, on the last frame.
    await page.waitForFunction(() => document.querySelector('#playback').dataset.playing === 'false', null, { timeout: 20000 });
    const end = await sample();
    assert.equal(end.t, 2);
    assert.ok(Math.abs(end.pose - MOTION.knee[MOTION.knee.length - 1]) < 1e-6, `stopped on the last frame (${end.pose})`);

    // The timeline, set by hand: the pose, the slider, the drawn geometry and the moment marker follow.
    const drawnBefore = await page.evaluate(() => window.sinewDebug.pathPoints('rect_fem_r'));
    await page.locator('#motion-time').fill('1.25');
    const want = motionKneeAt(1.25);
    const at = await sample();
    assert.ok(Math.abs(at.pose - want) < 0.5, `at 1.25 s the knee is ${at.pose} deg, the file says ${want}`);
    assert.ok(Math.abs(Number(await knee.inputValue()) - want) <= 0.5, 'the knee slider shows it');
    await page.evaluate(() => window.sinewDebug.idle());
    const drawnPose = await page.evaluate(() => window.sinewDebug.app.geometry.pose.knee_angle_r);
    assert.ok(Math.abs(drawnPose - want) < 0.5, `the view draws the knee at ${drawnPose} deg`);
    assert.ok(pathChange(drawnBefore, await page.evaluate(() => window.sinewDebug.pathPoints('rect_fem_r'))) > 0.005, 'rectus femoris drawn at the new pose');
    assert.match(await page.locator('.motion-readout').textContent(), /t = 1\.250 s/);

    // A .csv opened from disk plays too (radians, as sinew writes them; no header).
    const csv = path.join(motionDir, 'e2e-upload.csv');
    fs.writeFileSync(csv, 'time,knee_angle_r\n0,0\n1,-1.0\n');
    await page.setInputFiles('#motion-upload', csv);
    await page.waitForFunction(() => /e2e-upload\.csv/.test(document.querySelector('.motion-info').textContent));
    await page.locator('#motion-time').fill('1');
    const fromCsv = await sample();
    assert.ok(Math.abs(fromCsv.pose - (-180 / Math.PI)) < 0.5, `the csv's -1 rad shown as ${fromCsv.pose} deg`);
    await shot(page, 'e2e-08-playback');
    assert.deepEqual(page.errors, []);
    await page.close();
  });

  test("a dropped session is renewed, the model reloaded, and the person told", async () => {
    const page = await openPage();
    const session0 = await page.evaluate(() => window.sinewDebug.session);
    // An edit in this tab: soleus's tendon 20 mm longer.
    await page.selectOption('#muscle-select', 'soleus_r');
    const field = page.locator('#muscle-editor [data-param="tendon_slack_length"]');
    await field.waitFor();
    const slackMm = Number(await field.inputValue());
    await field.fill(String(slackMm + 20));
    await field.press('Enter');
    await waitUntil(async () => Math.abs((await serverMuscle(page, 'soleus_r')).parameters.tendon_slack_length * 1000 - (slackMm + 20)) < 1e-6, 'the edit on the server');
    await editorIdle(page);
    assert.equal(await page.locator('#session-banner').isVisible(), false, 'no banner before');

    // 32 other sessions: the server drops this tab's (the least recently used). The page must be quiet
    // meanwhile (a request would make its session recent again), and asking whether the session is
    // still there touches it too: so a round of 32 more if it survived one.
    await page.evaluate(() => window.sinewDebug.idle());
    await sleep(1000);
    let gone = null;
    for (let round = 0; round < 3 && gone !== 404; round++) {
      for (let i = 0; i < 32; i++) {
        const r = await fetch(`${base}/api/sessions`, { method: 'POST', body: '{}', headers: { 'Content-Type': 'application/json' } });
        assert.equal(r.status, 200);
      }
      gone = (await fetch(`${base}/api/model`, { headers: { 'X-Sinew-Session': session0 } })).status;
    }
    assert.equal(gone, 404, "the tab's session was dropped");
    assert.equal(await page.evaluate(() => window.sinewDebug.sessionRenewals), 0, 'the page has not noticed yet');

    // The next request (the knee moved with the keyboard) finds it gone: one new session, a banner,
    // and the page shows the model as loaded.
    const knee = page.locator('input[type=range][data-coordinate="knee_angle_r"]');
    await knee.focus();
    for (let i = 0; i < 6; i++) await page.keyboard.press('ArrowLeft');
    const banner = page.locator('#session-banner');
    await banner.waitFor({ state: 'visible' });
    assert.match(await banner.textContent(), /dropped this tab's session \(more than 32 open\).*reloaded as loaded.*edits here are gone/);
    await page.evaluate(() => window.sinewDebug.idle());
    const session1 = await page.evaluate(() => window.sinewDebug.session);
    assert.notEqual(session1, session0, 'a new session');
    await waitUntil(async () => Math.abs((await appMuscle(page, 'soleus_r')).parameters.tendon_slack_length * 1000 - slackMm) < 1e-6, 'the page reloaded the model as loaded');
    assert.ok(Math.abs((await serverMuscle(page, 'soleus_r')).parameters.tendon_slack_length * 1000 - slackMm) < 1e-6, 'the new session has the model as loaded');
    await waitUntil(async () => Math.abs(Number(await field.inputValue()) - slackMm) < 0.051, 'the editor shows the loaded tendon slack length');
    assert.match(await page.locator('#muscle-editor .editor-status').textContent(), /back as loaded/, "the editor's status says so too");
    assert.equal(await page.evaluate(() => window.sinewDebug.sessionRenewals), 1, 'exactly one new session, however many requests found the old one gone');
    assert.equal(await page.evaluate(() => window.sinewDebug.app.geometry.pose.knee_angle_r), await page.evaluate(() => window.sinewDebug.app.pose.knee_angle_r), 'the view draws the new pose');
    await shot(page, 'e2e-09-session-dropped');
    await page.click('#session-banner button');
    assert.equal(await banner.isVisible(), false, 'the banner can be dismissed');
    assert.deepEqual(page.errors, []);
    await page.close();
  });
}
