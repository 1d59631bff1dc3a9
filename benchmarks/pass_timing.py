"""Best-of-R wall time of each loop of one dam-break step, called directly (no stepping).

    .venv/bin/python benchmarks/pass_timing.py [--particles N] [--threads T] [--repeat R] [--integrator kdk|pec]

The per-pass figures of issue 8's notes come from this: the bench's split averages whole steps,
this isolates one loop at a time on a frozen state (after one step), so that a change to a row
can be timed to a few percent on a shared machine.
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))


def best_ms(f, *args, repeat=15):
    f(*args)
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        f(*args)
        best = min(best, time.perf_counter() - t0)
    return 1e3 * best


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--particles", type=int, default=100_000)
    ap.add_argument("--threads", type=int, default=0)
    ap.add_argument("--repeat", type=int, default=15)
    ap.add_argument("--integrator", default="kdk", choices=("kdk", "pec"))
    a = ap.parse_args()
    import numba

    from sph import bench
    from sph.integrate import check_state, fluid_extrema, max_displacement

    if a.threads:
        numba.set_num_threads(a.threads)
    _, _, sim = bench._scene("dam-break-2d", a.particles, a.integrator)
    sim.evaluate()
    sim.step(sim.stable_dt()[0])
    A, ph, fn = sim._arrays(), sim.ph, sim._fn
    start, nbr = sim.neighbours
    r = a.repeat
    rows = {
        "forces": best_ms(fn["forces"], A["fluid_idx"], A["x"], A["v"], A["vv"], A["rho"], A["p"], A["m"], A["kind"],
                          A["T"], A["k"], start, nbr, A["box_len"], A["L"], A["prm"], A["acc"], A["dH"], A["drho"],
                          repeat=r),
        "eos": best_ms(fn["eos"], A["rho"], A["kind"], ph.rho0, ph.c0, ph.gamma, A["p"], repeat=r),
        "walls": best_ms(fn["walls"], A["wall_idx"], A["x"], A["v"], A["rho"], A["p"], A["kind"], A["aw"], start, nbr,
                         A["box_len"], A["prm"], A["vv"], repeat=r),
        "check_state": best_ms(check_state, A["x"], A["v"], A["rho"], A["H"], A["kind"], sim.grid.lo, sim.grid.hi,
                               ph.rho0, ph.rho_tol, ph.v_limit, repeat=r),
        "fluid_extrema": best_ms(fluid_extrema, A["v"], A["acc"], A["kind"], repeat=r),
        "max_displacement": best_ms(max_displacement, A["x"], sim._x_built, A["box_len"], repeat=r),
        "neighbour_build": best_ms(sim.grid.build, A["x"], repeat=max(3, r // 5)),
    }
    if fn["density_rate"] is not None:
        rows["density_rate"] = best_ms(fn["density_rate"], A["fluid_idx"], A["x"], A["v"], A["rho"], A["m"],
                                       A["kind"], start, nbr, A["box_len"], A["prm"], A["drho"], repeat=r)
    print(f"dam-break-2d, {sim.pa.n} particles, {numba.get_num_threads()} threads, {a.integrator}: best of {r} [ms]")
    for k, v in rows.items():
        print(f"  {k:18s} {v:8.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
