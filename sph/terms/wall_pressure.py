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

This term keeps Adami's jump across the wall and scales the jump along it by how much of its weight the
fluid there actually carries:

    b_w . x_wf  ->  (b_w . n)(n . x_wf) + s (b_t . x_wf),
    b_t = b_w - (b_w . n) n,    s = clamp((b_f . b_t) / |b_t|^2, 0, 1),    b_f = g - a_f,

where n is the wall's unit normal and a_f the fluid neighbour's acceleration (the last evaluation's).

- Where the fluid moves with the wall (still water, a_f = a_w), s = 1: Adami's exactly.
- A film falling freely beside a vertical wall (a_f = g) has s = 0: it keeps its own pressure, as a
  mirror (ghost) particle would.  So does a jet decelerating at g as it climbs the wall.
- Across a flat bed b_t = 0, so the bed keeps Adami's whole term.

The clamp keeps the along-wall jump between none (a mirror particle's) and Adami's.  Without it, an
impact's accelerations (hundreds of g) fed back into the wall pressure and on into the next step's
accelerations: tsunami-bowl's quick flat run diverged at t = 1.99 s (measured 2026-12-21 session 16).

n is the unit normal of the wall surface nearest the wall particle (its sign does not matter).  The
geometry builders give it (``sph.boundary.box_normals``, ``polyline_normals``).  A wall particle
without one (n = 0) keeps Adami's b_w . x_wf.
"""
from __future__ import annotations

from numba import njit


@njit(cache=True, inline="always")
def hydrostatic_jump(bw0, bw1, bw2, bf0, bf1, bf2, d0, d1, d2, n0, n1, n2):
    """The jump (b_w . n)(n . x_wf) + s (b_t . x_wf) for the wall's b_w = g - a_w, the fluid's b_f = g - a_f,
    x_wf = (d0, d1, d2) and the wall normal n (any length or sign); Adami's b_w . x_wf where n = 0."""
    nn = n0 * n0 + n1 * n1 + n2 * n2
    if nn == 0.0:
        return bw0 * d0 + bw1 * d1 + bw2 * d2
    bn = (bw0 * n0 + bw1 * n1 + bw2 * n2) / nn
    t0, t1, t2 = bw0 - bn * n0, bw1 - bn * n1, bw2 - bn * n2      # b_w along the wall
    tt = t0 * t0 + t1 * t1 + t2 * t2
    jump = bn * (d0 * n0 + d1 * n1 + d2 * n2)
    if tt > 0.0:
        s = min(max((bf0 * t0 + bf1 * t1 + bf2 * t2) / tt, 0.0), 1.0)
        jump += s * (t0 * d0 + t1 * d1 + t2 * d2)
    return jump
