"""BP4's crest on its way up the beach in three models and the lab: is SPH's lead its own (issue 14)?

    PYTHONPATH=. python benchmarks/bp4_dispersive.py [--sph out/solitary-beach] [--dx 0.025]
        [--csv benchmarks/results/bp4_dispersive.csv]

For H/d = 0.3 on the 1:19.85 beach it prints, at t/T = 5, 10, 15, 20, the crest (x/d of its centroid, the
highest eta/d; offshore of the initial shoreline) of the lab (Synolakis 1987, t/T = 15 and 20), the
dispersive Serre-Green-Naghdi reference (reference/sgn.py, from BP4's long-wave initial wave and from its
own soliton; past McCowan's limit it runs unbroken, flagged), the shallow-water reference
(reference/nswe.py, no dispersion, the case's Cf = 0.005) and an SPH run's profiles.csv (``--sph``, a
solitary-beach output folder), and each model's mean distance from the lab's profile points at t/T = 15.
Then the clock check on the non-breaking H/d = 0.0185, where the Serre-Green-Naghdi reference holds (its
crest stays under McCowan's limit; its wave meets its wall at x/d = 0.5 at t/T = 33.6, so t/T = 40 is read
past that): its mean distance from the lab's t/T = 30 and 40 profiles (x/d >= 2) with its clock shifted by
-1 .. +1 T; a best shift near 0 says the lab's time origin is the one the case uses.
"""
import argparse
import json
import math
import os

import numpy as np
import pandas as pd

from cases.solitary_beach import crest_x
from reference import nswe, sgn
from reference.solitary import bp4_profiles

TIMES = (5.0, 10.0, 15.0, 20.0)
COT = 19.85


def crest(x, eta, x_min=0.0):
    """(x, eta) of the crest offshore of x_min: the case's crest centroid (solitary_beach.crest_x) and the
    highest surface there."""
    x, eta = np.asarray(x, dtype=float), np.asarray(eta, dtype=float)
    m = (x >= x_min) & np.isfinite(eta)
    return crest_x(x, eta, x_min), float(eta[m].max())


def lab_error(x, eta, lab_t, x_min=0.0):
    g = lab_t[lab_t.x_over_d >= x_min]
    return float(np.mean(np.abs(np.interp(g.x_over_d, x, eta) - g.eta_over_d)))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--sph", default="", help="a solitary-beach output folder (profiles.csv) at H/d = 0.3")
    ap.add_argument("--dx", type=float, default=0.025, help="the reference grids' spacing / d")
    ap.add_argument("--csv", default="", help="write the table here too")
    a = ap.parse_args()
    lab = bp4_profiles(0.3)
    rows = []

    def add(model, t, xc, ec, err=math.nan, note=""):
        rows.append({"model": model, "t_over_T": t, "crest_x_over_d": xc, "crest_eta_over_d": ec,
                     "profile_error_lab_over_d": err, "note": note})

    for t, g in lab.groupby("t_over_T"):
        if t in TIMES:
            add("lab", t, *crest(g.x_over_d, g.eta_over_d))
    for initial in ("long-wave", "soliton"):
        run = sgn.plane_beach_solitary(0.3, COT, TIMES, dx=a.dx, initial=initial, past_break=True)
        t_break = run.t_break
        for t, (x, eta) in run.profiles.items():
            err = lab_error(x, eta, lab[lab.t_over_T == t], x_min=1.0) if t in set(lab.t_over_T) else math.nan
            add(f"SGN ({initial})", t, *crest(x, eta, 1.0), err,
                f"unbroken past McCowan's limit (t/T = {t_break:.1f})" if t > t_break else "")
    nprof, _, _ = nswe.plane_beach_solitary(0.3, COT, TIMES, dx=0.01, friction=0.005)
    for t, (x, eta) in nprof.items():
        e = np.where(np.isnan(eta), nswe.plane_beach_bed(x, COT), eta)
        err = lab_error(x, e, lab[lab.t_over_T == t]) if t in set(lab.t_over_T) else math.nan
        add("NSWE (Cf 0.005)", t, *crest(x, e), err)
    if a.sph:
        p = pd.read_csv(os.path.join(a.sph, "profiles.csv"))
        with open(os.path.join(a.sph, "metrics.json")) as fh:
            dx = json.load(fh)["params"]["dx"]
        for t in TIMES:
            g = p[np.isclose(p.t_over_T, t)]
            if len(g):
                err = lab_error(g.x_over_d, g.eta_over_d, lab[lab.t_over_T == t]) if t in set(lab.t_over_T) \
                    else math.nan
                add(f"SPH (dx = {dx:g} m)", t, *crest(g.x_over_d, g.eta_over_d), err)
    table = pd.DataFrame(rows)
    with pd.option_context("display.width", 200, "display.max_colwidth", 60):
        print(table.to_string(index=False, float_format=lambda v: f"{v:.3f}"))

    lab0 = bp4_profiles(0.0185)
    shifts = np.round(np.arange(-1.0, 1.0 + 1e-9, 0.25), 2)
    want = sorted({float(t + s) for t in (30.0, 40.0) for s in shifts})
    run = sgn.plane_beach_solitary(0.0185, COT, want, dx=a.dx, x_wall=0.5, past_break=True)
    prof = run.profiles
    print(f"\nH/d = 0.0185 (SGN; McCowan's limit at t/T = {run.t_break:.1f}, the wave at its wall at "
          f"x/d = 0.5 at "
          f"{run.t_wall:.1f}): mean |eta - lab| / d at x/d >= 2")
    for tl in (30.0, 40.0):
        errs = {s: lab_error(*prof[tl + s], lab0[lab0.t_over_T == tl], x_min=2.0) for s in shifts
                if tl + s in prof}
        best = min(errs, key=errs.get)
        print(f"  t/T = {tl:g}: " + "  ".join(f"{s:+.2f} T {e:.5f}" for s, e in errs.items())
              + f"   best shift {best:+.2f} T")
        for s, e in errs.items():
            rows.append({"model": "SGN clock check (H/d 0.0185)", "t_over_T": tl, "crest_x_over_d": math.nan,
                         "crest_eta_over_d": math.nan, "profile_error_lab_over_d": e,
                         "note": f"model clock shifted {s:+.2f} T"})
    if a.csv:
        pd.DataFrame(rows).to_csv(a.csv, index=False)


if __name__ == "__main__":
    main()
