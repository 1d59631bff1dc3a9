"""The hydrostatic part of a dummy wall particle's pressure (Adami, Hu & Adams 2012, eq. 27), split into
the wall's normal and its tangent.

Adami extrapolates the fluid's pressure onto wall particle w as

    p_w = sum_f [p_f + rho_f b_w . x_wf] W_wf / sum_f W_wf,      b_w = g - a_w,  x_wf = x_w - x_f.

b_w . x_wf is the pressure jump from the fluid particle to the wall particle that the momentum equation
grad p = rho (g - a) gives.  Across the wall, the fluid moves with the wall, so a = a_w there.  Along
the wall it need not: the fluid slides, falls or climbs.  Yet the formula applies a_w along the wall
too, as if the fluid there were held at the wall's acceleration.

Beside a vertical wall this holds thin water up.  A thin film or a lone drop in free fall has almost no
pressure of its own, yet the wall particles below it take p_f + rho g dz (and push it up), and those
above it take p_f - rho g dz (and pull it up).  Measured: a lone particle beside a vertical wall falls at
0.69 g, a 2 x 4 blob at 0.85 g (benchmarks/wall_film_fall.py).

This term takes each direction's own acceleration:

    b_w . x_wf  ->  (b_w . n)(n . x_wf) + b_f . x_wf - (b_f . n)(n . x_wf),      b_f = g - a_f,

where n is the wall's unit normal and a_f the fluid neighbour's acceleration (the last evaluation's).

- In still water (a_f = 0) and across the wall, it is Adami's, exactly.
- A film falling freely beside a vertical wall (a_f = g) gets the film's own pressure, as a mirror
  (ghost) particle would.  So does a jet decelerating as it climbs the wall.

n is the unit normal of the wall surface nearest the wall particle (its sign does not matter).  The
geometry builders give it (``sph.boundary.box_normals``, ``polyline_normals``).  A wall particle
without one (n = 0) keeps Adami's b_w . x_wf.
"""
from __future__ import annotations

from numba import njit


@njit(cache=True, inline="always")
def hydrostatic_jump(bw0, bw1, bw2, bf0, bf1, bf2, d0, d1, d2, n0, n1, n2):
    """The jump b . x_wf: b_w's part along the normal n, b_f's along the wall; b_w . x_wf where n = 0."""
    nn = n0 * n0 + n1 * n1 + n2 * n2
    if nn == 0.0:
        return bw0 * d0 + bw1 * d1 + bw2 * d2
    dn = (d0 * n0 + d1 * n1 + d2 * n2) / nn
    return (bw0 * n0 + bw1 * n1 + bw2 * n2) * dn + (bf0 * d0 + bf1 * d1 + bf2 * d2) \
        - (bf0 * n0 + bf1 * n1 + bf2 * n2) * dn
