"""Heat conduction (paper eq. 10; Cleary & Monaghan 1999):

    dH_i/dt = sum_j 4 m_j / (rho_i rho_j) * k_i k_j / (k_i + k_j) * (T_i - T_j) x_ij . grad_i W_ij / r^2

H is the enthalpy per mass (T = H / cp).  The harmonic mean of the conductivities keeps
the heat flux continuous across a material interface; x_ij . grad W / r^2 = F_ij.
"""
from numba import njit


@njit(cache=True, inline="always")
def cleary_monaghan(m_j, rho_i, rho_j, k_i, k_j, t_i, t_j, f_ij):
    return 4.0 * m_j / (rho_i * rho_j) * (k_i * k_j / (k_i + k_j)) * (t_i - t_j) * f_ij
