#!/usr/bin/env node
// Drag benchmark of the browser front end (not a test; ctest does not run it): starts `sinew serve` as
// e2e.test.mjs does, opens the page in Debian's headless chromium (the same flags), and runs
// window.sinewDebug.measureDrag(coordinate, seconds) -- the slider swept by one input event per
// animation frame, from inside the page -- RUNS times on the page as shipped and RUNS times on the
// first version's settings (`?inflight=1&lowres=0`: one pose request in flight, full resolution while
// moving), alternating, each on a fresh page after a 1 s warm-up drag. Prints every run, the medians,
// and the ratio of the medians (current / baseline).
//
//   node tests/e2e/drag-bench.mjs [--runs 5] [--seconds 4] [--coordinate knee_angle_r] [--json]
//
// --json prints one JSON object on stdout instead of the table (for tools/bench). Environment as for
// the tests: SINEW_BIN, SINEW_MODEL, SINEW_WEB_ROOT, SINEW_GEOMETRY, SINEW_CHROMIUM (defaults relative
// to the source tree: build/bin/sinew, models/delp1990/model.yaml, tools/web/dist,
// ../shared/reference/geometry, /usr/bin/chromium).
import { spawn } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';

import { CHROMIUM_FLAGS, bin, chromiumPath, freePort, geometry, modelFile, sleep, waitForServer, webRoot } from './harness.mjs';
const VIEWPORT = { width: 1600, height: 900 };

function options(argv) {
  const o = { runs: 5, seconds: 4, coordinate: 'knee_angle_r', json: false };
  for (let i = 0; i < argv.length; i++) {
    const a = argv[i];
    if (a === '--json') o.json = true;
    else if (a === '--runs') o.runs = Number(argv[++i]);
    else if (a === '--seconds') o.seconds = Number(argv[++i]);
    else if (a === '--coordinate') o.coordinate = argv[++i];
    else if (a === '-h' || a === '--help') {
      console.log('usage: drag-bench.mjs [--runs 5] [--seconds 4] [--coordinate knee_angle_r] [--json]');
      process.exit(0);
    } else throw new Error(`unknown argument ${a}`);
  }
  if (!(o.runs >= 1) || !(o.seconds > 0)) throw new Error('--runs must be >= 1 and --seconds > 0');
  return o;
}

const median = (xs) => {
  const s = [...xs].sort((a, b) => a - b);
  const m = s.length >> 1;
  return s.length % 2 ? s[m] : 0.5 * (s[m - 1] + s[m]);
};

async function main() {
  const o = options(process.argv.slice(2));
  for (const [what, file] of [['sinew binary', bin], ['model', modelFile], ['front end', path.join(webRoot, 'index.html')], ['chromium', chromiumPath]]) {
    if (!fs.existsSync(file)) throw new Error(`${what} not found: ${file} (tools/setup-web builds the front end)`);
  }
  const port = await freePort();
  const base = `http://127.0.0.1:${port}`;
  const args = ['serve', modelFile, '--port', String(port), '--web-root', webRoot];
  if (fs.existsSync(geometry)) args.push('--geometry', geometry);
  let log = '';
  const server = spawn(bin, args, { stdio: ['ignore', 'pipe', 'pipe'] });
  server.stdout.on('data', (d) => { log += d; });
  server.stderr.on('data', (d) => { log += d; });
  let context;
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'sinew-drag-bench-'));
  try {
    await waitForServer(base, server, () => log);
    const { chromium } = await import('playwright-core');
    context = await chromium.launchPersistentContext(profile, {
      executablePath: chromiumPath, headless: true, args: CHROMIUM_FLAGS, viewport: VIEWPORT,
    });

    const variants = [
      { name: 'current', query: '' },
      { name: 'baseline', query: '?inflight=1&lowres=0' },
    ];
    const results = { current: [], baseline: [] };
    let gpu = null;
    let canvas = null;
    for (let run = 0; run < o.runs; run++) {
      for (const v of variants) {
        const page = await context.newPage();
        await page.goto(`${base}/${v.query}`);
        await page.waitForFunction(() => window.sinewDebug && window.sinewDebug.ready === true, null, { timeout: 60000 });
        await page.evaluate((c) => window.sinewDebug.measureDrag(c, 1), o.coordinate); // warm-up
        const r = await page.evaluate(({ c, s }) => window.sinewDebug.measureDrag(c, s), { c: o.coordinate, s: o.seconds });
        gpu ??= await page.evaluate(() => window.sinewDebug.gpu);
        canvas ??= await page.locator('#view canvas').first().boundingBox();
        results[v.name].push(r);
        if (!o.json) {
          console.error(`run ${run + 1}/${o.runs} ${v.name.padEnd(8)} ${r.framesPerSecond.toFixed(1)} frames/s, `
            + `${r.poseAnswersPerSecond.toFixed(1)} pose answers/s, round trip ${r.meanPoseRoundTripMs.toFixed(1)} ms, `
            + `${r.inputEventsPerSecond.toFixed(1)} input events/s`);
        }
        await page.close();
      }
    }

    const summary = {};
    for (const v of variants) {
      const rs = results[v.name];
      summary[v.name] = {
        framesPerSecond: median(rs.map((r) => r.framesPerSecond)),
        poseAnswersPerSecond: median(rs.map((r) => r.poseAnswersPerSecond)),
        meanPoseRoundTripMs: median(rs.map((r) => r.meanPoseRoundTripMs)),
        inputEventsPerSecond: median(rs.map((r) => r.inputEventsPerSecond)),
      };
    }
    const ratio = {
      framesPerSecond: summary.current.framesPerSecond / summary.baseline.framesPerSecond,
      poseAnswersPerSecond: summary.current.poseAnswersPerSecond / summary.baseline.poseAnswersPerSecond,
      meanPoseRoundTripMs: summary.current.meanPoseRoundTripMs / summary.baseline.meanPoseRoundTripMs,
    };
    const report = {
      coordinate: o.coordinate,
      seconds: o.seconds,
      runs: o.runs,
      viewport: VIEWPORT,
      canvas: canvas && { width: Math.round(canvas.width), height: Math.round(canvas.height) },
      gpu,
      cpus: os.cpus().length,
      results,
      median: summary,
      ratio,
    };
    if (o.json) {
      console.log(JSON.stringify(report));
    } else {
      const row = (name, s) => `${name.padEnd(30)} ${s.framesPerSecond.toFixed(1).padStart(8)} ${s.poseAnswersPerSecond.toFixed(1).padStart(14)} ${s.meanPoseRoundTripMs.toFixed(1).padStart(15)}`;
      console.log(`measureDrag('${o.coordinate}', ${o.seconds}) x ${o.runs}, medians; WebGL: ${gpu?.renderer}; `
        + `canvas ${report.canvas?.width}x${report.canvas?.height}; ${report.cpus} CPUs`);
      console.log(`${''.padEnd(30)} ${'frames/s'.padStart(8)} ${'pose answers/s'.padStart(14)} ${'round trip (ms)'.padStart(15)}`);
      console.log(row('current', summary.current));
      console.log(row('baseline ?inflight=1&lowres=0', summary.baseline));
      console.log(`${'ratio current / baseline'.padEnd(30)} ${ratio.framesPerSecond.toFixed(2).padStart(8)} ${ratio.poseAnswersPerSecond.toFixed(2).padStart(14)} ${ratio.meanPoseRoundTripMs.toFixed(2).padStart(15)}`);
    }
  } finally {
    if (context) await context.close().catch(() => {});
    if (server.exitCode === null) {
      server.kill('SIGTERM');
      await Promise.race([new Promise((r) => server.once('exit', r)), sleep(5000)]);
      if (server.exitCode === null) server.kill('SIGKILL');
    }
    fs.rmSync(profile, { recursive: true, force: true });
  }
}

main().catch((err) => {
  console.error(`drag-bench: ${err.message}`);
  process.exit(1);
});
