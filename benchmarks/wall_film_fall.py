"""How freely water falls beside a vertical wall: a blob of nx x nz particles released at rest against a
vertical free-slip wall of Adami dummy particles, with composite-beach's wall terms at BP5 B's wall (dx =
5 mm, h = 2 dx, c0 = 13 x its long-wave speed, wall repulsion, delta-SPH, artificial viscosity), for 0.2 s;
printed: its fall against free fall's g t^2 / 2.

Why: at BP5 B's wall (composite-beach, 2026-12-21 session 15) single particles stay on the face at the jet's
top for seconds after the sheet has fallen back (the ``wall_top`` reading), which is why the run-up is read
as the sheet's (cases/_flume.wall_runup).  Adami's extrapolation p_w = p_f + rho_f (g - a_w) . x_wf also
runs along a vertical wall: the wall particles below a lone fluid particle get a pressure above its own
and push it up, those above it one below its own (negative) and pull it up.  So the wall holds thin water
up (with the wall repulsion off the lone particle falls at the same 0.69 g: it is the pressure).

Measured 2026-12-21 session 15 (PYTHONPATH=. python benchmarks/wall_film_fall.py): a lone particle falls
0.134 m of free fall's 0.196 m (0.69 g), a 2 x 4 blob 0.167 m (0.85 g), a 4 x 8 blob 0.182 m (0.93 g);
a lone particle 10 spacings off the wall 0.196 m (1.00 g).

Session 16 split the jump (sph.terms.wall_pressure): the wall's acceleration across the wall, the fluid's
own along it.  Measured 2026-12-21 session 16: all three blobs fall at 1.00 g (0.196 m); the printout
gives both."""
import numpy as np

from sph.particles import FLUID, WALL, Particles, lattice
from sph.simulation import Physics, Simulation


def fall(nx: int, nz: int, dx: float = 0.005, t_end: float = 0.2, g: float = 9.81, depth: float = 0.126,
         gap: float = 0.0, normal: bool = True):
    """(fall [m], free fall [m]) of the blob, ``gap`` [m] off the wall's face (0: touching it at a spacing);
    ``normal``: the walls carry their normal, so the jump is split (sph.terms.wall_pressure; False: Adami's)."""
    rho0 = 1000.0
    wall = lattice((0.0, 0.0), (3 * dx, 1.0), dx)
    blob = lattice((3 * dx + gap, 0.6), (3 * dx + gap + nx * dx, 0.6 + nz * dx), dx)
    pa = Particles.concat(Particles(x=blob, v=np.zeros_like(blob), m=rho0 * dx**2, rho=rho0, kind=FLUID),
                          Particles(x=wall, v=np.zeros_like(wall), m=rho0 * dx**2, rho=rho0, kind=WALL,
                                    wn=np.tile([1.0, 0.0], (wall.shape[0], 1)) if normal else None))
    c0 = 13 * np.sqrt(g * depth) * 1.58
    ph = Physics(h=2 * dx, rho0=rho0, c0=c0, delta=0.1, alpha=0.02, gravity=(0.0, -g), v_limit=0.5 * c0,
                 wall_repulsion=(0.75 * dx, 5.0 * g * depth), slip_walls=True)
    sim = Simulation(pa, ph, (-0.05, -0.05), (0.3, 1.1))
    z0 = float(pa.x[pa.kind == FLUID, 1].mean())
    sim.run(t_end, progress=False)
    return z0 - float(sim.pa.x[sim.pa.kind == FLUID, 1].mean()), 0.5 * g * t_end**2


if __name__ == "__main__":
    for normal in (False, True):
        print("split jump (sph.terms.wall_pressure):" if normal else "Adami's (g - a_w) . x_wf:")
        for nx, nz in ((1, 1), (2, 4), (4, 8)):
            d, free = fall(nx, nz, normal=normal)
            print(f"  {nx} x {nz}: fell {d:.3f} m, free fall {free:.3f} m ({d / free:.2f} g)")
        d, free = fall(1, 1, gap=0.05, normal=normal)
        print(f"  1 x 1, 10 spacings off the wall: fell {d:.3f} m ({d / free:.2f} g)")
