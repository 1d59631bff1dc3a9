"""A square of liquid that surface tension alone pulls into a circle (paper sec. 3.3, Fig. 8).

A 2D square drop of side ``side`` in a void, no gravity, no walls: Tait pressure, Morris
viscosity, continuity density, and colour-field surface tension (sph.terms.surface_tension)
with ``curvature=divergence`` (CSF, Brackbill et al. 1992, Morris 2000) or
``curvature=laplacian`` (the paper's eq. 8).  Checked beyond the shape:

* Laplace's law: at rest the pressure inside is sigma / R in 2D (ambient 0), R = sqrt(A / pi)
  from the drop's area A = sum m / rho; ``laplace_dp`` is the mean pressure of the particles
  within R/2 of the centre;
* spurious currents: colour-field methods never reach rest exactly; ``parasitic_speed_max``
  is the largest speed at t_end, and ``parasitic_capillary_number`` = mu u / sigma;
* relaxation: ``ke_end_over_peak``, the kinetic energy at t_end over its peak (at the outputs);
* the shape: ``radius_std_rel`` = std / mean of the distance from the centre of the outer row
  (colour below SURFACE_COLOUR; a flat edge row has c = 0.69, the next 0.93).
* averaged over the last N_AVERAGE capillary times (``rel_error_laplace_avg``,
  ``radius_std_rel_avg``): the Laplace pressure and the radius spread are time means of the
  outputs in [t_end - 3 t_c, t_end], the theory sigma / R with the time mean of R, so a value
  read at one instant of a residual oscillation cannot flatter or spoil the result.  The
  ``_avg`` metrics are the bounded ones; the t_end readings are kept beside them.

What the bounds verify: Laplace's law and the shape for the CSF divergence curvature
(``curvature=divergence``, Brackbill et al. 1992), the default.  The paper's eq. (8) form,
kappa from lap(c) (``curvature=laplacian``), is biased on a free surface (it carries an
O(sigma / h) surface pressure independent of the curvature): it is reported, not verified.

Scales.  Capillary time t_c = sqrt(rho R^3 / sigma), capillary speed u_c = R / t_c =
sqrt(sigma / (rho R)), Ohnesorge number Oh = mu / sqrt(rho sigma R) = nu / (R u_c).  The
defaults (a 1 mm square of a viscous liquid, sigma of water, nu = 1e-4 m^2/s) give Oh ~ 0.5:
the drop is near critical damping and settles within a few t_c; t_end = 0.02 s ~ 12.7 t_c.
The sound speed is c0 = c_factor u_c, so the Laplace pressure compresses the drop by
rho/rho0 - 1 = 1 / c_factor^2 (c0^2 >> sigma / (rho R)) and c0 exceeds the capillary flow
speeds by c_factor.  The time step is the least of the acoustic, force, viscous and capillary
limits, the last 0.25 sqrt(rho h^3 / (2 pi sigma)) (Brackbill 1992, Morris 2000).  With
c0 = c_factor u_c the ratio of the capillary to the acoustic limit is c_factor sqrt(h / (2 pi R))
(1.7 at the quick spacing, 1.2 at the default): the acoustic limit binds whenever c0 is high
enough for the Laplace pressure.

Choices this case measured (the numbers are in the issue 5 notes):

* delta-SPH is off by default.  The Molteni-Colagrossi diffusion (without a renormalised
  gradient) smooths the density rise across the surface band that holds the Laplace pressure;
  the surface tension then keeps pushing against it and the band drifts into pairs: with
  delta = 0.1 the default run clumps and diverges at t ~ 2.3 t_c.
* n_threshold = 0.05 (force ramped in from 0.05 / h to 0.1 / h): at 0.01-0.02 the normals of the
  disordered interior (|n| h up to ~0.05) get curvature and the quick run is 17 % to 135 % off
  Laplace or clumps.
* the laplacian option (paper eq. 8) is reported beside the CSF: on a free surface lap c
  carries an O(sigma / h) inward "surface pressure" that does not depend on the curvature, so
  its Laplace pressure grows like R / h under refinement and it needs a large Oh to stay stable.

Stability is watched at every output: ``min_pair_distance_rel`` (closest pair over dx, over the
run: clumping; ``clumping_index`` is its inverse) and ``n_ejected`` (particles farther than
R + 2h from the centre at t_end).  ``stability_map`` charts stable / clumping / diverged over Oh.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pandas as pd
from scipy.spatial import cKDTree

from sph.case import CaseResult, config_params
from sph.config import ConfigError, StepConfig, check_memory, or_default, param
from sph.particles import FLUID, Particles, lattice
from sph.simulation import Physics, Simulation
from sph.terms.surface_tension import capillary_dt, make_surface_tension_hook

from ._common import main, run_simulation

NAME = "surface-tension-square"
DESCRIPTION = "square drop -> circle under colour-field surface tension: Laplace pressure, spurious currents"
EQUATIONS = "(4), (5), (7); (8) reported, biased on a free surface"
#: free surface: the report shows the particles coloured by speed at key times (reports/build.py)
MEDIA = True

SURFACE_COLOUR = 0.8  # a particle is on the drop's outer row when its colour is below this (flat row: 0.69)
CORE_FRACTION = 0.5   # Laplace pressure: mean over particles within CORE_FRACTION * R of the centre
N_AVERAGE = 3.0       # averaged metrics: over the last N_AVERAGE capillary times of the run


@dataclass(frozen=True)
class Config(StepConfig):
    side: float = param(1.0e-3, positive=True, help="side of the initial square [m]")
    sigma: float = param(0.0728, positive=True, help="surface tension [N/m]")
    rho0: float = param(1000.0, positive=True, help="reference density [kg/m^3]")
    nu: float = param(1.0e-4, positive=True, help="kinematic viscosity [m^2/s] (Morris form)")
    curvature: str = param("divergence", choices=("divergence", "laplacian"),
                           help="curvature: -div(n/|n|) (CSF) or the paper's eq. 8 lap(c)")
    c_factor: float = param(10.0, min=3.0, max=100.0, help="c0 = c_factor sqrt(sigma / (rho0 R))")
    delta: float = param(0.0, nonnegative=True, max=1.0, help="delta-SPH coefficient (off: see the module docstring)")
    n_threshold: float = param(0.05, positive=True, max=1.0,
                               help="|grad c| threshold in units of 1/h (force ramps in up to twice it)")
    dx: float = param(2.5e-5, positive=True, help="particle spacing [m]")
    t_end: float = param(0.02, positive=True, help="end time [s] (default ~12.7 capillary times)")
    output_every: float = param(0.0, nonnegative=True, help="output interval [s] (0 = t_end / 200)")

    def check(self):
        if self.side < 8 * self.dx:
            raise ConfigError(f"parameter 'dx' ({self.dx:g} m) must be at most side/8 "
                              f"({self.side / 8:g} m): the drop needs an interior beyond its surface band")
        if self.output_every > self.t_end:
            raise ConfigError(f"parameter 'output_every' ({self.output_every:g} s) exceeds t_end "
                              f"({self.t_end:g} s)")
        check_memory((self.side / self.dx) ** 2, 2)

    @classmethod
    def quick(cls):
        return cls(dx=5.0e-5, t_end=0.016)

    # derived scales (R of the initial square's area; the drop compresses by ~1/c_factor^2)
    @property
    def radius(self) -> float:
        return self.side / math.sqrt(math.pi)

    @property
    def capillary_speed(self) -> float:
        return math.sqrt(self.sigma / (self.rho0 * self.radius))

    @property
    def capillary_time(self) -> float:
        return math.sqrt(self.rho0 * self.radius**3 / self.sigma)

    @property
    def ohnesorge(self) -> float:
        return self.nu / (self.radius * self.capillary_speed)

    @property
    def c0(self) -> float:
        return self.c_factor * self.capillary_speed


class _CapillarySimulation(Simulation):
    """The core's adaptive step with the capillary limit added (a fixed ``dt`` still overrides)."""

    def __init__(self, *args, dt_capillary: float, **kw):
        super().__init__(*args, **kw)
        self.dt_capillary = dt_capillary

    def stable_dt(self):
        dt, limit = super().stable_dt()
        if limit != "fixed" and self.dt_capillary < dt:
            return self.dt_capillary, "capillary"
        return dt, limit


def build(cfg: Config) -> Particles:
    half = 0.5 * cfg.side
    x = lattice((-half, -half), (half, half), cfg.dx)
    return Particles(x=x, v=np.zeros_like(x), m=cfg.rho0 * cfg.dx**2, rho=cfg.rho0, kind=FLUID)


def shape(x, m, rho, v, p, c):
    """Drop diagnostics: centre, R from the area, radii of the outer row, core pressure, energy."""
    centre = np.average(x, axis=0, weights=m)
    area = float(np.sum(m / rho))
    radius_area = math.sqrt(area / math.pi)
    r = np.linalg.norm(x - centre, axis=1)
    outer = r[c < SURFACE_COLOUR]
    core = r < CORE_FRACTION * radius_area
    return dict(centre=centre, radius_area=radius_area, r=r,
                radius_mean=float(outer.mean()) if outer.size else math.nan,
                radius_std=float(outer.std()) if outer.size else math.nan,
                p_inside=float(p[core].mean()) if np.any(core) else math.nan,
                kinetic_energy=float(0.5 * np.sum(m * np.sum(v * v, axis=1))))


def make_simulation(cfg: Config):
    """(sim, hook): the square, Tait + Morris viscosity + continuity, and the surface tension hook."""
    pa = build(cfg)
    h = cfg.h
    ph = Physics(h=h, kernel=cfg.kernel, rho0=cfg.rho0, c0=cfg.c0, density="continuity", delta=cfg.delta,
                 viscosity="morris", nu=cfg.nu, v_limit=cfg.c0)
    hook = make_surface_tension_hook(pa.n, 2, cfg.kernel, cfg.curvature, cfg.sigma, h, cfg.n_threshold)
    box = 2.0 * cfg.side  # room for an ejected particle to be seen before it leaves the domain
    dt_cap = capillary_dt(h, cfg.rho0, cfg.sigma)
    sim = _CapillarySimulation(pa, ph, (-box, -box), (box, box), force_hooks=[hook], cfl=cfg.cfl,
                               dt=cfg.dt, dt_capillary=dt_cap)
    return sim, hook


def run(cfg: Config, out_dir=None, vtk: bool = False, progress: bool = True) -> CaseResult:
    sim, hook = make_simulation(cfg)
    pa, h = sim.pa, cfg.h
    output_every = or_default(cfg.output_every, cfg.t_end / 200)
    hist = {k: [] for k in ("t", "radius_mean", "radius_std", "p_inside", "kinetic_energy", "radius_area",
                            "max_speed", "min_pair_distance")}

    def record(s):
        d = shape(s.pa.x, s.pa.m, s.pa.rho, s.pa.v, s.pa.p, hook.colour)
        pair, _ = cKDTree(s.pa.x).query(s.pa.x, k=2)
        for k in ("radius_mean", "radius_std", "p_inside", "kinetic_energy", "radius_area"):
            hist[k].append(d[k])
        hist["t"].append(s.t)
        hist["max_speed"].append(float(np.linalg.norm(s.pa.v, axis=1).max()))
        hist["min_pair_distance"].append(float(pair[:, 1].min()))

    def vtk_fields(s):
        return {"colour": hook.colour.copy(), "curvature": hook.implied_curvature(),
                "grad_colour": np.linalg.norm(hook.normal, axis=1)}

    x0 = pa.x.copy()
    out = run_simulation(sim, cfg.t_end, output_every, record, out_dir, vtk, progress, desc=NAME,
                         vtk_extra=vtk_fields)
    df = pd.DataFrame(hist)
    d = shape(pa.x, pa.m, pa.rho, pa.v, pa.p, hook.colour)
    theory = cfg.sigma / d["radius_area"]
    ke = df.kinetic_energy.to_numpy()
    last = df.t.to_numpy() >= cfg.t_end - N_AVERAGE * cfg.capillary_time * (1 + 1e-9)
    r_avg = float(df.radius_area[last].mean())
    p_avg = float(df.p_inside[last].mean())
    theory_avg = cfg.sigma / r_avg
    speed_end = float(np.linalg.norm(pa.v, axis=1).max())
    metrics = {
        "radius_std_rel": d["radius_std"] / d["radius_mean"],
        "radius_std_rel_initial": float(df.radius_std.iloc[0] / df.radius_mean.iloc[0]),
        "radius_area": d["radius_area"],
        "radius_mean": d["radius_mean"],
        "laplace_dp": d["p_inside"],
        "laplace_dp_theory": theory,
        "rel_error_laplace": abs(d["p_inside"] - theory) / theory,
        "laplace_dp_avg": p_avg,
        "rel_error_laplace_avg": abs(p_avg - theory_avg) / theory_avg,
        "laplace_bias_avg": (p_avg - theory_avg) / theory_avg,
        "radius_std_rel_avg": float((df.radius_std[last] / df.radius_mean[last]).mean()),
        "t_average_s": N_AVERAGE * cfg.capillary_time,
        "parasitic_speed_max": speed_end,
        "parasitic_capillary_number": speed_end * cfg.rho0 * cfg.nu / cfg.sigma,
        "kinetic_energy_peak": float(ke.max()),
        "kinetic_energy_end": float(ke[-1]),
        "ke_end_over_peak": float(ke[-1] / ke.max()) if ke.max() > 0 else math.nan,
        "min_pair_distance_rel": float(df.min_pair_distance.min() / cfg.dx),
        "clumping_index": float(cfg.dx / max(df.min_pair_distance.min(), 1e-300)),
        "n_ejected": int(np.sum(d["r"] > d["radius_area"] + 2 * h)),
        "centre_drift_rel": float(np.linalg.norm(d["centre"] - np.average(x0, axis=0, weights=pa.m))
                                  / d["radius_area"]),
        "t_capillary": cfg.capillary_time,
        "t_end_over_t_capillary": cfg.t_end / cfg.capillary_time,
        "ohnesorge": cfg.ohnesorge,
        "dt_capillary": sim.dt_capillary,
        "dt_min": sim.stats.dt_min if math.isfinite(sim.stats.dt_min) else 0.0,
        "dt_max": sim.stats.dt_max,
        "n_surface_end": int(np.sum(hook.colour < SURFACE_COLOUR)),
    }
    for name, count in sim.stats.dt_limit_counts.items():
        metrics[f"dt_steps_{name}"] = count
    series = {"shape.csv": df}
    res = CaseResult(NAME, out.status, config_params(cfg, h=h, c0=cfg.c0, radius=cfg.radius,
                                                  output_interval=output_every), pa.n,
                     out.n_steps, out.wall_time_s, metrics, series, out.reason,
                     extra={"x0": x0, "x": pa.x.copy(), "p": pa.p.copy()})
    if out_dir is not None:
        res.write(out_dir)
    return res


def plot(result: CaseResult):
    import matplotlib.pyplot as plt

    df = result.series["shape.csv"]
    m = result.metrics
    fig, axes = plt.subplots(1, 3, figsize=(12, 3.8))
    ax = axes[0]
    ex = result.extra
    if "x0" in ex:
        ax.plot(ex["x0"][:, 0] * 1e3, ex["x0"][:, 1] * 1e3, ".", ms=1.5, color="0.7", label="t = 0")
        sc = ax.scatter(ex["x"][:, 0] * 1e3, ex["x"][:, 1] * 1e3, c=ex["p"], s=3, cmap="viridis")
        fig.colorbar(sc, ax=ax, label="p [Pa]")
    ax.set_aspect("equal")
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm]")
    ax.set_title(f"{result.params.get('curvature', '')}: t_end = {df.t.iloc[-1]:.3g} s")
    ax = axes[1]
    ax.plot(df.t, df.p_inside, label="SPH, core mean")
    ax.axhline(m["laplace_dp_theory"], color="k", ls="--", label="sigma / R")
    ax.axvspan(df.t.iloc[-1] - m.get("t_average_s", 0.0), df.t.iloc[-1], color="0.9",
               label=f"averaged ({N_AVERAGE:g} t_c)")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("p inside [Pa]")
    ax.set_title(f"Laplace: error {m.get('rel_error_laplace_avg', math.nan):.1%} (mean of the last "
                 f"{N_AVERAGE:g} t_c)", fontsize=9)
    ax.legend(fontsize=8)
    ax = axes[2]
    ax.semilogy(df.t, df.radius_std / df.radius_mean, label="radius std / mean")
    moving = df.kinetic_energy > 0  # t = 0 starts at rest
    ax.semilogy(df.t[moving], df.kinetic_energy[moving] / df.kinetic_energy.max(), label="KE / peak")
    ax.set_xlabel("t [s]")
    ax.legend(fontsize=8)
    ax.set_title("shape and relaxation")
    fig.tight_layout()
    return fig


def stability_map(quick: bool) -> dict:
    """Stable / noisy / diverged over the Ohnesorge number (set through nu, so t_end stays ~10 t_c)
    for both curvature options; "noisy" = ran to t_end but some pair came closer than the
    min_pair_distance_rel bound of thresholds.toml (clumping), which the report reads: a case names
    it, never imports it."""
    cfg = Config.quick() if quick else Config()
    nu_per_oh = cfg.radius * cfg.capillary_speed
    return dict(title=f"{NAME}: Ohnesorge number at dx = side/{cfg.side / cfg.dx:.0f}, t_end = "
                      f"{cfg.t_end / cfg.capillary_time:.0f} t_c",
                x_param="nu", x_label="Oh = nu / sqrt(sigma R / rho)", x_values=(0.03, 0.05, 0.1, 0.25, 0.5, 1.0, 2.5),
                y_label="curvature", y_values={"divergence (CSF)": {"curvature": "divergence"},
                                               "laplacian (eq. 8)": {"curvature": "laplacian"}},
                noise_metric="min_pair_distance_rel", noise_bound_from=dict(case=NAME, metric="min_pair_distance_rel"), base={},
                x_to_overrides=lambda oh: {"nu": oh * nu_per_oh})


SWEEP = dict(
    metric="rel_error_laplace_avg",
    dx=(5.0e-5, 3.333e-5, 2.5e-5),
    quick_dx=(1.0e-4, 6.667e-5, 5.0e-5),
    # the laplacian option diverges at the default Oh ~ 0.5; at Oh ~ 2.5 it runs on coarse spacings
    variants={"divergence (CSF)": {"curvature": "divergence"},
              "laplacian (eq. 8)": {"curvature": "laplacian"},
              "laplacian (eq. 8), nu x 5": {"curvature": "laplacian", "nu": 5.0e-4},
              "divergence (CSF), nu x 5": {"curvature": "divergence", "nu": 5.0e-4}},
    order=1.0,  # one-sided (surface-band) first-order curvature; observed ~1.9 over side/10..side/40
)


if __name__ == "__main__":
    raise SystemExit(main(__name__))
