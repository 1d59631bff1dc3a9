"""Best-of-R wall time of each loop of one dam-break step, called directly (no stepping), and
how close each neighbour pass comes to what the machine can move.

    .venv/bin/python benchmarks/pass_timing.py [--case dam-break-2d] [--particles N] [--threads T]
                                               [--repeat R] [--integrator kdk|pec] [--no-machine]

The per-pass figures of issue 8's notes come from this: the bench's split averages whole steps,
this isolates one loop at a time on a frozen state (after one step), so that a change to a row
can be timed to a few percent on a shared machine.

Per neighbour pass it prints the listed pairs of the rows it runs over, ns per pair, and the
rates that implies at the pass's bytes and flops per pair (``PAIR_COST``: counted from the rows
of sph/passes.py for the dam break's selection).  The machine's limits are measured here too
(``--no-machine`` skips it): STREAM-like triad bandwidth over all threads, and a dependent-free
scalar multiply-add rate, so "how close" is a ratio of two measurements on this machine.

The listed pairs are also split by the kinds of the row and the neighbour (fluid-fluid,
fluid-wall, wall-fluid, wall-wall): the wall pass only needs wall rows' fluid neighbours, so
wall-wall entries are no longer listed (0; benchmarks/wall_pairs.py times the list with them).
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np
from numba import njit, prange

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

# (bytes, flops) per listed pair of the dam break's selection, counted from the rows.
# bytes: what a pair reads that is not already in cache, assuming the worst case of no reuse
# of j's data: the neighbour index (4) + j's x (8 dim) + the fields the row reads of j.  With
# cell-ordered particles most of j's data is reused from cache, so the DRAM traffic lies
# between the index alone (4 B) and this figure.
# flops: + - * / sqrt counted once each in pair_geometry, the kernel gradient (Wendland C2:
# q, (1 - q/2)^3 q), and the terms (continuity + delta-SPH; pressure + wall tension cut +
# Monaghan viscosity); divisions and sqrt counted as one flop though each costs 10-20 cycles.
PAIR_COST = {
    "density_rate": {2: (4 + 16 + 16 + 8 + 8 + 1, 45), 3: (4 + 24 + 24 + 8 + 8 + 1, 55)},
    "forces": {2: (4 + 16 + 16 + 8 + 8 + 8 + 1, 60), 3: (4 + 24 + 24 + 8 + 8 + 8 + 1, 72)},
    "walls": {2: (4 + 16 + 16 + 8 + 8 + 1, 25), 3: (4 + 24 + 24 + 8 + 8 + 1, 30)},
}


def best_ms(f, *args, repeat=15):
    f(*args)
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        f(*args)
        best = min(best, time.perf_counter() - t0)
    return 1e3 * best


@njit(cache=True, parallel=True)
def _triad(a, b, c, s):
    for i in prange(a.shape[0]):
        a[i] = b[i] + s * c[i]


@njit(cache=True, parallel=True)
def _fma_chains(n, out):
    """8 independent multiply-add chains per thread chunk: the scalar arithmetic rate."""
    for c in prange(out.shape[0]):
        x0 = x1 = x2 = x3 = x4 = x5 = x6 = x7 = 1.0 + c * 1e-9
        for _ in range(n):
            x0 = x0 * 0.999999 + 1e-7
            x1 = x1 * 0.999998 + 1e-7
            x2 = x2 * 0.999997 + 1e-7
            x3 = x3 * 0.999996 + 1e-7
            x4 = x4 * 0.999995 + 1e-7
            x5 = x5 * 0.999994 + 1e-7
            x6 = x6 * 0.999993 + 1e-7
            x7 = x7 * 0.999992 + 1e-7
        out[c] = x0 + x1 + x2 + x3 + x4 + x5 + x6 + x7


def machine_limits(repeat: int = 5) -> dict:
    """Triad bandwidth [GB/s] (24 B per element over 3 x 160 MB arrays) and the scalar
    multiply-add rate [Gflop/s], both over all Numba threads."""
    import numba

    n = 20_000_000
    a, b, c = np.zeros(n), np.ones(n), np.ones(n)
    t = best_ms(_triad, a, b, c, 1.5, repeat=repeat) / 1e3
    chains = np.zeros(64 * numba.get_num_threads())
    m = 2_000_000 // max(1, numba.get_num_threads())
    tf = best_ms(_fma_chains, m, chains, repeat=repeat) / 1e3
    return {"triad_GB_s": 24 * n / t / 1e9, "scalar_Gflop_s": 16 * m * chains.shape[0] / tf / 1e9}


def pair_kinds(sim) -> dict:
    """Listed pairs by (row kind, neighbour kind)."""
    start, nbr = sim.neighbours
    fl = sim.pa.kind == 0
    rows = np.repeat(fl, np.diff(start))
    cols = fl[nbr]
    return {"fluid-fluid": int((rows & cols).sum()), "fluid-wall": int((rows & ~cols).sum()),
            "wall-fluid": int((~rows & cols).sum()), "wall-wall": int((~rows & ~cols).sum())}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--case", default="dam-break-2d", choices=("dam-break-2d", "dam-break-3d"))
    ap.add_argument("--particles", type=int, default=100_000)
    ap.add_argument("--threads", type=int, default=0)
    ap.add_argument("--repeat", type=int, default=15)
    ap.add_argument("--integrator", default="kdk", choices=("kdk", "pec"))
    ap.add_argument("--no-machine", action="store_true", help="skip the bandwidth and flop-rate measurement")
    a = ap.parse_args()
    import numba

    from sph import bench
    from sph.integrate import check_state, fluid_extrema, max_displacement

    if a.threads:
        numba.set_num_threads(a.threads)
    _, dim, sim = bench._scene(a.case, a.particles, a.integrator)
    sim.evaluate()
    sim.step(sim.stable_dt()[0])
    eng, ph, r = sim.engine, sim.ph, a.repeat
    A = eng.arrays()
    kinds = pair_kinds(sim)
    rows_pairs = {"fluid": kinds["fluid-fluid"] + kinds["fluid-wall"], "wall": kinds["wall-fluid"] + kinds["wall-wall"]}
    rows_pairs["all"] = rows_pairs["fluid"] + rows_pairs["wall"]
    # every pass of the plan, launched as the step launches it (arguments from its declaration)
    passes = list(sim.plan.evaluate) + ([sim.plan.density_rate] if sim.plan.density_rate else [])
    rows = {p.name: best_ms(eng.launch, p, repeat=r) for p in passes}
    rows.update({
        "check_state": best_ms(check_state, A["x"], A["v"], A["rho"], A["H"], A["kind"], sim.grid.lo, sim.grid.hi,
                               ph.rho0, ph.rho_tol, ph.v_limit, repeat=r),
        "fluid_extrema": best_ms(fluid_extrema, A["v"], A["acc"], A["kind"], repeat=r),
        "max_displacement": best_ms(max_displacement, A["x"], sim._x_built, A["box_len"], repeat=r),
        "neighbour_build": best_ms(sim.grid.build, A["x"], A["kind"], repeat=max(3, r // 5)),
    })
    n_fluid = int(sim.pa.fluid.sum())
    print(f"{a.case}, {sim.pa.n} particles ({n_fluid} fluid), {numba.get_num_threads()} threads, {a.integrator}: "
          f"best of {r} [ms]")
    total = sum(rows.values())
    lim = None if a.no_machine else machine_limits()
    for k, v in rows.items():
        line = f"  {k:18s} {v:8.3f}"
        p = next((p for p in passes if p.name == k), None)
        if p is not None and k in PAIR_COST:
            npairs = rows_pairs[p.over]
            ns = 1e6 * v / max(1, npairs)
            by, fl = PAIR_COST[k][dim]
            line += (f"   {npairs / 1e6:6.2f} M pairs  {ns:6.2f} ns/pair  at {by} B/pair {by / ns:5.2f} GB/s, "
                     f"at {fl} flop/pair {fl / ns:5.2f} Gflop/s")
            if lim:
                line += (f"  ({100 * by / ns / lim['triad_GB_s']:.0f} % of triad bandwidth at no reuse, "
                         f"{100 * 4 / ns / lim['triad_GB_s']:.1f} % at the index alone; "
                         f"{100 * fl / ns / lim['scalar_Gflop_s']:.0f} % of the scalar flop rate)")
        print(line)
    print(f"  {'sum':18s} {total:8.3f}")
    per_ps = 1e6 * (sum(rows[p.name] for p in passes) + rows["check_state"] + rows["fluid_extrema"]
                    + rows["max_displacement"]) / sim.pa.n
    print(f"  passes + reductions per particle-step: {per_ps:.1f} ns, per fluid particle-step: "
          f"{per_ps * sim.pa.n / n_fluid:.1f} ns")
    tot = sum(kinds.values())
    print("  listed pairs by (row, neighbour) kind: " + ", ".join(
        f"{k} {v / 1e6:.2f} M ({100 * v / tot:.1f} %)" for k, v in kinds.items())
          + "  (the wall pass reads only wall rows' fluid neighbours)")
    if lim:
        print(f"  machine: triad {lim['triad_GB_s']:.1f} GB/s, scalar multiply-add {lim['scalar_Gflop_s']:.1f} "
              f"Gflop/s over {numba.get_num_threads()} threads (measured now, under the load of the moment)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
