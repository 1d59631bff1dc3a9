"""NTHMP benchmark 4: a solitary wave runs up a plane beach (Synolakis 1987), on the flume of cases/_flume.py.

Flume frame: x toward the beach, the offshore wall (or paddle) at x = 0, flat bed of depth ``depth``
to the beach toe, then the plane beach 1:``beach_cot`` rising through the still-water shoreline to a
dry beach 1.2 d high (enough for R/d up to about 1) closed by an end wall.  The lab frame (the
profiles' x/d) runs from the initial shoreline, positive offshore: x_lab = x_shore - x.

Wave (``generation``):
  * ``initial``: BP4's initial condition, eta = H sech^2(gamma (x_lab - x_s)/d), gamma = sqrt(3H/(4d)),
    crest at x_s = d cot(beta) + d acosh(sqrt 20)/gamma (so eta = H/20 at the toe), u = eta sqrt(g/d)
    toward the beach (cases/_flume.initial_solitary); lab t = 0 at the start;
  * ``piston``: a solitary-wave piston at x = 0 moving with the depth-averaged speed of ``piston_wave``'s
    wave (Goring 1978; reference/solitary.GoringPiston): Rayleigh's by default (Guizien & Barthelemy 2002),
    Goring's Boussinesq or Grimshaw's; lab t = 0 when the crest passes x_s in theory, t0 + x(x_s)/c.
    Measured at H/d = 0.3, dx = 0.01 (2026-12-24 session 22, 1 thread beside another run, about 260 s
    each): Rayleigh's wave is 0.272 d high at t/T = 5, runs up to R/d = 0.529 and reads the profiles 0.0359 d
    from the lab's; Goring's Boussinesq wave 0.258 d, 0.485 and 0.0287 d (the lab read R/d 0.55).  The higher
    wave climbs closer to the lab's run-up but leads the lab's profiles more: SPH's crest runs about 1 % fast
    over the flat (composite-beach docstring).
Offshore the water reaches acosh(sqrt 500)/gamma d behind the crest (eta = H/500 at the wall).

Default spacing dx = 7.5 mm (d/20 at the default d = 15 cm; 1 cm until 2026-12-24 session 24): the largest of
the stored spacings at which the run-up meets the issue's 10 % against the lab at every H/d the lab ran that
the sweep holds (benchmarks/results/bp4_runup_sweep.csv, the still water in bed-fitted columns, 1 thread beside
another run; R/d at dx = 1 cm / 7.5 mm, error against the lab's runs near that H/d): H/d = 0.1: 0.242 / 0.260
(lab 0.284: -14.9 / -8.4 %); 0.2: 0.401 / 0.409 (0.432: -7.3 / -5.4 %); 0.3: 0.491 / 0.514 (0.55: -10.7 / -6.6 %);
0.45: 0.640 / 0.659 (0.687: -6.9 / -4.0 %); 0.6: 0.773 / 0.769 (0.798: -3.2 / -3.6 %).  The run-up converges from
below up to H/d = 0.45 (at 5 mm 0.532 for H/d = 0.3, 0.274 for 0.1, -3.5 %, 0.418 for 0.2, -3.3 %, 0.674 for 0.45,
-1.9 %; 0.839 for 0.6, +5.2 %, past the lab's between 7.5 and 5 mm; H/d = 0.05 there, its wave 1.5 spacings high, 0.168 against 0.195, -13.8 %: unresolved).  At 7.5 mm the lab's case costs 12663 particles, 43683 steps, 394 s on one
thread (1 cm: 7813, 32788, 188 s).  At another depth the default is d/20 as well (``dx`` = 0, the default, is
depth / D_OVER_DX; 7.5 mm at every depth until 2026-12-24 session 26): the flume is Froude-similar, the same d/dx
reads the same R/d (tests/test_flume.py); ``--set dx=...`` sets a spacing of one's own.

Measurements at every output (every T/2, T = sqrt(d/g)): the surface elevation on a grid of x/d
(the colour-function level set of cases/_flume.surface_elevation; on dry beach the bed itself) and the
wet contact line (cases/_flume.contact_line).  profiles.csv interpolates the profiles linearly in time
to the lab times (t/T = 15, 20, 25, 30 for H/d = 0.3; 30..70 for H/d = 0.0185) and every 5 T.

Zero (``gauge_zero``, since 2026-12-21 session 17; default ``still``): each profile point is read from its
own settled still water, measured in a companion run of the same flume without the wave (:func:`rest_readings`,
REST_TIME = 6 T, about 1/9 of the default run's steps, counted in its cost), as composite-beach zeroes its
gauges on the still water before its wave maker moves and a lab zeroes its own; ``nominal`` reads above the
nominal level, as every figure below dated before session 17 does (``profile_error_lab_nominal_over_d`` is
written either way; ``rest.csv`` holds the zero).  SPH's still water laid on the lattice (until 2026-12-24
session 23) read 0.21 dx under the nominal level over the flat and the offshore slope (x/d 3-20) and 0.44 dx
where it is 1-3 spacings deep (x/d 1-3) at the default dx = 1 cm: its top row settled 0.28 dx in 1 T.  That was
read as the lattice packing (the volume m/rho unchanged); it was the water falling into the gap the lattice
left over the slope (cases/_flume.fluid_lattice: dz/2 x the slope's length, 3.1 mm of level over the flume at
1 cm), and the hollow it left ran offshore.  In bed-fitted columns (``water_layout=bed-fitted``, the default
since session 23) the zero reads -0.009 to +0.011 dx over x/d 10-20 at the quick dx (test_flume), and the
figures of the next paragraph are the lattice's.  Measured
(defaults, dx = 1 cm, 1 thread beside other runs): profiles 0.0250 d against the lab (nominal 0.0282 d; t/T =
15 / 20 / 25 / 30: 0.033 / 0.038 / 0.013 / 0.014 d, nominal 0.037 / 0.042 / 0.019 / 0.012 d; the signed error
offshore of x/d = 10 from -0.010 to -0.014 d at t/T = 20-30 to -0.001 to +0.006 d), 0.0101 d from the
dispersive reference up to its breaking point (nominal 0.0180 d), R/d unchanged (0.557: the contact line is
read from its own rest position).  At the quick dx = 2 cm: 0.0366 d (nominal 0.0395 d), 0.0512 d at t/T = 15
alone (nominal 0.0502 d); 0.0308 / 0.0235 / 0.0222 d at 1.5 cm / 7.5 / 5 mm (nominal 0.0339 / 0.0265 / 0.0244 d;
benchmarks/results/flume_convergence.csv, R/d 0.474 / 0.573 / 0.570).

Run-up, two readers (both in shoreline.csv): ``runup_over_d``, the colour-function wet contact line
(cases/_flume.contact_line) from its rest position (the particles' water ends about a spacing below the
still-water shoreline), and ``runup_tip_over_d``, the tip of the tongue (cases/_flume.tongue_tip: the
furthest bed particle the water reaches through particles within the kernel support of each other,
half a spacing on), also from its rest position (until 2026-12-15 session 3 it was read from the
still-water level, where it stands 0.067 d (dx = 0.01) to 0.099 d (dx = 0.02, d = 0.2 m) lower at rest).
On still water both read zero but for the free-slip shoreline's creep (0.02 d by t/T = 3 at dx = 0.02,
tests/test_flume.py; about 0.045 d after 6 T, then still).  The lab's 0.55 (the issue's)
is a maximum; its profiles show the tongue at x/d = -6.1 (R/d 0.31) at t/T = 30, their last time.

Walls are free-slip by default (``wall_slip``; cases/_flume's docstring): the no-slip walls' artificial
viscosity is a bed friction a thousand times water's that stalls the thin tongue.  Monaghan's wall
repulsion is off by default (``repulsion_range`` = 0): the tongue slides one particle thick over the
bed's particles, and the repulsion's range (0.75 dx) turns each of them into a bump that brakes it; the
bed's Adami pressure holds the water without it.  Measured (2026-12-15, defaults: free-slip, no
repulsion, dx = 0.01, 7664 particles, 24955 steps, 137 s of CPU): R/d = 0.511 (error 0.07 against the
lab's 0.55; tip 0.499 from the still-water level, 0.566 from its rest position, session 3), the tongue at t/T = 30 at x/d = -6.4 (lab -6.1), profiles 0.029 d; up to 38
fluid centres (of 6000) dip under the bed outline, none closer than 0.34 dx to a bed particle; dx = 0.02:
R/d = 0.309 (tip 0.251), profiles 0.058 d, 17 s.  The figures below are with the repulsion on.  Measured 2026-12-15
(H/d = 0.3, 1 thread, loaded machine; CPU seconds): dx = 0.01, 7664 particles, 25163 steps, 174 s:
R/d = 0.433 (tip 0.376; no-slip 0.310), profiles 0.029 d; dx = 0.02, 2560 particles, 12224 steps, 28 s:
R/d = 0.291 (tip 0.242; no-slip 0.259), profiles 0.058 d; dx = 0.0075 to t/T = 32, 12465 particles, 23667
steps, 240 s: R/d = 0.425 (tip 0.375) and still rising at t/T = 32, the tongue at t/T = 30 at the lab's
x/d = -6.1, profiles 0.028 d.  The wave reaches the toe with its height (crest 0.312 d at t/T = 5 and 10,
dx = 0.01); the free-slip shoreline creeps 0.04 d up the beach as the still water settles before it.  At dx = 0.02 (and to a lesser degree 0.01) the
tongue beyond x/d = -5 is a chain of single particles with gaps wider than the support.  Variants at
dx = 0.02 (R/d colour / tip): no wall repulsion 0.309 / 0.251, alpha = 0 0.267 / 0.213 (the tongue breaks
up), the PEC step diverged.  (Session 2's dx = 0.02 figures had the still water a row short, see
cases/_flume.fluid_lattice; with the bottom row, 2026-12-15 session 3: R/d = 0.381, tip 0.461, profiles
0.041 d, 2659 particles, 12353 steps, 38 s of CPU under load.)

Profile error by lab time and region (2026-12-15 session 3, defaults, dx = 0.01; x/d > 10 / 0 < x/d <= 10 /
the dry beach; python -m sph run solitary-beach): t/T = 15: 0.037 d (0.039 / 0.036 / -), 20: 0.045 d
(0.016 / 0.069 / -), 25: 0.019 d (0.013 / 0.021 / 0.027), 30: 0.013 d (0.012 / 0.013 / 0.013); mean 0.0294 d.
The systematic part is a phase lead: the SPH crest runs on the beach as it did on the flat bed (x/d = 8.3
at t/T = 14 against the flat-bed x_s - 1.14 t = 8.5; 2026-12-20 session 10, every T from t/T = 5 to 15 within
0.4 d of x_s - 1.14 t, while the depth under it falls from d to 0.37 d and sqrt(g (h + eta)) to 0.84
sqrt(g d); from t/T = 13 to 17 it runs 1.02 sqrt(g d), a bore's speed there, 1.01: the wave steepens
as a non-dispersive one would, less than the shallow-water model's, which leads further) and reaches the
lab's crest positions about 1.2 T early (crest at t/T = 15: x/d = 7.4, lab 8.4; at 20: 2.3, lab 3.7);
the SPH profile 1.05 / 1.3 / 1.4 / 2.2 T earlier matches each lab profile within 0.014 / 0.015 /
0.010 / 0.009 d, and one shift of 1.25 T for all gives 0.013 d.  What it is not: the lab's datum (SPH's
offshore level reads +0.004 d at t = 0); the kernel's 4 % flat-bed excess speed at h = 1.5 dx (cases/_flume:
at h = 2 dx, dx = 0.01, 8585 particles,
18871 steps, 178 s, the lead is 1.15 T, profiles 0.0289 d, R/d 0.495); the initial wave (with
``initial_velocity=solitary``, u = c eta/(d + eta), which keeps the crest at H where BP4's long-wave
velocity lifts it to 1.085 H: profiles 0.0258 d (t/T = 15..30: 0.035 / 0.038 / 0.017 / 0.011 d), the lead
1.15 T, R/d = 0.494 (error 0.102; tip 0.532), 7664 particles, 25070 steps, 138 s).  Nor the way the
wave is made (2026-12-21 session 11, 1 thread beside two other runs: ``generation=piston``, Goring's paddle
and its own theoretical clock, t = 0 when the theory's crest passes x_s: 8006 particles, 33250 steps, 303 s;
its wave reaches the toe 17 % low, crest 0.25 d at t/T = 5 and 10, yet stands at t/T = 15 at x/d = 7.5
against the initial wave's 7.4 and the lab's 8.4: profiles 0.0276 d, R/d 0.501).  Left open until session
14: the lab's time origin (its header's convention, t = 0 with the crest at x_s, is what the case uses) or
a shoaling speed that the SPH crest does not lose.  The dispersive reference (:func:`sgn_comparison`,
2026-12-21 session 14) rules out the second: up to its breaking point (t/T = 13.8) SPH's crest climbs the
slope at the Serre-Green-Naghdi crest's speed, 0.3-0.4 d ahead of it from t/T = 4 on at dx = 1 cm (set on
the flat bed as each model settles BP4's initial wave), and that model, run on unbroken, leads the lab's
t/T = 15 crest by 0.5-0.75 d itself; on the non-breaking H/d = 0.0185 it fits the lab's t/T = 30 profile best
with its clock 0.25 T early.  So of SPH's 1.2 T about half is what a dispersive model also shows against this lab
record, and the rest is the flat-bed settling of an initial wave that is not an exact solitary wave.
With bed-fitted water at 7.5 mm (2026-12-24 session 26, 1 thread each, two runs side by side) h = 2 dx brings
SPH nearer the dispersive model (its crest 0.19 d ahead of it against h = 1.5 dx's 0.27 d, the profiles 0.0034 d
from it against 0.0064 d) and not nearer the lab (0.0203 d against 0.0201 d): what is left against the lab is
the model class's own distance from this record.  It runs H/d = 0.3 up to R/d 0.530 (-3.6 %; 13889 particles,
32887 steps, 511 s) but H/d = 0.1 to 0.253 (-10.9 %, out of the target; 18317, 28330, 533 s), so h = 1.5 dx stays.  BP4's
long-wave velocity stays the default, as the benchmark prescribes.

Bed friction (``bed_friction``, default Cf = 0.005 since 2026-12-21 session 12; sph/terms/bed_friction.py, the
quadratic bed shear tau = rho Cf |u| u of the depth-averaged codes, spread over the water within the kernel's
reach of the bed).  Cf was fixed before the fine runs: 5e-3 is what Basilisk's Green-Naghdi BP4 uses (tuned
there to the lab's run-up, so not an independent value), and Manning's n = 0.01 for the lab's painted steel gives g n^2 / H^(1/3) = 0.0046 at the tongue's 1 cm.  Without
it (by spacing, 2026-12-21 session 11, 1 thread beside other runs; benchmarks/flume_convergence.py, the
report's "Flume convergence" section, rows "no bed friction"): dx = 0.02 / 0.015 / 0.01 / 0.0075 / 0.005:
R/d 0.363 / 0.442 / 0.500 / 0.584 / 0.698 (error against the lab's 0.55: 0.34 / 0.20 / 0.092 / 0.063 / 0.27),
profiles 0.0406 / 0.0349 / 0.0294 / 0.0274 / 0.0255 d; 2659 / 3991 / 7664 / 12465 / 25445 particles, 12326 /
16508 / 24927 / 33266 / 50565 steps, 20 / 42 / 224 / 387 / 1620 s.  That run-up was not converged: it passed
the lab's near dx = 8 mm and went on rising (the default's 0.50 was a crossing), the tongue running faster as
it thinned (at t/T = 30 at x/d = -6.6 / -7.7 / -9.1 at 1 / 0.75 / 0.5 cm, lab -6.1), as in the frictionless
shallow-water model (R/d 0.43 / 0.63 / 0.88 at t/T = 30 / 35 / 45, :func:`nswe_comparison`).  With Cf = 0.005
(2026-12-21 session 12, 1 thread beside another run): dx = 0.02 / 0.015 / 0.01 / 0.0075 / 0.005: R/d 0.383 /
0.416 / 0.550 / 0.563 / 0.566 (error 0.30 / 0.24 / 0.0001 / 0.024 / 0.030), profiles 0.0401 / 0.0336 / 0.0280 /
0.0262 / 0.0246 d; 12226 / 16317 / 24509 / 32646 / 48907 steps, 42 / 37 / 197 / 373 / 1003 s; the tongue
at t/T = 30 at x/d = -6.4 / -7.3 / -7.6 (1 cm / 7.5 mm / 5 mm).
The run-up converges (+0.003 over the last refinement, against +0.114 without friction) to 3 % above the
lab's; at 1 cm it is no better known than the run-to-run spread of a breaking tongue: Cf = 0.0025 read 0.492
there (and the frictionless 0.500), both under the 0.550 of Cf = 0.005.  The profiles fall 0.0016 d per
refinement, towards the phase lead's floor, not towards 0.02 d.  The non-breaking law (H/d = 0.0185) is
frictionless theory that the lab matched: quadratic in the speed, the shear there is (0.0185 / 0.3)^2, about
1/260, of the breaking case's, and its runs keep the same default.

Other waves, depths and slopes, with the lattice's still water (today's, bed-fitted, under "Default spacing"
above; 2026-12-21 session 13; the defaults, bed friction included, unchanged;
benchmarks/results/bp4_runup_sweep.csv, the report's BP4 run-up chart; 1 thread beside another run).  Against
the lab's runs near each H/d (:func:`lab_runup`), d = 15 cm, dx = 10 / 7.5 mm: H/d = 0.2: R/d 0.439 / 0.418
(lab 0.432; 0.459 at 5 mm); 0.45: 0.681 / 0.730 (0.687; 0.718 at 5 mm); 0.6: 0.832 / 0.842 / 0.877 at 10 / 7.5 / 5 mm
(0.798: +4.3 / +5.5 / +9.85 %, rising, not converged): within 10 % at every spacing, as H/d = 0.3's 0.550 /
0.563 / 0.566.  H/d = 0.1 runs up too far: 0.329 / 0.332 / 0.314
/ 0.312 at 10 / 7.5 / 5 / 3.75 mm (lab 0.284; +16 / +17 / +10.5 / +9.96 %), settling about 10 % high as the wave
(1.5 / 2 / 3 / 4 spacings high) is resolved: the thin tongue's bed shear is spread over at least a kernel's
depth (the likely cause, not measured; it was not: in bed-fitted columns, session 24, H/d = 0.1 reads 0.242 /
0.260 at 10 / 7.5 mm, 15 / 8 % under the lab, converging from below as H/d = 0.3 does).  Not the wave it brings: against the dispersive reference up to its
breaking point (:func:`sgn_comparison`, McCowan's limit at t/T = 25.6, x/d = 3.35; 2026-12-21 session 14, to
t/T = 27) SPH's crest is 0.41 / 0.30 / 0.31 d ahead on the way in (mean over t/T = 9-17, set on the flat) and
0.89 / 0.38 / 0.32 d at t/T = 25 at dx = 10 / 7.5 / 5 mm, its height 0.90 / 0.92 / 0.96 of the model's, the
profiles 0.015 / 0.011 / 0.008 d apart (10155 / 16710 / 34580 particles, 137 / 280 / 663 s): at 5 mm the
wave reaches the break point as the model's, a little lower, so the excess forms after breaking; H/d = 0.05 at 5 mm (1.5 spacings
high) 0.2145 (lab 0.195, +10 %).  The flume is Froude-similar: at
d = 30 cm and dx = 2 cm (the same d/dx) R/d reads the 15 cm runs' to 7 digits (0.4391 at H/d = 0.2, 0.5500
at 0.3; tests/test_flume.py).  On a 1:10 beach (no lab record) R/d 0.780 / 0.813 at 10 / 7.5 mm against
the shallow-water model's 0.727 with the same friction.  The default end follows the wave and the slope
(:meth:`Config.run_time`).

Metrics: ``runup_over_d`` (highest contact line / d), ``runup_tip_over_d``, ``runup_rel_error_law`` (against Synolakis'
R/d = 2.831 sqrt(cot beta) (H/d)^(5/4), for a wave that does not break: H/d <= 0.045 on the lab's 1:19.85, 0.045
(19.85 / cot beta)^2 on another slope, reference/solitary.law_max_h_over_d; else NaN), ``runup_rel_error_lab``
against ``runup_lab_over_d`` (on the lab's 1:19.85 beach: the issue's R/d = 0.55 at H/d = 0.3, at any other
H/d from 0.005 to 0.633 the local fit through Synolakis' 77 measured runs, :func:`lab_runup`; NaN on another
slope), ``runup_lab_scatter`` (those runs' rms spread about the fit), ``profile_error_lab`` (mean
|eta_sph - eta_lab| / H over the lab points, for a lab H/d) and ``profile_error_lab_over_d`` (the same / d).
c0 = c_factor sqrt(g d) (1 + H/d) (the crest's particle speed is about sqrt(g d) H/d).  The tongue can run
faster than sqrt(g d) (1 + H/d): at dx = 0.01 (the default until session 24) a particle reaches 1.78 m/s at t/T = 22.5, c0
only 8.9 x it, and the case warns after the run (cases/_flume.fast_flow).  With c_factor = 13 (10.6 x;
2026-12-20 session 10, 7664 particles, 32056 steps, 179 s on 1 thread: python -m sph run solitary-beach
--set c_factor=13) R/d reads 0.508 (0.4996 at c_factor 10, the same day) and the profiles 0.0298 d
(0.0294 d): the speed of sound does not set either.
"""
from __future__ import annotations

import math
import sys
from dataclasses import dataclass, replace

import numpy as np
import pandas as pd

from reference.solitary import (
    BP4_LAB_COT,
    GoringPiston,
    bp4_lab_runup,
    bp4_profiles,
    lab_runup_near,
    law_max_h_over_d,
    synolakis_runup,
)
from sph.case import CaseResult, config_params
from sph.config import ConfigError, check_memory, param

from . import _flume as fl
from ._common import main

NAME = "solitary-beach"
DESCRIPTION = "NTHMP BP4: solitary-wave run-up on a 1:19.85 plane beach against Synolakis (1987)"
EQUATIONS = "(4), (5), (9)"

LAW_STEEP_COT = 10.0             # steeper than 1:10 the law reads 7 % or more under the shallow-water model
LAB_RUNUP = {0.3: 0.55}          # R/d of the lab's breaking case (issue 14)
LAB_TIMES = {0.0185: (30, 40, 50, 60, 70), 0.3: (15, 20, 25, 30)}
DRY_BEACH = 1.2                  # dry beach height above still water / d
D_OVER_DX = 20.0                 # the default spacing, depth / dx (7.5 mm at the default 15 cm; session 24)
TAIL = math.acosh(math.sqrt(500.0))   # offshore water behind the crest: eta = H/500 at the wall
REST_TIME = 6.0                  # gauge_zero=still: the still-water companion run's length / T
REST_FROM = 2.5                  # ... and where its readings' mean starts / T (the top row settles in 1 T)


@dataclass(frozen=True)
class Config(fl.FlumeNumerics):
    depth: float = param(0.15, positive=True, help="offshore still-water depth d [m]")
    H_over_d: float = param(0.3, positive=True, max=0.8, help="solitary-wave height / depth H/d (0, 0.8]")
    beach_cot: float = param(19.85, positive=True, min=1.0, help="beach slope cot(beta) (1:cot)")
    generation: str = param("initial", choices=("initial", "piston"),
                            help="initial: BP4's sech^2 wave with u = eta sqrt(g/d); piston: Goring (1978) paddle")
    piston_wave: str = param("rayleigh", choices=("rayleigh", "boussinesq", "grimshaw"),
                             help="generation=piston: the solitary wave whose depth-averaged speed the paddle "
                                  "follows: rayleigh (Guizien & Barthelemy 2002), boussinesq (Goring 1978) or "
                                  "grimshaw (Grimshaw 1971)")
    initial_velocity: str = param("long-wave", choices=("long-wave", "solitary"),
                                  help="generation=initial: u = eta sqrt(g/d) (BP4's long-wave prescription) "
                                       "or u = c eta/(d + eta) (the solitary wave's own mass flux)")
    dx: float = param(0.0, nonnegative=True,
                      help=f"particle spacing [m]; 0 = depth/{D_OVER_DX:g} at any depth (7.5 mm at the default: "
                           "the largest meeting the run-up target at H/d 0.1-0.6; the flume is Froude-similar)")
    h_factor: float = param(1.5, min=1.2, max=2.0, help="smoothing length over spacing h/dx")
    wall_slip: str = param("free-slip", choices=("no-slip", "free-slip"),
                           help="walls: free-slip (the lab's smooth beach; no viscous pairs with walls) or no-slip")
    bed_friction: float = param(0.005, nonnegative=True, max=0.1,
                                help="Cf of the bed shear rho Cf |u| u (0 = off; the lab's painted steel beach: "
                                     "Manning n = 0.01 at the tongue's 1 cm depth, g n^2 / H^(1/3) = 0.0046)")
    repulsion_range: float = param(0.0, nonnegative=True, max=1.0,
                                   help="Monaghan (1994) wall repulsion range r0 / dx (0 = off: the bed's "
                                        "pressure holds the tongue, the repulsion's bumps brake it)")
    nswe_dx: float = param(0.01, nonnegative=True, max=0.1,
                           help="cell size / d of the shallow-water reference (reference/nswe.py; 0 = off)")
    sgn_dx: float = param(0.025, nonnegative=True, max=0.1,
                          help="grid spacing / d of the dispersive Serre-Green-Naghdi reference, up to breaking "
                               "(reference/sgn.py; 0 = off)")
    t_end: float = param(0.0, nonnegative=True,
                         help="end time on the lab clock [s] (0 = past the maximum run-up: Config.run_time)")
    output_every: float = param(0.0, nonnegative=True, help="output interval [s] (0 = sqrt(d/g)/2)")
    gauge_zero: str = param("still", choices=("still", "nominal"),
                            help="still: the profiles zeroed on the flume's settled still water (a short run "
                                 "without the wave), as a lab zeroes its gauges and composite-beach its own; "
                                 "nominal: above the nominal still-water level")

    def __post_init__(self):
        if self.dx == 0.0:   # the default: d/dx = D_OVER_DX, the same resolution (and R/d) at any depth
            object.__setattr__(self, "_derived_fields", ("dx",))   # sph.config.apply_overrides derives it again
            if isinstance(self.depth, (int, float)) and math.isfinite(self.depth) and self.depth > 0:
                object.__setattr__(self, "dx", round(self.depth / D_OVER_DX, 12))
            # else dx stays 0 and validation names the depth, not a spacing derived from it

    def check(self):
        super().check()
        if not 0.0 < self.H_over_d <= 0.8:
            raise ConfigError(f"parameter 'H_over_d' must lie in (0, 0.8], got {self.H_over_d:g}")
        if self.depth < 6 * self.dx * (1 - 1e-9):   # dx = depth/6 itself passes (0.15 / 6 rounds below 0.025)
            raise ConfigError(f"parameter 'dx' ({self.dx:g} m) must be at most depth/6 ({self.depth / 6:g} m)")
        if self.generation != "piston" and self.piston_wave != "rayleigh":
            raise ConfigError(f"parameter 'piston_wave' is read only with generation=piston (this run: "
                              f"generation={self.generation}); set generation=piston or leave piston_wave out")
        if self.t_end and self.t_end <= 0.5 * self.T:
            raise ConfigError(f"parameter 't_end' ({self.t_end:g} s) must exceed T/2 = {0.5 * self.T:g} s")
        L = self.geometry()["x_end"]
        check_memory(L * self.depth * 2.0 / self.dx**2, 2)

    @classmethod
    def quick(cls):
        return cls(dx=0.02)

    @property
    def T(self) -> float:
        return math.sqrt(self.depth / self.g)

    @property
    def H(self) -> float:
        return self.H_over_d * self.depth

    def run_time(self) -> float:
        """The default end on the lab clock [s]: the crest's arrival at the shoreline at its flat-bed speed,
        x_s / sqrt(g d (1 + H/d)), then (1.2 cot(beta) + 15 H/d + 5) T for the run-up, and at least the lab's
        last profile time.  Fitted, with 9-14 T to spare, to when the shallow-water model with Cf = 0.005
        reaches its maximum run-up (reference/nswe, 2026-12-21 session 13): t/T = 56.5 / 49 / 46 / 45.5 at
        H/d = 0.0185 / 0.1 / 0.3 / 0.6 on 1:19.85 (this gives 70 / 57 / 55 / 56), 35 / 26.5 at H/d = 0.0185
        / 0.6 on 1:10 (46 / 37), 97.5 / 82.5 on 1:40 (111 / 96); SPH peaks earlier still (t/T = 38.5-43 at
        H/d = 0.2-0.6 on 1:19.85, 23.5 at 0.3 on 1:10).  Until 2026-12-21 it was 45 T for every wave,
        which ends before the run-up's maximum for smaller waves and gentler beaches (H/d = 0.1, dx =
        7.5 mm: still rising at 45 T)."""
        x_s = self.geometry()["x_s"] / self.depth
        t = x_s / math.sqrt(1.0 + self.H_over_d) + 1.2 * self.beach_cot + 15.0 * self.H_over_d + 5.0
        return max(t, *LAB_TIMES.get(round(self.H_over_d, 4), (0.0,))) * self.T

    def law(self) -> float:
        return float(synolakis_runup(self.H_over_d, self.beach_cot))

    def law_applies(self) -> bool:
        """The wave climbs this beach without breaking (reference/solitary.law_max_h_over_d: H/d <= 0.045 on
        the lab's 1:19.85, scaled by the slope elsewhere), so Synolakis' law is its reference run-up."""
        return self.H_over_d <= law_max_h_over_d(self.beach_cot)

    def geometry(self) -> dict:
        d, cot = self.depth, self.beach_cot
        gamma = math.sqrt(0.75 * self.H_over_d)
        half = d * math.acosh(math.sqrt(20.0)) / gamma
        back = d * TAIL / gamma
        piston = self.generation == "piston"
        stroke = GoringPiston(self.H, d, self.g, wave=self.piston_wave).stroke if piston else 0.0
        x_crest = back + stroke
        x_toe = x_crest + half
        x_shore = x_toe + d * cot
        x_end = x_shore + DRY_BEACH * d * cot
        return dict(x_crest=x_crest, x_toe=x_toe, x_shore=x_shore, x_end=x_end, x_s=d * cot + half)


def spec_of(cfg: Config) -> tuple[fl.FlumeSpec, float]:
    """The flume for a config, and the run time at lab t = 0."""
    d, g = cfg.depth, cfg.g
    ge = cfg.geometry()
    bed = np.array([[0.0, 0.0], [ge["x_toe"], 0.0], [ge["x_end"], DRY_BEACH * d + d]])
    speed = math.sqrt(g * d) * (1.0 + cfg.H_over_d)
    kw = dict(bed=bed, level=d, x_paddle=0.0, beach=(ge["x_toe"], ge["x_end"]), wall_height=DRY_BEACH * d + d,
              speed=speed)
    if cfg.generation == "initial":
        return fl.FlumeSpec(solitary=(cfg.H, ge["x_crest"]), solitary_velocity=cfg.initial_velocity, **kw), 0.0
    wave = fl.GoringPaddle(cfg.H, d, g, wave=cfg.piston_wave)
    t_lab0 = wave.p.t0 + ge["x_crest"] / wave.p.c
    return fl.FlumeSpec(wave=wave, **kw), t_lab0


def scene_preview(cfg: Config) -> dict:
    """The t = 0 geometry (bed, walls, water, gauges) without running (for the GUI)."""
    spec, _ = spec_of(cfg)
    return fl.scene_preview(spec, cfg.dx, cfg.h)


def lab_times(cfg: Config, t_end_lab: float) -> list:
    lab = LAB_TIMES.get(round(cfg.H_over_d, 4), ())
    every5 = list(np.arange(5, t_end_lab / cfg.T + 1e-9, 5.0))
    return sorted(set(float(t) for t in (*lab, *every5) if t * cfg.T <= t_end_lab + 1e-9))


def lab_runup(cfg: Config) -> tuple[float, float]:
    """The lab's R/d for this wave on the lab's 1:19.85 beach, and the relative scatter of the lab's runs
    there (NaN, NaN on another slope or outside the runs' H/d, 0.005..0.633).  At H/d = 0.3 the issue's
    0.55; elsewhere the local fit through Synolakis' (1987) 77 measured runs near H/d
    (reference/solitary.lab_runup_near: 0.284 at H/d = 0.1, 0.432 at 0.2, 0.543 at 0.3, 0.687 at 0.45,
    0.798 at 0.6; the runs scatter 1.4-5 % about it).  The lab ran depths of 6-38 cm; R/d is read as
    depth-free (the runs at one H/d and different depths agree within their scatter)."""
    if abs(cfg.beach_cot - BP4_LAB_COT) > 1e-6:
        return math.nan, math.nan
    near = lab_runup_near(cfg.H_over_d)
    if near is None:
        return math.nan, math.nan
    return LAB_RUNUP.get(round(cfg.H_over_d, 4), near[0]), near[2]


def profile_at(t: float, t_lab: np.ndarray, prof: np.ndarray) -> np.ndarray:
    """The surface along the profile grid at time ``t`` (t/T) from the run's outputs ``prof`` (one row per
    output time ``t_lab``, one column per grid x): linear between outputs, held beyond them (np.interp's
    rule, every column at once)."""
    if len(t_lab) < 2 or t <= t_lab[0]:
        return prof[0].copy()
    if t >= t_lab[-1]:
        return prof[-1].copy()
    k = int(np.searchsorted(t_lab, t, side="right")) - 1
    w = (t - t_lab[k]) / (t_lab[k + 1] - t_lab[k])
    return (1.0 - w) * prof[k] + w * prof[k + 1]


def run(cfg: Config, out_dir=None, vtk: bool = False, progress: bool = True) -> CaseResult:
    spec, t_lab0 = spec_of(cfg)
    d, T, H = cfg.depth, cfg.T, cfg.H
    if line := fl.unresolved_wave(H, cfg.dx):
        print(f"{NAME}: warning: {line}", file=sys.stderr)
    ge = cfg.geometry()
    t_end_lab = cfg.t_end or cfg.run_time()
    x_grid = np.round(np.arange(-DRY_BEACH * cfg.beach_cot, 20.0 + 1e-9, 0.1), 6)  # x/d, lab frame
    x_flume = ge["x_shore"] - x_grid * d
    x_flume = x_flume[(x_flume > 0.5 * cfg.dx)]
    x_grid = x_grid[: x_flume.size]
    spec.gauges = {f"p{k}": float(x) for k, x in enumerate(x_flume)}
    res = fl.run_flume(spec, cfg, t_lab0 + t_end_lab, cfg.output_every or 0.5 * T, out_dir, vtk, progress,
                       desc=NAME)
    h = res.history
    t_lab = (h.t.to_numpy() - t_lab0) / T
    zb = fl.ground_profile(res.scene.spec.bed, x_flume) - d
    raw = h[list(spec.gauges)].to_numpy(dtype=float)
    rest, still = rest_readings(spec, cfg, progress) if cfg.gauge_zero == "still" else (np.zeros(x_flume.size), None)
    prof = np.where(np.isnan(raw), zb[None, :], raw - rest[None, :]) / d   # dry beach: the surface is the bed
    prof_nominal = np.where(np.isnan(raw), zb[None, :], raw) / d
    times = lab_times(cfg, t_end_lab)
    rows = []
    for tt in times:
        if t_lab[0] <= tt <= t_lab[-1]:
            eta = profile_at(tt, t_lab, prof)
            rows.append(pd.DataFrame({"t_over_T": tt, "x_over_d": x_grid, "eta_over_d": eta}))
    profiles = pd.concat(rows, ignore_index=True) if rows else pd.DataFrame(columns=["t_over_T", "x_over_d",
                                                                                        "eta_over_d"])
    shore = pd.DataFrame({"t_over_T": t_lab, "x_over_d": (ge["x_shore"] - h.shore_x) / d,
                          "runup_over_d": h.runup / d, "tip_x_over_d": (ge["x_shore"] - h.tip_x) / d,
                          "runup_tip_over_d": h.runup_tip / d})
    after = t_lab >= 0
    runup = float(np.nanmax(h.runup[after])) / d if after.any() else math.nan
    if runup > 0.9 * DRY_BEACH:
        print(f"{NAME}: warning: the run-up (R/d = {runup:.3f}) reached the top of the dry beach "
              f"({DRY_BEACH:g} d above still water): the maximum may be cut there", file=sys.stderr)
    runup_tip = float(np.nanmax(h.runup_tip[after])) / d if after.any() else math.nan
    if cfg.law_applies() and cfg.beach_cot < LAW_STEEP_COT:
        print(f"{NAME}: warning: Synolakis' law reads low on a beach steeper than 1:{LAW_STEEP_COT:g} "
              f"(1:{cfg.beach_cot:g} here): 7 % under the shallow-water model on 1:10, 13 % on 1:5, 20 % on 1:2.75 "
              "(reference/solitary.law_max_h_over_d); read runup_rel_error_law beside runup_rel_error_nswe",
              file=sys.stderr)
    metrics = {"runup_over_d": runup, "runup_tip_over_d": runup_tip, "runup_law_over_d": cfg.law(),
               "runup_rel_error_law": (abs(runup - cfg.law()) / cfg.law() if cfg.law_applies() else math.nan),
               "max_speed": float(h.max_speed.max()),
               "c0_over_max_speed": cfg.c_factor * spec.speed / max(float(h.max_speed.max()), 1e-12),
               "mass_drift": 0.0}
    lab_r, lab_scatter = lab_runup(cfg)
    metrics["runup_lab_over_d"], metrics["runup_lab_scatter"] = lab_r, lab_scatter
    metrics["runup_rel_error_lab"] = abs(runup - lab_r) / lab_r
    lab = bp4_profiles(cfg.H_over_d)
    e = lab_profile_error(lab, t_lab, x_grid, prof)
    metrics["profile_error_lab_over_d"], metrics["profile_error_lab"] = e, e / cfg.H_over_d
    metrics["profile_error_lab_nominal_over_d"] = lab_profile_error(lab, t_lab, x_grid, prof_nominal)
    wet = (x_grid >= 0.0) & (rest != 0.0)
    metrics["profile_rest_mean_over_d"] = float(np.mean(rest[wet])) / d if wet.any() else 0.0
    metrics["still_water_steps"] = still.n_steps if still else 0
    series = {"profiles.csv": profiles, "shoreline.csv": shore,
              "rest.csv": pd.DataFrame({"x_over_d": x_grid, "rest_over_d": rest / d})}
    if cfg.nswe_dx > 0 and t_lab[-1] > 0:
        ref, more = nswe_comparison(cfg, [t for t in times if t <= t_lab[-1]] + [float(t_lab[-1])],
                                    t_lab, x_grid, prof, lab, runup)
        series["nswe_profiles.csv"] = ref
        metrics.update(more)
    if cfg.sgn_dx > 0 and t_lab[-1] > 0:
        ref, crests, more = sgn_comparison(cfg, t_lab, x_grid, prof, lab)
        series["sgn_profiles.csv"], series["crests.csv"] = ref, crests
        metrics.update(more)
    m0 = float(np.sum(res.sim.pa.m[res.sim.pa.fluid]))
    metrics["mass_drift"] = abs(res.sim.fluid_mass() - m0) / m0
    result = CaseResult(NAME, res.outcome.status, config_params(cfg, h=cfg.h, c0=cfg.c_factor * spec.speed,
                                                                t_end_run=t_end_lab, t_lab0=t_lab0, T=T, H=H),
                        res.sim.pa.n,
                        res.outcome.n_steps + (still.n_steps if still else 0),
                        res.outcome.wall_time_s + (still.wall_time_s if still else 0.0), metrics,
                        series, res.outcome.reason,
                        extra={"max_runup_state": res.best, "profile_history": (t_lab, x_grid, prof)},
                        compile_s=res.outcome.compile_s + (still.compile_s if still else 0.0))
    if out_dir is not None:
        result.write(out_dir)
    return result


def rest_readings(spec: fl.FlumeSpec, cfg: Config, progress: bool = False):
    """Each profile gauge's reading on the flume's settled still water [m] (0 where it is dry), and that run's
    outcome (its steps and time count in the case's cost): the same flume,
    particles and gauges without the wave (no initial wave, the paddle at rest), run REST_TIME T, the mean of
    each gauge from REST_FROM T on.  gauge_zero=still subtracts it, as composite-beach zeroes its gauges on the
    still water before its wave maker moves (composite_beach.zero_gauges) and a lab its own.

    Why: SPH's still water does not read 0.  Its top row settles about 0.28 dx lower within 1 T (dx = 1 cm,
    d = 0.15 m, 2026-12-21 session 17: from 0.5 to 0.78 dx under the nominal level over the flat bed, the
    bottom row at 0.56 dx over the bed, the volume sum m/rho unchanged to 1.5e-4) while the lattice packs,
    and the colour level set sits half a spacing over the top row: -0.010 to -0.019 d over the flat and the
    offshore slope, -0.03 d where the water is 1-3 spacings deep near the shoreline, sloshing by +-0.003 d.
    BP4's wave is in the water from t = 0, so there is no still water before it in the run itself; a
    companion run costs REST_TIME T of the same particles (about 1/9 of the default run)."""
    still = replace(spec, solitary=None, wave=None)
    res = fl.run_flume(still, cfg, REST_TIME * cfg.T, 0.25 * cfg.T, None, False, progress,
                       desc=f"{NAME} still water")
    rest = fl.still_means(res.history, list(spec.gauges), REST_FROM * cfg.T, REST_TIME * cfg.T)
    if res.outcome.status != "ok" or np.isnan(rest).all():
        print(f"{NAME}: warning: the still-water run for gauge_zero=still ended {res.outcome.status} "
              f"({res.outcome.reason}): the profiles are read above the nominal level", file=sys.stderr)
        return np.zeros(len(spec.gauges)), res.outcome
    return np.nan_to_num(rest, nan=0.0), res.outcome   # dry at any output there: 0


def lab_profile_error(lab, t_lab, x_grid, prof) -> float:
    """Mean |eta_sph - eta_lab| / d over the lab points at the lab times inside the run (NaN: none, or no
    lab record for this H/d)."""
    if lab is None:
        return math.nan
    errs = [np.abs(np.interp(g.x_over_d, x_grid, profile_at(tt, t_lab, prof)) - g.eta_over_d)
            for tt, g in lab.groupby("t_over_T") if t_lab[0] <= tt <= t_lab[-1]]
    return float(np.mean(np.concatenate(errs))) if errs else math.nan


def nswe_comparison(cfg: Config, times, t_lab, x_grid, prof, lab, runup: float) -> tuple[pd.DataFrame, dict]:
    """The same wave on the same beach in the nonlinear shallow-water equations (reference/nswe.py, the
    model class NTHMP approves; cells nswe_dx d wide) with the SPH run's bed friction Cf: its profiles at
    ``times`` (t/T, on the dry beach the bed, as SPH's), and metrics ``nswe_runup_over_d`` and
    ``runup_rel_error_nswe`` (SPH against it), ``profile_error_nswe_over_d`` (mean |eta_sph - eta_nswe| / d
    over the still water, x/d in [0, 20], at ``times``) and, for a lab H/d, ``nswe_profile_error_lab_over_d``
    (what the shallow-water model itself reaches against the lab: the context for SPH's
    profile_error_lab_over_d).  The run-up is NaN for a breaking wave (H/d > 0.045 on 1:19.85,
    :meth:`Config.law_applies`) over a frictionless bed: its bore runs on up the beach (R/d 0.43 / 0.63 / 0.88 at t/T = 30 / 35 / 45 for H/d = 0.3).

    Why: for a user's own H/d and slope there is no lab record, and Synolakis' law holds only for
    non-breaking waves; the NSWE solution with the same friction is the tsunami modeller's reference for
    either.  Its own accuracy: run-up within 4.6 % of the law at H/d = 0.0185 (dx -> 0, no friction;
    tests/test_reference.py), BP4 profiles 0.021 d from the lab at H/d = 0.3, converged in dx.  With
    Cf = 0.005 on the lab's beach (2026-12-21 session 13, nswe_dx = 0.01, to t/T = 45) it reads R/d 0.159 /
    0.267 / 0.388 / 0.473 / 0.575 / 0.664 at H/d = 0.05 / 0.1 / 0.2 / 0.3 / 0.45 / 0.6, 6-18 % under the
    lab's runs there (reference/solitary.lab_runup_near: 0.195 / 0.284 / 0.432 / 0.543 / 0.687 / 0.798;
    0.079 at H/d = 0.0185 to t/T = 70, lab 0.073): a hydrostatic bore loses more to the same friction than
    the lab's wave.  It has no dispersion: a breaking wave is a bore that
    steepens earlier than the lab's (its crest at t/T = 15 is at x/d = 6.0, SPH's 7.4, the lab's 8.4)."""
    from reference.nswe import plane_beach_bed, plane_beach_solitary

    wanted = sorted(set(float(t) for t in times) | (set(float(t) for t in lab.t_over_T) if lab is not None
                                                   else set()))
    wanted = [t for t in wanted if 0.0 <= t <= t_lab[-1] + 1e-9]
    nprof, _, r_nswe = plane_beach_solitary(cfg.H_over_d, cfg.beach_cot, wanted, dx=cfg.nswe_dx,
                                            long_wave_velocity=cfg.initial_velocity == "long-wave",
                                            friction=cfg.bed_friction)

    def at(t):   # the NSWE surface on the SPH grid (dry: the bed)
        x, eta = nprof[t]
        return np.interp(x_grid, x, np.where(np.isnan(eta), plane_beach_bed(x, cfg.beach_cot), eta))

    rows, errs = [], []
    for t in wanted:
        e = at(t)
        rows.append(pd.DataFrame({"t_over_T": t, "x_over_d": x_grid, "eta_over_d": e}))
        sph = profile_at(t, t_lab, prof)
        keep = x_grid >= 0.0
        errs.append(np.abs(sph[keep] - e[keep]))
    if not cfg.law_applies() and cfg.bed_friction == 0:
        r_nswe = math.nan   # a breaking wave's frictionless bore runs on up the beach: no reference run-up
    if not r_nswe > 0.0:
        r_nswe = math.nan   # the run ended before the model's wave climbed the beach (a short t_end)
    out = {"nswe_runup_over_d": r_nswe, "runup_rel_error_nswe": abs(runup - r_nswe) / r_nswe,
           "profile_error_nswe_over_d": float(np.mean(np.concatenate(errs))) if errs else math.nan,
           "nswe_profile_error_lab_over_d": math.nan}
    if lab is not None:
        le = [np.abs(np.interp(g.x_over_d, x_grid, at(float(tt))) - g.eta_over_d)
              for tt, g in lab.groupby("t_over_T") if float(tt) in nprof]
        if le:
            out["nswe_profile_error_lab_over_d"] = float(np.mean(np.concatenate(le)))
    return pd.concat(rows, ignore_index=True), out


SGN_WALL = 1.0   # x/d of the dispersive reference's shallow end wall (1/cot d of still water there)


CREST_TOP = 0.9   # the crest's x: the centroid of the surface above this fraction of its highest point


def crest_x(x, eta, x_min: float) -> float:
    """x of the crest at x >= x_min on its way in: the centroid of eta - CREST_TOP eta_max over the run of
    samples around the highest one that stay above CREST_TOP eta_max (an SPH crest is flat within its
    particle noise over a few depths, where the highest sample jumps about); NaN where the highest sample is
    the profile's offshore end (the crest still beyond it: solitary-beach's profiles stop at x/d = 20)."""
    x, eta = np.asarray(x, dtype=float), np.asarray(eta, dtype=float)
    ok = (x >= x_min) & np.isfinite(eta)
    x, eta = x[ok], eta[ok]
    if not x.size:
        return math.nan
    k = int(np.argmax(eta))
    if k == x.size - 1:
        return math.nan
    top = CREST_TOP * eta[k]
    i, j = k, k
    while i > 0 and eta[i - 1] >= top:
        i -= 1
    while j < x.size - 1 and eta[j + 1] >= top:
        j += 1
    w = eta[i:j + 1] - top
    return float(np.sum(x[i:j + 1] * w) / np.sum(w)) if np.sum(w) > 0 else float(x[k])


def sgn_comparison(cfg: Config, t_lab, x_grid, prof, lab) -> tuple[pd.DataFrame, pd.DataFrame, dict]:
    """The same wave on the same beach in the Serre-Green-Naghdi equations (reference/sgn.py: dispersive,
    fully nonlinear, no breaking, no wet/dry; the grid ends at a wall at x/d = SGN_WALL), every whole T
    until its crest passes McCowan's limit (``sgn_t_break_over_T``, where: ``sgn_x_break_over_d``) or the
    wave reaches that wall: its profiles (sgn_profiles.csv) and both models' crests every whole T (crests.csv:
    t_over_T, x_sph_over_d, eta_sph_over_d, x_sgn_over_d, eta_sgn_over_d; SGN's NaN past its window, x/d >=
    SGN_WALL).  Its initial wave is the SPH run's (BP4's long-wave velocity, or
    ``initial_velocity=solitary``); generation=piston has no counterpart and takes the long-wave one.

    Metrics: ``crest_lead_sgn_over_d`` (x_sgn - x_sph of the crest at the last whole T before the window
    ends, positive when SPH's crest is nearer the shore: the lead the SPH wave builds up on its way in against
    a dispersive model of the same wave), ``profile_error_sgn_over_d`` (mean |eta_sph - eta_sgn| / d over
    SGN_WALL <= x/d <= 20 at those times) and, for a lab H/d, ``sgn_profile_error_lab_over_d`` at the lab
    times inside the window (NaN at H/d = 0.3: McCowan's limit comes at t/T = 13.8, x/d = 9.1, before the
    lab's first profile at 15).

    Why: the shallow-water reference steepens a solitary wave into a bore from the start (at H/d = 0.3 its
    crest is 1.3 d ahead of SPH's after 5 T on the flat bed), so it cannot say whether SPH's wave shoals at
    the right speed; a dispersive model can, for a user's own wave and beach too, up to breaking.  What it
    said at BP4's H/d = 0.3 (2026-12-21 session 14, benchmarks/bp4_dispersive.py, dx = 0.025 d, SPH at
    dx = 1 cm): crests at t/T = 5 / 10 at x/d = 18.98 / 13.28 (SGN) and 18.68 / 12.78 (SPH): SPH 0.3 / 0.5 d
    ahead (highest samples; crest centroids, as crests.csv: 0.33 / 0.37 d, and 0.28 d at t/T = 13, the
    metric; 1.22 / 0.28 / 0.23 / 0.24 d at dx = 2 / 1 / 0.75 / 0.5 cm, profile_error_sgn_over_d 0.032 /
    0.018 / 0.014 / 0.010 d: SPH converges on this model's wave, to a lead of about 0.24 d set on the flat
    bed, as the two models settle BP4's long-wave initial state, which is not an exact solitary wave of
    either: 2026-12-21 session 14, 1 thread beside another run, 7664 / 12465 / 25445 particles, the last
    two to t/T = 15: 10732 / 16095 steps, 121 / 315 s); run on unbroken past its limit, SGN's crest centroid stands at t/T = 15 at 7.88 (SGN's own
    soliton: 7.63), SPH's at 7.49, the shallow-water model's at 6.41 and the lab's at 8.37, and each is
    0.023 / 0.037 / 0.033 d from the lab's profile there (SGN / SPH / shallow water): a dispersive model
    leads the lab too, by more than half of SPH's lead.  On the non-breaking H/d = 0.0185 SGN matches the
    lab's t/T = 30 profile best with its clock 0.25 T early (0.0020 d; at t/T = 40, after its wave met its
    wall at x/d = 0.5, 0.75 T): the lab's time origin agrees with the case's to a fraction of a T."""
    from reference import sgn

    t_whole = [float(t) for t in np.arange(1.0, float(t_lab[-1]) + 1e-9, 1.0)]
    lab_t = sorted(float(t) for t in set(lab.t_over_T)) if lab is not None else []
    wanted = sorted(set(t_whole) | {t for t in lab_t if t <= t_lab[-1]})
    run = sgn.plane_beach_solitary(cfg.H_over_d, cfg.beach_cot, wanted, dx=cfg.sgn_dx, x_wall=SGN_WALL,
                                   initial="solitary" if cfg.initial_velocity == "solitary" else "long-wave")
    keep = (x_grid >= SGN_WALL) & (x_grid <= 20.0)
    rows, errs, lead, crests = [], [], math.nan, []
    for t in t_whole:   # both crests every whole T (the SGN one while its run holds)
        sph = profile_at(t, t_lab, prof)
        xs = crest_x(x_grid, sph, SGN_WALL)
        es = float(np.interp(xs, x_grid, sph)) if math.isfinite(xs) else math.nan
        xg = eg = math.nan
        if t in run.profiles:
            x, eta = run.profiles[t]
            xg = crest_x(x, eta, SGN_WALL)
            eg = float(np.interp(xg, x, eta))
            errs.append(np.abs(sph[keep] - np.interp(x_grid[keep], x, eta)))
            lead = xg - xs if math.isfinite(xs) else lead
        crests.append({"t_over_T": t, "x_sph_over_d": xs, "eta_sph_over_d": es,
                       "x_sgn_over_d": xg, "eta_sgn_over_d": eg})
    for t, (x, eta) in run.profiles.items():
        rows.append(pd.DataFrame({"t_over_T": t, "x_over_d": x_grid[keep],
                                  "eta_over_d": np.interp(x_grid[keep], x, eta)}))
    out = {"sgn_t_break_over_T": run.t_break, "sgn_x_break_over_d": run.x_break,
           "crest_lead_sgn_over_d": lead,
           "profile_error_sgn_over_d": float(np.mean(np.concatenate(errs))) if errs else math.nan,
           "sgn_profile_error_lab_over_d": math.nan}
    if lab is not None:
        le = [np.abs(np.interp(g.x_over_d, *run.profiles[float(t)]) - g.eta_over_d)
              for t, g in lab[lab.x_over_d >= SGN_WALL].groupby("t_over_T") if float(t) in run.profiles]
        if le:
            out["sgn_profile_error_lab_over_d"] = float(np.mean(np.concatenate(le)))
    ref = (pd.concat(rows, ignore_index=True) if rows
           else pd.DataFrame(columns=["t_over_T", "x_over_d", "eta_over_d"]))
    return ref, pd.DataFrame(crests), out


# ---------------------------------------------------------------------------- report
def plot(result: CaseResult):
    """Profiles over the lab points at the lab times; shoreline run-up in time; run-up vs H/d with the law."""
    import matplotlib.pyplot as plt

    p = result.params
    prof = result.series["profiles.csv"]
    lab = bp4_profiles(p["H_over_d"])
    times = sorted(set(lab.t_over_T)) if lab is not None else sorted(set(prof.t_over_T))[:4]
    crests = result.series.get("crests.csv")
    extra = 2 if crests is not None and len(crests) else 1
    fig, axes = plt.subplots(1, len(times) + extra, figsize=(3.2 * (len(times) + extra), 3.2))
    for ax, tt in zip(axes, times):
        s = prof[np.isclose(prof.t_over_T, tt)]
        ax.plot(s.x_over_d, s.eta_over_d, "b-", lw=1, label="SPH")
        ref = result.series.get("nswe_profiles.csv")
        if ref is not None and np.isclose(ref.t_over_T, tt).any():
            r = ref[np.isclose(ref.t_over_T, tt)]
            ax.plot(r.x_over_d, r.eta_over_d, "g--", lw=0.8, label="shallow water (reference/nswe)")
        ref = result.series.get("sgn_profiles.csv")
        if ref is not None and np.isclose(ref.t_over_T, tt).any():
            r = ref[np.isclose(ref.t_over_T, tt)]
            ax.plot(r.x_over_d, r.eta_over_d, "m-.", lw=0.8, label="Serre-Green-Naghdi (reference/sgn)")
        if lab is not None:
            g = lab[lab.t_over_T == tt]
            ax.plot(g.x_over_d, g.eta_over_d, "k.", ms=3, label="lab (Synolakis 1987)")
        xb = np.linspace(-DRY_BEACH * p["beach_cot"], 0, 2)
        ax.plot(xb, -xb / p["beach_cot"], "0.5", lw=0.8)
        ax.set_xlim(-8, 20)
        ax.set_ylim(-0.25 * max(p["H_over_d"], 0.2), 1.6 * max(p["H_over_d"], 0.05))
        ax.set_title(f"t/T = {tt:g}")
        ax.set_xlabel("x/d (from the shoreline)")
    axes[0].set_ylabel("eta/d")
    axes[0].legend(fontsize=7)
    if extra == 2:   # the crest on its way in: SPH, the dispersive reference up to breaking, the lab
        ax = axes[-2]
        ax.plot(crests.t_over_T, crests.x_sph_over_d, "b-", lw=1, label="SPH")
        ax.plot(crests.t_over_T, crests.x_sgn_over_d, "m-.", lw=1, label="Serre-Green-Naghdi (to breaking)")
        if lab is not None:   # the lab's crest while it is still on its way in (not yet in the swash)
            lc = [(tt, crest_x(g.x_over_d, g.eta_over_d, SGN_WALL)) for tt, g in lab.groupby("t_over_T")]
            lc = [(tt, xc) for tt, xc in lc if math.isfinite(xc) and xc > 2.0 * SGN_WALL]
            if lc:
                ax.plot(*zip(*lc), "ks", mfc="none", label="lab crest")
        ax.set_ylim(0.0, None)
        ax.set_xlabel("t/T")
        ax.set_ylabel("crest x/d (offshore of the shoreline)")
        ax.legend(fontsize=7, loc="upper right")
    ax = axes[-1]
    hd = np.geomspace(0.005, 0.5, 50)
    law = hd <= law_max_h_over_d(p["beach_cot"])
    ax.loglog(hd[law], synolakis_runup(hd[law], p["beach_cot"]), "k-", lw=1, label="Synolakis (1987) law")
    ax.loglog(hd[~law], synolakis_runup(hd[~law], p["beach_cot"]), "k:", lw=0.6)   # breaking: no longer holds
    if abs(p["beach_cot"] - BP4_LAB_COT) < 1e-6:
        runs = bp4_lab_runup()
        ax.loglog(runs.H_over_d, runs.R_over_d, "k.", ms=3, label="lab runs (Synolakis 1987)")
        for h_d, r in LAB_RUNUP.items():
            ax.loglog([h_d], [r], "ks", mfc="none", label="lab target (issue 14)")
    ax.loglog([p["H_over_d"]], [result.metrics["runup_over_d"]], "ro", label="SPH")
    if math.isfinite(result.metrics.get("nswe_runup_over_d", math.nan)):
        ax.loglog([p["H_over_d"]], [result.metrics["nswe_runup_over_d"]], "g^", mfc="none", label="shallow water")
    ax.set_xlabel("H/d")
    ax.set_ylabel("R/d")
    ax.legend(fontsize=7)
    fig.tight_layout()
    return fl.with_picture(fig, result)


MEDIA = True
# run-up over spacings at H/d = 0.3 (lab R/d 0.55), down to the default 7.5 mm (that point is the main run:
# the report does not run it twice)
SWEEP = dict(metric="runup_rel_error_lab", dx=(0.02, 0.015, 0.01, 0.0075), quick_dx=(0.025, 0.02), order=None)


if __name__ == "__main__":
    raise SystemExit(main(__name__))
