"""Couette example 1 of the paper (sec. 3.2, Fig. 5): fluid between two fixed plates, started at u0.

Only the viscous force acts; the flow decays as u0 sum_odd 4/(m pi) sin(m pi y/gap)
exp(-nu (m pi/gap)^2 t).  SPH (Morris 1997 or the paper's eq. 6) is judged against the
scikit-fem solution, which is itself checked against that series (see :mod:`cases._couette`).
"""
from __future__ import annotations

from dataclasses import dataclass

from sph.case import CaseResult

from ._couette import (EQUATIONS, CouetteConfig, couette_stability_map, couette_sweep, plot_couette,
                       run_couette)

NAME = "couette-fixed"
DESCRIPTION = "viscous decay between two fixed plates vs scikit-fem and the series (paper Fig. 5)"
__all__ = ["NAME", "DESCRIPTION", "EQUATIONS", "Config", "run", "plot", "SWEEP", "stability_map"]


@dataclass(frozen=True)
class Config(CouetteConfig):
    """gap, nu, u0, t_end, dx, viscosity (see :class:`cases._couette.CouetteConfig`)."""


def run(cfg: Config, out_dir=None, vtk: bool = False, progress: bool = True) -> CaseResult:
    return run_couette(cfg, NAME, moving=False, out_dir=out_dir, vtk=vtk, progress=progress)


def plot(result: CaseResult):
    return plot_couette(result, "both plates fixed")


SWEEP = couette_sweep(Config)


def stability_map(quick: bool) -> dict:
    return couette_stability_map(Config, NAME, quick)


if __name__ == "__main__":
    r = run(Config())
    print(r.status, r.reason, f"{r.wall_time_s:.1f} s", r.n_particles, r.n_steps)
    for k, v in r.metrics.items():
        print(f"{k:28s} {v:.6g}")
