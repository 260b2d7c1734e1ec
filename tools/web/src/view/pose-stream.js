// POST /api/pose with at most two requests in flight: while both are out, later poses only mark the
// stream dirty, and the newest pose is sent when an answer arrives. A slider therefore never queues a
// backlog of stale poses. Two, not one, because most of a round trip is the browser's own latency
// (its network process, the main thread busy drawing), not the server's 1-2 ms: a second request
// overlaps that wait, and answers arriving out of order are dropped (newest wins).

// ?inflight=1 restores the single request, to measure against.
const MAX_IN_FLIGHT = Number(new URLSearchParams(window.location.search).get('inflight')) || 2;

export function createPoseStream(app, onGeometry) {
  let inFlight = 0;
  let dirty = false;
  let sent = 0;       // sequence number of the newest request
  let shown = 0;      // sequence number of the newest answer applied
  let idleWaiters = [];
  const stats = { requests: 0, applied: 0, dropped: 0, lastMs: 0, times: [], latencies: [] };

  async function send() {
    inFlight += 1;
    dirty = false;
    const pose = { ...app.pose };
    const seq = ++sent;
    const t0 = performance.now();
    stats.requests += 1;
    try {
      const geometry = await app.api.post('/api/pose', { pose });
      const now = performance.now();
      stats.lastMs = now - t0;
      stats.latencies.push(stats.lastMs);
      if (stats.latencies.length > 200) stats.latencies.shift();
      if (seq < shown) {
        stats.dropped += 1;
      } else {
        shown = seq;
        stats.times.push(now);
        while (stats.times.length && now - stats.times[0] > 2000) stats.times.shift();
        stats.applied += 1;
        geometry.pose = pose;
        app.geometry = geometry;
        onGeometry(geometry);
        app.emit('geometry', geometry);
      }
    } catch (err) {
      app.report(err, 'pose');
    } finally {
      inFlight -= 1;
      if (dirty) {
        send();
      } else if (inFlight === 0) {
        const waiters = idleWaiters;
        idleWaiters = [];
        waiters.forEach((fn) => fn());
      }
    }
  }

  function request() {
    if (inFlight >= MAX_IN_FLIGHT) {
      dirty = true;
      return;
    }
    send();
  }

  // Resolves once the view shows the newest pose (tests and playback wait on it).
  function idle() {
    if (inFlight === 0 && !dirty) return Promise.resolve();
    return new Promise((resolve) => idleWaiters.push(resolve));
  }

  function updatesPerSecond() {
    const now = performance.now();
    return stats.times.filter((t) => now - t <= 1000).length;
  }

  return { request, idle, stats, updatesPerSecond };
}
