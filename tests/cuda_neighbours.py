"""The CUDA backend's neighbour list against the CPU backend's, row by row, on a small dam break
(walls with wall-wall neighbours in reach): one JSON line {"rows_equal", "wall_wall", "pairs_cpu",
"pairs_cuda", "pairs_all"} per ordering (reorder off and on).  Run by tests/test_cuda.py under the
simulator (``NUMBA_ENABLE_CUDASIM=1 python tests/cuda_neighbours.py``); on a GPU it runs as is."""
from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))


def main() -> int:
    from cases import _dam_break, get_case
    from sph.simulation import Simulation

    cfg = get_case("dam-break-2d").Config(n_across=6).resolved()
    for reorder in (False, True):
        lists = {}
        for backend in ("cpu", "cuda"):
            s0 = _dam_break.make_simulation(cfg, 2)
            sim = Simulation(s0.pa, s0.ph, s0.grid.lo, s0.grid.hi, cfl=s0.cfl, backend=backend, reorder=reorder)
            sim.run(0.004, progress=False)  # a few steps: the particles have moved
            lists[backend] = [np.array(a) for a in sim.neighbours]
            kind = sim.pa.kind
        (s_c, n_c), (s_g, n_g) = lists["cpu"], lists["cuda"]
        wall_rows = np.repeat(kind != 0, np.diff(s_g))
        full = sim.grid.build(sim.pa.x)[0]  # every pair, walls' included, at the same positions
        print(json.dumps({"reorder": reorder, "rows_equal": bool(np.array_equal(s_c, s_g) and np.array_equal(n_c, n_g)),
                          "wall_wall": int((wall_rows & (kind[n_g] != 0)).sum()), "pairs_cpu": int(s_c[-1]),
                          "pairs_cuda": int(s_g[-1]), "pairs_all": int(full[-1])}), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
