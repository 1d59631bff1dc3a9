#!/usr/bin/env python
"""Peer benchmark: PySPH 1.0b2's 2D WCSPH dam break against ours (``sph bench``).

Not a test and not run by CI.  See benchmarks/README.md for the PySPH venv this needs.

    python benchmarks/peer_pysph.py --particles 100000 --steps 200 --threads 2 [--json]

What it runs, one process at a time:

1. ours: ``.venv/bin/python -m sph bench --case dam-break-2d --particles N --steps S
   --threads T --json`` (and again with --threads 1 when T > 1, for a serial-vs-serial
   ratio).  Its h/dx and kernel are then used for PySPH.
2. PySPH: this same file, run by the PySPH venv's python in worker mode, drives
   ``pysph.examples.dam_break_2d.DamBreak2D`` (scheme ``wcsph``, the example's own
   integrator ``PECIntegrator`` and kernel ``WendlandQuintic``) at the dx that gives about N
   particles (fluid + walls) and hdx = ours' h/dx (PySPH: h = hdx * dx), once serial and
   once with ``--openmp`` under OMP_NUM_THREADS=T.  It runs W + S steps (W warm-up steps,
   default 10) and times the last S from a post-step callback, so code generation and
   compilation (``app.setup``), the initial acceleration evaluation and the first W steps
   are excluded.  The number of right-hand-side (acceleration) evaluations per step is
   counted from PySPH's own profiler, not assumed.

The example in PySPH 1.0b2 builds its particles with the module-level ``h`` and ``m`` of its
default dx = 0.03 whatever ``--dx`` says (m = 0.9 kg at any dx): at any other dx the mass is
wrong, the column blows up within ~40 steps, NaN positions reach ``LinkedListNNPS._bin``
and it segfaults.  The worker therefore sets m = dx^2 rho0 and h = hdx dx on both arrays
after the example created them; nothing else of the example is changed.
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
DEFAULT_OURS_PYTHON = str(REPO / ".venv" / "bin" / "python")
DEFAULT_PYSPH_PYTHON = os.environ.get("PYSPH_PYTHON", "/tmp/pysph-venv2/bin/python")
# PySPH/compyle cache generated extension modules under ~/.pysph and ~/.compyle; a private
# HOME keeps them apart from any other PySPH build on the machine (a module compiled against
# another venv's cyarray/numpy would be loaded as-is if its source hash matched).
DEFAULT_PYSPH_HOME = os.environ.get("PYSPH_HOME", "/tmp/pysph-home")
RESULT_TAG = "PYSPH_RESULT "

# ours' kernel name -> PySPH kernel class (the WCSPH example hard-codes WendlandQuintic)
KERNELS = {"wendland": "WendlandQuintic", "wendland_c2": "WendlandQuintic", "cubic": "CubicSpline"}


# ----------------------------------------------------------------------------------------
# worker: runs inside the PySPH venv
# ----------------------------------------------------------------------------------------
def _pysph_count(dx):
    """Particles the 1.0b2 example makes at this dx (non-staggered: 4 wall layers)."""
    from pysph.examples import dam_break_2d as db
    from pysph.tools.geometry import get_2d_block, get_2d_tank

    xt, _ = get_2d_tank(dx=dx, length=db.container_width, height=db.container_height,
                        base_center=[2, 0], num_layers=4)
    xf, _ = get_2d_block(dx=dx, length=db.fluid_column_width, height=db.fluid_column_height,
                         center=[0.5, 1])
    return len(xf) + len(xt)


def _pysph_dx_for(n_target):
    import math

    lo, hi = math.log(1e-4), math.log(0.2)  # count falls as dx grows
    seen = {}
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        dx = math.exp(mid)
        n = seen.setdefault(dx, _pysph_count(dx))
        if n > n_target:
            lo = mid
        else:
            hi = mid
    return min(seen.items(), key=lambda kv: abs(kv[1] - n_target))[0]


def worker(argv) -> int:
    p = argparse.ArgumentParser(prog="peer_pysph.py --_worker")
    p.add_argument("--particles", type=int, required=True)
    p.add_argument("--steps", type=int, required=True)
    p.add_argument("--warmup", type=int, default=10)
    p.add_argument("--hdx", type=float, required=True)
    p.add_argument("--openmp", action="store_true")
    p.add_argument("--out", required=True)
    a = p.parse_args(argv)

    import numpy as np
    import pysph
    from compyle.profile import get_profile_info
    from pysph.examples import dam_break_2d as db

    dx = _pysph_dx_for(a.particles)
    stamps = []

    from pysph_example_fix import with_consistent_mass

    class Bench(with_consistent_mass(db)):
        def post_step(self, solver):
            stamps.append(time.perf_counter())

    app = Bench(fname="pysph_dam_break_2d", output_dir=a.out)
    args = ["--scheme", "wcsph", "--dx", repr(dx), "--hdx", repr(a.hdx),
            "--max-steps", str(a.warmup + a.steps), "--disable-output", "-q", "-d", a.out]
    if a.openmp:
        args.append("--openmp")
    t0 = time.perf_counter()
    app.setup(args)  # equations -> generated Cython -> compiled (or loaded from the cache)
    setup_s = time.perf_counter() - t0
    t0 = time.perf_counter()
    app.solve()
    solve_s = time.perf_counter() - t0
    done = len(stamps)
    if done < a.warmup + 2:
        raise SystemExit(f"pysph ran only {done} steps")
    timed = done - a.warmup
    wall = stamps[-1] - stamps[a.warmup - 1] if a.warmup > 0 else stamps[-1] - t0

    prof = get_profile_info()
    top = prof.get(0, {})
    evals = sum(v["calls"] for k, v in top.items() if k.startswith("acceleration_eval"))
    initial = sum(v["calls"] for k, v in top.items() if k.endswith("initial_acceleration"))
    nnps_updates = sum(v["calls"] for k, v in top.items() if k == "nnps.update")
    # neighbour passes per evaluation: groups holding an equation with sources
    groups = app.equations
    passes = sum(1 for g in groups if any(getattr(e, "sources", None) for e in g.equations))
    parts = app.particles
    fluid = [pa for pa in parts if pa.name == "fluid"][0]
    n = sum(pa.get_number_of_particles() for pa in parts)
    x = fluid.x
    r = {
        "code": "pysph", "version": pysph.__version__, "openmp": a.openmp,
        "threads": int(os.environ.get("OMP_NUM_THREADS", "0")) if a.openmp else 1,
        "particles": int(n), "fluid_particles": int(fluid.get_number_of_particles()),
        "dx": dx, "hdx": a.hdx, "h": a.hdx * dx, "h_mean_end": float(np.mean(fluid.h)),
        "kernel": type(app.solver.kernel).__name__,
        "integrator": type(app.solver.integrator).__name__,
        "nnps": type(app.nnps).__name__ if getattr(app, "nnps", None) is not None else None,
        "steps": timed, "warmup_steps": a.warmup, "wall_s": wall,
        "step_ms": 1e3 * wall / timed, "particle_steps_per_s": n * timed / wall,
        "rhs_evals": int(evals), "initial_evals": int(initial),
        "rhs_per_step": evals / done, "neighbour_passes_per_rhs": passes,
        "nnps_updates_per_step": nnps_updates / done,
        "setup_compile_s": setup_s, "solve_s": solve_s, "t_end": float(app.solver.t),
        "finite": bool(np.isfinite(x).all()),
    }
    print(RESULT_TAG + json.dumps(r), flush=True)
    return 0


# ----------------------------------------------------------------------------------------
# driver: runs with any python 3
# ----------------------------------------------------------------------------------------
def run_ours(py, particles, steps, threads, timeout, integrator="kdk"):
    cmd = [py, "-m", "sph", "bench", "--case", "dam-break-2d", "--particles", str(particles),
           "--steps", str(steps), "--threads", str(threads), "--integrator", integrator, "--json"]
    out = subprocess.run(cmd, cwd=REPO, capture_output=True, text=True, timeout=timeout)
    if out.returncode != 0:
        raise SystemExit(f"ours failed ({out.returncode}): {' '.join(cmd)}\n{out.stderr[-3000:]}")
    r = json.loads(out.stdout.strip().splitlines()[-1])
    r["code"] = "ours"
    r["rhs_per_step"] = 1  # one right-hand side per step: kdk splits it into a density and a force pass
    r["neighbour_passes_per_rhs"] = r.get("neighbour_passes_per_step", 2)
    return r


def run_pysph(py, home, particles, steps, warmup, hdx, threads, openmp, timeout):
    env = dict(os.environ, HOME=home, OMP_NUM_THREADS=str(threads if openmp else 1))
    Path(home).mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix="pysph-bench-") as d:
        cmd = [py, os.path.abspath(__file__), "--_worker", "--particles", str(particles),
               "--steps", str(steps), "--warmup", str(warmup), "--hdx", repr(hdx), "--out", d]
        if openmp:
            cmd.append("--openmp")
        out = subprocess.run(cmd, cwd=d, env=env, capture_output=True, text=True, timeout=timeout)
    lines = [ln for ln in out.stdout.splitlines() if ln.startswith(RESULT_TAG)]
    if out.returncode != 0 or not lines:
        raise SystemExit(f"pysph failed ({out.returncode}): {' '.join(cmd)}\n"
                         f"{out.stdout[-2000:]}\n{out.stderr[-3000:]}")
    return json.loads(lines[-1][len(RESULT_TAG):])


def _row(r, label):
    rhs = r["rhs_per_step"]
    return {"code": label, "threads": r["threads"], "particles": r["particles"], "steps": r["steps"],
            "particle_steps_per_s": r["particle_steps_per_s"], "rhs_per_step": rhs,
            "particle_rhs_per_s": r["particle_steps_per_s"] * rhs,
            "neighbour_passes_per_step": rhs * r["neighbour_passes_per_rhs"]}


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if argv and argv[0] == "--_worker":
        return worker(argv[1:])
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--particles", type=int, default=100_000, help="about N particles, fluid + walls")
    p.add_argument("--steps", type=int, default=200, help="timed steps per run")
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--warmup", type=int, default=10, help="PySPH steps run before timing")
    p.add_argument("--hdx", type=float, default=None, help="PySPH hdx (h = hdx dx); default: ours' h/dx")
    p.add_argument("--pysph-python", default=DEFAULT_PYSPH_PYTHON)
    p.add_argument("--pysph-home", default=DEFAULT_PYSPH_HOME, help="HOME for PySPH's code cache")
    p.add_argument("--ours-python", default=DEFAULT_OURS_PYTHON)
    p.add_argument("--skip-serial", action="store_true", help="only the T-thread runs")
    p.add_argument("--timeout", type=float, default=3600, help="seconds per run")
    p.add_argument("--integrator", default="kdk", choices=("kdk", "pec"),
                   help="ours' time step: kdk (2 neighbour passes, the cases' default) or pec (1, as PySPH)")
    p.add_argument("--json", action="store_true")
    a = p.parse_args(argv)
    if a.warmup < 1:
        p.error("--warmup must be at least 1")

    log = (lambda *s: print(*s, file=sys.stderr, flush=True))
    log(f"ours: {a.particles} particles, {a.steps} steps, {a.threads} threads ...")
    ours_t = run_ours(a.ours_python, a.particles, a.steps, a.threads, a.timeout, a.integrator)
    ours_1 = ours_t
    if a.threads != 1 and not a.skip_serial:
        log("ours: 1 thread ...")
        ours_1 = run_ours(a.ours_python, a.particles, a.steps, 1, a.timeout, a.integrator)
    hdx = a.hdx if a.hdx is not None else float(ours_t["h_factor"])
    kernel = KERNELS.get(str(ours_t.get("kernel", "")).lower(), "?")
    if kernel != "WendlandQuintic":
        log(f"warning: ours uses kernel {ours_t.get('kernel')!r}; PySPH's WCSPH example uses WendlandQuintic")

    pysph_1 = None
    if not a.skip_serial:
        log(f"pysph serial: hdx {hdx} ...")
        pysph_1 = run_pysph(a.pysph_python, a.pysph_home, a.particles, a.steps, a.warmup, hdx, 1,
                            False, a.timeout)
    log(f"pysph --openmp, OMP_NUM_THREADS={a.threads} ...")
    pysph_t = run_pysph(a.pysph_python, a.pysph_home, a.particles, a.steps, a.warmup, hdx,
                        a.threads, True, a.timeout)

    for r in (pysph_1, pysph_t):
        if r is not None and not r["finite"]:
            log(f"warning: PySPH run (openmp={r['openmp']}) ended with non-finite positions")
    rows = []  # with T == 1 ours runs once and is compared with both PySPH builds
    if pysph_1 is not None:
        rows.append(_row(pysph_1, "pysph serial"))
    if ours_1 is not ours_t:
        rows.append(_row(ours_1, "ours"))
    rows += [_row(pysph_t, "pysph openmp"), _row(ours_t, "ours")]

    ratios = []
    pairs = [(ours_t, pysph_t, "ours / pysph openmp")]
    if pysph_1 is not None:
        pairs.insert(0, (ours_1, pysph_1, "ours / pysph serial"))
    for o, q, label in pairs:
        ro, rq = _row(o, "ours"), _row(q, "pysph")
        ratios.append({
            "pair": label, "threads": o["threads"], "pysph_threads": q["threads"],
            "per_particle_step": ro["particle_steps_per_s"] / rq["particle_steps_per_s"],
            "per_rhs_evaluation": ro["particle_rhs_per_s"] / rq["particle_rhs_per_s"],
            "per_neighbour_pass": (ro["particle_steps_per_s"] * ro["neighbour_passes_per_step"])
            / (rq["particle_steps_per_s"] * rq["neighbour_passes_per_step"]),
        })

    setup = {
        "ours": {k: ours_t.get(k) for k in ("kernel", "h_factor", "dx", "particles", "fluid_particles",
                                             "compile_s", "neighbour_rebuilds")},
        "pysph": {k: pysph_t.get(k) for k in ("version", "kernel", "integrator", "nnps", "hdx", "dx",
                                               "particles", "fluid_particles", "rhs_per_step",
                                               "neighbour_passes_per_rhs", "nnps_updates_per_step",
                                               "setup_compile_s", "warmup_steps", "finite")},
    }
    if a.json:
        print(json.dumps({"rows": rows, "ratios": ratios, "setup": setup,
                          "raw": {"ours": [ours_t] + ([ours_1] if ours_1 is not ours_t else []),
                                  "pysph": [r for r in (pysph_1, pysph_t) if r is not None]}}))
        return 0

    s = setup["pysph"]
    print(f"PySPH {s['version']}: dam_break_2d wcsph, {s['integrator']}, {s['kernel']}, {s['nnps']}, "
          f"hdx {s['hdx']:g}, dx {s['dx']:.5g}; compile/setup {s['setup_compile_s']:.1f} s (excluded)")
    o = setup["ours"]
    print(f"ours: dam-break-2d, kernel {o['kernel']}, h/dx {o['h_factor']:g}, dx {o['dx']:.5g}")
    hdr = (f"{'code':<14}{'threads':>8}{'particles':>11}{'steps':>7}{'p-steps/s':>13}"
           f"{'RHS/step':>10}{'p-steps/s x RHS':>17}{'nbr passes/step':>17}")
    print(hdr)
    print("-" * len(hdr))
    for r in rows:
        print(f"{r['code']:<14}{r['threads']:>8d}{r['particles']:>11d}{r['steps']:>7d}"
              f"{r['particle_steps_per_s']:>13.4g}{r['rhs_per_step']:>10.3g}"
              f"{r['particle_rhs_per_s']:>17.4g}{r['neighbour_passes_per_step']:>17.3g}")
    for q in ratios:
        print(f"{q['pair']} ({q['threads']} vs {q['pysph_threads']} threads): "
              f"{q['per_particle_step']:.2f}x per particle-step, "
              f"{q['per_rhs_evaluation']:.2f}x per RHS evaluation, "
              f"{q['per_neighbour_pass']:.2f}x per neighbour pass")
    return 0


if __name__ == "__main__":
    sys.exit(main())
