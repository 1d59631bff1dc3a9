"""Collapse of a water column in a dry 2D tank (paper sec. 4, Fig. 10), validated against the
experiments of Koshizuka & Oka (1996) and Martin & Moyce (1952).

A column a wide and 2a high stands at rest (hydrostatic density) against the left wall of a
tank 5a long; at t = 0 it is released.  Weakly-compressible SPH: continuity density with
delta-SPH diffusion (Fourtakas et al. 2019), Tait EOS with c0 = c_factor sqrt(g 2a) (10, so
c0 is about 7 times the largest flow speed and the density varies by about 1 %), pressure force
(eq. 4), Monaghan artificial viscosity (alpha = 0.02), gravity (eq. 9), Adami dummy walls.  The
artificial viscosity acts like a kinematic viscosity alpha h c0 / 8 (Monaghan 2005), so it grows
with c0 and shrinks with h: alpha = 0.02 at c_factor 10 dissipates as much as 0.01 at 20, the
defaults before issue 16.  Why 10 and not 20 (the sound speed a scene needs, not more): the step
is set by the acoustic CFL limit on every step, so halving c0 halves the steps; measured at a/50
to T = 3 (benchmarks/stable_step.py, 2026-12-15) c_factor 10 at the same alpha 0.01 moves the
front errors by +0.7 (KO) and +0.9 (MM) points (less dissipation, not compressibility) and the
height error from 1.4 % to 0.8 %; at the same dissipation (alpha 0.02) the front moves by the
compressibility effect alone (Z(T = 2.5) by 0.2 % at a/20).  With alpha = 0.02 at c_factor 20,
Z(T = 2.5) drops 1.5 % (the dissipation effect); the same dissipation, shrinking with h, is why
the front speeds up as dx shrinks.  The defaults together (c_factor 10, alpha 0.02, cfl 0.75)
against the ones before (20, 0.01, 0.25), at a/50 to T = 3: 1503 steps instead of 8446, front
error 0.0921 instead of 0.0908 (KO) and 0.119 instead of 0.117 (MM), height error 0.010 instead
of 0.014; the acoustic CFL limit set dt on every step (``dt_limit_share_cfl``).
No physical viscosity and no surface tension: at these scales the flow is inertial (Re ~ 1e5).
Measured every 0.05 in T = t sqrt(2g/a): the surge front Z = x_front / a (the furthest point of
the connected bulk, see ``cases/_dam_break.py``) and the residual height at the left wall
H = h_left / (2a) against tau = t sqrt(g/a).

Why the computed front leads the measured one.  Both SPH and a grid-converged VOF
Navier-Stokes solution run ahead of the experiments by about 10 % (VOF: 10 % from Koshizuka &
Oka, 13 % from Martin & Moyce over T <= 2.5), while the residual height agrees to a few per
cent.  The difference is in the experiments, not in the equations the models solve:

* the gate: the column was held by a plate (Koshizuka & Oka) or a paper diaphragm (Martin &
  Moyce) that takes a finite time to clear; the water leaves later and the lower part first,
  while the model removes the gate instantly.  The delay is a shift in time that the front,
  being measured near the floor where it starts, shows most;
* wall and floor: the models' floor is smooth (here free-slip apart from the small
  artificial-viscosity drag), the experiments' floor had friction and roughness and a wet or
  dry film state that slows the thin tip of the surge, where the depth is a few millimetres;
* surface tension and contact angle hold the thin tip back at laboratory scale (a = 5.7 cm in
  Martin & Moyce), and the models have none;
* the 2D idealisation: the tanks had side walls whose boundary layers slow the flow, and the
  tip breaks up across the width, which a 2D model cannot do.

So the front is never tuned toward the experiment: its target (12 % from Koshizuka & Oka)
sits just above the VOF solution's 10 %; the height, little affected by the gate and the
floor, must agree to 5 %.  The experiments scatter too: Martin & Moyce's front trails
Koshizuka & Oka's by up to 6 % for T < 2 and leads it by 6 % at T = 2.3.

Walls push, never pull (``sph/terms/wall_contact.py``): without adhesion in the model, a
fluid-wall pressure pair that would attract is dropped; otherwise the slightly negative
pressure at the top of the residual column pulls particles a fraction of a spacing into the
left wall (``wall_no_tension=false`` shows it).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

from sph.case import CaseResult
from sph.config import param

from ._common import main
from ._dam_break import DamBreakConfig, plot_front, run_dam_break

NAME = "dam-break-2d"
DESCRIPTION = "2D water-column collapse: surge front and residual height vs Koshizuka & Oka, Martin & Moyce"
EQUATIONS = "(4), (5), (9)"
#: free surface: the report shows the particles coloured by speed at key times (reports/build.py)
MEDIA = True


@dataclass(frozen=True)
class Config(DamBreakConfig):
    # Time to solution (issue 16), measured at n_across = 50 to T = 3 (benchmarks/stable_step.py,
    # 2026-12-15): KDK runs at cfl 1.0 and diverges at 1.5 (at n_across 20 it runs at 1.5), with
    # the front error the same to 1e-4 from cfl 0.25 to 1.0; PEC runs at 0.5 and diverges from
    # 0.6 (n_across 20).  Each integrator gets about 3/4 of its largest stable factor.
    CFL_AUTO: ClassVar[dict] = {"kdk": 0.75, "pec": 0.35}
    # Walls trimmed to what the kernel reaches (2 layers at h = 1.5 dx instead of 3): measured to
    # T = 3 (2026-12-15), front and height errors the same to 1e-5 at a/20 and a/50, penetration 0,
    # 8 % fewer particles at a/50 (16 % at a/20).  The 3D case keeps 3 (at a/6 its thin tongue
    # sinks 0.072 dx into a 2-layer floor against 0.061 dx; a/12 not measured).
    TRIM_WALLS: ClassVar[bool] = True
    c_factor: float = param(10.0, min=5.0, max=100.0,
                            help="c0 = c_factor sqrt(g height) (about 7x the largest flow speed at 10)")
    alpha: float = param(0.02, nonnegative=True, max=1.0,
                         help="Monaghan artificial viscosity (its viscosity ~ alpha h c0 / 8 grows with c0)")

    @classmethod
    def quick(cls):
        return cls(n_across=20)


def run(cfg: Config, out_dir=None, vtk: bool = False, progress: bool = True) -> CaseResult:
    return run_dam_break(cfg.resolved(), NAME, 2, out_dir, vtk, progress)


def plot(result: CaseResult):
    return plot_front(result, "SPH 2D")


SWEEP = dict(metric="front_rel_error_ko", dx=(0.146 / 25, 0.146 / 35, 0.146 / 50),
             quick_dx=(0.146 / 16, 0.146 / 20, 0.146 / 25),
             variants={"alpha=0.02": {}, "alpha=0.04": {"alpha": 0.04}}, order=None)


if __name__ == "__main__":
    raise SystemExit(main(__name__))


def stability_map(quick: bool) -> dict:
    """Where the scheme fails: time-step factor x stabilisation (artificial viscosity alpha,
    delta-SPH on/off) at a coarse spacing, to T = 2.  Noisy: the particle-scale pressure noise
    (RMS of p minus its kernel average, over rho0 g H, time-averaged) above 10 %.  Measured at
    n_across = 15, T = 3: 4.6 % with the default alpha 0.01 + delta 0.1 (4.3 % with alpha 0.1),
    210 % with neither: the checkerboard of undamped weak compressibility."""
    cfls = (0.1, 0.25, 0.5, 0.75, 1.0) if not quick else (0.25, 0.5, 1.0)
    alphas = (0.0, 0.01, 0.1)
    y = {f"alpha={a:g}, delta={'0.1' if d else 'off'}": {"alpha": a, "delta": d}
         for d in (0.0, 0.1) for a in alphas}
    return dict(title="dam-break-2d: time-step factor x stabilisation, n_across = 15, to T = 2",
                x_param="cfl", x_label="time-step factor (acoustic CFL and force limit)", x_values=cfls,
                y_label="stabilisation", y_values=y, noise_metric="pressure_noise", noise_bound=0.10,
                base={"n_across": 15, "t_end": 2.0 * (0.146 / (2 * 9.81)) ** 0.5})
