"""Neighbour passes: the per-particle rows that fuse the per-pair terms a scene selects,
and their declarations.

A *row* is everything one pass computes for particle i: ``row(i, cfg, ...)``, where ``cfg``
is the scene's selection (a tuple of ints read through the named slots ``F_*`` below,
built by :func:`make_cfg`) and then the arrays and scalars its :class:`Pass`
declaration names, in that order (``reads``, then the ``writes`` not read; the declaration
refuses a row whose parameters differ).  A backend (:mod:`sph.backend`, :mod:`sph.cuda`)
builds the argument list from the declaration and runs the row over the declared index
set: the CPU under ``prange``, CUDA one thread per particle.

cfg is frozen into the compiled loop, so after inlining every ``if cfg[F_PRES]:`` is a
constant and LLVM drops the unselected terms: Numba compiles only what a scene uses.  Each
pass keeps only the flags it reads (``Pass.flags``; the others are zeroed), so one compiled
loop serves every scene that differs only in flags that pass ignores.  Rows use scalars
only (no allocation), which is what a GPU thread can do, and each i writes only its own
outputs: no races, and results identical run to run.

Runtime numbers (h, normalisations, rho0, c0, ...) travel in one float64 array ``prm``
indexed by the ``P_*`` slots, built by :func:`make_params`.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from .kernels import SUPPORT, cubic_dw_q, cubic_lap_q, cubic_w, wendland_dw_q, wendland_lap_q, wendland_w
from .neighbors import minimum_image
from .terms.artificial_viscosity import monaghan_coef
from .terms.bed_friction import bed_shear, wall_surface_pair
from .terms.conduction import cleary_monaghan
from .terms.density import continuity, delta_diffusion, hydrostatic_density_difference, summation
from .terms.eos import tait_density
from .terms.gravity import gravity
from .terms.pressure import pressure_coef
from .terms.viscosity import laplacian_coef, morris_coef
from .terms.wall_contact import tension_cut
from .terms.wall_pressure import hydrostatic_jump
from .terms.wall_repulsion import lennard_jones_coef

# slots of the runtime parameter array
(P_H, P_NW, P_NG, P_RHO0, P_C0, P_GAMMA, P_ALPHA, P_DELTA, P_MU, P_ETA2, P_G0, P_G1, P_G2,
 P_LJ_R0, P_LJ_D, P_SIGMA, P_NMIN, P_CJUMP, P_CF) = range(19)
N_PRM = 19

# slots of the selection tuple cfg (ints; see make_cfg for their meaning)
FLAG_NAMES = ("dim", "kernel", "pressure", "artvisc", "viscosity", "conduction", "correction", "gravity",
              "wall_no_tension", "wall_repulsion", "density_rate", "delta", "move_walls", "wall_pressure", "curvature",
              "slip_walls", "bed_friction")
(F_DIM, F_KID, F_PRES, F_AV, F_VISC, F_COND, F_CORR, F_GRAV, F_WNT, F_REP, F_DENS, F_DELTA, F_MOVEW,
 F_WALLP, F_CURV, F_SLIP, F_FRIC) = range(len(FLAG_NAMES))

KERNEL_ID = {"wendland": 0, "cubic": 1}
VISC_NONE, VISC_MORRIS, VISC_LAPLACIAN = 0, 1, 2
VISCOSITY_ID = {"none": VISC_NONE, "morris": VISC_MORRIS, "laplacian": VISC_LAPLACIAN}


def make_cfg(dim: int, kernel: int = 0, **flags) -> tuple:
    """The selection tuple from keywords named as in FLAG_NAMES (unnamed flags are 0):
    ``make_cfg(2, KERNEL_ID["wendland"], pressure=True, viscosity=VISC_MORRIS)``."""
    unknown = set(flags) - set(FLAG_NAMES)
    if unknown:
        raise TypeError(f"make_cfg: unknown flags {sorted(unknown)}; known: {FLAG_NAMES}")
    cfg = [0] * len(FLAG_NAMES)
    cfg[F_DIM], cfg[F_KID] = int(dim), int(kernel)
    for name, value in flags.items():
        cfg[FLAG_NAMES.index(name)] = int(value)
    return tuple(cfg)


@dataclass(frozen=True)
class Pass:
    """One loop of a step, declared once: its row, the arrays (or scalars) it reads and writes
    by name, the particles it runs over (``over``: "fluid", "wall" or "all"), and the cfg
    slots its row reads.  The row takes ``(i, cfg, *args)``: the reads, then the writes not read."""

    name: str
    row: object
    reads: tuple
    writes: tuple
    over: str = "all"
    flags: tuple = (F_DIM, F_KID)

    def __post_init__(self):
        import inspect
        names = tuple(inspect.signature(self.row.py_func).parameters)[2:]
        if names != self.args:
            raise TypeError(f"pass {self.name}: row {self.row.py_func.__name__} takes {names}, "
                            f"the declaration gives {self.args}")

    @property
    def args(self) -> tuple:
        return self.reads + tuple(w for w in self.writes if w not in self.reads)

    def cfg(self, full: tuple) -> tuple:
        """``full`` with the slots this pass does not read set to 0 (fewer compiled variants)."""
        return tuple(v if k in self.flags else 0 for k, v in enumerate(full))


@njit(cache=True, inline="always")
def kernel_w(kid, q):
    return wendland_w(q) if kid == 0 else cubic_w(q)


@njit(cache=True, inline="always")
def kernel_dw_q(kid, q):
    return wendland_dw_q(q) if kid == 0 else cubic_dw_q(q)


@njit(cache=True, inline="always")
def kernel_lap_q(kid, q, dim):
    return wendland_lap_q(q, dim) if kid == 0 else cubic_lap_q(q, dim)


@njit(cache=True, inline="always")
def pair_geometry(i, j, x, box_len, dim):
    """(x_ij, y_ij, z_ij, r_ij^2) with the minimum image on periodic axes (z_ij = 0 in 2D):
    the one place every pair loop gets its geometry from."""
    x0 = minimum_image(x[i, 0] - x[j, 0], box_len[0])
    x1 = minimum_image(x[i, 1] - x[j, 1], box_len[1])
    x2 = minimum_image(x[i, 2] - x[j, 2], box_len[2]) if dim == 3 else 0.0
    return x0, x1, x2, x0 * x0 + x1 * x1 + x2 * x2


@njit(cache=True, inline="always")
def rel_velocity_dot(i, j, v, x0, x1, x2, dim):
    """v_ij . x_ij."""
    vx = (v[i, 0] - v[j, 0]) * x0 + (v[i, 1] - v[j, 1]) * x1
    if dim == 3:
        vx += (v[i, 2] - v[j, 2]) * x2
    return vx


# ------------------------------------------------------------------ per-particle rows

@njit(cache=True, inline="always")
def summation_row(i, cfg, x, m, kind, start, nbr, box_len, prm, rho):
    """rho_i = m_i W(0) + sum_j m_j W_ij over all neighbours (walls included), fluid i only."""
    DIM, KID = cfg[F_DIM], cfg[F_KID]
    if kind[i] != 0:
        return
    h, nw = prm[P_H], prm[P_NW]
    inv_h = 1.0 / h  # one division per row, a multiplication per pair
    acc = summation(m[i], nw * kernel_w(KID, 0.0))
    for s in range(start[i], start[i + 1]):
        j = nbr[s]
        r2 = pair_geometry(i, j, x, box_len, DIM)[3]
        acc += summation(m[j], nw * kernel_w(KID, math.sqrt(r2) * inv_h))
    rho[i] = acc


@njit(cache=True, inline="always")
def wall_row(i, cfg, x, v, rho, p, kind, aw, wn, acc, start, nbr, box_len, prm, vv):
    """Dummy-wall extrapolation for wall particle i (see :data:`WALLS`)."""
    DIM, KID, PRES = cfg[F_DIM], cfg[F_KID], cfg[F_WALLP]
    if kind[i] == 0:
        return
    h, nw = prm[P_H], prm[P_NW]
    inv_h = 1.0 / h  # one division per row, a multiplication per pair
    sw = sp = sg = sv0 = sv1 = sv2 = 0.0
    b0, b1 = prm[P_G0] - aw[i, 0], prm[P_G1] - aw[i, 1]
    b2 = prm[P_G2] - aw[i, 2] if DIM == 3 else 0.0
    n0, n1 = wn[i, 0], wn[i, 1]
    n2 = wn[i, 2] if DIM == 3 else 0.0
    for s in range(start[i], start[i + 1]):
        j = nbr[s]
        if kind[j] != 0:
            continue
        d0, d1, d2, r2 = pair_geometry(i, j, x, box_len, DIM)
        w = nw * kernel_w(KID, math.sqrt(r2) * inv_h)
        sw += w
        sp += p[j] * w
        f0, f1 = prm[P_G0] - acc[j, 0], prm[P_G1] - acc[j, 1]
        f2 = prm[P_G2] - acc[j, 2] if DIM == 3 else 0.0
        sg += rho[j] * hydrostatic_jump(b0, b1, b2, f0, f1, f2, d0, d1, d2 if DIM == 3 else 0.0, n0, n1, n2) * w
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
def inverse_sym(m00, m01, m02, m11, m12, m22, dim, eps):
    """Inverse of the symmetric matrix [[m00 m01 m02] [m01 m11 m12] [m02 m12 m22]] (its upper
    2 x 2 block when dim = 2) in closed form, as (ok, i00, i01, i02, i11, i12, i22); ok = False
    (and the identity) when |det| <= eps.  Scalars only, so a row can invert per particle."""
    if dim == 2:
        det = m00 * m11 - m01 * m01
        if abs(det) > eps:
            return True, m11 / det, -m01 / det, 0.0, m00 / det, 0.0, 0.0
    else:
        c00 = m11 * m22 - m12 * m12
        c01 = m02 * m12 - m01 * m22
        c02 = m01 * m12 - m02 * m11
        det = m00 * c00 + m01 * c01 + m02 * c02
        if abs(det) > eps:
            return (True, c00 / det, c01 / det, c02 / det, (m00 * m22 - m02 * m02) / det,
                    (m01 * m02 - m00 * m12) / det, (m00 * m11 - m01 * m01) / det)
    return False, 1.0, 0.0, 0.0, 1.0, 0.0, 1.0


@njit(cache=True, inline="always")
def correction_row(i, cfg, x, m, rho, kind, start, nbr, box_len, prm, L):
    """L_i = M_i^-1 (see :data:`CORRECTION`); M is symmetric, inverted in closed form."""
    DIM, KID = cfg[F_DIM], cfg[F_KID]
    h, ng = prm[P_H], prm[P_NG]
    inv_h = 1.0 / h  # one division per row, a multiplication per pair
    m00 = m01 = m02 = m11 = m12 = m22 = 0.0
    for s in range(start[i], start[i + 1]):
        j = nbr[s]
        d0, d1, d2, r2 = pair_geometry(i, j, x, box_len, DIM)
        f = ng * kernel_dw_q(KID, math.sqrt(r2) * inv_h) * m[j] / rho[j]
        m00 -= f * d0 * d0
        m01 -= f * d0 * d1
        m11 -= f * d1 * d1
        if DIM == 3:
            m02 -= f * d0 * d2
            m12 -= f * d1 * d2
            m22 -= f * d2 * d2
    ok, l00, l01, l02, l11, l12, l22 = inverse_sym(m00, m01, m02, m11, m12, m22, DIM, 1e-12)
    # singular (too few neighbours): no correction, L = I (what inverse_sym returns then)
    L[i, 0, 0] = l00
    L[i, 0, 1] = l01
    L[i, 1, 0] = l01
    L[i, 1, 1] = l11
    if DIM == 3:
        L[i, 0, 2] = l02
        L[i, 1, 2] = l12
        L[i, 2, 0] = l02
        L[i, 2, 1] = l12
        L[i, 2, 2] = l22


@njit(cache=True, inline="always")
def density_rate_pair(delta_on, vij_dot_xij, f, m_j, rho_i, rho_j, j_fluid, g_dot_xij, h, rho0, c0, gamma, delta):
    """Neighbour j's share of drho_i/dt: continuity, plus delta-SPH between fluid pairs
    (scalars only: shared by the density pass and the fused force pass of the PEC step)."""
    dr = continuity(m_j, f * vij_dot_xij)
    if delta_on and j_fluid:
        dh_ji = hydrostatic_density_difference(-g_dot_xij, rho_i, rho0, c0, gamma)
        dr += delta_diffusion(rho_i, rho_j, dh_ji, m_j / rho_j, f, delta, h, c0)
    return dr


@njit(cache=True, inline="always")
def density_rate_row(i, cfg, x, v, rho, m, kind, start, nbr, box_len, prm, drho):
    """drho_i/dt: continuity plus, when cfg[F_DELTA], delta-SPH (see :data:`DENSITY_RATE`)."""
    DIM, KID, DELTA = cfg[F_DIM], cfg[F_KID], cfg[F_DELTA]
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
        x0, x1, x2, r2 = pair_geometry(i, j, x, box_len, DIM)
        if r2 >= r2max:  # listed with the Verlet skin but outside the support: contributes 0
            continue
        f = ng * kernel_dw_q(KID, math.sqrt(r2) * inv_h)
        vx = rel_velocity_dot(i, j, v, x0, x1, x2, DIM)
        dr += density_rate_pair(DELTA, vx, f, m[j], rho[i], rho[j], kind[j] == 0, g0 * x0 + g1 * x1 + g2 * x2,
                                h, rho0, c0, gamma, delta)
    drho[i] = dr


@njit(cache=True, inline="always")
def force_row(i, cfg, x, v, vv, rho, p, m, kind, Tc, k, start, nbr, box_len, L, prm, acc, dH, drho):
    """dv_i/dt and dH_i/dt from the terms cfg selects (see :data:`FORCES`), and, when
    cfg[F_DENS] (the one-pass PEC step), drho_i/dt in the same loop."""
    DIM, KID, PRES, AV, VISC = cfg[F_DIM], cfg[F_KID], cfg[F_PRES], cfg[F_AV], cfg[F_VISC]
    COND, CORR, GRAV, WNT, REP = cfg[F_COND], cfg[F_CORR], cfg[F_GRAV], cfg[F_WNT], cfg[F_REP]
    DENS, DELTA, SLIP, FRIC = cfg[F_DENS], cfg[F_DELTA], cfg[F_SLIP], cfg[F_FRIC]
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
    a0 = a1 = a2 = dh = 0.0
    s0 = s1 = s2 = sw = sv0 = sv1 = sv2 = 0.0  # bed friction: grad chi_w, sum V W, sum V W v (walls)
    for s in range(start[i], start[i + 1]):
        j = nbr[s]
        x0, x1, x2, r2 = pair_geometry(i, j, x, box_len, DIM)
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
        if FRIC:
            if kind[j] != 0:
                cs, cw = wall_surface_pair(m[j] / rho[j], f, prm[P_NW] * kernel_w(KID, q))
                s0 += cs * x0
                s1 += cs * x1
                s2 += cs * x2
                sw += cw
                sv0 += cw * v[j, 0]
                sv1 += cw * v[j, 1]
                if DIM == 3:
                    sv2 += cw * v[j, 2]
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
            vx = rel_velocity_dot(i, j, v, x0, x1, x2, DIM)
        if DENS:
            dr += density_rate_pair(DELTA, vx, f, m[j], rho[i], rho[j], kind[j] == 0, g0 * x0 + g1 * x1 + g2 * x2,
                                    h, rho0, c0, gamma, delta)
        # free-slip walls (Adami et al. 2012, sec. 2.3): no viscous interaction with wall particles
        viscous_pair = SLIP == 0 or kind[j] == 0
        if AV and viscous_pair:
            ca = monaghan_coef(m[j], vx, r2, h, c0, 0.5 * (rho[i] + rho[j]), alpha, eta2)
            a0 += ca * gw0
            a1 += ca * gw1
            a2 += ca * gw2
        if VISC != 0 and viscous_pair:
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
            dh += cleary_monaghan(m[j], rho[i], rho[j], k[i], k[j], Tc[i], Tc[j], f)
    if FRIC:
        if sw > 0.0:
            b0, b1, b2 = bed_shear(prm[P_CF], s0, s1, s2, v[i, 0] - sv0 / sw, v[i, 1] - sv1 / sw,
                                   (v[i, 2] - sv2 / sw) if DIM == 3 else 0.0)
            a0 += b0
            a1 += b1
            a2 += b2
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


# ------------------------------------------------------------------ declarations
NEIGHBOURS = ("start", "nbr", "box_len", "prm")

SUMMATION = Pass("summation", summation_row, reads=("x", "m", "kind") + NEIGHBOURS, writes=("rho",),
                 over="fluid")
"""Density by summation over all neighbours (walls included), fluid particles only."""

WALLS = Pass("walls", wall_row, reads=("x", "v", "rho", "p", "kind", "aw", "wn", "acc") + NEIGHBOURS,
             writes=("rho", "p", "vv"), over="wall", flags=(F_DIM, F_KID, F_WALLP))
"""Dummy-wall extrapolation (Adami, Hu & Adams 2012, eqs. 22-23):

    p_w   = [sum_f p_f W_wf + sum_f rho_f [(g - a) . x_wf] W_wf] / sum_f W_wf
    rho_w = Tait^-1(p_w)
    v~_w  = 2 v_wall - sum_f v_f W_wf / sum_f W_wf      (no-slip ghost velocity, viscous terms)

over fluid neighbours f.  [.] is the hydrostatic jump of sph.terms.wall_pressure: Adami's (g - a_w) . x_wf
across the wall (normal wn), and along it scaled by the share of its weight the fluid carries (0 in free
fall, 1 in still water; from the fluid neighbour's acceleration of the last evaluation); Adami's whole
(g - a_w) . x_wf for a wall particle without a normal; a wall particle that sees no fluid gets p = 0, rho = rho0.
Without cfg[F_WALLP] (scenes without pressure, e.g. Couette flow with c0 = 0, where the
Tait inverse is undefined) only the ghost velocity is extrapolated; walls keep their p, rho."""

CORRECTION = Pass("correction", correction_row, reads=("x", "m", "rho", "kind") + NEIGHBOURS, writes=("L",),
                  over="fluid")
"""Kernel-gradient correction matrix (Bonet & Lok 1999): L_i = M_i^-1 with

    M_i = sum_j V_j grad_i W_ij (x) (x_j - x_i) = -sum_j V_j F_ij x_ij (x) x_ij,

so that sum_j V_j (f_j - f_i) L_i grad_i W_ij is exact for every linear f.
Particles whose M is singular (too few neighbours) keep L = I.  Fluid particles only: the force
pass reads L_i of its fluid rows alone, and a wall's row lists no wall neighbours (sph.neighbors)."""

DENSITY_RATE = Pass("density_rate", density_rate_row, reads=("x", "v", "rho", "m", "kind") + NEIGHBOURS,
                    writes=("drho",), over="fluid", flags=(F_DIM, F_KID, F_DELTA))
"""drho_i/dt for fluid particles: continuity plus, optionally, delta-SPH diffusion.
Walls enter the continuity sum with their prescribed velocity; the diffusion acts
between fluid pairs only (Fourtakas et al. 2019)."""

FORCES = Pass("forces", force_row,
              reads=("x", "v", "vv", "rho", "p", "m", "kind", "Tc", "k", "start", "nbr", "box_len", "L", "prm"),
              writes=("acc", "dH", "drho"), over="fluid",
              flags=(F_DIM, F_KID, F_PRES, F_AV, F_VISC, F_COND, F_CORR, F_GRAV, F_WNT, F_REP, F_DENS, F_DELTA,
                     F_SLIP, F_FRIC))
"""The fused right-hand side of momentum and energy for fluid particles: one loop over
each i's neighbours accumulates dv_i/dt and dH_i/dt from the selected terms (sph.terms).

Walls enter as neighbours j with their extrapolated p, rho (wall pass), their
prescribed velocity v_j (artificial viscosity) and their no-slip ghost velocity vv_j
(physical viscosity).  Optional wall terms: fluid-wall pressure pairs that would attract
are dropped (sph/terms/wall_contact.py), and Monaghan's short-range repulsion from wall
particles (sph/terms/wall_repulsion.py); cfg[F_SLIP]: free-slip walls, the artificial and
physical viscosities act between fluid pairs only (Adami, Hu & Adams 2012, sec. 2.3; walls still
push through the pressure and enter the continuity sum); cfg[F_FRIC]: the quadratic bed shear
rho Cf |u| u on the fluid within reach of a wall (sph/terms/bed_friction.py).  cfg[F_DENS] also
accumulates drho_i/dt (continuity, with delta-SPH when cfg[F_DELTA]) in the same loop, for the one-pass PEC step.
``Tc`` is the temperature eq. (10) sees: the particles' own, or the walls' images."""


def make_params(h, norm_w, norm_grad, rho0=1000.0, c0=1.0, gamma=7.0, alpha=0.0, delta=0.0, mu=0.0,
                g=(0.0, 0.0, 0.0), eta2=0.01, lj_r0=0.0, lj_d=0.0, sigma=0.0, n_min=0.0,
                colour_jump=1.0, bed_cf=0.0) -> np.ndarray:
    prm = np.zeros(N_PRM)
    prm[P_H], prm[P_NW], prm[P_NG] = h, norm_w, norm_grad
    prm[P_RHO0], prm[P_C0], prm[P_GAMMA] = rho0, c0, gamma
    prm[P_ALPHA], prm[P_DELTA], prm[P_MU], prm[P_ETA2] = alpha, delta, mu, eta2 * h * h
    g = tuple(g) + (0.0,) * (3 - len(g))
    prm[P_G0], prm[P_G1], prm[P_G2] = g[:3]
    prm[P_LJ_R0], prm[P_LJ_D] = lj_r0, lj_d
    prm[P_SIGMA], prm[P_NMIN], prm[P_CJUMP] = sigma, n_min, colour_jump
    prm[P_CF] = bed_cf
    return prm
