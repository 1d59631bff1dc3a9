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
integrated like a leapfrog (stable up to the CFL limit).

``integrator="pec"`` (the WCSPH step of PySPH, predict-evaluate-correct) needs one neighbour
pass per step instead of two: predict the midpoint with the last rates, evaluate drho and a
together there (one fused pass), correct the full step from t_n with those midpoint rates:

    x* = x^n + dt/2 v^n,  v* = v^n + dt/2 a^{n-1/2},  rho* = rho^n + dt/2 drho^{n-1/2}
    a^{n+1/2}, drho^{n+1/2} = rates(x*, v*, rho*)                     fused pass
    x^{n+1} = x^n + dt v*,  v^{n+1} = v^n + dt a^{n+1/2},  rho^{n+1} = rho^n + dt drho^{n+1/2}

(p and the rates held by the simulation are then those of the last midpoint.)  The price of
the single pass is a smaller stable step, and it is the scheme's, not a factor to tune: its
predictor uses the rates of the *last* midpoint, so on an undamped acoustic mode y' = i w y one
step is the two-level map [y, g] -> [[1 + z, z/2], [z, z/2]] [y, g] (z = i w dt, g = dt times
the last rate), whose larger eigenvalue has |mu| - 1 = (w dt)^4 / 4 + ... > 0 at every dt
(|mu| = 1.03 at w dt = 0.5, 1.15 at 0.7, 1.52 at 1): PEC lives on the dissipation of artificial
viscosity and delta-SPH, which the amplification outgrows as dt rises.  KDK is a staggered
leapfrog for those waves (|mu| = 1 exactly up to w dt = 2).  Measured on the dam break at
n_across = 20 to T = 3 (``benchmarks/stable_step.py``, 2026-12-15): PEC runs at cfl 0.5 and
diverges from 0.6; KDK runs at every cfl up to the parameter's maximum 1.5 with the front
error unchanged to 1e-4 (0.0741) and the acoustic CFL setting dt on every step (at n_across 50
it runs at 1.0 and diverges at 1.5 with c_factor 20, runs at 1.5 with c_factor 10).  The
predictor's use of dt/2 for x, v and rho and the density-before-EOS order are PySPH's; neither
is the cause.  A one-pass scheme whose rates are all fresh cannot exist here: the density rate
needs the velocities the same step's forces produce.  So at each method's largest stable step
KDK (2 passes, about 1.5x the cost of PEC's one) reaches a simulated second about 2x sooner.
Kicking rho and v together
with one evaluation per step would be forward Euler for those waves: unconditionally
unstable, which is what a first version of this module did (the still tank blew up
within 0.1 s).  Heat (particles at rest) uses forward Euler under the diffusive limit.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from .neighbors import minimum_image
from .passes import F_MOVEW, P_C0, P_GAMMA, P_RHO0, Pass
from .terms.eos import pressure_row


# Per-particle rows, shared by both backends (declared as passes at the end of this block).

@njit(cache=True, inline="always")
def wrap(xk, lo_k, box_len_k):
    """A coordinate moved back into [lo, lo + L) on a periodic axis (L > 0); unchanged otherwise."""
    if box_len_k > 0.0:
        xk = lo_k + (xk - lo_k) % box_len_k
    return xk


@njit(cache=True, inline="always")
def kick_row(i, cfg, v, kind, acc, dt):
    """v += dt a for a fluid particle; walls keep their prescribed velocity."""
    if kind[i] == 0:
        for k in range(v.shape[1]):
            v[i, k] += dt * acc[i, k]


@njit(cache=True, inline="always")
def advance_density_row(i, cfg, rho, kind, drho, dt):
    if kind[i] == 0:
        rho[i] += dt * drho[i]


@njit(cache=True, inline="always")
def advance_enthalpy_row(i, cfg, H, cp, kind, dH, dt, T):
    """H += dt dH/dt and T = H / cp for a fluid (conducting) particle; walls hold their T."""
    if kind[i] == 0:
        H[i] += dt * dH[i]
        T[i] = H[i] / cp[i]


@njit(cache=True, inline="always")
def eos_row(i, cfg, rho, kind, prm, p):
    """p_i = Tait(rho_i) for a fluid particle; wall pressures come from the wall pass."""
    pressure_row(i, rho, kind, prm[P_RHO0], prm[P_C0], prm[P_GAMMA], p)


@njit(cache=True, inline="always")
def drift_row(i, cfg, x, v, kind, dt, lo, box_len):
    """x += dt v for fluid (and for walls when cfg[F_MOVEW]); periodic axes wrap into the box."""
    if kind[i] != 0 and not cfg[F_MOVEW]:
        return
    for k in range(x.shape[1]):
        x[i, k] = wrap(x[i, k] + dt * v[i, k], lo[k], box_len[k])


@njit(cache=True, inline="always")
def pec_predict_row(i, cfg, x, v, rho, kind, acc, drho, dt, lo, box_len, x_n, v_n, rho_n):
    """PEC step, predictor: keep the state at t_n, move to the midpoint with the rates of the
    last evaluation (x with v_n, v with a, rho with drho)."""
    for k in range(x.shape[1]):
        x_n[i, k] = x[i, k]
        v_n[i, k] = v[i, k]
    rho_n[i] = rho[i]
    fluid = kind[i] == 0
    if fluid:
        rho[i] += dt * drho[i]
    if fluid or cfg[F_MOVEW]:
        for k in range(x.shape[1]):
            x[i, k] = wrap(x_n[i, k] + dt * v_n[i, k], lo[k], box_len[k])
            if fluid:
                v[i, k] += dt * acc[i, k]


@njit(cache=True, inline="always")
def pec_correct_row(i, cfg, x, v, rho, x_n, v_n, rho_n, kind, acc, drho, dt, lo, box_len):
    """PEC step, corrector: the full step from t_n with the midpoint rates (x with the midpoint
    velocity, which for a moving wall is its prescribed velocity at t_n + dt/2)."""
    fluid = kind[i] == 0
    if fluid:
        rho[i] = rho_n[i] + dt * drho[i]
    if fluid or cfg[F_MOVEW]:
        for k in range(x.shape[1]):
            x[i, k] = wrap(x_n[i, k] + dt * v[i, k], lo[k], box_len[k])
            if fluid:
                v[i, k] = v_n[i, k] + dt * acc[i, k]


@njit(cache=True, inline="always")
def set_rows_row(i, cfg, value, out):
    """out[i, :] = value: a moving wall's prescribed velocity or acceleration at time t."""
    for k in range(out.shape[1]):
        out[i, k] = value[k]


_STATE = ("x", "v", "rho", "kind", "acc", "drho", "dt", "lo", "box_len")
KICK = Pass("kick", kick_row, reads=("v", "kind", "acc", "dt"), writes=("v",), flags=())
DRIFT = Pass("drift", drift_row, reads=("x", "v", "kind", "dt", "lo", "box_len"), writes=("x",), flags=(F_MOVEW,))
ADVANCE_DENSITY = Pass("advance_density", advance_density_row, reads=("rho", "kind", "drho", "dt"), writes=("rho",),
                       flags=())
ADVANCE_ENTHALPY = Pass("advance_enthalpy", advance_enthalpy_row, reads=("H", "cp", "kind", "dH", "dt"),
                        writes=("H", "T"), flags=())
EOS = Pass("eos", eos_row, reads=("rho", "kind", "prm"), writes=("p",), flags=())
PEC_PREDICT = Pass("pec_predict", pec_predict_row, reads=_STATE, writes=("x", "v", "rho", "x_n", "v_n", "rho_n"),
                   flags=(F_MOVEW,))
PEC_CORRECT = Pass("pec_correct", pec_correct_row, reads=("x", "v", "rho", "x_n", "v_n", "rho_n") + _STATE[3:],
                   writes=("x", "v", "rho"), flags=(F_MOVEW,))
SET_ROWS = Pass("set_rows", set_rows_row, reads=("value",), writes=("out",), over="given", flags=())


@njit(cache=True, inline="always")
def displacement2_row(i, x, x_ref, box_len):
    """|x_i - x_ref_i|^2 (minimum image on periodic axes)."""
    s = 0.0
    for k in range(x.shape[1]):
        d = minimum_image(x[i, k] - x_ref[i, k], box_len[k])
        s += d * d
    return s


@njit(cache=True, inline="always")
def speed2_accel2_row(i, v, acc, kind):
    """(|v_i|^2, |a_i|^2) for a fluid particle, (0, 0) for a wall."""
    s = 0.0
    t = 0.0
    if kind[i] == 0:
        for k in range(v.shape[1]):
            s += v[i, k] * v[i, k]
            t += acc[i, k] * acc[i, k]
    return s, t


@njit(cache=True, inline="always")
def check_row(i, x, v, rho, H, kind, lo, hi, rho0, rho_tol, v_limit):
    """Failure code of particle i (see :func:`check_state`); 0 = healthy or a wall.

    Written branch-free (bitwise & on bools, selects at the end): with short-circuit ``and``
    and early returns the inlined row compiled 12x slower on the CPU (0.42 vs 7 ms at 1e5
    particles), because Numba could no longer prune the reference counting of its array
    arguments."""
    finite = math.isfinite(rho[i]) & math.isfinite(H[i])
    inside = True
    s = 0.0
    for k in range(x.shape[1]):
        finite &= math.isfinite(x[i, k]) & math.isfinite(v[i, k])
        inside &= (x[i, k] >= lo[k]) & (x[i, k] < hi[k])
        s += v[i, k] * v[i, k]
    dense = (rho0 > 0.0) & (abs(rho[i] - rho0) > rho_tol * rho0)  # no division: rho0 = 0 turns it off
    fast = (v_limit > 0.0) & (s > v_limit * v_limit)
    code = 4 if fast else 0
    code = 3 if not inside else code
    code = 2 if dense else code
    code = 1 if not finite else code
    return code if kind[i] == 0 else 0


# Reductions over particles: split into fixed chunks run in parallel, each chunk scanned in
# index order, so the result is the serial one (a maximum, or the first failing particle)
# whatever the thread count.
N_CHUNKS = 64


@njit(cache=True, parallel=True)
def max_displacement(x, x_ref, box_len):
    """Largest |x - x_ref| (minimum image on periodic axes)."""
    n = x.shape[0]
    part = np.zeros(N_CHUNKS)
    for c in prange(N_CHUNKS):
        dmax = 0.0
        for i in range(c * n // N_CHUNKS, (c + 1) * n // N_CHUNKS):
            dmax = max(dmax, displacement2_row(i, x, x_ref, box_len))
        part[c] = dmax
    return math.sqrt(part.max())


@njit(cache=True, parallel=True)
def fluid_extrema(v, acc, kind):
    """(max |v|, max |a|) over fluid particles."""
    n = v.shape[0]
    part = np.zeros((N_CHUNKS, 2))
    for c in prange(N_CHUNKS):
        vmax2 = 0.0
        amax2 = 0.0
        for i in range(c * n // N_CHUNKS, (c + 1) * n // N_CHUNKS):
            s, t = speed2_accel2_row(i, v, acc, kind)
            vmax2 = max(vmax2, s)
            amax2 = max(amax2, t)
        part[c, 0] = vmax2
        part[c, 1] = amax2
    return math.sqrt(part[:, 0].max()), math.sqrt(part[:, 1].max())


@njit(cache=True, parallel=True)
def check_state(x, v, rho, H, kind, lo, hi, rho0, rho_tol, v_limit):
    """First failure among fluid particles: (code, index); code 0 = healthy,
    1 = not finite, 2 = density beyond rho0 (1 +- rho_tol), 3 = outside the domain,
    4 = speed above v_limit (when v_limit > 0)."""
    n = x.shape[0]
    first = np.full(N_CHUNKS, -1, dtype=np.int64)
    codes = np.zeros(N_CHUNKS, dtype=np.int64)
    for c in prange(N_CHUNKS):
        for i in range(c * n // N_CHUNKS, (c + 1) * n // N_CHUNKS):
            code = check_row(i, x, v, rho, H, kind, lo, hi, rho0, rho_tol, v_limit)
            if code != 0:
                first[c] = i
                codes[c] = code
                break
    for c in range(N_CHUNKS):
        if first[c] >= 0:
            return codes[c], first[c]
    return 0, -1


@njit(cache=True, parallel=True)
def step_reductions(x, v, acc, rho, H, kind, x_ref, box_len, lo, hi, rho0, rho_tol, v_limit, moving):
    """The reductions a step reads, in one parallel pass instead of three (:func:`fluid_extrema`,
    :func:`max_displacement`, :func:`check_state`: at a few thousand particles each parallel loop's
    launch costs as much as its work): (max |v|^2, max |a|^2 over fluid, 0 when not ``moving``;
    max |x - x_ref|^2; the first failing particle, n when none)."""
    n = x.shape[0]
    part = np.zeros((N_CHUNKS, 3))
    first = np.full(N_CHUNKS, n, dtype=np.int64)
    for c in prange(N_CHUNKS):
        vmax2 = amax2 = dmax2 = 0.0
        bad = n
        for i in range(c * n // N_CHUNKS, (c + 1) * n // N_CHUNKS):
            if moving:
                s, t = speed2_accel2_row(i, v, acc, kind)
                vmax2 = max(vmax2, s)
                amax2 = max(amax2, t)
            dmax2 = max(dmax2, displacement2_row(i, x, x_ref, box_len))
            if bad == n and check_row(i, x, v, rho, H, kind, lo, hi, rho0, rho_tol, v_limit) != 0:
                bad = i
        part[c, 0] = vmax2
        part[c, 1] = amax2
        part[c, 2] = dmax2
        first[c] = bad
    return part[:, 0].max(), part[:, 1].max(), part[:, 2].max(), first.min()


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
