"""Monaghan artificial viscosity (Monaghan 1992, eq. 4.2, without the quadratic beta term):

    dv_i/dt = - sum_j m_j Pi_ij grad_i W_ij,
    Pi_ij = -alpha h c_ij mu_ij / rho_ij  if v_ij . x_ij < 0 else 0,
    mu_ij = v_ij . x_ij / (r^2 + eta^2),  eta^2 = 0.01 h^2

It damps the acoustic noise of weak compressibility; alpha = 0.01 - 0.1.
"""
from numba import njit


@njit(cache=True, inline="always")
def monaghan_coef(m_j, vij_dot_xij, r2, h, c_ij, rho_ij, alpha, eta2):
    """Scalar that multiplies grad_i W_ij."""
    if vij_dot_xij >= 0.0:
        return 0.0
    # -m_j Pi_ij with mu_ij and Pi_ij folded into one division (the divider is what a pair
    # loop waits on)
    return m_j * alpha * c_ij * h * vij_dot_xij / ((r2 + eta2) * rho_ij)
