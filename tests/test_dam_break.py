"""Dam breaks (issue 6): the 2D case against Koshizuka & Oka and Martin & Moyce, walls that
never leak, bad input, the 3D case and the pictures.  Bounds come from reports/thresholds.toml."""
import dataclasses
import math

import numpy as np
import pytest
from conftest import assert_bounds

from cases import dam_break_2d, dam_break_3d
from cases._dam_break import largest_cluster, measure
from reports.thresholds import load
from sph.config import ConfigError, apply_overrides, validate


@pytest.fixture(scope="module")
def quick_2d(tmp_path_factory):
    """One quick 2D dam break to T = 3 (20 particles across a), with VTK frames."""
    out = tmp_path_factory.mktemp("dam_break_2d")
    res = dam_break_2d.run(dam_break_2d.Config.quick(), out_dir=out, vtk=True, progress=False)
    return res, out


def test_pec_integrator_meets_the_same_bounds_and_agrees_with_kdk(quick_2d):
    """The one-pass PEC step (integrator=pec) is an option for speed: on the quick dam break it
    must meet the case's own bounds and end within a fraction of its error of the default step."""
    res_kdk, _ = quick_2d
    cfg = dataclasses.replace(dam_break_2d.Config.quick(), integrator="pec")
    res = dam_break_2d.run(cfg, progress=False)
    assert res.status == "ok", res.reason
    assert_bounds(dam_break_2d.NAME, res)
    bound = [b for b in load()
             if b.case == "dam-break-2d[integrator=pec]" and b.metric == "front_rel_error_ko_vs_kdk"][0]
    diff = abs(res.metrics["front_rel_error_ko"] - res_kdk.metrics["front_rel_error_ko"])
    assert diff <= bound.max, (res.metrics["front_rel_error_ko"], res_kdk.metrics["front_rel_error_ko"])


@pytest.mark.parametrize("integrator, cfl, expect", [("kdk", 1.0, "ok"), ("pec", 0.5, "ok"), ("pec", 1.0, "diverged")])
def test_where_each_time_step_fails(integrator, cfl, expect):
    """The price of PEC's single pass: its stable step is about half of KDK's (n_across = 15:
    PEC diverges from cfl 0.75, KDK still runs at 1.0 with the same front to 1e-4; at n_across 20
    PEC from 0.6, KDK runs at 1.5: benchmarks/stable_step.py).  Why: PEC's predictor uses the
    previous step's rates, which amplifies an undamped sound wave at any dt (sph/integrate.py)."""
    cfg = dataclasses.replace(dam_break_2d.Config(), n_across=15, cfl=cfl, integrator=integrator)
    res = dam_break_2d.run(cfg, progress=False)
    assert res.status == expect, res.reason
    if expect == "diverged":
        assert "density beyond bound" in res.reason or "speed beyond bound" in res.reason


def test_dam_break_2d_quick(quick_2d):
    res, out = quick_2d
    assert res.status == "ok", res.reason
    assert_bounds(dam_break_2d.NAME, res)
    df = res.series["front.csv"]
    assert list(df.columns[:3]) == ["t", "x_front", "h_left"]
    assert (out / "front.csv").exists() and (out / "metrics.json").exists()
    a = res.params["a"]
    # the column starts as built: front at a, height 2a
    assert df.x_front.iloc[0] == pytest.approx(a, rel=1e-9)
    assert df.h_left.iloc[0] == pytest.approx(2 * a, rel=1e-9)
    # the surge runs away from the wall and the column sinks
    assert np.all(np.diff(df.x_front) >= -0.5 * res.params["dx"])
    assert df.h_left.iloc[-1] < df.h_left.iloc[0]
    fig = dam_break_2d.plot(res)
    assert len(fig.axes) == 2


def test_wall_never_leaks(quick_2d):
    """No fluid particle inside or beyond a wall at any output time, to the end of the run."""
    res, _ = quick_2d
    df = res.series["front.csv"]
    assert df.t.iloc[-1] == pytest.approx(res.params["t_end"])
    assert len(df) >= 50
    assert np.all(df.penetration == 0.0), df.penetration.max()
    assert res.metrics["max_penetration"] == 0.0


def test_vtk_series_and_pictures(quick_2d):
    from PIL import Image

    from sph.render import image_stats, read_series, render_case_media

    res, out = quick_2d
    frames = read_series(out)
    assert len(frames) == len(res.series["front.csv"])
    assert {"velocity", "pressure", "density"} <= set(frames[-1].data)
    png, gif_path = render_case_media(out, "speed", max_frames=4)
    assert png.suffix == ".png" and gif_path.suffix == ".gif"
    st = image_stats(png)
    assert st["drawn_fraction"] > 0.05          # the picture shows the tank and the water
    with Image.open(gif_path) as gif:
        assert gif.n_frames == 4


def test_report_pictures_at_key_times(quick_2d, tmp_path):
    """The report's pictures of a MEDIA case: particles coloured by speed at four key times."""
    from reports.build import KEY_TIME_FRACTIONS, _key_pictures
    from sph.render import image_stats

    res, out = quick_2d
    assert dam_break_2d.MEDIA
    pics = _key_pictures(out, dam_break_2d.MEDIA, tmp_path, dam_break_2d.NAME)
    assert len(pics) == len(KEY_TIME_FRACTIONS)
    times = [t for t, _ in pics]
    assert times[0] == pytest.approx(0.0) and times[-1] == pytest.approx(res.params["t_end"])
    assert all(image_stats(p)["drawn_fraction"] > 0.05 for _, p in pics)


def test_front_ignores_a_droplet():
    """A particle thrown ahead of the bulk does not move the bulk front."""
    dx = 0.01
    xs, ys = np.meshgrid((np.arange(10) + 0.5) * dx, (np.arange(5) + 0.5) * dx, indexing="ij")
    bulk = np.column_stack([xs.ravel(), ys.ravel()])
    drop = np.array([[0.3, 0.02]])
    x = np.vstack([bulk, drop])
    assert largest_cluster(x, 1.5 * dx).sum() == bulk.shape[0]
    m = measure(x, dx, 2)
    assert m["x_front"] == pytest.approx(0.1)
    assert m["x_front_max"] == pytest.approx(0.305)
    assert m["h_left"] == pytest.approx(0.05)


@pytest.mark.parametrize("pairs, name", [
    (["a=-0.1"], "a"),
    (["dx=0.1"], "dx"),
    (["n_across=2"], "n_across"),
    (["tank_length=0.2"], "tank_length"),
    (["alpha=2"], "alpha"),
    (["c_factor=1"], "c_factor"),
    (["kernel=gauss"], "kernel"),
    (["t_end=0.01", "output_every=0.1"], "output_every"),
    (["h_factor=3"], "h_factor"),
    (["dx=0.005"], "dx"),                      # a = 0.146 m is not a whole number of spacings
    (["height=abc"], "height"),
    (["tank_lenght=1"], "tank_lenght"),
])
def test_bad_input_names_the_parameter(pairs, name):
    with pytest.raises(ConfigError, match=name):
        validate(apply_overrides(dam_break_2d.Config(), pairs, dam_break_2d.NAME))


def test_bad_input_3d():
    with pytest.raises(ConfigError, match="tank_width"):
        validate(apply_overrides(dam_break_3d.Config(), ["tank_width=0.01"], dam_break_3d.NAME))


def test_diverged_run_reports_step_and_reason():
    """A time step far beyond the acoustic limit blows up; the run says where and why."""
    res = dam_break_2d.run(dataclasses.replace(dam_break_2d.Config.quick(), dt=2e-3), progress=False)
    assert res.status == "diverged"
    assert "step" in res.reason and "t =" in res.reason
    assert "front_rel_error_ko" not in res.metrics     # no comparison from a partial record


def test_defaults_scale_with_a():
    r = dam_break_2d.Config(a=1.0).resolved()
    assert (r.height, r.tank_length, r.dx) == pytest.approx((2.0, 5.0, 1.0 / 50))
    assert r.t_end * math.sqrt(2 * 9.81 / 1.0) == pytest.approx(3.0)


def test_same_flow_for_any_a():
    """Froude similarity: with every default scaled by a (dx, c0, t_end, tank), the
    nondimensional front Z(T) and height H(tau) do not depend on a."""
    runs = []
    for a in (0.146, 1.0):
        cfg = dam_break_2d.Config(a=a, n_across=12, t_end=1.0 * math.sqrt(a / 19.62))
        res = dam_break_2d.run(cfg, progress=False)
        assert res.status == "ok", res.reason
        df = res.series["front.csv"]
        runs.append((df.x_front.to_numpy() / a, df.h_left.to_numpy() / a))
    np.testing.assert_allclose(runs[0][0], runs[1][0], rtol=1e-6)
    np.testing.assert_allclose(runs[0][1], runs[1][1], rtol=1e-6)


def test_dam_break_3d_smoke():
    """A tiny 3D run to T = 0.5: the column starts to collapse, nothing leaks."""
    cfg = dataclasses.replace(dam_break_3d.Config(n_across=5, compare_2d=False),
                              t_end=0.5 * math.sqrt(0.146 / 19.62))
    res = dam_break_3d.run(cfg, progress=False)
    assert res.status == "ok", res.reason
    df = res.series["front.csv"]
    assert list(df.columns[:3]) == ["t", "x_front", "h_left"]
    assert df.x_front.iloc[-1] > df.x_front.iloc[0]
    assert res.metrics["max_penetration"] == 0.0


@pytest.mark.slow
def test_dam_break_3d_quick():
    res = dam_break_3d.run(dam_break_3d.Config.quick(), progress=False)
    assert res.status == "ok", res.reason
    assert_bounds(dam_break_3d.NAME, res)


@pytest.mark.slow
def test_dam_break_2d_full():
    res = dam_break_2d.run(dam_break_2d.Config(), progress=False)
    assert res.status == "ok", res.reason
    assert_bounds(dam_break_2d.NAME, res, "full")


@pytest.mark.slow
def test_dam_break_2d_front_converges():
    """Over three spacings the front changes less and less (successive differences shrink)."""
    from cases._dam_break import front_spacing_differences

    runs = [dam_break_2d.run(dam_break_2d.Config(n_across=n), progress=False) for n in (20, 30, 50)]
    assert all(r.status == "ok" for r in runs)
    d = front_spacing_differences([r.series["front.csv"] for r in runs], 0.146, 9.81)
    assert d[1] < d[0], d


@pytest.mark.slow
def test_dam_break_3d_full():
    res = dam_break_3d.run(dam_break_3d.Config(), progress=False)
    assert res.status == "ok", res.reason
    assert_bounds(dam_break_3d.NAME, res, "full")
