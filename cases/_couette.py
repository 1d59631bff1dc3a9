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

Errors are given two ways: over u0 (``l2_rel_error_<form>``, ``linf_rel_error_<form>``) and over
the reference's own peak max|u_ref(t)| at each output time, the worst time counting
(``l2_error_over_peak_<form>``, ``linf_error_over_peak_<form>``).  The second is what the error is
worth: with both plates fixed the flow has decayed to about 0.1 u0 by the default t_end.
The reference refines itself until accurate at the requested times (``ref_error_estimate``, over
u0), so no output time is refused because of it.

Accuracy (errors relative to u0, Wendland C2, h = 2 dx):

* Morris's regulariser eta^2 = 0.01 h^2 weakens the nearest pairs (r = dx: r^2/(r^2 + eta^2) =
  1/1.04) and makes nu act 1.5 % low at every spacing, an error floor of ~0.4 %; the cases use
  eta^2 = 1e-6 h^2 (particles never come closer than ~0.2 dx here).  What is left of the lattice
  error (nu 0.08 % low) stays below the first-order error of the wall extrapolation down to about
  gap/80, and is what flattens the convergence beyond.
* The eq. (6) kernel-Laplacian sum is 1.2 % high on the lattice (nu acts 1.2 % high): its error
  stalls near 0.2 %; its Laplacian changes sign inside the support, so on disordered particles
  (or with the cubic spline at h/dx = 1.5) it is anti-diffusive and diverges at any dt.

Time step: the viscous limit 0.125 h^2/nu (Morris et al. 1997) with the CFL and force limits
of :func:`sph.integrate.time_step`.  Measured stability (forced dt): Morris up to ~2.35 x that
limit, eq. (6) up to ~6 x; beyond, the shortest mode grows until the speed check (|v| <= 2 u0:
the exact solution never leaves [0, u0]) stops the run as diverged.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np
import pandas as pd

from reference.analytic import couette_fixed, couette_moving
from reference.skfem_couette import couette_reference
from sph.boundary import wall_layers
from sph.case import CaseResult, config_params
from sph.config import ConfigError, StepConfig, check_memory, or_default, param
from sph.kernels import SUPPORT
from sph.particles import FLUID, WALL, Particles, lattice
from sph.simulation import Physics, Simulation

from ._common import run_simulation

EQUATIONS = "(6)"
FORMS = ("morris", "laplacian")
DEFAULT_LAYERS = 40          # fluid layers across the gap when dx = 0
QUICK_LAYERS = 20            # Config.quick()
MIN_LAYERS = 8               # at h = 2 dx, fewer layers and a fluid particle's support reaches both plates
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
    viscosity: str = param("morris", choices=FORMS,
                           help="viscous term: Morris 1997 or the eq. (6) kernel Laplacian")
    compare: bool = param(True, help="also run the other viscosity form and report its errors")
    jitter: float = param(0.0, nonnegative=True, max=0.4,
                          help="random offset of the fluid particles, fraction of dx (a disordered start)")
    eta2: float = param(1e-6, positive=True, max=0.1,
                        help="Morris regulariser eta^2/h^2 (Morris 1997: 0.01, nu 1.5 % low at h/dx = 2)")

    @property
    def spacing(self) -> float:
        """The particle spacing actually used [m]."""
        return or_default(self.dx, self.gap / DEFAULT_LAYERS)

    @property
    def h(self) -> float:
        return self.h_factor * self.spacing

    @property
    def n_layers(self) -> int:
        return int(round(self.gap / self.spacing))

    @property
    def output_interval(self) -> float:
        return or_default(self.output_every, self.t_end / N_OUTPUTS)

    def output_times(self) -> np.ndarray:
        """The times Simulation.run calls back at after t = 0: multiples of the interval, and t_end."""
        k = np.arange(1, int(self.t_end / self.output_interval + 1e-9) + 1) * self.output_interval
        return np.append(k[k < self.t_end * (1 - 1e-12)], self.t_end)

    @property
    def dt_viscous(self) -> float:
        """The viscous time-step limit 0.125 h^2/nu (Morris, Fox & Zhu 1997)."""
        return 0.125 * self.h**2 / self.nu

    @property
    def strip_columns(self) -> int:
        # a periodic axis must hold three cells of the neighbour cut-off (support + skin)
        return int(math.ceil(3.0 * (SUPPORT + SKIN) * self.h / self.spacing * (1 + 1e-9)))

    @property
    def strip_width(self) -> float:
        """Length of the periodic strip along the plates [m]."""
        return self.strip_columns * self.spacing

    def check(self):
        n = self.gap / self.spacing
        if abs(n - round(n)) > 1e-6 * n:
            raise ConfigError(f"parameter 'dx' ({self.dx:g} m) must divide gap ({self.gap:g} m) into "
                              f"whole layers (gap/dx = {n:.6g})")
        if round(n) < MIN_LAYERS:
            raise ConfigError(f"parameter 'gap' ({self.gap:g} m) must hold at least {MIN_LAYERS} "
                              f"particle layers of dx = {self.spacing:g} m (it holds {n:.3g})")
        check_memory(self.strip_columns * (n + 2 * wall_layers(self.h, self.spacing)), 2)

    @classmethod
    def quick(cls):
        return cls(dx=cls().gap / QUICK_LAYERS)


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


def make_simulation(cfg: CouetteConfig, form: str, moving: bool) -> Simulation:
    """The scene with viscosity ``form`` ("morris" | "laplacian"), ready to run."""
    pa = build(cfg, moving)
    t_wall = (wall_layers(cfg.h, cfg.spacing) + 1) * cfg.spacing
    # Model no more than the scene needs: no pressure (c0 = 0), no density update, no gravity;
    # the wall pass then extrapolates only the no-slip ghost velocity.
    ph = Physics(h=cfg.h, kernel=cfg.kernel, rho0=RHO0, density="fixed", pressure=False,
                 viscosity=form, nu=cfg.nu, eta2=cfg.eta2, v_limit=2.0 * cfg.u0)
    return Simulation(pa, ph, lo=(0.0, -t_wall), hi=(cfg.strip_width, cfg.gap + t_wall),
                      periodic=(True, False), cfl=cfg.cfl, dt=cfg.dt, skin=SKIN)


def _simulate(cfg: CouetteConfig, form: str, moving: bool, out_dir, vtk, progress, desc):
    """One SPH run: (outcome, recorded t (n_t,), y and u (n_t, n_fluid) of the fluid, n particles)."""
    sim = make_simulation(cfg, form, moving)
    fluid = sim.pa.kind == FLUID
    rec = {"t": [], "y": [], "u": []}

    def record(s):
        if s.t <= 0.0:  # profiles at the output times after the start
            return
        rec["t"].append(s.t)
        rec["y"].append(s.pa.x[fluid, 1].copy())
        rec["u"].append(s.pa.v[fluid, 0].copy())

    out = run_simulation(sim, cfg.t_end, cfg.output_interval, record, out_dir, vtk, progress, desc=desc)
    return out, {k: np.array(v) for k, v in rec.items()}, sim.pa.n


def _layer_table(cfg: CouetteConfig, rec) -> pd.DataFrame:
    """Per-layer means of the recorded particles: t, y, u_sph, u_sph_std (rows: layers within each time)."""
    n = cfg.n_layers
    rows = []
    for t, y, u in zip(rec["t"], rec["y"], rec["u"]):
        layer = np.clip(np.floor(y / cfg.spacing).astype(int), 0, n - 1)
        cnt = np.bincount(layer, minlength=n)
        u_m = np.bincount(layer, u, n) / cnt
        u_s = np.sqrt(np.maximum(np.bincount(layer, u * u, n) / cnt - u_m**2, 0.0))
        y_m = np.bincount(layer, y, n) / cnt
        rows.append(pd.DataFrame({"t": t, "y": y_m, "u_sph": u_m, "u_sph_std": u_s}))
    return pd.concat(rows, ignore_index=True)


def reference(cfg: CouetteConfig, y, times, moving: bool):
    """(u_ref at the points y for each time, shape (n_t, n_y); the reference's own error estimate
    [m/s]): scikit-fem refined until two levels agree (:func:`couette_reference`), solved once on
    the distinct y and cached, so both viscosity forms and the profile table share one solve."""
    y = np.asarray(y, dtype=float)
    yu, back = np.unique(y, return_inverse=True)
    key = (cfg.u0, cfg.gap, cfg.nu, moving, tuple(yu.tolist()), tuple(np.asarray(times, float).tolist()))
    if key not in _REF_CACHE:
        _REF_CACHE.clear()   # one scene at a time: keep memory flat over a sweep
        _REF_CACHE[key] = couette_reference(yu, times, cfg.u0, cfg.gap, cfg.nu, moving)
    ref = _REF_CACHE[key]
    return ref.values[:, back.ravel()], ref.error_estimate


_REF_CACHE: dict = {}


def _errors(cfg: CouetteConfig, rec, moving: bool):
    """Errors of every recorded particle against the reference at its own y: (L2, Linf) over u0,
    (L2, Linf) over max|u_ref(t)| at each output time, and the per-time table.

    The second pair is what the error is worth: in the fixed-plate case the flow has decayed to
    about 0.1 u0 by t_end, so an error over u0 looks ten times smaller than it is."""
    u_ref, _ = reference(cfg, rec["y"][0], rec["t"], moving)                          # (n_t, n_fluid)
    e = (rec["u"] - u_ref) / cfg.u0
    peak = np.max(np.abs(u_ref), axis=1, keepdims=True)
    ep = (rec["u"] - u_ref) / peak
    per_t = pd.DataFrame({"t": rec["t"], "l2_rel_error": np.sqrt(np.mean(e * e, axis=1)),
                          "linf_rel_error": np.max(np.abs(e), axis=1),
                          "l2_error_over_peak": np.sqrt(np.mean(ep * ep, axis=1)),
                          "linf_error_over_peak": np.max(np.abs(ep), axis=1), "u_ref_peak": peak[:, 0]})
    # over peak: the worst output time counts (the RMS over each time's own scale, then the max)
    return (float(np.sqrt(np.mean(e * e))), float(np.max(np.abs(e))),
            float(per_t.l2_error_over_peak.max()), float(per_t.linf_error_over_peak.max()), per_t)


def run_couette(cfg: CouetteConfig, name: str, moving: bool, out_dir=None, vtk: bool = False,
                progress: bool = True) -> CaseResult:
    t0 = time.perf_counter()
    forms = [cfg.viscosity] + ([f for f in FORMS if f != cfg.viscosity] if cfg.compare else [])
    runs = {}
    for k, form in enumerate(forms):
        t_form = time.perf_counter()
        first = k == 0  # VTK frames of the chosen form only
        out, rec, n_particles = _simulate(cfg, form, moving, out_dir if first else None, vtk and first,
                                          progress, f"{name} ({form})")
        runs[form] = (out, rec, time.perf_counter() - t_form)
    main_out, main_rec, _ = runs[cfg.viscosity]
    n_out = len(main_rec["t"])

    dt_max = float(main_out.stats.dt_max)
    metrics = {"n_layers": cfg.n_layers, "n_fluid": int(main_rec["y"].shape[1]) if n_out else 0,
               "dt_viscous_limit": cfg.dt_viscous, "dt_max": dt_max,
               "dt_over_viscous_limit": dt_max / cfg.dt_viscous, "n_outputs": n_out}
    series = {}
    if n_out:
        prof = _layer_table(cfg, main_rec)
        # particles keep their y, so one FE solve on the layer means serves every output time
        u_ref, estimate = reference(cfg, prof.y.to_numpy()[: cfg.n_layers], main_rec["t"], moving)
        prof["u_ref"] = u_ref.ravel()
        metrics["ref_error_estimate"] = estimate / cfg.u0
        exact = couette_moving if moving else couette_fixed
        prof["u_series"] = exact(prof.y.to_numpy(), prof.t.to_numpy(), cfg.u0, cfg.gap, cfg.nu)
        series["profiles.csv"] = prof
        metrics["ref_vs_series_max"] = float(np.max(np.abs(prof.u_ref - prof.u_series)) / cfg.u0)
    per_time = []
    for form, (out, rec, secs) in runs.items():
        metrics[f"sph_time_s_{form}"] = secs
        # 1 when that form's run stopped (its errors are then absent; the reason is in result.extra)
        metrics[f"diverged_{form}"] = int(out.status != "ok")
        if out.status != "ok":
            continue
        l2, linf, l2_peak, linf_peak, per_t = _errors(cfg, rec, moving)
        metrics[f"l2_rel_error_{form}"] = l2
        metrics[f"linf_rel_error_{form}"] = linf
        metrics[f"l2_error_over_peak_{form}"] = l2_peak
        metrics[f"linf_error_over_peak_{form}"] = linf_peak
        per_time.append(per_t.assign(viscosity=form))
        if form != cfg.viscosity and n_out == len(rec["t"]):
            series["profiles.csv"][f"u_sph_{form}"] = _layer_table(cfg, rec).u_sph.to_numpy()
    if main_out.status == "ok":
        metrics["l2_rel_error"] = metrics[f"l2_rel_error_{cfg.viscosity}"]
        metrics["linf_rel_error"] = metrics[f"linf_rel_error_{cfg.viscosity}"]
        metrics["l2_error_over_peak"] = metrics[f"l2_error_over_peak_{cfg.viscosity}"]
        metrics["linf_error_over_peak"] = metrics[f"linf_error_over_peak_{cfg.viscosity}"]
    if per_time:
        series["errors.csv"] = pd.concat(per_time, ignore_index=True)
    params = config_params(cfg, dx=cfg.spacing, h=cfg.h, strip_width=cfg.strip_width, moving=moving)
    res = CaseResult(name, main_out.status, params, n_particles, main_out.n_steps, time.perf_counter() - t0,
                     metrics, series, main_out.reason,
                     extra={"reasons": {f: o.reason for f, (o, _, _) in runs.items() if o.reason}})
    if out_dir is not None:
        res.write(out_dir)
    return res


def couette_sweep(cfg_cls) -> dict:
    """Accuracy against cost: both forms at three spacings (halving), Morris with its original
    regulariser (the eta floor), and both forms on a jittered start (disordered particles)."""
    gap = cfg_cls().gap
    one = {"compare": False}
    return dict(metric="l2_rel_error",
                dx=tuple(gap / n for n in (20, 40, 80)),
                quick_dx=tuple(gap / n for n in (10, 20, 40)),
                variants={"Morris 1997": {**one, "viscosity": "morris"},
                          "eq. (6) Laplacian": {**one, "viscosity": "laplacian"},
                          "Morris, eta^2 = 0.01 h^2": {**one, "viscosity": "morris", "eta2": 0.01},
                          "Morris, jitter 0.1 dx": {**one, "viscosity": "morris", "jitter": 0.1},
                          "eq. (6), jitter 0.1 dx": {**one, "viscosity": "laplacian", "jitter": 0.1}},
                order=1.0)


def couette_stability_map(cfg_cls, name: str, quick: bool) -> dict:
    """Stable / noisy / diverged over the forced time step (in units of 0.125 h^2/nu) for both forms;
    "noisy" = status ok but l2_rel_error above the issue's 1 % target (the full-mode bound on
    l2_rel_error_morris in thresholds.toml, which the report reads: a case names it, never imports it)."""
    cfg = cfg_cls.quick() if quick else cfg_cls()
    return dict(title=f"{name}: forced dt at dx = gap/{cfg.n_layers}", x_param="dt",
                x_label="dt / (0.125 h^2/nu)", x_values=(0.5, 1.0, 2.0, 2.4, 3.0, 6.0, 8.0),
                y_label="viscosity", y_values={"Morris 1997": {"viscosity": "morris"},
                                               "eq. (6) Laplacian": {"viscosity": "laplacian"}},
                noise_metric="l2_rel_error", base={"compare": False},
                noise_bound_from=dict(case=name, metric="l2_rel_error_morris", mode="full"),
                x_to_overrides=lambda f: {"dt": f * cfg.dt_viscous})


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
        for k, (f, g) in enumerate(err.groupby("viscosity")):
            ax2.semilogy(g.t, g.l2_error_over_peak, "o-", color=f"C{k}", label=f"{f}: L2 / max|u_ref(t)|")
            ax2.semilogy(g.t, g.linf_error_over_peak, "s--", color=f"C{k}", mfc="none",
                         label=f"{f}: Linf / max|u_ref(t)|")
            ax2.semilogy(g.t, g.l2_rel_error, ":", color=f"C{k}", lw=1, label=f"{f}: L2 / u0")
        ax2.set_xlabel("t [s]")
        ax2.set_ylabel("relative error")
        ax2.legend(fontsize=7)
    ax2.set_title(f"errors against scikit-fem, dx = gap/{result.metrics.get('n_layers', '?')}")
    fig.tight_layout()
    return fig


def couette_case(module_name: str, name: str, moving: bool) -> tuple:
    """The body both Couette case modules share, as ``(EQUATIONS, Config, run, plot, SWEEP,
    stability_map)``: ``Config`` is a CouetteConfig subclass of the module's own, so configs and
    checkpoints name their case; ``moving``: the plate at y = gap moves at u0 (couette-moving),
    else both plates are fixed (couette-fixed)."""
    config = dataclass(frozen=True)(type("Config", (CouetteConfig,), {
        "__module__": module_name, "__qualname__": "Config",
        "__doc__": "gap, nu, u0, t_end, dx, viscosity (see :class:`cases._couette.CouetteConfig`)."}))
    title = "plate at y = gap moving at u0" if moving else "both plates fixed"

    def run(cfg, out_dir=None, vtk: bool = False, progress: bool = True) -> CaseResult:
        return run_couette(cfg, name, moving=moving, out_dir=out_dir, vtk=vtk, progress=progress)

    def plot(result: CaseResult):
        return plot_couette(result, title)

    def stability_map(quick: bool) -> dict:
        return couette_stability_map(config, name, quick)

    for f in (run, plot, stability_map):
        f.__module__, f.__qualname__ = module_name, f.__name__
    return EQUATIONS, config, run, plot, couette_sweep(config), stability_map
