"""Measured dam-break data, bundled in ``reference/data/`` with their citations.

Both experiments release a water column of width ``a`` and height ``2a`` against
the left wall of a tank.  The data are dimensionless:

* surge front: Z = x_front/a against T = t sqrt(2 g/a), with x_front measured
  from the left wall (Martin & Moyce write T = n t sqrt(g/a) with n^2 = 2);
* residual height at the left wall: H = h_left/(2a) against tau = t sqrt(g/a)
  (no factor n in this time scale).

Each CSV keeps its comment header (lines starting with ``#``) stating the
source and the transcription it was taken from.
"""

from __future__ import annotations

from importlib import resources

import pandas as pd


def _load(name):
    """Read one bundled CSV, skipping its comment header."""
    with resources.files("reference").joinpath("data", name).open("r") as handle:
        return pd.read_csv(handle, comment="#")


def koshizuka_oka_front():
    """Surge-front position of Koshizuka & Oka (1996).

    Koshizuka, S. & Oka, Y. (1996) Moving-particle semi-implicit method for
    fragmentation of incompressible fluid, Nucl. Sci. Eng. 123:421-434
    (experimental front, column a wide and 2a high).

    Returns
    -------
    pandas.DataFrame with columns ``T`` = t sqrt(2 g/a) and ``Z`` = x_front/a.
    """
    return _load("koshizuka_oka_1996_front.csv")


def martin_moyce_front():
    """Surge-front position of Martin & Moyce (1952), n^2 = 2, a = 0.05715 m.

    Martin, J. C. & Moyce, W. J. (1952) An experimental study of the collapse of
    liquid columns on a rigid horizontal plane, Phil. Trans. R. Soc. Lond. A
    244:312-324, doi:10.1098/rsta.1952.0006.

    Returns
    -------
    pandas.DataFrame with columns ``T`` = t sqrt(2 g/a) and ``Z`` = x_front/a.
    """
    return _load("martin_moyce_1952_front.csv")


def martin_moyce_height():
    """Residual column height at the left wall, Martin & Moyce (1952), n^2 = 2.

    Martin, J. C. & Moyce, W. J. (1952) Phil. Trans. R. Soc. Lond. A 244:312-324,
    doi:10.1098/rsta.1952.0006.

    Returns
    -------
    pandas.DataFrame with columns ``tau`` = t sqrt(g/a) and ``H`` = h_left/(2a).
    """
    return _load("martin_moyce_1952_height.csv")
