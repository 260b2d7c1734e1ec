// What the browser tests and the drag benchmark share: where the pieces are (environment, with
// defaults relative to the source tree), Chromium's flags, a free port, and waiting for `sinew serve`.
import net from 'node:net';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

export const here = path.dirname(fileURLToPath(import.meta.url));
export const root = path.resolve(here, '../..');
export const bin = process.env.SINEW_BIN || path.join(root, 'build/bin/sinew');
export const modelFile = process.env.SINEW_MODEL || path.join(root, 'models/delp1990/model.yaml');
export const webRoot = process.env.SINEW_WEB_ROOT || path.join(root, 'tools/web/dist');
export const geometry = process.env.SINEW_GEOMETRY || path.resolve(root, '../shared/reference/geometry');
export const chromiumPath = process.env.SINEW_CHROMIUM || '/usr/bin/chromium';

// Without the background-networking flags Chromium keeps dialling Google's hosts, which this closed
// network refuses; --disable-gpu gives WebGL on SwiftShader.
export const CHROMIUM_FLAGS = ['--headless', '--no-sandbox', '--disable-gpu', '--no-first-run',
  '--disable-background-networking', '--disable-component-update', '--disable-sync'];

export const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

export function freePort() {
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

/** Resolves once the server answers index.html; throws with its log if it exits or never answers. */
export async function waitForServer(base, child, log, timeoutMs = 90000) {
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
