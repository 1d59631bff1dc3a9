"""Tait equation of state (paper eq. 5; Monaghan 1994, Batchelor 1967).

    p = c0^2 rho0 / gamma * ((rho / rho0)^gamma - 1),     gamma = 7 for water

c0 is the artificial sound speed: c0 >= 10 x the largest flow speed keeps density
variations below about 1 % (Monaghan 1994).
"""
import numpy as np
from numba import njit, prange


@njit(cache=True, inline="always")
def tait_pressure(rho, rho0, c0, gamma):
    r = rho / rho0
    if gamma == 7.0:  # water: three multiplications instead of a pow() call (4x cheaper)
        r2 = r * r
        rg = r2 * r2 * r2 * r
    else:
        rg = r ** gamma
    return c0 * c0 * rho0 / gamma * (rg - 1.0)


@njit(cache=True, inline="always")
def tait_density(p, rho0, c0, gamma):
    """Inverse of :func:`tait_pressure`; p below -B (tension beyond the law's range) gives rho -> 0."""
    b = c0 * c0 * rho0 / gamma
    s = 1.0 + p / b
    if s <= 0.0:
        return 0.0
    return rho0 * s ** (1.0 / gamma)


@njit(cache=True, inline="always")
def pressure_row(i, rho, kind, rho0, c0, gamma, p):
    """p_i = Tait(rho_i) for a fluid particle (kind 0); wall pressures come from the wall pass."""
    if kind[i] == 0:
        p[i] = tait_pressure(rho[i], rho0, c0, gamma)


@njit(cache=True, parallel=True)
def pressure_from_density(rho, kind, rho0, c0, gamma, p):
    """p_i = Tait(rho_i) for fluid particles (kind 0); wall pressures come from the wall pass."""
    for i in prange(rho.shape[0]):
        pressure_row(i, rho, kind, rho0, c0, gamma, p)


def density_from_pressure(p, rho0, c0, gamma):
    """Vectorised inverse for initial conditions (hydrostatic start)."""
    b = c0 * c0 * rho0 / gamma
    return rho0 * np.power(1.0 + np.asarray(p) / b, 1.0 / gamma)
