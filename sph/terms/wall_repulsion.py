"""A short-range repulsion from wall particles, the safety net that keeps thin films out of walls.

Adami dummy walls (Adami, Hu & Adams 2012) push fluid through the extrapolated wall
pressure.  A film one or two particles thick (water running over a sea wall's crest,
a jet falling down its back face) carries almost no pressure, and a stretched film carries
tension (WCSPH's negative pressure), so it is pulled in and sinks between the outer wall
rows.  Monaghan's (1994) Lennard-Jones boundary force stops that:

    dv_i/dt += sum_{j wall, r_ij < r0} D [(r0 / r_ij)^12 - (r0 / r_ij)^4] x_ij / r_ij^2

(Monaghan 1994, "Simulating free surface flows with SPH", J. Comput. Phys. 110, eq. 3.1;
D ~ 5 g H, the square of the largest speed, with H the water depth).  With r0 below the
lattice spacing it is exactly zero for fluid at rest on a wall (fluid and wall particles
stand one spacing apart) and acts only on a fluid particle already closer to a wall
particle than r0.  Selected with ``Physics(wall_repulsion=(r0, D))``; the fused force pass
adds it for each fluid-wall pair.
"""
from __future__ import annotations

from numba import njit


@njit(cache=True, inline="always")
def lennard_jones_coef(r2, r0, d):
    """D [(r0/r)^12 - (r0/r)^4] / r^2 for r < r0, else 0: multiplies x_ij (fluid i, wall j)."""
    if r2 >= r0 * r0 or r2 <= 0.0:
        return 0.0
    s2 = r0 * r0 / r2
    s4 = s2 * s2
    return d * (s4 * s4 * s4 - s4) / r2

