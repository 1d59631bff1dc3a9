"""Compose the terms a case selects into fused neighbour passes and step them in time.

"Model no more than a scene needs": a :class:`Physics` names the terms; a term not
named is never compiled nor computed.  A step (see :mod:`sph.integrate`) runs

    density pass  (continuity + delta-SPH) at the half-step positions
    force pass    [density summation] -> EOS -> [wall extrapolation] -> [kernel correction]
                  -> fused forces (pressure, viscosities, conduction, gravity)
                  -> force hooks (per-particle forces such as surface tension)

on one Verlet neighbour list, rebuilt when a particle has moved half the skin.
"""
from __future__ import annotations

import json
import math
import os
import time
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from .integrate import (
    CHECK_REASONS,
    advance_density,
    advance_enthalpy,
    check_state,
    drift,
    fluid_extrema,
    kick,
    max_displacement,
    pec_correct,
    pec_predict,
    time_step,
)
from .kernels import get_kernel
from .neighbors import NeighborGrid, ParticleOutsideGrid
from .particles import FLUID, Particles
from .passes import (
    KERNEL_ID,
    VISCOSITY_ID,
    make_correction_pass,
    make_density_rate_pass,
    make_force_pass,
    make_params,
    make_summation_pass,
    make_wall_pass,
)
from .terms.eos import pressure_from_density

PHASES = ("neighbours", "density", "forces", "integrate", "checks", "output")
BACKENDS = ("cpu", "cuda")
INTEGRATORS = ("kdk", "pec")  # sph.integrate: staggered kick-drift-kick (2 passes) | predict-evaluate-correct (1)
_DEFAULT_BACKEND = [None]


def default_backend() -> str:
    """The backend a Simulation gets when none is named: set_default_backend (``sph run
    --backend``), else the SPH_BACKEND environment variable, else cpu."""
    import os
    return _DEFAULT_BACKEND[0] or os.environ.get("SPH_BACKEND", "cpu")


def set_default_backend(name: str) -> None:
    if name not in BACKENDS:
        raise ValueError(f"backend must be one of {BACKENDS}, got {name!r}")
    _DEFAULT_BACKEND[0] = name


class _ProgressFile:
    """Progress of a run for another process (the GUI, issue 15): when the environment variable
    ``SPH_PROGRESS_FILE`` names a file, the run loop writes ``{"t", "t_end", "step", "elapsed_s"}``
    there as JSON, atomically (temporary file + rename), at most every 0.5 s of wall time."""

    def __init__(self, t_end: float, t_wall: float):
        self.path = os.environ.get("SPH_PROGRESS_FILE")
        self.t_end, self.t_wall, self.last = t_end, t_wall, -math.inf

    def __call__(self, t: float, step: int, force: bool = False) -> None:
        now = time.perf_counter()
        if not self.path or (not force and now - self.last < 0.5):
            return
        self.last = now
        tmp = f"{self.path}.{os.getpid()}.tmp"
        try:
            with open(tmp, "w") as f:
                json.dump({"t": t, "t_end": self.t_end, "step": step, "elapsed_s": now - self.t_wall}, f)
            os.replace(tmp, self.path)
        except OSError:  # progress is a convenience: never fail a run over it
            pass


class SimulationDiverged(RuntimeError):
    """The run failed a divergence check; carries the step, time and reason."""

    def __init__(self, step: int, t: float, reason: str):
        self.step, self.t, self.reason = step, t, reason
        super().__init__(f"diverged at step {step}, t = {t:.6g} s: {reason}")


@dataclass(frozen=True)
class Physics:
    """The terms a scene uses and their coefficients (SI units)."""

    h: float                              # smoothing length [m]
    kernel: str = "wendland"
    rho0: float = 1000.0                  # reference density [kg/m^3]
    c0: float = 0.0                       # artificial sound speed [m/s] (Tait EOS)
    gamma: float = 7.0
    density: str = "continuity"           # "continuity" | "summation" | "fixed"
    delta: float = 0.0                    # delta-SPH coefficient (0 = off; 0.1 is usual)
    pressure: bool = True
    alpha: float = 0.0                    # Monaghan artificial viscosity (0 = off)
    viscosity: str = "none"               # "none" | "morris" | "laplacian"
    nu: float = 0.0                       # kinematic viscosity [m^2/s]
    conduction: bool = False
    gravity: tuple = ()                   # body acceleration vector [m/s^2]; empty = off
    gradient_correction: bool = False     # Bonet & Lok kernel-gradient correction in the pressure term
    move: bool = True                     # False: particles stay put (conduction scenes)
    rho_tol: float = 0.2                  # divergence check: |rho/rho0 - 1| <= rho_tol
    v_limit: float = 0.0                  # divergence check: fluid speed <= v_limit (0 = off)
    wall_no_tension: bool = False         # fluid-wall pressure pairs never attract (sph/terms/wall_contact.py)
    wall_repulsion: tuple = ()            # (r0 [m], D [m^2/s^2]): Monaghan 1994 wall repulsion; empty = off
    eta2: float = 0.01                    # eta^2/h^2 in the Morris and Monaghan denominators (Morris 1997)

    def __post_init__(self):
        if self.density not in ("continuity", "summation", "fixed"):
            raise ValueError(f"density must be continuity|summation|fixed, got {self.density!r}")
        if self.viscosity not in VISCOSITY_ID:
            raise ValueError(f"viscosity must be one of {sorted(VISCOSITY_ID)}, got {self.viscosity!r}")
        get_kernel(self.kernel)
        if self.wall_repulsion:
            r0, d = self.wall_repulsion
            if not (r0 > 0 and d >= 0 and math.isfinite(r0 * d)):
                raise ValueError(f"wall_repulsion needs r0 > 0 and D >= 0, got {self.wall_repulsion}")


@dataclass
class MovingWall:
    """Wall particles (a boolean mask) with prescribed velocity(t) and acceleration(t) vectors."""

    mask: np.ndarray
    velocity: Callable[[float], np.ndarray]
    acceleration: Callable[[float], np.ndarray] = None


@dataclass
class RunStats:
    n_steps: int = 0
    t: float = 0.0
    wall_time_s: float = 0.0
    dt_min: float = math.inf
    dt_max: float = 0.0
    dt_limit_counts: dict = field(default_factory=dict)
    split: dict = field(default_factory=lambda: {k: 0.0 for k in PHASES})
    n_evaluations: int = 0
    n_pairs_last: int = 0


class Simulation:
    """A particle set, its physics and its domain; :meth:`run` steps it to t_end.

    ``backend="cuda"`` (or ``sph run --backend cuda``) runs every pass and update as CUDA
    kernels built from the same row functions (:mod:`sph.cuda`)."""

    backend = "cpu"

    def __init__(self, particles: Particles, physics: Physics, lo, hi, periodic=(), *,
                 moving_walls=(), force_hooks=(), cfl: float = 0.25, dt: float = 0.0,
                 alpha_thermal: float = 0.0, skin: float = 0.3, wall_temperature=None,
                 backend: str | None = None, integrator: str = "kdk"):
        # wall_temperature: optional callable(particles) -> (N,) temperatures the conduction
        # term uses (fluid entries = their own T); lets walls present an image temperature
        # (a mirrored Dirichlet or insulated boundary) while their own T stays fixed, as the
        # wall pass does for the no-slip ghost velocity.  None: every particle's own T.
        self.wall_temperature = wall_temperature
        backend = backend or default_backend()
        if backend not in BACKENDS:
            raise ValueError(f"backend must be one of {BACKENDS}, got {backend!r}")
        if integrator not in INTEGRATORS:
            raise ValueError(f"integrator must be one of {INTEGRATORS}, got {integrator!r}")
        if integrator == "pec" and not physics.move:
            raise ValueError("integrator pec steps moving particles; a static scene (move=False) uses kdk")
        self.integrator = integrator
        self.pa = particles
        self.ph = physics
        dim = particles.dim
        kern = get_kernel(physics.kernel)
        self.kernel = kern
        # Verlet skin: the list holds pairs within support + skin and is reused until some
        # particle has moved skin/2; pairs beyond the support contribute exactly zero.
        self.skin = skin * physics.h if physics.move else 0.0
        self.r_cut = kern.support * physics.h
        self.grid = NeighborGrid(lo, hi, self.r_cut + self.skin, periodic)
        if self.grid.dim != dim:
            raise ValueError("domain and particles differ in dimension")
        self.moving_walls = list(moving_walls)
        self.force_hooks = list(force_hooks)
        self.cfl, self.dt_fixed, self.alpha_thermal = cfl, dt, alpha_thermal
        g = tuple(physics.gravity) if physics.gravity else (0.0,) * dim
        self.g = np.array(g, dtype=float)
        self.prm = make_params(physics.h, kern.norm_w(physics.h, dim), kern.norm_grad(physics.h, dim),
                               rho0=physics.rho0, c0=physics.c0, gamma=physics.gamma, alpha=physics.alpha,
                               delta=physics.delta, mu=physics.nu * physics.rho0, g=g, eta2=physics.eta2,
                               lj_r0=physics.wall_repulsion[0] if physics.wall_repulsion else 0.0,
                               lj_d=physics.wall_repulsion[1] if physics.wall_repulsion else 0.0)
        kid = KERNEL_ID[physics.kernel]
        has_walls = bool(np.any(particles.kind != FLUID))
        moves = physics.move
        needs_walls = has_walls and (physics.pressure or physics.viscosity != "none" or physics.alpha > 0)
        # the passes this scene needs, as the arguments of their builders (None = not used);
        # without pressure or artificial viscosity the walls need only their ghost velocity
        self._selection = sel = {
            "summation": (dim, kid) if physics.density == "summation" else None,
            "walls": (dim, kid, physics.pressure or physics.alpha > 0) if needs_walls else None,
            "correction": (dim, kid) if physics.gradient_correction else None,
            "density_rate": (dim, kid, physics.delta > 0) if moves and physics.density == "continuity" else None,
            "forces": (dim, kid, physics.pressure, physics.alpha > 0, VISCOSITY_ID[physics.viscosity],
                       physics.conduction, physics.gradient_correction,
                       bool(physics.gravity) and bool(np.any(self.g != 0)),
                       physics.wall_no_tension and physics.pressure, bool(physics.wall_repulsion)),
        }
        if integrator == "pec" and sel["density_rate"] is not None:
            # one pass per step: the force pass also accumulates drho/dt (continuity + delta-SPH)
            sel["forces"] = sel["forces"] + (True, physics.delta > 0)
            sel["density_rate"] = None
        # what a step calls, by name: the CPU loops here; sph.cuda swaps in kernels of the same rows
        self._fn = {
            "summation": make_summation_pass(*sel["summation"]) if sel["summation"] else None,
            "walls": make_wall_pass(*sel["walls"]) if sel["walls"] else None,
            "correction": make_correction_pass(*sel["correction"]) if sel["correction"] else None,
            "density_rate": make_density_rate_pass(*sel["density_rate"]) if sel["density_rate"] else None,
            "forces": make_force_pass(*sel["forces"]),
            "eos": pressure_from_density, "kick": kick, "drift": drift, "advance_density": advance_density,
            "advance_enthalpy": advance_enthalpy, "pec_predict": pec_predict, "pec_correct": pec_correct,
        }
        n = particles.n
        # the particles each pass computes (kinds never change during a run)
        self._idx = {"fluid": np.flatnonzero(particles.kind == FLUID).astype(np.int64),
                     "wall": np.flatnonzero(particles.kind != FLUID).astype(np.int64),
                     "all": np.arange(n, dtype=np.int64)}
        self.acc = np.zeros((n, dim))
        self.drho = np.zeros(n)
        self.dH = np.zeros(n)
        self.L = np.zeros((n, dim, dim)) if physics.gradient_correction else np.zeros((1, dim, dim))
        # PEC keeps the state at t_n for its corrector
        self._x0 = np.zeros((n, dim)) if integrator == "pec" else np.zeros((1, dim))
        self._v0 = np.zeros((n, dim)) if integrator == "pec" else np.zeros((1, dim))
        self._rho0 = np.zeros(n) if integrator == "pec" else np.zeros(1)
        self.t = 0.0
        self.step_no = 0
        self.stats = RunStats()
        self._nbrs = None
        self._x_built = None
        self.n_builds = 0
        self.any_moving_walls = bool(self.moving_walls)
        for w in self.moving_walls:
            self._apply_wall_motion(w, 0.0)
        if self.backend == "cuda":
            self._setup_device()

    def __new__(cls, *args, backend: str | None = None, **kw):
        # Simulation(..., backend="cuda") is the same class with sph.cuda's device stepping
        # in front; a case's own subclass keeps its overrides either way.
        if (backend or default_backend()) == "cuda" and getattr(cls, "backend", "cpu") != "cuda":
            from .cuda import cuda_class
            return super().__new__(cuda_class(cls))
        return super().__new__(cls)

    @property
    def neighbours(self):
        """(start, nbr) CSR neighbour list of the last evaluation."""
        return self._nbrs

    def _timed(self, phase, t0):
        t1 = time.perf_counter()
        self.stats.split[phase] += t1 - t0
        return t1

    def update_neighbours(self):
        """Rebuild the Verlet list if any particle moved more than half the skin since the last build."""
        pa = self.pa
        if self._nbrs is not None:
            if not self.ph.move and not self.any_moving_walls:
                return self._nbrs
            if max_displacement(pa.x, self._x_built, self.grid.box_len) < 0.5 * self.skin:
                return self._nbrs
        t0 = time.perf_counter()
        start, nbr, _ = self.grid.build(pa.x)
        self._nbrs = (start, nbr)
        self._x_built = pa.x.copy()
        self.n_builds += 1
        self.stats.n_pairs_last = int(nbr.shape[0])
        self._timed("neighbours", t0)
        return self._nbrs

    # ---------------------------------------------------------------- backend primitives
    # The step below is written once, in these terms; sph.cuda.CudaMixin overrides them to
    # hold the arrays on the device and launch kernels of the same row functions.
    def _arrays(self) -> dict:
        """Every array a step touches, by name (here the host arrays themselves)."""
        pa, g = self.pa, self.grid
        return dict(x=pa.x, v=pa.v, vv=pa.vv, rho=pa.rho, p=pa.p, m=pa.m, kind=pa.kind, T=pa.T, H=pa.H, k=pa.k,
                    cp=pa.cp, aw=pa.aw, acc=self.acc, drho=self.drho, dH=self.dH, L=self.L, prm=self.prm,
                    x0=self._x0, v0=self._v0, rho0=self._rho0, lo=g.lo, box_len=g.box_len,
                    fluid_idx=self._idx["fluid"], wall_idx=self._idx["wall"], all_idx=self._idx["all"])

    def _call(self, name: str, *args) -> None:
        """Run loop ``name`` (a pass over args[0] = its particle indices, or an update over
        all particles)."""
        self._fn[name](*args)

    def _sync(self) -> None:
        """Wait for the work launched so far (a no-op on the CPU)."""

    def _pass_neighbours(self):
        """(start, nbr) as the passes read them."""
        return self._nbrs

    def _temperature(self, a):
        """The temperatures eq. (10) sees: the particles' own, or the walls' images."""
        return a["T"] if self.wall_temperature is None else self.wall_temperature(self.pa)

    def _run_hooks(self) -> None:
        for hook in self.force_hooks:
            hook(self)

    # ---------------------------------------------------------------- evaluation
    def density_rate(self) -> None:
        """drho/dt at the current (half-step) state, into self.drho."""
        self.update_neighbours()
        a, (start, nbr) = self._arrays(), self._pass_neighbours()
        t0 = time.perf_counter()
        self._call("density_rate", a["fluid_idx"], a["x"], a["v"], a["rho"], a["m"], a["kind"], start, nbr,
                   a["box_len"], a["prm"], a["drho"])
        self._sync()
        self._timed("density", t0)

    def evaluate(self) -> None:
        """Forces (acc) and heating (dH) at the current state (and drho/dt with PEC)."""
        ph, fn = self.ph, self._fn
        self.update_neighbours()
        a, (start, nbr) = self._arrays(), self._pass_neighbours()
        t0 = time.perf_counter()
        if fn["summation"] is not None:
            self._call("summation", a["fluid_idx"], a["x"], a["m"], a["kind"], start, nbr, a["box_len"], a["prm"],
                       a["rho"])
        if ph.pressure and ph.density != "fixed":
            self._call("eos", a["rho"], a["kind"], ph.rho0, ph.c0, ph.gamma, a["p"])
        if fn["walls"] is not None:
            self._call("walls", a["wall_idx"], a["x"], a["v"], a["rho"], a["p"], a["kind"], a["aw"], start, nbr,
                       a["box_len"], a["prm"], a["vv"])
        if fn["correction"] is not None:
            self._call("correction", a["all_idx"], a["x"], a["m"], a["rho"], a["kind"], start, nbr, a["box_len"],
                       a["prm"], a["L"])
        self._sync()
        t0 = self._timed("density", t0)
        self._call("forces", a["fluid_idx"], a["x"], a["v"], a["vv"], a["rho"], a["p"], a["m"], a["kind"],
                   self._temperature(a), a["k"], start, nbr, a["box_len"], a["L"], a["prm"], a["acc"], a["dH"],
                   a["drho"])
        if self.force_hooks:
            self._run_hooks()
        self._sync()
        self._timed("forces", t0)
        self.stats.n_evaluations += 1

    # ---------------------------------------------------------------- stepping
    def _apply_wall_motion(self, w: MovingWall, t: float):
        self.pa.v[w.mask] = np.asarray(w.velocity(t), dtype=float)
        if w.acceleration is not None:
            self.pa.aw[w.mask] = np.asarray(w.acceleration(t), dtype=float)

    def _extrema(self) -> tuple[float, float]:
        """(max |v|, max |a|) over fluid particles (the CUDA backend reduces on the device)."""
        return fluid_extrema(self.pa.v, self.acc, self.pa.kind)

    def stable_dt(self) -> tuple[float, str]:
        if self.dt_fixed > 0:
            return self.dt_fixed, "fixed"
        vmax, amax = self._extrema() if self.ph.move else (0.0, 0.0)
        return time_step(self.ph.h, self.ph.c0 if self.ph.move else 0.0, vmax, amax, self.cfl,
                         nu=self.ph.nu if self.ph.viscosity != "none" else 0.0,
                         alpha_thermal=self.alpha_thermal if self.ph.conduction else 0.0)

    def step(self, dt: float) -> None:
        if self.integrator == "pec":
            return self._step_pec(dt)
        ph, a = self.ph, self._arrays()
        mw = self.any_moving_walls
        t0 = time.perf_counter()
        if ph.move:
            self._call("kick", a["v"], a["kind"], a["acc"], 0.5 * dt)
            for w in self.moving_walls:
                self._apply_wall_motion(w, self.t + 0.5 * dt)
            self._call("drift", a["x"], a["v"], a["kind"], 0.5 * dt, a["lo"], a["box_len"], mw)
            self._sync()
            t0 = self._timed("integrate", t0)
            if self._fn["density_rate"] is not None:
                self.density_rate()
                t0 = time.perf_counter()
                self._call("advance_density", a["rho"], a["kind"], a["drho"], dt)
            self._call("drift", a["x"], a["v"], a["kind"], 0.5 * dt, a["lo"], a["box_len"], mw)
        self._finish_step(dt, t0, kick=ph.move)

    def _step_pec(self, dt: float) -> None:
        """Predict-evaluate-correct: one fused neighbour pass per step (see sph.integrate)."""
        a, mw = self._arrays(), self.any_moving_walls
        state = (a["x"], a["v"], a["rho"], a["x0"], a["v0"], a["rho0"], a["kind"], a["acc"], a["drho"])
        t0 = time.perf_counter()
        self._call("pec_predict", *state, 0.5 * dt, a["lo"], a["box_len"], mw)
        for w in self.moving_walls:
            self._apply_wall_motion(w, self.t + 0.5 * dt)
        self._sync()
        t0 = self._timed("integrate", t0)
        self.evaluate()
        t0 = time.perf_counter()
        self._call("pec_correct", *state, dt, a["lo"], a["box_len"], mw)
        self._finish_step(dt, t0, kick=False, evaluate=False)

    def _finish_step(self, dt, t0, kick: bool, evaluate: bool = True) -> None:
        """Enthalpy update, the clock and the walls at t + dt, then (KDK) the force evaluation
        and the closing half kick, and the divergence checks."""
        ph, a = self.ph, self._arrays()
        if ph.conduction:
            self._call("advance_enthalpy", a["H"], a["T"], a["cp"], a["kind"], a["dH"], dt)
        self.t += dt
        for w in self.moving_walls:
            self._apply_wall_motion(w, self.t)
        self._sync()
        t0 = self._timed("integrate", t0)
        if evaluate:
            self.evaluate()
            t0 = time.perf_counter()
            if kick:
                self._call("kick", a["v"], a["kind"], a["acc"], 0.5 * dt)
            self._sync()
            t0 = self._timed("integrate", t0)
        self.step_no += 1
        self.check()
        self._timed("checks", t0)

    def check(self) -> None:
        pa, ph = self.pa, self.ph
        code, i = check_state(pa.x, pa.v, pa.rho, pa.H, pa.kind, self.grid.lo, self.grid.hi,
                              ph.rho0 if (ph.move and ph.density != "fixed") else 0.0, ph.rho_tol, ph.v_limit)
        if code:
            detail = {1: "", 2: f" (rho = {pa.rho[i]:.6g}, rho0 = {ph.rho0:g}, bound {ph.rho_tol:g})",
                      3: f" (x = {np.array2string(pa.x[i], precision=4)})",
                      4: f" (|v| = {np.linalg.norm(pa.v[i]):.4g} m/s, limit {ph.v_limit:g})"}[code]
            raise SimulationDiverged(self.step_no, self.t, f"{CHECK_REASONS[code]} at particle {i}{detail}")

    def run(self, t_end: float, output_every: float = 0.0, on_output=None, progress: bool = True,
            max_steps: int = 10**9, desc: str = "sph") -> RunStats:
        """Step to t_end, calling ``on_output(sim)`` at t = 0, every ``output_every`` seconds
        (hit exactly) and at t_end.  Raises :class:`SimulationDiverged` on failure, after
        the outputs written so far."""
        from tqdm import tqdm

        t_wall = time.perf_counter()
        note = _ProgressFile(t_end, t_wall)  # the GUI's progress channel (issue 15)
        try:
            if self.step_no == 0:
                self.evaluate()
            self.check()
        except ParticleOutsideGrid as e:
            raise SimulationDiverged(self.step_no, self.t, str(e)) from None
        outs = [] if output_every <= 0 else list(np.arange(1, int(t_end / output_every + 1e-9) + 1) * output_every)
        outs = [t for t in outs if t < t_end * (1 - 1e-12)] + [t_end]
        if on_output is not None:
            t0 = time.perf_counter()
            on_output(self)
            self._timed("output", t0)
        k_out = 0
        bar = tqdm(total=t_end, unit="s", desc=desc, delay=2.0, disable=not progress, leave=False,
                   bar_format="{desc}: {percentage:3.0f}%|{bar}| t={n:.4g}/{total:.4g} s [{elapsed}<{remaining}]{postfix}")
        try:
            while k_out < len(outs) and self.step_no < max_steps:
                dt, limit = self.stable_dt()
                target = outs[k_out]
                if self.t + dt >= target * (1 - 1e-12) or target - (self.t + dt) < 1e-9 * dt:
                    dt = target - self.t
                    hit = True
                else:
                    hit = False
                if not (dt > 0 and math.isfinite(dt)):
                    raise SimulationDiverged(self.step_no, self.t, f"time step not positive (dt = {dt:g})")
                st = self.stats
                st.dt_min = min(st.dt_min, dt) if not hit else st.dt_min
                st.dt_max = max(st.dt_max, dt)
                st.dt_limit_counts[limit] = st.dt_limit_counts.get(limit, 0) + 1
                try:
                    self.step(dt)
                except ParticleOutsideGrid as e:
                    raise SimulationDiverged(self.step_no, self.t, str(e)) from None
                if hit:
                    self.t = target
                    k_out += 1
                    if on_output is not None:
                        t0 = time.perf_counter()
                        on_output(self)
                        self._timed("output", t0)
                bar.update(dt)
                note(self.t, self.step_no)
                if self.step_no % 200 == 0:
                    bar.set_postfix_str(f"step {self.step_no}, dt {dt:.2e}", refresh=False)
        finally:
            bar.close()
            note(self.t, self.step_no, force=True)
            self.stats.n_steps = self.step_no
            self.stats.t = self.t
            self.stats.wall_time_s += time.perf_counter() - t_wall
        return self.stats

    # ---------------------------------------------------------------- diagnostics
    def kinetic_energy(self) -> float:
        f = self.pa.fluid
        return float(0.5 * np.sum(self.pa.m[f] * np.sum(self.pa.v[f] ** 2, axis=1)))

    def fluid_mass(self) -> float:
        return float(np.sum(self.pa.m[self.pa.fluid]))
