"""Device-to-host copies per step of the CUDA backend, counted by wrapping the device arrays'
``copy_to_host``; one JSON line: {"plain": [copies of each step without a neighbour rebuild],
"rebuild": [... with one]}.  Run by tests/test_cuda.py under the simulator
(``NUMBA_ENABLE_CUDASIM=1 python tests/cuda_copies.py [STEPS [SCENE ...]]``); on a GPU it runs as is."""
from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))


def count(make, steps: int) -> dict:
    from numba import cuda

    from sph import simulation

    cls = type(cuda.to_device(np.zeros(1)))
    real, n = cls.copy_to_host, [0]

    def counted(self, *a, **k):
        n[0] += 1
        return real(self, *a, **k)

    simulation.set_default_backend("cuda")
    try:
        sim = make()
    finally:
        simulation.set_default_backend("cpu")
    out = {"plain": [], "rebuild": [], "backend": sim.engine.name}
    cls.copy_to_host = counted
    try:
        sim.evaluate()
        sim.check()
        for _ in range(steps):
            n0, b0 = n[0], sim.n_builds
            sim.step(sim.stable_dt()[0])
            out["rebuild" if sim.n_builds > b0 else "plain"].append(n[0] - n0)
    finally:
        cls.copy_to_host = real
    return out


def main(argv) -> int:
    from cases import _dam_break, get_case
    from cases import tsunami_bowl as tb

    steps = int(argv[0]) if argv else 6
    makers = {
        "dam-break-2d": lambda: _dam_break.make_simulation(get_case("dam-break-2d").Config(n_across=5).resolved(), 2),
        "dam-break-2d[integrator=pec]": lambda: _dam_break.make_simulation(
            get_case("dam-break-2d").Config(n_across=5, integrator="pec").resolved(), 2),
        "tsunami-bowl": lambda: tb.make_simulation(tb.Config(dx=0.1)),
    }
    for scene in argv[1:] or makers:
        print(json.dumps({"scene": scene, **count(makers[scene], steps)}), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
