"""A 2D wave flume that takes a user's own bathymetry and wave (issue 14).

One scene, configured by solitary-beach (NTHMP BP4), composite-beach (NTHMP BP5) and
tsunami-bowl (the paper's sea wall):

* the solid is a ground outline (x, z), x non-decreasing (a vertical face is two vertices at one
  x): the bathymetry, an optional sea wall with its crest and dry land, and the vertical end wall
  at the last x.  The bed runs on flat behind the first bathymetry point to wherever the paddle
  stands.  Still water fills the flume from the paddle face to where the bed first rises above
  ``level`` (the shoreline, or a sea wall's face), in columns whose rows are fitted from the bed to the level
  (``water_layout=bed-fitted``, :func:`fluid_lattice`: the cells tile the water over a slope as over a flat
  bed; the lattice, kept as ``water_layout=lattice``, left half a row of water out over every slope);
* bed particles lie in rows parallel to the outline (:func:`sph.boundary.polyline_layers`), not on
  a lattice staircase; ``bed_particles=lattice`` keeps the staircase for comparison;
* wave makers (a position X(t) of the paddle face relative to its rest face, with its velocity and
  acceleration for Adami's moving-wall pressure): :class:`TrajectoryPaddle` (a t, x file, on the
  file's clock), :class:`reference.solitary.GoringPiston`, :class:`RampPiston` (the paper's),
  or none with an initial solitary wave (:func:`initial_solitary`: sech^2 surface with the long-wave
  velocity u = eta sqrt(g/d), w from continuity);
* gauges: the free-surface elevation from a colour-function level set
  (:func:`surface_elevations`, every gauge in one compiled call over the particles sorted by x),
  the wet contact line on a beach (:func:`contact_line`) and the tip of the run-up tongue
  (:func:`tongue_tip`), the highest fluid at a wall face (:func:`wall_runup`), overtopping volume
  over a crest (:class:`Overtopping`).

Scheme: weakly compressible SPH as tsunami-bowl (continuity density with delta-SPH, Tait EOS,
Monaghan artificial viscosity, gravity, Adami dummy walls with a moving piston, Monaghan's wall
repulsion), plus optional particle shifting (:mod:`sph.terms.shifting`, Lind et al. 2012).
Walls (``wall_slip``): no-slip, the artificial viscosity acting on fluid-wall pairs with the wall's
own velocity, or free-slip, viscous terms between fluid pairs only (Adami, Hu & Adams 2012, sec. 2.3;
the walls still push through their extrapolated pressure).  On a bed the no-slip AV is a friction of
effective viscosity alpha h c0 / 8 (2D), about 1e-3 m^2/s at BP4's dx = 1 cm, a thousand times
water's: it stops a run-up tongue one particle thick.  Measured (2026-12-15, BP4 H/d = 0.3, to
t/T = 40): at dx = 0.02 the no-slip tongue stalls at x/d = -2.3 from t/T = 28 on while the free-slip
one runs past -5 (R/d 0.259 -> 0.291 by the colour contact line); at dx = 0.01, R/d 0.310 -> 0.433, the
tongue at t/T = 30 at x/d = -5.5 (lab -6.1; no-slip -4.2), profiles unchanged (0.029 d); BP5 case B at
dx = 0.04: wall run-up 0.048 -> 0.083 m, gauge peak error 0.65 -> 0.37.  The NTHMP cases use free-slip
(their lab beds are smooth); tsunami-bowl keeps no-slip (its bounds were measured so).  The wall
repulsion brakes a tongue one particle thick too (its 0.75 dx range makes each bed particle a bump):
BP4 at dx = 0.01 runs up to R/d = 0.51 without it against 0.43 with it, so solitary-beach has it off.
A smooth bed's own friction is ``bed_friction``: the depth-averaged codes' quadratic bed shear
tau = rho Cf |u| u on the water within the kernel's reach of any wall (sph/terms/bed_friction.py; with
free-slip walls it is the only wall shear).  solitary-beach has Cf = 0.005 (its frictionless tongue ran
further at every refinement; see its docstring), composite-beach and tsunami-bowl 0.
Cost (2026-12-15, loaded 2 cores, 1 thread): the gauges were evaluated with one cKDTree per gauge per
output (BP4 quick: 21 of 61 s, 440 gauges x 91 outputs); now one compiled call (0.2 s in all, levels
identical to 1e-16).  What remains is the two neighbour passes of the KDK step (80 % of the wall time;
neighbour list 8 %, integration and checks 6 %); dt is always the acoustic CFL, 0.25 h / (c0 + v),
with c0 = c_factor (10) x the case's speed scale: BP4's c0 = 15.8 m/s is 13.8 x the largest particle
speed and 1.3 x the hydrostatic minimum 10 sqrt(g d), so a smaller c_factor would break one of the
two.  The PEC step (one fused pass) diverged at BP4 quick (t/T = 40): KDK stays.  The first run after
an edit of sph/ or cases/ also compiles every loop (50 s quiet, 200 s under load: the cache folder is
keyed by the sources' hash), which is in a case's wall_time_s.
Measured (2026-12-15 session 3, benchmarks/flume_decay.py --dx 0.02 --h-factors 1.5,2.0 --options base: H/d =
0.3 over 12 d of flat bed, d = 0.15 m, d/dx = 7.5, BP4's long-wave initial velocity): h = 1.5 dx loses
0.0072 H per depth and its crest runs at 1.049 x sqrt(g (d + H)); h = 2 dx loses 0.0052 H per depth at
0.997 x (2629 / 2913 particles, 3360 / 2520 steps).  Again with today's code (2026-12-23 session 20, after the
stale-cache fix of session 19 and with solitary-beach's bed friction Cf = 0.005 on, 1 thread, 21 / 12 s): 0.0077 H per
depth at 1.048 x and 0.0057 H per depth at 0.9965 x: the friction adds about 0.0005 H per depth, the speeds
stand.  With the solitary wave's own velocity (u = c eta /
(d + eta), 16 d) the crest runs at 1.038 (d/dx = 7.5) and 1.039 (d/dx = 15) x theory at h = 1.5 dx,
0.994 at h = 2 dx: the 4 % excess is the h = 1.5 dx kernel's, not the spacing's.  Session 2's figures
that follow at d/dx = 7.5 had the still water a row short (:func:`fluid_lattice`: dz = 0.01875 < dx,
its bottom row dropped), which fell at the start: the loss was 0.0198 H per depth there; at d/dx = 10
(dz = dx, not affected) 0.0140, the same
with alpha = 0.02 and 0 (0.0202): the loss is the spacing's, not the artificial viscosity's; without
delta-SPH it doubles (0.037, noisy); particle shifting (A = 0.05) made the crest grow (+0.022 H per depth)
with Lind et al.'s surface threshold div r < 1.5 and gives 0.022 with the band div r < 1.9: no gain for
propagation at this spacing, so it stays off by default (``shifting``).  The same H/d and d/dx over a
deeper flume (d = 0.3 m, Goring piston, dx = 0.04) runs up to R/d = 0.21 against 0.26 for the initial
wave at d = 0.15 m, with the same profile error (0.076 d against 0.074 d).  Bed rows along the outline against a
lattice staircase (tsunami-bowl's slope, dx = 0.025): overtopping 0.0019 against 0.0063 m^2, the
staircase's roughness steepens the shoaling bore.
The loss above is mostly the initial wave's, not the scheme's (2026-12-24 session 22, ``--wave``): a wave made
by the piston following Rayleigh's wave (:class:`GoringPaddle`, the flume's default) loses 0.0007 H per depth at
d/dx = 7.5 over 12 d and 0.0010 at d/dx = 10 over 24 d (h = 2 dx, H/d = 0.3; its crest 1.3 / 0.9 % fast),
where the initial wave loses 0.0057 / 0.0049 and Goring's Boussinesq piston's wave 0.0039 (d/dx = 10).

Nothing here assumes 2D where it costs nothing: positions are (N, d) and the vertical is the last
axis; the outline and the colour function are the 2D parts.
"""
from __future__ import annotations

import math
import sys
from dataclasses import dataclass, field

import numpy as np
import pandas as pd
from numba import njit

from sph.boundary import (
    ground_profile,
    polyline_distance,
    polyline_layers,
    polyline_normals,
    polyline_walls,
    solid_mask,
    still_water_masses,
    wall_layers,
)
from sph.config import ConfigError, StepConfig, param
from sph.io import INPUT_TABLES, read_table
from sph.kernels import SUPPORT, get_kernel
from sph.particles import FLUID, WALL, Particles, lattice
from sph.passes import KERNEL_ID, kernel_w
from sph.simulation import MovingWall, Physics, Simulation
from sph.terms.eos import density_from_pressure

# the colour function's level that marks the free surface: half the kernel support filled
SURFACE_COLOUR = 0.5
# a bed probe is wet when water fills this fraction of the kernel support the solid leaves free
# (still water fills about 0.75 a quarter spacing above the bed; a film one particle thick about 0.35)
WET_FRACTION = 0.25


@dataclass(frozen=True)
class FlumeNumerics(StepConfig):
    """The numerics every flume case shares (the case sets its own defaults)."""

    g: float = param(9.81, positive=True, help="gravity [m/s^2]")
    rho0: float = param(1000.0, positive=True, help="reference density [kg/m^3]")
    c_factor: float = param(10.0, min=5.0, max=100.0,
                            help="c0 = c_factor x the scene's flow-speed scale (see the case docstring)")
    alpha: float = param(0.02, nonnegative=True, max=1.0, help="Monaghan artificial viscosity alpha")
    delta: float = param(0.1, nonnegative=True, max=1.0, help="delta-SPH density diffusion coefficient")
    repulsion_range: float = param(0.75, nonnegative=True, max=1.0,
                                   help="Monaghan (1994) wall repulsion range r0 / dx (0 = off)")
    shifting: float = param(0.0, nonnegative=True, max=1.0,
                            help="particle shifting coefficient A (Lind et al. 2012; dr = -A h^2 grad C; 0 = off)")
    bed_particles: str = param("polyline", choices=("polyline", "lattice"),
                               help="bed wall particles: rows along the outline, or a lattice staircase")
    water_layout: str = param("bed-fitted", choices=("bed-fitted", "lattice"),
                              help="still water: columns of rows fitted from the bed to the level (the cells "
                                   "tile the water over a slope), or the lattice, clear of the bed (holds "
                                   "dz/2 x a slope's length less water)")
    # rho0 stays the default: still-water masses (as hydrostatic-bowl's) made BP5 quick worse, measured
    # 2026-12-18 (dx = 0.04, case B, 1 thread): gauge peaks 0.423 -> 0.456 low, arrival error 1.00 -> 1.35 s,
    # run-up error 0.819 -> 0.812; BP4 quick R/d 0.363 -> 0.354 (tip 0.445 -> 0.459), profiles 0.0406 ->
    # 0.0404 d; the still-water shoreline creep unchanged (0.0416 d after 6 T)
    wall_masses: str = param("rho0", choices=("still-water", "rho0"),
                             help="wall particle masses: rho0 dx^2, or the still water's rho(p) dx^2 at their depth")
    wall_pressure: str = param("split", choices=("split", "adami"),
                               help="walls' hydrostatic jump: Adami's across the wall, along it scaled by "
                                    "the weight the fluid carries (sph.terms.wall_pressure), or Adami's in "
                                    "every direction")
    wall_slip: str = param("no-slip", choices=("no-slip", "free-slip"),
                           help="walls: no-slip (artificial viscosity on fluid-wall pairs) "
                                "or free-slip (fluid pairs only)")
    bed_friction: float = param(0.0, nonnegative=True, max=0.1,
                                help="Cf of the bed shear rho Cf |u| u on every wall (0 = off; Manning n: "
                                     "Cf = g n^2 / H^(1/3))")

    def check(self):
        self.check_layout()

    def still_water_layout(self) -> str:
        """The layout :func:`fluid_lattice` lays the still water in (a case may resolve a choice of its own,
        as tsunami-bowl's ``auto``)."""
        return self.water_layout

    def check_layout(self):
        """The water's layout and the bed's must match: bed-fitted water over a lattice staircase would
        stand in its steps."""
        if self.still_water_layout() == "bed-fitted" and self.bed_particles == "lattice":
            raise ConfigError("parameter 'water_layout' (bed-fitted) needs bed_particles=polyline: a lattice "
                              "staircase bed takes water_layout=lattice")


# ---------------------------------------------------------------------------- input files
def _data_rows(path: str, param_name: str, table: str | None = None) -> tuple[np.ndarray, list]:
    """(values (n, len(columns) + k), file line number of each row) of a user's CSV: the columns of
    sph.io.INPUT_TABLES[table or param_name], then the k of its optional columns the file holds, in that
    order (sph.io.read_table, which the GUI's uploads share); a bad file is refused naming the parameter
    and the line."""
    columns, optional = INPUT_TABLES[table or param_name]
    try:
        with open(path, encoding="utf-8-sig") as fh:
            text = fh.read()
    except OSError as e:
        raise ConfigError(f"parameter '{param_name}': cannot read {path!r} ({e.strerror})") from None
    except ValueError as e:   # a path the OS cannot take (a NUL byte)
        raise ConfigError(f"parameter '{param_name}': cannot read {path!r} ({e})") from None
    except UnicodeDecodeError as e:
        raise ConfigError(f"parameter '{param_name}': {path} is not a text CSV file (byte {e.start} is not "
                          f"UTF-8)") from None
    vals, where, _ = read_table(text, param_name, columns, optional, origin=str(path))
    return vals, where


def _increasing(a: np.ndarray, where: list, param_name: str, path: str, column: str) -> None:
    bad = np.flatnonzero(np.diff(a) <= 0.0)
    if bad.size:
        k = bad[0] + 1
        raise ConfigError(f"parameter '{param_name}': {path} line {where[k]}: {column} = {a[k]:g} does not "
                          f"increase (previous row {a[k - 1]:g}); {column} must increase strictly")


def read_bathymetry(path: str) -> np.ndarray:
    """Bed polyline (M, 2) from a CSV with columns x, z [m], x strictly increasing (last x = end wall)."""
    xz, where = _data_rows(path, "bathymetry")
    _increasing(xz[:, 0], where, "bathymetry", path, "x")
    return xz


def read_paddle(path: str) -> tuple[np.ndarray, np.ndarray, list]:
    """(t [s], x [m], file lines) of a paddle trajectory CSV with columns t, x; t strictly increasing."""
    tx, where = _data_rows(path, "paddle")
    _increasing(tx[:, 0], where, "paddle", path, "t")
    return tx[:, 0], tx[:, 1], where


def read_record(path: str, depth: float, param_name: str = "record", g: float = 9.81):
    """(t [s], eta [m], file lines, u [m/s] or None) of a free-surface record CSV with columns t, eta
    (elevation above still water) and, optionally, u (the depth-averaged velocity there, as an offshore
    model writes it), t strictly increasing, for a piston in water ``depth`` deep: every eta above -depth,
    the highest crest H with 0 < H/depth <= 0.8 (the range of solitary-beach's H/d)."""
    te, where = _data_rows(path, param_name, "record")
    _increasing(te[:, 0], where, param_name, path, "t")
    eta = te[:, 1]
    k = int(np.argmin(eta))
    if eta[k] <= -depth:
        raise ConfigError(f"parameter '{param_name}': {path} line {where[k]}: eta = {eta[k]:g} m leaves no water "
                          f"over the piston (still water {depth:g} m deep)")
    k = int(np.argmax(eta))
    if not 0.0 < eta[k] <= 0.8 * depth:
        raise ConfigError(f"parameter '{param_name}': {path} line {where[k]}: the highest crest, eta = {eta[k]:g} m, "
                          f"makes H/d = {eta[k] / depth:g} (still water {depth:g} m deep); H/d must lie in (0, 0.8]")
    u = te[:, 2] if te.shape[1] > 2 else None
    if u is not None:
        c = math.sqrt(g * (depth + eta[k]))
        k = int(np.argmax(np.abs(u)))
        if abs(u[k]) >= c:
            raise ConfigError(f"parameter '{param_name}': {path} line {where[k]}: u = {u[k]:g} m/s is not below "
                              f"the long-wave speed there ({c:.3g} m/s): not a depth-averaged velocity of this "
                              "water")
    return te[:, 0], eta, where, u


RECORD_LEAD = 1.0   # [s] of still water a record's run keeps before its wave (the lab paddle files' 1.1 s)
RECORD_QUIET = 0.01  # |eta| under this fraction of the record's largest |eta| reads as still water


def record_start(t: np.ndarray, eta: np.ndarray, lead: float = RECORD_LEAD) -> int:
    """The row a record's run starts at: the last row at least ``lead`` before the record first leaves still
    water (|eta| above RECORD_QUIET of its largest |eta|, so a leading trough counts), or the first row.
    The rows before it are still water, which the piston would not move for (the lab's G4 records read 0
    for 3-4 s before their wave: a quarter of a run to the wall)."""
    t, eta = np.asarray(t, dtype=float), np.asarray(eta, dtype=float)
    wet = np.flatnonzero(np.abs(eta) > RECORD_QUIET * float(np.max(np.abs(eta))))
    if not wet.size:
        return 0
    return max(int(np.searchsorted(t, t[wet[0]] - lead, side="right")) - 1, 0)


def check_water(bed: np.ndarray, level: float, x_paddle: float, what: str = "water_level") -> None:
    """The still water must stand above the bed at the paddle (else the flume holds no water)."""
    zb = float(np.interp(x_paddle, bed[:, 0], bed[:, 1]))
    if not level > zb:
        raise ConfigError(f"parameter '{what}' ({level:g} m) leaves no water: the bed at the paddle "
                          f"(x = {x_paddle:g} m) stands at z = {zb:g} m")


# ---------------------------------------------------------------------------- wave makers
class RampPiston:
    """The paper's piston: u(t) = speed r(t), r rising as sin^2 over ``ramp``, holding 1, falling as
    cos^2 over ``ramp``; the integral of u dt = speed (t_plateau + ramp) = stroke."""

    def __init__(self, speed: float, stroke: float, ramp: float):
        self.speed, self.stroke, self.ramp = speed, stroke, ramp
        self.t_stop = stroke / speed + ramp

    def velocity(self, t: float) -> float:
        s, r = self.speed, self.ramp
        t2 = self.stroke / s
        if t <= 0.0 or t >= t2 + r:
            return 0.0
        if t < r:
            return s * math.sin(0.5 * math.pi * t / r) ** 2
        if t < t2:
            return s
        return s * math.cos(0.5 * math.pi * (t - t2) / r) ** 2

    def acceleration(self, t: float) -> float:
        s, r = self.speed, self.ramp
        t2 = self.stroke / s
        if t <= 0.0 or t >= t2 + r:
            return 0.0
        if t < r:
            return s * 0.5 * math.pi / r * math.sin(math.pi * t / r)
        if t < t2:
            return 0.0
        return -s * 0.5 * math.pi / r * math.sin(math.pi * (t - t2) / r)

    def position(self, t: float) -> float:
        s, r = self.speed, self.ramp
        t = min(max(t, 0.0), self.t_stop)
        t2 = self.stroke / s
        if t < r:
            return s * (0.5 * t - r / (2 * math.pi) * math.sin(math.pi * t / r))
        x1 = 0.5 * s * r
        if t < t2:
            return x1 + s * (t - r)
        u = t - t2
        return x1 + s * (t2 - r) + s * (0.5 * u + r / (2 * math.pi) * math.sin(math.pi * u / r))

    def extent(self) -> tuple[float, float]:
        return 0.0, self.stroke


class TrajectoryPaddle:
    """A paddle face following a measured trajectory x(t) (absolute positions, the file's clock).

    A clamped cubic spline through the rows (zero velocity at the first and last row) gives
    X, dX/dt and d^2X/dt^2; the paddle is at rest at the first x before the first row and at the
    last x after the last.  Positions are returned relative to the first x (the rest face), times
    relative to the first row (the run's t = 0)."""

    def __init__(self, t: np.ndarray, x: np.ndarray):
        from scipy.interpolate import CubicSpline

        self.t0, self.x0 = float(t[0]), float(x[0])
        self.t_rows, self.x_rows = t - self.t0, x - self.x0
        self.spline = CubicSpline(self.t_rows, self.x_rows, bc_type="clamped")
        self.t_stop = float(self.t_rows[-1])

    def _eval(self, t: float, nu: int) -> float:
        if t <= 0.0 or t >= self.t_stop:
            return float(self.x_rows[0 if t <= 0.0 else -1]) if nu == 0 else 0.0
        return float(self.spline(t, nu))

    def position(self, t):
        return self._eval(t, 0)

    def velocity(self, t):
        return self._eval(t, 1)

    def acceleration(self, t):
        return self._eval(t, 2)

    def extent(self) -> tuple[float, float]:
        tt = np.linspace(0.0, self.t_stop, 4 * len(self.t_rows))
        xs = self.spline(tt)
        return float(min(xs.min(), 0.0)), float(max(xs.max(), 0.0))


class RecordPiston(TrajectoryPaddle):
    """A piston whose face sends a measured free-surface record eta(t) (absolute times, the record's clock)
    into still water ``depth`` deep: Goring's (1978) solitary-wave relation with the record in place of the
    sech^2 profile, dX/dt = c eta(tau) / (d + eta(tau)), tau = t - X / c, c = sqrt(g (d + H)), H the record's
    highest crest: the face carries the water column's mass flux c eta of a wave of permanent form moving at
    c, and sends at X the elevation the record had at the rest face X / c earlier.  For a solitary wave of
    height H it is Goring's paddle; for a small wave, the linear long-wave piston u = sqrt(g d) eta / d.
    After ``t_cut`` (None: the record's end) the record reads still water: a record measured in a flume
    holds, later, the reflection from the far end, which the piston would send in again.

    With a velocity record ``u`` (the depth-averaged velocity at the record's point, as a dispersive or
    shallow-water model computes it: SPH nested in it), the face moves at dX/dt = u(tau) instead: the
    model's own mass flux, for a wave that need not be of permanent form (for BP5 B's crests at G6..G9 the
    dispersive reference's u stands within 2.6 % of c eta / (d + eta), tests/test_reference.py).

    Integrated by RK4 at a quarter of the record's finest spacing (eta and u linear between rows, zero
    before the first row and after ``t_cut``); the positions then pass to :class:`TrajectoryPaddle`, whose spline
    gives the face's velocity and acceleration.  Times from the record's first row, positions from the rest
    face, as TrajectoryPaddle's."""

    def __init__(self, t: np.ndarray, eta: np.ndarray, x_rest: float, depth: float, g: float, t_cut=None,
                 u=None):
        t = np.asarray(t, dtype=float)
        e = np.asarray(eta, dtype=float).copy()
        w = None if u is None else np.asarray(u, dtype=float).copy()
        if t_cut is not None:
            e[t > t_cut] = 0.0
            if w is not None:
                w[t > t_cut] = 0.0
        self.H, self.depth = float(np.max(e)), depth
        self.c = math.sqrt(g * (depth + self.H))
        step = 0.25 * float(np.min(np.diff(t)))
        n = int(math.ceil((t[-1] - t[0]) / step))
        ts = t[0] + np.arange(n + 1) * (t[-1] - t[0]) / n
        dt = ts[1] - ts[0]
        c, d = self.c, depth

        def rate(s, X):
            if w is not None:
                return float(np.interp(s - X / c, t, w, left=0.0, right=0.0))
            z = float(np.interp(s - X / c, t, e, left=0.0, right=0.0))
            return c * z / (d + z)

        X = np.zeros(n + 1)
        for i in range(n):
            s, x0 = ts[i], X[i]
            k1 = rate(s, x0)
            k2 = rate(s + 0.5 * dt, x0 + 0.5 * dt * k1)
            k3 = rate(s + 0.5 * dt, x0 + 0.5 * dt * k2)
            k4 = rate(s + dt, x0 + dt * k3)
            X[i + 1] = x0 + dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
        super().__init__(ts, x_rest + X)


class GoringPaddle:
    """:class:`reference.solitary.GoringPiston` as a flume wave maker, at rest until ``start`` [s] on the
    run's clock (composite-beach's wave_maker=solitary: the still water the gauges are zeroed on); ``wave``:
    the solitary wave whose depth-averaged speed the face follows (:func:`reference.solitary.piston_wave`)."""

    def __init__(self, H: float, d: float, g: float, start: float = 0.0, wave: str = "rayleigh"):
        from reference.solitary import GoringPiston

        self.p = GoringPiston(H, d, g, wave=wave)
        self.start = start
        self.t_stop = start + self.p.duration

    def position(self, t):
        return self.p.position(t - self.start)

    def velocity(self, t):
        return self.p.velocity(t - self.start)

    def acceleration(self, t):
        return self.p.acceleration(t - self.start)

    def extent(self):
        return 0.0, self.p.position(self.p.duration)


# ---------------------------------------------------------------------------- the scene
@dataclass
class FlumeSpec:
    """What a case asks of the flume (SI units, z up, x toward the end wall).

    ``bed``: the ground outline without the flat run behind it (x non-decreasing; the last vertex
    is the foot of the end wall); ``x_paddle``: the paddle's rest face; ``wave``: a wave maker
    (None: a fixed end wall at x_paddle) ; ``solitary``: (H, x_crest) of an initial solitary wave, ``solitary_velocity`` its velocity (:func:`initial_solitary`);
    ``gauges``: name -> x; ``wall_x``: the face whose run-up is measured (None: none);
    ``beach``: (x_lo, x_hi) where the wet contact line is tracked (None: none);
    ``wall_window``: the x range read for the wall run-up; ``crest``: (x_face, x_back) of a sea wall whose overtopping is counted (None: none);
    ``speed``: the flow-speed scale, c0 = c_factor speed; ``t_clock``: the file clock at t = 0.
    """

    bed: np.ndarray
    level: float
    x_paddle: float = 0.0
    wave: object = None
    solitary: tuple = None
    solitary_velocity: str = "long-wave"   # the initial wave's velocity: "long-wave" or "solitary"
    gauges: dict = field(default_factory=dict)
    wall_x: float = None
    wall_window: tuple = None   # (x_lo, x_hi) of the wall run-up's window; None = 2 dx seaward of wall_x
    beach: tuple = None
    crest: tuple = None
    wall_height: float = None   # end wall (and paddle) top above the still water [m]; None = 3 x depth
    speed: float = 1.0
    t_clock: float = 0.0
    depth: float = None          # still-water depth at the paddle (set by resolve)

    def resolve(self, dx: float, h: float) -> "FlumeSpec":
        """Outline with the flat run under the paddle's travel and the end wall's vertical face."""
        lo, _ = self.wave.extent() if self.wave is not None else (0.0, 0.0)
        nl = wall_layers(h, dx)
        # a whole number of spacings behind the paddle's rest face, so a lattice bed lines up with the water
        x0 = self.x_paddle - math.ceil(-min(lo, 0.0) / dx + nl + 2) * dx
        bed = np.asarray(self.bed, dtype=float)
        z0 = float(np.interp(self.x_paddle, bed[:, 0], bed[:, 1]))
        z_x0 = float(np.interp(x0, bed[:, 0], bed[:, 1]))  # flat behind the first point (np.interp holds it)
        bed = np.vstack([[x0, z_x0], bed[bed[:, 0] > x0]])
        depth = self.level - z0
        top = self.level + (self.wall_height if self.wall_height is not None else 3.0 * depth)
        outline = np.vstack([bed, [bed[-1, 0], max(top, bed[-1, 1] + dx)]])
        return FlumeSpec(**{**self.__dict__, "bed": outline, "depth": depth})


def wet_end(outline: np.ndarray, level: float, x_start: float) -> float:
    """The first x beyond x_start where the outline rises to the still-water level."""
    z = outline[:, 1]
    for k in range(len(outline) - 1):
        (xa, za), (xb, zb) = outline[k], outline[k + 1]
        if xb <= x_start:
            continue
        if za < level <= zb:
            return xa if xb == xa else xa + (level - za) / (zb - za) * (xb - xa)
    return float(outline[-1, 0]) if z[-1] < level else float(outline[-1, 0])


def sea_wall(outline: np.ndarray, level: float, tol: float = 1e-9) -> tuple | None:
    """(x_face, x_back) of a sea wall on a bed outline: its highest vertex, above the still-water level, with
    lower ground landward of it before the end (dry land, or a polder below the sea's level behind a dike);
    x_face the seaward end of its top, x_back the landward end of that top.  Where the top runs level on to
    the end wall (a promenade or a plant's platform at the wall's height, more than one vertex long), x_back =
    x_face: all of that level land is behind the crest, and the water on it is what has landed.  None when
    the highest ground is a single vertex at the end or lies under water: a beach rising to the end wall has
    no crest to overtop.

    Why the highest vertex: the water that passes it can no longer flow back to the sea by gravity alone
    once the ground behind is lower, which is what an overtopping volume counts (tsunami-bowl's barrier).
    On level land it can (the overtopped volume counts each particle that passed the edge once, so it
    bounds what stays, and the landed volume says what does); until 2026-12-24 such a site got no
    overtopping at all."""
    x, z = np.asarray(outline[:, 0], dtype=float), np.asarray(outline[:, 1], dtype=float)
    top = float(z.max())
    if top <= level:
        return None
    k = int(np.argmax(z >= top - tol))          # the first vertex of the top
    j = k
    while j + 1 < len(z) and z[j + 1] >= top - tol:
        j += 1
    if j + 1 >= len(z) or not (z[j + 1:] < top - tol).any():
        # the top reaches the end: level land behind its seaward edge, or a beach's last vertex
        return (float(x[k]), float(x[k])) if j + 1 >= len(z) and x[j] > x[k] else None
    return float(x[k]), float(x[j])


def fluid_lattice(spec: FlumeSpec, dx: float, layout: str = "lattice"
                  ) -> tuple[np.ndarray, float, float, np.ndarray]:
    """Still water: columns dx apart from the paddle face, rows dz ~ dx apart down from the level
    (dz = depth / round(depth / dx), so the top row lies dz/2 below the still-water level and the
    water is exactly ``depth`` deep at the paddle), at least min(dxc, dz)/2 clear of the bed.  Where the
    water meets a near-vertical face (the end wall, or a sea wall's: steeper than 1:1 and leaning at most dx/2
    under the still water), the columns are dxc = L / round(L / dx) apart over the L from the paddle face to
    its foot, so that the last one stands dxc/2 from that face as the first does from the paddle's.  Returns
    (positions, dz, dxc, heights): dxc = dx where the water ends on a beach, heights the rows' spacing in each
    particle's column (its cell is dxc x height; dz everywhere with ``layout="lattice"``).

    ``layout="bed-fitted"``: each column of D = level - z_bed(x) holds n = round(D / dz) rows D / n apart,
    the lowest half a row above the bed, so that the cells tile the water from the bed to the level over a
    slope as over a flat bed (where the two layouts are the same).  Why: on the lattice a column over a
    slope keeps its rows at least half a row clear of the bed, so its lowest cell stands 0 to dz above the
    bed, dz/2 on average, and the water laid out holds dz/2 x the slope's length less than the site
    (2026-12-24 session 23, measured: 0.066 m^2, 7.1 mm of level over the 9.25 m of a 1:15 beach site at dx = 0.025;
    BP5 3.5 mm at dx = 0.02, BP4 3.1 mm at 0.01, 7 % of BP4's H).  SPH's water falls into that gap within
    its first second, over the slope, and the hollow runs off the beach as a long wave that the wave maker's
    wave meets (the beach site's first crest read 10 % low).  At the shoreline a column 0.5 to 1.5 dz deep
    keeps one cell, its particle half its depth above the bed; one under dz/2 deep is left dry (the wedge
    dz^2 cot(beta) / 8 is all the water missing).

    The clearance is half the smaller spacing: with dx/2, a depth that rounds to rows closer than dx
    (dz < dx: BP5's 0.218 m at dx = 0.02 and 0.015) lost the bottom row, dz/2 above the flat bed, and
    the water then fell a row at the start (until 2026-12-15 session 3: at dx = 0.02 the surface
    dropped 1.2 cm everywhere, the kinetic energy peaked at 23 J within 1 s, the gauge peaks were 66 %
    low).  Why dxc: with columns dx apart from the paddle the water stopped short of the wall by up to a
    spacing more, and fell into that gap at the start (until 2026-12-24 session 21; 4 m of flat bed 0.2 m
    deep at dx = 0.0133, the last column 1.25 dx from the wall: the wall's waterline fell 0.7 dx, the
    still water rocked by +-0.002 m, and a 0.04 m solitary wave's run-up on the wall read 16 % under Su &
    Mirie's theory, against 5 % and 3 % at dx = 0.02 and 0.01, where the columns fit)."""
    depth = spec.depth
    dz = depth / max(round(depth / dx), 1)
    x_hi = wet_end(spec.bed, spec.level, spec.x_paddle)
    zmin = float(spec.bed[:, 1].min())
    L = x_hi - spec.x_paddle
    bx, bz = spec.bed[:, 0], spec.bed[:, 1]
    # the water meets a face steeper than 1:1 that leans at most dx/2 under the still-water level: the end
    # wall (the resolved outline ends with it), or a sea wall's (a user's vertical face comes as a small
    # step in x: 6.0, 6.01); the columns then fit the length to its foot, so that no row loses its last one
    through = (bx[:-1] <= x_hi) & (bx[1:] >= x_hi) & (bz[:-1] < spec.level) & (bz[1:] >= spec.level)
    steep = through & (np.diff(bx) <= np.diff(bz)) & (x_hi - bx[:-1] <= 0.5 * dx)
    face = bool(np.any(steep))
    if face:
        L = float(bx[:-1][steep][0]) - spec.x_paddle
    n = max(round(L / dx), 1) if face else int(math.floor(L / dx + 1e-9))
    dxc = L / n if face else dx
    xs = spec.x_paddle + (np.arange(n) + 0.5) * dxc
    if layout == "bed-fitted":
        depth_x = spec.level - ground_profile(spec.bed, xs)
        rows = np.maximum(np.round(depth_x / dz), 0).astype(int)
        col = np.repeat(np.arange(n), rows)
        k = np.arange(col.size) - np.repeat(np.cumsum(rows) - rows, rows)
        hz = depth_x[col] / rows[col]
        pts = np.stack([xs[col], spec.level - (k + 0.5) * hz], axis=1)
        # a row is half its own spacing above the bed (normal: a slope's cos); near a steep face it keeps
        # min(dxc, hz)/2 clear of it as on the lattice (a 1:2 face's cos is 0.89)
        clear = 0.5 * np.minimum(dxc, hz) * 0.85
        keep = ~solid_mask(pts, spec.bed) & (polyline_distance(pts, spec.bed) >= clear)
        # a column over a face steeper than 1:2 that would lose a row to it keeps the lattice's rows instead:
        # a fitted column with its lowest cell dropped holds less water than the lattice's (measured on a 1:1
        # face at dx = 0.02: 1.13 mm of level left out, the lattice 0.63 mm)
        steep = np.abs(ground_profile(spec.bed, xs + 0.5 * dxc) - ground_profile(spec.bed, xs - 0.5 * dxc)) > 0.5 * dxc
        cut = np.zeros(n, dtype=bool)
        cut[col[~keep]] = True
        cut &= steep
        if not cut.any():
            return pts[keep], dz, dxc, hz[keep]
        lat, _, _, h_lat = fluid_lattice(spec, dx, "lattice")
        on_cut = cut[np.clip(np.round((lat[:, 0] - xs[0]) / dxc).astype(int), 0, n - 1)]
        fitted = keep & ~cut[col]
        return (np.concatenate([pts[fitted], lat[on_cut]]), dz, dxc, np.concatenate([hz[fitted], h_lat[on_cut]]))
    zs = spec.level - (np.arange(int(math.ceil((spec.level - zmin) / dz))) + 0.5) * dz
    gx, gz = np.meshgrid(xs, zs, indexing="ij")
    pts = np.stack([gx.ravel(), gz.ravel()], axis=1)
    keep = ~solid_mask(pts, spec.bed) & (polyline_distance(pts, spec.bed) >= 0.5 * min(dxc, dz) * (1 - 1e-9))
    return pts[keep], dz, dxc, np.full(int(keep.sum()), dz)


def initial_solitary(pts: np.ndarray, spec: FlumeSpec, dz: float, g: float):
    """Stretch each column to the surface level + eta (eta = H sech^2(k (x - x_crest)), Goring's k)
    and give it a depth-uniform u toward +x and w = -(z - z_b) du/dx (continuity over the column):
    ``spec.solitary_velocity`` "long-wave", u = eta sqrt(g/d) (BP4's prescription, for the shallow-water
    equations), or "solitary", u = c eta / (d + eta) (:func:`reference.solitary.solitary_velocity`, the
    permanent form's mass flux).  Measured (2026-12-15, flat bed, H/d = 0.3, d/dx = 15): the long-wave
    velocity's excess momentum lifts the crest to 1.085 H within 2 d, the solitary one keeps 1.004 H.
    Returns (positions, velocities, column stretch factor)."""
    from reference.solitary import long_wave_velocity, solitary_velocity, wave_number

    H, xc = spec.solitary
    d = spec.depth
    x = pts[:, 0]
    k = wave_number(H, d)
    eta = H / np.cosh(k * (x - xc)) ** 2
    zb = ground_profile(spec.bed, x)
    col = np.maximum(spec.level - zb, 1e-12)
    stretch = 1.0 + eta / col
    z = zb + (pts[:, 1] - zb) * stretch
    if spec.solitary_velocity == "solitary":
        u = solitary_velocity(eta, H, d, g)
        dudx = -2.0 * k * np.tanh(k * (x - xc)) * u * d / (d + eta)   # d/dx of c eta/(d + eta)
    else:
        u = long_wave_velocity(eta, d, g)
        dudx = -2.0 * k * np.tanh(k * (x - xc)) * u
    v = np.zeros_like(pts)
    v[:, 0] = u
    v[:, -1] = -(z - zb) * dudx
    return np.stack([x, z], axis=1), v, stretch


@dataclass
class Scene:
    pa: Particles
    paddle: np.ndarray      # mask of the paddle's particles
    spec: FlumeSpec         # resolved
    dz: float
    lo: tuple
    hi: tuple


def build(spec: FlumeSpec, cfg: FlumeNumerics) -> Scene:
    """Particles of the flume: hydrostatic still water (or the solitary wave), bed and end wall, paddle."""
    dx, h = cfg.dx, cfg.h
    cfg.check_layout()
    spec = spec if spec.depth is not None else spec.resolve(dx, h)
    nl = wall_layers(h, dx)
    fluid, dz, dxc, heights = fluid_lattice(spec, dx, cfg.still_water_layout())
    v = np.zeros_like(fluid)
    stretch = np.ones(fluid.shape[0])
    surface = np.full(fluid.shape[0], spec.level)
    if spec.solitary is not None:
        fluid, v, stretch = initial_solitary(fluid, spec, dz, cfg.g)
        zb = ground_profile(spec.bed, fluid[:, 0])
        surface = zb + (spec.level - zb) * stretch
    p = cfg.rho0 * cfg.g * (surface - fluid[:, 1])
    c0 = cfg.c_factor * spec.speed
    rho = density_from_pressure(p, cfg.rho0, c0, 7.0)
    fl = Particles(x=fluid, v=v, m=rho * dxc * heights * stretch, rho=rho, kind=FLUID, p=p)
    bed = spec.bed
    if cfg.bed_particles == "polyline":
        ground = polyline_layers(bed, dx, nl)
    else:
        z0 = spec.level - spec.depth
        lo = (bed[0, 0], z0 - math.ceil((z0 - bed[:, 1].min()) / dx + nl + 1) * dx)
        hi = (bed[-1, 0] + (nl + 1) * dx, bed[-1, 1])
        ground = polyline_walls(bed, lo, hi, dx, nl)
        ground = ground[solid_mask(ground, bed)]
    z0 = spec.level - spec.depth
    top = bed[-1, 1]
    # the paddle: nl columns behind its rest face, from the bed to the end wall's top
    paddle = lattice((spec.x_paddle - nl * dx, z0), (spec.x_paddle, top), dx)
    walls = np.concatenate([ground, paddle])
    # wall_masses=still-water: the walls continue the still water's mass field (sph.boundary.still_water_masses;
    # rho0 dx^2 above the still-water level); the default rho0 dx^2 everywhere (see FlumeNumerics)
    m_wall = still_water_masses(cfg.rho0 * cfg.g * (spec.level - walls[:, -1]), cfg.rho0, c0, dx**2) \
        if cfg.wall_masses == "still-water" else cfg.rho0 * dx**2
    # the paddle's face is vertical; the ground's normals are the outline's (its end wall and sea walls too)
    wn = np.concatenate([polyline_normals(ground, bed), np.tile([1.0, 0.0], (paddle.shape[0], 1))]) \
        if cfg.wall_pressure == "split" else None
    wa = Particles(x=walls, v=np.zeros_like(walls), m=m_wall, rho=cfg.rho0, kind=WALL, wn=wn)
    pa = Particles.concat(fl, wa)
    mask = np.zeros(pa.n, dtype=bool)
    mask[pa.n - paddle.shape[0]:] = True
    lo_w, hi_w = spec.wave.extent() if spec.wave is not None else (0.0, 0.0)
    lo = (bed[0, 0] - 2 * dx + min(lo_w, 0.0), bed[:, 1].min() - (nl + 2) * dx)
    hi = (bed[-1, 0] + (nl + 2) * dx, top + spec.depth)
    return Scene(pa, mask, spec, dz, lo, hi)


def make_simulation(spec: FlumeSpec, cfg: FlumeNumerics, integrator: str = "kdk") -> tuple[Simulation, Scene]:
    """The flume's Simulation: its physics, the paddle as a moving wall, shifting as a force hook."""
    sc = build(spec, cfg)
    dx, h = cfg.dx, cfg.h
    c0 = cfg.c_factor * spec.speed
    ph = Physics(h=h, kernel=cfg.kernel, rho0=cfg.rho0, c0=c0, delta=cfg.delta, alpha=cfg.alpha,
                 gravity=(0.0, -cfg.g), v_limit=0.5 * c0,
                 # Monaghan's (1994) wall repulsion, D = 5 g depth: zero at rest, keeps thin films out of walls
                 wall_repulsion=((cfg.repulsion_range * dx, 5.0 * cfg.g * sc.spec.depth)
                                 if cfg.repulsion_range > 0 else ()),
                 slip_walls=cfg.wall_slip == "free-slip", bed_friction=cfg.bed_friction)
    walls = []
    wave = spec.wave
    if wave is not None:
        dim = sc.pa.dim

        def vec(a):
            out = np.zeros(dim)
            out[0] = a
            return out

        walls = [MovingWall(sc.paddle, velocity=lambda t: vec(wave.velocity(t)),
                            acceleration=lambda t: vec(wave.acceleration(t)))]
    hooks = []
    if cfg.shifting > 0:
        from sph.terms.shifting import shifting_hook

        hooks.append(shifting_hook(cfg.shifting))
    sim = Simulation(sc.pa, ph, sc.lo, sc.hi, moving_walls=walls, force_hooks=hooks, cfl=cfg.cfl, dt=cfg.dt,
                     integrator=integrator)
    return sim, sc


# ---------------------------------------------------------------------------- gauges
@njit(cache=True)
def _colour_sorted(points, xs, vol, inv_h, kid, reach):
    """sum_j vol_j w(|p - x_j| / h) at each point over particles ``xs`` sorted by their first
    coordinate (a binary search finds the strip |x_p - x_j| < reach; w is dimensionless)."""
    n, dim = xs.shape[0], xs.shape[1]
    out = np.zeros(points.shape[0])
    for a in range(points.shape[0]):
        lo = np.searchsorted(xs[:, 0], points[a, 0] - reach)
        hi = np.searchsorted(xs[:, 0], points[a, 0] + reach)
        c = 0.0
        for j in range(lo, min(hi, n)):
            r2 = 0.0
            for k in range(dim):
                d = points[a, k] - xs[j, k]
                r2 += d * d
            q = math.sqrt(r2) * inv_h
            if q < SUPPORT:
                c += vol[j] * kernel_w(kid, q)
        out[a] = c
    return out


class SortedCloud:
    """Particles sorted by x, so that a colour function at a point sums only the strip of the
    kernel's reach around it (no tree built per call: the flume evaluates hundreds of gauges at
    every output)."""

    def __init__(self, x: np.ndarray, vol: np.ndarray):
        order = np.argsort(x[:, 0], kind="stable")
        self.x = np.ascontiguousarray(x[order], dtype=float)
        self.vol = np.ascontiguousarray(vol[order], dtype=float)

    def colour(self, points: np.ndarray, h: float, kernel: str = "wendland") -> np.ndarray:
        kern = get_kernel(kernel)
        if points.shape[0] == 0 or self.x.shape[0] == 0:
            return np.zeros(points.shape[0])
        c = _colour_sorted(np.ascontiguousarray(points, dtype=float), self.x, self.vol, 1.0 / h,
                           KERNEL_ID[kernel], kern.support * h)
        return c * kern.norm_w(h, self.x.shape[1])


def colour(points: np.ndarray, x: np.ndarray, vol: np.ndarray, h: float, kernel: str = "wendland") -> np.ndarray:
    """Colour function C(r) = sum_j V_j W(r - r_j) at ``points`` (Shepard's denominator): 1 inside
    the water, 1/2 on a flat free surface, 0 in the air (Monaghan 1992)."""
    return SortedCloud(x, vol).colour(points, h, kernel)


@njit(cache=True)
def _surface_levels(xgs, z_beds, xs, vol, xw, volw, inv_h, kid, reach, nw, z_top, level, colour_level):
    """The colour-function level set over each gauge (see :func:`surface_elevations`): fluid
    ``xs`` and solid ``xw`` sorted by x; NaN where no fluid lies within ``reach`` or all is air."""
    h = 1.0 / inv_h
    dim = xs.shape[1]
    out = np.full(xgs.shape[0], np.nan)
    for g in range(xgs.shape[0]):
        xg, zb = xgs[g], z_beds[g]
        lo = np.searchsorted(xs[:, 0], xg - 2.0 * h)
        hi = np.searchsorted(xs[:, 0], xg + 2.0 * h)
        if hi <= lo:
            continue
        # the highest crossing lies within the support of the highest fluid particle over the gauge
        top = zb
        for j in range(lo, hi):
            if abs(xs[j, 0] - xg) < h and xs[j, dim - 1] > top:
                top = xs[j, dim - 1]
        z_hi = min(top + 2.0 * h, z_top)
        z0 = max(zb, z_hi - 5.0 * h)
        nz = int(math.ceil((z_hi + h / 16 - z0) / (h / 8)))
        if nz <= 0:
            continue
        pts = np.zeros((nz, dim))
        for a in range(nz):
            pts[a, 0] = xg
            pts[a, dim - 1] = z0 + a * (h / 8)
        c = _colour_sorted(pts, xs[lo:hi], vol[lo:hi], inv_h, kid, reach)
        if xw.shape[0] > 0:
            c += _colour_sorted(pts, xw, volw, inv_h, kid, reach)
        k = -1
        for a in range(nz):
            if c[a] * nw >= colour_level:
                k = a
        if k < 0:
            continue
        if k + 1 >= nz:
            out[g] = pts[nz - 1, dim - 1] - level
        else:
            ck, ck1 = c[k] * nw, c[k + 1] * nw
            out[g] = pts[k, dim - 1] + (ck - colour_level) / (ck - ck1) * (h / 8) - level
    return out


def surface_elevations(xgs, z_beds, fluid: SortedCloud, h: float, z_top: float, level: float,
                       kernel: str = "wendland", solid: SortedCloud = None) -> np.ndarray:
    """Free-surface elevation above still water at each gauge x (``xgs``, beds at ``z_beds``): the
    highest z where the colour function C(xg, z) crosses SURFACE_COLOUR, linear between samples
    dz = h/8 apart from the bed (or 5 h below) up to 2 h above the highest fluid particle within
    h of the gauge; NaN when dry.

    Why a colour-function level set and not a kernel-weighted height: C is a partition-of-unity
    sum that a lone droplet cannot lift past 1/2 (its peak is V W(0) ~ 0.14 at h = 2 dx), it
    needs no window width, and on still water it puts the surface half a spacing above the top
    row, where the particle volumes end (:func:`tests.test_flume` checks it on a known wave).

    ``solid``: wall particles whose volume counts as filled (not air), so that in water shallower
    than the kernel support the bed does not pull the level set down; on a dry bed the level set
    then lies on the bed's surface."""
    kern = get_kernel(kernel)
    xgs = np.atleast_1d(np.asarray(xgs, dtype=float))
    z_beds = np.broadcast_to(np.asarray(z_beds, dtype=float), xgs.shape).copy()
    dim = fluid.x.shape[1] if fluid.x.ndim == 2 else 2
    xw = solid.x if solid is not None else np.zeros((0, dim))
    vw = solid.vol if solid is not None else np.zeros(0)
    if fluid.x.shape[0] == 0:
        return np.full(xgs.shape, math.nan)
    return _surface_levels(xgs, z_beds, fluid.x, fluid.vol, xw, vw, 1.0 / h, KERNEL_ID[kernel], kern.support * h,
                           kern.norm_w(h, dim), z_top, level, SURFACE_COLOUR)


def surface_elevation(xg: float, x: np.ndarray, vol: np.ndarray, h: float, z_bed: float, z_top: float,
                      level: float, kernel: str = "wendland", x_solid: np.ndarray = None,
                      vol_solid: np.ndarray = None) -> float:
    """:func:`surface_elevations` at one gauge x = xg over the bed z_bed (particles unsorted)."""
    solid = SortedCloud(x_solid, vol_solid) if x_solid is not None else None
    return float(surface_elevations([xg], [z_bed], SortedCloud(x, vol), h, z_top, level, kernel, solid)[0])


def contact_line(x, vol, x_wall, vol_wall, outline: np.ndarray, x_lo: float, x_hi: float, h: float, dx: float,
                 kernel: str = "wendland") -> tuple[float, float]:
    """(x, z) of the wet contact line on a beach between x_lo (always wet, offshore) and x_hi.

    Probes dx/4 apart along the bed, a quarter spacing above it; a probe is wet where water fills
    at least WET_FRACTION of the part of its kernel support the solid leaves free,
    C_fluid >= WET_FRACTION (1 - C_wall) (C: colour functions of the fluid and of the wall
    particles, which together make a partition of unity under water).  The line is the last probe
    of the run of wet probes that starts at x_lo, so a droplet landed further up does not count.
    ``x``, ``vol`` (and the wall's) may be given as one :class:`SortedCloud` each (``vol`` None)."""
    fluid = x if isinstance(x, SortedCloud) else SortedCloud(x, vol)
    wall = x_wall if isinstance(x_wall, SortedCloud) else SortedCloud(x_wall, vol_wall)
    xs = np.arange(x_lo, x_hi, 0.25 * dx)
    zb = ground_profile(outline, xs)
    probes = np.zeros((xs.size, fluid.x.shape[1]))
    probes[:, 0] = xs
    probes[:, -1] = zb + 0.25 * dx
    cf = fluid.colour(probes, h, kernel)
    cw = wall.colour(probes, h, kernel)
    dry = np.flatnonzero(cf < WET_FRACTION * np.maximum(1.0 - cw, 0.0) + 1e-12)
    k = max((dry[0] - 1) if dry.size else xs.size - 1, 0)
    return float(xs[k]), float(zb[k])


def tongue_tip(x: np.ndarray, outline: np.ndarray, x_lo: float, x_hi: float, h: float, dx: float
               ) -> tuple[float, float]:
    """(x, z) of the run-up tongue's tip on a beach between x_lo (always wet, offshore) and x_hi:
    the furthest fluid particle on the bed (within 1.5 dx of the outline) that the water body
    reaches through a chain of bed particles each within the kernel support (2 h) of the next,
    taken half a spacing further (the particle's own extent), on the bed there.

    Why, beside :func:`contact_line`: a tongue thinner than a spacing is a sparse chain of single
    particles whose colour function stays under any wet fraction between them, so the colour
    reader stops at the first gap although the chain runs on; particles further apart than the
    support do not interact and are a separate body (a droplet), which is where the chain ends."""
    on = (x[:, 0] >= x_lo) & (x[:, 0] <= x_hi)
    pts = x[on]
    pts = pts[polyline_distance(pts, outline) < 1.5 * dx] if pts.shape[0] else pts
    if pts.shape[0] == 0:
        return x_lo, float(ground_profile(outline, np.array([x_lo]))[0])
    pts = pts[np.argsort(pts[:, 0], kind="stable")]
    reach = SUPPORT * h
    if pts[0, 0] - x_lo > reach:   # the beach is dry from x_lo on
        k = -1
    else:
        gaps = np.flatnonzero(np.linalg.norm(np.diff(pts, axis=0), axis=1) > reach)
        k = int(gaps[0]) if gaps.size else pts.shape[0] - 1
    xt = min(float(pts[k, 0]) + 0.5 * dx, x_hi) if k >= 0 else x_lo
    return xt, float(ground_profile(outline, np.array([xt]))[0])


def wall_runup(x: np.ndarray, x_lo: float, x_hi: float, dz: float, reach: float = math.inf
               ) -> tuple[float, float]:
    """(sheet, top) at a wall face, from the particles with x_lo <= x <= x_hi (the flume takes 2 dx
    seaward of the face to the face), each plus dz/2 (a particle's half spacing); NaN when none is there.

    ``top`` is the highest fluid there.  ``sheet`` (with ``reach``, the kernel support 2 h) is the top of
    the water that climbs the face from its lowest particle there without a vertical gap wider than
    ``reach``: a drop that has left the sheet does not count, as a lab's run-up on a wall is the sheet's.  Why: in BP5 case B runs with
    c_factor = 13 (dx = 0.01 and 0.0075, 2026-12-20 session 10) one particle stayed on the face at the
    jet's top, 0.26 / 0.30 m, for the rest of the run while the sheet fell back to 0.05 m (the wall's
    Adami pressure, extrapolated hydrostatically from the particle, held it up, until
    sph.terms.wall_pressure of session 16); the highest fluid read it as run-up to the end."""
    near = (x[:, 0] >= x_lo) & (x[:, 0] <= x_hi)
    if not near.any():
        return math.nan, math.nan
    z = np.sort(x[near, -1])
    gaps = np.flatnonzero(np.diff(z) > reach)
    return float((z[gaps[0]] if gaps.size else z[-1]) + 0.5 * dz), float(z[-1] + 0.5 * dz)


FILM_WIDTH = 10.0   # spacings seaward of a wall face whose water counts as against it (wall_film)
FILM_TOP = 4.0      # the sheet's top this many spacings deep is where wall_film's thickness is read
FILM_RESOLVED = 2.0  # spacings across a film can thin by itself; one column of particles stretches by gaps


def wall_film(x: np.ndarray, vol: np.ndarray, x_face: float, level: float, dx: float, top: float) -> pd.DataFrame:
    """The water against a vertical wall face by height, from the still-water level to ``top`` [m above
    it]: the fluid volume (``vol``, m^2 in 2D) within FILM_WIDTH dx seaward of the face in bins 2 dx high,
    over the bin's height, a thickness [m] (columns z [m above still water, the bin's middle], thickness,
    thickness_over_dx).  Why: a sheet climbing a wall thins as it rises; a particle column cannot thin
    under one spacing, so it stretches by opening gaps, and :func:`wall_runup` reads the sheet's top at
    the first gap wider than the kernel support.  BP5 case B nested at G8, dx = 5 mm (2026-12-22 session 19):
    above 0.29 m the water at the face is 0.5-1.5 dx thick, one column, and the gap that ends the sheet's
    reading (0.347 m) opens there, while the column's upper part climbs on to 0.429 m (the lab's run-up:
    0.457 m)."""
    edges = np.arange(0.0, max(top, 0.0) + 2.0 * dx, 2.0 * dx)
    near = x[:, 0] >= x_face - FILM_WIDTH * dx
    v, _ = np.histogram(x[near, -1] - level, bins=edges, weights=vol[near])
    thick = v / (2.0 * dx)
    return pd.DataFrame({"z": 0.5 * (edges[1:] + edges[:-1]), "thickness": thick, "thickness_over_dx": thick / dx})


def film_top_thickness(film: pd.DataFrame, sheet: float, dx: float) -> float:
    """The mean thickness [m] of :func:`wall_film`'s bins whose middles lie in the sheet's top FILM_TOP
    spacings (``sheet`` above the still water); NaN when none does."""
    top = film[(film.z <= sheet) & (film.z >= sheet - FILM_TOP * dx)]
    return float(top.thickness.mean()) if len(top) else math.nan


class Overtopping:
    """Volume [m^2 in 2D] of the fluid that has ever passed a crest's seaward edge x_face (each
    particle counted once with its volume at rest m/rho0, so it never decreases), and the fluid
    behind x_back now."""

    def __init__(self, vol0: np.ndarray, x_face: float, x_back: float):
        self.vol0 = vol0
        self.crossed = np.zeros(vol0.shape[0], dtype=bool)
        self.x_face, self.x_back = x_face, x_back

    def __call__(self, x: np.ndarray) -> tuple[float, float]:
        self.crossed |= x[:, 0] > self.x_face
        return float(self.vol0[self.crossed].sum()), float(self.vol0[x[:, 0] > self.x_back].sum())


def overtopping_discharge(t, volume) -> np.ndarray:
    """The discharge over a crest [m^2/s per metre of crest]: the rate of the volume that has passed it
    (:class:`Overtopping`), central differences over the outputs (never negative: each particle counts
    once).  Shared by tsunami-bowl's barrier and a user's sea wall in composite-beach."""
    t, v = np.asarray(t, dtype=float), np.asarray(volume, dtype=float)
    return np.gradient(v, t) if len(t) > 1 else np.zeros_like(v)


# ---------------------------------------------------------------------------- measuring a run
def wall_reading(x: np.ndarray, sc: Scene, cfg: FlumeNumerics) -> tuple[float, float]:
    """(sheet, highest fluid) at the wall face above the still-water level, from the fluid's positions
    (:func:`wall_runup` over 2 dx seaward of the face to dx behind it, unless the spec gives a window)."""
    spec, dx = sc.spec, cfg.dx
    lo, hi = spec.wall_window or (spec.wall_x - 2.0 * dx, spec.wall_x + dx)
    sheet, top = wall_runup(x, lo, hi, sc.dz, SUPPORT * cfg.h)
    return sheet - spec.level, top - spec.level


class Probe:
    """The measurements of one output as a dict row (collected in one list by :func:`run_flume`)."""

    def __init__(self, sim: Simulation, sc: Scene, cfg: FlumeNumerics):
        self.sim, self.sc, self.cfg = sim, sc, cfg
        self.fluid = sim.pa.kind == FLUID
        self.level = sc.spec.level
        spec = sc.spec
        vol0 = sim.pa.m[self.fluid] / cfg.rho0
        self.over = Overtopping(vol0, *spec.crest) if spec.crest else None
        if spec.crest:
            self.crest_window = (wet_end(spec.bed, spec.level, spec.x_paddle) - SUPPORT * cfg.h, spec.crest[1])
        self.z_top = float(spec.bed[-1, 1])
        # the contact line and the tongue tip at rest (a dict: checkpointed with the rows)
        self.memo = {"z_shore": None, "z_tip": None}
        near_bed = ~self.fluid & ~sc.paddle
        # the bed and end wall never move: sorted once (the paddle's particles are left out)
        self.wall = SortedCloud(sim.pa.x[near_bed], sim.pa.m[near_bed] / sim.pa.rho[near_bed])
        self.gauge_x = np.array(list(spec.gauges.values()), dtype=float)
        self.gauge_zb = ground_profile(spec.bed, self.gauge_x) if self.gauge_x.size else np.zeros(0)

    def watch(self, s) -> None:
        """Between the outputs: the highest sheet and fluid at the wall face so far, with their times, in
        ``memo["wall_watch"]`` = [sheet, t_clock, top, t_clock] above the still-water level (a dict entry,
        checkpointed).  Why: a jet's top rises 2-3 m/s, so the lab's 0.05 s gauge interval reads its peak
        low (BP5 case B nested at G8, dx = 5 mm, 2026-12-21 session 18: 0.337 m on that grid against 0.343 m
        read every 0.005 s)."""
        s.to_host(["x"])
        sheet, top = wall_reading(s.pa.x[self.fluid], self.sc, self.cfg)
        w = self.memo.setdefault("wall_watch", [-math.inf, math.nan, -math.inf, math.nan])
        t = s.t + self.sc.spec.t_clock
        if sheet > w[0]:
            w[0], w[1] = sheet, t
        if top > w[2]:
            w[2], w[3] = top, t

    def row(self, s) -> dict:
        spec, cfg, dx, h = self.sc.spec, self.cfg, self.cfg.dx, self.cfg.h
        x = s.pa.x[self.fluid]
        vol = s.pa.m[self.fluid] / s.pa.rho[self.fluid]
        out = {"t": s.t, "t_clock": s.t + spec.t_clock}
        water = SortedCloud(x, vol)
        if self.gauge_x.size:   # every gauge in one compiled call
            eta = surface_elevations(self.gauge_x, self.gauge_zb, water, h, self.z_top, self.level, cfg.kernel,
                                     self.wall)
            out.update(zip(spec.gauges, eta.tolist()))
        if spec.wall_x is not None:
            # the sheet climbing the face (what composite-beach reads), and the highest fluid there,
            # detached drops too (tsunami-bowl's run-up, whose bounds were measured on it)
            out["wall"], out["wall_top"] = wall_reading(x, self.sc, self.cfg)
        if spec.beach is not None:
            xc, zc = contact_line(water, None, self.wall, None, spec.bed, *spec.beach, h, dx, cfg.kernel)
            if self.memo["z_shore"] is None:
                # the particles' water ends about a spacing below the still-water shoreline (no particle
                # fits where the water is shallower than dx): run-up is measured from this rest line
                self.memo["z_shore"] = zc
            out["shore_x"], out["runup"] = xc, zc - self.memo["z_shore"]
            xt, zt = tongue_tip(x, spec.bed, *spec.beach, h, dx)
            if self.memo.get("z_tip") is None:
                # the tip at rest lies below the still-water level too (the last particle on the bed is
                # dx/2 or more clear of the outline, and the beach rises 1:cot over its half spacing):
                # like the contact line, the tip's run-up is measured from its rest position
                self.memo["z_tip"] = zt
            out["tip_x"], out["runup_tip"] = xt, zt - self.memo["z_tip"]
        if self.over is not None:
            out["overtopped_volume"], out["landed_volume"] = self.over(x)
            # the highest water on the crest's seaward face, from the still-water shoreline, and on its top
            # (a vertical face has no contact line to follow)
            out["crest_top"] = wall_runup(x, *self.crest_window, self.sc.dz)[1] - self.level
        paddle = self.sc.paddle
        out["paddle_x"] = float(s.pa.x[paddle, 0].max()) + 0.5 * dx if paddle.any() else math.nan
        speed = np.linalg.norm(s.pa.v[self.fluid], axis=1)
        out["max_speed"] = float(speed.max())
        out["kinetic_energy"] = s.kinetic_energy()
        return out


@dataclass
class FlumeRun:
    outcome: object
    history: pd.DataFrame
    sim: Simulation
    scene: Scene
    best: tuple            # (t, Particles) at the highest run-up (or None)
    wall_watch: list | None = None   # [sheet, t, top, t] between the outputs (Probe.watch), or None


def run_flume(spec: FlumeSpec, cfg: FlumeNumerics, t_end: float, output_every: float, out_dir=None,
              vtk: bool = False, progress: bool = True, desc: str = "flume", runup_key: str = "runup",
              extra_row=None, watch_every: float = 0.0) -> FlumeRun:
    """Run the flume to t_end (the run's clock, 0 at the first paddle row), one measurement row per
    output (:meth:`Probe.row`, plus ``extra_row(sim, scene)``'s entries when given); with a wall and
    ``watch_every`` > 0 [s], the wall's run-up is also watched that often between the outputs
    (:meth:`Probe.watch`, ``FlumeRun.wall_watch``)."""
    from ._common import run_simulation

    sim, sc = make_simulation(spec, cfg)
    probe = Probe(sim, sc, cfg)
    best = {"r": -math.inf, "state": None}

    def record(s):
        row = probe.row(s)
        if extra_row is not None:
            row.update(extra_row(s, sc))
        r = row.get(runup_key, math.nan)
        if math.isfinite(r) and r > best["r"]:  # keep the state at the highest run-up for the picture
            best.update(r=r, state=(s.t, Particles(**{k: a.copy() for k, a in s.pa.arrays().items()})))
        return row

    # the rows and the measurement state a restart needs are checkpointed by run_simulation (sph run --restart)
    keep = {"best": best, "probe": probe.memo}
    if probe.over is not None:
        keep["crossed"] = probe.over.crossed
    on_step = None
    if watch_every > 0 and spec.wall_x is not None:
        due = {"t": 0.0}

        def on_step(s):
            if s.t >= due["t"]:
                probe.watch(s)
                due["t"] = s.t + watch_every
    out = run_simulation(sim, t_end, output_every, record, out_dir, vtk, progress, desc=desc, keep=keep,
                         on_step=on_step)
    history = pd.DataFrame(out.rows)
    if len(history):   # every flume case: c0 against the fastest particle the run had
        line = fast_flow(cfg.c_factor * spec.speed, history.t_clock, history.max_speed, "c_factor", cfg.c_factor)
        if line:
            print(f"{desc}: warning: {line}", file=sys.stderr)
    return FlumeRun(out, history, sim, sc, best["state"], probe.memo.get("wall_watch"))


def peak(t: np.ndarray, eta: np.ndarray) -> tuple[float, float]:
    """(max eta, time of the max) of a record, NaN-safe."""
    eta = np.asarray(eta, dtype=float)
    if not np.isfinite(eta).any():
        return math.nan, math.nan
    k = int(np.nanargmax(eta))
    return float(eta[k]), float(np.asarray(t)[k])


def parabola_peak(t: np.ndarray, eta: np.ndarray, k: int) -> tuple[float, float]:
    """(time, height) of a crest between the outputs: the vertex of the parabola through samples k-1, k, k+1
    of a record whose sample k is a local maximum (sample k itself at either end, next to a NaN, or where
    the three do not bend down)."""
    t, eta = np.asarray(t, dtype=float), np.asarray(eta, dtype=float)
    if not (0 < k < eta.size - 1 and np.isfinite(eta[k - 1:k + 2]).all()):
        return float(t[k]), float(eta[k])
    a, b, c = np.polyfit(t[k - 1:k + 2] - t[k], eta[k - 1:k + 2], 2)
    tv = -b / (2.0 * a) if a < 0 else 0.0
    return float(t[k] + tv), float(c + b * tv + a * tv * tv)


def first_peak(t: np.ndarray, eta: np.ndarray, frac: float = 0.5, min_samples: int = 3) -> tuple[float, float]:
    """(eta, t) of a record's first crest: the first local maximum in the first run of at least
    ``min_samples`` consecutive samples at or above ``frac`` x the record's maximum (the incident
    wave's crest; near a wall the reflected crest that follows can be as high: BP5 case B's lab G10
    reads 0.0533 m, where its gauge clipped, at 275.75 s and again 0.75 s later, so the record's
    maximum picks either).  The run length passes over a one-sample spike (a particle thrown up over a
    shallow gauge: 0.045 m at G9, 268.0 s, 7 s before the wave, dx = 0.04); a crest lasts about 10
    samples at the lab's 20 Hz.
    NaN-safe; a record with no such run returns its maximum."""
    t, eta = np.asarray(t, dtype=float), np.asarray(eta, dtype=float)
    if not np.isfinite(eta).any():
        return math.nan, math.nan
    above = np.concatenate([[False], eta >= frac * np.nanmax(eta), [False]])
    edges = np.flatnonzero(np.diff(above.astype(np.int8)))
    runs = [(a, b) for a, b in zip(edges[::2], edges[1::2]) if b - a >= min_samples]
    if not runs:
        return peak(t, eta)
    k, end = runs[0]
    while k + 1 < end and eta[k + 1] >= eta[k]:
        k += 1
    return float(eta[k]), float(t[k])


# A gauge record's crest is called clipped (the gauge at the top of its range) when it is held flat for at
# least CLIP_SAMPLES samples and either (a steep wave) the samples on both sides of the plateau lie more than
# CLIP_STEP x its level below it, or (a gentle one) a parabola through the CLIP_FLANK samples on each side
# peaks more than CLIP_STEP x the level above it.  A smooth crest, however broad, leaves its plateau one
# quantum at a time, and its flanks meet at its level.  BP5 case B's lab G10 holds 0.0533 m (0.175 ft) for 4
# samples on its incident crest and 7 on the reflected one, entered from 0.0415 / 0.0451 m and left to
# 0.0439 / 0.0448 m (steps of 16-22 %); case A's broad crests (G6..G9: 6-8 samples flat) step 0.0003 m (one
# 0.001 ft quantum, 3 % of their 9-10 mm) and their flanks peak at most 4.5 % above the plateau.
CLIP_SAMPLES = 3
CLIP_STEP = 0.1
CLIP_FLANK = 3


def clipped_crest(t: np.ndarray, eta: np.ndarray, t_crest: float) -> tuple[float, float, float] | None:
    """(level, t_first, t_last) of the flat plateau the crest at ``t_crest`` sits on, when that crest is
    clipped (see CLIP_SAMPLES, CLIP_STEP), else None.  A clipped crest's height is a lower bound (the wave
    rose at least that high) and its time lies within the plateau."""
    t, eta = np.asarray(t, dtype=float), np.asarray(eta, dtype=float)
    if not math.isfinite(t_crest) or len(t) < CLIP_SAMPLES + 2 * CLIP_FLANK:
        return None
    k = int(np.argmin(np.abs(t - t_crest)))
    level = eta[k]
    if not math.isfinite(level) or level <= 0:
        return None
    same = np.abs(eta - level) <= 1e-9 * abs(level)
    a, b = k, k
    while a > 0 and same[a - 1]:
        a -= 1
    while b + 1 < len(eta) and same[b + 1]:
        b += 1
    if b - a + 1 < CLIP_SAMPLES or a < CLIP_FLANK or b + CLIP_FLANK >= len(eta):
        return None
    steep = level - eta[a - 1] > CLIP_STEP * level and level - eta[b + 1] > CLIP_STEP * level
    flank = np.r_[a - CLIP_FLANK:a, b + 1:b + 1 + CLIP_FLANK]
    if not np.isfinite(eta[flank]).all():
        return None
    c2, c1, c0 = np.polyfit(t[flank] - t[k], eta[flank], 2)
    gentle = c2 < 0 and c0 - c1 * c1 / (4.0 * c2) > (1.0 + CLIP_STEP) * level
    return (float(level), float(t[a]), float(t[b])) if steep or gentle else None


# ---------------------------------------------------------------------------- preview
# the fewest spacings a wave's height spans before its heights and run-up are called unresolved: BP5 case B
# at H/dx = 1.9 (dx = 0.03) reads its gauge peaks 25 % low and its run-up 75 % low, at H/dx = 2.9 (dx = 0.02)
# 13 % and 69 %; case A at H/dx = 0.21 (quick, dx = 0.04) reads its run-up 2.5x the lab's and picks
# crests 10 s off (measured 2026-12-15 / 2026-12-19, composite-beach docstring)
RESOLVED_H_OVER_DX = 2.0


# weakly compressible SPH holds the density within about (u / c0)^2 = 1 % while c0 is at least this many times
# the fastest flow; BP5 case B's jet at the wall reached 2.6 m/s at dx = 5 mm, c0 7.1 x it (2026-12-20), and a
# user's site 2.7 m/s (c0 7.0 x it), neither warned of until session 10
SOUND_SPEED_RATIO = 10.0


def still_means(h, names, t_from: float, t_to: float) -> np.ndarray:
    """Each column ``names`` of a flume history's mean over t_from <= t <= t_to (the run's clock): a gauge's
    reading on still water, its zero (composite_beach.zero_gauges, solitary_beach.rest_readings); NaN for a
    column dry at any row there, or when no row falls there."""
    rows = h.loc[(h.t >= t_from - 1e-9) & (h.t <= t_to + 1e-9), list(names)].to_numpy(dtype=float) if len(h) \
        else np.zeros((0, len(names)))
    if rows.shape[0] == 0:
        return np.full(len(names), np.nan)
    return np.where(np.isfinite(rows).all(axis=0), np.mean(np.nan_to_num(rows), axis=0), np.nan)


def fast_flow(c0: float, t: np.ndarray, speed: np.ndarray, knob: str, value: float) -> str:
    """One warning line when the fastest particle of a run (``speed`` over ``t``) came within
    SOUND_SPEED_RATIO of the speed of sound ``c0``, else '': when, how fast, and the ``knob`` (the case's
    parameter scaling c0, now ``value``) that restores the ratio."""
    speed = np.asarray(speed, dtype=float)
    if not np.isfinite(speed).any() or np.nanmax(speed) <= 0:
        return ""
    k = int(np.nanargmax(speed))
    ratio = c0 / speed[k]
    if ratio >= SOUND_SPEED_RATIO:
        return ""
    want = value * SOUND_SPEED_RATIO / ratio
    return (f"the fastest particle reached {speed[k]:.3g} m/s at t = {float(np.asarray(t)[k]):.4g} s, and "
            f"c0 = {c0:.3g} m/s is only {ratio:.2g} x it (under {SOUND_SPEED_RATIO:g} x, the density varies "
            f"by more than 1 % there): --set {knob}={want:.3g} gives {SOUND_SPEED_RATIO:g} x")


def unresolved_wave(H: float, dx: float) -> str:
    """One warning line when the wave height ``H`` spans fewer than RESOLVED_H_OVER_DX spacings, else ''."""
    if H / dx >= RESOLVED_H_OVER_DX:
        return ""
    return (f"the wave is {H / dx:.2g} spacings high (H = {H:.3g} m, dx = {dx:g} m): under "
            f"{RESOLVED_H_OVER_DX:g}, its heights, arrival and run-up are not resolved; "
            f"dx <= {H / 6.0:.3g} m gives H/dx = 6 (solitary-beach's default, 7.5 mm for BP4's 4.5 cm wave)")


def scene_preview(spec: FlumeSpec, dx: float, h: float) -> dict:
    """The t = 0 geometry without running: the solid outline (bed, sea wall, end wall), the paddle
    face and its travel, the still-water polygon, and the gauge positions (all in m)."""
    r = spec.resolve(dx, h) if spec.depth is None else spec
    x_hi = wet_end(r.bed, r.level, r.x_paddle)
    xs = r.bed[(r.bed[:, 0] > r.x_paddle) & (r.bed[:, 0] < x_hi)]
    z_p = float(np.interp(r.x_paddle, r.bed[:, 0], r.bed[:, 1]))
    z_end = float(np.interp(x_hi, r.bed[:, 0], r.bed[:, 1])) if x_hi < r.bed[-1, 0] else r.level
    water = np.vstack([[r.x_paddle, r.level], [r.x_paddle, z_p], xs, [x_hi, min(z_end, r.level)], [x_hi, r.level]])
    lo, hi = r.wave.extent() if r.wave is not None else (0.0, 0.0)
    return {"bed": r.bed.tolist(), "level": r.level, "paddle_x": r.x_paddle,
            "paddle_travel": [r.x_paddle + lo, r.x_paddle + hi], "water": water.tolist(),
            "gauges": dict(r.gauges), "wall_x": r.wall_x, "crest": list(r.crest) if r.crest else None,
            "depth": r.depth, "solitary": list(r.solitary) if r.solitary else None}


# ---------------------------------------------------------------------------- propagation loss
def propagation_loss(cfg: FlumeNumerics, depth: float, H_over_d: float, distance_d: float = 12.0,
                     gauge_every_d: float = 2.0, progress: bool = False, wave: str = "initial") -> dict:
    """Height loss of a solitary wave on a flat bed, per depth travelled (issue 14: low-dissipation
    propagation).  ``wave``: "initial", an initial solitary wave (:func:`initial_solitary`, crest at
    acosh(sqrt 500) d/gamma from the offshore wall, with ``cfg``'s initial velocity if it has one, else the
    long-wave one), or a piston (:class:`GoringPaddle`) following that wave (reference.solitary.PISTON_WAVES), its
    gauges from 2 d beyond its stroke.  Gauges every ``gauge_every_d`` depths record its peak; the loss
    is minus the slope of a straight line through peak/H against distance/d (theory, a permanent form: 0),
    and the crest speed is the slope of the gauges' distance against their peak times (each the vertex of
    a parabola through the three outputs round the maximum), over sqrt(g (d + H)).  Returns the fits, the
    peaks and the run's cost."""
    from reference.solitary import celerity

    H = H_over_d * depth
    gamma = math.sqrt(0.75 * H_over_d)
    half = depth * math.acosh(math.sqrt(500.0)) / gamma    # the Boussinesq wave's half-width to 0.002 H
    c = celerity(H, depth, cfg.g)
    if wave == "initial":
        xc, kw = half, dict(solitary=(H, half), solitary_velocity=getattr(cfg, "initial_velocity", "long-wave"))
        xs = xc + depth * np.arange(gauge_every_d, distance_d + 1e-9, gauge_every_d)
        t_end = (xs[-1] - xc + 2.0 * depth) / c
    else:
        paddle = GoringPaddle(H, depth, cfg.g, wave=wave)
        xc = paddle.p.stroke
        kw = dict(wave=paddle)
        xs = xc + depth * np.arange(2.0, distance_d + 2.0 + 1e-9, gauge_every_d)
        t_end = paddle.p.t0 + (xs[-1] + 2.0 * depth) / c
    length = xs[-1] + half + 2.0 * depth   # the wave's front half fits before the end wall
    spec = FlumeSpec(bed=np.array([[0.0, 0.0], [length, 0.0]]), level=depth,
                     gauges={f"g{k}": float(x) for k, x in enumerate(xs)}, wall_height=2.0 * depth,
                     speed=math.sqrt(cfg.g * depth) * (1.0 + H_over_d), **kw)
    res = run_flume(spec, cfg, t_end, 0.05 * depth / c, progress=progress, desc="flat-decay")
    t = res.history.t.to_numpy(dtype=float)
    peaks, times = [], []
    for n in spec.gauges:
        eta = res.history[n].to_numpy(dtype=float)
        tk, ek = parabola_peak(t, eta, int(np.nanargmax(eta)))
        times.append(tk)
        peaks.append(ek)
    peaks = np.array(peaks) / H
    dist = (xs - xc) / depth
    slope, icpt = np.polyfit(dist, peaks, 1)
    speed = float(np.polyfit(np.array(times), xs - xc, 1)[0])
    return {"height_loss_per_depth": float(-slope), "celerity_over_theory": speed / c,
            "peak_first_over_H": float(peaks[0]),
            "peak_last_over_H": float(peaks[-1]), "distance_d": dist.tolist(), "peaks_over_H": peaks.tolist(),
            "n_particles": res.sim.pa.n, "n_steps": res.outcome.n_steps, "wall_time_s": res.outcome.wall_time_s,
            "status": res.outcome.status}


# ---------------------------------------------------------------------------- report helpers
def max_runup_picture(result):
    """Particles coloured by speed at the moment of maximum run-up (None if no state was kept)."""
    import tempfile

    import matplotlib.pyplot as plt

    if result.extra.get("max_runup_state") is None:
        return None
    try:  # a picture is a convenience: the numbers stand without it
        from sph.render import render_frame

        with tempfile.TemporaryDirectory() as tmp:
            img = plt.imread(render_frame(result.extra["max_runup_state"], f"{tmp}/max_runup.png", "speed",
                                          title=f"{result.case}: maximum run-up", backend="auto"))
        fig, ax = plt.subplots(figsize=(10, 4.2))
        ax.imshow(img)
        ax.set_axis_off()
        fig.tight_layout()
        return fig
    except Exception:  # noqa: BLE001
        return None


def with_picture(fig, result) -> list:
    """[fig] plus the picture at the highest run-up when one can be drawn."""
    pic = max_runup_picture(result)
    return [fig] if pic is None else [fig, pic]

