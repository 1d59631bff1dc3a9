"""Serre-Green-Naghdi equations in 1D over a mildly sloping bed: a dispersive grid reference for the run-up
cases' propagation and shoaling, up to breaking (issue 14).  It stands for the Boussinesq-type model class
(FUNWAVE, Basilisk's green-naghdi.h) that the NTHMP approves beside the shallow-water one (reference/nswe.py),
which has no dispersion and turns BP4's wave into a bore early.

    h_t + (h v)_x = 0
    h v_t - 1/3 (h^3 v_tx)_x + 1/2 (h^2 b_x v_t)_x - 1/2 h^2 b_x v_tx + 3/4 h b_x^2 v_t
        + g h (h + b)_x + 1/2 h (v^2)_x + p_x + 3/2 p b_x / h = 0,
    p = 1/3 h^3 (v_x^2 - v v_xx) + 1/2 h^2 v (b_x v)_x

(h the depth, v the depth-averaged velocity, b the bed; the fully nonlinear, weakly dispersive equations
of Green & Naghdi 1976 in the mild-slope form, the b_xx terms dropped: exact on a plane beach away from its
toe; as DispersiveShallowWater.jl documents them).  Second-order central differences on a uniform grid,
a vertical wall (v = 0) at each end or a measured surface record driving the first node
(:func:`composite_beach_from_record`, BP5 from its incident gauge), v_t from one tridiagonal solve per
stage, classical Runge-Kutta 4 at ``cfl`` dx / max(|v| + sqrt(g h)).

What it leaves out, and so where it holds: no wet/dry front (the grid ends at a wall in water ``x_wall``
deep before the shoreline) and no breaking: past McCowan's limit, the crest eta over the local still depth
above 0.78, the unbroken crest grows without bound (BP4's H/d = 0.3 reaches it at t/T = 13.8, x/d = 9.1),
so :func:`plane_beach_solitary` reports ``t_break`` and its profiles are a reference before it.
Checked in tests/test_reference.py on the exact soliton h = d + A sech^2(k (x - c t)),
k = sqrt(3 A / (4 d^2 (d + A))), c = sqrt(g (d + A)), second order, on a lake at rest, on that soliton sent
in as a record, and against BP5's lab gauges (bounds in reports/thresholds.toml).  About 10 s a run.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.linalg import solve_banded

from reference.nswe import plane_beach_bed  # BP4's bed, the one frame both references run BP4 in

MCCOWAN = 0.78   # crest height over still depth at which a solitary wave breaks (McCowan 1894)


def _ddx(f: np.ndarray, dx: float) -> np.ndarray:
    d = np.empty_like(f)
    d[1:-1] = (f[2:] - f[:-2]) / (2.0 * dx)
    d[0] = (f[1] - f[0]) / dx
    d[-1] = (f[-1] - f[-2]) / dx
    return d


def _d2x(f: np.ndarray, dx: float) -> np.ndarray:
    d = np.zeros_like(f)
    d[1:-1] = (f[2:] - 2.0 * f[1:-1] + f[:-2]) / dx**2
    return d


@dataclass
class Solver:
    """One run: nodes ``x`` (uniform), bed ``b``, depth ``h`` > 0 and velocity ``v`` at the nodes (v = 0 at
    both end walls), gravity ``g``; :meth:`advance` steps them to a time."""
    x: np.ndarray
    b: np.ndarray
    h: np.ndarray
    v: np.ndarray
    g: float = 1.0
    t: float = 0.0
    # an inflow record at the x[0] end: surface elevation eta_in at times t_in (empty: a wall there); the
    # node follows it with the right-going simple wave's velocity 2 (sqrt(g (h0 + eta)) - sqrt(g h0))
    t_in: np.ndarray = field(default_factory=lambda: np.zeros(0))
    eta_in: np.ndarray = field(default_factory=lambda: np.zeros(0))
    bx: np.ndarray = field(init=False, repr=False)

    def __post_init__(self):
        self.x, self.b = np.asarray(self.x, dtype=float), np.asarray(self.b, dtype=float)
        self.h, self.v = np.array(self.h, dtype=float), np.array(self.v, dtype=float)
        self.bx = _ddx(self.b, self.dx)
        n = self.x.size
        self._inner = np.arange(1, n - 1)
        self._ab = np.zeros((3, n))   # the tridiagonal operator's bands, refilled each stage (ends: identity)
        self.t_in, self.eta_in = np.asarray(self.t_in, dtype=float), np.asarray(self.eta_in, dtype=float)
        if self.t_in.size:
            self.h0_in = float(-self.b[0])
            self.deta_in = np.gradient(self.eta_in, self.t_in)
            self.h[0], self.v[0] = self._inflow(self.t)[:2]
        else:
            self.v[0] = 0.0
        self.v[-1] = 0.0

    def _inflow(self, t: float) -> tuple[float, float, float, float]:
        """(h, v, h_t, v_t) at the inflow node at time t (still water outside the record's times)."""
        inside = self.t_in[0] <= t <= self.t_in[-1]
        eta = float(np.interp(t, self.t_in, self.eta_in)) if inside else 0.0
        deta = float(np.interp(t, self.t_in, self.deta_in)) if inside else 0.0
        h, g = self.h0_in + eta, self.g
        return h, 2.0 * (math.sqrt(g * h) - math.sqrt(g * self.h0_in)), deta, math.sqrt(g / h) * deta

    @property
    def dx(self) -> float:
        return float(self.x[1] - self.x[0])

    @property
    def eta(self) -> np.ndarray:
        """The free surface h + b."""
        return self.h + self.b

    def rate(self, h: np.ndarray, v: np.ndarray, t: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
        """(h_t, v_t) at time t (which only an inflow record reads)."""
        dx, g, bx = self.dx, self.g, self.bx
        vx = _ddx(v, dx)
        h3 = h**3
        p = h3 * (vx * vx - v * _d2x(v, dx)) / 3.0 + 0.5 * h * h * v * _ddx(bx * v, dx)
        f = -(g * h * _ddx(h + self.b, dx) + 0.5 * h * _ddx(v * v, dx) + _ddx(p, dx) + 1.5 * p * bx / h)
        # the operator on v_t, row i, q = h^2 bx:
        #   h w - 1/3 (h^3 w_x)_x + 1/2 (q w)_x - 1/2 q w_x + 3/4 h bx^2 w
        h3f = 0.5 * (h3[1:] + h3[:-1])            # at the faces i + 1/2
        q = h * h * bx
        ab, i = self._ab, self._inner              # solve_banded's layout: upper, diagonal, lower
        ab[1, i] = h[i] + (h3f[i] + h3f[i - 1]) / (3.0 * dx * dx) + 0.75 * h[i] * bx[i] ** 2
        ab[0, i + 1] = -h3f[i] / (3.0 * dx * dx) + (q[i + 1] - q[i]) / (4.0 * dx)
        ab[2, i - 1] = -h3f[i - 1] / (3.0 * dx * dx) - (q[i - 1] - q[i]) / (4.0 * dx)
        ab[1, 0] = ab[1, -1] = 1.0                 # the walls: v_t = 0, or the inflow's v_t
        f[0] = f[-1] = 0.0
        inflow = self._inflow(t) if self.t_in.size else None
        if inflow is not None:
            f[0] = inflow[3]
        vt = solve_banded((1, 1), ab, f)
        ht = -_ddx(h * v, dx)                      # at a wall (v = 0) one-sided: no flux through it
        if inflow is not None:
            ht[0] = inflow[2]
        return ht, vt

    def step(self, dt: float) -> None:
        h, v, t = self.h, self.v, self.t
        k1 = self.rate(h, v, t)
        k2 = self.rate(h + 0.5 * dt * k1[0], v + 0.5 * dt * k1[1], t + 0.5 * dt)
        k3 = self.rate(h + 0.5 * dt * k2[0], v + 0.5 * dt * k2[1], t + 0.5 * dt)
        k4 = self.rate(h + dt * k3[0], v + dt * k3[1], t + dt)
        self.h = h + dt / 6.0 * (k1[0] + 2.0 * k2[0] + 2.0 * k3[0] + k4[0])
        self.v = v + dt / 6.0 * (k1[1] + 2.0 * k2[1] + 2.0 * k3[1] + k4[1])
        self.t += dt
        if self.t_in.size:   # the inflow node on the record itself (no drift from integrating its rate)
            self.h[0], self.v[0] = self._inflow(self.t)[:2]

    def time_step(self, cfl: float) -> float:
        return cfl * self.dx / float(np.max(np.abs(self.v) + np.sqrt(self.g * np.maximum(self.h, 0.0))))

    def advance(self, t_out: float, cfl: float = 0.25, until=None) -> bool:
        """Step to ``t_out``; stop early (returning False) where ``until(self)`` turns true after a step or
        the depth stops being positive and finite (then the state is that of the failing step)."""
        while self.t < t_out - 1e-12:
            self.step(min(self.time_step(cfl), t_out - self.t))
            if not (np.all(np.isfinite(self.h)) and self.h.min() > 0.0):
                return False
            if until is not None and until(self):
                return False
        return True

    def crest(self) -> tuple[float, float, float]:
        """(x, eta, eta / still depth) at the highest surface."""
        e = self.eta
        k = int(np.argmax(e))
        return float(self.x[k]), float(e[k]), float(e[k] / max(-float(self.b[k]), 1e-300))


def soliton(x, x0: float, A: float, depth: float = 1.0, g: float = 1.0, t: float = 0.0,
            direction: float = 1.0):
    """The equations' exact solitary wave of height A over a flat bed ``depth`` deep, its crest at x0 at
    t = 0, moving toward +x (``direction`` 1) or -x (-1): (h, v)."""
    c = math.sqrt(g * (depth + A))
    k = math.sqrt(3.0 * A / (4.0 * depth**2 * (depth + A)))
    h = depth + A / np.cosh(k * (np.asarray(x, dtype=float) - x0 - direction * c * t)) ** 2
    return h, direction * c * (1.0 - depth / h)


@dataclass
class BeachRun:
    """What :func:`plane_beach_solitary` returns (d = g = 1 units)."""
    profiles: dict          # t -> (x, eta) at the requested times while valid (or all, past_break)
    crests: dict            # t -> (x, eta) of the highest surface, the same times
    t_break: float          # the crest first passes McCowan's limit over the local still depth (NaN: not yet)
    x_break: float          # where
    t_wall: float           # the wave reaches the end wall: |eta| there over WALL_SIGNAL H (NaN: not yet)

    @property
    def t_valid(self) -> float:
        """The end of the window in which the run stands for the beach: the first of t_break and t_wall."""
        ts = [t for t in (self.t_break, self.t_wall) if not math.isnan(t)]
        return min(ts) if ts else math.inf


WALL_SIGNAL = 0.25   # |eta| at the shallow end wall, over H, that says the wave has reached it (its front,
#                      not the sech^2 tail: at H/d = 0.0185 that is 18 d ahead at 5 % of H)


def plane_beach_solitary(H_over_d: float, cot_beta: float, times, dx: float = 0.025, x_wall: float = 1.0,
                         initial: str = "long-wave", cfl: float = 0.25, past_break: bool = False) -> BeachRun:
    """BP4 in d = g = 1 (t in T = sqrt(d/g)): the wave of reference/nswe.plane_beach_solitary (crest H at
    x_s = cot + acosh(sqrt 20) / gamma, gamma = sqrt(3 H / 4)) on the grid from a wall at ``x_wall`` (where
    the still water is x_wall / cot deep) to one past the wave's tail.  ``initial``: "long-wave" (BP4's:
    eta = H sech^2(gamma (x - x_s)), u = -eta), "solitary" (the same eta, u = -c eta / (1 + eta),
    c = sqrt(1 + H): solitary-beach's ``initial_velocity=solitary``) or "soliton" (these equations' own
    exact wave, :func:`soliton`, wider than BP4's).

    Stops at the first requested time past McCowan's limit (``t_break``, the crest's ``x_break``) or past
    the wave's arrival at the end wall (``t_wall``), where the run no longer stands for a beach: the
    profiles and crests hold the times before.  ``past_break``: go on to the last time regardless (the
    unbroken wave, for studies), unless the depth fails."""
    if initial not in ("long-wave", "solitary", "soliton"):
        raise ValueError(f"initial must be 'long-wave', 'solitary' or 'soliton', not {initial!r}")
    H = float(H_over_d)
    gamma = math.sqrt(0.75 * H)
    x_s = cot_beta + math.acosh(math.sqrt(20.0)) / gamma
    x = np.arange(x_wall, x_s + math.acosh(math.sqrt(2000.0)) / gamma + dx, dx)
    b = plane_beach_bed(x, cot_beta)
    if initial == "soliton":
        hs, v = soliton(x, x_s, H, direction=-1.0)
        h = hs - 1.0 - b
    else:
        eta = H / np.cosh(gamma * (x - x_s)) ** 2
        h = eta - b
        v = -eta if initial == "long-wave" else -math.sqrt(1.0 + H) * eta / (1.0 + eta)
    s = Solver(x=x, b=b, h=h, v=v)
    run = BeachRun({}, {}, math.nan, math.nan, math.nan)

    def watch(sv: Solver) -> bool:   # note the first break and the wave's arrival at the wall
        if math.isnan(run.t_break):
            xc, _, ratio = sv.crest()
            if ratio > MCCOWAN:
                run.t_break, run.x_break = sv.t, xc
        if math.isnan(run.t_wall) and abs(sv.eta[0]) > WALL_SIGNAL * H:
            run.t_wall = sv.t
        return not past_break and not math.isinf(run.t_valid)

    for t_out in sorted(float(t) for t in times):
        if not s.advance(t_out, cfl, until=watch):
            break
        run.profiles[t_out] = (s.x.copy(), s.eta.copy())
        run.crests[t_out] = s.crest()[:2]
    return run


def composite_beach_from_record(bed: np.ndarray, level: float, x_in: float, t_in, eta_in, t_out, gauges: dict,
                                dx: float = 0.01, g: float = 9.81, cfl: float = 0.25,
                                past_break: bool = False) -> dict:
    """A BP5-type run in these equations, as reference/nswe.composite_beach_from_record runs it: the
    measured surface record ``eta_in(t_in)`` at ``x_in`` drives the flume from there (the node follows the
    record with the simple wave's velocity) to the vertical wall at the bed polyline's last x, still water
    at ``level`` from t_in[0]; SI units.  The bed must stay under water to the wall (no wet/dry front).

    Returns {"t": output times, gauge name: elevation above still water at each, "u": {gauge name: the
    depth-averaged velocity there}, "wall": the level at the wall node, "wall_max": its highest, read every
    5 ms, "t_break": the first time a crest stands over McCowan's limit of the local still depth (NaN if
    none)}; from t_break on the readings are NaN (the unbroken crest is no longer the water's), and wall_max
    is the highest before it.  With ``past_break`` the run goes on unbroken after t_break until the solver
    fails (readings NaN from then): offshore of the break the water has not yet heard of it (the
    disturbance comes back at the long-wave speed), which a record taken there for a nested model needs."""
    bed = np.asarray(bed, dtype=float)
    x_wall = float(bed[-1, 0])
    n = int(round((x_wall - x_in) / dx)) + 1
    x = np.linspace(x_in, x_wall, n)
    b = np.interp(x, bed[:, 0], bed[:, 1]) - level
    if b.max() >= 0.0:
        raise ValueError(f"the bed rises to the still-water level at x = {x[np.argmax(b >= 0)]:g} m: the "
                         "Serre-Green-Naghdi reference needs water all the way to the end wall")
    s = Solver(x=x, b=b, h=-b, v=np.zeros_like(x), g=g, t=float(t_in[0]), t_in=t_in, eta_in=eta_in)
    out = {"t": [], "wall": [], **{k: [] for k in gauges}}
    vel = {k: [] for k in gauges}
    wall_max, t_break, failed = -np.inf, math.nan, False

    def broken(sv: Solver) -> bool:
        nonlocal t_break
        if math.isnan(t_break) and sv.crest()[2] > MCCOWAN:
            t_break = sv.t
        return not past_break and not math.isnan(t_break)

    for t in t_out:
        while not failed and s.t < t - 1e-12:
            failed = not s.advance(min(t, s.t + 0.005), cfl, until=broken)
            if math.isnan(t_break):
                if failed:       # a depth that stopped being positive and finite, before any break
                    t_break = s.t
                else:
                    wall_max = max(wall_max, float(s.eta[-1]))
        out["t"].append(float(t))
        live = not failed if past_break else math.isnan(t_break)
        out["wall"].append(float(s.eta[-1]) if live else math.nan)
        for k, xg in gauges.items():
            out[k].append(float(np.interp(xg, x, s.eta)) if live else math.nan)
            vel[k].append(float(np.interp(xg, x, s.v)) if live else math.nan)
    res = {k: np.array(v) for k, v in out.items()}
    res["u"] = {k: np.array(v) for k, v in vel.items()}
    res["wall_max"], res["t_break"] = (wall_max if np.isfinite(wall_max) else math.nan), t_break
    return res
