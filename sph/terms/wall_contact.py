"""Walls push, never pull: the fluid-wall pressure pair cut at zero tension.

With Adami dummy walls (Adami, Hu & Adams 2012) the wall pressure is extrapolated from the
fluid, hydrostatic part included; at a free surface touching a wall (the top of the residual
column of a dam break, a run-up tongue) the fluid pressure is slightly negative and the
extrapolated wall pressure more so (the wall particles above the water line see
p_w = p_f + rho_f g . x_wf < 0).  The pair term of eq. (4)

    dv_i/dt = - m_j (p_i / rho_i^2 + p_j / rho_j^2) grad_i W_ij

then attracts the fluid particle toward the wall, and it creeps across the wall surface
(a fraction of a spacing over a few tenths of a second: a leak).  Nothing in the model
provides adhesion (no surface tension, no contact angle), so a wall may only push: for a
fluid particle i and a wall particle j with p_i / rho_i^2 + p_j / rho_j^2 < 0 the pair's
pressure force is removed.  Repulsive pairs and fluid-fluid pairs are untouched, so the
hydrostatic state and every compressive wall load are exactly those of eq. (4).

Used as a force hook (``Simulation(force_hooks=[make_wall_contact_hook(...)])``): it runs
after the fused force pass on the same neighbour list and undoes the attractive pairs.
"""
from __future__ import annotations

import math
from functools import lru_cache

from numba import njit, prange

from ..neighbors import minimum_image
from ..passes import KERNEL_ID, P_H, P_NG, kernel_dw_q
from .pressure import pressure_coef


@njit(cache=True, inline="always")
def tension_cut(m_j, p_i, rho_i, p_j, rho_j):
    """What to add to the pair's pressure coefficient so that it never attracts: the coefficient
    -m_j (p_i/rho_i^2 + p_j/rho_j^2) multiplies grad_i W_ij = F_ij x_ij (F_ij < 0), so a positive
    coefficient pulls i toward j; return minus it then, else 0."""
    c = pressure_coef(m_j, p_i, rho_i, p_j, rho_j)
    return -c if c > 0.0 else 0.0


@lru_cache(maxsize=None)
def make_wall_contact_pass(dim: int, kid: int):
    """acc_i += sum over wall neighbours j of tension_cut(...) grad_i W_ij, fluid i only."""
    DIM, KID = dim, kid

    @njit(cache=True, parallel=True)
    def wall_contact(x, rho, p, m, kind, start, nbr, box_len, prm, acc):
        h, ng = prm[P_H], prm[P_NG]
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
                c = tension_cut(m[j], p[i], rho[i], p[j], rho[j])
                if c == 0.0:
                    continue
                x0 = minimum_image(x[i, 0] - x[j, 0], box_len[0])
                x1 = minimum_image(x[i, 1] - x[j, 1], box_len[1])
                x2 = minimum_image(x[i, 2] - x[j, 2], box_len[2]) if DIM == 3 else 0.0
                q = math.sqrt(x0 * x0 + x1 * x1 + x2 * x2) / h
                if q >= 2.0:  # listed with the Verlet skin but outside the support
                    continue
                f = c * ng * kernel_dw_q(KID, q)
                a0 += f * x0
                a1 += f * x1
                a2 += f * x2
            acc[i, 0] += a0
            acc[i, 1] += a1
            if DIM == 3:
                acc[i, 2] += a2

    return wall_contact


def make_wall_contact_hook(dim: int, kernel: str):
    """A force hook ``hook(sim)`` applying :func:`tension_cut` to every fluid-wall pair."""
    wall_contact = make_wall_contact_pass(dim, KERNEL_ID[kernel])

    def hook(sim):
        pa = sim.pa
        start, nbr = sim.neighbours
        wall_contact(pa.x, pa.rho, pa.p, pa.m, pa.kind, start, nbr, sim.grid.box_len, sim.prm, sim.acc)

    return hook
