"""Heat conduction across two materials side by side: copper, then steel (paper eq. 10).

The same plate as ``conduction-2d`` (held at 368 K at x = 0, insulated elsewhere, starting at
283 K), made of copper for x < interface and steel beyond: the case in which the harmonic mean
of the conductivities in eq. (10) carries the flux across the interface.  FiPy (harmonic face
averaging, the interface on a cell face) is the reference; see :mod:`cases._conduction`.
The interface must lie on a particle boundary (a whole number of spacings from x = 0), so that
every particle is of one material.

Eq. (10) gives every pair across the interface the harmonic mean 2 k1 k2 / (k1 + k2), whatever
share of the pair's distance lies in each material (the series conductance of the pair would
weight them), so the interface flux is only first-order accurate: the error concentrates at the
interface and falls at order ~1.2-1.4 (measured 2.24, 0.87, 0.37 K at dx = length/20, /40, /80),
against second order for one material.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from reference.analytic import composite_slab_conduction
from reference.fipy_conduction import STEEL_SECOND
from sph.case import CaseResult
from sph.config import ConfigError, or_default, param

from ._common import main
from ._conduction import EQUATIONS, ConductionConfig, conduction_sweep, plot_conduction, run_conduction

NAME = "conduction-bimaterial"
DESCRIPTION = "eq. (10) across a copper/steel interface, plate held at 368 K on one edge, vs FiPy"
__all__ = ["NAME", "DESCRIPTION", "EQUATIONS", "Config", "run", "plot", "SWEEP"]


@dataclass(frozen=True)
class Config(ConductionConfig):
    """Defaults: 0.1 m plate, copper then steel from 0.05 m, 80 particles across it,
    to t = 0.2 length^2/alpha_steel (154 s)."""

    DEFAULT_COLUMNS = 80
    T_END_FRACTION = 0.2
    N_OUTPUTS = 10

    dx: float = param(0.0, nonnegative=True, help="particle spacing [m]; 0 = length/80")
    t_end: float = param(0.0, nonnegative=True, help="end time [s]; 0 = 0.2 length^2/alpha_min")
    k2: float = param(STEEL_SECOND["k2"], positive=True, help="conductivity of material 2 [W/(m K)] (steel)")
    rho2: float = param(STEEL_SECOND["rho2"], positive=True, help="density of material 2 [kg/m^3] (steel)")
    cp2: float = param(STEEL_SECOND["cp2"], positive=True,
                       help="specific heat of material 2 [J/(kg K)] (steel)")
    interface: float = param(0.0, nonnegative=True, help="x where material 2 starts [m]; 0 = length/2")

    @property
    def x_interface(self) -> float:
        return or_default(self.interface, 0.5 * self.length)

    def material_index(self, x) -> np.ndarray:
        return np.where(np.asarray(x, dtype=float) >= self.x_interface, 2, 1)

    def material(self, x):
        two = self.material_index(x) == 2
        return (np.where(two, self.k2, self.k), np.where(two, self.rho2, self.rho),
                np.where(two, self.cp2, self.cp))

    def diffusivities(self):
        return (self.k / (self.rho * self.cp), self.k2 / (self.rho2 * self.cp2))

    def reference_materials(self) -> dict:
        return {"k2": self.k2, "rho2": self.rho2, "cp2": self.cp2, "interface": self.x_interface}

    def derived_params(self) -> dict:
        return {**super().derived_params(), "interface": self.x_interface}

    def check(self):
        super().check()
        xi = self.x_interface
        if not 0.0 < xi < self.length:
            raise ConfigError(f"parameter 'interface' ({xi:g} m) must lie inside the plate "
                              f"(0, {self.length:g}) m")
        n = xi / self.spacing
        if abs(n - round(n)) > 1e-6 * max(n, 1.0) or round(n) < 1:
            raise ConfigError(f"parameter 'interface' ({xi:g} m) must be a whole number of spacings "
                              f"dx = {self.spacing:g} m from x = 0 (it is {n:.6g}), so that no particle "
                              f"straddles it")

    @classmethod
    def quick(cls):
        return cls(dx=cls().length / 40)


def run(cfg: Config, out_dir=None, vtk: bool = False, progress: bool = True) -> CaseResult:
    def series(x, t):
        """The composite-slab eigenfunction series (reference.analytic), which checks FiPy."""
        return composite_slab_conduction(x, t, cfg.T_left, cfg.T_init, cfg.length, cfg.k, cfg.rho, cfg.cp,
                                         cfg.k2, cfg.rho2, cfg.cp2, cfg.x_interface)

    return run_conduction(cfg, NAME, out_dir, vtk, progress, series_fn=series)


def plot(result: CaseResult):
    return plot_conduction(result, "copper | steel plate, held at x = 0")


SWEEP = conduction_sweep(Config, columns=(20, 40, 80), quick_columns=(10, 20, 40), order=1.0)


if __name__ == "__main__":
    raise SystemExit(main(__name__))
