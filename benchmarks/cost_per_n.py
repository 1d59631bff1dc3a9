"""Cost per particle-step over N, measured back to back in ONE process (issue 16 item 2: flat
within 25 % from 1e4 to 1e6).

    .venv/bin/python benchmarks/cost_per_n.py [--case dam-break-2d] [--sizes 1e4 1e5 1e6]
                                             [--threads 1] [--rounds 2] [--json]

For each size it builds the bench scene (``sph.bench.measure``: the dam break at about N
particles, compile and warm-up excluded) and times S steps (S = 2e6 / N, at least 10), then
does the sizes again ``--rounds`` times in turn, so that the sizes see the same load; the best
round of each size is printed: ns per particle-step, per fluid particle-step, per listed pair
and pass, and the share of the neighbour rebuilds, density and force passes.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--case", default="dam-break-2d", choices=("dam-break-2d", "dam-break-3d"))
    ap.add_argument("--sizes", type=float, nargs="+", default=[1e4, 1e5, 1e6])
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--rounds", type=int, default=2)
    ap.add_argument("--integrator", default="kdk", choices=("kdk", "pec"))
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args()
    from sph.bench import measure

    best = {}
    for _ in range(a.rounds):
        for n in map(int, a.sizes):
            r = measure(a.case, n, max(10, int(2e6 / n)), a.threads, "cpu", a.integrator)
            if n not in best or r["particle_steps_per_s"] > best[n]["particle_steps_per_s"]:
                best[n] = r
    for n, r in best.items():
        ns = 1e9 / r["particle_steps_per_s"]
        f = r["split_fraction"]
        print(f"N = {r['particles']:>8d} ({r['fluid_particles']} fluid): {ns:7.1f} ns/particle-step  "
              f"{1e9 / r['fluid_particle_steps_per_s']:7.1f} ns/fluid particle-step  "
              f"{1e9 / r['interactions_per_s']:5.2f} ns/listed pair and pass  "
              f"(neighbours {100 * f['neighbours']:.0f} %, density {100 * f['density']:.0f} %, "
              f"forces {100 * f['forces']:.0f} %; {r['steps']} steps, {r['neighbour_rebuilds']} rebuilds)")
    ns = [1e9 / r["particle_steps_per_s"] for r in best.values()]
    print(f"spread max/min - 1 over the sizes: {100 * (max(ns) / min(ns) - 1):.0f} %")
    if a.json:
        print(json.dumps(list(best.values())))
    return 0


if __name__ == "__main__":
    sys.exit(main())
