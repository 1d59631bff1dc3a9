"""Long-run stability (issue 17): scenes that should stay still, held for many times the
length of the verification runs.

* ``hydrostatic-hold``: the hydrostatic tank (``cases/hydrostatic_bowl.py``, default spacing)
  held for 20 s of physical time instead of 3: the pressure slope against depth stays within
  0.3 % of rho0 g, the kinetic energy stays below a bound (as a fraction of the column's
  potential energy scale m g depth), the free surface does not drift, no particle leaves the
  tank.
* ``basin-at-rest``: the tsunami-bowl basin (``cases/tsunami_bowl.py``, default spacing, flat
  seabed) with the piston held still for 10 s: no spurious wave above a stated height at the
  gauges.

The bounds are in ``reports/thresholds.toml`` under the pseudo-cases ``hydrostatic-bowl/long-run-20s``
and ``tsunami-bowl/basin-at-rest``; the slow tests (``tests/test_robust_long.py``) and the report's
"long-run stability" section (:func:`section`) read the same figures from :func:`run_all`.
"""
from __future__ import annotations

import html
import math
from pathlib import Path

import numpy as np

HOLD_T_END = 20.0       # s, issue 17
BASIN_T_END = 10.0      # s, issue 17
CASES = ("hydrostatic-bowl/long-run-20s", "tsunami-bowl/basin-at-rest")


def hydrostatic_hold(t_end: float = HOLD_T_END, progress: bool = False, **overrides) -> dict:
    """The hydrostatic tank at its default spacing held for t_end: figures and the history."""
    from cases import hydrostatic_bowl as hb

    cfg = hb.Config(t_end=t_end, **overrides)
    r = hb.run(cfg, progress=progress)
    hist = r.series["history.csv"]
    fluid_mass = cfg.rho0 * cfg.width * cfg.depth           # per metre of depth [kg/m]
    energy_scale = fluid_mass * cfg.g * cfg.depth           # m g depth [J/m]
    pd_ = r.series["pressure_depth.csv"]
    x = pd_.x.to_numpy()
    y = r.metrics.get("surface_height_end", math.nan) - pd_.depth.to_numpy()  # height above the floor
    outside = int(np.count_nonzero((x < 0) | (x > cfg.width) | (y < 0)))
    m = r.metrics
    ke = hist.kinetic_energy.to_numpy()
    late = hist.t.to_numpy() >= 1.0   # after the first second: what the hold keeps, not the release
    figures = {"status_ok": 1.0 if r.status == "ok" else 0.0,
               "t_end": float(hist.t.iloc[-1]) if len(hist) else 0.0,
               "rel_error_slope": m.get("rel_error_slope", math.nan),
               "kinetic_energy_rel_max": float(ke.max() / energy_scale) if ke.size else math.nan,
               "kinetic_energy_rel_late_max": float(ke[late].max() / energy_scale) if late.any() else math.nan,
               "max_speed_late": float(hist.max_speed.to_numpy()[late].max()) if late.any() else math.nan,
               "surface_drift_over_dx": abs(m.get("surface_height_end", math.nan) - cfg.depth) / cfg.dx,
               "max_penetration": m.get("max_penetration", math.nan),
               "n_outside_tank": float(outside), "mass_drift": m.get("mass_drift", math.nan),
               "n_steps": float(r.n_steps), "wall_time_s": r.wall_time_s, "n_particles": float(r.n_particles)}
    return {"figures": figures, "history": hist, "reason": r.reason}


def basin_at_rest(t_end: float = BASIN_T_END, progress: bool = False, **overrides) -> dict:
    """The tsunami-bowl basin with its piston held still for t_end: the largest surface
    elevation at the gauges (a wave the scene should not make) and the largest speed."""
    import pandas as pd

    from cases import tsunami_bowl as tb
    from cases._common import run_simulation
    from sph.particles import FLUID

    cfg = tb.Config(t_end=t_end, **overrides)
    sim = tb.make_simulation(cfg)
    for w in sim.moving_walls:  # the piston held still: its particles stay at rest where they stand
        w.velocity = w.acceleration = (lambda t, d=sim.pa.dim: np.zeros(d))
        sim.pa.v[w.mask] = 0.0
        sim.pa.aw[w.mask] = 0.0
    fluid = sim.pa.kind == FLUID
    dx, level = cfg.dx, tb.Geometry.of(cfg).level
    gauges = np.array(cfg.gauges)

    def record(s):
        x = s.pa.x[fluid]
        row = {"t": s.t, "max_speed": float(np.linalg.norm(s.pa.v[fluid], axis=1).max()),
               "kinetic_energy": s.kinetic_energy()}
        for k, xg in enumerate(gauges):  # free surface over the gauge: the top particle within dx, plus dx/2
            near = np.abs(x[:, 0] - xg) <= dx
            row[f"eta_gauge_{k + 1}"] = float(x[near, 1].max()) + 0.5 * dx - level if near.any() else math.nan
        return row

    out = run_simulation(sim, cfg.t_end, cfg.output_every or 0.02, record, progress=progress, desc="basin at rest")
    hist = pd.DataFrame(out.rows)
    eta = hist[[c for c in hist.columns if c.startswith("eta_gauge_")]].to_numpy()
    late = hist.t.to_numpy() >= 1.0
    figures = {"status_ok": 1.0 if out.status == "ok" else 0.0, "t_end": float(hist.t.iloc[-1]),
               "eta_abs_max_over_dx": float(np.nanmax(np.abs(eta)) / dx),
               "eta_abs_max_late_over_dx": float(np.nanmax(np.abs(eta[late])) / dx) if late.any() else math.nan,
               "max_speed_late": float(hist.max_speed.to_numpy()[late].max()) if late.any() else math.nan,
               "max_speed_over_wave_speed": float(hist.max_speed.max()) / math.sqrt(cfg.g * cfg.depth),
               "n_steps": float(out.n_steps), "wall_time_s": out.wall_time_s, "n_particles": float(sim.pa.n),
               "dx": dx}
    return {"figures": figures, "history": hist, "reason": out.reason}


def run_all(progress: bool = False) -> dict:
    """Both long runs: {pseudo-case: result dict}."""
    return {CASES[0]: hydrostatic_hold(progress=progress), CASES[1]: basin_at_rest(progress=progress)}


#: the report's tasks (reports/build.py runs them beside the cases' runs): pseudo-case -> (function, args)
TASKS = {CASES[0]: ("hydrostatic_hold", ()), CASES[1]: ("basin_at_rest", ())}


def _figure(results: dict):
    import matplotlib.pyplot as plt

    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(10, 3.6))
    h = results[CASES[0]]["history"]
    ax.semilogy(h.t, np.maximum(h.max_speed, 1e-12), label="max fluid speed")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("m/s")
    ax.set_title("hydrostatic tank held 20 s", fontsize=10)
    ax.legend(fontsize=8)
    b = results[CASES[1]]["history"]
    for c in [c for c in b.columns if c.startswith("eta_gauge_")]:
        ax2.plot(b.t, b[c] * 1000, lw=1, label=c.replace("eta_", ""))
    ax2.set_xlabel("t [s]")
    ax2.set_ylabel("surface elevation at the gauge [mm]")
    ax2.set_title("tsunami-bowl basin, piston still, 10 s", fontsize=10)
    ax2.legend(fontsize=7)
    fig.tight_layout()
    return fig


def section(out_dir, quick: bool, failed_lines: list, results: dict | None = None) -> str:
    """The report's "long-run stability" section (HTML) from ``results`` ({pseudo-case: what its
    function in :data:`TASKS` returned, or an error line}; None: both long runs, minutes, run here) in
    the full report; the quick report only names them.  Broken bounds and failed runs are appended to
    failed_lines."""
    from reports.thresholds import check

    head = '<h2 id="long-runs">long-run stability</h2>'
    if quick:
        return head + "<p>Full report only (a 20 s and a 10 s run; minutes): <code>sph verify</code>.</p>"
    results = run_all() if results is None else {name: results.get(name, "not run") for name in CASES}
    parts = [head, f"<p>{html.escape(__doc__.split(chr(10) + chr(10))[1])}</p>"]
    for name in [n for n, r in results.items() if isinstance(r, str)]:   # a run that raised
        failed_lines.append(f"{name}: run error: {results.pop(name)}")
        parts.append(f'<p class="fail">{html.escape(failed_lines[-1])}</p>')
    if len(results) < len(CASES):
        return "\n".join(parts)
    try:
        fig_dir = Path(out_dir) / "figures"
        fig_dir.mkdir(parents=True, exist_ok=True)
        fig = _figure(results)
        fig.savefig(fig_dir / "long_runs.png", dpi=110)
        parts.append('<img src="figures/long_runs.png" alt="long-run stability">')
    except Exception as e:  # noqa: BLE001 - a plot is a convenience; the numbers below stand
        parts.append(f'<p class="warn">plot failed: {html.escape(repr(e))}</p>')
    for name, res in results.items():
        verdicts = check(name, res["figures"], "full")
        failed_lines.extend(v.line() for v in verdicts if not v.passed)
        rows = "".join(f"<tr><td>{html.escape(v.bound.metric)}</td><td>{v.value:.4g}</td>"
                       f"<td>{html.escape(v.bound.describe())}</td>"
                       f"<td class=\"{'pass' if v.passed else 'fail'}\">{'ok' if v.passed else 'FAILS'}</td>"
                       f"<td class='small'>{html.escape(v.bound.source)}</td></tr>" for v in verdicts)
        other = "".join(f"<tr><td>{html.escape(k)}</td><td>{v:.4g}</td></tr>" for k, v in res["figures"].items())
        parts.append(f"<h3>{html.escape(name)}</h3><table><tr><th>metric</th><th>value</th><th>bound</th>"
                     f"<th></th><th>source</th></tr>{rows}</table>"
                     f"<details><summary>all figures</summary><table>{other}</table></details>")
        if res["reason"]:
            parts.append(f'<p class="fail">{html.escape(str(res["reason"]))}</p>')
    return "\n".join(parts)


if __name__ == "__main__":
    import json
    import sys

    which = sys.argv[1:] or ["hold", "basin"]
    for w in which:
        res = hydrostatic_hold(progress=True) if w == "hold" else basin_at_rest(progress=True)
        print(w, json.dumps(res["figures"], indent=1), res["reason"])
