"""Time stepping: kick-drift-kick with the density advanced at the half step, time-step
limits and divergence checks.

Per step (Zhang, Hu & Adams 2017, the scheme of SPHinXsys), two neighbour passes on one
Verlet list:

    v^{n+1/2}  = v^n + dt/2 a^n
    x^{n+1/2}  = x^n + dt/2 v^{n+1/2}
    rho^{n+1}  = rho^n + dt drho(x^{n+1/2}, v^{n+1/2})        density pass
    x^{n+1}    = x^{n+1/2} + dt/2 v^{n+1/2}
    a^{n+1}    = a(x^{n+1}, rho^{n+1}, v^{n+1/2})               force pass
    v^{n+1}    = v^{n+1/2} + dt/2 a^{n+1}

Density and velocity are staggered, so the acoustic waves of weak compressibility are
integrated like a leapfrog (stable up to the CFL limit).  Kicking rho and v together
with one evaluation per step would be forward Euler for those waves: unconditionally
unstable, which is what a first version of this module did (the still tank blew up
within 0.1 s).  Heat (particles at rest) uses forward Euler under the diffusive limit.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit, prange


@njit(cache=True, parallel=True)
def kick(v, kind, acc, half_dt):
    """v += dt/2 a for fluid particles; walls keep their prescribed velocity."""
    n, dim = v.shape
    for i in prange(n):
        if kind[i] == 0:
            for k in range(dim):
                v[i, k] += half_dt * acc[i, k]


@njit(cache=True, parallel=True)
def advance_density(rho, kind, drho, dt):
    for i in prange(rho.shape[0]):
        if kind[i] == 0:
            rho[i] += dt * drho[i]


@njit(cache=True, parallel=True)
def advance_enthalpy(H, T, cp, kind, dH, dt):
    """H += dt dH/dt and T = H / cp for fluid (conducting) particles; walls hold their T."""
    for i in prange(H.shape[0]):
        if kind[i] == 0:
            H[i] += dt * dH[i]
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
def max_displacement(x, x_ref, box_len):
    """Largest |x - x_ref| (minimum image on periodic axes)."""
    n, dim = x.shape
    dmax = 0.0
    for i in range(n):
        s = 0.0
        for k in range(dim):
            d = x[i, k] - x_ref[i, k]
            if box_len[k] > 0.0:
                d -= box_len[k] * np.floor(d / box_len[k] + 0.5)
            s += d * d
        dmax = max(dmax, s)
    return math.sqrt(dmax)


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
def check_state(x, v, rho, H, kind, lo, hi, rho0, rho_tol, v_limit):
    """First failure among fluid particles: (code, index); code 0 = healthy,
    1 = not finite, 2 = density beyond rho0 (1 +- rho_tol), 3 = outside the domain,
    4 = speed above v_limit (when v_limit > 0)."""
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
        if v_limit > 0.0:
            s = 0.0
            for k in range(dim):
                s += v[i, k] * v[i, k]
            if s > v_limit * v_limit:
                return 4, i
    return 0, -1


CHECK_REASONS = {1: "non-finite value", 2: "density beyond bound", 3: "particle left the domain",
                 4: "speed beyond bound"}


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
