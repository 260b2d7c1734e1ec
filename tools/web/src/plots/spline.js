// The curve the joint editor draws through its knots while they are dragged, before the server has the
// edit: the engine's SimmSpline (Forsythe, Malcolm & Moler, end third derivatives from divided
// differences; engine/math/simm_spline.cpp), so the preview is the curve the knee will follow.
// Cubic-spline interpolation commutes with rescaling x, so degrees give the same curve as radians.

export function simmSpline(x, y) {
  const n = x.length;
  const b = new Array(n).fill(0);
  const c = new Array(n).fill(0);
  const d = new Array(n).fill(0);
  if (n === 2) {
    b[0] = b[1] = (y[1] - y[0]) / (x[1] - x[0]);
  } else if (n > 2) {
    const nm1 = n - 1;
    d[0] = x[1] - x[0];
    c[1] = (y[1] - y[0]) / d[0];
    for (let i = 1; i < nm1; i++) {
      d[i] = x[i + 1] - x[i];
      b[i] = 2 * (d[i - 1] + d[i]);
      c[i + 1] = (y[i + 1] - y[i]) / d[i];
      c[i] = c[i + 1] - c[i];
    }
    b[0] = -d[0];
    b[nm1] = -d[n - 2];
    c[0] = 0;
    c[nm1] = 0;
    if (n > 3) {
      const d1 = c[2] / (x[3] - x[1]) - c[1] / (x[2] - x[0]);
      const d2 = c[n - 2] / (x[n - 1] - x[n - 3]) - c[n - 3] / (x[n - 2] - x[n - 4]);
      c[0] = (d1 * d[0] * d[0]) / (x[3] - x[0]);
      c[nm1] = (-d2 * d[n - 2] * d[n - 2]) / (x[n - 1] - x[n - 4]);
    }
    for (let i = 1; i < n; i++) {
      const t = d[i - 1] / b[i - 1];
      b[i] -= t * d[i - 1];
      c[i] -= t * c[i - 1];
    }
    c[nm1] /= b[nm1];
    for (let j = 0; j < nm1; j++) {
      const i = nm1 - 1 - j;
      c[i] = (c[i] - d[i] * c[i + 1]) / b[i];
    }
    b[nm1] = (y[nm1] - y[n - 2]) / d[n - 2] + d[n - 2] * (c[n - 2] + 2 * c[nm1]);
    for (let i = 0; i < nm1; i++) {
      b[i] = (y[i + 1] - y[i]) / d[i] - d[i] * (c[i + 1] + 2 * c[i]);
      d[i] = (c[i + 1] - c[i]) / d[i];
      c[i] = 3 * c[i];
    }
    c[nm1] = 3 * c[nm1];
    d[nm1] = d[n - 2];
  }
  return (xv) => {
    if (n === 0) return 0;
    if (n === 1) return y[0];
    if (xv < x[0]) return y[0] - (x[0] - xv) * b[0];
    if (xv > x[n - 1]) return y[n - 1] + (xv - x[n - 1]) * b[n - 1];
    let k = 0;
    while (k < n - 2 && xv > x[k + 1]) k++;
    const dx = xv - x[k];
    return y[k] + dx * (b[k] + dx * (c[k] + dx * d[k]));
  };
}

export function piecewiseLinear(x, y) {
  return (xv) => {
    const n = x.length;
    if (n === 1) return y[0];
    let k = 0;
    while (k < n - 2 && xv > x[k + 1]) k++;
    const t = (xv - x[k]) / (x[k + 1] - x[k]);
    return y[k] + t * (y[k + 1] - y[k]);
  };
}

/** Natural cubic spline (second derivative zero at both ends), as GCVSpline of degree 3 nearly is. */
export function naturalSpline(x, y) {
  const n = x.length;
  if (n < 3) return piecewiseLinear(x, y);
  const m = new Array(n).fill(0);
  const a = new Array(n).fill(0);
  const bb = new Array(n).fill(0);
  const r = new Array(n).fill(0);
  for (let i = 1; i < n - 1; i++) {
    const h0 = x[i] - x[i - 1];
    const h1 = x[i + 1] - x[i];
    a[i] = h0;
    bb[i] = 2 * (h0 + h1);
    r[i] = 6 * ((y[i + 1] - y[i]) / h1 - (y[i] - y[i - 1]) / h0);
  }
  for (let i = 2; i < n - 1; i++) {
    const w = a[i] / bb[i - 1];
    bb[i] -= w * (x[i] - x[i - 1]);
    r[i] -= w * r[i - 1];
  }
  for (let i = n - 2; i >= 1; i--) m[i] = (r[i] - (x[i + 1] - x[i]) * m[i + 1]) / bb[i];
  return (xv) => {
    let k = 0;
    while (k < n - 2 && xv > x[k + 1]) k++;
    const hk = x[k + 1] - x[k];
    const t0 = x[k + 1] - xv;
    const t1 = xv - x[k];
    return (m[k] * t0 ** 3 + m[k + 1] * t1 ** 3) / (6 * hk)
      + (y[k] / hk - (m[k] * hk) / 6) * t0 + (y[k + 1] / hk - (m[k + 1] * hk) / 6) * t1;
  };
}

export function curveFor(kind, x, y) {
  if (kind === 'piecewise_linear' || kind === 'linear') return piecewiseLinear(x, y);
  if (kind === 'natural_spline') return naturalSpline(x, y);
  return simmSpline(x, y);
}
