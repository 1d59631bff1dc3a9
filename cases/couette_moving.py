"""Couette example 2 of the paper (sec. 3.2, Fig. 6): the plate at y = gap moves with the fluid.

The fluid starts at u0 like the upper plate while the plate at y = 0 is at rest; only the
viscous force acts and the profile relaxes to plane Couette flow u0 y / gap, as
u0 y/gap + u0 sum_n 2/(n pi) sin(n pi y/gap) exp(-nu (n pi/gap)^2 t).  SPH (Morris 1997 or
the paper's eq. 6) is judged against the scikit-fem solution, which is itself checked
against that series (see :mod:`cases._couette`).
"""
from __future__ import annotations

from ._common import main
from ._couette import couette_case

NAME = "couette-moving"
DESCRIPTION = "one plate moving with the fluid relaxes to plane Couette flow, vs scikit-fem (paper Fig. 6)"
EQUATIONS, Config, run, plot, SWEEP, stability_map = couette_case(__name__, NAME, moving=True)

if __name__ == "__main__":
    raise SystemExit(main(__name__))
