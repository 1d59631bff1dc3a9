"""Colour-field surface tension (paper eqs. 7-8; Brackbill, Kothe & Zemach 1992; Morris 2000).

Colour field by summation (paper eq. 7), its gradient and its Laplacian, all of the one
smoothed field c(x) = sum_j V_j W(x - x_j), V_j = m_j / rho_j:

    c_i      = sum_j V_j W_ij                         (self term j = i included)
    n_i      = grad c_i   = sum_j V_j F_ij x_ij       (points into the liquid)
    lap c_i  = sum_j V_j lap W_ij

Two curvature options (``curvature=``):

* ``laplacian``, the paper's eq. (8) (Mueller, Charypar & Gross 2003):

      a_i = -(sigma / rho_i) lap c_i  n_i / |n_i|

* ``divergence``, the continuum surface force of Brackbill et al. (1992) in the SPH form of
  Morris (2000):

      kappa_i = -div(n / |n|)_i,      a_i = sigma kappa_i n_i / (rho_i (1 - c_s))

  The divergence is taken over the neighbours that have a reliable normal (weights omega_j,
  below), with the Bonet & Lok (1999) first-order correction built from those same neighbours,

      div(u)_i = sum_j w_j (u_j - u_i) . L_i grad_i W_ij,    L_i^-1 = -sum_j w_j F_ij x_ij (x) x_ij,

  with w_j = omega_j V_j, so that the truncated support at the surface (half the kernel is
  empty) does not halve kappa (Morris 2000 renormalises with sum_j V_j W_ij instead, a
  zeroth-order correction).  The stencil is one-sided, so kappa is first order: on a drop of
  concentric rings kappa R comes out 1.18 at R = 10 dx and 1.05 at R = 30 dx (h = 2 dx).

A particle gets a normal, and a force, only where |n_i| > n_min = n_threshold / h (Morris 2000
uses 0.01 / h); below it n_i is numerical noise of the particle disorder and interior particles
get no spurious force.  The switch is a ramp, not a step,

    omega_i = clamp((|n_i| - n_min) / n_min, 0, 1),

which weights both the force of i and the share of neighbour j in the divergence, so that a
particle crossing the threshold does not get (or lose) its full force in one step: with a
step switch, pairs across the threshold were pushed together (clumping, then divergence).

Free surface (a liquid against a void): the smoothed colour falls from 1 inside to
c_s = 1/2 on the interface (the kernel half-space integral), so the particles carry only the
part of the CSF delta function on their side, whose integral across the interface is
1 - c_s = 1/2.  In a two-phase run the other half acts on the outer phase and reaches the
liquid through the pressure; without an outer phase it would be lost and the drop would
hold only half Laplace's pressure (sum_i V_i n_i over half a ring drop is 0.45-0.49 of the
jump times the chord at R = 10-40 dx).  The divergence option therefore divides n_i by
(1 - c_s): the integral of the surface force across the interface is then sigma kappa, as
in Brackbill's continuum.  The laplacian option is left as the paper prints it: on a free
surface lap c does not integrate to the curvature term (its d2c/ds2 part integrates to
-|grad c| on the surface instead of 0), which is what the case measures.
"""
from __future__ import annotations

import math
import numpy as np
from numba import njit

from ..passes import (
    F_CURV,
    F_DIM,
    F_KID,
    P_CJUMP,
    P_H,
    P_NG,
    P_NMIN,
    P_NW,
    P_SIGMA,
    Pass,
    inverse_sym,
    kernel_dw_q,
    kernel_lap_q,
    kernel_w,
    pair_geometry,
)

CURVATURE_ID = {"laplacian": 0, "divergence": 1}
C_INTERFACE = 0.5  # smoothed colour on a free surface: the half-space integral of W


# ---------------------------------------------------------------- per-pair and per-particle terms
@njit(cache=True, inline="always")
def band_weight(n_norm, n_min):
    """omega = clamp((|n| - n_min) / n_min, 0, 1): 0 in the interior, 1 well inside the surface band."""
    if n_norm <= n_min:
        return 0.0
    return min((n_norm - n_min) / n_min, 1.0)


@njit(cache=True, inline="always")
def colour(v_j, w_ij):
    """c_i = sum_j V_j W_ij (paper eq. 7 with A = c, colour 1 on every liquid particle)."""
    return v_j * w_ij


@njit(cache=True, inline="always")
def colour_gradient_coef(v_j, f_ij):
    """n_i = sum_j V_j grad_i W_ij = sum_j (V_j F_ij) x_ij: the scalar that multiplies x_ij."""
    return v_j * f_ij


@njit(cache=True, inline="always")
def colour_laplacian(v_j, lap_w_ij):
    """lap c_i = sum_j V_j lap W_ij."""
    return v_j * lap_w_ij


@njit(cache=True, inline="always")
def laplacian_strength(lap_c_i, n_norm):
    """The paper's eq. (8) as a force along n: a = -(sigma / rho) lap c n / |n|, so g = -lap c / |n|."""
    return -lap_c_i / n_norm


@njit(cache=True, inline="always")
def csf_strength(kappa_i, colour_jump):
    """CSF (Brackbill et al. 1992, eq. 13; Morris 2000, eq. 12): a = sigma kappa n / (rho colour_jump),
    so g = kappa / colour_jump; colour_jump = 1 - c_s on a free surface."""
    return kappa_i / colour_jump


@njit(cache=True, inline="always")
def surface_acceleration(sigma, rho_i, g_i, n_k, omega_i):
    """Component k of either surface force, switched by omega_i: omega_i sigma g_i n_k / rho_i."""
    return omega_i * sigma * g_i * n_k / rho_i


# ---------------------------------------------------------------- rows and their passes
# Rows like those of sph.passes (scalars only, no allocation), so they run on either backend.

@njit(cache=True, inline="always")
def colour_row(i, cfg, x, m, rho, kind, start, nbr, box_len, prm, st_colour, st_normal, st_lap):
    """c_i, n_i = grad c_i and lap c_i for fluid i, summed over fluid neighbours (one loop)."""
    DIM, KID = cfg[F_DIM], cfg[F_KID]
    h, nw, ng = prm[P_H], prm[P_NW], prm[P_NG]
    w0 = nw * kernel_w(KID, 0.0)
    ci = colour(m[i] / rho[i], w0)
    n0 = 0.0
    n1 = 0.0
    n2 = 0.0
    lc = colour_laplacian(m[i] / rho[i], ng * kernel_lap_q(KID, 0.0, DIM))
    for s in range(start[i], start[i + 1]):
        j = nbr[s]
        if kind[j] != 0:
            continue
        x0, x1, x2, r2 = pair_geometry(i, j, x, box_len, DIM)
        q = math.sqrt(r2) / h
        if q >= 2.0:  # listed with the Verlet skin but outside the support
            continue
        v_j = m[j] / rho[j]
        ci += colour(v_j, nw * kernel_w(KID, q))
        g = colour_gradient_coef(v_j, ng * kernel_dw_q(KID, q))
        n0 += g * x0
        n1 += g * x1
        n2 += g * x2
        lc += colour_laplacian(v_j, ng * kernel_lap_q(KID, q, DIM))
    st_colour[i] = ci
    st_normal[i, 0] = n0
    st_normal[i, 1] = n1
    if DIM == 3:
        st_normal[i, 2] = n2
    st_lap[i] = lc


@njit(cache=True, inline="always")
def _norm(n, i, dim):
    s = 0.0
    for k in range(dim):
        s += n[i, k] * n[i, k]
    return math.sqrt(s)


@njit(cache=True, inline="always")
def curvature_row(i, cfg, x, m, rho, kind, start, nbr, box_len, prm, st_normal, st_kappa):
    """kappa_i = -div(n / |n|)_i over neighbours with a normal, weighted by omega_j, with the
    Bonet & Lok correction matrix of that weighted neighbour set (inverted in closed form);
    kappa = 0 where |n_i| <= n_min or the set is degenerate (|det| of the moment matrix at most
    1e-6: collinear neighbours)."""
    DIM, KID = cfg[F_DIM], cfg[F_KID]
    h, ng, n_min = prm[P_H], prm[P_NG], prm[P_NMIN]
    st_kappa[i] = 0.0
    ni = _norm(st_normal, i, DIM)
    if ni <= n_min:
        return
    # L_i^-1 = -sum_j w_j F_ij x_ij (x) x_ij (symmetric) and G_ab = sum_j w_j F_ij x_ij,a (nhat_j - nhat_i)_b
    m00 = m01 = m02 = m11 = m12 = m22 = g00 = g01 = g02 = g10 = g11 = g12 = g20 = g21 = g22 = 0.0
    for s in range(start[i], start[i + 1]):
        j = nbr[s]
        if kind[j] != 0:
            continue
        nj = _norm(st_normal, j, DIM)
        if nj <= n_min:
            continue
        d0, d1, d2, r2 = pair_geometry(i, j, x, box_len, DIM)
        q = math.sqrt(r2) / h
        if q >= 2.0:
            continue
        f = ng * kernel_dw_q(KID, q) * m[j] / rho[j] * band_weight(nj, n_min)
        e0 = st_normal[j, 0] / nj - st_normal[i, 0] / ni
        e1 = st_normal[j, 1] / nj - st_normal[i, 1] / ni
        m00 -= f * d0 * d0
        m01 -= f * d0 * d1
        m11 -= f * d1 * d1
        g00 += f * d0 * e0
        g01 += f * d0 * e1
        g10 += f * d1 * e0
        g11 += f * d1 * e1
        if DIM == 3:
            e2 = st_normal[j, 2] / nj - st_normal[i, 2] / ni
            m02 -= f * d0 * d2
            m12 -= f * d1 * d2
            m22 -= f * d2 * d2
            g02 += f * d0 * e2
            g12 += f * d1 * e2
            g20 += f * d2 * e0
            g21 += f * d2 * e1
            g22 += f * d2 * e2
    ok, l00, l01, l02, l11, l12, l22 = inverse_sym(m00, m01, m02, m11, m12, m22, DIM, 1e-6)
    if not ok:
        return
    div = l00 * g00 + l01 * g10 + l01 * g01 + l11 * g11  # sum_ab L_ab G_ba
    if DIM == 3:
        div += l02 * g20 + l02 * g02 + l12 * g21 + l12 * g12 + l22 * g22
    st_kappa[i] = -div


@njit(cache=True, inline="always")
def surface_force_row(i, cfg, kind, rho, st_normal, st_lap, st_kappa, prm, acc):
    """acc_i += omega_i sigma g_i n_i / rho_i for fluid i with |n_i| > n_min, g from eq. (8)
    (cfg[F_CURV] = 0: curv = lap c) or from the CSF curvature (1: kappa, over colour_jump)."""
    dim = acc.shape[1]
    sigma, n_min = prm[P_SIGMA], prm[P_NMIN]
    nn = _norm(st_normal, i, dim)
    if nn > n_min:
        om = band_weight(nn, n_min)
        if cfg[F_CURV] == 0:
            g = laplacian_strength(st_lap[i], nn)
        else:
            g = csf_strength(st_kappa[i], prm[P_CJUMP])
        for k in range(dim):
            acc[i, k] += surface_acceleration(sigma, rho[i], g, st_normal[i, k], om)


_NEIGHBOURS = ("start", "nbr", "box_len", "prm")
COLOUR = Pass("colour", colour_row, reads=("x", "m", "rho", "kind") + _NEIGHBOURS,
              writes=("st_colour", "st_normal", "st_lap"), over="fluid")
CURVATURE = Pass("curvature", curvature_row, reads=("x", "m", "rho", "kind") + _NEIGHBOURS + ("st_normal",),
                 writes=("st_kappa",), over="fluid")
SURFACE_FORCE = Pass("surface_force", surface_force_row,
                     reads=("kind", "rho", "st_normal", "st_lap", "st_kappa", "prm", "acc"), writes=("acc",),
                     over="fluid", flags=(F_CURV,))


# ---------------------------------------------------------------- the force hook
def capillary_dt(h: float, rho: float, sigma: float) -> float:
    """Capillary time-step limit dt <= 0.25 sqrt(rho h^3 / (2 pi sigma))
    (Brackbill et al. 1992, eq. 61; Morris 2000, eq. 29): the shortest capillary wave the
    particles resolve must be integrated stably."""
    return 0.25 * math.sqrt(rho * h**3 / (2.0 * math.pi * sigma))


class SurfaceTensionHook:
    """A term on the backend: ``hook(sim)`` runs the colour, [curvature] and surface-force passes
    (adding the surface-tension acceleration to ``sim.acc``) wherever the simulation steps, CPU or
    CUDA, after the fused force pass on the same neighbour list.  The Simulation adds ``arrays``,
    ``params`` (prm slots) and ``flags`` (cfg slots) to its own when it is built.

    Fields of the last evaluation (host arrays, current after ``sim.to_host()``): ``colour``
    (N,), ``normal`` (N, d) = grad c, ``lap_colour`` (N,), ``curvature`` (N,) (kappa of the
    divergence option; :meth:`implied_curvature` gives it for both options), and ``surface``
    (N,) bool, the particles with |n| above the threshold.
    """

    def __init__(self, n_particles: int, dim: int, kernel: str, curvature: str, sigma: float,
                 h: float, n_threshold: float = 0.05):
        if curvature not in CURVATURE_ID:
            raise ValueError(f"curvature must be one of {'|'.join(CURVATURE_ID)}, got {curvature!r}")
        self.curvature_option = curvature
        self.sigma = float(sigma)
        self.n_min = float(n_threshold) / h
        self.colour = np.zeros(n_particles)
        self.normal = np.zeros((n_particles, dim))
        self.lap_colour = np.zeros(n_particles)
        self.curvature = np.zeros(n_particles)
        divergence = curvature == "divergence"
        self.arrays = {"st_colour": self.colour, "st_normal": self.normal, "st_lap": self.lap_colour,
                       "st_kappa": self.curvature}
        self.params = {P_SIGMA: self.sigma, P_NMIN: self.n_min, P_CJUMP: 1.0 - C_INTERFACE if divergence else 1.0}
        self.flags = {F_CURV: CURVATURE_ID[curvature]}
        self.passes = (COLOUR, CURVATURE, SURFACE_FORCE) if divergence else (COLOUR, SURFACE_FORCE)

    @property
    def surface(self) -> np.ndarray:
        return np.linalg.norm(self.normal, axis=1) > self.n_min

    def __call__(self, sim) -> None:
        for p in self.passes:
            sim.engine.launch(p)

    def implied_curvature(self) -> np.ndarray:
        """kappa of the last evaluation: -div(n/|n|) (divergence) or -lap c / |n| (laplacian,
        the curvature eq. 8 stands for); 0 off the surface band."""
        if self.curvature_option == "divergence":
            return self.curvature.copy()
        nn = np.linalg.norm(self.normal, axis=1)
        out = np.zeros_like(nn)
        s = nn > self.n_min
        out[s] = -self.lap_colour[s] / nn[s]
        return out


def make_surface_tension_hook(n_particles: int, dim: int, kernel: str, curvature: str, sigma: float,
                              h: float, n_threshold: float = 0.05) -> SurfaceTensionHook:
    """A force hook for :class:`sph.simulation.Simulation` (``force_hooks=[hook]``).

    curvature: ``laplacian`` (paper eq. 8) or ``divergence`` (CSF, kappa = -div n/|n|);
    sigma: surface tension [N/m] (in 2D per unit depth, so sigma / R is a pressure);
    n_threshold: |n| threshold in units of 1/h below which a particle gets no normal and no force;
    the force ramps in up to twice the threshold (omega in the module docstring).
    """
    return SurfaceTensionHook(n_particles, dim, kernel, curvature, sigma, h, n_threshold)
