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
