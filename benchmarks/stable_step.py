"""Largest stable time-step factor of each integrator on the 2D dam break (issue 16).

Runs ``dam-break-2d`` to T = 3 at increasing ``cfl`` for KDK and PEC, one after the other in
this process, and prints (or writes as CSV) the status, steps, wall time, front and height
errors, pressure noise and which dt limit set the steps.  A run counts as stable when it
finishes ("ok") with its pressure noise below the stability map's 10 % bound
(``cases/dam_break_2d.py: stability_map``); the largest stable cfl is the last of an
unbroken run of stable factors from the smallest.

Why PEC gives out first, in short (the long form is in ``sph/integrate.py``): its predictor
uses the rates of the last midpoint, so on an acoustic mode y' = i w y one step is the
two-level map [y, g] -> [[1 + z, z/2], [z, z/2]] [y, g] with z = i w dt, whose larger
eigenvalue has |mu| - 1 = (w dt)^4 / 4 + ... > 0 at every dt: PEC lives on the scheme's
dissipation (artificial viscosity, delta-SPH), and the amplification outgrows it as w dt
rises (|mu| = 1.03 at w dt = 0.5, 1.15 at 0.7, 1.52 at 1).  KDK is a staggered leapfrog for
those waves: |mu| = 1 exactly up to w dt = 2.

    .venv/bin/python benchmarks/stable_step.py --n-across 20 --cfl 0.25 0.5 0.75 1.0 1.25 1.5
"""
from __future__ import annotations

import argparse
import csv
import sys
import time

import numpy as np

NOISE_BOUND = 0.10  # the stability map's "noisy" bound (cases/dam_break_2d.py)


def amplification(w_dt: float, integrator: str) -> float:
    """|mu| of one step on an undamped acoustic mode at w dt (see the module docstring)."""
    z = 1j * w_dt
    if integrator == "pec":
        m = np.array([[1 + z, z / 2], [z, z / 2]])
    else:  # staggered leapfrog for x'' = -w^2 x
        t = w_dt
        m = np.array([[1 - t * t / 2, t * (1 - t * t / 4)], [-t, 1 - t * t / 2]])
    return float(max(abs(np.linalg.eigvals(m))))


def run_one(n_across: int, cfl: float, integrator: str, extra: dict) -> dict:
    from cases import dam_break_2d as case

    cfg = case.Config(n_across=n_across, cfl=cfl, integrator=integrator, **extra)
    t0 = time.perf_counter()
    r = case.run(cfg, progress=False)
    m = r.metrics
    return {"integrator": integrator, "cfl": cfl, "n_across": n_across, "status": r.status,
            "steps": r.n_steps, "wall_s": round(time.perf_counter() - t0, 2),
            "front_err_ko": m.get("front_rel_error_ko", float("nan")),
            "front_err_mm": m.get("front_rel_error_mm", float("nan")),
            "height_err_mm": m.get("height_rel_error_mm", float("nan")),
            "pressure_noise": m.get("pressure_noise", float("nan")),
            "dt_share_cfl": m.get("dt_limit_share_cfl", float("nan")),
            "dt_share_force": m.get("dt_limit_share_force", float("nan")),
            "reason": (r.reason or "")[:80]}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n-across", type=int, default=20)
    ap.add_argument("--cfl", type=float, nargs="+", default=[0.25, 0.5, 0.75, 1.0, 1.25, 1.5])
    ap.add_argument("--integrators", nargs="+", default=["kdk", "pec"], choices=["kdk", "pec"])
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                    help="another dam-break parameter (a number), e.g. c_factor=10")
    ap.add_argument("--csv", help="write the rows here as well")
    args = ap.parse_args(argv)
    extra = {k: (int(v) if v.lstrip("-").isdigit() else float(v)) for k, v in (s.split("=", 1) for s in args.set)}
    rows = []
    for integ in args.integrators:
        for cfl in sorted(args.cfl):
            r = run_one(args.n_across, cfl, integ, extra)
            rows.append(r)
            print(", ".join(f"{k}={v:.4g}" if isinstance(v, float) else f"{k}={v}" for k, v in r.items()),
                  flush=True)
    for integ in args.integrators:
        best = None
        for r in (r for r in rows if r["integrator"] == integ):
            if r["status"] != "ok" or not r["pressure_noise"] < NOISE_BOUND:
                break
            best = r["cfl"]
        print(f"{integ}: largest stable cfl (ok, pressure noise < {NOISE_BOUND:g}) = {best}")
    if args.csv:
        with open(args.csv, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(rows[0]))
            w.writeheader()
            w.writerows(rows)
    return 0


if __name__ == "__main__":
    sys.exit(main())
