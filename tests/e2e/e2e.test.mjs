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
import net from 'node:net';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const root = path.resolve(here, '../..');
const bin = process.env.SINEW_BIN || path.join(root, 'build/bin/sinew');
const modelFile = process.env.SINEW_MODEL || path.join(root, 'models/delp1990/model.yaml');
const webRoot = process.env.SINEW_WEB_ROOT || path.join(root, 'tools/web/dist');
const geometry = process.env.SINEW_GEOMETRY || path.resolve(root, '../shared/reference/geometry');
const artifacts = process.env.SINEW_ARTIFACTS || path.join(root, 'build/test-artifacts');
const chromiumPath = process.env.SINEW_CHROMIUM || '/usr/bin/chromium';

const CHROMIUM_FLAGS = ['--headless', '--no-sandbox', '--disable-gpu', '--no-first-run',
  '--disable-background-networking', '--disable-component-update', '--disable-sync'];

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

function freePort() {
  return new Promise((resolve, reject) => {
    const srv = net.createServer();
    srv.unref();
    srv.on('error', reject);
    srv.listen(0, '127.0.0.1', () => {
      const { port } = srv.address();
      srv.close(() => resolve(port));
    });
  });
}

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

async function waitForServer(base, child, log, timeoutMs = 90000) {
  const t0 = Date.now();
  while (Date.now() - t0 < timeoutMs) {
    if (child.exitCode !== null) throw new Error(`sinew serve exited with ${child.exitCode}:\n${log()}`);
    try {
      const r = await fetch(`${base}/index.html`);
      if (r.ok) return;
    } catch {
      // not listening yet
    }
    await sleep(200);
  }
  throw new Error(`sinew serve did not answer at ${base} within ${timeoutMs} ms:\n${log()}`);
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

function defineTests() {
  let server;
  let serverLog = '';
  let base;
  let context;
  let profile;

  before(async () => {
    fs.mkdirSync(artifacts, { recursive: true });
    const port = await freePort();
    base = `http://127.0.0.1:${port}`;
    const args = ['serve', modelFile, '--port', String(port), '--web-root', webRoot];
    if (fs.existsSync(geometry)) args.push('--geometry', geometry);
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
  });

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
    const frames0 = await page.evaluate(() => window.sinewDebug.frames);
    await sleep(500);
    const frames1 = await page.evaluate(() => window.sinewDebug.frames);
    assert.ok(frames1 >= frames0 && frames0 > 0, `no frame rendered (${frames0}, ${frames1})`);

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
    const momentAfter = await waitForPlot(page, 'coordinate-moment',
      (p) => JSON.stringify(p) !== JSON.stringify(momentBefore) && p.x.length > 1, 'a change after the knee moved');
    assert.ok(momentAfter.x.some((v) => v < -90) && momentAfter.x.some((v) => v > -10),
      `the moment plot spans the knee's range (x from ${Math.min(...momentAfter.x)} to ${Math.max(...momentAfter.x)})`);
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
}
