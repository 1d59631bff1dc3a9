"""Wall-wall pairs out of the neighbour list: the list and the step with and without them, side
by side in one process (issue 16 item 2).

    .venv/bin/python benchmarks/wall_pairs.py [--case dam-break-3d] [--particles N] [--steps S]
                                              [--threads T] [--block B]

Builds the dam break twice at about N particles, one simulation listing every pair (the
backend's ``wall_pairs = True``, as before) and one without wall-wall pairs (the default),
then steps them in alternating blocks of B steps so that both see the same machine load, and
prints the listed pairs by (row, neighbour) kind, the wall time of the steps of each (sum and
median), their ratio, and whether the two states are the same bit for bit after the S steps
(they must be: no pass reads a wall's wall neighbours, and every other row keeps its order),
with the front and height the case measures from them.
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--case", default="dam-break-3d", choices=("dam-break-2d", "dam-break-3d"))
    ap.add_argument("--particles", type=int, default=100_000)
    ap.add_argument("--steps", type=int, default=60)
    ap.add_argument("--block", type=int, default=5)
    ap.add_argument("--threads", type=int, default=1)
    a = ap.parse_args()
    import numba

    from benchmarks.pass_timing import pair_kinds
    from cases import _dam_break as db
    from sph import bench

    numba.set_num_threads(a.threads)
    cfg, dim, new = bench._scene(a.case, a.particles)
    old = db.make_simulation(cfg, dim)
    old.engine.wall_pairs = True
    sims = {"all pairs (before)": old, "no wall-wall (after)": new}
    times = {k: [] for k in sims}
    for s in sims.values():  # first evaluation and step: compilation, first list
        s.evaluate()
        s.step(s.stable_dt()[0])
    for k, s in sims.items():
        kinds = pair_kinds(s)
        tot = sum(kinds.values())
        print(f"{k:22s} listed pairs {tot / 1e6:7.3f} M: " + ", ".join(
            f"{n} {v / 1e6:.3f} M ({100 * v / tot:.1f} %)" for n, v in kinds.items()))
    done = 0
    while done < a.steps:
        for k, s in sims.items():
            for _ in range(min(a.block, a.steps - done)):
                t0 = time.perf_counter()
                s.step(s.stable_dt()[0])
                times[k].append(time.perf_counter() - t0)
        done += a.block
    print(f"{a.case}: {new.pa.n} particles ({int(new.pa.fluid.sum())} fluid), {numba.get_num_threads()} threads, "
          f"{a.steps} steps each in blocks of {a.block}, rebuilds {old.n_builds} / {new.n_builds}")
    for k, t in times.items():
        print(f"  {k:22s} {1e3 * sum(t) / len(t):8.2f} ms/step (mean)  {1e3 * np.median(t):8.2f} ms/step (median)")
    (t_old, t_new) = (times[k] for k in sims)
    print(f"  step time after / before: {sum(t_new) / sum(t_old):.3f} (mean), "
          f"{np.median(t_new) / np.median(t_old):.3f} (median)")
    same = all(np.array_equal(getattr(old.pa, f), getattr(new.pa, f)) for f in ("x", "v", "rho", "p"))
    print(f"  state after {old.step_no} steps identical bit for bit (x, v, rho, p): {same}")
    for k, s in sims.items():
        fl = s.pa.kind == 0
        m = db.measure(s.pa.x[fl], cfg.dx, dim, cfg.tank_width_used())
        print(f"  {k:22s} t = {s.t:.5f} s  x_front {m['x_front']:.6f} m  h_left {m['h_left']:.6f} m")
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())
