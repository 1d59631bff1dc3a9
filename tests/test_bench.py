"""`sph bench --json` reports the contract's fields (speed itself is measured, never asserted here)."""
import json
import subprocess
import sys

import pytest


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
                 height_rel_error_mm=0.01) for n, w, e in ((25, 1.0, 0.06), (50, 4.0, 0.10))]
    rows += [dict(code="pysph", variant="d", n_across=n, wall_s=w, front_rel_error_ko=e, front_rel_error_mm=e,
                  height_rel_error_mm=0.02) for n, w, e in ((25, 3.0, 0.08), (50, 20.0, 0.09))]
    df = pd.DataFrame(rows, columns=peer_section.COLUMNS)
    r = {x["n_across"]: x for x in peer_section.ratios(df)}
    assert r[25]["speed-up at equal spacing"] == pytest.approx(3.0)
    assert r[50]["speed-up at equal spacing"] == pytest.approx(5.0)
    assert r[50]["MM height err diff [pt]"] == pytest.approx(-1.0)
    # PySPH's 0.08 at 25 across lies halfway from 0.06 to 0.10 on ours: wall exp(mean(log 1, log 4)) = 2
    assert r[25]["speed-up at PySPH's KO front error"] == pytest.approx(3.0 / 2.0)
    assert math.isnan(peer_section._wall_at_error(df[df.code == "ours"], "front_rel_error_ko", 0.2))
    df.to_csv(tmp_path / f"{peer_section.STEM}.csv", index=False)
    out = tmp_path / "report"
    html = peer_section.render(out, out / "figures", root=tmp_path)
    assert '<img src="figures/peer_front_sweep.png"' in html and (out / "figures" / "peer_front_sweep.png").exists()
    assert "no stored PySPH comparison" in peer_section.render(out, out / "figures", root=tmp_path / "none")
