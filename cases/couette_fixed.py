"""Couette example 1 of the paper (sec. 3.2, Fig. 5): fluid between two fixed plates, started at u0.

Only the viscous force acts; the flow decays as u0 sum_odd 4/(m pi) sin(m pi y/gap)
exp(-nu (m pi/gap)^2 t).  SPH (Morris 1997 or the paper's eq. 6) is judged against the
scikit-fem solution, which is itself checked against that series (see :mod:`cases._couette`).
"""
from __future__ import annotations

from ._common import main
from ._couette import couette_case

NAME = "couette-fixed"
DESCRIPTION = "viscous decay between two fixed plates vs scikit-fem and the series (paper Fig. 5)"
EQUATIONS, Config, run, plot, SWEEP, stability_map = couette_case(__name__, NAME, moving=False)

if __name__ == "__main__":
    raise SystemExit(main(__name__))
