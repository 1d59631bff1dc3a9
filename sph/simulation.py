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
import sys
import time
from dataclasses import dataclass, field
from typing import Callable

import numpy as np
from numba import njit

from . import integrate as _int
from .backend import CpuBackend
from .integrate import CHECK_REASONS, time_step
from .kernels import get_kernel
from .neighbors import NeighborGrid, ParticleOutsideGrid
from .particles import FLUID, Particles
from .passes import VISCOSITY_ID, Pass, make_params
from .plan import make_plan

PHASES = ("neighbours", "density", "forces", "integrate", "checks", "output")
BACKENDS = ("cpu", "cuda")
INTEGRATORS = ("kdk", "pec")  # sph.integrate: staggered kick-drift-kick (2 passes) | predict-evaluate-correct (1)
_DEFAULT_BACKEND = [None]
PRECISIONS = ("float64", "float32")
STORED_FLOAT32 = ("x", "v", "rho", "p")  # the particle arrays --precision float32 stores in float32
_DEFAULT_PRECISION = [None]


def default_precision() -> str:
    """The storage precision a Simulation gets when none is named: set_default_precision (``sph run
    --precision``), else the SPH_PRECISION environment variable, else float64."""
    return _DEFAULT_PRECISION[0] or os.environ.get("SPH_PRECISION", "float64")


def set_default_precision(name: str | None) -> None:
    if name is not None and name not in PRECISIONS:
        raise ValueError(f"precision must be one of {PRECISIONS}, got {name!r}")
    _DEFAULT_PRECISION[0] = name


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
    slip_walls: bool = False              # free-slip walls: no artificial/physical viscosity on fluid-wall pairs
    bed_friction: float = 0.0             # Cf of the quadratic bed shear rho Cf |u| u on walls (0 = off)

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
        if not (self.bed_friction >= 0 and math.isfinite(self.bed_friction)):
            raise ValueError(f"bed_friction (Cf) must be >= 0, got {self.bed_friction}")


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

    def dt_limit_shares(self) -> dict:
        """Fraction of the steps whose dt each limit set ({"cfl": 0.93, "force": 0.07}; sph.integrate.time_step),
        output-time hits counted with the limit that would have applied: why a run takes the steps it does."""
        n = sum(self.dt_limit_counts.values())
        return {k: c / n for k, c in sorted(self.dt_limit_counts.items())} if n else {}


@njit(cache=True, inline="always")
def _own_temperature_row(i, cfg, T, Tc):
    Tc[i] = T[i]


@njit(cache=True, inline="always")
def _image_temperature_row(r, cfg, img_index, img_source, img_offset, img_sign, T, Tc):
    """Image particle index[r] shows offset[r] + sign[r] T[source[r]] to eq. (10) (a mirrored
    Dirichlet or insulated boundary); r runs over the images, not over the particles."""
    Tc[img_index[r]] = img_offset[r] + img_sign[r] * T[img_source[r]]


OWN_TEMPERATURE = Pass("own_temperature", _own_temperature_row, reads=("T",), writes=("Tc",), flags=())
IMAGE_TEMPERATURE = Pass("image_temperature", _image_temperature_row,
                         reads=("img_index", "img_source", "img_offset", "img_sign", "T"), writes=("Tc",),
                         over="images", flags=())


def _is_image_set(f) -> bool:
    """A wall-temperature object given as arrays (index, source, offset, sign), which runs as a pass
    on either backend, rather than as an opaque host callable."""
    return all(hasattr(f, k) for k in ("index", "source", "offset", "sign"))


def _host_view(name: str):
    """An attribute shown in the original particle order and current: reading it brings the
    backend's state back first (``engine.to_host()``: free when nothing changed since; the CPU
    backend puts reordered arrays back in place, the CUDA backend copies what a launch wrote)."""
    def get(self):
        eng = self.__dict__.get("engine")
        if eng is not None:
            eng.to_host()
        return self.__dict__[name]

    def set_(self, value):
        self.__dict__[name] = value

    return property(get, set_)


class Simulation:
    """A particle set, its physics and its domain; :meth:`run` steps it to t_end.

    The step is written once over a :class:`sph.backend.Backend` held in ``self.engine``:
    ``backend="cpu"`` (prange loops) or ``"cuda"`` (kernels of the same rows, state on the
    device, :mod:`sph.cuda`).  What runs is ``self.plan`` (:func:`sph.plan.make_plan`).
    ``self.backend`` is the backend's name.

    ``pa``, ``acc``, ``drho``, ``dH`` and ``L`` are host views in the original particle order,
    current whenever read (particles are reordered by cell inside the backend, see
    sph.backend.CpuBackend); the solver itself uses the backend's arrays."""

    pa, acc, drho, dH, L = (_host_view(k) for k in ("_pa", "_acc", "_drho", "_dH", "_L"))

    def __init__(self, particles: Particles, physics: Physics, lo, hi, periodic=(), *,
                 moving_walls=(), force_hooks=(), cfl: float = 0.25, dt: float = 0.0,
                 alpha_thermal: float = 0.0, skin: float = 0.3, wall_temperature=None,
                 backend: str | None = None, integrator: str = "kdk", reorder: bool | None = None,
                 precision: str | None = None):
        # wall_temperature: optional temperatures the conduction term uses for walls (fluid
        # entries = their own T), letting walls present an image temperature (a mirrored
        # Dirichlet or insulated boundary) while their own T stays fixed, as the wall pass does
        # for the no-slip ghost velocity: an object with arrays index, source, offset, sign
        # (image index[r] shows offset[r] + sign[r] T[source[r]]; runs as a pass on either
        # backend), or any callable(particles) -> (N,) (run on the host).  None: own T.
        self.wall_temperature = wall_temperature
        backend = backend or default_backend()
        if backend not in BACKENDS:
            raise ValueError(f"backend must be one of {BACKENDS}, got {backend!r}")
        if integrator not in INTEGRATORS:
            raise ValueError(f"integrator must be one of {INTEGRATORS}, got {integrator!r}")
        if integrator == "pec" and not physics.move:
            raise ValueError("integrator pec steps moving particles; a static scene (move=False) uses kdk")
        self.backend = backend
        self.integrator = integrator
        # particles sorted by cell at every neighbour rebuild (sph.backend.CpuBackend): default on
        # the CUDA backend in moving scenes (neighbour reads coalesce); off on the CPU, where it was
        # measured side by side to gain nothing at 1e5 and to cost 7 % at 1e6 particles (2026-12-15).
        # SPH_REORDER=1 or 0 forces it; a static scene keeps its (lattice) order
        env = os.environ.get("SPH_REORDER", "")
        wanted = env == "1" if env in ("0", "1") else backend == "cuda"
        self.reorder = (physics.move and wanted) if reorder is None else reorder
        self._pa = particles
        # storage precision (issue 12 item 4): float32 stores x, v, rho, p in float32 (rebound on
        # the Particles); every row accumulates its pair sums, rates and reductions in float64
        # locals and writes forces, drho/dt, enthalpy in float64 arrays, so only the stored state
        # is rounded to 24 bits
        self.precision = precision or default_precision()
        if self.precision not in PRECISIONS:
            raise ValueError(f"precision must be one of {PRECISIONS}, got {self.precision!r}")
        if self.precision == "float32":
            for k in STORED_FLOAT32:
                setattr(particles, k, np.ascontiguousarray(getattr(particles, k), dtype=np.float32))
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
                               lj_d=physics.wall_repulsion[1] if physics.wall_repulsion else 0.0,
                               bed_cf=physics.bed_friction)
        self.any_moving_walls = bool(self.moving_walls)
        self.plan = make_plan(physics, dim, bool(np.any(particles.kind != FLUID)), integrator,
                              gravity_on=bool(physics.gravity) and bool(np.any(self.g != 0)),
                              moving_walls=self.any_moving_walls, host_hooks=self.force_hooks,
                              alpha_thermal=alpha_thermal)
        cfg = list(self.plan.cfg)
        # terms that run on the backend (force hooks with passes, e.g. surface tension): their
        # arrays, prm slots and cfg flags join the simulation's
        self._term_arrays = {}
        for hook in self.force_hooks:
            if hasattr(hook, "passes"):
                self._term_arrays.update(hook.arrays)
                for slot, value in hook.params.items():
                    self.prm[slot] = value
                for slot, value in hook.flags.items():
                    cfg[slot] = int(value)
        self.cfg = tuple(cfg)
        self.extra_fields = tuple(self._term_arrays)  # host copies refreshed with the state
        n = particles.n
        # the particles each pass computes (kinds never change during a run)
        self.index = {"fluid": np.flatnonzero(particles.kind == FLUID).astype(np.int64),
                      "wall": np.flatnonzero(particles.kind != FLUID).astype(np.int64),
                      "all": np.arange(n, dtype=np.int64)}
        for k, w in enumerate(self.moving_walls):
            self.index[f"moving_wall_{k}"] = np.flatnonzero(w.mask).astype(np.int64)
        if _is_image_set(wall_temperature):
            self.index["images"] = np.arange(np.size(wall_temperature.index), dtype=np.int64)
        self._acc = np.zeros((n, dim))
        self._drho = np.zeros(n)
        self._dH = np.zeros(n)
        self._L = np.zeros((n, dim, dim)) if physics.gradient_correction else np.zeros((1, dim, dim))
        # PEC keeps the state at t_n for its corrector
        pec = integrator == "pec"
        self._x0 = np.zeros((n, dim)) if pec else np.zeros((1, dim))
        self._v0 = np.zeros((n, dim)) if pec else np.zeros((1, dim))
        self._rho0 = np.zeros(n) if pec else np.zeros(1)
        self._Tc = np.zeros(n) if wall_temperature is not None else None
        self.t = 0.0
        self.step_no = 0
        self.stats = RunStats()
        self._nbrs = None
        self._x_built = None
        self.n_builds = 0
        # Verlet check without a device read inside the step: an upper bound on the largest
        # displacement since the last build, exact after each step's reductions (check) and
        # raised by dt' * (bound on speed) at each drift of dt' (see _step_speed)
        self._disp = math.inf
        self._speed = math.inf
        if backend == "cuda":
            from .cuda import CudaBackend
            self.engine = CudaBackend(self)
        else:
            self.engine = CpuBackend(self)
        for w in self.moving_walls:
            self._apply_wall_motion(w, 0.0)
        # whoever holds the Particles (a case's closure, a test) reads them current and in order
        self._pa.__dict__["_sync"] = self.engine.to_host

    def host_arrays(self) -> dict:
        """Every array a pass may name, as host arrays (what a backend starts from)."""
        pa, g = self._pa, self.grid
        a = dict(x=pa.x, v=pa.v, vv=pa.vv, rho=pa.rho, p=pa.p, m=pa.m, kind=pa.kind, T=pa.T, H=pa.H, k=pa.k,
                 cp=pa.cp, aw=pa.aw, wn=pa.wn, acc=self._acc, drho=self._drho, dH=self._dH, L=self._L, prm=self.prm,
                 x_n=self._x0, v_n=self._v0, rho_n=self._rho0, lo=g.lo, box_len=g.box_len,
                 Tc=pa.T if self._Tc is None else self._Tc,
                 start=np.zeros(2, dtype=np.int64), nbr=np.zeros(1, dtype=np.int32))
        a.update(self._term_arrays)
        wt = self.wall_temperature
        if _is_image_set(wt):
            a.update(img_index=np.asarray(wt.index, dtype=np.int64), img_source=np.asarray(wt.source, dtype=np.int64),
                     img_offset=np.asarray(wt.offset, dtype=float), img_sign=np.asarray(wt.sign, dtype=float))
        return a

    # ---------------------------------------------------------------- host views
    @property
    def neighbours(self):
        """(start, nbr) CSR neighbour list of the last evaluation, as host arrays."""
        if self._nbrs is None:
            return None
        return self.engine.neighbours_on_host()

    def to_host(self, names=None) -> None:
        """Make the host arrays (sim.pa.*, sim.acc, sim.drho, sim.dH) current; ``names`` limits the
        copy to those arrays (a no-op on the CPU backend)."""
        self.engine.to_host(names)

    def device_nbytes(self) -> int:
        """Bytes the backend holds apart from the host arrays (0 on the CPU)."""
        return self.engine.nbytes()

    def _timed(self, phase, t0):
        t1 = time.perf_counter()
        self.stats.split[phase] += t1 - t0
        return t1

    def update_neighbours(self):
        """Rebuild the Verlet list if any particle moved more than half the skin since the last build."""
        if self._nbrs is not None:
            if not self.ph.move and not self.any_moving_walls:
                return self._nbrs
            if self._disp < 0.5 * self.skin:
                return self._nbrs
        t0 = time.perf_counter()
        start, nbr = self.engine.rebuild()
        self._disp = 0.0
        self._nbrs = (start, nbr)
        self.n_builds += 1
        self.stats.n_pairs_last = int(nbr.shape[0])
        self._timed("neighbours", t0)
        return self._nbrs

    # ---------------------------------------------------------------- evaluation
    def density_rate(self) -> None:
        """drho/dt at the current (half-step) state, into self.drho."""
        self.update_neighbours()
        t0 = time.perf_counter()
        self.engine.launch(self.plan.density_rate)
        self.engine.sync()
        self._timed("density", t0)

    def _conduction_temperatures(self) -> None:
        """Tc, the temperatures eq. (10) sees: own T, with the walls' images when given."""
        wt, eng = self.wall_temperature, self.engine
        if wt is None or not self.ph.conduction:
            return
        if _is_image_set(wt):
            eng.launch(OWN_TEMPERATURE)
            eng.launch(IMAGE_TEMPERATURE)
        else:  # an opaque callable: on the host
            eng.to_host(("T",))
            self._Tc[:] = wt(self.pa)
            eng.to_device(("Tc",))

    def _run_hooks(self) -> None:
        """Host hooks on host copies: each reads what it declares in ``reads`` (default: the whole
        state) and adds to sim.acc, which goes back to the backend."""
        eng = self.engine
        for hook in self.force_hooks:
            if hasattr(hook, "passes"):  # a term on the backend: no copies
                hook(self)
                continue
            reads = getattr(hook, "reads", None)
            eng.to_host(None if reads is None else tuple(reads) + tuple(getattr(hook, "writes", ("acc",))))
            hook(self)
            eng.to_device(getattr(hook, "writes", ("acc",)))

    def evaluate(self) -> None:
        """Forces (acc) and heating (dH) at the current state (and drho/dt with PEC)."""
        self.update_neighbours()
        eng = self.engine
        t0 = time.perf_counter()
        for p in self.plan.evaluate[:-1]:
            eng.launch(p)
        eng.sync()
        t0 = self._timed("density", t0)
        self._conduction_temperatures()
        eng.launch(self.plan.evaluate[-1])
        if self.force_hooks:
            self._run_hooks()
        eng.sync()
        self._timed("forces", t0)
        self.stats.n_evaluations += 1

    # ---------------------------------------------------------------- stepping
    def _apply_wall_motion(self, w: MovingWall, t: float):
        """The prescribed velocity (and acceleration) of wall w at time t, written by a pass."""
        eng, k = self.engine, self.moving_walls.index(w)
        a = eng.arrays()
        eng.launch(_int.SET_ROWS, f"moving_wall_{k}", value=np.asarray(w.velocity(t), dtype=float), out=a["v"])
        if w.acceleration is not None:
            eng.launch(_int.SET_ROWS, f"moving_wall_{k}", value=np.asarray(w.acceleration(t), dtype=float),
                       out=a["aw"])

    def stable_dt(self) -> tuple[float, str]:
        if self.dt_fixed > 0:
            return self.dt_fixed, "fixed"
        vmax, amax = self.engine.extrema() if self.ph.move else (0.0, 0.0)
        return time_step(self.ph.h, self.ph.c0 if self.ph.move else 0.0, vmax, amax, self.cfl,
                         nu=self.ph.nu if self.ph.viscosity != "none" else 0.0,
                         alpha_thermal=self.alpha_thermal if self.ph.conduction else 0.0)

    def _step_speed(self, dt: float) -> None:
        """A bound on every particle's speed during the step from t to t + dt, from the packed
        reductions of the state at t (no further device read): a fluid particle drifts with
        v + dt/2 a (KDK's half-kicked, PEC's predicted velocity), so |v| <= vmax + dt/2 amax; a
        wall with its velocity at t (the reduction) or the prescribed one at t + dt/2, t + dt.
        update_neighbours compares the displacement it implies with half the skin: it rebuilds
        no later than the exact check would, at most one step earlier."""
        r = self.engine.reduce()
        s = math.sqrt(r[0]) + 0.5 * dt * math.sqrt(r[1])
        wall = math.sqrt(r[4])
        for w in self.moving_walls:
            for t in (self.t + 0.5 * dt, self.t + dt):
                wall = max(wall, float(np.linalg.norm(w.velocity(t))))
        self._speed = max(s, wall) if self.any_moving_walls else s

    def _drifted(self, dt: float) -> None:
        """Positions advanced by dt at most at the bounded speed (for the Verlet check)."""
        self._disp += dt * self._speed

    def step(self, dt: float) -> None:
        if self.integrator == "pec":
            return self._step_pec(dt)
        ph, eng = self.ph, self.engine
        t0 = time.perf_counter()
        if ph.move:
            self._step_speed(dt)
            eng.launch(_int.KICK, dt=0.5 * dt)
            for w in self.moving_walls:
                self._apply_wall_motion(w, self.t + 0.5 * dt)
            eng.launch(_int.DRIFT, dt=0.5 * dt)
            self._drifted(0.5 * dt)
            eng.sync()
            t0 = self._timed("integrate", t0)
            if self.plan.density_rate is not None:
                self.density_rate()
                t0 = time.perf_counter()
                eng.launch(_int.ADVANCE_DENSITY, dt=dt)
            eng.launch(_int.DRIFT, dt=0.5 * dt)
            self._drifted(0.5 * dt)
        self._finish_step(dt, t0, kick=ph.move)

    def _step_pec(self, dt: float) -> None:
        """Predict-evaluate-correct: one fused neighbour pass per step (see sph.integrate)."""
        eng = self.engine
        t0 = time.perf_counter()
        self._step_speed(dt)
        eng.launch(_int.PEC_PREDICT, dt=0.5 * dt)
        self._drifted(0.5 * dt)  # x* = x_n + dt/2 v_n; the corrector's move is checked by the next reductions
        for w in self.moving_walls:
            self._apply_wall_motion(w, self.t + 0.5 * dt)
        eng.sync()
        t0 = self._timed("integrate", t0)
        self.evaluate()
        t0 = time.perf_counter()
        eng.launch(_int.PEC_CORRECT, dt=dt)
        self._finish_step(dt, t0, kick=False, evaluate=False)

    def _finish_step(self, dt, t0, kick: bool, evaluate: bool = True) -> None:
        """Enthalpy update, the clock and the walls at t + dt, then (KDK) the force evaluation
        and the closing half kick, and the divergence checks."""
        eng = self.engine
        if self.ph.conduction:
            eng.launch(_int.ADVANCE_ENTHALPY, dt=dt)
        self.t += dt
        for w in self.moving_walls:
            self._apply_wall_motion(w, self.t)
        eng.sync()
        t0 = self._timed("integrate", t0)
        if evaluate:
            self.evaluate()
            t0 = time.perf_counter()
            if kick:
                eng.launch(_int.KICK, dt=0.5 * dt)
            eng.sync()
            t0 = self._timed("integrate", t0)
        self.step_no += 1
        self.check()
        self._timed("checks", t0)

    def check(self) -> None:
        """The step's reductions (one packed device read on CUDA): divergence, and the exact
        displacement since the last neighbour build for the next step's Verlet check."""
        r = self.engine.reduce()
        self._disp = math.sqrt(r[2])
        if self.engine.first_failure() < 0:
            return
        self.to_host()  # name the failure from the host copy
        pa, ph = self.pa, self.ph
        code, i = _int.check_state(pa.x, pa.v, pa.rho, pa.H, pa.kind, self.grid.lo, self.grid.hi,
                                   ph.rho0 if (ph.move and ph.density != "fixed") else 0.0, ph.rho_tol, ph.v_limit)
        detail = {1: "", 2: f" (rho = {pa.rho[i]:.6g}, rho0 = {ph.rho0:g}, bound {ph.rho_tol:g})",
                  3: f" (x = {np.array2string(pa.x[i], precision=4)})",
                  4: f" (|v| = {np.linalg.norm(pa.v[i]):.4g} m/s, limit {ph.v_limit:g})"}[code]
        raise SimulationDiverged(self.step_no, self.t, f"{CHECK_REASONS[code]} at particle {i}{detail}")

    def run(self, t_end: float, output_every: float = 0.0, on_output=None, progress: bool = True,
            max_steps: int = 10**9, desc: str = "sph", after_step=None) -> RunStats:
        """Step to t_end, calling ``on_output(sim)`` at t = 0, every ``output_every`` seconds
        (hit exactly) and at t_end.  Raises :class:`SimulationDiverged` on failure, after
        the outputs written so far.  ``after_step(sim)`` runs after each step and its outputs;
        True stops the run there (sph.checkpoint: checkpoints, SIGINT/SIGTERM).  A simulation
        restored by :meth:`load_state` continues with the first output after its t."""
        from tqdm import tqdm

        if on_output is not None:
            user_output = on_output

            def on_output(sim):  # outputs read host arrays: bring the state back (original order) first
                sim.to_host()
                return user_output(sim)   # a case's row (cases._common.run_simulation collects it)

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
        if on_output is not None and self.step_no == 0:
            t0 = time.perf_counter()
            on_output(self)
            self._timed("output", t0)
        k_out = int(np.searchsorted(outs, self.t, side="right"))  # 0 unless restored mid-run
        # On a terminal the bar redraws 10 times a second; into a log file (CI, a batch job, `make verify > log`)
        # every redraw is a line of text, so there it is drawn every 30 s
        tty = bool(getattr(sys.stderr, "isatty", lambda: False)())
        bar = tqdm(total=t_end, unit="s", desc=desc, delay=2.0, disable=not progress, leave=False,
                   mininterval=0.1 if tty else 30.0,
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
                if after_step is not None and after_step(self):  # checkpoint / stop request
                    break
        finally:
            bar.close()
            self.to_host()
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

    # ---------------------------------------------------------------- checkpoint state (issue 17)
    def state(self) -> dict:
        """Everything the next step reads, as host copies: ``load_state`` of it on a Simulation
        built the same way continues bit for bit.  Particle arrays (and their extra arrays),
        acc/drho/dH/L, PEC's x0/v0/rho0, t, step_no, the Verlet list with the positions it was
        built at (rebuilding it would order the pairs, hence the sums, the same way, but storing
        it costs little and needs no argument), the statistics, and the running numbers (int/float
        attributes) of the force hooks, e.g. a heat ledger's accumulated heat."""
        # every array a launch wrote (L, PEC's x_n, ... too), in the original particle order; the
        # working order (reordered particles), its list and build positions beside them
        self.to_host(tuple(self.engine.arrays()))
        cp = np.copy
        work = self.engine.working_state() if self._nbrs is not None else {"ids": None, "nbrs": None,
                                                                            "x_built": None}
        nbrs = work["nbrs"]
        return {"n": self.pa.n, "integrator": self.integrator, "t": self.t, "step_no": self.step_no,
                "pa": {k: cp(a) for k, a in self.pa.arrays().items()},
                "pa_extra": {k: cp(a) for k, a in self.pa.extra.items() if isinstance(a, np.ndarray)},
                "acc": cp(self.acc), "drho": cp(self.drho), "dH": cp(self.dH), "L": cp(self.L),
                "x0": cp(self._x0), "v0": cp(self._v0), "rho0": cp(self._rho0),
                "nbrs": None if nbrs is None else tuple(cp(a) for a in nbrs),
                "x_built": None if work["x_built"] is None else cp(work["x_built"]), "n_builds": self.n_builds,
                "ids": None if work["ids"] is None else cp(work["ids"]),
                "stats": {k: (dict(v) if isinstance(v, dict) else v) for k, v in vars(self.stats).items()},
                "hooks": [{k: v for k, v in vars(h).items() if isinstance(v, (int, float, np.integer, np.floating))}
                          if hasattr(h, "__dict__") else {} for h in self.force_hooks]}

    def load_state(self, d: dict) -> None:
        """Restore :meth:`state` into this Simulation (same scene, physics and integrator)."""
        if d["n"] != self.pa.n or d["integrator"] != self.integrator or len(d["hooks"]) != len(self.force_hooks):
            raise ValueError(f"checkpoint of {d['n']} particles ({d['integrator']}) does not fit this "
                             f"simulation of {self.pa.n} ({self.integrator})")
        # in place: whoever holds a particle array (a case's closure, a hook) sees the restored values
        def put(get, set_, k, src):
            dst = get(k)
            if isinstance(dst, np.ndarray) and dst.shape == src.shape and dst.dtype == src.dtype:
                dst[...] = src
            else:
                set_(k, np.array(src))

        for k, a in d["pa"].items():
            put(lambda k: getattr(self.pa, k), lambda k, a: setattr(self.pa, k, a), k, a)
        for k, a in d["pa_extra"].items():
            put(self.pa.extra.get, self.pa.extra.__setitem__, k, a)
        for k in ("acc", "drho", "dH", "L", "x0", "v0", "rho0"):
            name = k if k in ("acc", "drho", "dH", "L") else f"_{k}"
            put(lambda n: getattr(self, n), lambda n, a: setattr(self, n, a), name, d[k])
        self.t, self.step_no, self.n_builds = d["t"], d["step_no"], d["n_builds"]
        self._nbrs = None if d["nbrs"] is None else tuple(np.array(a) for a in d["nbrs"])
        x_built = None if d["x_built"] is None else np.array(d["x_built"])
        self._x_built = None
        # the backend's argument arrays: the restored ones (a rebound array; on CUDA uploaded) and
        # the restored list with the positions it was built at
        self.engine = type(self.engine)(self)
        self._pa.__dict__["_sync"] = self.engine.to_host
        if self._nbrs is not None:
            self._nbrs = self.engine.restore_neighbours(self._nbrs, x_built, d.get("ids"))
        self.stats = RunStats(**d["stats"])
        for h, numbers in zip(self.force_hooks, d["hooks"]):
            vars(h).update(numbers)
