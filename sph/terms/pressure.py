"""Pressure force (paper eq. 4; Monaghan 1992), symmetric so momentum is conserved:

    dv_i/dt = - sum_j m_j (p_i / rho_i^2 + p_j / rho_j^2) grad_i W_ij
"""
from numba import njit


@njit(cache=True, inline="always")
def pressure_coef(m_j, p_i, rho_i, p_j, rho_j):
    """Scalar that multiplies grad_i W_ij."""
    return -m_j * (p_i / (rho_i * rho_i) + p_j / (rho_j * rho_j))
