"""Physical (laminar) viscosity in two forms, so the report can compare them.

Morris, Fox & Zhu (1997), eq. 10, with constant dynamic viscosity mu:

    dv_i/dt = sum_j m_j (mu_i + mu_j) (x_ij . grad_i W_ij) / (rho_i rho_j (r^2 + eta^2)) v_ij

The paper's eq. (6), the kernel Laplacian applied to velocity (written with nu = mu/rho_i,
since eq. 6 as printed lacks the 1/rho_i):

    dv_i/dt = (mu / rho_i) sum_j (v_j - v_i) V_j lap W_ij

The second is known to degrade on disordered particles: lap W changes sign inside the
support and its discrete sum is not normalised (Morris et al. 1997, sec. 3).
"""
from numba import njit


@njit(cache=True, inline="always")
def morris_coef(m_j, rho_i, rho_j, mu, f_ij, r2, eta2):
    """Scalar that multiplies v_ij = v_i - v_j (x_ij . grad W = F r^2)."""
    return m_j * 2.0 * mu * f_ij * r2 / (rho_i * rho_j * (r2 + eta2))


@njit(cache=True, inline="always")
def laplacian_coef(mu, rho_i, v_j, lap_w):
    """Scalar that multiplies (v_j - v_i)."""
    return mu / rho_i * v_j * lap_w
