"""Tait equation of state (paper eq. 5; Monaghan 1994, Batchelor 1967).

    p = c0^2 rho0 / gamma * ((rho / rho0)^gamma - 1),     gamma = 7 for water

c0 is the artificial sound speed: c0 >= 10 x the largest flow speed keeps density
variations below about 1 % (Monaghan 1994).

The inverse law rho = rho0 (1 + p/B)^(1/gamma), B = c0^2 rho0 / gamma, has no density for
p <= -B (tension beyond total expansion), and tends to 0 as p -> -B, where the pressure force
p_j / rho_j^2 would be infinite.  The wall pass extrapolates pressures that can fall there, so
the inverse is clamped at ``RHO_MIN_RATIO`` rho0: a pressure below the Tait pressure of that
density (-(1 - RHO_MIN_RATIO^gamma) B, -0.992 B for gamma = 7) maps to RHO_MIN_RATIO rho0, a
finite density far outside the divergence check's range, so a run that gets there stops as
diverged instead of computing with infinities.
"""
import numpy as np
from numba import njit, prange

#: Smallest density the inverse law returns, as a fraction of rho0 (see the module docstring).
RHO_MIN_RATIO = 0.5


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
    """Inverse of :func:`tait_pressure`, clamped below at RHO_MIN_RATIO rho0 (p at or below the
    Tait pressure of that density, including p <= -B, where the law has no density)."""
    b = c0 * c0 * rho0 / gamma
    s = 1.0 + p / b
    s_min = RHO_MIN_RATIO**gamma
    if s <= s_min:
        return RHO_MIN_RATIO * rho0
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
    """Vectorised inverse for initial conditions (hydrostatic start), clamped as :func:`tait_density`."""
    b = c0 * c0 * rho0 / gamma
    s = np.maximum(1.0 + np.asarray(p, dtype=float) / b, RHO_MIN_RATIO**gamma)
    return rho0 * np.power(s, 1.0 / gamma)
