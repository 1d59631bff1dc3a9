"""One force evaluation of a layer sliding over a no-slip bed, printed as JSON: the probe of
tests/test_robust_determinism.py::test_a_cached_loop_runs_the_same_in_another_process.  With
``--import-first`` it imports cases._flume (numpy, pandas and the flume's own compiled helpers)
before building the scene, so the process that loads the cached loops differs from the one that
compiled them."""
import json
import sys

if "--import-first" in sys.argv:
    import cases._flume  # noqa: F401

import numpy as np

from sph.particles import FLUID, WALL, Particles, lattice
from sph.simulation import Physics, Simulation

dx, depth, u, g, rho0 = 0.02, 0.1, 1.0, 9.81, 1000.0
length = 20 * dx
water = lattice((0.0, 0.0), (length, depth), dx)
bed = lattice((0.0, -3 * dx), (length, 0.0), dx)
fluid = Particles(x=water, v=np.tile([u, 0.0], (water.shape[0], 1)), m=rho0 * dx**2, rho=rho0, kind=FLUID,
                  p=rho0 * g * (depth - water[:, 1]))
walls = Particles(x=bed, v=np.zeros_like(bed), m=rho0 * dx**2, rho=rho0, kind=WALL)
pa = Particles.concat(fluid, walls)
ph = Physics(h=1.5 * dx, rho0=rho0, c0=15.0, delta=0.1, alpha=0.02, gravity=(0.0, -g),
             wall_repulsion=(0.75 * dx, 5 * g * depth), slip_walls=False)
sim = Simulation(pa, ph, (0.0, -0.2), (length, 0.3), periodic=(True,))
sim.evaluate()
print(json.dumps(sim.acc[pa.kind == FLUID].tolist()))
