"""Shared by ``dam-break-2d`` and ``dam-break-3d``: the configuration, the scene (a column
a wide and ``height`` high against the left wall of a dry tank), the measured front and
residual height, and the comparison with the experiments of Koshizuka & Oka (1996) and
Martin & Moyce (1952) (``reference/experiments.py``).

Axes: x along the tank (the left wall's fluid-facing surface at x = 0, the far wall's at
x = tank_length), the vertical is y in 2D and z in 3D (the floor's surface at 0); in 3D the
tank spans 0 <= y <= tank_width.  Walls are Adami dummy particles continuing the fluid
lattice (``sph.boundary.box_walls``, open at the top).

Measurements, every output time:

* ``x_front``: the largest x reached by the connected bulk of the water, plus half a spacing
  (a particle stands for the lattice cell around it, so at t = 0 the front reads exactly a).
  The bulk is the largest cluster of fluid particles linked when closer than ``LINK`` spacings
  (friends-of-friends); a droplet thrown ahead of the surge does not move the front.  The raw
  maximum over all fluid particles is written beside it (``x_front_max``).  In 3D only the
  particles of the mid plane band |y - W/2| < dx count.
* ``h_left``: the top of the bulk within two spacings of the left wall (plus half a spacing).
* penetration: how far any fluid particle centre lies beyond a wall surface (floor, left,
  far and, in 3D, side walls); the walls' fluid-facing surfaces bound the initial lattice
  cells, so 0 means no particle ever crossed one.

Nondimensional forms of the experiments: front Z = x_front / a at T = t sqrt(2 g / a);
height H = h_left / (2 a) at tau = t sqrt(g / a).
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np
import pandas as pd

from reference.experiments import koshizuka_oka_front, martin_moyce_front, martin_moyce_height
from sph.boundary import box_normals, box_walls, wall_layers
from sph.case import CaseResult, config_params
from sph.config import ConfigError, StepConfig, check_memory, param
from sph.diagnostics import pressure_noise
from sph.particles import FLUID, WALL, Particles, lattice
from sph.simulation import Physics, Simulation
from sph.terms.eos import density_from_pressure

from ._common import run_simulation

LINK = 1.5                # friends-of-friends linking length, in spacings
T_COMPARE = 2.5           # front compared with the experiments over T <= 2.5 (issue 6)
T_END_DEFAULT = 3.0       # default run length in T = t sqrt(2 g / a)
DT_OUT_DEFAULT = 0.05     # default output interval in T
WALL_HEIGHT = 1.5         # tank walls rise to 1.5 x the column height


@dataclass(frozen=True)
class DamBreakConfig(StepConfig):
    """Parameters of both dam breaks; 0 in ``dx``, ``tank_length``, ``t_end``, ``output_every``
    means the scale-free default (a / n_across, 5 a, T = 3, every 0.05 in T), so the scene is
    the same for any a; 0 in ``cfl`` means the integrator's own factor (``CFL_AUTO``).
    :meth:`resolved` gives the values actually used."""

    dim: ClassVar[int] = 2
    #: the time-step factor cfl = 0 stands for, per integrator (benchmarks/stable_step.py measures
    #: the largest stable one); the base keeps 0.25, the 2D case uses its measured margins
    CFL_AUTO: ClassVar[dict] = {"kdk": 0.25, "pec": 0.25}
    #: wall_layers = 0 stands for what the kernel reaches from fluid at dx/2 off a wall surface
    #: (depth 2h - dx/2: ceil(2h/dx) - 1 layers, TRIM_WALLS) or the layers that fill a whole support
    #: (ceil(2h/dx), fluid at the surface itself); the base keeps the full support
    TRIM_WALLS: ClassVar[bool] = False

    a: float = param(0.146, positive=True, help="column width [m] (Koshizuka & Oka 1996: 0.146 m)")
    height: float = param(0.0, nonnegative=True, help="column height [m] (0 = 2 a)")
    tank_length: float = param(0.0, nonnegative=True, help="tank length from the left wall [m] (0 = 5 a)")
    g: float = param(9.81, positive=True, help="gravity [m/s^2]")
    rho0: float = param(1000.0, positive=True, help="reference density [kg/m^3]")
    c_factor: float = param(20.0, min=5.0, max=100.0,
                            help="c0 = c_factor sqrt(g height) (about 13x the largest flow speed at 20)")
    alpha: float = param(0.01, nonnegative=True, max=1.0,
                         help="Monaghan artificial viscosity (its viscosity ~ alpha h c0 / 8 grows with c0)")
    delta: float = param(0.1, nonnegative=True, max=1.0, help="delta-SPH coefficient (Fourtakas et al. 2019)")
    n_across: int = param(50, min=4, max=2000, help="particles across a when dx = 0")
    dx: float = param(0.0, nonnegative=True, help="particle spacing [m] (0 = a / n_across)")
    wall_no_tension: bool = param(True,
                                  help="fluid-wall pressure pairs never attract (sph/terms/wall_contact.py)")
    h_factor: float = param(1.5, min=1.2, max=2.0, help="smoothing length over spacing h/dx")
    cfl: float = param(0.0, nonnegative=True, max=1.5,
                       help="time-step factor (acoustic CFL and force limit); 0 = the integrator's own "
                            "(CFL_AUTO: a margin below its measured largest stable step)")
    integrator: str = param("kdk", choices=("kdk", "pec"),
                            help="kdk: staggered kick-drift-kick, 2 neighbour passes a step; pec: "
                                 "predict-evaluate-correct (PySPH's WCSPH step), 1 pass")
    wall_layers: int = param(0, min=0, max=10,
                             help="wall particle layers (0 = the case's own: what the kernel reaches, TRIM_WALLS)")
    t_end: float = param(0.0, nonnegative=True, help="end time [s] (0 = until T = t sqrt(2g/a) = 3)")
    output_every: float = param(0.0, nonnegative=True, help="output interval [s] (0 = every 0.05 in T)")

    def resolved(self):
        """The same configuration with every 0-means-default field replaced by its value."""
        a = self.a
        t_scale = math.sqrt(a / (2.0 * self.g))          # t = T t_scale
        return dataclasses.replace(
            self,
            height=self.height or 2.0 * a,
            tank_length=self.tank_length or 5.0 * a,
            dx=self.dx or a / self.n_across,
            cfl=self.cfl or self.CFL_AUTO[self.integrator],
            wall_layers=self.wall_layers or max(1, wall_layers(self.h_factor * (self.dx or a / self.n_across),
                                                               self.dx or a / self.n_across) - self.TRIM_WALLS),
            t_end=self.t_end or T_END_DEFAULT * t_scale,
            output_every=self.output_every or DT_OUT_DEFAULT * t_scale)

    def tank_width_used(self) -> float:
        """Tank width across the flow [m] (0 in 2D)."""
        return 0.0

    def n_particles_estimate(self) -> float:
        r = self.resolved()
        nl = r.wall_layers + 1
        cells = (r.tank_length / r.dx + 2 * nl) * (WALL_HEIGHT * r.height / r.dx + nl)
        return cells * ((r.tank_width_used() / r.dx + 2 * nl) if self.dim == 3 else 1.0)

    def check(self):
        r = self.resolved()
        if r.a < 4 * r.dx or r.height < 4 * r.dx:
            raise ConfigError(f"parameter 'dx' ({r.dx:g} m) must be at most a quarter of a and height")
        if r.tank_length < 2.0 * r.a:
            raise ConfigError(f"parameter 'tank_length' ({r.tank_length:g} m) must be at least 2 a "
                              f"({2 * r.a:g} m): the surge needs room to run")
        for name in ("a", "height", "tank_length", "tank_width"):
            n = getattr(r, name, 0.0) / r.dx
            if n and abs(n - round(n)) > 1e-6 * n:
                raise ConfigError(f"parameter 'dx' ({r.dx:g} m) must fit a whole number of times in {name} "
                                  f"({getattr(r, name):g} m holds {n:.4g} spacings)")
        if r.output_every > r.t_end:
            raise ConfigError(f"parameter 'output_every' ({r.output_every:g} s) must not exceed "
                              f"t_end ({r.t_end:g} s)")
        check_memory(self.n_particles_estimate(), self.dim)

    @property
    def c0(self) -> float:
        return self.c_factor * math.sqrt(self.g * (self.height or 2.0 * self.a))


# ---------------------------------------------------------------------------- scene
def build(cfg: DamBreakConfig, dim: int, tank_width: float = 0.0) -> Particles:
    """Fluid column at hydrostatic rest (density from the inverse Tait law, m = rho dx^d so
    the particle volumes tile the column) and the tank's dummy walls."""
    dx, h = cfg.dx, cfg.h
    up = dim - 1                                   # index of the vertical axis
    if dim == 2:
        lo, hi = (0.0, 0.0), (cfg.a, cfg.height)
        tank = (cfg.tank_length, WALL_HEIGHT * cfg.height)
    else:
        lo, hi = (0.0, 0.0, 0.0), (cfg.a, tank_width, cfg.height)
        tank = (cfg.tank_length, tank_width, WALL_HEIGHT * cfg.height)
    fluid = lattice(lo, hi, dx)
    p = cfg.rho0 * cfg.g * (cfg.height - fluid[:, up])
    rho = density_from_pressure(p, cfg.rho0, cfg.c0, 7.0)
    walls = box_walls(np.zeros(dim), tank, dx, cfg.wall_layers, open_faces=("top",))
    fl = Particles(x=fluid, v=np.zeros_like(fluid), m=rho * dx**dim, rho=rho, kind=FLUID, p=p)
    wa = Particles(x=walls, v=np.zeros_like(walls), m=cfg.rho0 * dx**dim, rho=cfg.rho0, kind=WALL,
                   wn=box_normals(walls, np.zeros(dim), tank))
    return Particles.concat(fl, wa)


def largest_cluster(x: np.ndarray, link: float) -> np.ndarray:
    """Mask of the largest friends-of-friends cluster (points linked when closer than ``link``)."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components
    from scipy.spatial import cKDTree

    n = x.shape[0]
    if n == 0:
        return np.zeros(0, dtype=bool)
    pairs = cKDTree(x).query_pairs(link, output_type="ndarray")
    graph = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(n, n))
    _, labels = connected_components(graph, directed=False)
    return labels == np.argmax(np.bincount(labels))


def measure(x: np.ndarray, dx: float, dim: int, tank_width: float = 0.0) -> dict:
    """x_front, x_front_max and h_left of the fluid positions x (N, dim); see the module docstring."""
    up = dim - 1
    bulk = largest_cluster(x, LINK * dx)
    plane = np.ones(x.shape[0], dtype=bool) if dim == 2 else np.abs(x[:, 1] - 0.5 * tank_width) < dx
    front = x[bulk & plane, 0]
    near_wall = bulk & plane & (x[:, 0] < 2.0 * dx)
    return {"x_front": float(front.max()) + 0.5 * dx if front.size else math.nan,
            "x_front_max": float(x[plane, 0].max()) + 0.5 * dx,
            "h_left": float(x[near_wall, up].max()) + 0.5 * dx if near_wall.any() else 0.0}


def penetration(x: np.ndarray, dim: int, tank_length: float, tank_width: float = 0.0,
                wall_top: float = np.inf) -> float:
    """Largest distance of a fluid centre beyond a wall surface (0 when none crossed one)."""
    up = dim - 1
    below_top = x[:, up] < wall_top
    d = [-x[:, 0].min(), -x[:, up].min(), (x[below_top, 0] - tank_length).max(initial=-np.inf)]
    if dim == 3:
        d += [-x[:, 1].min(), (x[:, 1] - tank_width).max()]
    return max(0.0, *d)


# ---------------------------------------------------------------------------- comparison
def mean_rel_deviation(t_model, y_model, t_exp, y_exp) -> float:
    """Mean of |y_model(t_exp) - y_exp| / y_exp, y_model interpolated linearly in time."""
    if len(t_exp) == 0:
        return math.nan
    y = np.interp(t_exp, t_model, y_model)
    return float(np.mean(np.abs(y - y_exp) / y_exp))


def front_curve(front: pd.DataFrame, a: float, g: float) -> tuple[np.ndarray, np.ndarray]:
    """(T, Z) of a front table (t, x_front from the wall surface): T = t sqrt(2 g / a), Z = x_front / a."""
    return front.t.to_numpy(dtype=float) * math.sqrt(2.0 * g / a), front.x_front.to_numpy(dtype=float) / a


def compare_times(n_points: int = 50) -> np.ndarray:
    """n_points times T_k = k T_COMPARE / n_points, k = 1..n_points: where two fronts are compared."""
    return np.linspace(T_COMPARE / n_points, T_COMPARE, n_points)


def compare(front: pd.DataFrame, a: float, g: float, T_wall: float) -> dict:
    """Front and height deviations from the experiments over the measured time range.

    The experiments' t = 0 points (Z = 1, H = 1: the initial column) are left out: the run
    matches them by construction, and counting them would dilute the mean.  Front points are
    compared up to T = 2.5 and before the front reaches the far wall (T_wall); height points
    up to the end of the run.
    """
    T, Z = front_curve(front, a, g)
    tau = front.t.to_numpy() * math.sqrt(g / a)
    H = front.h_left.to_numpy() / (2.0 * a)
    T_max = min(T_COMPARE, T[-1], T_wall)
    out = {}
    for tag, exp in (("ko", koshizuka_oka_front()), ("mm", martin_moyce_front())):
        e = exp[(exp["T"] > 0) & (exp["T"] <= T_max + 1e-9)]
        out[f"front_rel_error_{tag}"] = mean_rel_deviation(T, Z, e["T"].to_numpy(), e["Z"].to_numpy())
        # signed mean: > 0 means the computed surge leads the measured one
        z = np.interp(e["T"].to_numpy(), T, Z)
        out[f"front_lead_{tag}"] = float(np.mean(z / e["Z"].to_numpy() - 1.0)) if len(e) else math.nan
        out[f"front_points_{tag}"] = int(len(e))
    e = martin_moyce_height()
    e = e[(e["tau"] > 0) & (e["tau"] <= tau[-1] + 1e-9)]
    out["height_rel_error_mm"] = mean_rel_deviation(tau, H, e["tau"].to_numpy(), e["H"].to_numpy())
    out["height_points_mm"] = int(len(e))
    for T_at in (1.0, 2.0, 2.5):
        z_at = float(np.interp(T_at, T, Z)) if T[-1] >= T_at else math.nan
        out[f"Z_front_T{T_at:g}".replace(".", "_")] = z_at
    return out


def front_spacing_differences(fronts, a: float, g: float, n_points: int = 50) -> list[float]:
    """Mean |Z_k(T) - Z_k+1(T)| over 0 < T <= 2.5 between successive runs (coarse to fine):
    the front converges when these shrink as the spacing does."""
    T = compare_times(n_points)
    z = [np.interp(T, *front_curve(f, a, g)) for f in fronts]
    return [float(np.mean(np.abs(z1 - z0))) for z0, z1 in zip(z[:-1], z[1:])]


# ---------------------------------------------------------------------------- run
def make_simulation(cfg: DamBreakConfig, dim: int) -> Simulation:
    """The dam-break Simulation (scene, physics, domain, hooks) for a resolved config; shared by
    the cases and ``sph bench`` so the benchmark steps exactly the scene that is validated."""
    tank_width = cfg.tank_width_used()
    pa = build(cfg, dim, tank_width)
    h = cfg.h
    v_scale = math.sqrt(2.0 * cfg.g * cfg.height)     # free-fall speed from the column top
    gravity = (0.0, -cfg.g) if dim == 2 else (0.0, 0.0, -cfg.g)
    ph = Physics(h=h, kernel=cfg.kernel, rho0=cfg.rho0, c0=cfg.c0, delta=cfg.delta, alpha=cfg.alpha,
                 gravity=gravity, v_limit=5.0 * v_scale, wall_no_tension=cfg.wall_no_tension)
    margin = (cfg.wall_layers + 2) * cfg.dx
    lo = [-margin] * dim
    hi = [cfg.tank_length + margin] + ([tank_width + margin] if dim == 3 else []) + [3.0 * cfg.height]
    return Simulation(pa, ph, lo, hi, cfl=cfg.cfl, dt=cfg.dt, integrator=cfg.integrator)


def estimate_particles(cfg: DamBreakConfig, dim: int) -> int:
    """Particle count (fluid and walls) of the scene, without building it."""
    nl = cfg.wall_layers
    n_a = round(cfg.a / cfg.dx)
    n_h = round(cfg.height / cfg.dx)
    n_l = round(cfg.tank_length / cfg.dx)
    n_top = round(WALL_HEIGHT * cfg.height / cfg.dx)
    if dim == 2:
        return n_a * n_h + (n_l + 2 * nl) * (n_top + nl) - n_l * n_top
    n_w = round(cfg.tank_width_used() / cfg.dx)
    return n_a * n_w * n_h + (n_l + 2 * nl) * (n_w + 2 * nl) * (n_top + nl) - n_l * n_w * n_top


def run_dam_break(cfg: DamBreakConfig, name: str, dim: int, out_dir=None, vtk: bool = False,
                  progress: bool = True) -> CaseResult:
    """Build, run and measure one dam break; ``cfg`` must already be resolved."""
    tank_width = cfg.tank_width_used()
    sim = make_simulation(cfg, dim)
    pa, h = sim.pa, cfg.h
    fluid = pa.kind == FLUID
    m0 = sim.fluid_mass()
    wall_top = WALL_HEIGHT * cfg.height

    def record(s):
        x = s.pa.x[fluid]
        row = {"t": s.t, **measure(x, cfg.dx, dim, tank_width),
               "penetration": penetration(x, dim, cfg.tank_length, tank_width, wall_top),
               "kinetic_energy": s.kinetic_energy(),
               "max_speed": float(np.linalg.norm(s.pa.v[fluid], axis=1).max()),
               "pressure_noise": pressure_noise(s, cfg.rho0 * cfg.g * cfg.height)}
        return row  # collected (and checkpointed) by run_simulation as out.rows

    out = run_simulation(sim, cfg.t_end, cfg.output_every, record, out_dir, vtk, progress, desc=name)
    columns = ["t", "x_front", "h_left", "x_front_max", "penetration", "kinetic_energy", "max_speed",
               "pressure_noise"]
    front = pd.DataFrame(out.rows, columns=columns)
    # the front reaches the far wall: later points measure the wall, not the surge
    hit = front.x_front.to_numpy() >= cfg.tank_length - cfg.dx
    T_wall = (float(front.t[hit].iloc[0]) * math.sqrt(2.0 * cfg.g / cfg.a)) if hit.any() else math.inf
    metrics = {"max_penetration": float(front.penetration.max()) if len(front) else math.nan,
               "max_penetration_over_dx": float(front.penetration.max()) / cfg.dx if len(front) else math.nan,
               "mass_drift": abs(sim.fluid_mass() - m0) / m0, "c0": cfg.c0,
               "pressure_noise": float(front.pressure_noise.mean()) if len(front) else math.nan,
               "mach_max": float(front.max_speed.max()) / cfg.c0 if len(front) else math.nan,
               "n_fluid": int(fluid.sum()), "T_end": cfg.t_end * math.sqrt(2.0 * cfg.g / cfg.a),
               "T_front_at_far_wall": T_wall if math.isfinite(T_wall) else -1.0}
    # which time-step limit set dt, as a share of the steps (issue 16: limits that bind for a reason)
    for limit in ("cfl", "force"):
        metrics[f"dt_limit_share_{limit}"] = out.stats.dt_limit_shares().get(limit, 0.0) if out.stats else math.nan
    # the experiments are for a column twice as high as wide (Martin & Moyce's n^2 = 2)
    # and a diverged run's partial record must not pass for a comparison
    if (out.status == "ok" and len(front) > 1 and np.all(np.isfinite(front.x_front))
            and abs(cfg.height / (2.0 * cfg.a) - 1.0) < 1e-9):
        metrics.update(compare(front, cfg.a, cfg.g, T_wall))
    derived = {"h": h, "c0": cfg.c0}
    res = CaseResult(name, out.status, config_params(cfg, **derived), pa.n, out.n_steps, out.wall_time_s,
                     metrics, {"front.csv": front}, out.reason,
                     extra={"a": cfg.a, "g": cfg.g, "dim": dim}, compile_s=out.compile_s)
    if out_dir is not None:
        res.write(out_dir)
    return res


def plot_front(result: CaseResult, label: str = "SPH"):
    """Front Z(T) against Koshizuka & Oka and Martin & Moyce; residual height H(tau) against
    Martin & Moyce."""
    import matplotlib.pyplot as plt

    df = result.series["front.csv"]
    a, g = result.params["a"], result.params["g"]
    T = df.t * math.sqrt(2 * g / a)
    tau = df.t * math.sqrt(g / a)
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(10, 4))
    ko, mm, mmh = koshizuka_oka_front(), martin_moyce_front(), martin_moyce_height()
    ax.plot(T, df.x_front / a, "-", color="C0", label=f"{label} (bulk front)")
    ax.plot(T, df.x_front_max / a, ":", color="C0", lw=1, label=f"{label} (furthest particle)")
    ax.plot(ko["T"], ko["Z"], "s", mfc="none", color="C3", label="Koshizuka & Oka 1996")
    ax.plot(mm["T"], mm["Z"], "o", mfc="none", color="k", label="Martin & Moyce 1952")
    ax.axvline(T_COMPARE, color="0.7", lw=0.8, ls="--")
    ax.set_xlabel("T = t sqrt(2g/a)")
    ax.set_ylabel("Z = x_front / a")
    m = result.metrics
    ax.set_title(f"front: {100 * m.get('front_rel_error_ko', math.nan):.1f} % from KO, "
                 f"{100 * m.get('front_rel_error_mm', math.nan):.1f} % from MM", fontsize=10)
    ax.set_xlim(0, max(3.2, float(T.max())))
    ax.legend(fontsize=8)
    ax2.plot(tau, df.h_left / (2 * a), "-", color="C0", label=label)
    ax2.plot(mmh["tau"], mmh["H"], "o", mfc="none", color="k", label="Martin & Moyce 1952")
    ax2.set_xlim(0, max(2.5, float(tau.max())))
    ax2.set_xlabel("tau = t sqrt(g/a)")
    ax2.set_ylabel("H = h_left / (2a)")
    ax2.set_title(f"height: {100 * m.get('height_rel_error_mm', math.nan):.1f} % from MM", fontsize=10)
    ax2.legend(fontsize=8)
    fig.tight_layout()
    return fig
