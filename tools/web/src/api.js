// The HTTP API of `sinew serve` (docs/web-api.md). Every request names this browser's session, so
// that each client edits its own copy of the model. An expired session (the server keeps the 32 used
// last) is replaced once, and onRenewed listeners are told: the new session holds the model as loaded,
// so the page must say so and reload what it shows (main.js).

export class ApiError extends Error {
  constructor(message, status) {
    super(message);
    this.status = status;
  }
}

export function createApi(base = '') {
  let session = null;
  let opening = null;
  let renewing = null;
  const renewedListeners = new Set();

  // Replaces the session `used` (answered "unknown session") once, however many requests in flight
  // carried it: the first of them opens the new session, the others wait for it and retry on it.
  async function renew(used) {
    if (session === used && !renewing) {
      session = null;
      renewing = openSession()
        .then((fresh) => {
          for (const fn of [...renewedListeners]) {
            try {
              fn({ previous: used, session: fresh });
            } catch (err) {
              console.error('sinew: a session-renewed listener failed', err);
            }
          }
          return fresh;
        })
        .finally(() => { renewing = null; });
    }
    if (renewing) await renewing;
    else if (!session) await openSession();
  }

  async function openSession() {
    if (!opening) {
      opening = (async () => {
        const res = await fetch(`${base}/api/sessions`, { method: 'POST', headers: { 'Content-Type': 'application/json' }, body: '{}' });
        const body = await readBody(res);
        if (!res.ok) throw new ApiError(errorMessage(res, body), res.status);
        session = body.session;
        return session;
      })().finally(() => { opening = null; });
    }
    return opening;
  }

  async function request(method, path, body, retried = false) {
    if (renewing) await renewing;
    if (!session) await openSession();
    const used = session;
    const init = { method, headers: { 'X-Sinew-Session': used } };
    if (body !== undefined) {
      init.headers['Content-Type'] = 'application/json';
      init.body = JSON.stringify(body);
    }
    const res = await fetch(base + path, init);
    const data = await readBody(res);
    if (!res.ok) {
      const message = errorMessage(res, data);
      // The server drops the least recently used session beyond 32; a new one starts from the model
      // as loaded, which is better than a dead page, and the listeners tell the person.
      if (res.status === 404 && !retried && /unknown session/i.test(message)) {
        await renew(used);
        return request(method, path, body, true);
      }
      throw new ApiError(message, res.status);
    }
    return data;
  }

  return {
    get: (path) => request('GET', path),
    post: (path, body = {}) => request('POST', path, body),
    patch: (path, body = {}) => request('PATCH', path, body),
    put: (path, body = {}) => request('PUT', path, body),
    del: (path) => request('DELETE', path),
    open: openSession,
    get session() { return session; },
    // fn({previous, session}) after an expired session was replaced; returns an unsubscribe function.
    onRenewed(fn) {
      renewedListeners.add(fn);
      return () => renewedListeners.delete(fn);
    },
    // For downloads (a link cannot send a header): the session goes in the query.
    url(path) {
      const sep = path.includes('?') ? '&' : '?';
      return `${base}${path}${sep}session=${encodeURIComponent(session ?? '')}`;
    },
  };
}

async function readBody(res) {
  const text = await res.text();
  if (!text) return null;
  try {
    return JSON.parse(text);
  } catch {
    return text;
  }
}

function errorMessage(res, body) {
  if (body && typeof body === 'object' && body.error) return body.error;
  if (typeof body === 'string' && body.trim()) return `${res.status}: ${body.trim().slice(0, 200)}`;
  return `${res.status} ${res.statusText}`;
}
