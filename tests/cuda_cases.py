"""Every case of the registry through `sph run CASE --quick [--set ...] --backend cpu|cuda` and
the metrics of the two runs compared, one JSON object per case and line.

Run by tests/test_cuda_cases.py under the CUDA simulator (``NUMBA_ENABLE_CUDASIM=1``); on a GPU
machine it runs as is (benchmarks/gpu_check.sh).  Both runs go through the CLI's own entry
point (``sph.cli.main``) in this one process, so Python and Numba start once, not twice per case.

The simulator runs every CUDA thread as a Python thread, about 10^4 times slower than the
device, so each case stops after a few steps: ``SIM_T_END`` gives the shortened t_end per case
(a case missing from it gets ``DEFAULT_FRACTION`` of its quick t_end).  ``--mutate FLAG`` zeroes
one flag of the CUDA force pass (a dropped term) to show the comparison catches it.
"""
from __future__ import annotations

import contextlib
import io
import json
import math
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

# simulated seconds per case under the simulator: a few steps of the quick configuration (the
# quick runs' mean dt in the comment, measured 2026-12-15)
SIM_T_END = {
    "conduction-2d": 1.75,            # dt 0.014 s; outputs before 0.02 L^2/alpha (1.72 s) are refused
    "conduction-bimaterial": 15.5,    # dt 0.021 s; the same rule: 15.39 s
    "couette-fixed": 0.005,           # dt 1.25e-3 s; the case refuses outputs before 0.005 gap^2/nu,
    "couette-moving": 0.005,          #   so its one output is at t_end
    "dam-break-2d": 1e-4,             # dt 7.6e-5 s
    "dam-break-3d": 2.5e-4,           # dt 2.5e-4 s (6264 particles: one step is what the simulator affords)
    "hydrostatic-bowl": 1e-3,         # dt 4.1e-4 s
    "surface-tension-square": 3e-5,   # dt 7.0e-6 s (capillary/acoustic)
    "tsunami-bowl": 7e-4,             # dt 3.3e-4 s
    "solitary-beach": 0.065,          # the case refuses t_end <= T/2 (0.0618 s at its quick H/d): ~136 steps
    "composite-beach": 2e-3,          # after the paddle file's first row (its t_end is on that clock)
}
# coarser than --quick under the simulator, where a case's cost would pass the test's 30 min limit:
# conduction-bimaterial's quick run (40 columns, 722 steps to its first allowed output) took 46 min on the
# simulator beside two other runs (2026-12-23), most likely session 19's failure of this case (the metrics
# agreed to 0 when it finished); at 20 columns a quarter of the particles and of the steps (the diffusive dt
# goes with dx^2), the interface still on a particle boundary.  solitary-beach's quick run zeroes its profiles
# on a still-water companion run of 6 T, eleven times the 0.065 s compared here (the same flume loop without
# the wave): over 30 min on the simulator beside two other runs (2026-12-23); gauge_zero=nominal compares the
# wave's run alone
SIM_SETS = {"conduction-bimaterial": ["dx=0.005"], "solitary-beach": ["gauge_zero=nominal"]}
# output at t_end only (these cases refuse earlier outputs, where their references are not accurate)
ONE_OUTPUT = {"conduction-2d", "conduction-bimaterial", "couette-fixed", "couette-moving"}
# more than a few minutes on the simulator even so (125 and 730 steps; one 3D step): in the slow suite only
SLOW_ON_SIMULATOR = {"conduction-2d", "conduction-bimaterial", "dam-break-3d",  # (3D: 6264 particles)
                     "solitary-beach"}                                         # (136 steps of 2560)
DEFAULT_FRACTION = 1e-3

REL_TOL = 1e-9  # the arithmetic is the same on both backends: metrics agree to round-off of printing
SKIP = {"wall_time_s", "compile_s", "backend", "params", "case", "status", "reason"}
TIMING = ("wall_time", "sph_time_s")  # metrics that are clock readings, not physics


def sim_t_start(name: str) -> float:
    """The reading of a case's t_end clock at the run's start: composite-beach's is the paddle file's
    (its first row, from the case's own setup), every other case's starts at 0."""
    if name == "composite-beach":
        from cases import composite_beach as cb

        return cb.setup(cb.Config.quick()).spec.t_clock
    return 0.0


def shortened_t_end(name: str) -> float | None:
    """The simulator's t_end for a case, None for a case without a time loop."""
    from cases import get_case

    mod = get_case(name)
    fields = getattr(mod.Config, "__dataclass_fields__", {})
    if "t_end" not in fields:
        return None
    if name in SIM_T_END:
        return sim_t_start(name) + SIM_T_END[name]
    cfg = mod.Config.quick()
    cfg = cfg.resolved() if hasattr(cfg, "resolved") else cfg
    return DEFAULT_FRACTION * cfg.t_end


def run(name: str, backend: str, out: Path, t_end) -> dict:
    from cases import get_case
    from sph import cli
    from sph.simulation import set_default_backend

    args = ["run", name, "--quick", "--no-progress", "--backend", backend, "--out", str(out)]
    for kv in SIM_SETS.get(name, ()):
        args += ["--set", kv]
    if t_end is not None:
        args += ["--set", f"t_end={t_end!r}"]
        span = t_end - sim_t_start(name)
        if "output_every" in get_case(name).Config.__dataclass_fields__:
            args += ["--set", f"output_every={span if name in ONE_OUTPUT else span / 2!r}"]
    with contextlib.redirect_stdout(io.StringIO()):
        try:
            rc = cli.main(args)
        finally:
            set_default_backend("cpu")
    d = json.loads((out / "metrics.json").read_text())
    d["exit_code"] = rc
    return d


def compare(a: dict, b: dict) -> dict:
    """Relative difference of every numeric metric (inf where only one is finite or NaN)."""
    out = {}
    for k in sorted(set(a) | set(b)):
        if k in SKIP or any(t in k for t in TIMING):
            continue
        x, y = a.get(k), b.get(k)
        if not (isinstance(x, (int, float)) and isinstance(y, (int, float))):
            out[k] = 0.0 if x == y else math.inf
        elif math.isnan(x) or math.isnan(y):
            out[k] = 0.0 if (math.isnan(x) and math.isnan(y)) else math.inf
        else:
            out[k] = abs(x - y) / max(abs(x), abs(y)) if x != y else 0.0
    return out


@contextlib.contextmanager
def mutated(flag: str | None):
    """The CUDA force pass with one flag zeroed (the CPU's untouched)."""
    if not flag:
        yield
        return
    from sph import cuda, passes

    slot = passes.FLAG_NAMES.index(flag)
    real = cuda.pass_kernel

    def patched(p, cfg):
        if p is passes.FORCES:
            cfg = cfg[:slot] + (0,) + cfg[slot + 1:]
        return real(p, cfg)

    cuda.pass_kernel = patched
    try:
        yield
    finally:
        cuda.pass_kernel = real


def main(argv) -> int:
    from cases import case_names

    mutate = None
    if argv[:1] == ["--mutate"]:
        mutate, argv = argv[1], argv[2:]
    for name in argv or case_names():
        t_end = shortened_t_end(name)
        with tempfile.TemporaryDirectory() as tmp:
            cpu = run(name, "cpu", Path(tmp) / "cpu", t_end)
            with mutated(mutate):
                gpu = run(name, "cuda", Path(tmp) / "cuda", t_end)
        diff = compare(cpu, gpu)
        print(json.dumps({"case": name, "t_end": t_end, "mutate": mutate, "backend": gpu.get("backend"),
                          "n_steps": [cpu["n_steps"], gpu["n_steps"]], "status": [cpu["status"], gpu["status"]],
                          "exit_code": [cpu["exit_code"], gpu["exit_code"]], "rel_diff": diff,
                          "worst": max(diff.values(), default=0.0)}), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
