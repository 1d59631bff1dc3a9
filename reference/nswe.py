"""Nonlinear shallow-water equations in 1D over a bed with wet/dry fronts: a grid-based reference for
the run-up cases (issue 14), the role that GeoClaw, MOST and FUNWAVE play in the NTHMP benchmarks.

    h_t + (h u)_x = 0,     (h u)_t + (h u^2 + g h^2 / 2)_x = -g h z_x

Finite volumes: HLL fluxes (Toro 2009, sec. 10.3; the dry-side wave speeds u -+ 2 sqrt(g h)) on the
hydrostatic reconstruction of Audusse et al. (2004, SIAM J. Sci. Comput. 25, 2050), which keeps still
water still over any bed and the depth non-negative at the front; first order in space, Heun's method
in time at CFL 0.45.  No dispersion: a breaking wave is a bore, and run-up is what the long-wave theory
of Synolakis (1987) solves exactly for non-breaking waves (tests/test_reference.py checks the law
R/d = 2.831 sqrt(cot beta) (H/d)^(5/4)).

Bed friction (``friction`` = Cf, default 0): the quadratic bed stress tau = rho Cf |u| u of the SPH bed
shear (sph/terms/bed_friction.py), (h u)_t = ... - Cf |u| u, split from the rest and applied after each
Heun step as hu <- hu / (1 + dt Cf |u| / h): the exact solution of u_t = -Cf u |u| / h over the step, so
it only slows a cell, however thin (the implicit treatment GeoClaw and SWALS give Manning's friction).
Cf is dimensionless, so d = g = 1 runs take it as it is.  With it a breaking wave's bore stops on the
beach: the run-up of the model class NTHMP approves, with the same friction as the SPH run (without it
the bore runs on, R/d 0.43 / 0.63 / 0.88 at t/T = 30 / 35 / 45 for BP4's H/d = 0.3).

Units are the caller's; :func:`plane_beach_solitary` works in d = g = 1 (x/d, t/T with T = sqrt(d/g)),
BP4's frame: x from the initial shoreline, positive offshore, the beach z = -x / cot(beta) for
0 < x < cot(beta) rising on to dry land at x < 0, flat z = -1 beyond.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numba import njit

DRY = 1e-8   # depth under which a cell is dry (its velocity zero), in the caller's units


@njit(cache=True)
def _hll(hl, ul, hr, ur, g):
    """HLL flux (mass, momentum) between reconstructed states, and the fastest wave speed; a dry side
    takes the wet side's front speed u -+ 2 sqrt(g h)."""
    if hl <= DRY and hr <= DRY:
        return 0.0, 0.0, 0.0
    cl, cr = math.sqrt(g * hl), math.sqrt(g * hr)
    sl = ur - 2.0 * cr if hl <= DRY else min(ul - cl, ur - cr)
    sr = ul + 2.0 * cl if hr <= DRY else max(ul + cl, ur + cr)
    fl0, fl1 = hl * ul, hl * ul * ul + 0.5 * g * hl * hl
    fr0, fr1 = hr * ur, hr * ur * ur + 0.5 * g * hr * hr
    s = max(abs(sl), abs(sr))
    if sl >= 0.0:
        return fl0, fl1, s
    if sr <= 0.0:
        return fr0, fr1, s
    den = sr - sl
    return ((sr * fl0 - sl * fr0 + sl * sr * (hr - hl)) / den,
            (sr * fl1 - sl * fr1 + sl * sr * (hr * ur - hl * ul)) / den, s)


@njit(cache=True)
def _rate(h, hu, z, dx, g, hg=-1.0, ug=0.0):
    """d(h, hu)/dt of every cell and the fastest wave speed; reflective walls at both ends, or at the left
    end (x[0] side) a ghost cell of depth ``hg`` >= 0 and velocity ``ug`` over the first cell's bed (an
    inflow state, see :func:`_inflow`)."""
    n = h.shape[0]
    dh, dq = np.zeros(n), np.zeros(n)
    smax = 0.0
    for f in range(n + 1):                 # interface f between cells f - 1 and f (ghosts mirror the ends)
        il, ir = max(f - 1, 0), min(f, n - 1)
        ul = hu[il] / h[il] if h[il] > DRY else 0.0
        ur = hu[ir] / h[ir] if h[ir] > DRY else 0.0
        h_il = h[il]
        if f == 0:
            ul = -ur
            if hg >= 0.0:
                h_il, ul = hg, ug
        if f == n:
            ur = -ul
        zs = max(z[il], z[ir])                                   # Audusse's interface bed z*
        hl = max(0.0, h_il + z[il] - zs)
        hr = max(0.0, h[ir] + z[ir] - zs)
        f0, f1, s = _hll(hl, ul, hr, ur, g)
        smax = max(smax, s)
        # the reconstruction's pressure corrections keep a lake at rest: the cell on the left sees
        # g/2 (h^2 - hl^2) at this interface, the cell on the right g/2 (h^2 - hr^2)
        if f > 0:
            dh[f - 1] -= f0 / dx
            dq[f - 1] -= (f1 + 0.5 * g * (h[f - 1] ** 2 - hl * hl)) / dx
        if f < n:
            dh[f] += f0 / dx
            dq[f] += (f1 + 0.5 * g * (h[f] ** 2 - hr * hr)) / dx
    return dh, dq, smax


@dataclass
class Solver:
    """Cells of width ``dx`` with centres ``x`` and bed ``z``; reflective walls at both ends."""

    x: np.ndarray
    z: np.ndarray
    h: np.ndarray
    hu: np.ndarray
    g: float = 1.0
    t: float = 0.0
    # an inflow record at the left end (x[0] side): surface elevation eta_in at times t_in over still water
    # depth_in deep (empty: a reflective wall there)
    t_in: np.ndarray = field(default_factory=lambda: np.zeros(0))
    eta_in: np.ndarray = field(default_factory=lambda: np.zeros(0))
    depth_in: float = 0.0
    friction: float = 0.0   # Cf of the bed stress rho Cf |u| u

    @property
    def dx(self) -> float:
        return float(self.x[1] - self.x[0])

    def velocity(self) -> np.ndarray:
        return np.where(self.h > DRY, self.hu / np.maximum(self.h, DRY), 0.0)

    def _rate(self, h, hu):
        return _rate(h, hu, self.z, self.dx, self.g)

    def advance(self, t_out: float, cfl: float = 0.45, x_lo: float = math.inf, wet: float = DRY) -> float:
        """Heun steps at ``cfl`` of the fastest wave to t = ``t_out``; returns the highest bed z of the
        shoreline on the way (:func:`_shoreline_z`: the landward end of the wet run that starts at x >= x_lo)."""
        self.h, self.hu, self.t, zmax = _advance(self.h, self.hu, self.z, self.x, self.dx, self.g, self.t,
                                                 t_out, cfl, x_lo, wet, np.asarray(self.t_in, dtype=float),
                                                 np.asarray(self.eta_in, dtype=float), float(self.depth_in),
                                                 float(self.friction))
        return zmax


@njit(cache=True)
def _shoreline_z(h, x, z, x_lo, wet):
    """Bed z of the shoreline: the cell after the last cell at x < x_lo that is not deeper than ``wet``."""
    for i in range(h.shape[0] - 1, -1, -1):
        if x[i] < x_lo and h[i] <= wet:
            return z[min(i + 1, h.shape[0] - 1)]
    return z[0]


@njit(cache=True)
def _inflow(t, t_in, eta_in, depth, g):
    """The left ghost's (depth, velocity) at time t from a surface record eta_in(t_in) over still water
    ``depth`` deep: a right-going simple wave, u = 2 (sqrt(g (d + eta)) - sqrt(g d)) (Riemann invariant
    of the still water); -1 (a reflective wall) when no record is given."""
    if t_in.shape[0] == 0:
        return -1.0, 0.0
    hg = max(depth + np.interp(t, t_in, eta_in), 0.0)
    return hg, 2.0 * (math.sqrt(g * hg) - math.sqrt(g * depth))


@njit(cache=True)
def _friction(h, hu, dt, cf):
    """The quadratic bed stress over a step dt: hu / (1 + dt Cf |u| / h), exact for u_t = -Cf u |u| / h at
    fixed h (dry cells keep hu = 0)."""
    if cf <= 0.0:
        return hu
    out = hu.copy()
    for i in range(h.shape[0]):
        if h[i] > DRY:
            out[i] = hu[i] / (1.0 + dt * cf * abs(hu[i]) / (h[i] * h[i]))
    return out


@njit(cache=True)
def _advance(h, hu, z, x, dx, g, t, t_out, cfl, x_lo, wet, t_in, eta_in, depth_in, cf):
    zmax = -np.inf
    while t < t_out - 1e-12:
        hg, ug = _inflow(t, t_in, eta_in, depth_in, g)
        dh, dq, s = _rate(h, hu, z, dx, g, hg, ug)
        dt = min(cfl * dx / max(s, 1e-12), t_out - t)
        h1 = np.maximum(h + dt * dh, 0.0)
        q1 = np.where(h1 > DRY, hu + dt * dq, 0.0)
        hg, ug = _inflow(t + dt, t_in, eta_in, depth_in, g)
        dh2, dq2, _ = _rate(h1, q1, z, dx, g, hg, ug)
        h = np.maximum(0.5 * (h + h1 + dt * dh2), 0.0)
        hu = _friction(h, np.where(h > DRY, 0.5 * (hu + q1 + dt * dq2), 0.0), dt, cf)
        t += dt
        zmax = max(zmax, _shoreline_z(h, x, z, x_lo, wet))
    return h, hu, t, zmax


def plane_beach_bed(x, cot_beta: float):
    """BP4's bed in d = 1: the beach z = -x / cot(beta) for x < cot(beta) (on to dry land at x < 0), flat
    z = -1 beyond."""
    return np.where(x < cot_beta, -x / cot_beta, -1.0)


def plane_beach_solitary(H_over_d: float, cot_beta: float, times, dx: float = 0.01,
                         x_far: float | None = None, x_land: float | None = None, wet: float | None = None,
                         long_wave_velocity: bool = True, friction: float = 0.0):
    """BP4 (Synolakis 1987) in d = g = 1: the initial solitary wave eta = H sech^2(gamma (x - x_s)),
    gamma = sqrt(3H/4), crest at x_s = cot + acosh(sqrt 20) / gamma, moving shoreward with
    u = -eta (long-wave) or -c eta / (1 + eta) (``long_wave_velocity`` False); bed stress Cf = ``friction``.

    Returns (profiles: dict t -> (x, eta; NaN where dry) at the requested ``times`` (t/T), an array of
    (t, the highest shoreline z since the previous time), runup R/d = the highest shoreline z to the
    last time).  The dry land (unless ``x_land`` is given) rises max(3 H, 0.3) d and is raised twice over
    until the shoreline stops short of its top (R/d = NaN if it still reaches it at 4.8 d: a frictionless
    bore)."""
    land = -cot_beta * max(3.0 * H_over_d, 0.3) if x_land is None else x_land
    while True:
        out = _plane_beach_run(H_over_d, cot_beta, times, dx, x_far, land, wet, long_wave_velocity, friction)
        if out[2] < -land / cot_beta - 2.0 * dx / cot_beta:
            return out
        if x_land is not None or -land / cot_beta > 2.4:
            return out[0], out[1], math.nan
        land *= 2.0


def _plane_beach_run(H, cot_beta, times, dx, x_far, x_land, wet, long_wave_velocity, friction):
    gamma = math.sqrt(0.75 * H)
    x_s = cot_beta + math.acosh(math.sqrt(20.0)) / gamma
    x_far = x_far if x_far is not None else x_s + math.acosh(math.sqrt(500.0)) / gamma
    x = np.arange(x_land + 0.5 * dx, x_far, dx)
    z = plane_beach_bed(x, cot_beta)
    eta = H / np.cosh(gamma * (x - x_s)) ** 2
    h = np.maximum(eta - z, 0.0) * (x > 0)
    eta_w = np.where(h > 0, eta, 0.0)
    u = -eta_w if long_wave_velocity else -math.sqrt(1.0 + H) * eta_w / (1.0 + eta_w)
    s = Solver(x=x, z=z, h=h, hu=h * u, g=1.0, friction=friction)
    wet = wet if wet is not None else 1e-3 * H
    times = sorted(float(t) for t in times)
    profiles, shore = {}, []
    for t_out in times:
        z_hi = s.advance(t_out, x_lo=cot_beta, wet=wet)
        shore.append((s.t, z_hi))
        profiles[t_out] = (s.x.copy(), np.where(s.h > wet, s.h + s.z, np.nan))
    return profiles, np.array(shore), float(max(zh for _, zh in shore))


def composite_beach_from_record(bed: np.ndarray, level: float, x_in: float, t_in, eta_in, t_out, gauges: dict,
                                dx: float = 0.005, g: float = 9.81, cfl: float = 0.45,
                                friction: float = 0.0) -> dict:
    """BP5-type run: the measured surface record ``eta_in(t_in)`` (a gauge seaward of the slopes, at ``x_in``)
    drives a right-going simple wave into the flume from there to a vertical reflecting wall at the bed's last
    x (the way the NTHMP runs BP5 from its incident gauge), still water at ``level`` (bed polyline ``bed``,
    columns x, z, SI units) from ``t_in[0]``.  Returns {"t": output times, gauge name: elevation above still
    water at each (linear between cell centres; NaN while dry), "wall": the water level above still water in
    the cell at the wall (its highest between outputs is "wall_max")}."""
    bed = np.asarray(bed, dtype=float)
    x = np.arange(x_in + 0.5 * dx, bed[-1, 0], dx)
    z = np.interp(x, bed[:, 0], bed[:, 1])
    depth_in = level - float(np.interp(x_in, bed[:, 0], bed[:, 1]))
    s = Solver(x=x, z=z, h=np.maximum(level - z, 0.0), hu=np.zeros_like(x), g=g, t=float(t_in[0]),
               t_in=np.asarray(t_in, dtype=float), eta_in=np.asarray(eta_in, dtype=float), depth_in=depth_in,
               friction=friction)
    out = {"t": [], "wall": [], **{k: [] for k in gauges}}
    wall_max = -np.inf
    for t in t_out:
        # the wall cell's highest level between outputs: read every 5 ms (the run-up peak lasts ~0.5 s)
        while s.t < t - 1e-12:
            s.advance(min(t, s.t + 0.005), cfl)
            wall_max = max(wall_max, float(s.h[-1] + s.z[-1]) - level)
        lev = np.where(s.h > 1e-6, s.h + s.z, np.nan)
        out["t"].append(s.t)
        out["wall"].append(float(lev[-1] - level))
        for k, xg in gauges.items():
            out[k].append(float(np.interp(xg, x, lev)) - level)
    res = {k: np.array(v) for k, v in out.items()}
    res["wall_max"] = wall_max
    return res
