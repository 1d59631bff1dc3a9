"""tsunami-bowl (issue 6, paper Fig. 11): a piston-made wave against a sea wall over two seabeds.

Since issue 14 the scene is a configuration of the wave flume (cases/_flume.py): bed rows along the
outline, colour-function gauges, and the gauge-1 wave height bounded against long-wave piston theory.

Bounds come from reports/thresholds.toml: the default case (flat seabed) under ``tsunami-bowl``,
the sloping seabed under ``tsunami-bowl[topography=slope]``, the piston-speed sweep under
``tsunami-bowl[piston_speed sweep]``.  CI runs the quick spacing (dx = 0.025 m, about 90 s);
the default spacing (dx = 0.02 m) is marked slow.
"""
import dataclasses
import math

import numpy as np
import pytest

from cases import tsunami_bowl as tb
from conftest import assert_bounds
from sph.config import ConfigError, validate
from sph.particles import FLUID, WALL, Particles, lattice
from sph.simulation import MovingWall, Physics, Simulation

SLOPE = f"{tb.NAME}[topography=slope]"
SWEEP_CASE = f"{tb.NAME}[piston_speed sweep]"
# piston speeds of the overtopping sweep (the default, 0.7 m/s, among them)
SWEEP_SPEEDS = (0.5, 0.6, 0.7, 0.8)


@pytest.fixture(scope="module")
def quick_runs():
    cfg = tb.Config.quick()
    return {topo: tb.run(dataclasses.replace(cfg, topography=topo), progress=False)
            for topo in ("flat", "slope")}


# ---------------------------------------------------------------------------- input and building blocks
@pytest.mark.parametrize("overrides, name", [
    ({"topography": "bowl"}, "topography"),
    ({"dx": 0.1}, "dx"),
    ({"piston_stroke": 0.9}, "piston_stroke"),
    ({"piston_stroke": 0.05}, "piston_stroke"),
    ({"barrier_width": 0.05}, "barrier_width"),
    ({"slope_start": 2.99, "topography": "slope"}, "slope_start"),
    ({"depth": -1.0}, "depth"),
])
def test_bad_input_names_the_parameter(overrides, name):
    cfg = dataclasses.replace(tb.Config(), **overrides)
    with pytest.raises(ConfigError, match=f"'{name}'"):
        validate(cfg)


def test_defaults_validate():
    validate(tb.Config())
    validate(tb.Config.quick())


def test_piston_profile_integrates_to_the_stroke():
    """u(t) integrates to piston_stroke and a(t) is its derivative (the wall's prescribed motion)."""
    speed, stroke, ramp = 1.0, 0.6, 0.1
    t_stop = stroke / speed + ramp
    t = np.linspace(0.0, t_stop + 0.1, 200001)
    u = np.array([tb.piston_velocity(s, speed, stroke, ramp) for s in t])
    a = np.array([tb.piston_acceleration(s, speed, stroke, ramp) for s in t])
    travel = np.sum(0.5 * (u[1:] + u[:-1]) * np.diff(t))
    assert abs(travel - stroke) < 1e-8
    assert np.max(np.abs(np.gradient(u, t) - a)) < 1e-3 * speed / ramp
    assert u.max() == pytest.approx(speed) and u[0] == 0.0 and u[-1] == 0.0


def test_moving_wall_pressure_uses_wall_acceleration():
    """Adami's extrapolation p_w = sum p_f W + (g - a_w) . sum rho_f x_wf W / sum W, with a_w from
    MovingWall: a fluid block pushed by a wall accelerating at a carries p = rho0 a (L - x), and
    the wall particles must continue that line exactly, p_w = rho0 a (L - x_w)."""
    dx, length, acc, rho0 = 0.02, 0.4, 3.0, 1000.0
    fluid = lattice((0.0, 0.0), (length, 0.4), dx)
    wall = lattice((-4 * dx, 0.0), (0.0, 0.4), dx)
    p_f = rho0 * acc * (length - fluid[:, 0])
    fl = Particles(x=fluid, v=np.zeros_like(fluid), m=rho0 * dx**2, rho=rho0, kind=FLUID, p=p_f)
    wa = Particles(x=wall, v=np.zeros_like(wall), m=rho0 * dx**2, rho=rho0, kind=WALL)
    pa = Particles.concat(fl, wa)
    mask = pa.kind == WALL
    ph = Physics(h=2 * dx, rho0=rho0, c0=20.0, density="fixed")
    sim = Simulation(pa, ph, (-0.2, -0.2), (0.6, 0.6),
                     moving_walls=[MovingWall(mask, lambda t: np.array([0.5, 0.0]),
                                              lambda t: np.array([acc, 0.0]))])
    sim.evaluate()
    np.testing.assert_allclose(pa.v[mask], [[0.5, 0.0]] * int(mask.sum()))
    seen = mask & (pa.x[:, 0] > -3.0 * dx)  # the outer layer lies beyond the support (2h) of all fluid
    assert seen.sum() == 3 * 20
    np.testing.assert_allclose(pa.p[seen], rho0 * acc * (length - pa.x[seen, 0]), rtol=1e-12)


@pytest.mark.parametrize("topography", ["flat", "slope"])
def test_scene_starts_clear_of_the_walls(topography):
    """Fluid and wall particles start at least one spacing apart, so the wall repulsion (range
    0.75 dx) is exactly zero at rest and no fluid centre starts inside a wall cell; the still
    water fills the basin to the snapped depth and the freeboard is barrier_height exactly."""
    from scipy.spatial import cKDTree

    cfg = dataclasses.replace(tb.Config.quick(), topography=topography)
    pa, piston = tb.build(cfg)
    fl = pa.kind == FLUID
    d, _ = cKDTree(pa.x[~fl]).query(pa.x[fl])
    assert d.min() >= cfg.dx * (1 - 1e-9)
    assert d.min() > cfg.repulsion_range * cfg.dx
    assert tb.penetration(pa.x[fl], pa.x[~fl], cfg.dx) == 0.0
    assert piston.sum() > 0 and np.all(pa.x[piston, 0] < 0.0)
    ge = tb.Geometry.of(cfg)
    assert pa.x[fl, 1].max() + 0.5 * cfg.dx == pytest.approx(ge.level)
    assert ge.crest - ge.level == pytest.approx(cfg.barrier_height)


def test_wall_repulsion_pair_term():
    """Monaghan (1994) repulsion: zero at and beyond r0, repulsive (positive coefficient of x_ij) inside."""
    from sph.terms.wall_repulsion import lennard_jones_coef

    r0, d = 0.015, 19.6
    assert lennard_jones_coef(r0**2, r0, d) == 0.0
    assert lennard_jones_coef((1.5 * r0) ** 2, r0, d) == 0.0
    inside = [lennard_jones_coef((f * r0) ** 2, r0, d) for f in (0.9, 0.7, 0.5)]
    assert all(c > 0.0 for c in inside) and inside == sorted(inside)


# ---------------------------------------------------------------------------- the scene (quick spacing)
def test_flat_holds_slope_overtops(quick_runs):
    """The paper's finding with the same piston and barrier: flat seabed 0, sloping seabed > 0."""
    flat, slope = quick_runs["flat"], quick_runs["slope"]
    assert flat.status == "ok", flat.reason
    assert slope.status == "ok", slope.reason
    assert_bounds(tb.NAME, flat.metrics)
    assert_bounds(SLOPE, slope.metrics)
    assert flat.metrics["overtopped_volume"] == 0.0
    assert slope.metrics["overtopped_volume"] > 0.0
    assert slope.metrics["max_runup"] > flat.metrics["max_runup"]


def test_wave_height_against_piston_theory(quick_runs):
    """Gauge 1 (x = 0.75 m, flat seabed on both topographies) against eta = U h / sqrt(g h)."""
    from reference.solitary import long_wave_piston_height

    for r in quick_runs.values():
        theory = long_wave_piston_height(r.params["piston_speed"], r.params["depth"], r.params["g"])
        assert r.metrics["wave_height_theory"] == pytest.approx(theory)
        assert_bounds(f"{tb.NAME}[piston theory]", {"wave_height_rel_error_theory":
                                                     r.metrics["wave_height_rel_error_theory"]})


def test_piston_plateau_against_theory():
    """A piston that holds its speed long enough for a plateau (0.5 m/s for 1 s in 0.3 m of water, flat
    seabed, quick spacing, to the stop's arrival at gauge 1): the level behind the front there against
    long-wave piston theory, eta = U h / sqrt(g h), and the bore relations; the first crest stands above
    both (bounds: thresholds.toml, tsunami-bowl[piston plateau])."""
    cfg = dataclasses.replace(tb.Config.quick(), depth=0.3, piston_speed=0.5, t_end=2.0)
    r = tb.run(cfg, progress=False)
    assert r.status == "ok", r.reason
    m = r.metrics
    assert m["wave_height_gauge_1"] > m["plateau_theory_bore"] > m["wave_height_theory"]
    assert_bounds(f"{tb.NAME}[piston plateau]", m)


def test_polyline_bed_against_lattice_staircase():
    """The sloping seabed as rows along the outline and as a lattice staircase (bed_particles=lattice, the
    default): with the lattice's water both start a spacing clear of the fluid.  water_layout=auto lays
    bed-fitted columns over the polyline bed: they hold the site's water up to the barrier (the lattice over
    the same outline leaves dz/2 x the slope's length out) and start (dx + min(dx, h_c) cos(beta)) / 2 clear of
    the bed rows, as the NTHMP flumes' (test_flume.test_bed_rows_follow_a_slope)."""
    from scipy.spatial import cKDTree

    base = dataclasses.replace(tb.Config.quick(), topography="slope")
    ge = tb.Geometry.of(base)
    # the site's still water: the basin to the barrier's face, less the slope's triangle under the level
    site = ge.level * ge.x_face - 0.5 * ge.shelf * (ge.x_face - ge.x_slope)
    vols = {}
    for bed, layout in (("polyline", "lattice"), ("lattice", "auto"), ("polyline", "auto")):
        cfg = dataclasses.replace(base, bed_particles=bed, water_layout=layout)
        pa, _ = tb.build(cfg)
        f = pa.kind == FLUID
        d, _ = cKDTree(pa.x[~f]).query(pa.x[f])
        h_c = pa.m[f] / pa.rho[f] / cfg.dx
        vols[bed, layout] = float(np.sum(pa.m[f] / pa.rho[f]))
        if cfg.still_water_layout() == "lattice":
            assert d.min() >= cfg.dx * (1 - 1e-9), (bed, layout)
        else:
            cos = 1.0 / math.hypot(1.0, ge.shelf / (ge.x_face - ge.x_slope))
            assert np.all(d >= 0.5 * (cfg.dx + np.minimum(cfg.dx, h_c) * cos) * (1 - 1e-9))
    lat, fitted = vols["polyline", "lattice"], vols["polyline", "auto"]
    slope = math.hypot(ge.x_face - ge.x_slope, ge.shelf)
    assert site - fitted < 0.1 * (site - lat)
    assert site - lat == pytest.approx(0.5 * base.dx * slope, rel=0.3)


def test_mass_walls_and_piston(quick_runs):
    """Mass exact, no fluid in a wall at any output, the piston travels its stroke."""
    for r in quick_runs.values():
        m = r.metrics
        assert m["mass_drift"] == 0.0
        assert m["max_penetration"] == 0.0
        assert m["piston_travel"] == pytest.approx(r.params["piston_stroke"], rel=1e-6)
        assert r.series["history.csv"].penetration.max() == 0.0


def test_gauges_csv(quick_runs):
    for r in quick_runs.values():
        df = r.series["gauges.csv"]
        assert df.columns[0] == "t" and df.columns[-1] == "overtopped_volume"
        eta = [c for c in df.columns if c.startswith("eta_gauge_")]
        assert len(eta) >= 3
        assert np.all(np.diff(df.t) > 0)
        # still water at t = 0: the colour-function gauge reads the still-water level (issue 14)
        err = float(np.max(np.abs(df.loc[0, eta].to_numpy(dtype=float)))) / r.params["dx"]
        assert_bounds("solitary-beach/gauge", {"surface_error_over_dx": err}, "both")
        # the overtopped volume counts fluid that has ever passed the barrier face: it never decreases
        assert np.all(np.diff(df.overtopped_volume) >= 0.0)
        for k in range(1, len(eta) + 1):
            assert math.isfinite(r.metrics[f"wave_height_gauge_{k}"])


def sweep_metrics(vols, dx):
    """The sweep's verdict as metrics: the smallest step between neighbouring speeds, in particles
    (the volume is counted in units of dx^2), and the gain from the slowest to the fastest."""
    steps = np.diff(vols) / dx**2
    return {"min_volume_step_particles": float(np.round(steps.min(), 6)),
            "volume_gain": float(vols[-1] - vols[0])}


@pytest.mark.slow  # three more tsunami runs: 231 s of the CI's 1346 on the 2-core AMD machine of 2026-12-18
def test_overtopping_never_decreases_with_piston_speed(quick_runs):
    """Slope, quick spacing: overtopped_volume over four piston speeds does not decrease (bound:
    thresholds.toml, tsunami-bowl[piston_speed sweep]) and grows from the slowest to the fastest."""
    base = tb.Config.quick()
    vols = []
    for u in SWEEP_SPEEDS:
        if u == base.piston_speed:
            r = quick_runs["slope"]
        else:
            r = tb.run(dataclasses.replace(base, topography="slope", piston_speed=u), progress=False)
        assert r.status == "ok", r.reason
        vols.append(r.metrics["overtopped_volume"])
    print("overtopped volume by piston speed [m^2]:", dict(zip(SWEEP_SPEEDS, vols)))
    assert_bounds(SWEEP_CASE, sweep_metrics(vols, base.dx))


@pytest.mark.slow
def test_slope_overtops_with_the_polyline_bed():
    """The polyline bed with the lattice's water (issue 14's first pairing, whose bound this key holds)."""
    cfg = dataclasses.replace(tb.Config.quick(), topography="slope", bed_particles="polyline",
                              water_layout="lattice")
    r = tb.run(cfg, progress=False)
    assert r.status == "ok", r.reason
    assert_bounds(f"{tb.NAME}[bed_particles=polyline]", r.metrics)


def test_polyline_bed_overtops_as_the_staircase(quick_runs):
    """The sloping seabed in rows along the outline, its water in bed-fitted columns (water_layout=auto):
    the same bed as the staircase holds, so the same overtopping within thresholds.toml's bound (measured
    0.0060 against 0.0063 m^2 at the quick dx; the lattice's water over the polyline, 0.0019)."""
    cfg = dataclasses.replace(tb.Config.quick(), topography="slope", bed_particles="polyline")
    assert cfg.still_water_layout() == "bed-fitted"
    r = tb.run(cfg, progress=False)
    assert r.status == "ok", r.reason
    stair = quick_runs["slope"].metrics["overtopped_volume"]
    assert stair > 0.0
    rel = abs(r.metrics["overtopped_volume"] - stair) / stair
    assert_bounds(f"{tb.NAME}[bed_particles=polyline,water_layout=bed-fitted]", {"overtopped_rel_to_staircase": rel},
                  metric="overtopped_rel_to_staircase")


@pytest.mark.slow
def test_flat_seabed_holds_with_the_polyline_bed():
    cfg = dataclasses.replace(tb.Config.quick(), topography="flat", bed_particles="polyline")
    r = tb.run(cfg, progress=False)
    assert r.status == "ok", r.reason
    assert r.metrics["overtopped_volume"] == 0.0
    assert_bounds(f"{tb.NAME}[bed_particles=polyline,water_layout=bed-fitted]", r.metrics, metric="max_runup")


# ---------------------------------------------------------------------------- default spacing (slow)
@pytest.mark.slow
@pytest.mark.parametrize("topography", ["flat", "slope"])
def test_full_defaults(topography):
    r = tb.run(dataclasses.replace(tb.Config(), topography=topography), progress=False)
    assert r.status == "ok", r.reason
    assert_bounds(tb.NAME if topography == "flat" else SLOPE, r.metrics, "full")


@pytest.mark.slow
@pytest.mark.parametrize("topography", ["flat", "slope"])
def test_full_defaults_free_slip(topography):
    """The paper's finding with free-slip walls at the default spacing (bounds: thresholds.toml,
    tsunami-bowl[wall_slip=free-slip] and [topography=slope,wall_slip=free-slip])."""
    r = tb.run(dataclasses.replace(tb.Config(), topography=topography, wall_slip="free-slip"), progress=False)
    assert r.status == "ok", r.reason
    name = "wall_slip=free-slip" if topography == "flat" else "topography=slope,wall_slip=free-slip"
    assert_bounds(f"{tb.NAME}[{name}]", r.metrics, "full")


@pytest.mark.slow
def test_overtopping_sweep_full():
    cfg = tb.Config()
    vols = [tb.run(dataclasses.replace(cfg, topography="slope", piston_speed=u),
                   progress=False).metrics["overtopped_volume"] for u in SWEEP_SPEEDS]
    assert_bounds(SWEEP_CASE, sweep_metrics(vols, cfg.dx), "full")
