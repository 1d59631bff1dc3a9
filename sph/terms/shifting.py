"""Particle shifting with free-surface detection (Lind, Xu, Stansby & Rogers 2012, J. Comput. Phys. 231:1499).

Fick's-law shifting moves each fluid particle down the gradient of the particle concentration,

    dr_i = -A h^2 grad C_i,   grad C_i = sum_j V_j (1 + R (W_ij / W(s_ij))^n) grad_i W_ij

(V_j = m_j / rho_j; the bracket is Monaghan's (2000) anti-clumping term with R = 0.2, n = 4 as
Lind et al. use it), so the particles keep a near-uniform spacing without a net drift.  Its reference
spacing is the pair's own, s_ij = (s_i + s_j) / 2 with s_i = V_i^(1/d) (Lind et al.'s W(dx) on a uniform
lattice): the flume's bed-fitted still water stands in rows D / round(D / dz) apart, and against W(dx) the
term pushed rows closer than dx apart, so the water over BP4's slope stood 0.06 dx high (2026-12-24
session 23; 0.03 dx against W(s_ij), session 24).  At a free
surface grad C points out of the water for want of neighbours, not of disorder: there the shift
keeps only its part tangent to the surface, dr - (dr . n) n with n = grad C / |grad C|, and a
particle whose position divergence div r_i = -sum_j V_j x_ij . grad_i W_ij is below
DIV_SURFACE (full support gives the dimension, d) lies in the surface band and is not shifted
normally.  The shift is capped at CAP h a step (Lind et al. cap it at a fraction of the spacing).

The pair function and the row are scalars only (no allocation), the shape of the rows in
sph/passes.py, so the row can become a pass on both backends; for now :func:`shifting_hook`
applies it through Simulation's force hooks, once per force evaluation.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from ..kernels import wendland_dw_q, wendland_w
from ..neighbors import minimum_image

R_ANTICLUMP = 0.2      # Monaghan (2000) tensile-correction strength, as Lind et al. (2012)
N_ANTICLUMP = 4
# div r below this (2D: 2 in the bulk) marks the free-surface band, shifted only along the surface.  Lind
# et al.'s 1.5 marks only the outermost row: on a solitary wave (benchmarks/flume_decay.py, dx = d/7.5) the
# rows beneath it were then pushed up and the crest grew by 2.2 % of H per depth travelled; 1.9 takes the
# band about 2 rows deep and keeps the crest from growing (loss 0.022 H per depth, 0.020 without shifting).
# Measured again 2026-12-24 session 24 (the same run, 12 d, 2629 particles, 3360 steps; the flume's later
# numerics): loss 0.0076 H per depth without shifting, crest 1.009 H at the end; with shifting against W(dx)
# 0.0052, crest 1.020 H (the rows d / round(d / dx) = 0.94 dx apart spread, and the water stood higher); against
# each pair's own W(s_ij) 0.0097, crest 0.977 H: a little more loss than without shifting, as a smoothing
# step gives, where W(dx) gave less by lifting the water
DIV_SURFACE = 1.9
CAP = 0.05             # the largest shift in a step, in units of h


@njit(cache=True, inline="always")
def shifting_pair(vol_j, dw_over_r, w_over_ws):
    """Coefficient of x_ij in V_j (1 + R (W_ij/W(s_ij))^4) grad_i W_ij (grad_i W = dw_over_r x_ij)."""
    return vol_j * (1.0 + R_ANTICLUMP * w_over_ws ** N_ANTICLUMP) * dw_over_r


@njit(cache=True, inline="always")
def shifting_row(i, dim, x, m, rho, kind, start, nbr, box_len, h, ng, sp, coef, div_s, out):
    """out[i] = -coef grad C_i, tangential only where div r < div_s (the free surface), capped at CAP h
    (Wendland C2); sp: each particle's own spacing V^(1/d), the anti-clumping's reference."""
    out[i, 0] = 0.0
    out[i, 1] = 0.0
    if dim == 3:
        out[i, 2] = 0.0
    if kind[i] != 0:
        return
    inv_h = 1.0 / h
    g0 = 0.0
    g1 = 0.0
    g2 = 0.0
    div = 0.0
    for s in range(start[i], start[i + 1]):
        j = nbr[s]
        if j == i:
            continue
        d0 = minimum_image(x[i, 0] - x[j, 0], box_len[0])
        d1 = minimum_image(x[i, 1] - x[j, 1], box_len[1])
        d2 = minimum_image(x[i, 2] - x[j, 2], box_len[2]) if dim == 3 else 0.0
        r2 = d0 * d0 + d1 * d1 + d2 * d2
        q = math.sqrt(r2) * inv_h
        if q >= 2.0:
            continue
        dwr = ng * wendland_dw_q(q)   # Wendland C2 |grad W| / r
        vol = m[j] / rho[j]
        ws = wendland_w(0.5 * (sp[i] + sp[j]) * inv_h)   # W at the pair's own spacing (normalisation cancels)
        c = shifting_pair(vol, dwr, wendland_w(q) / ws if ws > 0.0 else 0.0)
        g0 += c * d0
        g1 += c * d1
        g2 += c * d2
        div -= vol * dwr * r2
    s0 = -coef * g0
    s1 = -coef * g1
    s2 = -coef * g2
    if div < div_s:
        gn = math.sqrt(g0 * g0 + g1 * g1 + g2 * g2)
        if gn > 0.0:
            n0, n1, n2 = g0 / gn, g1 / gn, g2 / gn
            sn = s0 * n0 + s1 * n1 + s2 * n2
            s0 -= sn * n0
            s1 -= sn * n1
            s2 -= sn * n2
    sm = math.sqrt(s0 * s0 + s1 * s1 + s2 * s2)
    cap = CAP * h
    if sm > cap:
        s0 *= cap / sm
        s1 *= cap / sm
        s2 *= cap / sm
    out[i, 0] = s0
    out[i, 1] = s1
    if dim == 3:
        out[i, 2] = s2


@njit(cache=True, parallel=True)
def shifting_pass(idx, dim, x, m, rho, kind, start, nbr, box_len, h, ng, sp, coef, div_s, out):
    for k in prange(idx.shape[0]):
        shifting_row(idx[k], dim, x, m, rho, kind, start, nbr, box_len, h, ng, sp, coef, div_s, out)


def shifting_hook(A: float, div_surface: float = DIV_SURFACE):
    """A force hook that shifts the fluid by -A h^2 grad C after each force evaluation (Wendland C2);
    particles with div r < div_surface move only along the surface."""
    from ..kernels import get_kernel

    def hook(sim):
        pa = sim.pa
        if sim.ph.kernel != "wendland":
            raise ValueError("particle shifting is written for the Wendland C2 kernel")
        kern = get_kernel("wendland")
        h, dim = sim.ph.h, pa.dim
        ng = kern.norm_grad(h, dim)
        out = getattr(sim, "_shift_out", None)
        if out is None or out.shape != pa.x.shape:
            out = sim._shift_out = np.zeros_like(pa.x)
            sim._shift_sp = np.zeros(pa.x.shape[0])
        fluid = getattr(sim, "_shift_fluid", None)
        if fluid is None:   # a particle's kind never changes in a run: found once, not every evaluation
            fluid = sim._shift_fluid = np.flatnonzero(pa.kind == 0).astype(np.int64)
        start, nbr = sim.neighbours
        sp = sim._shift_sp   # each particle's own spacing V^(1/d), the anti-clumping's reference (no allocation)
        np.divide(pa.m, pa.rho, out=sp)
        np.power(sp, 1.0 / dim, out=sp)
        shifting_pass(fluid, dim, pa.x, pa.m, pa.rho, pa.kind, start, nbr, sim.grid.box_len, h,
                      ng, sp, A * h * h, div_surface, out)
        pa.x += out   # the next step's check counts the shift in the Verlet displacement (sim.check)

    # a host hook (Simulation._run_hooks): these come to the host for it, and x goes back
    hook.reads, hook.writes = ("x", "m", "rho", "kind"), ("x",)
    return hook
