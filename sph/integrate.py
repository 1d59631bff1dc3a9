"""Time stepping: kick-drift-kick (velocity Verlet), time-step limits and divergence checks.

One right-hand-side evaluation per step:

    v^{n+1/2} = v^n + dt/2 a^n,        rho^{n+1/2} = rho^n + dt/2 drho^n,   H likewise
    x^{n+1}   = x^n + dt v^{n+1/2}
    (a, drho, dH)^{n+1} = rhs(x^{n+1}, v^{n+1/2}, rho^{n+1/2})
    v^{n+1}   = v^{n+1/2} + dt/2 a^{n+1}, ...

Symplectic for conservative forces; the dissipative terms see the half-step velocity.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit, prange


@njit(cache=True, parallel=True)
def kick(v, rho, H, T, cp, kind, acc, drho, dH, half_dt, move, thermal):
    """Half kick of fluid particles; walls (kind != 0) keep their prescribed v and fixed T."""
    n, dim = v.shape
    for i in prange(n):
        if kind[i] != 0:
            continue
        if move:
            for k in range(dim):
                v[i, k] += half_dt * acc[i, k]
            rho[i] += half_dt * drho[i]
        if thermal:
            H[i] += half_dt * dH[i]
            T[i] = H[i] / cp[i]


@njit(cache=True, parallel=True)
def drift(x, v, kind, dt, lo, box_len, move_walls):
    """x += dt v for fluid (and for walls when some move); periodic axes wrap into the box."""
    n, dim = x.shape
    for i in prange(n):
        if kind[i] != 0 and not move_walls:
            continue
        for k in range(dim):
            xk = x[i, k] + dt * v[i, k]
            if box_len[k] > 0.0:
                xk = lo[k] + (xk - lo[k]) % box_len[k]
            x[i, k] = xk


@njit(cache=True)
def fluid_extrema(v, acc, kind):
    """(max |v|, max |a|) over fluid particles (serial: a deterministic reduction)."""
    vmax2 = 0.0
    amax2 = 0.0
    n, dim = v.shape
    for i in range(n):
        if kind[i] != 0:
            continue
        s = 0.0
        t = 0.0
        for k in range(dim):
            s += v[i, k] * v[i, k]
            t += acc[i, k] * acc[i, k]
        vmax2 = max(vmax2, s)
        amax2 = max(amax2, t)
    return math.sqrt(vmax2), math.sqrt(amax2)


@njit(cache=True)
def check_state(x, v, rho, H, kind, lo, hi, rho0, rho_tol):
    """First failure among fluid particles: (code, index); code 0 = healthy,
    1 = not finite, 2 = density beyond rho0 (1 +- rho_tol), 3 = outside the domain."""
    n, dim = x.shape
    for i in range(n):
        if kind[i] != 0:
            continue
        ok = math.isfinite(rho[i]) and math.isfinite(H[i])
        for k in range(dim):
            ok = ok and math.isfinite(x[i, k]) and math.isfinite(v[i, k])
        if not ok:
            return 1, i
        if rho0 > 0.0 and abs(rho[i] / rho0 - 1.0) > rho_tol:
            return 2, i
        for k in range(dim):
            if not (x[i, k] >= lo[k] and x[i, k] < hi[k]):
                return 3, i
    return 0, -1


CHECK_REASONS = {1: "non-finite value", 2: "density beyond bound", 3: "particle left the domain"}


def time_step(h, c0, vmax, amax, cfl, nu=0.0, alpha_thermal=0.0):
    """Adaptive dt and the limit that set it.

    acoustic CFL  cfl * h / (c0 + vmax)         (Monaghan 1992)
    force         cfl * sqrt(h / amax)          (Monaghan 1992)
    viscous       0.125 h^2 / nu                (Morris, Fox & Zhu 1997)
    diffusive     0.1 h^2 / alpha, alpha = k / (rho cp)  (Cleary & Monaghan 1999)
    """
    limits = {}
    if c0 > 0 or vmax > 0:
        limits["cfl"] = cfl * h / (c0 + vmax)
    if amax > 0:
        limits["force"] = cfl * math.sqrt(h / amax)
    if nu > 0:
        limits["viscous"] = 0.125 * h * h / nu
    if alpha_thermal > 0:
        limits["diffusive"] = 0.1 * h * h / alpha_thermal
    if not limits:
        return np.inf, "none"
    name = min(limits, key=limits.get)
    return limits[name], name
