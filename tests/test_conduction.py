"""Heat conduction, eq. (10) (issue 4): SPH against FiPy and the series, the energy balance through
the held edge, fixed wall temperatures, observed order, bad input and divergence.
Every tolerance comes from reports/thresholds.toml."""
import dataclasses
import math

import numpy as np
import pytest
from conftest import assert_bounds

from cases import conduction_2d, conduction_bimaterial
from cases._conduction import HeldEdgeLedger, build, physics
from sph.config import ConfigError, validate
from sph.simulation import Simulation

ORDER_COLUMNS = (20, 40)   # spacings length/n of the observed-order check (the bound's source)
RANDOM_SEED = 2024


def assert_bound(name, metric, value, mode="quick"):
    """The bounds on one metric only (for a quantity measured by the test itself)."""
    assert_bounds(name, {metric: value}, mode, metric=metric)


@pytest.fixture(scope="module")
def quick_2d():
    return conduction_2d.run(conduction_2d.Config.quick(), progress=False)


@pytest.fixture(scope="module")
def quick_bimaterial():
    return conduction_bimaterial.run(conduction_bimaterial.Config.quick(), progress=False)


def _check_profiles(result, cfg):
    prof = result.series["profiles.csv"]
    assert list(prof.columns[:4]) == ["t", "x", "T_sph", "T_ref"]
    # x from the held edge: particle centres inside the plate, one row per column and time
    assert prof.x.min() > 0 and prof.x.max() < cfg.length
    times = np.unique(prof.t)
    assert times.size >= 6 and np.all(prof.groupby("t").size() == cfg.n_columns)
    assert math.isclose(times[-1], cfg.end_time)


def test_conduction_2d_quick(quick_2d):
    """Copper plate: max and L2 error against FiPy, FiPy against the series, the heat taken up,
    the energy balance and the untouched wall temperatures, all within their bounds."""
    assert quick_2d.status == "ok", quick_2d.reason
    assert_bounds(conduction_2d.NAME, quick_2d.metrics)
    _check_profiles(quick_2d, conduction_2d.Config.quick())
    assert quick_2d.metrics["heat_in_J_per_m2"] > 0  # heat flowed in through the held edge


def test_conduction_bimaterial_quick(quick_bimaterial):
    assert quick_bimaterial.status == "ok", quick_bimaterial.reason
    assert_bounds(conduction_bimaterial.NAME, quick_bimaterial.metrics)
    cfg = conduction_bimaterial.Config.quick()
    _check_profiles(quick_bimaterial, cfg)
    prof = quick_bimaterial.series["profiles.csv"]
    assert set(prof.material) == {1, 2}
    assert np.all((prof.x >= cfg.x_interface) == (prof.material == 2))


def test_observed_order_single_material():
    """Error falls at second order with the spacing (renormalised eq. 10, images, dt ~ h^2)."""
    base = conduction_2d.Config()
    errors = []
    for n in ORDER_COLUMNS:
        r = conduction_2d.run(dataclasses.replace(base, dx=base.length / n), progress=False)
        assert r.status == "ok", r.reason
        errors.append(r.metrics["max_abs_error_K"])
    order = math.log(errors[0] / errors[1]) / math.log(ORDER_COLUMNS[1] / ORDER_COLUMNS[0])
    assert_bound("conduction-2d/convergence", "observed_order", order)


@pytest.mark.parametrize("held_wall", ["image", "fixed"])
@pytest.mark.parametrize("insulated_end", ["mirror", "free"])
def test_insulated_edges_pass_no_heat(held_wall, insulated_end):
    """For any temperature field, the plate's total heating sum_i m_i dH_i equals the heat flow
    through the held edge alone (conducting pairs cancel; the insulated end and the periodic top
    and bottom pass nothing)."""
    cfg = dataclasses.replace(conduction_2d.Config.quick(), held_wall=held_wall, insulated_end=insulated_end)
    scene = build(cfg)
    pa = scene.particles
    rng = np.random.default_rng(RANDOM_SEED)
    nf = scene.n_fluid
    pa.T[:nf] = rng.uniform(cfg.T_init, cfg.T_left, nf)
    ph = physics(cfg)
    ledger = HeldEdgeLedger(cfg, scene, ph)
    sim = Simulation(pa, ph, scene.lo, scene.hi, periodic=(False, True), wall_temperature=scene.images)
    sim.evaluate()
    total = float(np.dot(pa.m[:nf], sim.dH[:nf]))
    through_held = ledger.flow(pa)
    assert through_held != 0.0
    # relative to the heating rates themselves: what is left is rounding
    balance = abs(total - through_held) / float(np.sum(np.abs(pa.m[:nf] * sim.dH[:nf])))
    assert_bound(conduction_2d.NAME, "energy_balance_rel_error", balance)


@pytest.mark.parametrize("case, overrides, needle", [
    (conduction_2d, {"dx": 0.003}, "'dx'"),                       # does not divide the length
    (conduction_2d, {"dx": 0.02}, "'dx'"),                        # too few columns
    (conduction_2d, {"k": 0.0}, "'k' must be > 0"),
    (conduction_2d, {"held_wall": "ghost"}, "'held_wall' must be one of"),
    (conduction_bimaterial, {"interface": 0.2}, "'interface'"),    # outside the plate
    (conduction_bimaterial, {"interface": 0.0301}, "'interface'"), # not on a particle boundary
    (conduction_bimaterial, {"rho2": -1.0}, "'rho2' must be > 0"),
])
def test_bad_input_names_the_parameter(case, overrides, needle):
    cfg = dataclasses.replace(case.Config(), **overrides)
    with pytest.raises(ConfigError, match=needle):
        validate(cfg)


#: The aluminium plate of issue 13 (once refused because the fixed FiPy discretisation was not
#: accurate at t = 0.3 s = 0.012 length^2/alpha): a material, length and time range the case
#: was not tuned to.
ALUMINIUM_PLATE = {"length": 0.05, "k": 237.0, "rho": 2700.0, "cp": 897.0, "T_left": 350.0, "T_init": 290.0,
                   "t_end": 6.0}


def test_aluminium_plate_runs_against_an_adapted_reference():
    """A reference's own limitation never refuses a valid run: the FiPy reference refines until
    accurate at every output time (its own estimate bounded), the invariants hold, and the SPH
    error, against FiPy and against the series, is within the default-spacing target of issue 4
    already at the quick spacing length/50.  (It does not meet the copper plate's quick bounds,
    measured at 0.05 length^2/alpha and later: at t = 0.3 s = 0.012 length^2/alpha the profile is
    steeper; measured 0.065 K, heat in 0.21 %.)"""

    cfg = dataclasses.replace(conduction_2d.Config(), dx=ALUMINIUM_PLATE["length"] / 50, **ALUMINIUM_PLATE)
    validate(cfg)
    r = conduction_2d.run(cfg, progress=False)
    assert r.status == "ok", r.reason
    assert r.metrics["t_first_output_s"] == pytest.approx(0.3)
    assert_bound(conduction_2d.NAME, "ref_error_estimate_K", r.metrics["ref_error_estimate_K"])
    assert_bound(conduction_2d.NAME, "ref_vs_series_max_K", r.metrics["ref_vs_series_max_K"])
    assert_bounds(conduction_2d.NAME, r.metrics, kind="invariant")
    assert_bound(conduction_2d.NAME, "max_abs_error_K", r.metrics["max_abs_error_K"], mode="full")
    assert_bound(conduction_2d.NAME, "max_abs_error_K", r.metrics["max_abs_error_series_K"], mode="full")


def test_unstable_time_step_is_reported_as_diverged():
    """A fixed dt five times the diffusive limit blows up; the run stops with step, time and reason."""
    cfg = conduction_2d.Config.quick()
    alpha = cfg.k / (cfg.rho * cfg.cp)
    r = conduction_2d.run(dataclasses.replace(cfg, dt=5 * 0.1 * cfg.h**2 / alpha), progress=False)
    assert r.status == "diverged"
    assert "step" in r.reason and "maximum principle" in r.reason
    assert r.metrics["wall_T_max_change_K"] == 0.0


@pytest.mark.slow
@pytest.mark.parametrize("case", [conduction_2d, conduction_bimaterial])
def test_conduction_full(case):
    r = case.run(case.Config(), progress=False)
    assert r.status == "ok", r.reason
    assert_bounds(case.NAME, r.metrics, "full")
