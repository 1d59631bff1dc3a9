"""Pressure force of a linear pressure field (paper sec. 3.1, Fig. 3, Table II).

A square of particles at rest carries p(x) = p_left + (p_right - p_left) x / width;
eq. (4) is evaluated once, no time loop.  The exact force per mass is
-(1/rho) dp/dx (0.05 N/kg for the paper's 9 m box from 0 to -450 Pa).

On a lattice the plain kernel-gradient sum misses its first moment by a few per cent
at small h/dx, so the default applies the Bonet & Lok (1999) kernel-gradient
correction; the plain result (the paper's method) is reported beside it.  With the
correction a linear field is exact at every interior particle by construction
(``rel_error_interior``, ``rel_error_interior_max``: invariants, rounding only); what can fail
is the per-particle maximum over every particle, edges included (``rel_error_edge_max``),
and the plain eq. (4) (``rel_error_interior_plain``, ``rel_error_edge_max_plain``).  Near the
edges the kernel support
is truncated (no particles outside): ``rel_error_edge_max`` shows what that does.  The
symmetric form's edge error is dominated by p_i sum_j V_j grad W_ij, which vanishes in
the interior but not at a truncated edge, so it scales with the gauge |p| there (largest
at the -450 Pa side): a free surface needs p = 0 on it for eq. (4) to be accurate.
"""
from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
import pandas as pd

from reference.analytic import pressure_gradient_force
from sph.case import CaseResult, config_params
from sph.config import ConfigError, check_memory, param
from sph.particles import FLUID, Particles, lattice
from sph.simulation import Physics, Simulation

from ._common import main

NAME = "pressure-gradient"
DESCRIPTION = "eq. (4) on a linear pressure field, one evaluation (paper Table II: 0.05 N/kg)"
EQUATIONS = "(4)"


@dataclass(frozen=True)
class Config:
    width: float = param(9.0, positive=True, help="side of the square box [m]")
    p_left: float = param(0.0, help="pressure at x = 0 [Pa]")
    p_right: float = param(-450.0, help="pressure at x = width [Pa]")
    rho: float = param(1000.0, positive=True, help="density [kg/m^3]")
    dx: float = param(0.1, positive=True, help="particle spacing [m]")
    h_factor: float = param(2.0, min=1.2, max=2.0, help="h/dx")
    kernel: str = param("wendland", choices=("wendland", "cubic"), help="smoothing kernel")
    gradient_correction: bool = param(True, help="Bonet & Lok kernel-gradient correction")

    def check(self):
        n_side = self.width / self.dx
        if n_side < 4 * self.h_factor + 2:
            raise ConfigError(f"parameter 'dx' must leave an interior: width/dx = {n_side:.3g} < "
                              f"{4 * self.h_factor + 2:.3g} (two kernel supports plus a particle)")
        check_memory(n_side**2, 2)

    @classmethod
    def quick(cls):
        return cls(dx=0.2)


def build(cfg: Config) -> Particles:
    """The lattice of fluid particles carrying the linear pressure field (no walls)."""
    x = lattice((0.0, 0.0), (cfg.width, cfg.width), cfg.dx)
    p = cfg.p_left + (cfg.p_right - cfg.p_left) * x[:, 0] / cfg.width
    return Particles(x=x, v=np.zeros_like(x), m=cfg.rho * cfg.dx**2, rho=cfg.rho, kind=FLUID, p=p)


def make_simulation(pa: Particles, cfg: Config, correction: bool) -> Simulation:
    """Pressure term only, particles held still, density fixed (the imposed p is used as is)."""
    h = cfg.h_factor * cfg.dx
    ph = Physics(h=h, kernel=cfg.kernel, rho0=cfg.rho, density="fixed", move=False,
                 gradient_correction=correction)
    margin = 2 * h
    return Simulation(pa, ph, lo=(-margin, -margin), hi=(cfg.width + margin, cfg.width + margin))


def _forces(pa, cfg, correction: bool):
    sim = make_simulation(pa, cfg, correction)
    sim.evaluate()
    if sim.backend == "cuda":
        sim.to_host()
    return sim.acc[:, 0].copy()


def run(cfg: Config, out_dir=None, vtk: bool = False, progress: bool = True) -> CaseResult:
    t0 = time.perf_counter()
    pa = build(cfg)
    x = pa.x
    n = x.shape[0]
    f_ref = pressure_gradient_force(cfg.p_left, cfg.p_right, cfg.width, cfg.rho)
    f_plain = _forces(pa, cfg, correction=False)
    f_corr = _forces(pa, cfg, correction=True)
    f_used = f_corr if cfg.gradient_correction else f_plain

    h = cfg.h_factor * cfg.dx
    edge = np.min(np.column_stack([x, cfg.width - x]), axis=1)
    interior = edge > 2.0 * h  # full kernel support inside the box
    scale = abs(f_ref) if f_ref != 0 else 1.0

    def stats(f):
        mean = float(np.mean(f[interior]))
        return mean, abs(mean - f_ref) / scale, float(np.max(np.abs(f - f_ref)) / scale)

    def interior_max(f):
        return float(np.max(np.abs(f[interior] - f_ref)) / scale)

    mean_u, err_u, edge_u = stats(f_used)
    mean_p, err_p, edge_p = stats(f_plain)
    mean_c, err_c, edge_c = stats(f_corr)
    rows = np.unique(x[:, 1])
    y_mid = rows[np.argmin(np.abs(rows - 0.5 * cfg.width))]
    mid = np.isclose(x[:, 1], y_mid)
    order = np.argsort(x[mid, 0])
    profile = pd.DataFrame({"x": x[mid, 0][order], "force_sph": f_used[mid][order],
                            "force_ref": np.full(order.size, f_ref),
                            "force_sph_plain": f_plain[mid][order], "force_sph_corrected": f_corr[mid][order]})
    metrics = {
        "force_interior_mean": mean_u, "force_reference": f_ref,
        "rel_error_interior": err_u, "rel_error_edge_max": edge_u,
        "rel_error_interior_plain": err_p, "rel_error_edge_max_plain": edge_p,
        "rel_error_interior_corrected": err_c, "rel_error_edge_max_corrected": edge_c,
        "rel_error_interior_max": interior_max(f_used), "rel_error_interior_max_plain": interior_max(f_plain),
        "rel_error_interior_max_corrected": interior_max(f_corr),
        "force_interior_mean_plain": mean_p, "n_interior": int(interior.sum()),
        "interior_force_std_rel": float(np.std(f_used[interior]) / scale),
    }
    res = CaseResult(NAME, "ok", config_params(cfg, h=h), n, 0, time.perf_counter() - t0, metrics,
                     {"profile.csv": profile})
    if out_dir is not None:
        res.write(out_dir)
    return res


def plot(result: CaseResult):
    import matplotlib.pyplot as plt

    df = result.series["profile.csv"]
    f_ref = result.metrics["force_reference"]
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(10, 3.6))
    ax.plot(df.x, df.force_ref, "k-", lw=2, label="exact  -(1/rho) dp/dx")
    ax.plot(df.x, df.force_sph_plain, "o", ms=3, mfc="none", label="eq. (4), plain")
    ax.plot(df.x, df.force_sph_corrected, ".", ms=4, label="eq. (4), Bonet-Lok corrected")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("force per mass [N/kg]")
    ax.set_title("mid line (edges: truncated kernel support)", fontsize=10)
    ax.legend(fontsize=8)
    floor = 1e-16
    for col, style, lab in (("force_sph_plain", "o", "plain"), ("force_sph_corrected", ".", "corrected")):
        err = np.maximum(np.abs(df[col] - f_ref) / abs(f_ref or 1.0), floor)
        ax2.semilogy(df.x, err, style, ms=3, mfc="none" if style == "o" else None, label=lab)
    ax2.axhline(1e-4, color="r", ls="--", lw=1, label="target 1e-4 (interior)")
    ax2.axhline(2.6e-3 / 1.0, color="gray", ls=":", lw=1, label="paper 0.26 %")
    ax2.set_xlabel("x [m]")
    ax2.set_ylabel("relative error")
    ax2.legend(fontsize=8)
    fig.tight_layout()
    return fig


# The plain sum's error is the lattice first-moment defect: set by h/dx and the kernel, not by
# dx (order ~0), which is why the correction, not refinement, buys the 1e-4 target.
SWEEP = dict(metric="rel_error_interior_plain", dx=(0.3, 0.2, 0.1), quick_dx=(0.45, 0.3, 0.2),
             variants={"wendland h/dx=2": {"kernel": "wendland"}, "cubic h/dx=2": {"kernel": "cubic"},
                       "wendland h/dx=1.3": {"kernel": "wendland", "h_factor": 1.3}}, order=0)


if __name__ == "__main__":
    raise SystemExit(main(__name__))
