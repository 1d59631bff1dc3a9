"""Collapse of a water column in a 3D tank (paper sec. 4, Fig. 12): the 2D dam break with its
third dimension.

The column (a along the tank, tank_width across it, 2a high) fills the tank's width against
the left wall, so the flow is the 2D one plus the side walls; the same physics and the same
measurements as ``dam-break-2d`` (see ``cases/_dam_break.py``), the front and the height taken
on the tank's mid plane (|y - W/2| < dx).  The side walls are Adami dummy walls that act on
the water only through pressure and the small artificial-viscosity drag, so the mid-plane
front must follow the 2D one: within 5 % at the same a and dx (``front_rel_diff_2d``, the
mean of |Z_3D / Z_2D - 1| over 0 < T <= 2.5, the 2D run made at the same a, dx and physics
when ``compare_2d`` is on).  Against the experiments it is judged like the 2D case.

Cost (the default, n_across = 12, dx = a/12): 3 456 fluid and 23 868 particles in all, 706
steps to T = 3 at KDK's cfl 0.75 (2 050 at the former 0.25), 90 s on one loaded core
(NUMBA_NUM_THREADS=1); the 2D comparison adds 2 s.  The quick spacing a/6 (6 264 particles,
360 steps, 3 s) is too coarse for a leak-free floor: the surge
tongue is one or two particles thick there and sinks up to 0.06 dx into the floor (0.005 dx at
a/8, none at a/12), which the quick bound reports rather than hides.
"""
from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from sph.case import CaseResult
from sph.config import ConfigError, param

from ._common import main
from ._dam_break import T_COMPARE, DamBreakConfig, plot_front, run_dam_break

NAME = "dam-break-3d"
DESCRIPTION = "3D water-column collapse: mid-plane front against the 2D case and the experiments"
EQUATIONS = "(4), (5), (9)"
#: free surface: the report shows the particles coloured by speed at key times (reports/build.py)
MEDIA = True


@dataclass(frozen=True)
class Config(DamBreakConfig):
    tank_width: float = param(0.0, nonnegative=True, help="tank width across the flow [m] (0 = a)")
    n_across: int = param(12, min=4, max=2000, help="particles across a when dx = 0")
    compare_2d: bool = param(True,
                             help="also run the 2D case at the same a, dx and physics (front_rel_diff_2d)")

    dim: ClassVar[int] = 3
    #: cfl = 0: the 2D case's measured margins (KDK 0.75, PEC 0.35).  c_factor and alpha stay at 20
    #: and 0.01: at a/12 the 2D choice (c_factor 10, alpha 0.02) sank the surge tongue 0.06-0.08 dx
    #: into the floor (at cfl 0.25 and 0.75 alike), against the no-penetration bound; c_factor 20
    #: at cfl 0.75 left every error as at cfl 0.25 to 1e-4 with 2.9x fewer steps (benchmarks/README.md)
    CFL_AUTO: ClassVar[dict] = {"kdk": 0.75, "pec": 0.35}

    def resolved(self):
        r = super().resolved()
        return dataclasses.replace(r, tank_width=self.tank_width or self.a)

    def tank_width_used(self) -> float:
        return self.tank_width or self.a

    def check(self):
        r = self.resolved()
        if r.tank_width < 4 * r.dx:
            raise ConfigError(f"parameter 'tank_width' ({r.tank_width:g} m) must be at least 4 dx "
                              f"({4 * r.dx:g} m)")
        super().check()

    @classmethod
    def quick(cls):
        return cls(n_across=6)


def front_difference(front_3d, front_2d, a: float, g: float) -> float:
    """Mean of |Z_3D / Z_2D - 1| at the 2D output times with 0 < T <= 2.5."""
    s = math.sqrt(2.0 * g / a)
    t2, z2 = front_2d.t.to_numpy(), front_2d.x_front.to_numpy()
    t3, z3 = front_3d.t.to_numpy(), front_3d.x_front.to_numpy()
    sel = (t2 * s > 0) & (t2 * s <= T_COMPARE + 1e-9) & (t2 <= t3[-1])
    if not sel.any():
        return math.nan
    return float(np.mean(np.abs(np.interp(t2[sel], t3, z3) / z2[sel] - 1.0)))


def run(cfg: Config, out_dir=None, vtk: bool = False, progress: bool = True) -> CaseResult:
    r = cfg.resolved()
    res = run_dam_break(r, NAME, 3, out_dir, vtk, progress)
    if cfg.compare_2d and res.status == "ok":
        from . import dam_break_2d

        base = {f.name: getattr(r, f.name) for f in dataclasses.fields(dam_break_2d.Config)}
        r2 = dam_break_2d.run(dam_break_2d.Config(**base), progress=progress)
        res.metrics["front_rel_diff_2d"] = front_difference(res.series["front.csv"], r2.series["front.csv"],
                                                            r.a, r.g)
        res.metrics["wall_time_2d_s"] = r2.wall_time_s
        res.metrics["status_2d"] = 0.0 if r2.status == "ok" else 1.0
        res.extra["front_2d"] = r2.series["front.csv"]
        if out_dir is not None:   # again, with the 2D comparison
            res.write(out_dir)
    return res


def plot(result: CaseResult):
    fig = plot_front(result, "SPH 3D (mid plane)")
    f2 = result.extra.get("front_2d")
    if f2 is not None:
        a, g = result.params["a"], result.params["g"]
        ax = fig.axes[0]
        ax.plot(f2.t * math.sqrt(2 * g / a), f2.x_front / a, "--", color="C1", label="SPH 2D, same dx")
        ax.legend(fontsize=8)
    return fig


SWEEP = dict(metric="front_rel_error_ko", dx=(0.146 / 8, 0.146 / 12), quick_dx=(0.146 / 6, 0.146 / 8),
             variants={"alpha=0.01": {}}, order=None)


if __name__ == "__main__":
    raise SystemExit(main(__name__))
