"""Neighbour passes: the loops that fuse the per-pair terms a scene selects.

The body of each pass is a per-particle *row* function (module level, inlined) that
takes the scene's selection as a tuple of ints ``cfg`` (dimension, kernel id, which
terms).  Each builder freezes its cfg into a closure over plain ints only and loops the
row under ``prange``; the same rows become CUDA device functions in :mod:`sph.cuda`.
After inlining, cfg is a constant, so LLVM folds the branches of unselected terms away
and Numba compiles only what a scene uses; the compiled pass is cached on disk (a
closure over dispatcher objects would not cache at all, which is why the rows are
module-level functions and not closures).  Each particle i writes only its own
outputs: no races, and results identical run to run.

Runtime numbers (h, normalisations, rho0, c0, ...) travel in one float64 array ``prm``
indexed by the constants below, instead of a 15-argument signature.
"""
from __future__ import annotations

import math
from functools import lru_cache

import numpy as np
from numba import njit, prange

from .kernels import SUPPORT, cubic_dw_q, cubic_lap_q, cubic_w, wendland_dw_q, wendland_lap_q, wendland_w
from .neighbors import minimum_image
from .terms.artificial_viscosity import monaghan_coef
from .terms.conduction import cleary_monaghan
from .terms.density import continuity, delta_diffusion, hydrostatic_density_difference, summation
from .terms.eos import tait_density
from .terms.gravity import gravity
from .terms.pressure import pressure_coef
from .terms.viscosity import laplacian_coef, morris_coef
from .terms.wall_contact import tension_cut
from .terms.wall_repulsion import lennard_jones_coef

# slots of the runtime parameter array
(P_H, P_NW, P_NG, P_RHO0, P_C0, P_GAMMA, P_ALPHA, P_DELTA, P_MU, P_ETA2, P_G0, P_G1, P_G2,
 P_LJ_R0, P_LJ_D) = range(15)
N_PRM = 15

KERNEL_ID = {"wendland": 0, "cubic": 1}
VISC_NONE, VISC_MORRIS, VISC_LAPLACIAN = 0, 1, 2
VISCOSITY_ID = {"none": VISC_NONE, "morris": VISC_MORRIS, "laplacian": VISC_LAPLACIAN}


@njit(cache=True, inline="always")
def kernel_w(kid, q):
    return wendland_w(q) if kid == 0 else cubic_w(q)


@njit(cache=True, inline="always")
def kernel_dw_q(kid, q):
    return wendland_dw_q(q) if kid == 0 else cubic_dw_q(q)


@njit(cache=True, inline="always")
def kernel_lap_q(kid, q, dim):
    return wendland_lap_q(q, dim) if kid == 0 else cubic_lap_q(q, dim)


# ------------------------------------------------------------------ per-particle rows
# One row = everything a pass computes for particle i over its neighbours.  ``cfg`` is a
# tuple of ints frozen by the builder (dimension, kernel id, which terms); the row is
# inlined into the CPU prange loop below and compiled as a CUDA device function by
# sph.cuda, so the CPU and GPU backends run the same physics source.  Rows use scalars
# only (no array allocation), which is what a GPU thread can do.

@njit(cache=True, inline="always")
def summation_row(i, cfg, x, m, kind, start, nbr, box_len, prm, rho):
    """rho_i = m_i W(0) + sum_j m_j W_ij over all neighbours (walls included), fluid i only."""
    DIM, KID = cfg[0], cfg[1]
    if kind[i] != 0:
        return
    h, nw = prm[P_H], prm[P_NW]
    inv_h = 1.0 / h  # one division per row, a multiplication per pair
    acc = summation(m[i], nw * kernel_w(KID, 0.0))
    for s in range(start[i], start[i + 1]):
        j = nbr[s]
        r2 = 0.0
        for k in range(DIM):
            d = minimum_image(x[i, k] - x[j, k], box_len[k])
            r2 += d * d
        acc += summation(m[j], nw * kernel_w(KID, math.sqrt(r2) * inv_h))
    rho[i] = acc


@njit(cache=True, inline="always")
def wall_row(i, cfg, x, v, rho, p, kind, aw, start, nbr, box_len, prm, vv):
    """Dummy-wall extrapolation for wall particle i (see :func:`make_wall_pass`)."""
    DIM, KID, PRES = cfg[0], cfg[1], cfg[2]
    if kind[i] == 0:
        return
    h, nw = prm[P_H], prm[P_NW]
    inv_h = 1.0 / h  # one division per row, a multiplication per pair
    sw = 0.0
    sp = 0.0
    sg = 0.0
    sv0 = 0.0
    sv1 = 0.0
    sv2 = 0.0
    for s in range(start[i], start[i + 1]):
        j = nbr[s]
        if kind[j] != 0:
            continue
        d0 = minimum_image(x[i, 0] - x[j, 0], box_len[0])
        d1 = minimum_image(x[i, 1] - x[j, 1], box_len[1])
        d2 = minimum_image(x[i, 2] - x[j, 2], box_len[2]) if DIM == 3 else 0.0
        w = nw * kernel_w(KID, math.sqrt(d0 * d0 + d1 * d1 + d2 * d2) * inv_h)
        sw += w
        sp += p[j] * w
        gx = (prm[P_G0] - aw[i, 0]) * d0 + (prm[P_G1] - aw[i, 1]) * d1
        if DIM == 3:
            gx += (prm[P_G2] - aw[i, 2]) * d2
        sg += rho[j] * gx * w
        sv0 += v[j, 0] * w
        sv1 += v[j, 1] * w
        if DIM == 3:
            sv2 += v[j, 2] * w
    if sw > 0.0:
        if PRES:
            p[i] = (sp + sg) / sw
            rho[i] = tait_density(p[i], prm[P_RHO0], prm[P_C0], prm[P_GAMMA])
        vv[i, 0] = 2.0 * v[i, 0] - sv0 / sw
        vv[i, 1] = 2.0 * v[i, 1] - sv1 / sw
        if DIM == 3:
            vv[i, 2] = 2.0 * v[i, 2] - sv2 / sw
    else:
        if PRES:
            p[i] = 0.0
            rho[i] = prm[P_RHO0]
        for k in range(DIM):
            vv[i, k] = v[i, k]


@njit(cache=True, inline="always")
def correction_row(i, cfg, x, m, rho, kind, start, nbr, box_len, prm, L):
    """L_i = M_i^-1 (see :func:`make_correction_pass`); M is symmetric, inverted in closed form."""
    DIM, KID = cfg[0], cfg[1]
    h, ng = prm[P_H], prm[P_NG]
    inv_h = 1.0 / h  # one division per row, a multiplication per pair
    m00 = 0.0
    m01 = 0.0
    m02 = 0.0
    m11 = 0.0
    m12 = 0.0
    m22 = 0.0
    for s in range(start[i], start[i + 1]):
        j = nbr[s]
        d0 = minimum_image(x[i, 0] - x[j, 0], box_len[0])
        d1 = minimum_image(x[i, 1] - x[j, 1], box_len[1])
        d2 = minimum_image(x[i, 2] - x[j, 2], box_len[2]) if DIM == 3 else 0.0
        f = ng * kernel_dw_q(KID, math.sqrt(d0 * d0 + d1 * d1 + d2 * d2) * inv_h) * m[j] / rho[j]
        m00 -= f * d0 * d0
        m01 -= f * d0 * d1
        m11 -= f * d1 * d1
        if DIM == 3:
            m02 -= f * d0 * d2
            m12 -= f * d1 * d2
            m22 -= f * d2 * d2
    if DIM == 2:
        det = m00 * m11 - m01 * m01
        if abs(det) > 1e-12:
            L[i, 0, 0] = m11 / det
            L[i, 0, 1] = -m01 / det
            L[i, 1, 0] = -m01 / det
            L[i, 1, 1] = m00 / det
            return
    else:
        c00 = m11 * m22 - m12 * m12
        c01 = m02 * m12 - m01 * m22
        c02 = m01 * m12 - m02 * m11
        det = m00 * c00 + m01 * c01 + m02 * c02
        if abs(det) > 1e-12:
            L[i, 0, 0] = c00 / det
            L[i, 0, 1] = c01 / det
            L[i, 0, 2] = c02 / det
            L[i, 1, 0] = c01 / det
            L[i, 1, 1] = (m00 * m22 - m02 * m02) / det
            L[i, 1, 2] = (m01 * m02 - m00 * m12) / det
            L[i, 2, 0] = c02 / det
            L[i, 2, 1] = L[i, 1, 2]
            L[i, 2, 2] = (m00 * m11 - m01 * m01) / det
            return
    for a in range(DIM):  # singular (too few neighbours): no correction
        for b in range(DIM):
            L[i, a, b] = 1.0 if a == b else 0.0


@njit(cache=True, inline="always")
def density_rate_pair(delta_on, vij_dot_xij, f, m_j, rho_i, rho_j, j_fluid, g_dot_xij, h, rho0, c0, gamma, delta):
    """Neighbour j's share of drho_i/dt: continuity, plus delta-SPH between fluid pairs
    (scalars only: shared by the density pass and the fused force pass of the PEC step)."""
    dr = continuity(m_j, f * vij_dot_xij)
    if delta_on and j_fluid:
        dh_ji = hydrostatic_density_difference(-g_dot_xij, rho0, c0, gamma)
        dr += delta_diffusion(rho_i, rho_j, dh_ji, m_j / rho_j, f, delta, h, c0)
    return dr


@njit(cache=True, inline="always")
def density_rate_row(i, cfg, x, v, rho, m, kind, start, nbr, box_len, prm, drho):
    """drho_i/dt: continuity plus, when cfg[2], delta-SPH (see :func:`make_density_rate_pass`)."""
    DIM, KID, DELTA = cfg[0], cfg[1], cfg[2]
    if kind[i] != 0:
        return
    h, ng = prm[P_H], prm[P_NG]
    inv_h = 1.0 / h  # one division per row, a multiplication per pair
    rho0, c0, gamma, delta = prm[P_RHO0], prm[P_C0], prm[P_GAMMA], prm[P_DELTA]
    g0, g1, g2 = prm[P_G0], prm[P_G1], prm[P_G2]
    dr = 0.0
    r2max = SUPPORT * SUPPORT * h * h
    for s in range(start[i], start[i + 1]):
        j = nbr[s]
        x0 = minimum_image(x[i, 0] - x[j, 0], box_len[0])
        x1 = minimum_image(x[i, 1] - x[j, 1], box_len[1])
        x2 = minimum_image(x[i, 2] - x[j, 2], box_len[2]) if DIM == 3 else 0.0
        r2 = x0 * x0 + x1 * x1 + x2 * x2
        if r2 >= r2max:  # listed with the Verlet skin but outside the support: contributes 0
            continue
        f = ng * kernel_dw_q(KID, math.sqrt(r2) * inv_h)
        vx = (v[i, 0] - v[j, 0]) * x0 + (v[i, 1] - v[j, 1]) * x1
        if DIM == 3:
            vx += (v[i, 2] - v[j, 2]) * x2
        dr += density_rate_pair(DELTA, vx, f, m[j], rho[i], rho[j], kind[j] == 0, g0 * x0 + g1 * x1 + g2 * x2,
                                h, rho0, c0, gamma, delta)
    drho[i] = dr


@njit(cache=True, inline="always")
def force_row(i, cfg, x, v, vv, rho, p, m, kind, temp, kcond, start, nbr, box_len, L, prm, acc, dH, drho):
    """dv_i/dt and dH_i/dt from the terms cfg selects (see :func:`make_force_pass`), and, when
    cfg asks for it (the one-pass PEC step), drho_i/dt in the same loop."""
    DIM, KID, PRES, AV, VISC, COND, CORR, GRAV, WNT, REP, DENS, DELTA = cfg
    if kind[i] != 0:
        return
    h, ng = prm[P_H], prm[P_NG]
    rho0, gamma, delta = prm[P_RHO0], prm[P_GAMMA], prm[P_DELTA]
    g0, g1, g2 = prm[P_G0], prm[P_G1], prm[P_G2]
    dr = 0.0
    inv_h = 1.0 / h  # one division per row, a multiplication per pair
    c0 = prm[P_C0]
    alpha, mu, eta2 = prm[P_ALPHA], prm[P_MU], prm[P_ETA2]
    r2max = SUPPORT * SUPPORT * h * h
    a0 = 0.0
    a1 = 0.0
    a2 = 0.0
    dh = 0.0
    for s in range(start[i], start[i + 1]):
        j = nbr[s]
        x0 = minimum_image(x[i, 0] - x[j, 0], box_len[0])
        x1 = minimum_image(x[i, 1] - x[j, 1], box_len[1])
        x2 = minimum_image(x[i, 2] - x[j, 2], box_len[2]) if DIM == 3 else 0.0
        r2 = x0 * x0 + x1 * x1 + x2 * x2
        if REP:
            if kind[j] != 0:
                cr = lennard_jones_coef(r2, prm[P_LJ_R0], prm[P_LJ_D])
                a0 += cr * x0
                a1 += cr * x1
                a2 += cr * x2
        if r2 >= r2max:  # listed with the Verlet skin but outside the support
            continue
        q = math.sqrt(r2) * inv_h
        f = ng * kernel_dw_q(KID, q)  # F_ij: grad_i W_ij = f * x_ij
        gw0 = f * x0
        gw1 = f * x1
        gw2 = f * x2
        if PRES:
            cp = pressure_coef(m[j], p[i], rho[i], p[j], rho[j])
            if WNT:
                if kind[j] != 0:
                    cp += tension_cut(m[j], p[i], rho[i], p[j], rho[j])
            if CORR:
                c0x = L[i, 0, 0] * gw0 + L[i, 0, 1] * gw1
                c1x = L[i, 1, 0] * gw0 + L[i, 1, 1] * gw1
                c2x = 0.0
                if DIM == 3:
                    c0x += L[i, 0, 2] * gw2
                    c1x += L[i, 1, 2] * gw2
                    c2x = L[i, 2, 0] * gw0 + L[i, 2, 1] * gw1 + L[i, 2, 2] * gw2
                a0 += cp * c0x
                a1 += cp * c1x
                a2 += cp * c2x
            else:
                a0 += cp * gw0
                a1 += cp * gw1
                a2 += cp * gw2
        if AV or DENS:
            vx = (v[i, 0] - v[j, 0]) * x0 + (v[i, 1] - v[j, 1]) * x1
            if DIM == 3:
                vx += (v[i, 2] - v[j, 2]) * x2
        if DENS:
            dr += density_rate_pair(DELTA, vx, f, m[j], rho[i], rho[j], kind[j] == 0, g0 * x0 + g1 * x1 + g2 * x2,
                                    h, rho0, c0, gamma, delta)
        if AV:
            ca = monaghan_coef(m[j], vx, r2, h, c0, 0.5 * (rho[i] + rho[j]), alpha, eta2)
            a0 += ca * gw0
            a1 += ca * gw1
            a2 += ca * gw2
        if VISC != 0:
            if kind[j] == 0:
                u0 = v[i, 0] - v[j, 0]
                u1 = v[i, 1] - v[j, 1]
                u2 = v[i, 2] - v[j, 2] if DIM == 3 else 0.0
            else:
                u0 = v[i, 0] - vv[j, 0]
                u1 = v[i, 1] - vv[j, 1]
                u2 = v[i, 2] - vv[j, 2] if DIM == 3 else 0.0
            if VISC == 1:
                cv = morris_coef(m[j], rho[i], rho[j], mu, f, r2, eta2)
            else:
                cv = -laplacian_coef(mu, rho[i], m[j] / rho[j], ng * kernel_lap_q(KID, q, DIM))
            a0 += cv * u0
            a1 += cv * u1
            a2 += cv * u2
        if COND:
            dh += cleary_monaghan(m[j], rho[i], rho[j], kcond[i], kcond[j], temp[i], temp[j], f)
    if GRAV:
        a0 += gravity(g0)
        a1 += gravity(g1)
        a2 += gravity(g2)
    acc[i, 0] = a0
    acc[i, 1] = a1
    if DIM == 3:
        acc[i, 2] = a2
    if COND:  # (dH stays 0 otherwise: no stream of stores a scene without conduction never reads)
        dH[i] = dh
    if DENS:
        drho[i] = dr


# ------------------------------------------------------------------ CPU passes
# Each builder freezes its cfg and loops the row with prange over ``idx``, the particles the
# pass computes (fluid for density and forces, walls for the wall pass): a static split of a
# list of only those particles balances the threads, where a split of 0..N would hand the
# thread that holds the walls (stored last) less work.

def summation_cfg(dim: int, kid: int) -> tuple:
    return (int(dim), int(kid))


def wall_cfg(dim: int, kid: int, pressure_on: bool = True) -> tuple:
    return (int(dim), int(kid), int(pressure_on))


def density_rate_cfg(dim: int, kid: int, delta_on: bool) -> tuple:
    return (int(dim), int(kid), int(delta_on))


def force_cfg(dim: int, kid: int, pressure_on: bool, artvisc_on: bool, viscosity: int,
              conduction_on: bool, correction_on: bool, gravity_on: bool,
              wall_no_tension_on: bool = False, wall_repulsion_on: bool = False,
              density_rate_on: bool = False, delta_on: bool = False) -> tuple:
    return tuple(int(f) for f in (dim, kid, pressure_on, artvisc_on, viscosity, conduction_on,
                                  correction_on, gravity_on, wall_no_tension_on, wall_repulsion_on,
                                  density_rate_on, delta_on))


@lru_cache(maxsize=None)
def make_summation_pass(dim: int, kid: int):
    """Density by summation over all neighbours (walls included), fluid particles only."""
    CFG = summation_cfg(dim, kid)

    @njit(cache=True, parallel=True, error_model="numpy")
    def density_summation(idx, x, m, kind, start, nbr, box_len, prm, rho):
        for r in prange(idx.shape[0]):
            summation_row(idx[r], CFG, x, m, kind, start, nbr, box_len, prm, rho)

    return density_summation


@lru_cache(maxsize=None)
def make_wall_pass(dim: int, kid: int, pressure_on: bool = True):
    """Dummy-wall extrapolation (Adami, Hu & Adams 2012, eqs. 22-23):

        p_w   = [sum_f p_f W_wf + (g - a_w) . sum_f rho_f x_wf W_wf] / sum_f W_wf
        rho_w = Tait^-1(p_w)
        v~_w  = 2 v_wall - sum_f v_f W_wf / sum_f W_wf      (no-slip ghost velocity, viscous terms)

    over fluid neighbours f; a wall particle that sees no fluid gets p = 0, rho = rho0.
    ``pressure_on=False`` (scenes without pressure, e.g. Couette flow with c0 = 0, where the
    Tait inverse is undefined) extrapolates only the ghost velocity; walls keep their p, rho.
    """
    CFG = wall_cfg(dim, kid, pressure_on)

    @njit(cache=True, parallel=True, error_model="numpy")
    def wall_extrapolate(idx, x, v, rho, p, kind, aw, start, nbr, box_len, prm, vv):
        for r in prange(idx.shape[0]):
            wall_row(idx[r], CFG, x, v, rho, p, kind, aw, start, nbr, box_len, prm, vv)

    return wall_extrapolate


@lru_cache(maxsize=None)
def make_correction_pass(dim: int, kid: int):
    """Kernel-gradient correction matrix (Bonet & Lok 1999): L_i = M_i^-1 with

        M_i = sum_j V_j grad_i W_ij (x) (x_j - x_i) = -sum_j V_j F_ij x_ij (x) x_ij,

    so that sum_j V_j (f_j - f_i) L_i grad_i W_ij is exact for every linear f.
    Particles whose M is singular (too few neighbours) keep L = I.
    """
    CFG = summation_cfg(dim, kid)

    @njit(cache=True, parallel=True, error_model="numpy")
    def correction_matrix(idx, x, m, rho, kind, start, nbr, box_len, prm, L):
        for r in prange(idx.shape[0]):
            correction_row(idx[r], CFG, x, m, rho, kind, start, nbr, box_len, prm, L)

    return correction_matrix


@lru_cache(maxsize=None)
def make_density_rate_pass(dim: int, kid: int, delta_on: bool):
    """drho_i/dt for fluid particles: continuity plus, optionally, delta-SPH diffusion.

    Walls enter the continuity sum with their prescribed velocity; the diffusion acts
    between fluid pairs only (Fourtakas et al. 2019).
    """
    CFG = density_rate_cfg(dim, kid, delta_on)

    @njit(cache=True, parallel=True, error_model="numpy")
    def density_rate(idx, x, v, rho, m, kind, start, nbr, box_len, prm, drho):
        for r in prange(idx.shape[0]):
            density_rate_row(idx[r], CFG, x, v, rho, m, kind, start, nbr, box_len, prm, drho)

    return density_rate


@lru_cache(maxsize=None)
def make_force_pass(dim: int, kid: int, pressure_on: bool, artvisc_on: bool, viscosity: int,
                    conduction_on: bool, correction_on: bool, gravity_on: bool,
                    wall_no_tension_on: bool = False, wall_repulsion_on: bool = False,
                    density_rate_on: bool = False, delta_on: bool = False):
    """The fused right-hand side of momentum and energy for fluid particles: one loop over
    each i's neighbours accumulates dv_i/dt and dH_i/dt from the selected terms (sph.terms).

    Walls enter as neighbours j with their extrapolated p, rho (wall pass), their
    prescribed velocity v_j (artificial viscosity) and their no-slip ghost velocity vv_j
    (physical viscosity).  Optional wall terms: fluid-wall pressure pairs that would attract
    are dropped (sph/terms/wall_contact.py), and Monaghan's short-range repulsion from wall
    particles (sph/terms/wall_repulsion.py).  ``density_rate_on`` also accumulates drho_i/dt
    (continuity, with delta-SPH when ``delta_on``) in the same loop, for the one-pass PEC step.
    """
    CFG = force_cfg(dim, kid, pressure_on, artvisc_on, viscosity, conduction_on, correction_on,
                    gravity_on, wall_no_tension_on, wall_repulsion_on, density_rate_on, delta_on)

    @njit(cache=True, parallel=True, error_model="numpy")
    def forces(idx, x, v, vv, rho, p, m, kind, temp, kcond, start, nbr, box_len, L, prm, acc, dH, drho):
        for r in prange(idx.shape[0]):
            force_row(idx[r], CFG, x, v, vv, rho, p, m, kind, temp, kcond, start, nbr, box_len, L, prm, acc, dH,
                      drho)

    return forces


def make_params(h, norm_w, norm_grad, rho0=1000.0, c0=1.0, gamma=7.0, alpha=0.0, delta=0.0, mu=0.0,
                g=(0.0, 0.0, 0.0), eta2=0.01, lj_r0=0.0, lj_d=0.0) -> np.ndarray:
    prm = np.zeros(N_PRM)
    prm[P_H], prm[P_NW], prm[P_NG] = h, norm_w, norm_grad
    prm[P_RHO0], prm[P_C0], prm[P_GAMMA] = rho0, c0, gamma
    prm[P_ALPHA], prm[P_DELTA], prm[P_MU], prm[P_ETA2] = alpha, delta, mu, eta2 * h * h
    g = tuple(g) + (0.0,) * (3 - len(g))
    prm[P_G0], prm[P_G1], prm[P_G2] = g[:3]
    prm[P_LJ_R0], prm[P_LJ_D] = lj_r0, lj_d
    return prm
