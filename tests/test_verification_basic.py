"""Verification of the foundation cases against their references, bounds from thresholds.toml."""
import numpy as np
import pytest
from conftest import assert_bounds

from cases import hydrostatic_bowl, pressure_gradient


@pytest.mark.parametrize("overrides", [
    {}, {"width": 2.0, "p_left": 1e5, "p_right": 2e5, "rho": 1.2, "dx": 0.05},
    {"kernel": "cubic"}, {"h_factor": 1.3},
])
def test_pressure_gradient_any_field(overrides):
    """The corrected interior force equals -(1/rho) dp/dx at every interior particle for any width,
    pressures, density, kernel (an invariant of the Bonet-Lok correction).  The accuracy bounds
    (edges, the plain eq. 4) hold for the case's own quick field: the edge error scales with the
    gauge pressure and 1/h, the plain error with h/dx (2.6 % at 1.3), so they are not claimed for
    every field."""
    import dataclasses

    cfg = dataclasses.replace(pressure_gradient.Config.quick(), **overrides)
    r = pressure_gradient.run(cfg)
    assert_bounds(pressure_gradient.NAME, r, kind="invariant")
    if not overrides:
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


def test_hydrostatic_reference_is_the_tait_column():
    """The bowl's reference solves dp/d(depth) = rho(p) g with the Tait law exactly (checked by a
    tight numerical integration), and tends to rho0 g depth as c0 grows."""
    from scipy.integrate import solve_ivp

    from reference.analytic import hydrostatic_pressure
    from sph.terms.eos import density_from_pressure

    rho0, g, c0, depth = 1000.0, 9.81, 48.5, np.linspace(0.0, 1.0, 11)
    sol = solve_ivp(lambda d, p: density_from_pressure(p, rho0, c0, 7.0) * g, (0.0, 1.0), [0.0],
                    t_eval=depth, rtol=1e-12, atol=1e-9)
    exact = hydrostatic_pressure(depth, rho0, g, c0, 7.0)
    assert np.allclose(exact, sol.y[0], rtol=1e-9, atol=1e-6)
    assert exact[-1] > rho0 * g * 1.0 * (1 + 0.4 * g / c0**2)   # the compressed column is heavier
    assert np.allclose(hydrostatic_pressure(depth, rho0, g, 1e6), rho0 * g * depth, rtol=1e-9)


@pytest.mark.slow
def test_hydrostatic_bowl_full():
    r = hydrostatic_bowl.run(hydrostatic_bowl.Config(), progress=False)
    assert r.status == "ok", r.reason
    assert_bounds(hydrostatic_bowl.NAME, r, "full")


@pytest.mark.parametrize("overrides, name", [({"depth": 0.45}, "depth"), ({"width": 0.99}, "width")])
def test_hydrostatic_bowl_refuses_a_depth_it_cannot_fill(overrides, name):
    """A depth or width that is not a whole number of spacings is refused with the nearest valid
    values, never silently changed (0.45 m at dx = 0.02 once became 0.44 m)."""
    import dataclasses

    from sph.config import ConfigError, validate

    with pytest.raises(ConfigError, match=f"'{name}'.*use {name}="):
        validate(dataclasses.replace(hydrostatic_bowl.Config(), **overrides))


def test_hydrostatic_bowl_untuned_depth_and_gravity_quick():
    """A depth and g the case was not tuned to (0.48 m, 9.72 m/s^2) meet the quick bounds."""
    import dataclasses

    cfg = dataclasses.replace(hydrostatic_bowl.Config.quick(), depth=0.48, g=9.72)
    r = hydrostatic_bowl.run(cfg, progress=False)
    assert r.status == "ok", r.reason
    assert_bounds(hydrostatic_bowl.NAME, r)


@pytest.mark.slow
def test_hydrostatic_bowl_settles_from_rest_full():
    """The paper's set-up: uniform density at rest, settling for 3 s."""
    import dataclasses

    r = hydrostatic_bowl.run(dataclasses.replace(hydrostatic_bowl.Config(), start="rest"), progress=False)
    assert r.status == "ok", r.reason
    assert_bounds("hydrostatic-bowl[start=rest]", r, "full")
