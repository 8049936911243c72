// Frame lookup of the `utm view` data: where drone i is at frame f. Frames are flat arrays
// [i, x, y, z, i, x, y, z, ...] of the drones flying at that time (docs/viewer.md).

/// Per frame, an Int32Array of n entries: the offset of drone i in data.frames[f], -1 if absent.
export function buildIndex(data) {
  const n = data.drones.length;
  return data.frames.map((frame) => {
    const at = new Int32Array(n).fill(-1);
    for (let k = 0; k + 3 < frame.length; k += 4) at[frame[k]] = k;
    return at;
  });
}

/// Writes drone i's position at frame f (linearly towards frame f + 1 by frac in [0, 1] when it
/// is flying in both) into out (a THREE.Vector3); returns false when it is not flying at f.
export function dronePosition(data, index, f, i, frac, out) {
  const k = index[f][i];
  if (k < 0) return false;
  const a = data.frames[f];
  out.set(a[k + 1], a[k + 2], a[k + 3]);
  if (frac > 0 && f + 1 < data.frames.length) {
    const k1 = index[f + 1][i];
    if (k1 >= 0) {
      const b = data.frames[f + 1];
      out.set(a[k + 1] + frac * (b[k1 + 1] - a[k + 1]), a[k + 2] + frac * (b[k1 + 2] - a[k + 2]),
              a[k + 3] + frac * (b[k1 + 3] - a[k + 3]));
    }
  }
  return true;
}
