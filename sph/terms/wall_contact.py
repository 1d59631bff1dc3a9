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

Selected with ``Physics(wall_no_tension=True)``: the fused force pass adds :func:`tension_cut`
to the pressure coefficient of each fluid-wall pair (no second neighbour loop).
"""
from __future__ import annotations

from numba import njit

from .pressure import pressure_coef


@njit(cache=True, inline="always")
def tension_cut(m_j, p_i, rho_i, p_j, rho_j):
    """What to add to the pair's pressure coefficient so that it never attracts: the coefficient
    -m_j (p_i/rho_i^2 + p_j/rho_j^2) multiplies grad_i W_ij = F_ij x_ij (F_ij < 0), so a positive
    coefficient pulls i toward j; return minus it then, else 0."""
    c = pressure_coef(m_j, p_i, rho_i, p_j, rho_j)
    return -c if c > 0.0 else 0.0

