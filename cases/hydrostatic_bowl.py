"""Water at rest in a 2D tank under gravity and pressure (paper sec. 3.1, Fig. 4).

The paper lets the column settle for 3 s and reads the slope of pressure against depth
(9836.9 Pa/m against rho g = 9800).  Here the column starts from the hydrostatic state
(density from the inverse Tait law) and runs with the full free-surface scheme: continuity
density with delta-SPH diffusion (Fourtakas et al. 2019), Tait EOS, pressure force,
Monaghan artificial viscosity, gravity and Adami dummy walls.

``start = "rest"`` is what the paper did: uniform density rho0 (p = 0, m = rho0 dx^2), released
at t = 0, so the column compresses under its weight and settles; the damping of its acoustic
oscillation is the artificial viscosity and the delta-SPH diffusion.  It is bounded at t_end.

The reference is the exact still state of the equations the scheme solves, not rho0 g depth:
with the Tait law the column is compressed, dp/d(depth) = rho(p) g, so p grows faster than
rho0 g depth, by g depth / c0^2 in slope at depth (:func:`exact_pressure`,
:func:`reference.analytic.hydrostatic_pressure` with c0).  Against rho0 g the deep fit would be
about 1 / (2 c_factor^2) high from the weak compressibility alone (0.14 % at c_factor 20: 0.5 %
at 10), a modelling choice (c0), not the discretisation error the slope is meant to measure; it
is reported apart as ``rel_error_slope_rho0g``.  The hydrostatic start takes the same exact
profile (p, then rho = Tait^-1(p), m = rho dx^2).

Measurements at t_end (depth below the free surface: :func:`free_surface`):

* ``rel_error_slope``: |slope - slope_exact| / slope_exact, the slopes of least-squares lines
  through the SPH and the exact pressures of the particles deeper than 2h.  The layer within 2h
  of the surface is left out: its kernel support is cut off by the surface, so its pressure is
  not the interior scheme's (a fit over every particle against rho0 g, ``rel_error_slope_all``,
  mixes that layer in and can hide a curved profile whose errors cancel);
* ``p_max_rel_deviation``: max |p - p_exact(depth)| / (rho0 g depth_max) over the same
  particles, depth_max the deepest particle's depth: the worst single particle, not a fit;
* ``rel_error_slope_rho0g``: the same deep fit against rho0 g (weak compressibility included).

Measured at the default spacing dx = 0.02 (h = 0.04), t_end = 3 s, hydrostatic start, on
2026-12-15 (``sph run hydrostatic-bowl --set depth=D --set g=G``; metrics in %):

    =======  =====  ===============  ===================  ====================  ===================
    depth m  g      rel_error_slope  p_max_rel_deviation  rel_error_slope_rho0g  rel_error_slope_all
    =======  =====  ===============  ===================  ====================  ===================
    0.2      9.7    0.086            0.335                0.088                 2.368
    0.46     9.79   0.058            0.153                0.204                 0.294
    0.6      9.7    0.073            0.121                0.214                 0.084
    0.6      9.81   0.066            0.119                0.208                 0.091
    0.6      9.9    0.065            0.119                0.206                 0.093
    1.0      9.9    0.081            0.102                0.216                 0.103
    0.6 *    9.81   0.208            0.136                0.067                 0.456
    0.2 *    9.7    0.204            0.566                0.378                 2.663
    =======  =====  ===============  ===================  ====================  ===================

(* start=rest, settling from uniform rho0.)  The issue's targets (slope 0.3 %, worst particle
1 %) hold at every depth from 0.2 m to 1.0 m and g from 9.7 to 9.9.  Before (rho0 wall masses,
delta 0.1, alpha 0.02, Fourtakas' hydrostatic term at rho0): slope 0.672 / 0.247 / 0.193 / 0.157 %
at depths 0.2 / 0.46 / 0.6 / 1.0.  What changed, each measured:

* the wall masses continue the fluid's mass field (:func:`build`): at t = 0 the bottom row of a
  0.2 m column was pulled down at 0.19 m/s^2 (the interior at 0.008 m/s^2); now 0.009;
* delta-SPH takes the still column's density difference at the particle's compressed state
  (:func:`sph.terms.density.hydrostatic_density_difference`): with Fourtakas' rho0 form the
  exact column is not neutral and is fed a steady density source;
* less delta (0.02), more alpha (0.05) for a column that starts still: the density diffusion
  slowly compacts the free-surface layer, at a rate proportional to delta, and with it the deep
  slope drifted (0.2 m, delta 0.1: +0.6 % at 2.5 s, -0.5 % at 8 s); at delta 0.02 it stays
  within +-0.25 % from 2 s to 8 s (0.146 % at 6 s) and the worst particle below 0.46 %.  The
  start from rest keeps delta 0.1 (:attr:`Config.delta_used`).

What is left:

* the lattice first moment: with Wendland C2 at h = 2 dx, sum_j V_j (y_j - y_i) dW/dy_i =
  -0.9992 on the square lattice, so the interior's discrete pressure gradient is 0.08 % short
  and the still state's slope 0.08 % steep: the floor of ``rel_error_slope`` at every depth;
* the free-surface layer: its truncated kernel needs extra pressure to hold the top rows up
  (+70 to +100 Pa in the top row at dx = 0.02), left out of the deep fit but not of
  ``rel_error_slope_all``, which reads it at shallow depths (2.4 % at 0.2 m, 1.5 % quick at 0.48 m);
  without delta-SPH this layer also rings down into the column as a row-by-row alternating pattern
  (+-30 Pa six rows down at 0.6 m) that the pressure gradient hardly sees.

Depth and width must be whole numbers of spacings (the lattice cannot fill a fraction of a
row): anything else is refused with the nearest valid values, never silently changed.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pandas as pd

from reference.analytic import hydrostatic_pressure
from sph.boundary import box_normals, box_walls, still_water_masses, wall_layers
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
    alpha: float = param(0.05, nonnegative=True, max=1.0, help="artificial viscosity")
    delta: float = param(-1.0, min=-1.0, max=1.0,
                         help="delta-SPH coefficient (-1 = by start: 0.02 hydrostatic, 0.1 from rest)")
    t_end: float = param(3.0, positive=True, help="end time [s]")
    output_every: float = param(0.05, nonnegative=True, help="output interval [s]")
    start: str = param("hydrostatic", choices=("hydrostatic", "rest"),
                       help="initial state: hydrostatic density (inverse Tait law) or uniform rho0 at rest, "
                            "settling under gravity (the paper's set-up)")

    def check(self):
        if self.delta < 0 and self.delta != -1.0:
            raise ConfigError(f"parameter 'delta' ({self.delta:g}) must be in [0, 1], or -1 for the start's default")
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
    def delta_used(self) -> float:
        """The delta-SPH coefficient.  Its density diffusion damps acoustic noise but also drives a
        slow compaction of the free-surface layer, at a rate proportional to delta (measured: surface
        rows sinking 0.33 mm/s at 0.1 and 0.06 mm/s at 0.02 in a 0.2 m column): a column started
        still needs little of it (0.02, with alpha 0.05 for the acoustic noise), one released from
        rest must damp an acoustic wave as large as the hydrostatic pressure itself (0.1; at 0.02
        the 0.6 m column still rings at 3 s, slope error 1.8 %)."""
        if self.delta >= 0:
            return self.delta
        return 0.1 if self.start == "rest" else 0.02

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
    # The wall particles continue the fluid's mass field: m = rho(p(depth_w)) dx^2, the still column's
    # density at their own depth (rho0 above the surface and in the start from rest).  With rho0 dx^2
    # under a compressed column, the pressure force's (p_i / rho_i^2) sum_j m_j grad W_ij part sees a
    # step in m at the floor: the bottom row starts with a 0.19 m/s^2 downward pull (0.2 m column,
    # 0.008 m/s^2 in the interior, the lattice's first moment) and the rows within 2h of the floor
    # settle with extra pressure; with these masses the bottom row starts like the interior.
    p_wall = (np.zeros(walls.shape[0]) if cfg.start == "rest"
              else exact_pressure(cfg, np.maximum(cfg.depth - walls[:, 1], 0.0)))
    m_wall = still_water_masses(p_wall, cfg.rho0, cfg.c0, cfg.dx**2, GAMMA)
    wa = Particles(x=walls, v=np.zeros_like(walls), m=m_wall, rho=cfg.rho0, kind=WALL,
                   wn=box_normals(walls, (0.0, 0.0), (cfg.width, cfg.tank_height)))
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
    ph = Physics(h=h, kernel=cfg.kernel, rho0=cfg.rho0, c0=cfg.c0, gamma=GAMMA, delta=cfg.delta_used,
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
    res = CaseResult(NAME, out.status, config_params(cfg, h=h, c0=cfg.c0, delta_used=cfg.delta_used), pa.n,
                     out.n_steps, out.wall_time_s, metrics, series, out.reason)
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
