"""Time split of a whole dam-break run (not only the first steps `sph bench` measures).

`sph bench` times S steps right after release, when the Verlet list is rarely rebuilt; over a
whole run the flow is fast and the list is rebuilt every ~10 steps.  This script runs the case's
own scene to t_end (no outputs) and prints the rebuild interval and the share of each phase.

    .venv/bin/python benchmarks/full_run_split.py [--case dam-break-2d|dam-break-3d] [--quick] [--threads T]
"""
from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--case", default="dam-break-2d", choices=("dam-break-2d", "dam-break-3d"))
    ap.add_argument("--quick", action="store_true", help="the case's quick configuration")
    ap.add_argument("--threads", type=int, default=0)
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    import numba

    from cases import _dam_break as db
    from cases import get_case

    if args.threads:
        numba.set_num_threads(args.threads)
    mod = get_case(args.case)
    cfg = (mod.Config.quick() if args.quick else mod.Config()).resolved()
    sim = db.make_simulation(cfg, 3 if args.case.endswith("3d") else 2)
    sim.evaluate()  # compile / cache load outside the timing
    t0 = time.perf_counter()
    st = sim.run(cfg.t_end, 0.0, progress=False)
    wall = time.perf_counter() - t0
    total = sum(st.split.values())
    out = {"case": args.case, "particles": sim.pa.n, "steps": st.n_steps, "threads": numba.get_num_threads(),
           "neighbour_builds": sim.n_builds, "steps_per_build": st.n_steps / max(sim.n_builds, 1),
           "wall_s": wall, "particle_steps_per_s": sim.pa.n * st.n_steps / wall,
           "split_fraction": {k: v / total for k, v in st.split.items()}}
    if args.json:
        print(json.dumps(out))
    else:
        print(f"{args.case}: {out['particles']} particles, {out['steps']} steps, {out['threads']} threads, "
              f"{wall:.1f} s, {out['particle_steps_per_s'] / 1e6:.2f} M particle-steps/s")
        print(f"  neighbour list rebuilt {sim.n_builds} times, every {out['steps_per_build']:.1f} steps")
        print("  split: " + ", ".join(f"{k} {100 * v:.1f}%" for k, v in out["split_fraction"].items()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
