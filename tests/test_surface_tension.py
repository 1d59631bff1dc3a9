"""Colour-field surface tension (paper eqs. 7-8) and the square drop that becomes a circle.

Bounds come from reports/thresholds.toml (case surface-tension-square, mode quick); the
structural checks below are exact properties of the discretisation (flat surface, sign).
"""
import dataclasses
import math

import numpy as np
import pytest
from conftest import assert_bounds

from cases import surface_tension_square as case
from sph.config import ConfigError, apply_overrides, validate
from sph.particles import FLUID, Particles, lattice
from sph.simulation import Physics, Simulation
from sph.terms.surface_tension import make_surface_tension_hook

ROUNDING = 1e-9  # "zero" for a force summed from O(100) terms of one sign pattern, relative to its scale


@pytest.fixture(scope="module")
def quick():
    return case.run(case.Config.quick(), progress=False)


def test_quick_square_becomes_circle(quick):
    """Quick spacing: round, Laplace's law, relaxed, stable for >= 10 capillary times (thresholds.toml)."""
    assert quick.status == "ok", quick.reason
    assert_bounds(case.NAME, quick)
    df = quick.series["shape.csv"]
    assert list(df.columns[:5]) == ["t", "radius_mean", "radius_std", "p_inside", "kinetic_energy"]
    # the square's corners sit at sqrt(2) x the mid-edge radius: the shape must actually change
    assert quick.metrics["radius_std_rel_initial"] > 5 * quick.metrics["radius_std_rel"]


def test_laplace_pressure_sign(quick):
    """Pressure inside is positive and above the outer row's (the drop starts at p = 0 everywhere);
    its magnitude is bounded through rel_error_laplace."""
    m = quick.metrics
    assert m["laplace_dp"] > 0 and m["laplace_dp_theory"] > 0
    x, p = quick.extra["x"], quick.extra["p"]
    r = np.linalg.norm(x - x.mean(axis=0), axis=1)
    outer = r > m["radius_area"] - quick.params["dx"]
    assert p[outer].mean() < m["laplace_dp"]
    assert quick.series["shape.csv"].p_inside.iloc[0] == 0.0


@pytest.mark.parametrize("scale", [
    # other side, sigma and nu at the quick run's Ohnesorge number and R/dx, t_end = same number of t_c
    # (107 s: slow suite, CI over 20 min on the 2-core AMD machine of 2026-12-18; the ten-times-sigma variant stays in CI)
    pytest.param(dict(side=1e-2, sigma=0.2184, nu=1e-4 * math.sqrt(30.0), dx=5e-4,
                      t_end=0.016 * math.sqrt(1000.0 / 3.0)), marks=pytest.mark.slow),
    # ten times the surface tension: Oh = 0.16
    dict(sigma=0.728, t_end=0.005),
])
def test_any_side_and_sigma(scale):
    r = case.run(dataclasses.replace(case.Config.quick(), **scale), progress=False)
    assert r.status == "ok", r.reason
    assert_bounds(case.NAME, r)


def _square(n_side=16, h_factor=2.0):
    side = 1e-3
    dx = side / n_side
    x = lattice((-side / 2, -side / 2), (side / 2, side / 2), dx)
    return Particles(x=x, v=np.zeros_like(x), m=1000.0 * dx * dx, rho=1000.0, kind=FLUID), dx, h_factor * dx


def _evaluate(pa, h, curvature, sigma=0.07):
    hook = make_surface_tension_hook(pa.n, 2, "wendland", curvature, sigma, h)
    sim = Simulation(pa, Physics(h=h, pressure=False), (-2e-3, -2e-3), (2e-3, 2e-3), force_hooks=[hook])
    sim.evaluate()
    return sim.acc.copy(), hook


def test_flat_surface_gets_no_csf_force_but_eq8_pushes_it():
    """On the flat part of a square (two supports from the other edges, so that every neighbour's
    normal is the edge normal) kappa = -div(n/|n|) is
    zero, so the CSF force vanishes; the paper's eq. (8) pushes the same particles inward with
    sigma |lap c| (its d2c/ds2 part), which is what biases its Laplace pressure."""
    pa, dx, h = _square(n_side=32)
    half = 0.5 * 1e-3
    flat = (np.abs(pa.x[:, 1]) < half - 4 * h) & (pa.x[:, 0] < -half + 2 * h)
    scale = 0.07 / (1000.0 * h * h)
    acc_div, hook = _evaluate(pa, h, "divergence")
    assert hook.surface[flat].any()
    assert np.abs(acc_div[flat]).max() < ROUNDING * scale
    acc_lap, _ = _evaluate(pa, h, "laplacian")
    outer = flat & (pa.x[:, 0] < -half + dx)
    assert np.all(acc_lap[outer, 0] > 0)  # inward = +x on the left edge


@pytest.mark.parametrize("curvature", ["divergence", "laplacian"])
def test_corners_pulled_inward(curvature):
    """Surface tension points into the liquid at the corners (sign of n = grad c and of kappa)."""
    pa, dx, h = _square()
    acc, _ = _evaluate(pa, h, curvature)
    corner = np.all(np.abs(pa.x) > 0.5e-3 - dx, axis=1)
    assert corner.sum() == 4
    assert np.all(np.einsum("ij,ij->i", acc[corner], pa.x[corner]) < 0)


def test_interior_gets_no_force():
    """Particles beyond the kernel support from the surface have |n| below the threshold: no force."""
    pa, dx, h = _square()
    interior = np.all(np.abs(pa.x) < 0.5e-3 - 2 * h, axis=1)
    for curvature in ("divergence", "laplacian"):
        acc, hook = _evaluate(pa, h, curvature)
        assert not hook.surface[interior].any()
        assert np.all(acc[interior] == 0.0)


@pytest.mark.parametrize("overrides, name", [
    (["dx=2e-4"], "dx"),
    (["sigma=-1"], "sigma"),
    (["curvature=mean"], "curvature"),
    (["nu=0"], "nu"),
    (["output_every=1"], "output_every"),
    (["n_threshold=2"], "n_threshold"),
    (["c_factor=1"], "c_factor"),
])
def test_bad_input(overrides, name):
    with pytest.raises(ConfigError, match=name):
        validate(apply_overrides(case.Config(), overrides, case.NAME))


def test_unknown_parameter():
    with pytest.raises(ConfigError, match="gravity"):
        apply_overrides(case.Config(), ["gravity=9.81"], case.NAME)


def test_too_large_time_step_reports_divergence():
    """A fixed dt beyond the acoustic limit (c0 dt / h ~ 1.4 at the quick spacing) blows up; the run
    says so with the step, time and reason instead of raising."""
    r = case.run(dataclasses.replace(case.Config.quick(), dt=4e-5), progress=False)
    assert r.status == "diverged"
    assert "diverged at step" in r.reason
    assert r.n_steps < 100
