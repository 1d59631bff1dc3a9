"""Verification of the foundation cases against their references, bounds from thresholds.toml."""
import numpy as np
import pytest

from cases import hydrostatic_bowl, pressure_gradient
from reports.thresholds import check, failures


def assert_bounds(name, result, mode="quick"):
    verdicts = check(name, result.metrics, mode)
    assert verdicts, f"no bounds for {name} in mode {mode}"
    bad = failures(verdicts)
    assert not bad, "; ".join(v.line() for v in bad)


@pytest.mark.parametrize("overrides", [
    {}, {"width": 2.0, "p_left": 1e5, "p_right": 2e5, "rho": 1.2, "dx": 0.05},
    {"kernel": "cubic"}, {"h_factor": 1.3},
])
def test_pressure_gradient_any_field(overrides):
    """Interior force equals -(1/rho) dp/dx to 1e-4 for any width, pressures, density, kernel."""
    import dataclasses

    cfg = dataclasses.replace(pressure_gradient.Config.quick(), **overrides)
    r = pressure_gradient.run(cfg)
    assert_bounds(pressure_gradient.NAME, r)
    # the plain (uncorrected) sum misses the lattice first moment: it must be reported, not hidden
    assert r.metrics["rel_error_interior_plain"] > 10 * r.metrics["rel_error_interior"]


def test_pressure_gradient_profile_columns():
    r = pressure_gradient.run(pressure_gradient.Config.quick())
    df = r.series["profile.csv"]
    assert list(df.columns[:3]) == ["x", "force_sph", "force_ref"]
    assert np.all(np.diff(df.x) > 0)


def test_hydrostatic_bowl_quick():
    r = hydrostatic_bowl.run(hydrostatic_bowl.Config.quick(), progress=False)
    assert r.status == "ok", r.reason
    assert_bounds(hydrostatic_bowl.NAME, r)
    df = r.series["pressure_depth.csv"]
    assert list(df.columns[:2]) == ["depth", "p"]
    assert df.depth.min() >= 0.0


@pytest.mark.slow
def test_hydrostatic_bowl_full():
    r = hydrostatic_bowl.run(hydrostatic_bowl.Config(), progress=False)
    assert r.status == "ok", r.reason
    assert_bounds(hydrostatic_bowl.NAME, r, "full")
