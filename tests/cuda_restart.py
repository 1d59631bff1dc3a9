"""Checkpoint and restart on the CUDA backend: a case stopped at step K and restarted from its
checkpoint (``Simulation.load_state`` onto the device arrays) against the uninterrupted run, both
on the CUDA backend; one JSON line per case with the steps, whether the final state is bit for bit
the same, and the metrics that differ.  Run by tests/test_cuda.py under the simulator
(``NUMBA_ENABLE_CUDASIM=1 python tests/cuda_restart.py``); on a GPU it runs as is."""
from __future__ import annotations

import dataclasses
import json
import sys
import tempfile
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
sys.path.insert(0, str(Path(__file__).resolve().parent))

# (case, overrides of its quick configuration, stop after step): a few steps the simulator affords,
# the stop between two outputs
SCENES = {"dam-break-2d": (dict(n_across=6, t_end=3e-3, output_every=1.5e-3, cfl=0.25), 2),
          "tsunami-bowl": (dict(dx=0.1, t_end=4e-3, output_every=2e-3), 2)}  # moving walls (not in CI)


def main(argv) -> int:
    from test_robust_restart import _run  # the CPU restart test's run under a checkpoint control

    from cases import get_case
    from sph.simulation import set_default_backend

    set_default_backend("cuda")
    for name in argv or SCENES:
        over, stop = SCENES[name]
        mod = get_case(name)
        cfg = dataclasses.replace(mod.Config.quick(), **over)
        with tempfile.TemporaryDirectory() as tmp:
            ref, ref_final = _run(mod, cfg, Path(tmp) / "whole")
            part, _ = _run(mod, cfg, Path(tmp) / "stopped", stop_at_step=stop)
            res, final = _run(mod, cfg, Path(tmp) / "stopped", restart=True)
        a, b = final["sim"], ref_final["sim"]
        same = {k: bool(np.array_equal(a["pa"][k], b["pa"][k])) for k in ("x", "v", "rho", "p")}
        m1, m2 = res.metrics_json(), ref.metrics_json()
        differ = sorted(k for k in set(m1) | set(m2) if k not in ("wall_time_s", "compile_s") and m1.get(k) != m2.get(k))
        print(json.dumps({"case": name, "backend": res.metrics_json().get("backend"),
                          "status": [ref.status, part.status, res.status],
                          "n_steps": [ref.n_steps, part.n_steps, res.n_steps], "stop": stop,
                          "same_state": same, "metrics_differ": differ}), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
