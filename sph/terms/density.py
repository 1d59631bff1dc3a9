"""Density: summation (paper eq. 1) and continuity with delta-SPH diffusion."""
from numba import njit


@njit(cache=True, inline="always")
def summation(m_j, w_ij):
    """rho_i = sum_j m_j W_ij (eq. 1 with A = rho), the self term j = i included by the caller."""
    return m_j * w_ij


@njit(cache=True, inline="always")
def continuity(m_j, vij_dot_gradw):
    """drho_i/dt = sum_j m_j v_ij . grad_i W_ij   (Monaghan 1992)."""
    return m_j * vij_dot_gradw


@njit(cache=True, inline="always")
def delta_diffusion(rho_i, rho_j, drho_hydro_ji, v_j, f_ij, delta, h, c0):
    """delta-SPH density diffusion (Molteni & Colagrossi 2009) with the hydrostatic part of the
    density difference removed (Fourtakas et al. 2019), so a fluid at rest stays at rest:

        D_i = 2 delta h c0 sum_j [(rho_j - rho_i) - rho^H_ji] (x_ji . grad_i W_ij) / r^2  V_j

    and x_ji . grad_i W_ij / r^2 = -F_ij.
    """
    return -2.0 * delta * h * c0 * ((rho_j - rho_i) - drho_hydro_ji) * f_ij * v_j


@njit(cache=True, inline="always")
def hydrostatic_density_difference(g_dot_xji, rho0, c0, gamma):
    """rho^H_j - rho^H_i = rho0 [(1 + eps)^(1/gamma) - 1],  eps = rho0 g.x_ji / B,  B = c0^2 rho0 / gamma
    (Fourtakas et al. 2019, eq. 14; g is the gravity vector, x_ji = x_j - x_i).

    Within one kernel support eps ~ gamma g 2h / c0^2 ~ 1e-3, so the power is expanded to
    second order (relative error ~ eps^2 / 6, below 1e-6 of the term): a pow() per pair
    would otherwise cost more than the rest of the density pass.
    """
    eps = g_dot_xji * (gamma / (c0 * c0))  # the bracket is loop-invariant: hoisted, no division per pair
    a = 1.0 / gamma
    return rho0 * (a * eps + 0.5 * a * (a - 1.0) * eps * eps)
