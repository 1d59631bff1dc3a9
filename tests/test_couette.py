"""Couette cases (issue 3): the viscous force alone against the scikit-fem reference.

Quick configs of both cases run both viscosity forms and are checked against the quick
bounds of reports/thresholds.toml; a time step forced above the viscous limit must end
as "diverged" (exit 3 from the CLI); bad input fails before any computing.
"""
import dataclasses
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from conftest import assert_bounds

from cases import _couette, couette_fixed, couette_moving
from reports.thresholds import check, failures
from sph.config import ConfigError, apply_overrides, validate
from sph.particles import FLUID

CASES = {"couette-fixed": couette_fixed, "couette-moving": couette_moving}
ROOT = Path(__file__).resolve().parents[1]
# Forced steps beyond the measured stability limits at h/dx = 2 (Wendland): Morris is stable up
# to ~2.35 x 0.125 h^2/nu and diverges from 2.45 x; the eq. (6) form up to ~6 x, diverges from 7 x.
UNSTABLE_DT_FACTOR = {"morris": 4.0, "laplacian": 10.0}


@pytest.fixture(scope="module", params=sorted(CASES))
def quick_run(request, tmp_path_factory):
    mod = CASES[request.param]
    cfg = mod.Config.quick()
    validate(cfg)
    out = tmp_path_factory.mktemp(mod.NAME)
    return mod, cfg, mod.run(cfg, out_dir=out, progress=False), out


def test_quick_run_meets_thresholds(quick_run):
    mod, cfg, res, _ = quick_run
    assert res.status == "ok", res.reason
    names = {v.bound.metric for v in assert_bounds(mod.NAME, res)}
    assert {"l2_rel_error_morris", "l2_rel_error_laplacian", "ref_vs_series_max"} <= names


def test_profiles_csv_contract(quick_run):
    mod, cfg, res, out = quick_run
    prof = pd.read_csv(out / "profiles.csv")
    assert {"t", "y", "u_sph", "u_ref", "u_series", "u_sph_laplacian"} <= set(prof.columns)
    times = np.sort(prof.t.unique())
    assert times.size == 4 and times[-1] == pytest.approx(cfg.t_end)      # t_end and three earlier
    # y from the fixed plate, the no-slip surface half a spacing beyond the outer fluid layer
    y = np.sort(prof[prof.t == times[-1]].y.to_numpy())
    assert y[0] == pytest.approx(0.5 * cfg.spacing) and y[-1] == pytest.approx(cfg.gap - 0.5 * cfg.spacing)
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["status"] == "ok" and metrics["params"]["dx"] == pytest.approx(cfg.spacing)
    # the exact solution lies in [0, u0], and so does a stable Morris solution (positive weights)
    assert prof.u_sph.between(-1e-3 * cfg.u0, cfg.u0 * (1 + 1e-3)).all()
    assert len(mod.plot(res).axes) == 2


@pytest.mark.parametrize("moving", [False, True])
def test_step_is_viscosity_only_with_ghost_velocity(moving):
    cfg = couette_fixed.Config.quick()
    sim = _couette.make_simulation(cfg, "morris", moving)
    pa = sim.pa
    rho0, x0 = pa.rho.copy(), pa.x.copy()
    dt, limit = sim.stable_dt()
    assert limit == "viscous" and dt == pytest.approx(cfg.dt_viscous)
    sim.evaluate()
    # no-slip ghost velocity 2 v_wall - (Shepard mean of the fluid, all at u0 at t = 0), on the
    # wall particles whose kernel support reaches the fluid (the nearest layer is dx/2 inside)
    wall = pa.kind != FLUID
    y = pa.x[:, 1]
    depth = np.where(y < 0, -y, y - cfg.gap)
    seen = wall & (depth + 0.5 * cfg.spacing < 2 * cfg.h * (1 - 1e-9))
    top = y > cfg.gap
    v_wall_top = cfg.u0 if moving else 0.0
    assert seen.sum() > 0.5 * wall.sum()
    assert np.allclose(pa.vv[seen & ~top, 0], -cfg.u0, rtol=1e-12)
    assert np.allclose(pa.vv[seen & top, 0], 2 * v_wall_top - cfg.u0, rtol=1e-12, atol=1e-12 * cfg.u0)
    # at the start the fluid beyond one support from the plates is in uniform flow: no force
    fluid = pa.kind == FLUID
    core = fluid & (y > 2 * cfg.h) & (y < cfg.gap - 2 * cfg.h)
    assert core.any() and np.all(sim.acc[core] == 0.0)
    # the layer next to a plate at rest is braked; next to the plate moving at u0 nothing changes
    first_bottom = fluid & (y < cfg.spacing)
    first_top = fluid & (y > cfg.gap - cfg.spacing)
    scale = cfg.nu * cfg.u0 / cfg.spacing**2      # the braking at the first layer is O(scale)
    assert np.all(sim.acc[first_bottom, 0] < -0.01 * scale)
    if moving:  # zero up to the rounding of the ghost velocity's Shepard mean
        assert np.abs(sim.acc[first_top, 0]).max() <= 1e-12 * scale
    else:
        assert np.all(sim.acc[first_top, 0] < -0.01 * scale)
    sim.step(dt)
    # nothing but viscosity: no pressure, no density change, no force across the plates
    assert np.all(pa.p == 0.0) and np.array_equal(pa.rho, rho0)
    assert np.all(sim.acc[fluid, 1] == 0.0) and np.all(pa.v[:, 1] == 0.0)
    assert np.array_equal(pa.x[:, 1], x0[:, 1]) and np.array_equal(pa.x[wall], x0[wall])


@pytest.mark.parametrize("form", sorted(UNSTABLE_DT_FACTOR))
def test_forced_dt_above_viscous_limit_diverges(form):
    base = couette_fixed.Config.quick()
    cfg = dataclasses.replace(base, viscosity=form, compare=False,
                              dt=UNSTABLE_DT_FACTOR[form] * base.dt_viscous)
    validate(cfg)
    res = couette_fixed.run(cfg, progress=False)
    assert res.status == "diverged"
    assert "speed beyond bound" in res.reason or "non-finite" in res.reason
    assert "l2_rel_error" not in res.metrics                # no profile error reported as if it were ok
    assert failures(check(couette_fixed.NAME, res.metrics, "quick"))


def test_cli_forced_dt_exits_3(tmp_path):
    dt = UNSTABLE_DT_FACTOR["morris"] * couette_moving.Config.quick().dt_viscous
    proc = subprocess.run([sys.executable, "-m", "sph", "run", "couette-moving", "--quick", "--no-progress",
                           "--set", f"dt={dt!r}", "--set", "compare=false", "--out", str(tmp_path)],
                          cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 3, proc.stderr
    assert json.loads((tmp_path / "metrics.json").read_text())["status"] == "diverged"


@pytest.mark.parametrize("key, value", [
    ("nu", "-1e-6"),
    ("u0", "0"),
    ("gap", "2e-4"),           # 4 layers of the quick dx = 5e-5
    ("dx", "3e-5"),            # does not divide the gap
    ("viscosity", "brookshaw"),
    ("jitter", "0.9"),
])
def test_bad_input_names_the_parameter(key, value):
    with pytest.raises(ConfigError, match=f"'{key}'"):
        validate(apply_overrides(couette_fixed.Config.quick(), [f"{key}={value}"], couette_fixed.NAME))
