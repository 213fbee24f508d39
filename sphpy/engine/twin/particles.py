"""The particles' order and their pairs in the numpy twin (csrc/sph_particles.c;
docs/physics.md sections 12.2, 13.1-13.3).

Particles are kept sorted by x (stable re-sort after every update of y, counting the
inversions removed), so each particle's neighbours form a contiguous window of the sorted
real+image positions, found with np.searchsorted (density.py, forces.py). Pairs are stored flat
(CSR-like: one entry per (a, b) pair, no N x N matrices and no padding) and reduced with
np.bincount. In the periodic box x is wrapped into [-L/2, L/2) after every update (once), and
the arrays are rotated by (wraps at the right end) - (wraps at the left end) before the sort,
so that crossing the seam is no order change.
"""

import numpy as np


def window_pairs(lo, hi):
    """Flat (a, b) pairs for the windows b in [lo[a], hi[a]) (CSR expansion)."""
    counts = hi - lo
    a = np.repeat(np.arange(lo.size), counts)
    start = np.cumsum(counts) - counts
    b = np.arange(a.size) + np.repeat(lo - start, counts)
    return a, b


def count_inversions(p):
    """Number of pairs i < j with p[i] > p[j], for a permutation p of 0..n-1.

    Used for `order_changes`: with p the stable argsort of the positions, this is the number of
    inversions the sort removes. Inversions can only occur inside the blocks where the prefix
    maximum of p runs ahead of the index, so only those elements are counted, by a vectorised
    bottom-up merge count (O(m log^2 m) for m displaced elements).
    """
    p = np.asarray(p, dtype=np.int64)
    n = p.size
    if n < 2:
        return 0
    block_end = np.maximum.accumulate(p) == np.arange(n)
    single = block_end & np.concatenate(([True], block_end[:-1]))
    s = p[~single]
    m = s.size
    if m == 0:
        return 0
    r = np.empty(m, dtype=np.int64)
    r[np.argsort(s, kind="stable")] = np.arange(m)
    pos = np.arange(m)
    count = 0
    width = 1
    while width < m:
        blk = pos // (2 * width)
        right = (pos % (2 * width)) >= width
        key = blk * m + r                 # r is sorted inside every chunk of `width`
        left_keys = key[~right]           # globally ascending
        right_keys = key[right]
        block_stop = np.searchsorted(left_keys, (blk[right] + 1) * m, side="left")
        not_greater = np.searchsorted(left_keys, right_keys, side="right")
        count += int((block_stop - not_greater).sum())
        r = np.sort(key) - blk * m        # now sorted inside every chunk of 2 * width
        width *= 2
    return count


def wrap(sim, carry, positions=0):
    """Periodic box (docs/physics.md section 12.2): wrap x into [-L/2, L/2) once
    (x >= L/2 -> x - L, x < -L/2 -> x + L), the first `positions` arrays of `carry` (saved
    positions: rk2's y0) by the same amount, then move the particles wrapped at the left end
    (the first entries) to the back and those wrapped at the right end (the last) to the
    front of every per-particle array (and `carry`), so that crossing the seam is no order
    change for the sort that follows. With walls nothing happens."""
    if not sim.periodic:
        return carry
    L, half = sim.width, sim.width / 2
    right = sim.x >= half
    left = sim.x < -half
    if not (right.any() or left.any()):
        return carry
    shift = np.where(right, -L, np.where(left, L, 0.0))
    sim.x = sim.x + shift
    carry = tuple(a + shift if i < positions else a for i, a in enumerate(carry))
    n, nl, nr = sim.n, int(np.count_nonzero(left)), int(np.count_nonzero(right))

    def reorder(a):
        a = np.roll(a, -nl)
        a[:n - nl] = np.roll(a[:n - nl], nr)
        return a
    sim.x, sim.v, sim.u, sim.m, sim.h, sim.alpha = (
        reorder(a) for a in (sim.x, sim.v, sim.u, sim.m, sim.h, sim.alpha))
    return tuple(reorder(a) for a in carry)


def sort(sim, carry):
    """Stable re-sort by x; every per-particle array (and `carry`) moves with its particle."""
    x = sim.x
    if not np.any(x[1:] < x[:-1]):
        return carry
    p = np.argsort(x, kind="stable")
    sim.order_changes += count_inversions(p)
    sim.x, sim.v, sim.u, sim.m, sim.h = x[p], sim.v[p], sim.u[p], sim.m[p], sim.h[p]
    sim.alpha = sim.alpha[p]
    return tuple(a[p] for a in carry)
