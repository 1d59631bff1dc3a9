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
particle than r0.  It runs as a force hook on the simulation's neighbour list.
"""
from __future__ import annotations

import math
from functools import lru_cache

from numba import njit, prange

from ..neighbors import minimum_image


@njit(cache=True, inline="always")
def lennard_jones_coef(r2, r0, d):
    """D [(r0/r)^12 - (r0/r)^4] / r^2 for r < r0, else 0: multiplies x_ij (fluid i, wall j)."""
    if r2 >= r0 * r0 or r2 <= 0.0:
        return 0.0
    s2 = r0 * r0 / r2
    s4 = s2 * s2
    return d * (s4 * s4 * s4 - s4) / r2


@lru_cache(maxsize=None)
def make_wall_repulsion_pass(dim: int):
    """acc_i += sum over wall neighbours j of lennard_jones_coef * x_ij, fluid i only."""
    DIM = dim

    @njit(cache=True, parallel=True)
    def wall_repulsion(x, kind, start, nbr, box_len, r0, d, acc):
        for i in prange(x.shape[0]):
            if kind[i] != 0:
                continue
            a0 = 0.0
            a1 = 0.0
            a2 = 0.0
            for s in range(start[i], start[i + 1]):
                j = nbr[s]
                if kind[j] == 0:
                    continue
                x0 = minimum_image(x[i, 0] - x[j, 0], box_len[0])
                x1 = minimum_image(x[i, 1] - x[j, 1], box_len[1])
                x2 = minimum_image(x[i, 2] - x[j, 2], box_len[2]) if DIM == 3 else 0.0
                c = lennard_jones_coef(x0 * x0 + x1 * x1 + x2 * x2, r0, d)
                a0 += c * x0
                a1 += c * x1
                a2 += c * x2
            acc[i, 0] += a0
            acc[i, 1] += a1
            if DIM == 3:
                acc[i, 2] += a2

    return wall_repulsion


def make_wall_repulsion_hook(dim: int, r0: float, strength: float):
    """A force hook ``hook(sim)`` adding the repulsion to sim.acc (range r0 [m], D = strength [m^2/s^2])."""
    if not (r0 > 0 and strength >= 0 and math.isfinite(r0 * strength)):
        raise ValueError(f"wall repulsion needs r0 > 0 and strength >= 0, got {r0}, {strength}")
    wall_pass = make_wall_repulsion_pass(dim)

    def hook(sim):
        pa = sim.pa
        start, nbr = sim.neighbours
        wall_pass(pa.x, pa.kind, start, nbr, sim.grid.box_len, r0, strength, sim.acc)

    return hook
