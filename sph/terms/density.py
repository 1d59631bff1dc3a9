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
def hydrostatic_density_difference(g_dot_xji, rho_i, rho0, c0, gamma):
    """rho^H_j - rho^H_i: the density difference of the still Tait column between x_i and x_j, seen
    from i (Fourtakas et al. 2019, eq. 14, taken at i's compressed state rather than at rho0; g is
    the gravity vector, x_ji = x_j - x_i):

        p_j^H = p_i + rho_i g.x_ji,   rho^H_j - rho_i = rho_i [(1 + eps_i)^(1/gamma) - 1],
        eps_i = gamma g.x_ji / c_i^2,  c_i^2 = c0^2 (rho_i / rho0)^(gamma - 1).

    Fourtakas' form takes rho_i = rho0 (the surface state).  Its neutral column then has
    d rho/dz = rho0 g / c0^2, while the Tait column's is rho g / c^2, (gamma - 2) p / (rho0 c0^2)
    less at pressure p (1.2 % at the floor of a 0.2 m column at c_factor 20): the diffusion then
    feeds a still column a steady density source (~ delta h c0 rho0 (gamma - 2) g^2 / c0^4, some
    60 Pa/s at 0.2 m), which the column answers with a slow flow and a drift of its pressure
    profile (measured: the deep slope error of a 0.2 m column wandering from +0.6 % to -0.5 %
    between 2.5 and 8 s).  Taken at rho_i the exact column is neutral, and a column at rest stays
    at rest.

    Within one kernel support eps ~ gamma g 2h / c0^2 ~ 1e-3, so the power is expanded to second
    order (relative error ~ eps^2 / 6); (rho_i / rho0)^(1 - gamma) to second order in
    r = rho_i / rho0 - 1 (relative error ~ gamma^3 r^3 / 6, below 1e-4 for |r| < 1 %): a pow()
    per pair would otherwise cost more than the rest of the density pass.
    """
    r = rho_i / rho0 - 1.0
    b = 1.0 - gamma
    eps = g_dot_xji * (gamma / (c0 * c0)) * (1.0 + b * r + 0.5 * b * (b - 1.0) * r * r)
    a = 1.0 / gamma
    return rho_i * (a * eps + 0.5 * a * (a - 1.0) * eps * eps)
