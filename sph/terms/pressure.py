"""Pressure force (paper eq. 4; Monaghan 1992), symmetric so momentum is conserved:

    dv_i/dt = - sum_j m_j (p_i / rho_i^2 + p_j / rho_j^2) grad_i W_ij

With the Bonet & Lok (1999) kernel-gradient correction (``Physics.gradient_correction``), each
particle's sum uses its own corrected gradient L_i grad_i W_ij, L_i = (sum_j V_j (x_j - x_i) (x)
grad_i W_ij)^-1.  The pair force is then no longer antisymmetric (L_i != L_j), so the corrected
form does NOT conserve momentum: it is an accuracy option for a static check (the
pressure-gradient case), not for a free-surface run.  What is exact for a linear field is the
difference form sum_j V_j (p_j - p_i) L_i grad_i W_ij, on any particle set; the symmetric form
above adds 2 p_i L_i sum_j V_j grad_i W_ij, which vanishes only where the neighbourhood is
symmetric (lattice interior), so on a lattice it is exact per interior particle and wrong at a
truncated edge by an amount proportional to the gauge p_i (tests/test_terms.py).
"""
from numba import njit


@njit(cache=True, inline="always")
def pressure_coef(m_j, p_i, rho_i, p_j, rho_j):
    """Scalar that multiplies grad_i W_ij."""
    return -m_j * (p_i / (rho_i * rho_i) + p_j / (rho_j * rho_j))
