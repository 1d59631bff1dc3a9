"""Water at rest in a 2D tank under gravity and pressure (paper sec. 3.1, Fig. 4).

The paper lets the column settle for 3 s and reads the slope of pressure against depth
(9836.9 Pa/m against rho g = 9800).  Here the column starts from the hydrostatic state
(density from the inverse Tait law) and runs with the full free-surface scheme: continuity
density with delta-SPH diffusion (Fourtakas et al. 2019), Tait EOS, pressure force,
Monaghan artificial viscosity, gravity and Adami dummy walls.

``start = "rest"`` is what the paper did: uniform density rho0 (p = 0, m = rho0 dx^2), released
at t = 0, so the column compresses under its weight and settles; the damping of its acoustic
oscillation is the artificial viscosity and the delta-SPH diffusion.  It is bounded at t_end.

The Tait law compresses the column: at the bottom rho/rho0 - 1 ~ g depth / c0^2, so the
measured slope exceeds rho0 g by about g depth / (2 c0^2).  With c0 = c_factor sqrt(g depth)
that is 1 / (2 c_factor^2): 0.5 % at c_factor 10, 0.125 % at 20 (the default), at the cost of
a time step half as long.

Measurements at t_end (depth below the free surface: :func:`free_surface`):

* ``rel_error_slope``: |slope - rho0 g| / (rho0 g), the slope of a least-squares line through the
  particles deeper than 2h.  The layer within 2h of the surface is left out: its kernel support
  is cut off by the surface, so its pressure is not the interior scheme's (a fit over every
  particle, ``rel_error_slope_all``, mixes that layer in and can hide a curved profile whose
  errors cancel);
* ``p_max_rel_deviation``: max |p - rho0 g depth| / (rho0 g depth_max) over the same particles,
  depth_max the deepest particle's depth: the worst single particle, not a fit.

Depth and width must be whole numbers of spacings (the lattice cannot fill a fraction of a
row): anything else is refused with the nearest valid values, never silently changed.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pandas as pd

from reference.analytic import hydrostatic_pressure
from sph.boundary import box_walls, wall_layers
from sph.case import CaseResult, config_params
from sph.config import ConfigError, StepConfig, check_memory, param
from sph.particles import FLUID, WALL, Particles, lattice
from sph.simulation import Physics, Simulation
from sph.terms.eos import density_from_pressure

from ._common import main, run_simulation

NAME = "hydrostatic-bowl"
DESCRIPTION = "water settling in a 2D tank: slope of p against depth vs rho0 g (paper Fig. 4)"
EQUATIONS = "(4), (5), (9)"
#: free surface: the report shows the particles coloured by speed at key times (reports/build.py)
MEDIA = True
GAMMA = 7.0   # Tait exponent for water (paper eq. 5)


@dataclass(frozen=True)
class Config(StepConfig):
    width: float = param(1.0, positive=True, help="tank width [m]")
    depth: float = param(0.6, positive=True, help="water depth [m]")
    tank_height: float = param(1.0, positive=True, help="height of the tank walls [m]")
    g: float = param(9.81, positive=True, help="gravity [m/s^2]")
    rho0: float = param(1000.0, positive=True, help="reference density [kg/m^3]")
    c_factor: float = param(20.0, min=5.0, max=100.0, help="c0 = c_factor * sqrt(g depth)")
    alpha: float = param(0.02, nonnegative=True, max=1.0, help="artificial viscosity")
    delta: float = param(0.1, nonnegative=True, max=1.0, help="delta-SPH coefficient")
    t_end: float = param(3.0, positive=True, help="end time [s]")
    output_every: float = param(0.05, nonnegative=True, help="output interval [s]")
    start: str = param("hydrostatic", choices=("hydrostatic", "rest"),
                       help="initial state: hydrostatic density (inverse Tait law) or uniform rho0 at rest, "
                            "settling under gravity (the paper's set-up)")

    def check(self):
        for name in ("depth", "width"):
            value = getattr(self, name)
            n = value / self.dx
            if abs(n - round(n)) > 1e-6 * max(n, 1.0):
                lo, hi = math.floor(n) * self.dx, math.ceil(n) * self.dx
                raise ConfigError(f"parameter '{name}' ({value:g} m) must be a whole number of spacings "
                                  f"dx = {self.dx:g} m (it holds {n:.4g}): use {name}={lo:.6g} or {hi:.6g}, "
                                  f"or a dx that divides it")
        if self.depth > self.tank_height:
            raise ConfigError(f"parameter 'depth' ({self.depth:g} m) must not exceed the container's "
                              f"tank_height ({self.tank_height:g} m)")
        if self.depth < 4 * self.dx or self.width < 4 * self.dx:
            raise ConfigError(f"parameter 'dx' ({self.dx:g} m) must be at most a quarter of depth and width")
        check_memory((self.width / self.dx + 8) * (self.tank_height / self.dx + 4), 2)

    @classmethod
    def quick(cls):
        return cls(dx=0.04, t_end=1.0)

    @property
    def c0(self) -> float:
        return self.c_factor * math.sqrt(self.g * self.depth)


def build(cfg: Config) -> Particles:
    fluid = lattice((0.0, 0.0), (cfg.width, cfg.depth), cfg.dx)
    depth_i = cfg.depth - fluid[:, 1]
    if cfg.start == "rest":
        p = np.zeros(fluid.shape[0])
        rho = np.full(fluid.shape[0], cfg.rho0)
    else:
        p = exact_pressure(cfg, depth_i)
        rho = density_from_pressure(p, cfg.rho0, cfg.c0, GAMMA)
    nl = wall_layers(cfg.h, cfg.dx)
    walls = box_walls((0.0, 0.0), (cfg.width, cfg.tank_height), cfg.dx, nl, open_faces=("top",))
    # m = rho dx^2: each lattice cell holds the mass of compressed water, so the volumes
    # m/rho tile the lattice and the column keeps its depth.
    fl = Particles(x=fluid, v=np.zeros_like(fluid), m=rho * cfg.dx**2, rho=rho, kind=FLUID, p=p)
    # The dummy walls continue the fluid's mass field: the pressure force sums
    # m_j (p_i/rho_i^2 + p_j/rho_j^2) grad W_ij over fluid and walls, whose first part is
    # (p_i/rho_i^2) sum_j m_j grad W_ij; for a particle near the floor that sum is the smooth
    # gradient of the fluid's m / dx^2 only if the wall masses carry it on.  The hydrostatic
    # start's masses grow with depth (m = rho(depth) dx^2), so walls of m = rho0 dx^2 are a step
    # of g depth / c0^2 (0.25 % at the default c_factor) below them, and the rows within 2h of the
    # floor carry extra pressure (measured at the defaults: +0.04 % of rho0 g depth in the bottom
    # row, 0.045 % on the fitted slope).  So the walls take the still column's density at their
    # depth; from rest the fluid's masses are uniform, rho0 dx^2, and so are the walls'.
    d_w = np.maximum(cfg.depth - walls[:, 1], 0.0) if cfg.start == "hydrostatic" else np.zeros(len(walls))
    p_w = exact_pressure(cfg, d_w)
    rho_w = density_from_pressure(p_w, cfg.rho0, cfg.c0, GAMMA)
    wa = Particles(x=walls, v=np.zeros_like(walls), m=rho_w * cfg.dx**2, rho=rho_w, kind=WALL, p=p_w)
    return Particles.concat(fl, wa)


def exact_pressure(cfg: Config, depth):
    """The still column's pressure [Pa] at ``depth`` [m]: the exact solution of the equations the
    scheme solves, dp/d(depth) = rho(p) g with the Tait law (weakly compressible, c0), not the
    incompressible rho0 g depth (:func:`reference.analytic.hydrostatic_pressure`)."""
    return hydrostatic_pressure(depth, cfg.rho0, cfg.g, cfg.c0, GAMMA)


def free_surface(x, dx) -> float:
    """Height of the free surface [m]: the median over the lattice columns of the top particle's
    height, plus half a spacing (a particle stands for its cell).  The median, not the maximum:
    one particle bobbing above the rest (seen: 0.15 dx at t_end) must not move every depth."""
    col = np.floor(x[:, 0] / dx).astype(np.int64)
    tops = pd.Series(x[:, 1]).groupby(col).max().to_numpy()
    return float(np.median(tops)) + 0.5 * dx


def profile_metrics(depth, p, p_exact, rho0, g, h) -> dict:
    """Slope and worst deviation of p(depth) from the exact ``p_exact`` (same particles) over the
    particles deeper than 2h (full kernel support below the surface); the slope against rho0 g
    and the old all-particle fit beside them."""
    rho_g = rho0 * g
    slope_all, icpt_all = np.polyfit(depth, p, 1)
    deep = depth > 2.0 * h
    out = {"dpdz_slope_all": float(slope_all), "rel_error_slope_all": abs(slope_all - rho_g) / rho_g,
           "p_rms_deviation": float(np.sqrt(np.mean((p - (slope_all * depth + icpt_all)) ** 2))),
           "n_deep": int(deep.sum())}
    if deep.sum() >= 2:
        slope, _ = np.polyfit(depth[deep], p[deep], 1)
        slope_exact, _ = np.polyfit(depth[deep], p_exact[deep], 1)
        out.update(dpdz_slope=float(slope), dpdz_slope_exact=float(slope_exact),
                   rel_error_slope=abs(slope - slope_exact) / slope_exact,
                   rel_error_slope_rho0g=abs(slope - rho_g) / rho_g,
                   p_max_rel_deviation=float(np.max(np.abs(p[deep] - p_exact[deep])) / (rho_g * depth.max())))
    return out


def run(cfg: Config, out_dir=None, vtk: bool = False, progress: bool = True) -> CaseResult:
    pa = build(cfg)
    h = cfg.h
    ph = Physics(h=h, kernel=cfg.kernel, rho0=cfg.rho0, c0=cfg.c0, gamma=GAMMA, delta=cfg.delta,
                 alpha=cfg.alpha, gravity=(0.0, -cfg.g), v_limit=10.0 * math.sqrt(cfg.g * cfg.depth))
    t_margin = (wall_layers(h, cfg.dx) + 1) * cfg.dx
    lo = (-t_margin, -t_margin)
    hi = (cfg.width + t_margin, cfg.tank_height + max(cfg.tank_height, 0.5))
    sim = Simulation(pa, ph, lo, hi, cfl=cfg.cfl, dt=cfg.dt)
    m0 = sim.fluid_mass()
    fluid = pa.kind == FLUID
    hist = {"t": [], "kinetic_energy": [], "max_speed": [], "penetration": []}

    def record(s):
        x = s.pa.x[fluid]
        pen = max(0.0, -x[:, 0].min(), x[:, 0].max() - cfg.width, -x[:, 1].min())
        hist["t"].append(s.t)
        hist["kinetic_energy"].append(s.kinetic_energy())
        hist["max_speed"].append(float(np.linalg.norm(s.pa.v[fluid], axis=1).max()))
        hist["penetration"].append(pen)

    out = run_simulation(sim, cfg.t_end, cfg.output_every, record, out_dir, vtk, progress, desc=NAME)
    x = pa.x[fluid]
    p = pa.p[fluid]
    surface = free_surface(x, cfg.dx)
    depth = surface - x[:, 1]
    metrics = {"rho_g": cfg.rho0 * cfg.g, "max_penetration": float(max(hist["penetration"] or [0.0])),
               "mass_drift": abs(sim.fluid_mass() - m0) / m0, "c0": cfg.c0}
    if np.all(np.isfinite(p)) and np.all(np.isfinite(depth)):
        metrics.update(profile_metrics(depth, p, exact_pressure(cfg, depth), cfg.rho0, cfg.g, h))
        metrics.update(max_speed_end=float(np.linalg.norm(pa.v[fluid], axis=1).max()),
                       surface_height_end=float(surface), column_shortening_rel=float((cfg.depth - surface) / cfg.depth))
    series = {"pressure_depth.csv": pd.DataFrame({"depth": depth, "p": p, "x": x[:, 0],
                                                  "p_ref": exact_pressure(cfg, depth)}),
              "history.csv": pd.DataFrame(hist)}
    res = CaseResult(NAME, out.status, config_params(cfg, h=h, c0=cfg.c0), pa.n, out.n_steps, out.wall_time_s,
                     metrics, series, out.reason)
    if out_dir is not None:
        res.write(out_dir)
    return res


def plot(result: CaseResult):
    import matplotlib.pyplot as plt

    df = result.series["pressure_depth.csv"]
    fig, (ax, ax3, ax2) = plt.subplots(1, 3, figsize=(13, 3.6))
    ax.plot(df.depth, df.p, ".", ms=2, label="SPH particles")
    rho_g = result.metrics["rho_g"]
    ref = df.sort_values("depth")
    ax.plot(ref.depth, ref.p_ref, "k-", label="exact (Tait column)")
    ax.axvspan(0, 2 * result.params["h"], color="0.9", label="within 2h: not fitted")
    ax.set_xlabel("depth below free surface [m]")
    ax.set_ylabel("p [Pa]")
    ax.legend(fontsize=8)
    m = result.metrics
    ax.set_title(f"slope {m.get('dpdz_slope', float('nan')):.1f} Pa/m (rho0 g = {rho_g:.1f}), "
                 f"max dev {100 * m.get('p_max_rel_deviation', float('nan')):.2f} %", fontsize=9)
    d_max = df.depth.max()
    ax3.plot(df.depth, (df.p - df.p_ref) / (rho_g * d_max), ".", ms=2)
    ax3.axvspan(0, 2 * result.params["h"], color="0.9")
    ax3.axhline(0, color="k", lw=0.5)
    ax3.set_xlabel("depth below free surface [m]")
    ax3.set_ylabel("(p - p_exact) / (rho0 g depth_max)")
    hist = result.series["history.csv"]
    ax2.semilogy(hist.t, np.maximum(hist.max_speed, 1e-12))
    ax2.set_xlabel("t [s]")
    ax2.set_ylabel("max fluid speed [m/s]")
    fig.tight_layout()
    return fig


SWEEP = dict(metric="rel_error_slope", dx=(0.04, 0.03, 0.02), quick_dx=(0.06, 0.05, 0.04),
             variants={"wendland h/dx=2": {}, "cubic h/dx=2": {"kernel": "cubic"},
                       "wendland h/dx=1.5": {"h_factor": 1.5}}, order=1)


if __name__ == "__main__":
    raise SystemExit(main(__name__))
