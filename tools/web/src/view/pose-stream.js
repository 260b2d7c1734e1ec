// POST /api/pose with at most one request in flight: while one is out, later poses only mark the
// stream dirty, and the newest pose is sent when the answer arrives. A slider therefore never queues a
// backlog of stale poses, and the view follows the hand at the server's rate.

export function createPoseStream(app, onGeometry) {
  let inFlight = false;
  let dirty = false;
  let idleWaiters = [];
  const stats = { requests: 0, applied: 0, lastMs: 0, times: [], latencies: [] };

  async function send() {
    inFlight = true;
    dirty = false;
    const pose = { ...app.pose };
    const t0 = performance.now();
    stats.requests += 1;
    try {
      const geometry = await app.api.post('/api/pose', { pose });
      const now = performance.now();
      stats.lastMs = now - t0;
      stats.latencies.push(stats.lastMs);
      if (stats.latencies.length > 200) stats.latencies.shift();
      stats.times.push(now);
      while (stats.times.length && now - stats.times[0] > 2000) stats.times.shift();
      stats.applied += 1;
      geometry.pose = pose;
      app.geometry = geometry;
      onGeometry(geometry);
      app.emit('geometry', geometry);
    } catch (err) {
      app.report(err, 'pose');
    } finally {
      inFlight = false;
      if (dirty) {
        send();
      } else {
        const waiters = idleWaiters;
        idleWaiters = [];
        waiters.forEach((fn) => fn());
      }
    }
  }

  function request() {
    if (inFlight) {
      dirty = true;
      return;
    }
    send();
  }

  // Resolves once the view shows the newest pose (tests and playback wait on it).
  function idle() {
    if (!inFlight && !dirty) return Promise.resolve();
    return new Promise((resolve) => idleWaiters.push(resolve));
  }

  function updatesPerSecond() {
    const now = performance.now();
    return stats.times.filter((t) => now - t <= 1000).length;
  }

  return { request, idle, stats, updatesPerSecond };
}
