// Where a time falls in a list of frame times (strictly increasing): the frames before and after it and
// the weight of the later one, clamped to the first and last frame. Motions and marker trials share it.
export function frameBracket(times, time) {
  let lo = 0;
  let hi = times.length - 1;
  if (time <= times[0]) hi = 0;
  else if (time >= times[hi]) lo = hi;
  else {
    while (hi - lo > 1) {
      const mid = (lo + hi) >> 1;
      if (times[mid] <= time) lo = mid;
      else hi = mid;
    }
  }
  return { lo, hi, w: hi > lo ? (time - times[lo]) / (times[hi] - times[lo]) : 0 };
}
