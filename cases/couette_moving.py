"""Couette example 2 of the paper (sec. 3.2, Fig. 6): the plate at y = gap moves with the fluid.

The fluid starts at u0 like the upper plate while the plate at y = 0 is at rest; only the
viscous force acts and the profile relaxes to plane Couette flow u0 y / gap, as
u0 y/gap + u0 sum_n 2/(n pi) sin(n pi y/gap) exp(-nu (n pi/gap)^2 t).  SPH (Morris 1997 or
the paper's eq. 6) is judged against the scikit-fem solution, which is itself checked
against that series (see :mod:`cases._couette`).
"""
from __future__ import annotations

from dataclasses import dataclass

from sph.case import CaseResult

from ._couette import (EQUATIONS, CouetteConfig, couette_stability_map, couette_sweep, plot_couette,
                       run_couette)

NAME = "couette-moving"
DESCRIPTION = "one plate moving with the fluid relaxes to plane Couette flow, vs scikit-fem (paper Fig. 6)"
__all__ = ["NAME", "DESCRIPTION", "EQUATIONS", "Config", "run", "plot", "SWEEP", "stability_map"]


@dataclass(frozen=True)
class Config(CouetteConfig):
    """gap, nu, u0, t_end, dx, viscosity (see :class:`cases._couette.CouetteConfig`)."""


def run(cfg: Config, out_dir=None, vtk: bool = False, progress: bool = True) -> CaseResult:
    return run_couette(cfg, NAME, moving=True, out_dir=out_dir, vtk=vtk, progress=progress)


def plot(result: CaseResult):
    return plot_couette(result, "plate at y = gap moving at u0")


SWEEP = couette_sweep(Config)


def stability_map(quick: bool) -> dict:
    return couette_stability_map(Config, NAME, quick)


if __name__ == "__main__":
    r = run(Config())
    print(r.status, r.reason, f"{r.wall_time_s:.1f} s", r.n_particles, r.n_steps)
    for k, v in r.metrics.items():
        print(f"{k:28s} {v:.6g}")
