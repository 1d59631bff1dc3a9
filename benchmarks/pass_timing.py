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
    eng, ph, r = sim.engine, sim.ph, a.repeat
    A = eng.arrays()
    # every pass of the plan, launched as the step launches it (arguments from its declaration)
    passes = list(sim.plan.evaluate) + ([sim.plan.density_rate] if sim.plan.density_rate else [])
    rows = {p.name: best_ms(eng.launch, p, repeat=r) for p in passes}
    rows.update({
        "check_state": best_ms(check_state, A["x"], A["v"], A["rho"], A["H"], A["kind"], sim.grid.lo, sim.grid.hi,
                               ph.rho0, ph.rho_tol, ph.v_limit, repeat=r),
        "fluid_extrema": best_ms(fluid_extrema, A["v"], A["acc"], A["kind"], repeat=r),
        "max_displacement": best_ms(max_displacement, A["x"], sim._x_built, A["box_len"], repeat=r),
        "neighbour_build": best_ms(sim.grid.build, A["x"], repeat=max(3, r // 5)),
    })
    print(f"dam-break-2d, {sim.pa.n} particles, {numba.get_num_threads()} threads, {a.integrator}: best of {r} [ms]")
    for k, v in rows.items():
        print(f"  {k:18s} {v:8.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
