"""Every case of the registry through `sph run CASE --quick --backend cuda` on Numba's CUDA simulator,
against the CPU run of the same configuration (tests/cuda_cases.py: shortened t_end per case, the
simulator being ~10^4 x slower than a device).  The arithmetic is the same on both backends, so
every metric must agree to REL_TOL; a dropped term (the mutation test) must not."""
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from cases import case_names

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))
from cuda_cases import REL_TOL, SLOW_ON_SIMULATOR  # noqa: E402


def _run(*args) -> dict:
    pytest.importorskip("numba_cuda")
    env = dict(os.environ, NUMBA_ENABLE_CUDASIM="1", NUMBA_NUM_THREADS="1", PYTHONPATH=str(ROOT))
    r = subprocess.run([sys.executable, str(ROOT / "tests" / "cuda_cases.py"), *args], capture_output=True,
                       text=True, env=env, cwd=ROOT, timeout=3600)  # solitary-beach alone: 39 min (2026-12-23)
    assert r.returncode == 0, r.stderr[-3000:]
    return {d["case"]: d for d in map(json.loads, r.stdout.strip().splitlines())}


# CI's share (the not-slow suite): the dam break, a whole case through the CLI on the device path (KDK with
# walls, delta-SPH, artificial viscosity, gravity, its metrics and outputs).  The other cases (flume scenes, 3D, conduction) compare the same way in the
# slow suite: together they cost about 5 min of CPU on the simulator (measured 2026-12-15).
# hydrostatic-bowl (a still tank: the device path of dam-break-2d's KDK with walls and delta-SPH, about
# 55 s on the simulator) moved to the slow suite on 2026-12-18 (CI over 20 min on a slower 2-core machine)
# pressure-gradient (its one evaluation with the Bonet-Lok correction, about 45 s) likewise
# couette-moving and surface-tension-square (about 45 s and 50 s through the CLI on the simulator) likewise on
# 2026-12-21 (CI 1406 s on the checker's machine): their rows (Morris viscosity, the moving wall's ghost
# velocity, the periodic axis; the capillary limit and the surface-tension hook) are compared on the whole
# state, in a few steps, by tests/test_cuda.py in the quick suite instead (about 15 s and 8 s)
CI_ON_SIMULATOR = {"dam-break-2d"}


def _slow(case: str) -> bool:
    return case in SLOW_ON_SIMULATOR or case not in CI_ON_SIMULATOR


@pytest.fixture(scope="module")
def compared():
    return _run(*[c for c in case_names() if not _slow(c)])


@pytest.mark.parametrize("case", [pytest.param(c, marks=pytest.mark.slow if _slow(c) else ())
                                  for c in case_names()])
def test_case_on_cuda_matches_cpu(compared, case):
    d = compared[case] if case in compared else _run(case)[case]
    assert d["backend"] == "cuda"  # the device path really ran
    assert d["status"] == ["ok", "ok"] and d["exit_code"] == [0, 0]
    assert d["n_steps"][0] == d["n_steps"][1] and (d["t_end"] is None or d["n_steps"][0] >= 1)
    bad = {k: v for k, v in d["rel_diff"].items() if not v <= REL_TOL}
    assert not bad, bad


def test_comparison_catches_a_dropped_term():
    """Gravity dropped from the CUDA force pass only: the dam break's metrics must then differ."""
    d = _run("--mutate", "gravity", "dam-break-2d")["dam-break-2d"]
    assert d["mutate"] == "gravity" and d["worst"] > 1e3 * REL_TOL, d["rel_diff"]
