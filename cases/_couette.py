"""Transient Couette flow between two plates: the viscous force alone (paper sec. 3.2, Figs. 5-6).

Shared by ``couette-fixed`` (both plates at rest, the fluid starts at u0 and decays) and
``couette-moving`` (the plate at y = gap moves at u0 with the fluid; the profile relaxes to
u0 y / gap).  The exact problem is u_t = nu u_yy on 0 < y < gap (Batchelor 1967 sec. 4.3),
solved by scikit-fem (:func:`reference.skfem_couette.solve_couette`, the stand-in for the
paper's COMSOL) and by the Fourier series (:mod:`reference.analytic`).

Scene: a strip periodic along the plates (x), fluid layers on the lattice (k + 1/2) dx,
k = 0 .. gap/dx - 1, and ceil(2h/dx) layers of dummy wall particles beyond y = 0 and y = gap,
so the plate surfaces (where no-slip holds) lie half a spacing beyond the outer fluid layers.
The walls carry the plate velocity in ``v``; the wall pass turns it into Adami et al. (2012)
no-slip ghost velocities.  Physics: viscosity only (Morris et al. 1997, or the paper's eq. 6
kernel Laplacian), no pressure, no density update, no gravity.  Velocities stay along x, so
each layer slides rigidly and the particles never leave their y.

Time step: the viscous limit 0.125 h^2/nu (Morris et al. 1997) with the CFL and force limits
of :func:`sph.integrate.time_step`; a step forced above it (``dt=``) grows the shortest mode
until the speed check (|v| <= 2 u0: the exact solution never leaves [0, u0]) stops the run.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np
import pandas as pd

from reference.analytic import couette_fixed, couette_moving
from reference.skfem_couette import T_MIN_FRACTION, solve_couette
from sph.boundary import wall_layers
from sph.case import CaseResult, config_params
from sph.config import ConfigError, StepConfig, check_memory, param
from sph.kernels import SUPPORT
from sph.particles import FLUID, WALL, Particles, lattice
from sph.simulation import Physics, Simulation

from ._common import run_simulation

EQUATIONS = "(6)"
FORMS = ("morris", "laplacian")
DEFAULT_LAYERS = 40          # fluid layers across the gap when dx = 0
MIN_LAYERS = 8               # fewer and the walls' kernel supports overlap across the gap
SKIN = 0.15                  # Verlet skin / h (Simulation's default), sizes the periodic strip
N_OUTPUTS = 4                # profiles at t_end and three earlier times (default output_every)
RHO0 = 1000.0                # any density: the viscous acceleration depends on nu only
JITTER_SEED = 12345          # fixed, so a jittered run is reproducible


@dataclass(frozen=True)
class CouetteConfig(StepConfig):
    gap: float = param(1e-3, positive=True, help="plate separation [m]")
    nu: float = param(1e-6, positive=True, help="kinematic viscosity [m^2/s] (water 1e-6)")
    u0: float = param(1e-3, positive=True, help="initial fluid speed along the plates [m/s]")
    t_end: float = param(0.25, positive=True, help="end time [s] (default 0.25 gap^2/nu)")
    dx: float = param(0.0, nonnegative=True, help=f"particle spacing [m]; 0 = gap/{DEFAULT_LAYERS}")
    viscosity: str = param("morris", choices=FORMS, help="viscous term: Morris 1997 or eq. (6) kernel Laplacian")
    compare: bool = param(True, help="also run the other viscosity form and report its errors")
    jitter: float = param(0.0, nonnegative=True, max=0.4,
                          help="random offset of the fluid particles, fraction of dx (a disordered start)")
    eta2: float = param(1e-6, positive=True, max=0.1,
                        help="Morris regulariser eta^2/h^2 (Morris 1997 used 0.01: nu ~1.4 % low at h/dx = 2)")

    @property
    def spacing(self) -> float:
        """The particle spacing actually used [m]."""
        return self.dx if self.dx > 0 else self.gap / DEFAULT_LAYERS

    @property
    def h(self) -> float:
        return self.h_factor * self.spacing

    @property
    def n_layers(self) -> int:
        return int(round(self.gap / self.spacing))

    @property
    def output_interval(self) -> float:
        return self.output_every if self.output_every > 0 else self.t_end / N_OUTPUTS

    def output_times(self) -> np.ndarray:
        """The times Simulation.run calls back at (after t = 0): multiples of the interval, and t_end."""
        k = np.arange(1, int(self.t_end / self.output_interval + 1e-9) + 1) * self.output_interval
        return np.append(k[k < self.t_end * (1 - 1e-12)], self.t_end)

    @property
    def dt_viscous(self) -> float:
        """The viscous time-step limit 0.125 h^2/nu (Morris, Fox & Zhu 1997)."""
        return 0.125 * self.h**2 / self.nu

    def check(self):
        n = self.gap / self.spacing
        if abs(n - round(n)) > 1e-6 * n:
            raise ConfigError(f"parameter 'dx' ({self.dx:g} m) must divide gap ({self.gap:g} m) into whole layers "
                              f"(gap/dx = {n:.6g})")
        if round(n) < MIN_LAYERS:
            raise ConfigError(f"parameter 'gap' ({self.gap:g} m) must hold at least {MIN_LAYERS} particle layers "
                              f"of dx = {self.spacing:g} m (it holds {n:.3g})")
        t_min = T_MIN_FRACTION * self.gap**2 / self.nu
        t_first = float(self.output_times()[0])
        if t_first < t_min:
            what = "output_every" if self.output_every > 0 else "t_end"
            raise ConfigError(f"parameter '{what}': the first output time {t_first:.4g} s is earlier than "
                              f"{T_MIN_FRACTION:g} gap^2/nu = {t_min:.4g} s, where the reference is not "
                              f"yet accurate to 1e-4 u0")
        check_memory(self._strip_columns() * (n + 2 * wall_layers(self.h, self.spacing)), 2)

    def _strip_columns(self) -> int:
        # a periodic axis must hold three cells of the neighbour cut-off (support + skin)
        return int(math.ceil(3.0 * (SUPPORT + SKIN) * self.h / self.spacing * (1 + 1e-9)))

    @property
    def strip_width(self) -> float:
        """Length of the periodic strip along the plates [m]."""
        return self._strip_columns() * self.spacing

    @classmethod
    def quick(cls):
        return cls(dx=5e-5)


def build(cfg: CouetteConfig, moving: bool) -> Particles:
    """Fluid at u0 between a wall at rest below y = 0 and one above y = gap (at u0 if ``moving``)."""
    dx = cfg.spacing
    width = cfg.strip_width
    nl = wall_layers(cfg.h, dx)
    fluid = lattice((0.0, 0.0), (width, cfg.gap), dx)
    if cfg.jitter > 0:
        rng = np.random.default_rng(JITTER_SEED)
        fluid = fluid + rng.uniform(-cfg.jitter, cfg.jitter, fluid.shape) * dx
        fluid[:, 0] %= width
    bottom = lattice((0.0, -nl * dx), (width, 0.0), dx)
    top = lattice((0.0, cfg.gap), (width, cfg.gap + nl * dx), dx)
    v_fluid = np.zeros_like(fluid)
    v_fluid[:, 0] = cfg.u0
    v_top = np.zeros_like(top)
    v_top[:, 0] = cfg.u0 if moving else 0.0
    m = RHO0 * dx * dx
    return Particles.concat(
        Particles(x=fluid, v=v_fluid, m=m, rho=RHO0, kind=FLUID),
        Particles(x=bottom, v=np.zeros_like(bottom), m=m, rho=RHO0, kind=WALL),
        Particles(x=top, v=v_top, m=m, rho=RHO0, kind=WALL),
    )


def _simulate(cfg: CouetteConfig, form: str, moving: bool, out_dir, vtk, progress, desc):
    """One SPH run with viscosity ``form``; returns (outcome, recorded (t, y, u) arrays, n particles)."""
    pa = build(cfg, moving)
    dx = cfg.spacing
    t_wall = (wall_layers(cfg.h, dx) + 1) * dx
    # Model no more than the scene needs: no pressure (c0 = 0), no density update, no gravity.
    ph = Physics(h=cfg.h, kernel=cfg.kernel, rho0=RHO0, density="fixed", pressure=False,
                 viscosity=form, nu=cfg.nu, eta2=cfg.eta2, v_limit=2.0 * cfg.u0)
    sim = Simulation(pa, ph, lo=(0.0, -t_wall), hi=(cfg.strip_width, cfg.gap + t_wall), periodic=(True, False),
                     cfl=cfg.cfl, dt=cfg.dt, skin=SKIN)
    fluid = pa.kind == FLUID
    rec = {"t": [], "y": [], "u": []}

    def record(s):
        if s.t <= 0.0:
            return
        rec["t"].append(s.t)
        rec["y"].append(s.pa.x[fluid, 1].copy())
        rec["u"].append(s.pa.v[fluid, 0].copy())

    out = run_simulation(sim, cfg.t_end, cfg.output_interval, record, out_dir, vtk, progress, desc=desc)
    return out, {k: np.array(v) for k, v in rec.items()}, pa.n


def _layer_table(cfg, rec):
    """Per-layer means of the recorded particles: t, y, u_sph, u_sph_std (one row per layer and time)."""
    dx = cfg.spacing
    rows = []
    for t, y, u in zip(rec["t"], rec["y"], rec["u"]):
        layer = np.clip(np.floor(y / dx).astype(int), 0, cfg.n_layers - 1)
        cnt = np.bincount(layer, minlength=cfg.n_layers)
        y_m = np.bincount(layer, y, cfg.n_layers) / cnt
        u_m = np.bincount(layer, u, cfg.n_layers) / cnt
        u_s = np.sqrt(np.maximum(np.bincount(layer, u * u, cfg.n_layers) / cnt - u_m**2, 0.0))
        rows.append(pd.DataFrame({"t": t, "y": y_m, "u_sph": u_m, "u_sph_std": u_s}))
    return pd.concat(rows, ignore_index=True)


def _errors(cfg, rec, moving):
    """Errors of every recorded particle against the FE reference at its own y, relative to u0."""
    y = rec["y"][0]
    u_ref = solve_couette(y, rec["t"], cfg.u0, cfg.gap, cfg.nu, moving)     # (n_t, n_fluid)
    e = (rec["u"] - u_ref) / cfg.u0
    per_t = pd.DataFrame({"t": rec["t"], "l2_rel_error": np.sqrt(np.mean(e * e, axis=1)),
                          "linf_rel_error": np.max(np.abs(e), axis=1)})
    return float(np.sqrt(np.mean(e * e))), float(np.max(np.abs(e))), per_t


def run_couette(cfg: CouetteConfig, name: str, moving: bool, out_dir=None, vtk: bool = False,
                progress: bool = True) -> CaseResult:
    t0 = time.perf_counter()
    forms = [cfg.viscosity] + ([f for f in FORMS if f != cfg.viscosity] if cfg.compare else [])
    runs = {}
    for k, form in enumerate(forms):
        t_form = time.perf_counter()
        out, rec, n_particles = _simulate(cfg, form, moving, out_dir if k == 0 else None, vtk and k == 0, progress,
                                f"{name} ({form})")
        runs[form] = (out, rec, time.perf_counter() - t_form)
    main_out, main_rec, _ = runs[cfg.viscosity]
    series_fn = couette_moving if moving else couette_fixed

    metrics = {"n_layers": cfg.n_layers, "dt_viscous_limit": cfg.dt_viscous,
               "dt_max": main_out.stats.dt_max, "n_outputs": len(main_rec["t"])}
    series = {}
    if len(main_rec["t"]):
        prof = _layer_table(cfg, main_rec)
        # rows run over layers within each time; particles keep their y, so one FE solve serves all
        y_layers = prof.y.to_numpy()[: cfg.n_layers]
        prof["u_ref"] = solve_couette(y_layers, main_rec["t"], cfg.u0, cfg.gap, cfg.nu, moving).ravel()
        prof["u_series"] = series_fn(prof.y.to_numpy(), prof.t.to_numpy(), cfg.u0, cfg.gap, cfg.nu)
        series["profiles.csv"] = prof
        metrics["ref_vs_series_max"] = float(np.max(np.abs(prof.u_ref - prof.u_series)) / cfg.u0)
    per_time = []
    for form, (out, rec, secs) in runs.items():
        metrics[f"sph_time_s_{form}"] = secs
        if out.status != "ok":
            continue
        l2, linf, per_t = _errors(cfg, rec, moving)
        metrics[f"l2_rel_error_{form}"] = l2
        metrics[f"linf_rel_error_{form}"] = linf
        per_time.append(per_t.assign(viscosity=form))
        if form != cfg.viscosity and "profiles.csv" in series:
            series["profiles.csv"][f"u_sph_{form}"] = _layer_table(cfg, rec).u_sph.to_numpy()
    if main_out.status == "ok":
        metrics["l2_rel_error"] = metrics[f"l2_rel_error_{cfg.viscosity}"]
        metrics["linf_rel_error"] = metrics[f"linf_rel_error_{cfg.viscosity}"]
    if per_time:
        series["errors.csv"] = pd.concat(per_time, ignore_index=True)
    res = CaseResult(name, main_out.status,
                     config_params(cfg, dx=cfg.spacing, h=cfg.h, strip_width=cfg.strip_width, moving=moving),
                     n_particles, main_out.n_steps, time.perf_counter() - t0, metrics, series, main_out.reason)
    if out_dir is not None:
        res.write(out_dir)
    return res


def couette_sweep(cfg_cls) -> dict:
    """Accuracy against cost: both forms at three spacings (halving), and the Laplacian form on a
    jittered start (disordered particles)."""
    gap = cfg_cls().gap
    return dict(metric="l2_rel_error",
                dx=tuple(gap / n for n in (20, 40, 80)),
                quick_dx=tuple(gap / n for n in (10, 20, 40)),
                variants={"Morris 1997": {"viscosity": "morris", "compare": False},
                          "eq. (6) Laplacian": {"viscosity": "laplacian", "compare": False},
                          "Morris, jitter 0.1 dx": {"viscosity": "morris", "compare": False, "jitter": 0.1},
                          "eq. (6), jitter 0.1 dx": {"viscosity": "laplacian", "compare": False, "jitter": 0.1}},
                order=1.0)


def plot_couette(result: CaseResult, title: str):
    """Profiles u(y) at the output times (reference lines, SPH markers) and the error at each time."""
    import matplotlib.pyplot as plt

    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(10, 3.8))
    prof = result.series.get("profiles.csv")
    form = result.params["viscosity"]
    other = [f for f in FORMS if f != form][0]
    if prof is not None:
        gap, u0 = result.params["gap"], result.params["u0"]
        for k, (t, g) in enumerate(prof.groupby("t")):
            c = f"C{k}"
            ax.plot(g.u_ref / u0, g.y / gap, "-", color=c, lw=1.5, label=f"scikit-fem, t = {t:.3g} s")
            ax.plot(g.u_sph / u0, g.y / gap, "o", color=c, ms=3, label=f"SPH {form}" if k == 0 else None)
            if f"u_sph_{other}" in g:
                ax.plot(g[f"u_sph_{other}"] / u0, g.y / gap, "x", color=c, ms=3,
                        label=f"SPH {other}" if k == 0 else None)
        ax.set_xlabel("u / u0")
        ax.set_ylabel("y / gap (from the fixed plate)")
        ax.legend(fontsize=7)
    ax.set_title(f"Couette flow, {title}")
    err = result.series.get("errors.csv")
    if err is not None:
        for f, g in err.groupby("viscosity"):
            ax2.semilogy(g.t, g.l2_rel_error, "o-", label=f"{f}: L2")
            ax2.semilogy(g.t, g.linf_rel_error, "s--", mfc="none", label=f"{f}: Linf")
        ax2.set_xlabel("t [s]")
        ax2.set_ylabel("error / u0")
        ax2.legend(fontsize=7)
    ax2.set_title(f"dx = gap/{result.metrics.get('n_layers', '?')}")
    fig.tight_layout()
    return fig
