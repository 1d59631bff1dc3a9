"""A tsunami made by a piston in a 2D basin, over two seabeds, against a sea wall (paper sec. 4.2, Fig. 11).

The paper's finding: with the same wave maker and the same barrier, the shape of the
seabed decides whether the water overtops.  A piston (wall particles with a prescribed
motion, :class:`sph.simulation.MovingWall`) pushes the water of a basin of still depth
``depth`` toward a vertical sea wall whose crest stands ``barrier_height`` above the still
water; dry land at still-water level lies behind it, closed by an end wall.
``topography=flat`` keeps the seabed level up to the wall; ``topography=slope`` raises it
linearly from x = ``slope_start`` to ``slope_rise * depth`` at the wall's foot.  Over the
slope the wave shoals (Green's law, eta ~ h^-1/4) and steepens into a bore that hits the
wall in shallow water and throws a tongue of water over the crest; over the flat seabed
the same wave reflects as a standing wave whose run-up stays below the crest.

Piston: u(t) = piston_speed r(t), r rising as sin^2 over ``piston_ramp``, holding 1, falling
as cos^2 over ``piston_ramp``, so that the integral of u dt = piston_speed (t_plateau +
piston_ramp) equals ``piston_stroke``.  The wall velocity enters the continuity sum and the
artificial viscosity; the acceleration a_w enters Adami's extrapolation
p_w = [sum_f p_f W_wf + (g - a_w) . sum_f rho_f x_wf W_wf] / sum_f W_wf (Adami, Hu & Adams
2012) across the wall (along it, the fluid's own acceleration: sph.terms.wall_pressure).  The grid
box holds the piston's whole stroke.

Scheme: continuity density with delta-SPH diffusion (Fourtakas et al. 2019), Tait EOS (eq. 5)
with c0 = c_factor (sqrt(g depth) + piston_speed) (the bore's speed plus the piston's, Monaghan
1994), pressure force (eq. 4), Monaghan artificial viscosity, gravity (eq. 9), Adami dummy walls
plus Monaghan's (1994) short-range wall repulsion (sph/terms/wall_repulsion.py, fused into the force pass: zero at rest,
it keeps the thin sheets over the crest out of the wall lattice); hydrostatic start.

Since issue 14 the scene is a configuration of the shared flume (cases/_flume.py): the ground
outline below is its bathymetry, the piston its ramp wave maker (:class:`cases._flume.RampPiston`).
The bed stays a lattice staircase by default (``bed_particles=lattice``: the scene issue 6 measured
its bounds on); ``bed_particles=polyline`` puts it in rows along the outline, as the NTHMP cases do, and
``water_layout=auto`` (the default) then lays the still water in columns fitted from that bed to the level
(cases/_flume.fluid_lattice), the lattice over the staircase.  Measured at the quick dx = 0.025, slope
(2026-12-24 session 24, 1 thread, about 20 s each): the staircase overtops 0.0063 m^2 (run-up 0.607 m), the
polyline with fitted water 0.0060 m^2 (0.573 m; flat seabed: run-up 0.450 m, no overtopping), the polyline
with the lattice's water (``water_layout=lattice``) 0.0019 m^2 (0.611 m).  That last figure was read in
session 14 as the staircase's roughness steepening the shoaling wave; it was the lattice's water, which
holds dz/2 x the slope's length less (7.3 mm of level over the slope, tests/test_tsunami.py) and falls into
that gap before the wave comes.  The staircase's water (the lattice over its own steps) holds no more, but
its steps stand where the lattice's cells end (its seabed half a row higher than the outline, on average), so
none falls, and it overtops as the fitted water does: reports/thresholds.toml,
tsunami-bowl[bed_particles=polyline,water_layout=bed-fitted].

Walls stay no-slip by default (``wall_slip``; the NTHMP cases use free-slip).  Measured at the defaults
(2026-12-15 session 3, dx = 0.02, t_end = 2.5 s, 1 thread, CPU seconds; no-slip / free-slip):
flat, 4503 particles, 9707 / 9725 steps, 80 / 80 s: overtopped 0 / 0, max run-up 0.453 / 0.495 m (the
crest stands 0.5 m above still water), gauge 1 0.209 / 0.211 m (piston theory 0.141 m), gauge 4
0.374 / 0.374 m, c0 / max speed 24.9 / 22.1; slope, 3390 particles, 9835 / 9860 steps, 43 / 33 s:
overtopped 0.0060 / 0.0052 m^2, max run-up 0.571 / 0.571 m, gauge 4 0.279 / 0.301 m, c0 / max speed
9.8 / 10.4; no fluid centre in a wall cell either way.  The paper's finding holds with both; the
gauges move by 1 %.  Why no-slip stays: free-slip is the better model of a bed at these Reynolds
numbers (the no-slip artificial viscosity is alpha h c0 / 8 = 3e-3 m^2/s at dx = 0.02, thousands of times
water's), but on the flat seabed it lifts the run-up to within 5 mm of the crest, so the "flat holds"
bound (run-up under 0.5 m) would rest on 1 % of margin, and the quick spacing, the piston-speed sweep
and the CUDA comparisons were measured with no-slip only; the free-slip figures are bounds too
(thresholds.toml, tsunami-bowl[wall_slip=free-slip], slow tests).

Measurements, at every output (``output_every``):
  * gauge elevation eta_N(t) at x_N = (0.25, 0.5, 0.75, 0.95) basin_length: the free surface of the
    colour-function level set (cases/_flume.surface_elevation) minus the still-water level; NaN
    where the column is dry.  wave_height_gauge_N is its maximum up to the moment of maximum run-up
    (the incident wave, before the reflection from the wall returns); ``wave_height_rel_error_theory``
    compares gauge 1 with long-wave piston theory, eta = U h / sqrt(g h) (reference/solitary.py);
    ``plateau_gauge_1`` is the level behind the front at gauge 1 while the piston holds its speed
    (:func:`piston_plateau`; NaN where no steady plateau forms: at the defaults the 0.5 m stroke ends
    before it does, the wave a 3-depth hump), which is what that theory gives: ``plateau_rel_error_theory``
    against it, ``plateau_theory_bore`` the bore relations' height for the same piston (1.09 x the linear
    one at U / sqrt(g h) = 0.35) and ``plateau_rel_error_bore`` against that.  Measured 2026-12-21 session
    14 (stroke 0.5 m, flat seabed at gauge 1; plateau against linear / bore theory): dx = 0.02, depth 0.3 m,
    U = 0.5 m/s (topography=slope, slope_rise 0.7, barrier 0.3 m): first crest 0.125 m, plateau 0.0873 m
    against 0.0874 / 0.0931 m; dx = 0.025 (quick), flat: depth 0.3 m, U = 0.5: 0.0904 m (+3.4 / -2.9 %),
    U = 0.3: 0.0572 m (+9.0 / +4.8 %, an undular front), depth 0.4 m, U = 0.5: 0.1047 m (+3.7 / -1.9 %);
    no plateau (NaN) at the defaults (U = 0.7) and at depth 0.25 m, U = 0.4, stroke 0.6 m (the face stops
    0.6 depths from the gauge).  The level set reads 0.003-0.004 m low on still water (-0.15 to -0.25 dx);
  * overtopped_volume [m^2, 2D]: the volume of the fluid particles that have passed the barrier's
    seaward crest edge (been at x > x_face), counted once each, so it never decreases in time;
    landed_volume: the fluid behind the barrier (x > x_back) at the output; overtopping_discharge
    [m^2/s] (history.csv; metric overtopping_discharge_max): the overtopped volume's rate
    (cases/_flume.overtopping_discharge);
  * run-up: the highest fluid within 2h seaward of the barrier face or on its crest, plus half a
    spacing, minus the still-water level (cases/_flume.wall_runup; drops over the crest count, and the
    bounds were measured so: ``runup_sheet`` in history.csv reads the connected sheet only, as
    composite-beach does since 2026-12-20 session 10);
  * penetration: how deep a fluid centre lies inside a wall particle's cell (0 when none does;
    see :func:`penetration`).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from reference.solitary import bore_piston_height, long_wave_piston_height
from sph.boundary import wall_layers
from sph.case import CaseResult, config_params
from sph.config import ConfigError, check_memory, param
from sph.particles import FLUID, Particles

from . import _flume as fl
from ._common import main

NAME = "tsunami-bowl"
DESCRIPTION = "piston-made tsunami vs a sea wall: flat seabed holds, sloping seabed overtops (paper Fig. 11)"
EQUATIONS = "(4), (5), (9)"
MEDIA = True   # the report renders the particles at key times (issue 13)

GAUGE_FRACTIONS = (0.25, 0.5, 0.75, 0.95)   # gauge x / basin_length (the piston's rest face is x = 0)


@dataclass(frozen=True)
class Config(fl.FlumeNumerics):
    depth: float = param(0.4, positive=True, help="still-water depth over the flat seabed [m]")
    basin_length: float = param(3.0, positive=True, help="piston's rest face to the barrier face [m]")
    piston_speed: float = param(0.7, positive=True, help="piston speed on its plateau [m/s]")
    piston_stroke: float = param(0.5, positive=True, help="total piston travel [m]")
    piston_ramp: float = param(0.1, positive=True, help="duration of the piston's smooth start and stop [s]")
    barrier_height: float = param(0.5, positive=True, help="barrier crest above the still water [m]")
    barrier_width: float = param(0.16, positive=True, help="barrier (sea wall) thickness [m]")
    land_length: float = param(0.6, positive=True, help="dry land behind the barrier, at still water [m]")
    topography: str = param("flat", choices=("flat", "slope"), help="seabed: flat, or rising to the barrier")
    slope_start: float = param(0.8, positive=True, help="x where the sloping seabed leaves the floor [m]")
    slope_rise: float = param(0.9, positive=True, max=1.0, help="slope: seabed height at the barrier / depth")
    g: float = param(9.81, positive=True, help="gravity [m/s^2]")
    rho0: float = param(1000.0, positive=True, help="reference density [kg/m^3]")
    c_factor: float = param(14.0, min=5.0, max=100.0, help="c0 = c_factor (sqrt(g depth) + piston_speed)")
    alpha: float = param(0.02, nonnegative=True, max=1.0, help="artificial viscosity")
    delta: float = param(0.1, nonnegative=True, max=1.0, help="delta-SPH coefficient")
    repulsion_range: float = param(0.75, nonnegative=True, max=1.0,
                                   help="Monaghan (1994) wall repulsion range r0 / dx (0 = off)")
    bed_particles: str = param("lattice", choices=("polyline", "lattice"),
                               help="bed wall particles: a lattice staircase (issue 6's scene, whose measured "
                                    "bounds hold) or rows along the outline (the flume's default)")
    water_layout: str = param("auto", choices=("auto", "bed-fitted", "lattice"),
                              help="still water: auto (columns fitted from the bed to the level over the "
                                   "polyline bed, the lattice over the staircase), bed-fitted (needs "
                                   "bed_particles=polyline), or the lattice (over a polyline slope it holds "
                                   "dz/2 x the slope's length less water)")
    dx: float = param(0.02, positive=True, help="particle spacing [m]")
    t_end: float = param(2.5, positive=True, help="end time [s]")
    output_every: float = param(0.02, nonnegative=True, help="output and gauge interval [s] (0 = 0.02)")

    def check(self):
        super().check()
        nl_dx = wall_layers(self.h, self.dx) * self.dx
        if self.depth < 8 * self.dx * (1 - 1e-9):
            raise ConfigError(f"parameter 'dx' ({self.dx:g} m) must be at most depth/8 "
                              f"({self.depth / 8:g} m)")
        if round(self.barrier_width / self.dx) * self.dx < nl_dx * (1 - 1e-9):
            raise ConfigError(f"parameter 'barrier_width' ({self.barrier_width:g} m) must hold the wall "
                              f"layers (>= {nl_dx:g} m = ceil(2h/dx) dx at this dx)")
        if self.land_length < 4 * self.dx * (1 - 1e-9):
            raise ConfigError(f"parameter 'land_length' ({self.land_length:g} m) must be at least 4 dx")
        if self.piston_stroke < self.piston_speed * self.piston_ramp:
            raise ConfigError(f"parameter 'piston_stroke' ({self.piston_stroke:g} m) must be at least "
                              f"piston_speed * piston_ramp ({self.piston_speed * self.piston_ramp:g} m)")
        if self.piston_stroke > GAUGE_FRACTIONS[0] * self.basin_length - 2 * self.dx:
            raise ConfigError(f"parameter 'piston_stroke' ({self.piston_stroke:g} m) must stop short of the "
                              f"first gauge at {GAUGE_FRACTIONS[0] * self.basin_length:g} m")
        inside = self.piston_stroke < self.slope_start < self.basin_length - 4 * self.dx
        if self.topography == "slope" and not inside:
            raise ConfigError(f"parameter 'slope_start' ({self.slope_start:g} m) must lie between the "
                              f"piston's stroke and the barrier ({self.basin_length:g} m)")
        lx = self.basin_length + self.barrier_width + self.land_length + 2 * nl_dx
        check_memory(lx * (self.depth + self.barrier_height) / self.dx**2 * 1.5, 2)

    def still_water_layout(self) -> str:
        """``auto``: the layout that holds the site's water over the chosen bed, bed-fitted over the polyline
        (the lattice leaves 7.3 mm of level out over the quick slope), the lattice over its own staircase
        (whose steps the lattice's cells fill)."""
        if self.water_layout == "auto":
            return "bed-fitted" if self.bed_particles == "polyline" else "lattice"
        return self.water_layout

    @classmethod
    def quick(cls):
        return cls(dx=0.025, t_end=2.0)

    @property
    def c0(self) -> float:
        return self.c_factor * (math.sqrt(self.g * self.depth) + self.piston_speed)

    @property
    def gauges(self) -> tuple:
        return tuple(f * self.basin_length for f in GAUGE_FRACTIONS)


PLATEAU_TREND = 0.15   # a steady plateau: its window's least-squares trend moves less than this fraction of its mean


def piston_plateau(t, eta, x_gauge: float, cfg: Config) -> float:
    """The level behind the front of the piston's wave at a gauge (above the nominal still water): the mean
    of the readings over the middle half of the time from the highest reading (after the front has risen
    past half of it) to the arrival of the piston's stop, t_stop + (x_gauge - stroke) / sqrt(g h).  NaN
    where that window holds fewer than 4 readings, or their least-squares line moves by more than
    PLATEAU_TREND of their mean across it: no steady plateau (the piston stopped before the front settled).
    The mean, as the theory's level is the mean behind an undular bore's crests.

    Why not the highest reading: a piston's front is a dispersive (undular or breaking) bore whose leading
    crest stands above the level behind it that long-wave and bore theory give (measured at depth 0.3 m,
    U = 0.5 m/s: first crest 0.125 m, plateau 0.087 m, linear theory 0.0874 m)."""
    t, eta = np.asarray(t, dtype=float), np.asarray(eta, dtype=float)
    ok = np.isfinite(eta)
    t, eta = t[ok], eta[ok]
    piston = fl.RampPiston(cfg.piston_speed, cfg.piston_stroke, cfg.piston_ramp)
    t_stop = piston.t_stop + (x_gauge - cfg.piston_stroke) / math.sqrt(cfg.g * cfg.depth)
    before = t <= t_stop
    if before.sum() < 4 or not np.any(eta[before] > 0):
        return math.nan
    top = float(eta[before].max())
    risen = np.flatnonzero(before & (eta >= 0.5 * top))
    k = risen[0] + int(np.argmax(eta[risen[0]:][t[risen[0]:] <= t_stop]))
    t0, t1 = t[k] + 0.25 * (t_stop - t[k]), t[k] + 0.75 * (t_stop - t[k])
    inside = (t >= t0) & (t <= t1)
    if inside.sum() < 4:
        return math.nan
    level = float(eta[inside].mean())
    trend = float(np.polyfit(t[inside], eta[inside], 1)[0]) * (t1 - t0)
    return level if level > 0 and abs(trend) <= PLATEAU_TREND * level else math.nan


# ---------------------------------------------------------------------------- piston motion
def piston_velocity(t: float, speed: float, stroke: float, ramp: float) -> float:
    """u(t): sin^2 rise over ``ramp``, plateau, cos^2 fall over ``ramp``; integral = stroke."""
    return fl.RampPiston(speed, stroke, ramp).velocity(t)


def piston_acceleration(t: float, speed: float, stroke: float, ramp: float) -> float:
    """du/dt of :func:`piston_velocity` (continuous, zero at the ends of each ramp)."""
    return fl.RampPiston(speed, stroke, ramp).acceleration(t)


# ---------------------------------------------------------------------------- geometry
@dataclass(frozen=True)
class Geometry:
    """The scene's dimensions [m].  The barrier's faces and the land are snapped to the fluid
    lattice (multiples of dx from the piston face), so the water fills the basin without gaps; the
    still-water level is the depth exactly (the flume's rows are depth / round(depth / dx) apart), so
    the freeboard ``crest - level`` equals barrier_height at every dx."""

    level: float      # still-water level (= depth over the flat seabed)
    x_face: float     # barrier's seaward face
    x_back: float     # barrier's landward face
    x_end: float      # end wall of the land
    crest: float      # barrier crest elevation = level + barrier_height
    shelf: float      # seabed height at the barrier's foot (0 when flat)
    x_slope: float    # where the slope leaves the floor
    wall_top: float   # top of the end wall
    nl: int           # wall layers

    @classmethod
    def of(cls, cfg: Config) -> "Geometry":
        dx = cfg.dx

        def snap(v):
            return round(v / dx) * dx

        level = cfg.depth
        x_face = snap(cfg.basin_length)
        x_back = x_face + snap(cfg.barrier_width)
        slope = cfg.topography == "slope"
        crest = level + cfg.barrier_height
        return cls(level=level, x_face=x_face, x_back=x_back, x_end=x_back + snap(cfg.land_length),
                   crest=crest,
                   shelf=cfg.slope_rise * cfg.depth if slope else 0.0,
                   x_slope=cfg.slope_start if slope else x_face,
                   wall_top=crest + cfg.depth, nl=wall_layers(cfg.h, dx))


def ground_polyline(cfg: Config) -> np.ndarray:
    """The solid outline (M, 2), x non-decreasing, left to right: floor (from behind the piston's
    rest position), seabed, barrier, land, end wall; a vertical face is a pair of vertices at one x."""
    return spec_of(cfg).resolve(cfg.dx, cfg.h).bed


def spec_of(cfg: Config) -> fl.FlumeSpec:
    """The flume of this scene: the seabed, the barrier, the land; the ramp piston at x = 0."""
    ge = Geometry.of(cfg)
    pts = [(0.0, 0.0)]
    if ge.shelf > 0.0:
        pts += [(ge.x_slope, 0.0)]
    pts += [(ge.x_face, ge.shelf), (ge.x_face, ge.crest), (ge.x_back, ge.crest), (ge.x_back, ge.level),
            (ge.x_end, ge.level)]
    return fl.FlumeSpec(bed=np.array(pts, dtype=float), level=ge.level, x_paddle=0.0,
                        wave=fl.RampPiston(cfg.piston_speed, cfg.piston_stroke, cfg.piston_ramp),
                        gauges={f"eta_gauge_{k + 1}": x for k, x in enumerate(cfg.gauges)}, wall_x=ge.x_face,
                        wall_window=(ge.x_face - 2.0 * cfg.h, ge.x_back),
                        crest=(ge.x_face, ge.x_back), wall_height=ge.wall_top - ge.level,
                        speed=math.sqrt(cfg.g * cfg.depth) + cfg.piston_speed)


def scene_preview(cfg: Config) -> dict:
    """The t = 0 geometry (bed, walls, water polygon, gauge x) without running (for the GUI)."""
    return fl.scene_preview(spec_of(cfg), cfg.dx, cfg.h)


def build(cfg: Config) -> tuple[Particles, np.ndarray]:
    """Fluid (hydrostatic), ground walls, barrier and piston; returns the particles and the piston mask."""
    sc = fl.build(spec_of(cfg), cfg)
    return sc.pa, sc.paddle


def penetration(x_fluid: np.ndarray, x_wall: np.ndarray, dx: float) -> float:
    """Deepest a fluid centre got inside a wall [m].

    A wall is the union of its particles' cells (squares of side dx centred on the wall particles,
    moving with the piston), so its surface lies half a spacing outside the outer wall row.
    Depth = dx/2 - (Chebyshev distance to the nearest wall particle); 0 when no fluid centre lies in
    a wall cell.
    """
    from scipy.spatial import cKDTree

    d, _ = cKDTree(x_wall).query(x_fluid, k=1, p=np.inf, distance_upper_bound=0.5 * dx)
    inside = np.isfinite(d)
    return float(np.max(0.5 * dx - d[inside])) if inside.any() else 0.0


# ---------------------------------------------------------------------------- run
def make_simulation(cfg: Config):
    """The scene, its physics and the piston as a moving wall (also used by sph bench and tests)."""
    return fl.make_simulation(spec_of(cfg), cfg)[0]


def run(cfg: Config, out_dir=None, vtk: bool = False, progress: bool = True) -> CaseResult:
    spec = spec_of(cfg)
    dx = cfg.dx
    def pen(s, sc):
        f = s.pa.kind == FLUID
        return {"penetration": penetration(s.pa.x[f], s.pa.x[~f], dx)}

    res = fl.run_flume(spec, cfg, cfg.t_end, cfg.output_every or 0.02, out_dir, vtk, progress, desc=NAME,
                       runup_key="wall_top", extra_row=pen)
    sim, sc = res.sim, res.scene
    pa = sim.pa
    fluid = pa.kind == FLUID
    # run-up: the highest fluid at the barrier, drops over its crest too (the bounds were measured on it);
    # runup_sheet: the connected sheet only (cases/_flume.wall_runup)
    g = res.history.rename(columns={"wall_top": "runup", "wall": "runup_sheet", "paddle_x": "piston_x"})
    cols = list(spec.gauges)
    t_best = res.best[0] if res.best else 0.0
    m0 = float(np.sum(pa.m[fluid]))
    g["overtopping_discharge"] = fl.overtopping_discharge(g.t, g.overtopped_volume)   # [m^2/s], history.csv
    metrics = {"overtopped_volume": float(g.overtopped_volume.iloc[-1]),
               "overtopping_discharge_max": float(g.overtopping_discharge.max()),
               "landed_volume": float(g.landed_volume.iloc[-1]),
               "max_runup": float(np.nanmax(g.runup)) if g.runup.notna().any() else math.nan,
               "t_max_runup": float(t_best),
               "max_penetration": float(g.penetration.max()),
               "mass_drift": abs(sim.fluid_mass() - m0) / m0,
               "max_speed": float(g.max_speed.max()),
               "c0": cfg.c0, "c0_over_max_speed": cfg.c0 / max(float(g.max_speed.max()), 1e-12),
               "piston_travel": float(g.piston_x.iloc[-1] - g.piston_x.iloc[0])}
    incident = g[g.t <= t_best]  # up to the highest run-up: the incident wave, before its reflection
    for k, c in enumerate(cols):
        eta = incident[c]
        metrics[f"wave_height_gauge_{k + 1}"] = float(np.nanmax(eta)) if eta.notna().any() else math.nan
    theory = long_wave_piston_height(cfg.piston_speed, cfg.depth, cfg.g)
    metrics["wave_height_theory"] = theory
    metrics["wave_height_rel_error_theory"] = abs(metrics["wave_height_gauge_1"] - theory) / theory
    plateau = piston_plateau(g.t, g[cols[0]], cfg.gauges[0], cfg)
    metrics["plateau_gauge_1"] = plateau
    metrics["plateau_rel_error_theory"] = abs(plateau - theory) / theory
    metrics["plateau_theory_bore"] = bore = bore_piston_height(cfg.piston_speed, cfg.depth, cfg.g)
    metrics["plateau_rel_error_bore"] = abs(plateau - bore) / bore
    gauges_df = g[["t", *cols, "overtopped_volume"]]
    result = CaseResult(NAME, res.outcome.status, config_params(cfg, h=cfg.h, c0=cfg.c0, gauges_x=list(cfg.gauges)),
                        pa.n, res.outcome.n_steps, res.outcome.wall_time_s, metrics,
                        {"gauges.csv": gauges_df, "history.csv": g}, res.outcome.reason,
                        extra={"max_runup_state": res.best or (0.0, None), "polyline": sc.spec.bed,
                               "n_fluid": int(fluid.sum())}, compile_s=res.outcome.compile_s)
    if out_dir is not None:
        result.write(out_dir)
    return result


# ---------------------------------------------------------------------------- report
def render_max_runup(result: CaseResult, path_png, color_by: str = "speed", backend: str = "auto"):
    """Picture of the scene at the moment of maximum run-up (drawn by sph.render)."""
    from sph.render import render_frame

    t, state = result.extra["max_runup_state"]
    p = result.params
    return render_frame((t, state), path_png, color_by,
                        title=f"{NAME} {p['topography']}: max run-up {result.metrics['max_runup']:.3f} m",
                        backend=backend)


def plot(result: CaseResult):
    """Gauges, run-up and overtopped volume against time; and the scene at its highest run-up."""
    import tempfile

    import matplotlib.pyplot as plt

    g = result.series["history.csv"]
    p = result.params
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(10, 3.6))
    for k, xg in enumerate(p["gauges_x"]):
        ax.plot(g.t, g[f"eta_gauge_{k + 1}"], label=f"gauge {k + 1} (x = {xg:.2f} m)")
    ax.plot(g.t, g.runup, "k--", lw=1, label="run-up at barrier")
    ax.axhline(p["barrier_height"], color="r", lw=0.8, ls=":", label="barrier crest")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("elevation above still water [m]")
    ax.legend(fontsize=7)
    ax.set_title(f"topography = {p['topography']}, piston {p['piston_speed']:g} m/s")
    ax2.plot(g.t, g.overtopped_volume, label="passed the crest edge")
    ax2.plot(g.t, g.landed_volume, label="behind the barrier")
    ax2.set_xlabel("t [s]")
    ax2.set_ylabel("overtopped volume [m^2]")
    ax2.legend(fontsize=7)
    ax2.set_title(f"overtopped {result.metrics.get('overtopped_volume', math.nan):.4g} m^2")
    fig.tight_layout()
    figs = [fig]
    if result.extra.get("max_runup_state", (0, None))[1] is not None:
        try:  # a picture is a convenience: the numbers above stand without it
            with tempfile.TemporaryDirectory() as tmp:
                img = plt.imread(render_max_runup(result, f"{tmp}/max_runup.png"))
            fig2, ax3 = plt.subplots(figsize=(10, 4.2))
            ax3.imshow(img)
            ax3.set_axis_off()
            fig2.tight_layout()
            figs.append(fig2)
        except Exception:  # noqa: BLE001
            pass
    return figs


# max run-up over spacings (no closed form for this scene: the chart shows its self-convergence)
SWEEP = dict(metric="max_runup", dx=(0.025, 0.02, 0.0133), quick_dx=(0.04, 0.025),
             variants={"flat": {"topography": "flat"}, "slope": {"topography": "slope"}}, order=None)


if __name__ == "__main__":
    raise SystemExit(main(__name__))
