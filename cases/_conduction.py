"""Transient heat conduction in a plate heated at one edge (paper sec. 3.5, eq. 10, Fig. 9).

Shared by ``conduction-2d`` (one material, copper) and ``conduction-bimaterial`` (copper,
then steel from x = interface).  The problem is

    rho cp T_t = d/dx (k dT/dx),   T(0, t) = T_left,   insulated at x = length, top and bottom,
    T(x, 0) = T_init,

so T depends on x only.  SPH advances the enthalpy per mass H by the Cleary & Monaghan (1999)
sum of eq. (10) (``sph.terms.conduction``), T = H / cp, with forward Euler under the diffusive
limit dt = 0.1 h^2 / alpha_max (``sph.integrate``); particles never move.  The reference is
FiPy (:func:`reference.fipy_conduction.solve_conduction`, harmonic face conductivities, the
stand-in for the paper's COMSOL), itself checked against the series
:func:`reference.analytic.slab_conduction` (tests/test_reference.py).

Scene (2D, particles on the lattice (i + 1/2) dx):

* conducting particles (kind FLUID) fill [0, length] x [0, n_rows dx];
* top and bottom edges: the y axis is periodic.  For a field independent of y this is the
  same as mirror images at both edges (zero normal flux, full kernel support); a free edge
  (no particles beyond) would truncate the kernel, so that the sum of eq. (10) under-reads
  the Laplacian in the outer rows and bends the isotherms.  n_rows is the least that a
  periodic axis allows (three kernel supports);
* held edge x = 0: ceil(2h/dx) layers of WALL particles at T = T_left, which the integrator
  never changes.  With ``held_wall = "image"`` (default) eq. (10) sees each of them at the odd
  image temperature 2 T_left - T_m of the conducting particle mirrored in x = 0 (method of
  images, the thermal analogue of the no-slip ghost velocity of Adami et al. 2012), so the
  held surface is exactly x = 0 and the sum stays second order there.  ``"fixed"`` lets it
  see their own T_left: the layer then acts as a contact resistance that shifts the held
  surface about 0.37 h into the wall, a first-order error (measured 4.5 K at dx = length/50,
  2.2 K at length/100, against 0.043 K and 0.010 K with images);
* insulated end x = length: ``insulated_end = "mirror"`` (default) adds wall layers at the
  even image temperature T_m (zero gradient: the pairs across x = length cancel exactly, so
  no heat crosses it); ``"free"`` puts no particles there (truncated kernel).

The lattice under-reads the Laplacian by a constant fraction (0.08 % for Wendland C2 at
h/dx = 2, 2.6 % at 1.3), which acts as a wrong diffusivity.  ``renormalise`` (default) divides
eq. (10) by its own discrete second moment: with k = 1 and T = x^2 (Laplacian 2) the sum gives
(2/rho_i) M_i, and every conductivity is multiplied by c = 1/M at the interior (the same for
every particle here, since the images fill every kernel support; pairs stay symmetric, so
energy is still conserved).

Time: forward Euler on the diffusive limit.  Its error (too much decay) has the opposite sign
to the spatial one (too little), so at the default dt the two partly cancel: at dx = length/100
the error is 0.010 K at dt = 0.1 h^2/alpha and 0.024 K at a quarter of it (0.043 K and 0.099 K at
length/50); both fall at second order, since dt ~ h^2.  A higher-order explicit scheme would not
be more accurate here, so none is offered.

Energy balance: the plate's enthalpy sum_i m_i H_i may change only by the heat that entered
through the held edge.  That heat is evaluated independently, by a second Simulation holding
the held walls and the conducting particles within one support of them: in its pair sum the
conducting-conducting pairs cancel by the antisymmetry of eq. (10), leaving exactly the
conducting-wall pairs; it is integrated in time as forward Euler advances H.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass
from functools import lru_cache
from typing import ClassVar

import numpy as np
import pandas as pd

from reference.fipy_conduction import COPPER_PLATE, conduction_reference
from sph.boundary import wall_layers
from sph.case import CaseResult, config_params
from sph.config import ConfigError, StepConfig, check_memory, or_default, param
from sph.kernels import SUPPORT
from sph.particles import FLUID, WALL, Particles, lattice
from sph.simulation import Physics, Simulation, SimulationDiverged

from ._common import run_simulation

EQUATIONS = "(10)"
MIN_COLUMNS = 8            # fewer and the held and insulated images overlap
DIVERGENCE_MARGIN = 0.5    # a temperature this fraction of |T_left - T_init| outside their range is a blow-up
N_PLOT_TIMES = 5           # profiles drawn by plot_conduction
REF_GRID_PER_CELL = 8      # reference samples per FiPy cell: its faces and centres are among them


@dataclass(frozen=True)
class ConductionConfig(StepConfig):
    """Single-material plate (copper defaults: k, rho, cp at room temperature)."""

    DEFAULT_COLUMNS: ClassVar[int] = 100       # particles across the length when dx = 0
    T_END_FRACTION: ClassVar[float] = 0.5      # default t_end, fraction of length^2 / alpha_min
    N_OUTPUTS: ClassVar[int] = 20              # default output_every = t_end / N_OUTPUTS

    length: float = param(COPPER_PLATE["length"], positive=True, help="plate length from the held edge [m]")
    T_left: float = param(368.0, positive=True, help="held temperature at x = 0 [K] (paper Fig. 9)")
    T_init: float = param(283.0, positive=True, help="initial temperature [K] (paper Fig. 9)")
    k: float = param(401.0, positive=True, help="thermal conductivity [W/(m K)] (copper)")
    rho: float = param(8960.0, positive=True, help="density [kg/m^3] (copper)")
    cp: float = param(385.0, positive=True, help="specific heat [J/(kg K)] (copper)")
    dx: float = param(0.0, nonnegative=True, help="particle spacing [m]; 0 = length/100")
    t_end: float = param(0.0, nonnegative=True, help="end time [s]; 0 = 0.5 length^2/alpha")
    held_wall: str = param("image", choices=("image", "fixed"),
                           help="what eq. (10) sees in the held wall: the odd image 2 T_left - T_mirror, "
                                "or the walls' fixed T")
    insulated_end: str = param("mirror", choices=("mirror", "free"),
                               help="insulated end x = length: mirror image layers, "
                                    "or no particles (truncated kernel)")
    renormalise: bool = param(True, help="divide eq. (10) by its discrete second moment "
                                         "(removes the lattice error)")
    ref_cells: int = param(400, min=50, help="finite-volume cells of the FiPy reference's first level "
                                             "(it refines until accurate at the output times)")

    # ------------------------------------------------------------ materials
    def material(self, x):
        """(k, rho, cp) arrays at positions x [m] from the held edge."""
        x = np.asarray(x, dtype=float)
        return (np.full(x.shape, self.k), np.full(x.shape, self.rho), np.full(x.shape, self.cp))

    def material_index(self, x) -> np.ndarray:
        """1 for the first material, 2 for the second, at positions x [m]."""
        return np.ones(np.shape(x), dtype=np.int64)

    def diffusivities(self) -> tuple[float, ...]:
        return (self.k / (self.rho * self.cp),)

    def reference_materials(self) -> dict:
        """Keyword arguments of solve_conduction beyond the first material."""
        return {}

    def derived_params(self) -> dict:
        """Values resolved from zero defaults, recorded in metrics.json params."""
        return {"dx": self.spacing, "t_end": self.end_time, "output_every": self.output_interval, "h": self.h,
                "n_rows": self.n_rows, "plate_width": self.n_rows * self.spacing}

    # ------------------------------------------------------------ derived sizes and times
    @property
    def spacing(self) -> float:
        """The particle spacing actually used [m]."""
        return or_default(self.dx, self.length / self.DEFAULT_COLUMNS)

    @property
    def h(self) -> float:
        return self.h_factor * self.spacing

    @property
    def n_columns(self) -> int:
        return int(round(self.length / self.spacing))

    @property
    def n_layers(self) -> int:
        return wall_layers(self.h, self.spacing)

    @property
    def n_rows(self) -> int:
        # a periodic axis must hold three cells of the neighbour cut-off (static scene: no skin)
        return int(math.ceil(3.0 * SUPPORT * self.h_factor * (1 + 1e-9)))

    @property
    def diffusion_time(self) -> float:
        """length^2 / alpha_min [s], the time scale of the slower material."""
        return self.length**2 / min(self.diffusivities())

    @property
    def end_time(self) -> float:
        return or_default(self.t_end, self.T_END_FRACTION * self.diffusion_time)

    @property
    def output_interval(self) -> float:
        return or_default(self.output_every, self.end_time / self.N_OUTPUTS)

    def output_times(self) -> np.ndarray:
        """The times Simulation.run calls back at (after t = 0): multiples of the interval, and t_end."""
        k = np.arange(1, int(self.end_time / self.output_interval + 1e-9) + 1) * self.output_interval
        return np.append(k[k < self.end_time * (1 - 1e-12)], self.end_time)

    def check(self):
        n = self.length / self.spacing
        if abs(n - round(n)) > 1e-6 * n:
            raise ConfigError(f"parameter 'dx' ({self.spacing:g} m) must divide length ({self.length:g} m) "
                              f"into whole columns (length/dx = {n:.6g})")
        n_min = max(MIN_COLUMNS, 2 * self.n_layers)
        if round(n) < n_min:
            raise ConfigError(f"parameter 'dx' ({self.spacing:g} m) must leave at least {n_min} particle "
                              f"columns across length ({self.length:g} m); it leaves {n:.3g}")
        check_memory(self.n_rows * (n + 2 * self.n_layers), 2)

    @classmethod
    def quick(cls):
        return cls(dx=cls().length / 50)


@dataclass
class Scene:
    particles: Particles
    n_fluid: int                  # conducting particles come first, column by column
    held: np.ndarray              # mask of the held-wall particles (x < 0)
    images: "ThermalImages | None"
    lo: tuple
    hi: tuple


class ThermalImages:
    """The temperatures eq. (10) sees: every particle's own T, except image particles, which
    take ``offset + sign * T[source]`` (the method of images, Carslaw & Jaeger 1959):

        held face (Dirichlet):   T~ = 2 T_left - T_m   (odd: the mean of T~ and T_m is T_left on the face)
        insulated face:          T~ = T_m              (even: zero normal gradient)

    The image particles' own T is never touched; the result lives in a buffer of its own.
    """

    def __init__(self, n: int, index, source, offset, sign):
        self.index = np.asarray(index, dtype=np.int64)
        self.source = np.asarray(source, dtype=np.int64)
        self.offset = np.asarray(offset, dtype=float)
        self.sign = np.asarray(sign, dtype=float)
        self._seen = np.empty(n)

    def __call__(self, pa: Particles) -> np.ndarray:
        seen = self._seen
        seen[:] = pa.T
        seen[self.index] = self.offset + self.sign * pa.T[self.source]
        return seen


def build(cfg: ConductionConfig) -> Scene:
    """Conducting particles, held-wall layers (x < 0) and, for a mirrored end, image layers (x > length)."""
    dx, n, rows, nl = cfg.spacing, cfg.n_columns, cfg.n_rows, cfg.n_layers
    length = n * dx
    width = rows * dx
    blocks = [lattice((0.0, 0.0), (length, width), dx), lattice((-nl * dx, 0.0), (0.0, width), dx)]
    if cfg.insulated_end == "mirror":
        blocks.append(lattice((length, 0.0), (length + nl * dx, width), dx))
    x = np.concatenate(blocks)
    n_fluid = blocks[0].shape[0]
    col = np.rint(x[:, 0] / dx - 0.5).astype(np.int64)
    row = np.rint(x[:, 1] / dx - 0.5).astype(np.int64)
    held = col < 0
    end = col >= n
    # Each wall particle mirrors the conducting particle at the same row reflected in its face;
    # lattice() orders the conducting block column by column, so that one is col * rows + row.
    src_col = np.where(held, -col - 1, np.where(end, 2 * n - 1 - col, col))
    source = src_col * rows + row
    kind = np.where(held | end, WALL, FLUID).astype(np.int8)
    # An image carries the material of the particle it mirrors; fixed-T walls that of the first one.
    x_mat = (src_col + 0.5) * dx
    if cfg.held_wall == "fixed":
        x_mat = np.where(held, 0.5 * dx, x_mat)
    k, rho, cp = cfg.material(x_mat)
    T = np.where(held, cfg.T_left, cfg.T_init)
    pa = Particles(x=x, v=np.zeros_like(x), m=rho * dx * dx, rho=rho, kind=kind, T=T, H=cp * T, k=k, cp=cp)
    odd = held if cfg.held_wall == "image" else np.zeros_like(held)
    image = odd | end
    images = None
    if np.any(image):
        idx = np.nonzero(image)[0]
        images = ThermalImages(pa.n, idx, source[idx], np.where(odd[idx], 2.0 * cfg.T_left, 0.0),
                               np.where(odd[idx], -1.0, 1.0))
    margin = (nl + 1) * dx
    return Scene(pa, n_fluid, held, images, (-margin, 0.0), (length + margin, width))


def physics(cfg: ConductionConfig) -> Physics:
    """Conduction only: no pressure, no density update, no motion (the scene names nothing else)."""
    return Physics(h=cfg.h, kernel=cfg.kernel, rho0=cfg.rho, density="fixed", pressure=False, move=False,
                   conduction=True)


def laplacian_factor(scene: Scene, ph: Physics) -> tuple[float, float, float]:
    """(c, c_min, c_max): exact over discrete second moment of eq. (10) on this particle set.

    With k = 1 and T = (x - x0)^2, whose Laplacian is 2, eq. (10) gives dH_i = (2/rho_i) M_i
    with M_i = 1 for an exact sum; c_i = 1/M_i.  c is the median over the conducting
    particles (their interior value; all equal when the images fill every support).
    """
    pa = scene.particles
    x0 = 0.5 * (scene.lo[0] + scene.hi[0])
    probe = Particles(x=pa.x, v=pa.v, m=pa.m, rho=pa.rho, kind=pa.kind, T=(pa.x[:, 0] - x0) ** 2,
                      k=1.0, cp=1.0)
    sim = Simulation(probe, ph, scene.lo, scene.hi, periodic=(False, True), backend="cpu")  # a probe
    sim.evaluate()
    f = slice(0, scene.n_fluid)
    c = (2.0 / probe.rho[f]) / sim.dH[f]
    return float(np.median(c)), float(c.min()), float(c.max())


class HeldEdgeLedger:
    """Heat that entered the plate through the held edge, per metre of depth [J/m].

    Q = sum_{i conducting} m_i sum_{w held} (eq. 10 pair i-w), evaluated by a second Simulation
    on the held walls plus the conducting particles within one kernel support of them, where the
    conducting-conducting pairs cancel (antisymmetric) and only the pairs with the walls remain.
    Forward Euler advances H^{n+1} = H^n + dt_n dH^n, so heat += dt_n Q^n: a force hook, called
    at each evaluation, adds the previous Q times the time since the previous evaluation.
    """

    reads, writes = ("T",), ()  # what a backend copies for it: T to the host, nothing back

    def __init__(self, cfg: ConductionConfig, scene: Scene, ph: Physics):
        pa = scene.particles
        near = np.zeros(pa.n, dtype=bool)
        # every particle within a support of the walls, and every held image's mirror source
        reach = max(SUPPORT * cfg.h, cfg.n_layers * cfg.spacing) * (1 + 1e-9)
        near[: scene.n_fluid] = pa.x[: scene.n_fluid, 0] < reach
        keep = np.nonzero(near | scene.held)[0]
        self._fluid_main = np.nonzero(near)[0]
        sub = Particles(x=pa.x[keep], v=pa.v[keep], m=pa.m[keep], rho=pa.rho[keep], kind=pa.kind[keep],
                        T=pa.T[keep], H=pa.H[keep], k=pa.k[keep], cp=pa.cp[keep])
        self._fluid_sub = np.searchsorted(keep, self._fluid_main)
        images = None
        im = scene.images
        if im is not None:
            sel = scene.held[im.index]  # held images only; the insulated ones are not in the subset
            images = ThermalImages(sub.n, np.searchsorted(keep, im.index[sel]),
                                   np.searchsorted(keep, im.source[sel]), im.offset[sel], im.sign[sel])
        self.sim = Simulation(sub, ph, scene.lo, scene.hi, periodic=(False, True), wall_temperature=images,
                              backend="cpu")  # a small host-side ledger, whatever the main backend
        self.heat = 0.0
        self._q = 0.0
        self._t = 0.0

    def flow(self, pa: Particles) -> float:
        """Heat flow through the held edge at the current temperatures [W/m] (> 0: into the plate)."""
        sub = self.sim
        sub.pa.T[self._fluid_sub] = pa.T[self._fluid_main]
        sub.evaluate()
        f = self._fluid_sub
        return float(np.dot(sub.pa.m[f], sub.dH[f]))

    def __call__(self, sim: Simulation) -> None:
        self.heat += self._q * (sim.t - self._t)
        self._q, self._t = self.flow(sim.pa), sim.t


class TemperatureGuard:
    """Divergence check for heat: the exact T stays between T_left and T_init (maximum principle),
    so a conducting particle beyond that range by DIVERGENCE_MARGIN of the span is a blow-up
    (e.g. a fixed dt above the diffusive limit).  Records the largest overshoot."""

    reads, writes = ("T",), ()  # what a backend copies for it: T to the host, nothing back

    def __init__(self, cfg: ConductionConfig, n_fluid: int):
        self.lo, self.hi = min(cfg.T_left, cfg.T_init), max(cfg.T_left, cfg.T_init)
        span = max(abs(cfg.T_left - cfg.T_init), 1.0)
        self.bound = (self.lo - DIVERGENCE_MARGIN * span, self.hi + DIVERGENCE_MARGIN * span)
        self.n_fluid = n_fluid
        self.overshoot = 0.0

    def __call__(self, sim: Simulation) -> None:
        T = sim.pa.T[: self.n_fluid]
        t_min, t_max = float(T.min()), float(T.max())
        if not (t_min >= self.bound[0] and t_max <= self.bound[1]):
            bad = t_min if not t_min >= self.bound[0] else t_max
            # Simulation.step evaluates before it counts the step: after t = 0 this is step_no + 1
            step = sim.step_no + (1 if sim.t > 0 else 0)
            raise SimulationDiverged(step, sim.t, f"temperature {bad:.6g} K outside "
                                     f"[{self.bound[0]:.6g}, {self.bound[1]:.6g}] K (maximum principle)")
        self.overshoot = max(self.overshoot, t_max - self.hi, self.lo - t_min)


@lru_cache(maxsize=16)
def _reference_on_grid(T_left, T_init, length, k, rho, cp, materials, times, n_cells):
    """FiPy solution, refined until accurate at the output times, sampled on a fine grid (held
    x = 0 to length, plus the interface), cached: it depends on the physics and the output times
    only, so every spacing and variant of a sweep shares one solve.  Returns (x, T, error
    estimate [K], refinement level).  The grid is REF_GRID_PER_CELL samples per first-level cell,
    so the finer levels' nodes are among them too."""
    extra = dict(materials)
    x = np.linspace(0.0, length, REF_GRID_PER_CELL * n_cells + 1)
    if "interface" in extra:
        x = np.unique(np.append(x, extra["interface"]))
    ref = conduction_reference(x, np.array(times), T_left, T_init, length, k, rho, cp, n_cells=n_cells,
                               **extra)
    return x, ref.values, ref.error_estimate, ref.level


def reference(cfg: ConductionConfig, x, times, info: dict | None = None) -> tuple[np.ndarray, np.ndarray]:
    """(T_ref at positions x and times, shape (n_t, n_x); heat taken up per cross-section
    rho cp int (T_ref - T_init) dx [J/m^2], trapezoidal on each material's part of the grid).
    ``info``, when given, receives the reference's own error estimate and refinement level."""
    times = np.asarray(times, dtype=float)
    mats = cfg.reference_materials()
    xg, Tg, estimate, level = _reference_on_grid(cfg.T_left, cfg.T_init, cfg.length, cfg.k, cfg.rho, cfg.cp,
                                tuple(sorted(mats.items())), tuple(times.tolist()), cfg.ref_cells)
    if info is not None:
        info.update(ref_error_estimate_K=estimate, ref_level=level)
    T = np.array([np.interp(x, xg, row) for row in Tg]).reshape(times.size, np.size(x))
    T[times == 0] = cfg.T_init  # the initial field; x = 0 itself is never a particle position
    edges = [0.0] + ([mats["interface"]] if "interface" in mats else []) + [cfg.length]
    heat = np.zeros(times.size)
    for a, b in zip(edges[:-1], edges[1:]):
        seg = (xg >= a) & (xg <= b)
        _, rho, cp = cfg.material(np.full(1, 0.5 * (a + b)))
        heat += rho[0] * cp[0] * np.trapezoid(Tg[:, seg] - cfg.T_init, xg[seg], axis=1)
    heat[times == 0] = 0.0
    return T, heat


def make_simulation(cfg: ConductionConfig):
    """(sim, scene, heat ledger, temperature guard, lattice factor (c, min, max)): the plate with
    its held-edge ledger and temperature guard as force hooks and the thermal images of the walls."""
    scene = build(cfg)
    pa = scene.particles
    ph = physics(cfg)
    factor = laplacian_factor(scene, ph)
    scale = factor[0] if cfg.renormalise else 1.0
    pa.k *= scale  # renormalised eq. (10): every pair coefficient carries the (uniform) lattice factor
    ledger = HeldEdgeLedger(cfg, scene, ph)
    guard = TemperatureGuard(cfg, scene.n_fluid)
    sim = Simulation(pa, ph, scene.lo, scene.hi, periodic=(False, True), force_hooks=(ledger, guard),
                     cfl=cfg.cfl, dt=cfg.dt, alpha_thermal=scale * max(cfg.diffusivities()),
                     wall_temperature=scene.images)
    return sim, scene, ledger, guard, factor


def run_conduction(cfg: ConductionConfig, name: str, out_dir=None, vtk: bool = False, progress: bool = True,
                   series_fn=None) -> CaseResult:
    """One SPH run against FiPy (and, when given, the closed form ``series_fn(x, t)``)."""
    t0 = time.perf_counter()
    sim, scene, ledger, guard, (c, c_min, c_max) = make_simulation(cfg)
    pa = sim.pa
    scale = c if cfg.renormalise else 1.0
    nf, n, rows = scene.n_fluid, cfg.n_columns, cfg.n_rows
    walls = pa.kind == WALL
    T_walls0 = pa.T[walls].copy()
    E0 = float(np.dot(pa.m[:nf], pa.H[:nf]))
    def record(s):  # one row, collected (and checkpointed) by run_simulation as out.rows
        T = s.pa.T[:nf].reshape(n, rows)   # lattice order: column by column
        return {"t": s.t, "T": T.mean(axis=1), "spread": float(np.max(T.max(axis=1) - T.min(axis=1))),
                "dE": float(np.dot(s.pa.m[:nf], s.pa.H[:nf])) - E0, "heat": ledger.heat,
                "wall_change": float(np.max(np.abs(s.pa.T[walls] - T_walls0)))}

    def temperature_seen(s):  # the image temperatures eq. (10) used, for ParaView
        return {"temperature_seen": scene.images(s.pa).copy()}

    out = run_simulation(sim, cfg.end_time, cfg.output_interval, record, out_dir, vtk, progress, desc=name,
                         vtk_extra=temperature_seen if scene.images is not None else None)
    rec = {k: [r[k] for r in out.rows] for k in ("t", "T", "spread", "dE", "heat", "wall_change")}

    dx = cfg.spacing
    x = (np.arange(n) + 0.5) * dx
    t = np.array(rec["t"])
    T_sph = np.array(rec["T"]).reshape(len(t), n)
    width = rows * dx
    metrics = {"n_columns": n, "n_rows": rows,
               "laplacian_factor": c, "laplacian_factor_spread": c_max - c_min,
               "dt_diffusive_limit": 0.1 * cfg.h**2 / (scale * max(cfg.diffusivities())),
               "dt_max": out.stats.dt_max, "diffusion_time_s": cfg.diffusion_time,
               "n_outputs": int(np.sum(t > 0)),
               "wall_T_max_change_K": float(max(rec["wall_change"] or [0.0])),
               "row_spread_max_K": float(max(rec["spread"] or [0.0])),
               "max_overshoot_K": guard.overshoot}
    series = {}
    if t.size:
        T_ref, heat_ref = reference(cfg, x, t, metrics)
        prof = pd.DataFrame({"t": np.repeat(t, n), "x": np.tile(x, t.size), "T_sph": T_sph.ravel(),
                             "T_ref": T_ref.ravel()})
        if series_fn is not None:
            prof["T_series"] = series_fn(prof.x.to_numpy(), prof.t.to_numpy())
        prof["material"] = np.tile(cfg.material_index(x), t.size)
        series["profiles.csv"] = prof
        later = t > 0
        # the plate's capacity to take heat, rho cp |T_left - T_init| over its area: the energy scale
        capacity = float(np.dot(pa.m[:nf], pa.cp[:nf])) * max(abs(cfg.T_left - cfg.T_init), 1.0)
        balance = np.abs(np.array(rec["dE"]) - np.array(rec["heat"])) / capacity
        metrics["energy_balance_rel_error"] = float(balance.max())
        metrics["heat_in_J_per_m2"] = rec["heat"][-1] / width
        if np.any(later):
            e = T_sph[later] - T_ref[later]
            heat_ref = heat_ref[later]
            heat_sph = np.array(rec["heat"])[later] / width
            metrics.update(max_abs_error_K=float(np.max(np.abs(e))),
                           l2_error_K=float(np.sqrt(np.mean(e * e))),
                           heat_in_rel_error=float(np.max(np.abs(heat_sph - heat_ref) / np.abs(heat_ref))),
                           t_first_output_s=float(t[later][0]))
            per_t = {"t": t[later], "max_abs_error_K": np.max(np.abs(e), axis=1),
                     "l2_error_K": np.sqrt(np.mean(e * e, axis=1)), "heat_in_J_per_m2": heat_sph,
                     "heat_ref_J_per_m2": heat_ref}
            if series_fn is not None:
                es = T_sph[later] - prof["T_series"].to_numpy().reshape(t.size, n)[later]
                metrics.update(max_abs_error_series_K=float(np.max(np.abs(es))),
                               l2_error_series_K=float(np.sqrt(np.mean(es * es))),
                               ref_vs_series_max_K=float(np.max(np.abs(prof.T_ref - prof.T_series))))
                per_t["max_abs_error_series_K"] = np.max(np.abs(es), axis=1)
            series["errors.csv"] = pd.DataFrame(per_t)
    params = config_params(cfg, laplacian_scale=scale, **cfg.derived_params())
    res = CaseResult(name, out.status, params, pa.n, out.n_steps, time.perf_counter() - t0, metrics, series,
                     out.reason)
    if out_dir is not None:
        res.write(out_dir)
    return res


#: The variants every conduction sweep compares: the defaults, and fixed-T held-wall particles.
BASE_VARIANTS = {"eq. (10), images, renormalised": {}, "fixed-T wall particles": {"held_wall": "fixed"}}


def conduction_sweep(cfg_cls, columns, quick_columns, order, more_variants=None) -> dict:
    """Accuracy against cost: spacings length/columns, :data:`BASE_VARIANTS` and ``more_variants``."""
    length = cfg_cls().length
    return dict(metric="max_abs_error_K", dx=tuple(length / n for n in columns),
                quick_dx=tuple(length / n for n in quick_columns),
                variants={**BASE_VARIANTS, **(more_variants or {})}, order=order)


def plot_conduction(result: CaseResult, title: str):
    """T(x) at a few output times (FiPy lines, SPH markers), T_sph - T_ref along x, and the errors in time."""
    import matplotlib.pyplot as plt

    fig, (ax, ax2, ax3) = plt.subplots(1, 3, figsize=(13, 3.8))
    prof = result.series.get("profiles.csv")
    if prof is not None:
        times = np.unique(prof.t)
        later = times[times > 0]
        n_pick = min(N_PLOT_TIMES, later.size)
        pick = later[np.unique(np.linspace(0, later.size - 1, n_pick).round().astype(int))] if n_pick \
            else later
        length = result.params["length"]
        for kk, tt in enumerate(np.r_[times[:1], pick]):
            g = prof[prof.t == tt]
            col = f"C{kk}"
            ax.plot(g.x / length, g.T_ref, "-", color=col, lw=1.5, label=f"FiPy, t = {tt:.3g} s")
            step = max(1, len(g) // 25)
            ax.plot(g.x.iloc[::step] / length, g.T_sph.iloc[::step], "o", color=col, ms=3, mfc="none",
                    label="SPH" if kk == 0 else None)
            if tt > 0:
                ax2.plot(g.x / length, g.T_sph - g.T_ref, "-", color=col, lw=1, label=f"t = {tt:.3g} s")
        if "interface" in result.params:
            for a in (ax, ax2):
                a.axvline(result.params["interface"] / length, color="0.6", ls=":", lw=1)
        ax.set_xlabel("x / length (from the held edge)")
        ax.set_ylabel("T [K]")
        ax.legend(fontsize=7)
        ax2.set_xlabel("x / length")
        ax2.set_ylabel("T_sph - T_ref [K]")
        ax2.axhline(0, color="k", lw=0.5)
        ax2.legend(fontsize=7)
    ax.set_title(title)
    m = result.metrics
    ax2.set_title(f"max |error| {m.get('max_abs_error_K', float('nan')):.3g} K, "
                  f"dx = length/{m.get('n_columns', '?')}")
    err = result.series.get("errors.csv")
    if err is not None:
        ax3.semilogy(err.t, err.max_abs_error_K, "o-", ms=3, label="max |T_sph - T_FiPy|")
        ax3.semilogy(err.t, err.l2_error_K, "s--", ms=3, mfc="none", label="L2 vs FiPy")
        if "max_abs_error_series_K" in err:
            ax3.semilogy(err.t, err.max_abs_error_series_K, "x:", ms=4, label="max |T_sph - T_series|")
        ax3.set_xlabel("t [s]")
        ax3.set_ylabel("error [K]")
        ax3.legend(fontsize=7)
    fig.tight_layout()
    return fig
