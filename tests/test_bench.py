"""`sph bench --json` reports the contract's fields (speed itself is measured, never asserted here)."""
import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def test_bench_json_fields():
    r = subprocess.run([sys.executable, "-m", "sph", "bench", "--particles", "3000", "--steps", "3", "--json"],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout.strip().splitlines()[-1])
    for key in ("case", "backend", "threads", "particles", "steps", "particle_steps_per_s", "interactions_per_s",
                "compile_s", "bytes_per_particle", "split"):
        assert key in out
    assert set(out["split"]) == {"neighbours", "density", "forces", "integrate", "checks", "output"}
    assert out["particle_steps_per_s"] > 0 and 2000 < out["particles"] < 4500
    # time to solution (issue 16): the fluid share of the throughput and the steps a simulated second takes
    for key in ("fluid_particle_steps_per_s", "steps_per_sim_s", "wall_s_per_sim_s", "dt_mean_s", "dt_limits"):
        assert key in out
    assert 0 < out["fluid_particle_steps_per_s"] < out["particle_steps_per_s"]
    assert out["fluid_particle_steps_per_s"] / out["particle_steps_per_s"] == pytest.approx(
        out["fluid_particles"] / out["particles"])
    # the early steps are acoustic-CFL limited: dt = cfl h / (c0 + vmax) with vmax << c0
    h = out["h_factor"] * out["dx"]
    assert out["dt_mean_s"] == pytest.approx(out["cfl"] * h / out["c0"], rel=0.05)
    assert out["steps_per_sim_s"] == pytest.approx(1.0 / out["dt_mean_s"])
    assert sum(out["dt_limits"].values()) == out["steps"]


@pytest.mark.slow  # 33 s (CI over 20 min on the 2-core AMD machine of 2026-12-18)
def test_bench_cuda_backend_on_the_simulator():
    import os

    env = dict(os.environ, NUMBA_ENABLE_CUDASIM="1", NUMBA_NUM_THREADS="1")
    r = subprocess.run([sys.executable, "-m", "sph", "bench", "--particles", "400", "--steps", "2", "--backend", "cuda",
                        "--json"], capture_output=True, text=True, env=env)
    assert r.returncode == 0, r.stderr
    out = json.loads(r.stdout.strip().splitlines()[-1])
    assert out["backend"] == "cuda" and out["cuda_simulator"] is True
    assert out["device_bytes_per_particle"] > 0 and out["particle_steps_per_s"] > 0


def test_dt_limit_shares_count_which_limit_set_the_step():
    from sph.simulation import RunStats

    st = RunStats(dt_limit_counts={"force": 1, "cfl": 3})
    assert st.dt_limit_shares() == {"cfl": 0.75, "force": 0.25}
    assert RunStats().dt_limit_shares() == {}


def test_peer_section_ratios_and_render(tmp_path):
    """The PySPH section's arithmetic on a small frame: speed-up at equal spacing is PySPH's wall time
    over ours; at PySPH's front error, ours' wall time is interpolated (log wall, linear error) on
    the segment that brackets it; the section renders from stored files alone."""
    import math

    import pandas as pd

    from reports import peer_section

    rows = [dict(code="ours", variant="v", n_across=n, wall_s=w, front_rel_error_ko=e, front_rel_error_mm=e,
                 height_rel_error_mm=0.01, front_rel_error_ref=f) for n, w, e, f in ((25, 1.0, 0.06, 0.03),
                                                                                    (50, 4.0, 0.10, 0.01))]
    rows += [dict(code="pysph", variant="d", n_across=n, wall_s=w, front_rel_error_ko=e, front_rel_error_mm=e,
                  height_rel_error_mm=0.02, front_rel_error_ref=f) for n, w, e, f in ((25, 3.0, 0.08, 0.02),
                                                                                      (50, 20.0, 0.09, 0.04))]
    df = pd.DataFrame(rows, columns=peer_section.COLUMNS)
    r = {x["n_across"]: x for x in peer_section.ratios(df)}
    assert r[25]["speed-up at equal spacing"] == pytest.approx(3.0)
    assert r[50]["speed-up at equal spacing"] == pytest.approx(5.0)
    assert r[50]["MM height err diff [pt]"] == pytest.approx(-1.0)
    # PySPH's 0.08 at 25 across lies halfway from 0.06 to 0.10 on ours: wall exp(mean(log 1, log 4)) = 2
    assert r[25]["speed-up at PySPH's KO front error"] == pytest.approx(3.0 / 2.0)
    # against the converged front: 0.02 halfway from 0.03 to 0.01 -> 3 / 2; PySPH's 0.04 at 50 is worse than
    # ours' cheapest run (0.03 in 1 s): 20 / 1 is a lower bound
    assert (r[25]["speed-up at PySPH's ref front error"], r[25]["how"]) == (pytest.approx(1.5), "=")
    assert (r[50]["speed-up at PySPH's ref front error"], r[50]["how"]) == (pytest.approx(20.0), ">=")
    assert r[50]["ref front err diff [pt]"] == pytest.approx(-3.0)
    assert math.isnan(peer_section._wall_at_error(df[df.code == "ours"], "front_rel_error_ko", 0.2))
    df.to_csv(tmp_path / f"{peer_section.STEM}.csv", index=False)
    ref = {"n_across": 140, "spread": 0.009, "ours": {"steps": 4155, "wall_s": 95.0},
           "pysph": {"steps": 14519, "wall_s": 435.0},
           "speed-up of ours' defaults at PySPH's error": {"against the ours front alone": ["25: = 1.5"]}}
    (tmp_path / f"{peer_section.STEM}.json").write_text(json.dumps({"date": "today", "reference": ref}))
    out = tmp_path / "report"
    html = peer_section.render(out, out / "figures", root=tmp_path)
    assert '<img src="figures/peer_front_sweep.png"' in html and (out / "figures" / "peer_front_sweep.png").exists()
    assert "the two are 0.90 % apart" in html and "25: = 1.5" in html
    assert "no stored PySPH comparison" in peer_section.render(out, out / "figures", root=tmp_path / "none")


def test_flume_section_largest_spacing_and_render(tmp_path):
    """The stored fine-spacing section: a target counts as met at the largest spacing whose run and every finer
    run meet it (a miss at a finer spacing takes the coarser ones with it); the targets are thresholds.toml's
    full bounds; a fresh run is compared with its stored row; the section renders from the CSV alone."""
    import math

    import pandas as pd

    from reports import flume_section as fs
    from reports.thresholds import Bound

    def row(bench, dx, **kw):
        base = dict(benchmark=bench, dx=dx, c_factor=10.0, t_start=268.1, particles=int(1 / dx**2),
                    steps=int(400 / dx), wall_s=1.0 / dx, runup=0.1, runup_rel_error=0.5, peak_error=math.nan,
                    peak_error_unclipped=math.nan, arrival_error_s=math.nan, profile_error_over_d=math.nan)
        base.update(kw)
        base["particle_steps"] = base["particles"] * base["steps"]
        return base

    df = pd.DataFrame([row(fs.BP5, 0.03, peak_error=0.2, arrival_error_s=0.15),
                       row(fs.BP5, 0.02, peak_error=0.09, arrival_error_s=0.25),
                       row(fs.BP5, 0.01, peak_error=0.05, arrival_error_s=0.1),
                       row(fs.BP4, 0.02, profile_error_over_d=0.03), row(fs.BP4, 0.01, profile_error_over_d=0.019)])
    assert fs.largest_meeting(df, fs.BP5, "peak_error", 0.1) == 0.02
    assert fs.largest_meeting(df, fs.BP5, "arrival_error_s", 0.2) == 0.01   # 0.02 misses, so 0.03 does not count
    assert math.isnan(fs.largest_meeting(df, fs.BP5, "runup_rel_error", 0.1))
    assert fs.largest_meeting(df, fs.BP4, "profile_error_over_d", 0.02) == 0.01
    assert fs.last_change(df, fs.BP5, "peak_error")[0] == pytest.approx(0.05 - 0.09)   # finest minus next
    assert math.isnan(fs.last_change(df, fs.BP5, "peak_error")[1])                   # one run per spacing
    two = pd.concat([df, pd.DataFrame([row(fs.BP5, 0.01, peak_error=0.08, t_start=265.05)])], ignore_index=True)
    assert fs.last_change(two, fs.BP5, "peak_error") == pytest.approx((0.065 - 0.09, 0.03))
    bounds = [Bound("composite-beach", "gauge_peak_rel_error_mean", "full", max=0.1, source="t"),
              Bound("composite-beach", "gauge_peak_rel_error_mean", "quick", max=0.5, source="t")]
    assert fs.target("composite-beach", "gauge_peak_rel_error_mean", bounds) == 0.1
    assert fs.target("solitary-beach", "profile_error_lab_over_d", bounds) is None
    csv = tmp_path / "flume_convergence.csv"
    df.to_csv(csv, index=False)
    ch = fs.changes_from_stored({"wall_runup_max": 0.11, "gauge_peak_rel_error_mean": 0.06,
                                 "gauge_arrival_error_max": 0.1}, {"dx": 0.01, "c_factor": 10.0, "t_start": 268.1},
                                path=csv)
    assert ch == pytest.approx({"runup_rel_change": 0.1, "peak_error_change": 0.01, "arrival_error_change_s": 0.0})
    with pytest.raises(LookupError, match="dx = 0.005"):
        fs.changes_from_stored({}, {"dx": 0.005, "c_factor": 10.0, "t_start": 268.1}, path=csv)
    out = tmp_path / "report"
    html = fs.render(out, out / "figures", path=csv, bounds=bounds)
    assert (out / "figures" / "flume_convergence.png").exists()
    assert "<td>BP5 B: gauge peaks, mean G5..G10</td><td>0.1</td><td>0.02 m</td>" in html
    assert "no stored flume runs" in fs.render(out, out / "figures", path=tmp_path / "none.csv")


def test_bp4_sweep_section_marks_each_run_against_the_bound(tmp_path):
    """The report's BP4 run-up-against-H/d part (reports/flume_section.render_sweep): each stored run is
    marked against thresholds.toml's bound on its error to the lab (none where there is no lab value: another
    slope), and the chart is drawn from the CSV alone."""
    import math

    import pandas as pd

    from reports import flume_section as fs
    from reports.thresholds import Bound

    def row(hd, cot, err, layout="bed-fitted"):
        return dict(H_over_d=hd, depth=0.15, beach_cot=cot, bed_friction=0.005, dx=0.01, water_layout=layout,
                    runup_over_d=0.5, lab_over_d=0.5, lab_scatter=0.02, runup_rel_error_lab=err,
                    nswe_runup_over_d=0.45, runup_rel_error_nswe=0.1, particles=7000, steps=25000, wall_s=150.0, threads=1,
                    commit="abc", command="python -m sph run solitary-beach")

    csv = tmp_path / "bp4_runup_sweep.csv"
    rows = [row(0.2, 19.85, 0.05), row(0.45, 19.85, 0.2, "lattice"), row(0.3, 10.0, math.nan)]
    pd.DataFrame(rows).to_csv(csv, index=False)
    bounds = [Bound(fs.SWEEP_CASE, "runup_rel_error_lab", "full", max=0.1, source="t")]
    out = tmp_path / "report"
    html = fs.render_sweep(out, out / "figures", path=csv, bounds=bounds)
    assert (out / "figures" / "bp4_runup_sweep.png").exists()
    cells = [r.split("</td><td>")[10] for r in html.split("<tr><td>")[1:]]   # the 'meets' column
    assert cells == ["yes", "no", "-"]


def test_piston_section_marks_each_run_against_the_crest_bound(tmp_path):
    """The report's solitary-wave piston part (reports/flume_section.render_pistons): each stored run's worst
    crest is marked against thresholds.toml's crest bound, and the chart is drawn from the CSV alone."""
    import pandas as pd

    from reports import flume_section as fs
    from reports.thresholds import Bound

    def row(wave, x, crest):
        return dict(wave=wave, H_over_d=0.5, depth=0.2, dx=0.02, x_over_d=x, crest_over_H=crest,
                    arrival_error_s=-0.01 * x, particles=5000, steps=9000, wall_s=60.0, threads=1, commit="abc",
                    date="2026-12-24", machine="cpu", command="python benchmarks/piston_waves.py")

    csv = tmp_path / "piston_waves.csv"
    pd.DataFrame([row("rayleigh", 5, 1.012), row("rayleigh", 25, 0.989),
                  row("boussinesq", 5, 0.971), row("boussinesq", 25, 0.888)]).to_csv(csv, index=False)
    bounds = [Bound(fs.PISTON_CASE, "crest_rel_error_max", "quick", max=0.03, source="t")]
    out = tmp_path / "report"
    html = fs.render_pistons(out, out / "figures", path=csv, bounds=bounds)
    assert (out / "figures" / "piston_waves.png").exists()
    rows = html.split("<tr><td>")[1:]
    assert [r.split("</td><td>")[0] for r in rows] == ["boussinesq", "rayleigh"]
    assert [r.split("</td><td>")[7] for r in rows] == ["no", "yes"]   # the 'meets' column
    assert "no stored runs" in fs.render_pistons(out, out / "figures", path=tmp_path / "none.csv", bounds=bounds)


SWEEP_MISS = ("H/d = 0.05 runs up short: R/d 0.168 at dx = 5 mm (H/dx 1.5, under the case's 2: unresolved) against "
              "the lab's 0.195, error 0.138 (bed-fitted water; the lattice's read 0.2145, +10.1 %); resolving the "
              "wave 3 spacings high takes dx = 2.5 mm, about 1.8e5 particles: a GPU run")


@pytest.mark.parametrize("H_over_d", [pytest.param(0.05, marks=pytest.mark.xfail(strict=True, reason=SWEEP_MISS)),
                                      0.1, 0.2, 0.3, 0.45, 0.6])
def test_stored_bp4_runs_at_other_waves_meet_the_lab_bound(H_over_d):
    """At each H/d on the lab's beach (d = 15 cm; benchmarks/results/bp4_runup_sweep.csv, the defaults and
    their bed friction unchanged, the still water in today's layout: bed-fitted columns since 2026-12-24
    session 23) the finest stored run is within thresholds.toml's bound of the lab's runs near its H/d
    (cases/solitary_beach.lab_runup): the target counts as met, as for BP4 and BP5 in the report
    (reports/flume_section.largest_meeting), where the finest run meets it.  The largest spacing meeting it
    with every finer run is in the note and the report's table.  The runs with the lattice's water (before
    session 23; H/d = 0.1 then ran up 10-17 % too far) stay in the table as history, not checked here."""
    import pandas as pd

    from cases import solitary_beach as sb
    from conftest import assert_bounds
    from reports import flume_section as fs

    df = pd.read_csv(fs.SWEEP)
    rows = df[(df.beach_cot == fs.LAB_COT) & np_isclose(df.H_over_d, H_over_d) & np_isclose(df.depth, 0.15)
              & (df.water_layout == sb.Config().water_layout)]
    assert len(rows), f"no stored run at H/d = {H_over_d} with the default still water"
    finest = rows.loc[rows.dx.idxmin()]
    assert_bounds(fs.SWEEP_CASE, {"runup_rel_error_lab": float(finest.runup_rel_error_lab)}, mode="full")


def np_isclose(a, b):
    import numpy as np

    return np.isclose(a.to_numpy(dtype=float), b)


def test_flume_convergence_rows_read_a_run_by_todays_readers(tmp_path):
    """benchmarks/flume_convergence.py: a BP5 run whose gauges read the lab's own records gets peak and arrival
    errors 0, zeroed or not: a run written above the nominal level (before gauge_zero existed: its
    history.csv, here 4 mm high on still water) is zeroed again on its still water before the wave maker's
    first move; the command rebuilt from what differs from the defaults; a row at the same key replaces the
    old one."""
    import importlib.util
    import json

    import numpy as np
    import pandas as pd

    from cases import composite_beach as cb

    spec = importlib.util.spec_from_file_location("flume_convergence", ROOT / "benchmarks" / "flume_convergence.py")
    fc = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(fc)
    lab = cb.load("bp5_gauges_B.csv")
    st = cb.setup(cb.Config(wave_maker="record", dx=0.03, stop="wall"))
    t0 = st.spec.t_clock
    lab = lab[lab.t >= t0 - 1e-9].reset_index(drop=True)
    runup = float(cb.bp5_runup("B")["R"])
    wall = np.where(lab.t >= 276.0, runup, 0.0)
    params = {"case": "B", "wave_maker": "record", "stop": "wall", "dx": 0.03, "c_factor": 10.0, "h_factor": 2.0,
              "t_start": t0, "bathymetry": "", "water_layout": "bed-fitted"}
    rows = []
    for name, zero in (("still", "still"), ("nominal", None)):
        d = tmp_path / name
        d.mkdir()
        meta = {"params": dict(params, **({"gauge_zero": zero} if zero else {})), "n_particles": 100,
                "n_steps": 1000, "wall_time_s": 10.0, "c0_over_max_speed": 20.0}
        (d / "metrics.json").write_text(json.dumps(meta))
        g = pd.DataFrame({"t": lab.t, **{k: lab[k] for k in cb.LAB_GAUGES}, "wall": wall})
        g.to_csv(d / "gauges.csv", index=False)
        h = g.assign(t=g.t - t0, t_clock=g.t)
        for k in (*cb.LAB_GAUGES, "wall"):
            h[k] = h[k] + (0.004 if zero is None else 0.0)
        h.to_csv(d / "history.csv", index=False)
        row = fc.row_bp5(d)
        assert row["peak_error"] == pytest.approx(0.0, abs=0.01) and row["arrival_error_s"] == 0.0, name
        assert row["runup"] == pytest.approx(runup, abs=0.005) and row["particle_steps"] == 1e5
        assert row["benchmark"] == fc.BENCHMARKS["bp5"]
        rows.append(dict(row, commit="c", date="", machine="", command="", note=name))
    assert fc.changed_params("bp5", params) == ["wave_maker=record", "stop=wall"]
    # a run made before the parameter (session 23) had its still water on the lattice: its own label, and
    # the command that makes it again says so
    old = {k: v for k, v in params.items() if k != "water_layout"}
    assert fc.changed_params("bp5", old) == ["water_layout=lattice", "wave_maker=record", "stop=wall"]
    (tmp_path / "still" / "metrics.json").write_text(json.dumps(dict(meta, params=dict(old, gauge_zero="still"))))
    assert fc.row_bp5(tmp_path / "still")["benchmark"] == fc.BENCHMARKS["bp5"] + ", lattice water"
    out = tmp_path / "table.csv"
    fc.store(rows[:1], out)
    fc.store(rows[1:], out)       # the same benchmark, dx, c_factor, t_start and commit: replaces the first
    table = pd.read_csv(out)
    assert len(table) == 1 and table.note.iloc[0] == "nominal"


def test_converged_front_reference():
    """benchmarks/peer_pysph_front.py's reference: the mean of two codes' fronts on 50 times in (0, 2.5], their
    spread, and a run's mean relative distance from it (0 for the reference itself)."""
    import importlib.util

    import numpy as np

    spec = importlib.util.spec_from_file_location("peer_front", ROOT / "benchmarks" / "peer_pysph_front.py")
    pf = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(pf)
    T = np.linspace(0.0, 3.0, 61)
    ref, spread = pf.reference_front({"ours": (T, 1.0 + 0.9 * T), "pysph": (T, 1.0 + 1.1 * T)})
    assert ref["T"].iloc[0] == pytest.approx(0.05) and ref["T"].iloc[-1] == pytest.approx(2.5) and len(ref) == 50
    np.testing.assert_allclose(ref.Z_ref, 1.0 + ref["T"], rtol=1e-12)
    assert spread == pytest.approx(float(np.mean(0.2 * ref["T"] / (1.0 + ref["T"]))))
    assert pf.error_against(ref, (T, 1.0 + T)) == pytest.approx(0.0, abs=1e-12)
    assert pf.error_against(ref, (T, 1.01 * (1.0 + T))) == pytest.approx(0.01)
