"""The boundaries of the box [-L/2, L/2] in the numpy twin (csrc/sph_boundary.c and .h;
docs/physics.md section 12): reflecting walls by mirror images (12.1) and the periodic box
(12.2), both built in one place (`images`).

walls: mirror images x' = -L - x (left) or L - x (right), v' = -v; periodic: images
x' = x - L (beyond the left end, of the rightmost particles) or x + L (beyond the right end,
of the leftmost), v' = v. Every other field is copied; images are made for each real particle
within R max(h) of an end. Since h <= h_cap is enforced (L/R with walls, L/(2R) in the
periodic box: sim.py), a single image per end covers every kernel support. The periodic box's
wrap of the positions belongs to the sort (particles.py), as in csrc/sph_particles.c.
"""

import numpy as np

#: The boundaries (docs/physics.md section 12): reflecting walls by mirror images (12.1) and the
#: periodic box (12.2). The one each scene names is scenes.SCENE_BOUNDARY (12.2, last paragraph).
BOUNDARIES = ("walls", "periodic")


def images(sim, x, reach):
    """The one place that builds the images of both boundaries (docs/physics.md 12.1, 12.2).

    Returns the real + image positions X (sorted), the source index of each, the image count
    on the left, and the sign each entry's velocity carries (+1 real, -1 mirror image,
    +1 periodic image). Every image within `reach` of an end of the box is made:
    walls: x' = -L - x_j (left, of the particles within reach of -L/2) and L - x_j (right),
    v' = -v_j; periodic: x' = x_j - L (left, of the rightmost particles, those within reach
    of L/2) and x_j + L (right, of the leftmost), v' = v_j."""
    n, L, half = sim.n, sim.width, sim.width / 2
    real = np.arange(n)
    if sim.periodic:
        left = np.arange(int(np.searchsorted(x, half - reach, side="left")), n)
        right = np.arange(int(np.searchsorted(x, -half + reach, side="right")))
        Xl, Xr, sign = x[left] - L, x[right] + L, 1.0
    else:
        left = np.arange(int(np.searchsorted(x, -half + reach, side="right")) - 1, -1, -1)
        right = np.arange(n - 1, int(np.searchsorted(x, half - reach, side="left")) - 1, -1)
        Xl, Xr, sign = -L - x[left], L - x[right], -1.0
    src = np.concatenate([left, real, right])
    X = np.concatenate([Xl, x, Xr])
    vsign = np.concatenate([np.full(left.size, sign), np.ones(n), np.full(right.size, sign)])
    return X, src, left.size, vsign
