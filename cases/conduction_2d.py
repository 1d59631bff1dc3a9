"""Heat conduction in a copper plate heated at its left edge (paper sec. 3.5, eq. 10, Fig. 9).

The left edge is held at 368 K, the plate starts at 283 K, the other edges are insulated.
SPH (Cleary & Monaghan's eq. 10) is judged against FiPy, the stand-in for the paper's COMSOL,
and against the closed-form series of the slab (Carslaw & Jaeger 1959 sec. 3.3); the scene,
its boundary images and the energy ledger are described in :mod:`cases._conduction`.
"""
from __future__ import annotations

from dataclasses import dataclass

from reference.analytic import slab_conduction
from sph.case import CaseResult

from ._common import main
from ._conduction import EQUATIONS, ConductionConfig, conduction_sweep, plot_conduction, run_conduction

NAME = "conduction-2d"
DESCRIPTION = "eq. (10): copper plate held at 368 K on one edge, vs FiPy and the series (paper Fig. 9)"
__all__ = ["NAME", "DESCRIPTION", "EQUATIONS", "Config", "run", "plot", "SWEEP"]


@dataclass(frozen=True)
class Config(ConductionConfig):
    """Defaults: 0.1 m of copper, 100 particles across it, to t = 0.5 length^2/alpha (43 s)."""


def run(cfg: Config, out_dir=None, vtk: bool = False, progress: bool = True) -> CaseResult:
    alpha = cfg.k / (cfg.rho * cfg.cp)

    def series(x, t):
        return slab_conduction(x, t, cfg.T_left, cfg.T_init, cfg.length, alpha)

    return run_conduction(cfg, NAME, out_dir, vtk, progress, series_fn=series)


def plot(result: CaseResult):
    return plot_conduction(result, "copper plate, held at x = 0")


SWEEP = conduction_sweep(Config, columns=(25, 50, 100), quick_columns=(10, 20, 40), order=2.0,
                         more_variants={"not renormalised": {"renormalise": False},
                                        "h/dx = 1.3, renormalised": {"h_factor": 1.3},
                                        "h/dx = 1.3, not renormalised": {"h_factor": 1.3, "renormalise": False},
                                        "free insulated end": {"insulated_end": "free"}})


if __name__ == "__main__":
    raise SystemExit(main(__name__))
