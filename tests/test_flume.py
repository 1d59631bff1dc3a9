"""The wave flume (cases/_flume.py) and the NTHMP cases solitary-beach (BP4) and composite-beach (BP5), issue 14.

Bounds come from reports/thresholds.toml (the issue-14 block): the quick configurations run here
(CI), the default spacing in the slow tests and in `sph verify`.
"""
import dataclasses
import math
import subprocess
import sys

import numpy as np
import pandas as pd
import pytest

from cases import _flume as fl
from cases import composite_beach as cb
from cases import solitary_beach as sb
from cases import tsunami_bowl as tb
from reference.solitary import PISTON_WAVES, GoringPiston, bp5_water_level, celerity, solitary_eta, wave_number
from reports.thresholds import check, failures
from sph.config import ConfigError, apply_overrides, validate


def assert_bounds(name, metrics, mode="quick"):
    verdicts = check(name, metrics, mode)
    assert verdicts, f"no bounds for {name} in mode {mode}"
    bad = failures(verdicts)
    assert not bad, "; ".join(v.line() for v in bad)


def write(tmp_path, name, text):
    p = tmp_path / name
    p.write_text(text)
    return str(p)


# ---------------------------------------------------------------------------- bad input (issue item 7)
BATHY_OK = "x,z\n0,0\n10,0\n12,0.3\n"


@pytest.mark.parametrize("text, line", [
    ("x,z\n0,0\n10,0\n9,0.1\n12,0.3\n", 4),        # x not increasing
    ("x,z\n0,0\n10,nan\n12,0.3\n", 3),             # NaN
    ("x,z\n0,0\n10,0\n10,0.2\n", 4),               # repeated x
])
def test_bad_bathymetry_names_parameter_and_line(tmp_path, text, line):
    cfg = cb.Config(case="custom", paddle=write(tmp_path, "p.csv", "t,x\n0,0\n1,0.1\n"),
                    bathymetry=write(tmp_path, "b.csv", text), water_level=0.2, gauges="5")
    with pytest.raises(ConfigError, match=rf"'bathymetry'.*line {line}\b"):
        validate(cfg)


def test_bathymetry_that_leaves_no_water(tmp_path):
    cfg = cb.Config(case="custom", paddle=write(tmp_path, "p.csv", "t,x\n0,0\n1,0.1\n"),
                    bathymetry=write(tmp_path, "b.csv", BATHY_OK), water_level=-0.1, gauges="5")
    with pytest.raises(ConfigError, match="'water_level'.*leaves no water"):
        validate(cfg)


@pytest.mark.parametrize("text, line, what", [
    ("t,x\n0,0\n1,0.1\n1,0.2\n", 4, "does not increase"),
    ("t,x\n0,0\n1,0.1\n0.5,0.2\n", 4, "does not increase"),
    ("t,x\n0,0\n1,4.97\n2,4.97\n", 3, "reaches"),           # stroke to the gauge at 5 m
])
def test_bad_paddle_names_parameter_and_line(tmp_path, text, line, what):
    cfg = cb.Config(case="custom", paddle=write(tmp_path, "p.csv", text),
                    bathymetry=write(tmp_path, "b.csv", BATHY_OK), water_level=0.2, gauges="5")
    with pytest.raises(ConfigError, match=rf"'paddle'.*line {line}\b.*{what}"):
        validate(cfg)


def test_gauges_are_named_by_the_positions_given(tmp_path):
    """A user's gauges are columns x_<position> holding the position exactly (a survey frame's 512345.75 m, not
    6 digits: until 2026-12-24 x_512346, and 512347.2 and 512347.4 one column), and a position given twice is
    refused in one line."""
    bed = "x,z\n512340,-0.2\n512350,-0.2\n512352,0.3\n"
    cfg = cb.Config(case="custom", paddle=write(tmp_path, "p.csv", "t,x\n0,512340\n1,512340.1\n"),
                    bathymetry=write(tmp_path, "b.csv", bed), water_level=0.0, gauges="512345.75,512347.2,512347.4,512349")
    assert list(cb.setup(cfg).spec.gauges) == ["x_512345.75", "x_512347.2", "x_512347.4", "x_512349"]
    with pytest.raises(ConfigError, match=r"'gauges': a position is given twice"):
        validate(dataclasses.replace(cfg, gauges="512345,512345.0"))


def test_a_spacing_at_the_limit_passes():
    """dx = depth / 6 itself is allowed (0.15 / 6 rounds to 0.02499...: until 2026-12-21 dx = 0.025 was refused
    with 'must be at most depth/6 (0.025 m)'); just over it is refused."""
    validate(sb.Config(dx=0.025))
    with pytest.raises(ConfigError, match="'dx'"):
        validate(sb.Config(dx=0.0251))


def test_the_default_spacing_follows_the_depth():
    """solitary-beach's default dx is depth/20 at any depth (the resolution at which its run-up meets the
    target; 7.5 mm at every depth until 2026-12-24 session 26), through the CLI's and the GUI's overrides
    alike; a spacing that is set stays set, and the quick configuration keeps its own."""
    from sph.cli import build_config
    from sph.gui.model import validate_form

    assert sb.Config().dx == 0.0075 and sb.Config(depth=0.3).dx == 0.015
    for depth, dx in ((0.1, 0.005), (0.3, 0.015), (0.15, 0.0075)):
        assert build_config(sb.NAME, [f"depth={depth}"], False)[1].dx == pytest.approx(dx, rel=1e-12)
    cfg = build_config(sb.NAME, ["depth=0.3", "dx=0.01"], False)[1]
    assert cfg.dx == 0.01
    assert apply_overrides(cfg, ["depth=0.2"]).dx == 0.01          # set, so kept
    assert build_config(sb.NAME, ["depth=0.3"], True)[1].dx == sb.Config.quick().dx
    errors, cfg, sets = validate_form(sb, {"depth": "0.25"}, sb.NAME)
    assert not errors and cfg.dx == pytest.approx(0.0125, rel=1e-12)
    errors, cfg, _ = validate_form(sb, {"depth": "0.25", "dx": "0"}, sb.NAME)
    assert not errors and cfg.dx == pytest.approx(0.0125, rel=1e-12)
    for bad in ("-1", "0", "nan"):      # a bad depth is named, not the spacing that would follow from it
        with pytest.raises(ConfigError, match="'depth'"):
            validate(build_config(sb.NAME, [f"depth={bad}"], False)[1])


@pytest.mark.parametrize("value", [0.0, -0.1, 0.81, 2.0])
def test_h_over_d_outside_range(value):
    with pytest.raises(ConfigError, match="'H_over_d'"):
        validate(sb.Config(H_over_d=value))


def test_piston_wave_needs_the_piston():
    """solitary-beach reads piston_wave only with generation=piston: given with the initial wave it is refused
    in one line, not ignored."""
    validate(sb.Config(generation="piston", piston_wave="boussinesq"))
    with pytest.raises(ConfigError, match="'piston_wave' is read only with generation=piston"):
        validate(sb.Config(piston_wave="boussinesq"))


def test_custom_needs_paddle():
    with pytest.raises(ConfigError, match="'paddle'"):
        validate(cb.Config(case="custom"))


RECORD_OK = "t,eta\n0,0\n1,0.02\n2,0\n"


@pytest.mark.parametrize("text, sets, match", [
    ("t,eta\n0,0\n1,0.02\n1,0\n", {}, r"'record'.*line 4\b.*does not increase"),
    ("t,eta\n0,0\n1,0.02\n2,-0.25\n", {}, r"'record'.*line 4\b.*leaves no water"),   # still water 0.2 m
    ("t,eta\n0,0\n1,0.17\n2,0\n", {}, r"'record'.*line 3\b.*H/d = 0.85"),
    ("t,eta\n0,0\n1,-0.01\n2,0\n", {}, r"'record'.*line 2\b.*H/d = 0\b"),           # no crest
    ("t,eta\n0,0\n1,nan\n2,0\n", {}, r"'record'.*line 3\b.*NaN"),
    (RECORD_OK, {"record_x": "12.5"}, r"'record_x' \(12.5 m\) lies outside the bed"),
    (RECORD_OK, {"record_x": "near"}, r"'record_x' must be a number"),
    (RECORD_OK, {"record_x": ""}, r"'record_x' is required"),
    (RECORD_OK, {"record": ""}, r"'record' is required"),
    (RECORD_OK, {"wave_maker": "paddle", "paddle": "p.csv"}, r"'record' is read only with wave_maker=record"),
    (RECORD_OK, {"paddle": "p.csv"}, r"'paddle' is read only with wave_maker=paddle"),
    # a long, strong crest (H/d = 0.5 for 8 s): the piston travels about 4 m, past the gauge at 5 m
    ("t,eta\n0,0\n1,0.1\n9,0.1\n10,0\n", {}, r"'record'.*reaches x = [\d.]+ m at t = [\d.]+ s.*first gauge"),
])
def test_bad_record_names_parameter_and_line(tmp_path, text, sets, match):
    """wave_maker=record: a bad record file or position is refused naming the parameter (and the file's
    line), before any computing; so is a record whose piston would run into the first gauge."""
    cfg = cb.Config(case="custom", wave_maker="record", record=write(tmp_path, "r.csv", text), record_x="1",
                    bathymetry=write(tmp_path, "b.csv", BATHY_OK), water_level=0.2, gauges="5")
    with pytest.raises(ConfigError, match=match):
        validate(dataclasses.replace(cfg, **sets))


@pytest.mark.parametrize("sets, match", [
    ({}, r"'wave_height' \(0 m\) must give H/d in \(0, 0.8\] in the 0.2 m of still water at the paddle"),
    ({"wave_height": 0.17}, r"'wave_height' \(0.17 m\) must give H/d .* at most 0.16 m"),
    ({"wave_height": 0.04, "paddle": "p.csv"}, r"'paddle' is read only with wave_maker=paddle"),
    ({"wave_height": 0.04, "record_x": "3"}, r"'record_x' is read only with wave_maker=record"),
    ({"wave_height": 0.04, "gauges": "0.25"}, r"'wave_height': the piston \(rayleigh\) for H = 0.04 m strokes 0.2262 m"),
    ({"wave_height": 0.04, "gauges": "0.25", "piston_wave": "boussinesq"}, r"\(boussinesq\) for H = 0.04 m strokes 0.2065 m"),
    ({"wave_height": 0.04, "wave_maker": "paddle", "paddle": "p.csv"},
     r"'wave_height' is read only with wave_maker=solitary"),
    ({"wave_maker": "paddle", "paddle": "p.csv", "piston_wave": "boussinesq"},
     r"'piston_wave' is read only with wave_maker=solitary"),
])
def test_bad_solitary_wave_maker_is_refused(tmp_path, sets, match):
    """wave_maker=solitary: a height outside (0, 0.8] of the depth at the paddle, a file another wave maker
    reads, or a stroke that reaches the first gauge (Rayleigh's 2 H / (kappa d) = 0.2262 m, Goring's
    2 H / (k d) = 0.2065 m for H = 0.04 m in 0.2 m) is refused in one line, naming the parameter, before
    any computing (and wave_height or piston_wave without wave_maker=solitary)."""
    cfg = cb.Config(case="custom", wave_maker="solitary", bathymetry=write(tmp_path, "b.csv", BATHY_OK),
                    water_level=0.2, gauges="5")
    with pytest.raises(ConfigError, match=match):
        validate(dataclasses.replace(cfg, **sets))


@pytest.mark.parametrize("sets, match", [
    ({"case": "custom", "record_x": "20.86"}, r"'record': sgn .* needs case A or B on the lab's beach"),
    ({"record_x": ""}, r"'record_x' is required with record=sgn"),
    ({"record_x": "10"}, r"'record_x' \(10 m\) must lie past the lab's G4 \(14.06 m\)"),
    ({"record_x": "23.5"}, r"'record_x' \(23.5 m\) lies outside the bed"),
])
def test_bad_nested_record_is_refused(sets, match):
    """record=sgn (SPH nested in the dispersive reference run from the lab's G4) is refused in one line before
    any computing where that reference has no lab record to start from or record_x is not past it."""
    cfg = cb.Config(case="B", wave_maker="record", record="sgn", record_x="20.86")
    with pytest.raises(ConfigError, match=match):
        validate(dataclasses.replace(cfg, **sets))


def test_a_record_taken_too_near_the_wall_is_warned_of(tmp_path):
    """A record is cut to still water at its first crest plus the travel time to the end wall (cb.record_cut),
    before the wall's reflection comes back.  Where the record point lies so near the wall that its wave has
    not passed by then (the lab's case-A G9, 0.9 m from the wall: the incident crest at 279.1 s, the reflected
    one 1.5 s later), setup says so; the lab's case-B G8 (a short wave, 2.4 m out) passes quietly."""
    lab = cb.load("bp5_gauges_A.csv")
    rec = tmp_path / "g9.csv"
    lab[["t", "G9"]].rename(columns={"G9": "eta"}).to_csv(rec, index=False)
    st = cb.setup(cb.Config(case="A", wave_maker="record", record=str(rec), record_x="22.33", stop="wall", dx=0.01))
    assert any("too near the wall" in w and "22.33" in w for w in st.warnings), st.warnings
    lab = cb.load("bp5_gauges_B.csv")
    rec = tmp_path / "g8.csv"
    lab[["t", "G8"]].rename(columns={"G8": "eta"}).to_csv(rec, index=False)
    st = cb.setup(cb.Config(case="B", wave_maker="record", record=str(rec), record_x="20.86", stop="wall"))
    assert not any("too near the wall" in w for w in st.warnings), st.warnings


def test_cli_refuses_bad_file_with_exit_2(tmp_path):
    bad = write(tmp_path, "b.csv", "x,z\n0,0\n10,0\n9,0.1\n")
    proc = subprocess.run([sys.executable, "-m", "sph", "run", "composite-beach", "--set", f"bathymetry={bad}",
                           "--out", str(tmp_path / "out")], capture_output=True, text=True)
    assert proc.returncode == 2
    lines = [ln for ln in proc.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1 and "bathymetry" in lines[0] and "line 4" in lines[0]
    assert not (tmp_path / "out" / "metrics.json").exists()


def test_defaults_validate():
    for mod in (sb, cb, tb):
        validate(mod.Config())
        validate(mod.Config.quick())
    assert cb.Config().water_level == pytest.approx(bp5_water_level())


# ---------------------------------------------------------------------------- wave makers
@pytest.mark.parametrize("wave", PISTON_WAVES)
def test_goring_piston_follows_its_formula(wave):
    """dX/dt = c eta / (d + eta) with eta = eta(k (c (t - t0) - X)) (Goring 1978), at rest before the start and
    after the stop, acceleration = d(velocity)/dt, and the stroke the wave's volume over d, for the three
    waves written out here from their sources: Goring's Boussinesq sech^2, Rayleigh's (Guizien & Barthelemy
    2002) and Grimshaw's (1971) third order."""
    H, d, g = 0.06, 0.2, 9.81
    e = H / d
    sech2 = lambda th: e / np.cosh(th) ** 2   # noqa: E731
    k, c, shape = {
        "boussinesq": (math.sqrt(3 * H / (4 * d**3)), math.sqrt(g * (d + H)), sech2),
        "rayleigh": (math.sqrt(3 * H / (4 * d**2 * (d + H))), math.sqrt(g * (d + H)), sech2),
        "grimshaw": (math.sqrt(0.75 * e) * (1 - 5 * e / 8 + 71 * e**2 / 128) / d,
                     math.sqrt(g * d * (1 + e - e**2 / 20 - 3 * e**3 / 70)),
                     lambda th: (e / np.cosh(th) ** 2 - 0.75 * e**2 * np.tanh(th) ** 2 / np.cosh(th) ** 2
                                 + e**3 * (5 / 8 * np.tanh(th) ** 2 / np.cosh(th) ** 2
                                           - 101 / 80 * np.tanh(th) ** 2 / np.cosh(th) ** 4)))}[wave]
    p = GoringPiston(H, d, g, wave=wave)
    assert (p.k, p.c) == pytest.approx((k, c), rel=1e-12)
    th = np.linspace(-40.0, 40.0, 200001)
    assert p.stroke == pytest.approx(float(np.sum(shape(th)) * (th[1] - th[0])) / k, rel=1e-9)   # volume / d
    t = np.linspace(0.0, p.duration, 4001)
    X = np.array([p.position(s) for s in t])
    U = np.array([p.velocity(s) for s in t])
    A = np.array([p.acceleration(s) for s in t])
    eta = d * shape(k * (c * (t - p.t0) - (X + p.x_start)))
    np.testing.assert_allclose(U[1:-1], (c * eta / (d + eta))[1:-1], rtol=1e-10, atol=1e-12)
    inner = slice(5, -5)
    np.testing.assert_allclose(np.gradient(X, t)[inner], U[inner], atol=2e-5 * U.max())
    np.testing.assert_allclose(np.gradient(U, t)[inner], A[inner], atol=2e-4 * np.abs(A).max())
    assert X[-1] == pytest.approx(p.stroke - 2 * p.x_start, rel=1e-9)
    assert p.velocity(-1.0) == 0.0 and p.velocity(p.duration + 1.0) == 0.0


def test_record_piston_sends_a_solitary_record_as_gorings_paddle():
    """A piston driven by the record a solitary wave leaves at a fixed point, eta(t) = H sech^2(k c (t - tc)),
    sampled at the lab's 20 Hz (fl.RecordPiston, wave_maker=record), moves as Goring's (1978) paddle for that
    wave: its stroke 2 H / (k d), its positions and its velocity c eta / (d + eta) (bounds: thresholds.toml,
    composite-beach/record-piston).  With the record cut after its crest, the face stands still from there on."""
    H, d, g, tc = 0.06, 0.2, 9.81, 106.0
    p = GoringPiston(H, d, g, wave="boussinesq")   # the record's sech^2 is Boussinesq's
    k, c = wave_number(H, d), celerity(H, d, g)
    t = np.arange(100.0, 112.0 + 1e-9, 0.05)
    r = fl.RecordPiston(t, H / np.cosh(k * c * (t - tc)) ** 2, 3.0, d, g)
    assert r.x0 == 3.0 and r.t0 == 100.0
    tg = np.linspace(0.0, p.duration, 2001)
    tr = tg - p.t0 + tc - t[0]          # the same phase on the record's clock (from its first row)
    X = np.array([r.position(s) for s in tr])
    U = np.array([r.velocity(s) for s in tr])
    Xg = np.array([p.position(s) for s in tg]) + p.x_start   # Goring's face from its rest at theta -> -inf
    Ug = np.array([p.velocity(s) for s in tg])
    assert_bounds("composite-beach/record-piston", {
        "stroke_rel_error_goring": abs(r.position(t[-1] - t[0]) - p.stroke) / p.stroke,
        "position_error_over_stroke": float(np.abs(X - Xg).max() / p.stroke),
        "velocity_error_over_peak": float(np.abs(U - Ug).max() / Ug.max())}, "both")
    cut = fl.RecordPiston(t, H / np.cosh(k * c * (t - tc)) ** 2, 3.0, d, g, t_cut=tc)
    after = [cut.position(s) for s in np.linspace(tc - t[0] + 0.5, t[-1] - t[0], 50)]
    assert max(after) - min(after) < 1e-6 * p.stroke
    # half the wave sent: Goring's face at the crest (half the stroke), or a record interval later (the record
    # falls to still water linearly between its crest's row and the next)
    t_crest = p.t0 + 0.5 * p.stroke / c            # theta = 0: the crest at the face, half the stroke done
    assert p.position(t_crest) + p.x_start == pytest.approx(0.5 * p.stroke, rel=1e-6)
    assert 0.5 * p.stroke <= cut.position(t[-1] - t[0]) <= p.position(t_crest + 0.05) + p.x_start


def test_record_piston_follows_a_velocity_record():
    """Given the depth-averaged velocity u(t) at the record's point as well (record column u: an offshore
    model's output, SPH nested in it), the face moves at u(t - X / c): for a solitary wave's own
    u = c eta / (d + eta) it moves as the elevation-driven piston, and so as Goring's paddle (bounds
    composite-beach/velocity-record-piston: the velocity record's own interpolation error at 20 Hz); for any
    u its stroke is int u / (1 - u / c) dtau (the face meets the record's tau at the rate 1 - u / c); cut
    after the crest, it stands still.  A file's u column is read, and a u at or above the long-wave speed
    is refused naming its line."""
    H, d, g, tc = 0.06, 0.2, 9.81, 106.0
    p = GoringPiston(H, d, g, wave="boussinesq")   # the record's sech^2 is Boussinesq's
    k, c = wave_number(H, d), celerity(H, d, g)
    t = np.arange(100.0, 112.0 + 1e-9, 0.05)
    eta = H / np.cosh(k * c * (t - tc)) ** 2
    by_eta, by_u = fl.RecordPiston(t, eta, 3.0, d, g), fl.RecordPiston(t, eta, 3.0, d, g, u=c * eta / (d + eta))
    s = np.linspace(0.0, t[-1] - t[0], 1201)
    X, Xe = np.array([by_u.position(v) for v in s]), np.array([by_eta.position(v) for v in s])
    U, Ue = np.array([by_u.velocity(v) for v in s]), np.array([by_eta.velocity(v) for v in s])
    assert_bounds("composite-beach/velocity-record-piston", {
        "stroke_rel_error_goring": abs(by_u.position(t[-1] - t[0]) - p.stroke) / p.stroke,
        "position_error_over_stroke": float(np.abs(X - Xe).max() / p.stroke),
        "velocity_error_over_peak": float(np.abs(U - Ue).max() / Ue.max())}, "both")
    # any velocity record: along the face, dtau = (1 - u / c) dt, so its stroke is int u / (1 - u / c) dtau
    w = 2.0 * c * eta / (d + eta)
    twice = fl.RecordPiston(t, eta, 3.0, d, g, u=w)
    tf = np.linspace(t[0], t[-1], 40001)
    wf = np.interp(tf, t, w)                  # the record as the piston reads it, linear between rows
    assert twice.position(t[-1] - t[0]) == pytest.approx(np.trapezoid(wf / (1.0 - wf / c), tf), rel=1e-4)
    cut = fl.RecordPiston(t, eta, 3.0, d, g, t_cut=tc, u=c * eta / (d + eta))
    after = [cut.position(v) for v in np.linspace(tc - t[0] + 0.5, t[-1] - t[0], 50)]
    assert max(after) - min(after) < 1e-6 * p.stroke


def test_read_record_takes_an_optional_velocity_column(tmp_path):
    f = tmp_path / "rec.csv"
    f.write_text("# an offshore model's point\nt,eta,u\n0,0,0\n1,0.02,0.14\n2,0,0\n")
    t, eta, where, u = fl.read_record(str(f), 0.2)
    assert list(u) == [0.0, 0.14, 0.0] and list(eta) == [0.0, 0.02, 0.0] and where == [3, 4, 5]
    plain = tmp_path / "plain.csv"
    plain.write_text("t,eta\n0,0\n1,0.02\n")
    assert fl.read_record(str(plain), 0.2)[3] is None
    f.write_text("t,eta,u\n0,0,0\n1,0.02,1.5\n2,0,0\n")
    with pytest.raises(ConfigError, match=r"rec.csv line 3: u = 1.5 m/s is not below the long-wave speed"):
        fl.read_record(str(f), 0.2)
    f.write_text("t,eta,u\n0,0,0\n1,0.02\n")
    with pytest.raises(ConfigError, match=r"line 3: '1,0.02' has 2 value\(s\), the first row 3 \(t,eta,u\)"):
        fl.read_record(str(f), 0.2)


def test_tables_are_read_as_spreadsheets_and_survey_tools_write_them(tmp_path):
    """sph.io.read_table: commas, semicolons, tabs or spaces; a BOM; a header in any order and case with a
    bracketed unit; or no header (the columns by position).  The same bed from each reads the same numbers;
    a decimal comma, a ragged row and a one-column headerless file are refused naming the line."""
    bed = np.array([[0.0, -0.1], [5.0, 0.0], [8.5, 0.3]])
    texts = ["x,z\n0,-0.1\n5,0\n8.5,0.3\n",
             "\ufeffZ [m];X [m]\r\n-0.1;0\r\n0;5\r\n0.3;8.5\r\n",   # Excel: BOM, CRLF, semicolons, units
             "# surveyed 2026\n0\t-0.1\n5\t0\n8.5\t0.3\n",          # no header, tabs
             "  x (m)   z (m)\n 0  -0.1\n 5  0\n 8.5  0.3\n"]         # spaces
    for k, text in enumerate(texts):
        f = tmp_path / f"b{k}.csv"
        f.write_bytes(text.encode())
        assert np.array_equal(fl.read_bathymetry(str(f)), bed), text
    f = tmp_path / "rec.csv"
    f.write_text("0 0 0\n1 0.02 0.14\n2 0 0\n")                  # no header: t, eta, then the optional u
    assert list(fl.read_record(str(f), 0.2)[3]) == [0.0, 0.14, 0.0]
    for text, match in [("x;z\n0;0\n5;0,1\n", r"line 3: column 'z': '0,1' is not a number \(a decimal comma"),
                        ("x,z\n0,0\n5,0,1\n", r"line 3: '5,0,1' has 3 value\(s\), the first row 2"),
                        ("0\n5\n", r"line 1: '0' has 1 value\(s\) and no header"),
                        ("x,y\n0,0\n5,1\n", r"line 1: header 'x,y' lacks column\(s\) z")]:
        f.write_text(text)
        with pytest.raises(ConfigError, match=r"parameter 'bathymetry': .*rec.csv " + match):
            fl.read_bathymetry(str(f))


def test_record_run_starts_a_lead_before_the_wave_and_the_piston_moves_as_from_the_first_row():
    """A record's still water before its wave is not computed (fl.record_start): the run starts RECORD_LEAD
    before |eta| first passes RECORD_QUIET of its largest (a leading trough counts), at the first row when
    the wave is there from the start; and the piston driven from that row moves as the piston driven from
    the record's first row (the dropped rows are still water)."""
    H, d, g, tc = 0.05, 0.25, 9.81, 20.0
    k, c = wave_number(H, d), celerity(H, d, g)
    t = np.arange(0.0, 30.0 + 1e-9, 0.05)
    eta = H / np.cosh(k * c * (t - tc)) ** 2
    eta[np.abs(eta) < 1e-4 * H] = 0.0                     # a gauge's zero before the wave
    i = fl.record_start(t, eta)
    t_wet = t[np.flatnonzero(np.abs(eta) > fl.RECORD_QUIET * H)[0]]
    assert t_wet - fl.RECORD_LEAD - 0.05 < t[i] <= t_wet - fl.RECORD_LEAD
    trough = -eta * np.sin(0.5 * (t - tc))                 # an N-wave: its trough comes first
    j = fl.record_start(t, trough)
    assert t[j] <= t[np.flatnonzero(np.abs(trough) > fl.RECORD_QUIET * np.abs(trough).max())[0]] - fl.RECORD_LEAD
    assert fl.record_start(t[i + 40:], eta[i + 40:]) == 0  # wet from the first row
    whole, cut = fl.RecordPiston(t, eta, 2.0, d, g), fl.RecordPiston(t[i:], eta[i:], 2.0, d, g)
    s = np.linspace(0.0, t[-1] - t[i], 400)
    stroke = whole.position(t[-1])
    # within 1e-5 of the stroke: the two splines through the same positions differ near the cut row
    assert np.abs([whole.position(v + t[i]) - cut.position(v) for v in s]).max() < 1e-5 * stroke


def test_gauges_are_zeroed_on_the_still_water_before_the_wave_maker_moves():
    """cb.zero_gauges subtracts each column's mean over the last ZERO_WINDOW before the first move (a
    surface that sank 2 mm reads 0 there and its wave's crest in full), leaves a dry (NaN) gauge alone,
    and returns what it subtracted."""
    t = np.arange(0.0, 4.0 + 1e-9, 0.05)
    crest = 0.05 * np.exp(-((t - 3.0) / 0.3) ** 2)
    h = pd.DataFrame({"t": t, "a": crest - 0.002 + 1e-4 * np.sin(40.0 * t), "dry": np.nan})
    rest = cb.zero_gauges(h, ["a", "dry"], t_move=1.5)
    assert rest["a"] == pytest.approx(-0.002, abs=5e-5) and math.isnan(rest["dry"])
    assert h.a.max() == pytest.approx(0.05, abs=2e-4) and h.dry.isna().all()


def test_gauge_zero_nominal_is_the_same_run_above_the_nominal_level(monkeypatch):
    """gauge_zero=nominal reads the same run as gauge_zero=still plus each column's still-water reading
    (gauge_rest_<name>, wall_rest): the datum moves, the flow does not (case B from G4, dx = 0.05, to
    0.2 s after the wave maker's first move at 269.4 s).  gauge_zero does not enter the simulation (its
    configuration reaches fl.run_flume, asserted here, and a run is deterministic, tests/test_cli.py), so
    both readings take one simulation's history: what is tested is the reading."""
    cfg = dataclasses.replace(cb.Config(), wave_maker="record", dx=0.05, t_end=269.6, nswe_dx=0)
    runs, real = [], fl.run_flume

    def one_simulation(spec, flume_cfg, *args, **kwargs):
        if not runs:
            runs.append((flume_cfg, real(spec, flume_cfg, *args, **kwargs)))
        assert dataclasses.replace(flume_cfg, gauge_zero="still") == runs[0][0]   # the same flow
        first = runs[0][1]
        return dataclasses.replace(first, history=first.history.copy())

    monkeypatch.setattr(cb.fl, "run_flume", one_simulation)
    still, nominal = (cb.run(dataclasses.replace(cfg, gauge_zero=z), progress=False) for z in ("still", "nominal"))
    a, b = still.series["gauges.csv"], nominal.series["gauges.csv"]
    for name in a.columns[1:]:
        rest = still.metrics["wall_rest" if name == "wall" else f"gauge_rest_{name}"]
        assert rest == nominal.metrics["wall_rest" if name == "wall" else f"gauge_rest_{name}"]
        np.testing.assert_allclose(b[name], a[name] + rest, rtol=0, atol=1e-12)


@pytest.mark.parametrize("maker", ["paddle", "record"])
def test_a_wave_maker_that_moves_at_once_gets_still_water_before_it(tmp_path, maker):
    """A user's paddle that moves soon after its first row, or a record wet from its first row, runs after
    STILL_TIME of still water before its first move, so that its gauges can be zeroed: the paddle at rest
    at its first x, its rows on their own clock; the record rising from still water STILL_TIME before its
    first row (a record reads still water before its first row, fl.RecordPiston)."""
    bed = tmp_path / "bed.csv"
    bed.write_text("x,z\n0,0\n6,0\n10,0.3\n")
    if maker == "paddle":
        f = tmp_path / "paddle.csv"
        f.write_text("t,x\n10,0\n10.5,0.05\n11,0.1\n12,0.12\n")
        sets = {"paddle": str(f)}
    else:
        f = tmp_path / "record.csv"
        tt = np.arange(10.0, 14.0 + 1e-9, 0.05)
        f.write_text("t,eta\n" + "".join(f"{a},{0.02 / np.cosh(3.0 * (a - 10.6)) ** 2}\n" for a in tt))
        sets = {"wave_maker": "record", "record": str(f), "record_x": "0"}
    cfg = dataclasses.replace(cb.Config(), case="custom", bathymetry=str(bed), water_level=0.2, gauges="3,5",
                              dx=0.04, **sets)
    st = cb.setup(cfg)
    assert st.t_move == pytest.approx(cb.STILL_TIME, abs=1e-9)
    # its first move: the paddle's first row off its first x (10.5 s), the record's 5 % front
    first_move = 10.5 if maker == "paddle" else float(tt[np.flatnonzero(0.02 / np.cosh(3.0 * (tt - 10.6)) ** 2 >= 0.001)[0]])
    assert st.spec.t_clock == pytest.approx(first_move - cb.STILL_TIME)
    w = st.spec.wave
    assert w.position(0.0) == 0.0 and w.velocity(0.0) == pytest.approx(0.0, abs=1e-9)
    if maker == "paddle":   # at rest at its first x, then the file's rows on its clock
        assert w.position(0.5 * cb.STILL_TIME) == pytest.approx(0.0, abs=1e-12)
        assert w.position(11.0 - st.spec.t_clock) == pytest.approx(0.1, abs=1e-12)


def test_trajectory_paddle_passes_its_rows_and_rests_outside():
    t = np.array([10.0, 10.5, 11.0, 11.5, 12.0])
    x = np.array([1.0, 1.0, 1.2, 1.3, 1.3])
    w = fl.TrajectoryPaddle(t, x)
    for ti, xi in zip(t, x):
        assert w.position(ti - 10.0) == pytest.approx(xi - 1.0, abs=1e-12)
    assert w.velocity(-0.1) == 0.0 and w.velocity(2.1) == 0.0 and w.position(5.0) == pytest.approx(0.3)
    assert w.velocity(0.0 + 1e-9) == pytest.approx(0.0, abs=1e-6)   # clamped spline: starts at rest


def test_ramp_piston_position_is_the_integral_of_its_velocity():
    w = fl.RampPiston(0.7, 0.5, 0.1)
    t = np.linspace(0.0, w.t_stop + 0.1, 20001)
    u = np.array([w.velocity(s) for s in t])
    x = np.concatenate([[0.0], np.cumsum(0.5 * (u[1:] + u[:-1]) * np.diff(t))])
    np.testing.assert_allclose([w.position(s) for s in t[::500]], x[::500], atol=1e-7)
    assert w.position(w.t_stop + 1.0) == pytest.approx(0.5)


# ---------------------------------------------------------------------------- geometry and gauges
def test_bed_rows_follow_a_slope():
    """Wall particles lie (k + 1/2) dx inside the outline, dx apart along it; the water starts
    (dx + dz)/2 from them, a spacing when its rows dz come out at dx or over, dz/2 above the bed where
    they come out closer (here dz = 0.15 / 8 = 0.01875 < dx) (no staircase: distances are exact on the
    slope too).  Over the slope each column's rows are its own height h_c apart (water_layout=bed-fitted),
    the lowest h_c / 2 above the bed: (dx + h_c cos(beta)) / 2 from the bed rows."""
    cfg = sb.Config(dx=0.02)
    spec, _ = sb.spec_of(cfg)
    sc = fl.build(spec, cfg)
    bed = ~(sc.pa.kind == 0) & ~sc.paddle
    xb = sc.pa.x[bed]
    on_slope = (xb[:, 0] > cfg.geometry()["x_toe"] + 0.2) & (xb[:, 0] < cfg.geometry()["x_end"] - 0.2)
    dist = fl.polyline_distance(xb[on_slope], sc.spec.bed) / cfg.dx
    np.testing.assert_allclose(dist, np.round(dist - 0.5) + 0.5, atol=1e-9)
    from scipy.spatial import cKDTree

    nn, _ = cKDTree(xb[on_slope]).query(xb[on_slope], k=2)
    assert np.median(nn[:, 1]) == pytest.approx(cfg.dx, rel=1e-6)
    f = sc.pa.kind == 0
    d, _ = cKDTree(sc.pa.x[~f]).query(sc.pa.x[f])
    cos = cfg.beach_cot / math.hypot(1.0, cfg.beach_cot)
    h_c = sc.pa.m[f] / sc.pa.rho[f] / cfg.dx   # each cell's height (the initial wave's stretch included)
    assert np.all(d >= 0.5 * (cfg.dx + np.minimum(cfg.dx, h_c) * cos) * (1 - 1e-9))
    deep = sc.pa.x[f, 0] < cfg.geometry()["x_toe"] - 2 * cfg.h   # on the flat bed, as before
    assert d[deep].min() >= 0.5 * (cfg.dx + min(cfg.dx, sc.dz)) * (1 - 1e-9)


def wave_lattice(dx, level, amp, wavelength, length):
    """Columns of a lattice filled up to level + amp sin(2 pi x / wavelength) (top particle dz/2 below)."""
    pts, vols = [], []
    for x in (np.arange(int(length / dx)) + 0.5) * dx:
        top = level + amp * math.sin(2 * math.pi * x / wavelength)
        n = int(round(top / dx))
        dz = top / n
        z = (np.arange(n) + 0.5) * dz
        pts.append(np.stack([np.full(n, x), z], axis=1))
        vols.append(np.full(n, dx * dz))
    return np.vstack(pts), np.concatenate(vols)


@pytest.mark.parametrize("amp", [0.0, 0.03])
def test_surface_elevation_of_a_known_surface(amp):
    """The colour-function level set recovers a known free surface (still, and a sine wave of
    wavelength 40 dx) to the bound in thresholds.toml (solitary-beach/gauge), measured at h = 1.5 dx."""
    dx, level, lam = 0.01, 0.2, 0.4
    x, vol = wave_lattice(dx, level, amp, lam, 1.2)
    h = 1.5 * dx
    xs = np.linspace(0.3, 0.9, 25)
    eta = np.array([fl.surface_elevation(xg, x, vol, h, 0.0, 0.5, level) for xg in xs])
    exact = amp * np.sin(2 * np.pi * xs / lam)
    err = float(np.max(np.abs(eta - exact)) / dx)
    print("max |eta - exact| / dx:", err)
    assert_bounds("solitary-beach/gauge", {"surface_error_over_dx": err}, "both")
    assert math.isnan(fl.surface_elevation(5.0, x, vol, h, 0.0, 0.5, level))   # no water there


def test_initial_solitary_wave():
    """BP4's initial condition: the gauges read H sech^2(k (x - x_c)) and the particles carry
    u = eta sqrt(g/d) (long-wave velocity) toward the beach."""
    cfg = sb.Config(dx=0.01)
    spec, _ = sb.spec_of(cfg)
    sc = fl.build(spec, cfg)
    f = sc.pa.kind == 0
    x, vol = sc.pa.x[f], sc.pa.m[f] / sc.pa.rho[f]
    H, xc = spec.solitary
    xs = xc + np.linspace(-0.6, 0.6, 13)
    eta = np.array([fl.surface_elevation(xg, x, vol, cfg.h, 0.0, 0.6, cfg.depth) for xg in xs])
    exact = solitary_eta(xs, 0.0, H, cfg.depth, xc)
    err = float(np.max(np.abs(eta - exact)) / cfg.dx)
    assert_bounds("solitary-beach/gauge", {"surface_error_over_dx": err}, "both")
    u_exact = solitary_eta(x[:, 0], 0.0, H, cfg.depth, xc) * math.sqrt(cfg.g / cfg.depth)
    np.testing.assert_allclose(sc.pa.v[f, 0], u_exact, rtol=1e-12)
    # the water's volume is the still water plus the wave's, integral of eta = 2 H / k
    dry = fl.build(dataclasses.replace(spec, solitary=None, depth=None), cfg).pa
    extra = vol.sum() - float(np.sum(dry.m[dry.kind == 0] / dry.rho[dry.kind == 0]))
    assert extra == pytest.approx(2 * H / wave_number(H, cfg.depth), rel=0.02)


@pytest.mark.parametrize("depth, dx", [(0.218, 0.02), (0.218, 0.015), (0.218, 0.03), (0.15, 0.01)])
def test_still_water_fills_the_column_to_the_bed(depth, dx):
    """The lattice water reaches down to dz/2 over a flat bed and holds depth / dz rows whether dz comes
    out under or over dx (dz = depth / round(depth / dx)): BP5's 0.218 m at dx = 0.02 has dz = 0.0198 < dx,
    and a clearance of dx/2 dropped its bottom row (the water then fell a row at the start)."""
    spec = fl.FlumeSpec(bed=np.array([[0.0, 0.0], [1.0, 0.0]]), level=depth).resolve(dx, 1.5 * dx)
    pts, dz, _, _ = fl.fluid_lattice(spec, dx)
    column = pts[np.isclose(pts[:, 0], pts[0, 0])]
    assert column[:, 1].min() == pytest.approx(0.5 * dz, rel=1e-9)
    assert column.shape[0] == round(depth / dz)


@pytest.mark.parametrize("cot, dx", [(19.85, 0.01), (15.0, 0.025), (4.0, 0.02)])
def test_still_water_tiles_a_slope(cot, dx):
    """water_layout=bed-fitted: over a plane beach each column holds round(D / dz) rows D / n apart, the lowest
    half a row above the bed, and the cells hold the site's water but for the shoreline's wedge under dz/2
    (dz^2 cot / 8).  The lattice keeps its rows half a row clear of the slope, so it holds about dz/2 x the
    slope's wet length less: that water, 3-7 mm of level on BP4 and a 1:15 beach site, fell at the start and
    ran off the beach as a long hollow that met the wave."""
    depth, flat = 0.3, 1.0
    bed = np.array([[0.0, 0.0], [flat, 0.0], [flat + 2 * depth * cot, 2 * depth]])
    spec = fl.FlumeSpec(bed=bed, level=depth).resolve(dx, 1.5 * dx)
    wet = flat + depth * cot   # the shoreline
    water = depth * flat + 0.5 * depth * depth * cot
    fitted, dz, dxc, heights = fl.fluid_lattice(spec, dx, "bed-fitted")
    assert dxc == dx
    wedge = dz**2 * cot / 8
    assert np.sum(dxc * heights) == pytest.approx(water - wedge, abs=0.1 * wedge + dx * dz)
    x0 = fitted[:, 0].min()
    col = np.isclose(fitted[:, 0], x0 + dx * round((flat + 0.5 * depth * cot - x0) / dx))   # mid-slope
    zb = (fitted[col, 0][0] - flat) / cot
    D = depth - zb
    n = round(D / dz)
    assert col.sum() == n
    np.testing.assert_allclose(np.sort(fitted[col, 1]), zb + (np.arange(n) + 0.5) * D / n, rtol=0, atol=1e-12)
    np.testing.assert_allclose(heights[col], D / n, rtol=1e-12)
    assert fitted[:, 0].max() < wet
    lattice, _, _, h_l = fl.fluid_lattice(spec, dx, "lattice")
    missing = water - np.sum(dxc * h_l)
    assert missing == pytest.approx(0.5 * dz * depth * math.hypot(1.0, cot), rel=0.25)
    # on the flat part the two layouts are the same
    flat_f = fitted[fitted[:, 0] < flat - dx]
    flat_l = lattice[lattice[:, 0] < flat - dx]
    np.testing.assert_allclose(flat_f[np.lexsort(flat_f.T)], flat_l[np.lexsort(flat_l.T)], atol=1e-12)


@pytest.mark.parametrize("dx", [0.02, 0.013])
def test_bed_fitted_water_keeps_the_lattice_on_a_steep_face(dx):
    """Over a face steeper than 1:2 a fitted column would lose its lowest rows to the half-row clearance; it
    keeps the lattice's rows there, so it never holds less water than the lattice (a 1:1 face: 0.63 mm of
    level left out at dx = 0.02 by both, the fitted columns alone 1.13 mm) and nothing comes nearer the bed."""
    bed = np.array([[0.0, -0.2], [3.0, -0.2], [3.4, 0.2], [4.0, 0.2]])
    spec = fl.FlumeSpec(bed=bed, level=0.0).resolve(dx, 2 * dx)
    fitted, _, dxc, h_f = fl.fluid_lattice(spec, dx, "bed-fitted")
    lattice, _, _, h_l = fl.fluid_lattice(spec, dx, "lattice")
    assert np.sum(dxc * h_f) >= np.sum(dxc * h_l) * (1 - 1e-12)
    assert np.min(fl.polyline_distance(fitted, spec.bed) / np.minimum(dxc, h_f)) >= 0.5 * (1 - 1e-9)


@pytest.mark.parametrize("case", [sb, cb, tb])
def test_bed_fitted_water_needs_a_polyline_bed(case):
    """A lattice staircase bed and bed-fitted water would overlap: refused in one line before computing, by
    each flume case's check (what --set goes through) and by the flume's build."""
    cfg = dataclasses.replace(case.Config.quick(), bed_particles="lattice", water_layout="bed-fitted")
    with pytest.raises(ConfigError, match="^parameter 'water_layout' .*bed_particles=polyline[^\n]*$"):
        validate(cfg)
    validate(dataclasses.replace(cfg, water_layout="lattice"))
    if case is sb:
        spec, _ = sb.spec_of(cfg)
        with pytest.raises(ConfigError, match="water_layout"):
            fl.build(spec, cfg)


@pytest.mark.parametrize("length, dx", [(4.0, 0.0133), (3.99, 0.0133), (4.0, 0.02), (9.17, 0.03)])
def test_still_water_reaches_the_end_wall(length, dx):
    """Over a flat bed ending at the end wall, the columns stand dxc = L / round(L / dx) apart, the first and
    the last dxc/2 from the paddle's face and from the wall's, and the particles' volumes add up to the
    water's (until 2026-12-24 the columns were dx apart from the paddle and the last stood up to 1.5 dx from
    the wall: at L = 4 m, dx = 0.0133 the water fell into the gap, and the run-up on the wall read 16 % low)."""
    spec = fl.FlumeSpec(bed=np.array([[0.0, 0.0], [length, 0.0]]), level=0.2).resolve(dx, 1.5 * dx)
    pts, dz, dxc, _ = fl.fluid_lattice(spec, dx)
    assert dxc == pytest.approx(length / round(length / dx), rel=1e-12)
    assert pts[:, 0].min() == pytest.approx(0.5 * dxc) and pts[:, 0].max() == pytest.approx(length - 0.5 * dxc)
    assert pts.shape[0] * dxc * dz == pytest.approx(length * 0.2, rel=1e-9)
    # a user's vertical sea wall, given as a step of 1 cm in x: every row keeps its last column, dxc/2 from
    # the face's foot, and the columns fit the length to it
    step = fl.FlumeSpec(bed=np.array([[0.0, 0.0], [length, 0.0], [length + 0.01, 0.5], [length + 1.0, 0.5]]),
                        level=0.2).resolve(dx, 1.5 * dx)
    pts, dz, dxc, _ = fl.fluid_lattice(step, dx)
    assert dxc == pytest.approx(length / round(length / dx), rel=1e-12)
    assert pts.shape[0] == round(length / dx) * round(0.2 / dz)
    # a beach keeps the columns dx apart (the water ends where the bed meets the level, thinning to it)
    beach = fl.FlumeSpec(bed=np.array([[0.0, 0.0], [length, 0.0], [length + 2.0, 0.3]]), level=0.2).resolve(dx, 1.5 * dx)
    assert fl.fluid_lattice(beach, dx)[2] == dx


def test_wall_masses_continue_the_still_water():
    """With wall_masses=still-water, bed particles under still water carry the mass of the water at their
    depth, rho(rho0 g depth) dx^2 from the Tait equation (B = rho0 c0^2 / 7), as the fluid rows do; above the
    water rho0 dx^2.  The default keeps rho0 dx^2 (BP5 quick measured worse with still-water masses)."""
    ccfg = dataclasses.replace(cb.Config.quick(), wall_masses="still-water")
    sc = fl.build(cb.setup(ccfg).spec, ccfg)
    pa = sc.pa
    wall = (pa.kind != 0) & ~sc.paddle
    rho0_scene = fl.build(cb.setup(cb.Config.quick()).spec, cb.Config.quick()).pa   # the default
    assert np.all(rho0_scene.m[rho0_scene.kind != 0] == ccfg.rho0 * ccfg.dx**2)
    depth_w = sc.spec.level - pa.x[wall, 1]
    c0 = ccfg.c_factor * sc.spec.speed
    expect = ccfg.rho0 * (1.0 + 7.0 * ccfg.g * np.maximum(depth_w, 0.0) / c0**2) ** (1 / 7)
    np.testing.assert_allclose(pa.m[wall] / ccfg.dx**2, expect, rtol=1e-12)
    assert np.all(pa.m[wall][depth_w <= 0] == ccfg.rho0 * ccfg.dx**2)


def test_travel_time_ends_at_the_shoreline():
    """The default run length of a user's site sums long-wave travel times: a beach that reaches the
    still-water level before its end wall is dry beyond the shoreline, so the time ends there: flat run
    L / sqrt(g d) plus 2 L_s / sqrt(g d) over a plane slope L_s long (dry land counted at h = 1 mm added
    5 s here, until 2026-12-18)."""
    bed, d, g = np.array([[0.0, 0.0], [5.0, 0.0], [8.0, 0.4]]), 0.25, 9.81
    slope_len = 3.0 * d / 0.4
    exact = (5.0 - 0.3) / math.sqrt(g * d) + 2.0 * slope_len / math.sqrt(g * d)
    assert cb.travel_time(bed, d, 0.3, 8.0, g) == pytest.approx(exact, rel=0.03)


def test_shallow_and_dry_gauges_are_named_before_the_run(tmp_path):
    """A user's gauge in water under 2.5 spacings deep, or on dry land, is named with its depth before
    computing; the lab gauges at the default spacing are not."""
    bed = tmp_path / "bed.csv"
    bed.write_text("x,z\n0,0\n5,0\n8,0.4\n")
    paddle = tmp_path / "paddle.csv"
    paddle.write_text("t,x\n0,0.3\n1,0.35\n2,0.4\n")
    cfg = cb.Config(case="custom", bathymetry=str(bed), water_level=0.25, paddle=str(paddle),
                    gauges="2,6.2,6.5,7.2", dx=0.03)
    lines = cb.shallow_gauges(cb.setup(cfg).spec, cfg.dx)
    assert len(lines) == 2
    assert "x_6.5" in lines[0] and "0.05 m of still water, 1.7 dx" in lines[0]
    assert "x_7.2" in lines[1] and "dry land" in lines[1]
    assert cb.shallow_gauges(cb.setup(cb.Config(case="B")).spec, cb.Config().dx) == []


def test_a_wave_under_two_spacings_high_is_named_unresolved():
    """Case A's 8.5 mm wave at the quick dx = 0.04 spans 0.21 spacings: one warning line gives H/dx and the
    spacing that resolves it; case B's 57.6 mm wave at dx = 0.02 (2.9 spacings) gets none."""
    st = cb.setup(cb.Config(case="A", dx=0.04))
    line = fl.unresolved_wave(st.H_over_d * st.depth, 0.04)
    assert "0.21 spacings high" in line and "dx <= 0.00142 m" in line, line
    st = cb.setup(cb.Config(case="B", dx=0.02))
    assert st.depth == pytest.approx(0.218) and fl.unresolved_wave(st.H_over_d * st.depth, 0.02) == ""


def test_custom_paddle_wave_height_from_its_stroke():
    """A user's paddle file gives the wave height that sets c0 from its fastest stroke (the shallow-water
    simple wave of cb.piston_height): the lab's files, read as custom paddles, give H/d between what the
    lab measured and what its paddle was programmed for (bp5_runup.csv), within 5 %: B 0.267 (0.264 /
    0.30; the linear U / sqrt(g d) 0.250), A 0.052 (0.039 / 0.05)."""
    runup = pd.read_csv(cb._lab_file("bp5_runup.csv"), comment="#").set_index("case")
    for case in ("A", "B"):
        st = cb.setup(cb.Config(case="custom", paddle=cb._lab_file(f"bp5_paddle_{case}.csv")))
        lo, hi = sorted(runup.loc[case, ["actual_H_over_d", "target_H_over_d"]])
        assert 0.95 * lo <= st.H_over_d <= 1.05 * hi, (case, st.H_over_d, lo, hi)


def test_first_peak_is_the_incident_crest():
    """A record with an incident crest and a reflected one as high (BP5's G10): the first crest is read,
    not whichever the maximum lands on; a lower first bump (under half the maximum) and a one-sample
    spike over half of it are passed over."""
    t = np.linspace(0.0, 10.0, 1001)
    eta = 0.01 * np.exp(-((t - 1.0) / 0.2) ** 2) + 0.05 * np.exp(-((t - 4.0) / 0.3) ** 2) \
        + 0.05 * np.exp(-((t - 6.0) / 0.3) ** 2)
    eta[600] += 1e-6   # the reflected crest the higher by a hair
    eta[200] = 0.04    # a one-sample spike before the wave (a particle thrown up over a shallow gauge)
    p, tp = fl.first_peak(t, eta)
    assert tp == pytest.approx(4.0, abs=0.011) and p == pytest.approx(0.05, rel=1e-3)
    assert fl.peak(t, eta)[1] == pytest.approx(6.0)


def test_clipped_crest_tells_a_gauge_at_the_top_of_its_range_from_a_broad_crest():
    """fl.clipped_crest: a sech^2 crest cut flat at 80 % of its height (its flanks meet above the plateau) is
    flagged, with the plateau's level and times; a broad crest quantized to 3 % of its height (held for
    several samples, each step one quantum) is not, nor are the lab's case A records; case B's lab G10 (a
    steep wave entering and leaving its plateau in 16-22 % steps) is, at 0.0533 m on both its incident and
    its reflected crest, and no other case B gauge is."""
    t = np.round(np.arange(0.0, 10.0, 0.05), 6)
    eta = 0.05 / np.cosh((t - 5.0) / 0.4) ** 2
    cut = np.minimum(eta, 0.04)
    level, ta, tb = fl.clipped_crest(t, cut, fl.first_peak(t, cut)[1])
    flat = t[cut == 0.04]
    assert level == 0.04 and (ta, tb) == (flat[0], flat[-1]) and tb - ta >= 0.1
    # a broad crest cut as gently (steps of 4.5 % into the plateau): found by its flanks' parabola
    gentle = np.minimum(0.05 / np.cosh((t - 5.0) / 1.0) ** 2, 0.04)
    k = np.flatnonzero(gentle == 0.04)
    assert (0.04 - gentle[k[0] - 1]) / 0.04 < fl.CLIP_STEP
    assert fl.clipped_crest(t, gentle, fl.first_peak(t, gentle)[1])[0] == 0.04
    broad = 0.05 / np.cosh((t - 5.0) / 1.5) ** 2
    quantized = np.round(broad / 0.0015) * 0.0015
    assert np.count_nonzero(quantized == quantized.max()) >= fl.CLIP_SAMPLES
    assert fl.clipped_crest(t, quantized, fl.first_peak(t, quantized)[1]) is None
    assert fl.clipped_crest(t, eta, fl.first_peak(t, eta)[1]) is None
    for case in ("A", "B"):
        lab = cb.load(f"bp5_gauges_{case}.csv")
        flagged = {}
        for name in lab.columns[1:]:
            for t_crest in (fl.first_peak(lab.t, lab[name])[1], fl.peak(lab.t, lab[name])[1]):
                clip = fl.clipped_crest(lab.t, lab[name], t_crest)
                if clip:
                    flagged.setdefault(name, set()).add(clip)
        if case == "A":
            assert flagged == {}
        else:
            assert list(flagged) == ["G10"]
            (level, ta, tb), = flagged["G10"]
            assert level == pytest.approx(0.05334, abs=1e-5) and (ta, tb) == pytest.approx((275.75, 275.9))
            # the reflected crest, 0.75 s later, on the same ceiling
            level, ta, tb = fl.clipped_crest(lab.t, lab.G10, 276.6)
            assert level == pytest.approx(0.05334, abs=1e-5) and (ta, tb) == pytest.approx((276.5, 276.8))


def test_lab_comparison_reads_a_clipped_lab_crest_as_a_lower_bound():
    """Case B's lab G10 is clipped at 0.0533 m (275.75-275.9 s): an SPH crest above it has no peak error
    and one 10 % under it has 0.1; an SPH crest inside the plateau has no arrival error, one 0.1 s after
    its end 0.1 s; the strict mean leaves G10 out."""
    lab = cb.load("bp5_gauges_B.csv")
    sph = lab.rename(columns={"t": "t_clock"}).assign(wall=0.0)
    tall = 0.07 / np.cosh((sph.t_clock - 275.8) / 0.12) ** 2
    m, _ = cb.lab_comparison("B", sph.assign(G10=tall))
    assert m["gauge_lab_clipped_G10"] == pytest.approx(0.05334, abs=1e-5)
    assert m["gauge_peak_rel_error_G10"] == 0.0 and m["gauge_arrival_error_G10"] == 0.0
    assert m["gauge_peak_over_clip_G10"] == pytest.approx(0.07 / m["gauge_lab_clipped_G10"] - 1, rel=1e-3)
    low = 0.9 * m["gauge_lab_clipped_G10"] / np.cosh((sph.t_clock - 276.0) / 0.12) ** 2
    m, _ = cb.lab_comparison("B", sph.assign(G10=low))
    assert m["gauge_peak_rel_error_G10"] == pytest.approx(0.1, rel=1e-6)
    assert m["gauge_arrival_error_G10"] == pytest.approx(0.1)
    assert m["gauge_peak_rel_error_mean"] == pytest.approx(0.1 / 6)
    assert m["gauge_peak_rel_error_mean_unclipped"] == 0.0
    assert "gauge_lab_clipped_G9" not in m


def test_fast_flow_warns_when_c0_is_under_ten_times_the_fastest_particle():
    """fl.fast_flow: c0 = 10 m/s and a particle at 1.4 m/s (7.1 x, BP5's jet at dx = 5 mm) gives one line
    naming the speed, its time and the c_factor that restores 10 x; at 0.9 m/s (11 x) nothing."""
    t = np.linspace(0.0, 2.0, 21)
    speed = 0.5 + 0.9 * np.exp(-((t - 1.2) / 0.2) ** 2)
    line = fl.fast_flow(10.0, t, speed, "c_factor", 10.0)
    assert "1.4 m/s at t = 1.2 s" in line and "7.1 x" in line and "--set c_factor=14 " in line
    assert fl.fast_flow(10.0, t, speed * 0.9 / 1.4, "c_factor", 10.0) == ""
    assert fl.fast_flow(10.0, t, np.full_like(t, np.nan), "c0", 10.0) == ""


def test_wall_runup_reads_the_sheet_not_a_drop_left_on_the_face():
    """fl.wall_runup: a sheet 0.12 m up a wall face, a spacing apart, and one drop 0.3 m up (as one stayed in
    BP5 case B runs with c_factor = 13): with the support as reach the sheet reads its top, 0.12 m plus half
    a spacing, and the top reads the drop; without a reach both read the drop; a drop within the support of
    the sheet is part of it; no water there: NaN."""
    dx, h = 0.01, 0.02
    z = np.arange(0.0, 0.12 + 1e-9, dx)
    sheet = np.column_stack([np.full_like(z, 9.995), z])
    drop = np.array([[9.99, 0.30]])
    x = np.vstack([sheet, drop, [[5.0, 0.5]]])   # and a particle far from the face
    assert fl.wall_runup(x, 9.98, 10.0, dx, 2.0 * h) == pytest.approx((0.125, 0.305))
    assert fl.wall_runup(x, 9.98, 10.0, dx)[0] == pytest.approx(0.305)
    near = np.vstack([sheet, [[9.99, 0.12 + 0.9 * 2.0 * h]]])
    assert fl.wall_runup(near, 9.98, 10.0, dx, 2.0 * h)[0] == pytest.approx(0.12 + 0.9 * 2.0 * h + 0.005)
    assert all(math.isnan(v) for v in fl.wall_runup(x, 11.0, 12.0, dx, 2.0 * h))


def test_wall_film_measures_the_water_against_the_face():
    """fl.wall_film on a lattice: water 3 dx thick against a face at x = 10 from the still water (z = 0.2) to
    0.1 m above it, then one column whose particles stand 2 dx apart (a stretching sheet) to 0.2 m, and a
    block further seaward than FILM_WIDTH dx that does not count: each bin 2 dx high reads the volume over
    its height, 3 dx then 0.5 dx; the sheet's top 4 dx read by film_top_thickness: 0.5 dx; above the
    top, nothing."""
    dx, level = 0.01, 0.2
    zs = level + dx * (np.arange(10) + 0.5)                               # 10 rows up to 0.1 m above still water
    body = np.array([[10.0 - dx * (i + 0.5), z] for i in range(3) for z in zs])
    column = np.array([[10.0 - 0.5 * dx, level + 0.1 + dx * (2 * k + 0.5)] for k in range(5)])
    far = np.array([[10.0 - (fl.FILM_WIDTH + 2 + i) * dx, level + 0.05] for i in range(4)])
    x = np.vstack([body, column, far])
    film = fl.wall_film(x, np.full(len(x), dx * dx), 10.0, level, dx, 0.2)
    assert list(film.columns) == ["z", "thickness", "thickness_over_dx"]
    assert film.z.iloc[0] == pytest.approx(dx) and np.allclose(np.diff(film.z), 2 * dx)
    low, high = film[film.z < 0.1], film[(film.z > 0.1) & (film.z < 0.2)]
    assert np.allclose(low.thickness_over_dx, 3.0) and np.allclose(high.thickness_over_dx, 0.5)
    assert np.allclose(film[film.z > 0.2].thickness, 0.0)
    assert fl.film_top_thickness(film, 0.2, dx) == pytest.approx(0.5 * dx)
    assert math.isnan(fl.film_top_thickness(film.iloc[:0], 0.2, dx))


def test_solitary_velocity_carries_the_wave_mass_flux():
    """u = c eta/(d + eta): (d + eta) u = c eta, the flux of a permanent wave moving at c; the long-wave
    u = eta sqrt(g/d) exceeds it at the crest by a factor sqrt(1 + H/d) (14 % at H/d = 0.3)."""
    from reference.solitary import long_wave_velocity, solitary_velocity

    H, d, g = 0.045, 0.15, 9.81
    eta = np.linspace(0.0, H, 7)
    u = solitary_velocity(eta, H, d, g)
    np.testing.assert_allclose((d + eta) * u, celerity(H, d, g) * eta, rtol=1e-12)
    assert long_wave_velocity(H, d, g) / u[-1] == pytest.approx(math.sqrt(1.0 + H / d), rel=1e-12)


def test_crest_reader_on_a_noisy_crest():
    """solitary_beach.crest_x, the crest of crests.csv and crest_lead_sgn_over_d: on BP4's H/d = 0.3 wave
    sampled every 0.1 d, as the case's profiles are, with particle-like noise (sigma 0.005 d, 50 seeded
    draws) the centroid of the top finds the crest where the highest sample strays (bound: thresholds.toml,
    solitary-beach/crest reader)."""
    rng = np.random.default_rng(1)
    x = np.round(np.arange(0.0, 20.0, 0.1), 6)
    worst = worst_argmax = 0.0
    for _ in range(50):
        xc = rng.uniform(3.0, 15.0)
        eta = 0.3 / np.cosh(math.sqrt(0.75 * 0.3) * (x - xc)) ** 2 + rng.normal(0.0, 0.005, x.size)
        worst = max(worst, abs(sb.crest_x(x, eta, 1.0) - xc))
        worst_argmax = max(worst_argmax, abs(float(x[np.argmax(eta)]) - xc))
    assert worst < worst_argmax
    assert math.isnan(sb.crest_x(x, np.exp(x / 5.0), 1.0))   # highest at the profile's end: still beyond it
    assert_bounds("solitary-beach/crest reader", {"crest_error_over_d": worst})


def test_scene_preview_without_running():
    for mod in (sb, cb, tb):
        pv = mod.scene_preview(mod.Config())
        assert {"bed", "level", "water", "gauges", "paddle_x", "wall_x"} <= set(pv)
        bed = np.array(pv["bed"])
        assert np.all(np.diff(bed[:, 0]) >= 0)
        water = np.array(pv["water"])
        assert water[:, 1].max() == pytest.approx(pv["level"])


# ---------------------------------------------------------------------------- quick runs (CI)
@pytest.fixture(scope="module")
def bp4_quick():
    return sb.run(sb.Config.quick(), progress=False)


@pytest.fixture(scope="module")
def bp5_quick():
    return cb.run(cb.Config.quick(), progress=False)


@pytest.mark.slow
def test_solitary_beach_quick(bp4_quick):
    r = bp4_quick
    assert r.status == "ok", r.reason
    assert_bounds(sb.NAME, r.metrics)
    prof, shore = r.series["profiles.csv"], r.series["shoreline.csv"]
    assert list(prof.columns[:3]) == ["t_over_T", "x_over_d", "eta_over_d"]
    assert list(shore.columns[:3]) == ["t_over_T", "x_over_d", "runup_over_d"]
    assert {15.0, 20.0, 25.0, 30.0} <= set(prof.t_over_T)
    assert shore.runup_over_d.iloc[0] == 0.0   # run-up is measured from the rest shoreline


@pytest.mark.slow
def test_composite_beach_quick(bp5_quick):
    r = bp5_quick
    assert r.status == "ok", r.reason
    assert_bounds(cb.NAME, r.metrics)
    g = r.series["gauges.csv"]
    assert list(g.columns) == ["t", "G4A", "G4B", "G4C", "G5", "G6", "G7", "G8", "G9", "G10", "wall"]
    assert g.t.iloc[0] == pytest.approx(258.0)   # the paddle file's clock (it moves 1.1 s after its first row)
    assert_still_water_zeroed(r, t_move=259.1)   # the lab paddle's first move


def assert_still_water_zeroed(r, t_move):
    """Still water before the wave maker moves (``t_move`` on the run's clock): every gauge reads its zero
    there (gauge_zero=still), and that zero, the settled surface, lies from 0.5 dx below the nominal level
    to 0.05 dx above it (measured -0.15 to -0.25 dx in 3 dx of water or more, cb.STILL_TIME's comment; the
    quick stroke's G9, in 2.9 dx, -0.43 dx)."""
    g, dx = r.series["gauges.csv"], r.params["dx"]
    still = g[(g.t >= t_move - cb.ZERO_WINDOW - 1e-9) & (g.t <= t_move + 1e-9)].iloc[:, 1:-1].to_numpy(dtype=float)
    assert still.shape[0] >= 5
    assert np.abs(still.mean(axis=0)).max() < 1e-12
    rest = {k: r.metrics[f"gauge_rest_{k}"] for k in g.columns[1:-1]}
    assert all(-0.5 * dx < v < 0.05 * dx for v in rest.values()), rest


# CI's share of the quick runs (the full quick runs above take 2-6 min on 2 cores: slow suite)
SB_SHORT_T_OVER_T = 15.0   # to the lab's first profile time


def bp4_short_run(**kw):
    cfg = dataclasses.replace(sb.Config.quick(), **kw)
    return sb.run(dataclasses.replace(cfg, t_end=SB_SHORT_T_OVER_T * cfg.T), progress=False)


@pytest.fixture(scope="module")
def bp4_short():
    return bp4_short_run()


def test_solitary_beach_quick_short(bp4_short):
    """The quick spacing to t/T = 15, the lab's first profile: that profile against the lab's, mass and
    the speed margin (bounds: thresholds.toml, solitary-beach[t_end=15T])."""
    r = bp4_short
    assert r.status == "ok", r.reason
    assert_bounds(f"{sb.NAME}[t_end=15T]", r.metrics)
    prof = r.series["profiles.csv"]
    assert set(prof.t_over_T) == {5.0, 10.0, 15.0}
    # the dispersive reference up to breaking (its t_break is bounded in thresholds.toml): a crest every whole T
    crests = r.series["crests.csv"]
    assert list(crests.columns) == ["t_over_T", "x_sph_over_d", "eta_sph_over_d", "x_sgn_over_d", "eta_sgn_over_d"]
    assert crests.x_sgn_over_d.notna().sum() == math.floor(r.metrics["sgn_t_break_over_T"])


def bp4_still_zero(cfg, x_over_d) -> np.ndarray:
    """BP4's settled still-water zero (sb.rest_readings) at profile points x/d from the shoreline, in spacings."""
    spec, _ = sb.spec_of(cfg)
    spec.gauges = {f"p{k}": float(cfg.geometry()["x_shore"] - x * cfg.depth) for k, x in enumerate(x_over_d)}
    rest, out = sb.rest_readings(spec, cfg)
    assert out.status == "ok", out.reason
    return rest / cfg.dx


def test_solitary_beach_profiles_are_zeroed_on_the_settled_still_water(bp4_short):
    """gauge_zero=still (the default): each profile point is zeroed on its reading in a companion run of the
    same flume without the wave (sb.rest_readings), as composite-beach zeroes its gauges.  With the still water
    in bed-fitted columns (the default since 2026-12-24 session 23) that zero, where the water is at least
    0.5 d deep, stays at the nominal level (bounds: thresholds.toml, solitary-beach[still water zero]; measured
    -0.009 to +0.011 dx at the quick dx), and the still water ahead of the wave reads 0 at t/T = 5.  Laid on the
    lattice (water_layout=lattice) the same water sinks 0.10-0.21 dx there (solitary-beach[still water,
    water_layout=lattice]: measured -0.159 dx mean): it falls into the gap the lattice leaves over the slope, so
    that a companion run that does not measure its water fails there.  Dry points keep 0."""
    from conftest import assert_bounds

    r = bp4_short
    rest, dx, d = r.series["rest.csv"], r.params["dx"], r.params["depth"]
    assert r.params["gauge_zero"] == "still" and r.params["water_layout"] == "bed-fitted"
    deep = rest.x_over_d >= 10.0
    v = rest.rest_over_d[deep].to_numpy() * d / dx
    assert deep.sum() > 50
    assert (rest.rest_over_d[rest.x_over_d < -0.5] == 0.0).all()   # the dry beach
    wet = (rest.x_over_d >= 0.0) & (rest.rest_over_d != 0.0)
    assert r.metrics["profile_rest_mean_over_d"] == pytest.approx(rest.rest_over_d[wet].mean(), rel=1e-9)
    # at t/T = 5 the water at x/d 3..9 is still (the wave's front 0.002 d high at x/d = 10) and reads 0
    # (measured: 0.010 dx at most)
    prof = r.series["profiles.csv"]
    ahead = prof[(prof.t_over_T == 5.0) & prof.x_over_d.between(3.0, 9.0)].eta_over_d
    assert_bounds(f"{sb.NAME}[still water zero]", {"rest_min_over_dx": float(v.min()), "rest_max_over_dx": float(v.max()),
                                                   "ahead_max_over_dx": float(ahead.abs().max()) * d / dx})
    # the lattice's still water, measured by the same companion run, sinks
    zero = bp4_still_zero(dataclasses.replace(sb.Config.quick(), water_layout="lattice"),
                          rest.x_over_d[deep].to_numpy())
    assert_bounds(f"{sb.NAME}[still water zero, water_layout=lattice]", {"rest_mean_over_dx": float(zero.mean())})


def test_solitary_beach_is_froude_similar(bp4_short):
    """BP4's task (c), the code's scalability in d: the same flume at twice the depth and twice the spacing
    (d/dx, H/d, slope, Cf, c0/sqrt(g d) all kept) is the same flow in d and T = sqrt(d/g): profiles and
    shoreline in x/d, eta/d, t/T agree to rounding, and speeds scale as sqrt(d).  No dimensional constant
    (a viscosity, a tolerance in metres) hides in the scene or its readers.  Measured 2026-12-21 session 13
    at the default d/dx = 15 to t/T = 45: R/d 0.549958018 at both d = 0.15 and 0.3 m, max speed ratio
    1.41421 (bound: thresholds.toml)."""
    from conftest import assert_bounds

    r = bp4_short_run(depth=0.3, dx=0.04)
    assert r.status == "ok", r.reason
    a, b = bp4_short.series, r.series
    dev = max(float(np.abs(a["profiles.csv"].eta_over_d - b["profiles.csv"].eta_over_d).max()),
              float(np.abs(a["shoreline.csv"].runup_over_d - b["shoreline.csv"].runup_over_d).max()))
    speed = r.metrics["max_speed"] / bp4_short.metrics["max_speed"] / math.sqrt(2.0)
    assert r.n_steps == bp4_short.n_steps
    assert_bounds(f"{sb.NAME}[Froude similarity]", {"similarity_deviation_over_d": dev,
                                                     "speed_scaling_error": abs(speed - 1.0)})


STILL_T_OVER_T = 3.0   # the wave (crest 15 d offshore of the shoreline) is still far from the beach


def test_runup_readers_read_zero_on_still_water():
    """Both run-up readers (the colour contact line and the tongue tip) read zero while the water at the
    beach is still, at a depth and H/d the defaults were not tuned to (d = 0.2 m, H/d = 0.15, the quick
    spacing): each is measured from its own rest position (the particles' water ends about a spacing
    below the still-water shoreline).  Bound: thresholds.toml, solitary-beach[still water]."""
    cfg = dataclasses.replace(sb.Config.quick(), H_over_d=0.15, depth=0.2)
    r = sb.run(dataclasses.replace(cfg, t_end=STILL_T_OVER_T * cfg.T), progress=False)
    assert r.status == "ok", r.reason
    shore = r.series["shoreline.csv"]
    assert shore.t_over_T.iloc[-1] == pytest.approx(STILL_T_OVER_T)
    assert_bounds(f"{sb.NAME}[still water]", {"still_runup_over_d": float(shore.runup_over_d.abs().max()),
                                              "still_runup_tip_over_d": float(shore.runup_tip_over_d.abs().max())})


@pytest.mark.parametrize("case", ["A", "B"])
def test_lab_comparison_reads_the_lab_as_exact_and_a_short_run_as_nan(case):
    """cb.lab_comparison on the lab's own records (as if SPH had read them): every peak and arrival error 0;
    on a still-water record that ends at 265.2 s, before any lab crest (the records start at 265.05 s):
    NaN errors and no exception (this divided by G10's zero crest, 2026-12-20)."""
    lab = cb.load(f"bp5_gauges_{case}.csv")
    exact = lab.rename(columns={"t": "t_clock"}).assign(wall=float(cb.bp5_runup(case)["R"]))
    m, _ = cb.lab_comparison(case, exact)
    assert m["gauge_peak_rel_error_mean"] == 0.0 and m["gauge_arrival_error_max"] == 0.0
    assert m["runup_rel_error"] == pytest.approx(0.0)
    t = np.arange(258.0, 265.2 + 1e-9, 0.05)
    still = pd.DataFrame({"t_clock": t, **{k: np.zeros_like(t) for k in cb.LAB_GAUGES}, "wall": np.zeros_like(t)})
    m, _ = cb.lab_comparison(case, still)
    assert all(math.isnan(m[k]) for k in ("gauge_peak_rel_error_mean", "gauge_arrival_error_max",
                                          "gauge_arrival_shift_mean", "runup_rel_error"))


def test_lab_comparison_passes_over_still_water_sloshing_before_the_wave():
    """A crest-high bump over a gauge more than cb.ARRIVAL_WINDOW before the lab's crest (the still water
    sloshing at a coarse spacing: CI's quick BP5 at dx = 0.04 read G9's 13 s early, arrival error 7.25 s) is
    not read as the wave: the SPH record's incident crest is searched from the window's start, so a record
    that is the lab's, 0.2 s late, with such a bump reads 0.2 s at every gauge and the peaks exact."""
    lab = cb.load("bp5_gauges_A.csv")
    sph = lab.rename(columns={"t": "t_clock"}).assign(wall=0.0)
    sph["t_clock"] = sph.t_clock + 0.2
    # 4 samples at 0.8 x the crest, 8 s before the lab's G9 crest at 279.1 s
    bumped = sph.G9 + np.where(np.abs(sph.t_clock - 271.1) < 0.09, 0.8 * lab.G9.max(), 0.0)
    m, _ = cb.lab_comparison("A", sph.assign(G9=bumped))
    assert m["gauge_arrival_error_G9"] == pytest.approx(0.2) and m["gauge_arrival_error_max"] == pytest.approx(0.2)
    assert m["gauge_peak_rel_error_G9"] == pytest.approx(0.0, abs=1e-12)


def test_composite_beach_quick_stroke():
    """The quick configuration through the paddle's stroke (run start + 3.5 s, past the peak paddle speed
    at + 3.25 s; the wave itself reaches G4A about 7 s later, in the slow test above): the gauge columns
    and clock, still water at the start, the water at the paddle face moving with it, and mass."""
    cfg = cb.Config.quick()
    st = cb.setup(cfg)
    t0 = st.spec.t_clock                               # the paddle file's first row
    r = cb.run(dataclasses.replace(cfg, t_end=t0 + 3.5), progress=False)
    assert r.status == "ok", r.reason
    g = r.series["gauges.csv"]
    assert list(g.columns) == ["t", "G4A", "G4B", "G4C", "G5", "G6", "G7", "G8", "G9", "G10", "wall"]
    assert g.t.iloc[0] == pytest.approx(t0) and g.t.iloc[-1] == pytest.approx(t0 + 3.5)
    assert_still_water_zeroed(r, t_move=t0 + st.t_move)
    u_paddle = max(abs(st.spec.wave.velocity(s)) for s in np.linspace(0.0, 3.5, 351))
    assert r.metrics["max_speed"] >= 0.9 * u_paddle
    both = [v for v in check(cb.NAME, r.metrics, "quick") if v.bound.mode == "both"]
    assert both and not failures(both), "; ".join(v.line() for v in failures(both))
    # it ends before the lab's records (from 265.05 s): the shallow-water comparison has nothing to compare
    assert "nswe_gauges.csv" not in r.series and math.isnan(r.metrics["nswe_wall_runup_max"])


def test_sea_wall_is_the_highest_ground_with_lower_ground_behind():
    """fl.sea_wall: a dike's top above the still water with a polder (or dry land) behind it is a crest, and so
    is the seaward edge of level land at the top running on to the end wall (all of it behind the crest); a
    beach rising to the end wall, or a bed under water, is not."""
    dike = np.array([[0.0, -0.2], [1.5, -0.2], [2.0, 0.05], [2.1, 0.05], [2.2, -0.05], [3.0, -0.05]])
    assert fl.sea_wall(dike, 0.0) == (2.0, 2.1)
    assert fl.sea_wall(dike, 0.05) is None                                   # its top under (at) the sea
    assert fl.sea_wall(np.array([[0.0, -0.3], [5.0, -0.3], [8.0, 0.2]]), 0.0) is None       # a beach
    assert fl.sea_wall(np.array([[0.0, -0.3], [5.0, 0.1], [7.0, 0.1]]), 0.0) == (5.0, 5.0)  # level land
    assert fl.sea_wall(np.array([[0.0, -0.3], [5.0, 0.1], [6.0, 0.1], [7.0, 0.1]]), 0.0) == (5.0, 5.0)
    assert fl.sea_wall(np.array([[0.0, -0.3], [5.0, 0.1], [7.0, 0.1]]), 0.1) is None        # level with the sea
    assert fl.sea_wall(np.array([[0.0, -0.3], [2.0, 0.3], [3.0, 0.0], [4.0, 0.2]]), 0.0) == (2.0, 2.0)


def _sea_wall_site(tmp_path, crest: float, land: str = "polder"):
    """0.2 m of water over 1.5 m, a 1:2 dike face to ``crest`` above the sea, then to the end wall 1.1 m on:
    ``land`` "polder", 0.1 m of top and land 0.05 m below the sea behind it, or "level", land level with the
    crest; a paddle pushing 0.2 m in 0.8 s (it displaces 0.04 m^2)."""
    x_top = 1.5 + 2.0 * (0.2 + crest)
    behind = (((x_top + 0.1, crest), (x_top + 0.2, -0.05), (x_top + 1.1, -0.05)) if land == "polder"
              else ((x_top + 1.1, crest),))
    (tmp_path / "bed.csv").write_text("x,z\n" + "\n".join(f"{x:g},{z:g}" for x, z in (
        (0.0, -0.2), (1.5, -0.2), (x_top, crest), *behind)))
    t = np.arange(0.0, 2.0, 0.02)
    s = np.where(t < 0.8, 0.1 * (1.0 - np.cos(np.pi * t / 0.8)), 0.2)
    (tmp_path / "paddle.csv").write_text("t,x\n" + "\n".join(f"{a:g},{b:g}" for a, b in zip(t, s)))
    return dataclasses.replace(cb.Config(), case="custom", bathymetry=str(tmp_path / "bed.csv"), water_level=0.0,
                               paddle=str(tmp_path / "paddle.csv"), gauges="0.75", dx=0.025, t_end=2.6)


@pytest.mark.parametrize("crest,land", [(0.02, "polder"), (0.25, "polder"), (0.02, "level")])
def test_a_users_sea_wall_counts_what_passes_its_crest(tmp_path, crest, land):
    """A user's site with a dike and a polder behind it, or land level with its crest (composite-beach,
    case=custom): the water that passes the crest, against the volume the paddle displaced (0.04 m^2; the sea
    keeps its still level on average, so no more can go over), and none over a crest the wave does not reach;
    the highest water on the face above the crest that is overtopped, below the one that is not
    (thresholds.toml, composite-beach[sea wall crest=...]; until 2026-12-24 level land got no overtopping)."""
    r = cb.run(_sea_wall_site(tmp_path, crest, land), progress=False)
    assert r.status == "ok", r.reason
    over = r.series["overtopping.csv"]
    assert list(over.columns) == ["t", "overtopped_volume", "landed_volume", "discharge"]
    assert (np.diff(over.overtopped_volume) >= 0).all()          # each particle counts once
    assert (over.landed_volume <= over.overtopped_volume + 1e-12).all()
    assert r.metrics["crest_z"] == pytest.approx(crest)
    m = dict(r.metrics, overtopped_over_displaced=r.metrics["overtopped_volume"] / (0.2 * 0.2))
    if land == "level":   # all the level land lies behind the crest's seaward edge, the end wall dry
        assert r.metrics["crest_x"] == pytest.approx(1.5 + 2.0 * (0.2 + crest))
        assert over.landed_volume.iloc[-1] > 0.0
    assert_bounds(f"{cb.NAME}[sea wall crest={crest:g}{' land=level' if land == 'level' else ''}]", m)


@pytest.mark.parametrize("H, length, gauges, runup, wave, key", [
    (0.04, 4.0, (1, 2, 3), True, "boussinesq", "wave_maker=solitary"),   # Goring's own, session 21's bounds
    (0.04, 4.0, (1, 2, 3), True, "rayleigh", "wave_maker=solitary piston_wave=rayleigh"),
    (0.1, 6.0, (1, 2, 3, 4, 5), False, "rayleigh", "wave_maker=solitary H/d=0.5")])
def test_a_solitary_wave_made_on_a_users_bed(tmp_path, H, length, gauges, runup, wave, key):
    """wave_maker=solitary on a user's bed (flat, 0.2 m under the still water, dx = 0.02): the piston at the
    bed's first x makes the wave asked for, its crest at each gauge H high and passing at the piston's
    t0 + x / c (the crest at x = c (t - t0) from the paddle's rest face).  At H/d = 0.2 the wall reflects it
    as high as Su & Mirie's third-order theory; at H/d = 0.5 (beyond that theory) its crests keep H over
    25 d of travel, which Goring's own Boussinesq piston does not (it reads 0.89 H at 5 m; bounds:
    thresholds.toml: Goring's Boussinesq piston at H/d = 0.2 keeps session 21's bounds, [wave_maker=solitary];
    the default Rayleigh piston has its own, [... piston_wave=rayleigh] and [... H/d=0.5])."""
    from reference.solitary import GoringPiston, wall_runup_su_mirie

    d = 0.2
    bed = write(tmp_path, "flat.csv", f"x,z\n0,0\n{length:g},0\n")
    p = GoringPiston(H, d, 9.81, wave=wave)
    cfg = cb.Config(case="custom", bathymetry=bed, water_level=d, wave_maker="solitary", wave_height=H,
                    piston_wave=wave, gauges=",".join(map(str, gauges)), dx=0.02,
                    **({"stop": "wall"} if runup else {"t_end": p.t0 + (gauges[-1] + 0.5) / p.c}))
    r = cb.run(cfg, progress=False)
    assert r.status == "ok", r.reason
    g, m = r.series["gauges.csv"], r.metrics
    assert m["H_over_d"] == pytest.approx(H / d) and g.t.iloc[0] == pytest.approx(-cb.STILL_TIME)
    height, arrival = [], []
    for x in gauges:   # the incident crest (the wall's reflection follows)
        t, eta = g.t.to_numpy(), g[f"x_{x}"].to_numpy()
        crest, t_crest = fl.first_peak(t, eta)
        t_peak = fl.parabola_peak(t, eta, int(np.flatnonzero(t == t_crest)[0]))[0]   # between the outputs
        height.append(abs(crest / H - 1.0))
        arrival.append(abs(t_peak - (p.t0 + x / p.c)))
    found = {"crest_rel_error_max": max(height), "crest_arrival_error_max": max(arrival)}
    if runup:
        found["wall_runup_rel_error_su_mirie"] = m["wall_runup_max"] / (float(wall_runup_su_mirie(H / d)) * d) - 1
    print(f"H/d = {H / d:g}: crest height errors {height}, arrival errors {arrival} s, {found}")
    assert_bounds(f"{cb.NAME}[{key}]", found)


def test_a_users_site_in_its_survey_frame_reads_as_in_the_flumes(tmp_path):
    """The level-land site of :func:`_sea_wall_site` given in a survey frame (x from 512345 m, the datum 105 m,
    the paddle's clock from 3600 s) reads what it reads from x = 0, level 0, t = 0: the gauges, the water on the
    crest and what passes it, within the rounding that 6 more digits in x cost over 5400 steps
    (thresholds.toml, composite-beach[survey frame])."""
    X, Z, T = 512345.0, 105.0, 3600.0
    base = _sea_wall_site(tmp_path, 0.02, "level")
    frame = tmp_path / "frame"
    frame.mkdir()
    bed = pd.read_csv(base.bathymetry)
    pd.DataFrame({"x": bed.x + X, "z": bed.z + Z}).to_csv(frame / "bed.csv", index=False, float_format="%.12g")
    pad = pd.read_csv(base.paddle)
    pd.DataFrame({"t": pad.t + T, "x": pad.x + X}).to_csv(frame / "paddle.csv", index=False, float_format="%.12g")
    gauges = [0.75, 2.2, 2.9]
    runs = [cb.run(dataclasses.replace(base, gauges=",".join(f"{g + shift:.12g}" for g in gauges), **kw),
                   progress=False)
            for shift, kw in ((0.0, {}), (X, dict(bathymetry=str(frame / "bed.csv"), paddle=str(frame / "paddle.csv"),
                                                water_level=Z, t_end=base.t_end + T)))]
    assert all(r.status == "ok" for r in runs), [r.reason for r in runs]
    a, b = (r.metrics for r in runs)
    assert b["crest_x"] == pytest.approx(a["crest_x"] + X) and b["crest_z"] == pytest.approx(a["crest_z"] + Z)
    assert runs[1].series["gauges.csv"].t.iloc[0] == pytest.approx(runs[0].series["gauges.csv"].t.iloc[0] + T)
    pairs = [(f"gauge_peak_x_{g:g}", f"gauge_peak_x_{g + X:.12g}") for g in gauges]
    pairs += [(k, k) for k in ("crest_runup_max", "overtopped_volume", "landed_volume", "H_over_d")]
    dev = max(abs(b[kb] - a[ka]) / abs(a[ka]) for ka, kb in pairs)
    print("largest relative difference, survey frame against the flume's:", dev)
    assert_bounds(f"{cb.NAME}[survey frame]", {"frame_rel_difference_max": dev})


RECORD_DX = 0.03   # the record-driven flume is 9.2 m long (the paddle's 23.4 m): dx = 0.03 costs about 1 min


def test_composite_beach_from_the_lab_incident_gauge():
    """Case B driven, as the NTHMP runs BP5, by the lab's G4 record (wave_maker=record: a piston at G4 sends
    it, cases/_flume.RecordPiston) at dx = 0.03 to the run-up: the record's clock, no incident-gauge columns,
    and G5..G10 and the wall against the lab (bounds: thresholds.toml, composite-beach[wave_maker=record])."""
    cfg = dataclasses.replace(cb.Config(), wave_maker="record", dx=RECORD_DX, stop="wall")
    r = cb.run(cfg, progress=False)
    assert r.status == "ok", r.reason
    g = r.series["gauges.csv"]
    assert list(g.columns) == ["t", "G5", "G6", "G7", "G8", "G9", "G10", "wall"]
    lab = cb.load("bp5_gauges_B.csv")
    # the run starts RECORD_LEAD before G4 first leaves still water, not at the record's first row
    t_wet = lab.t[lab.G4.abs() > fl.RECORD_QUIET * lab.G4.abs().max()].iloc[0]
    assert lab.t.iloc[0] < r.params["t_start"] <= t_wet - fl.RECORD_LEAD
    assert g.t.iloc[0] == pytest.approx(r.params["t_start"])
    # the lab's G10 is clipped (fl.clipped_crest), and read as a lower bound
    assert r.metrics["gauge_lab_clipped_G10"] == pytest.approx(0.05334, abs=1e-5)
    assert not any(k.startswith("gauge_lab_clipped_") for k in r.metrics if k != "gauge_lab_clipped_G10")
    assert_bounds(f"{cb.NAME}[wave_maker=record]", r.metrics)
    # the report's stored fine-spacing table (reports/flume_section.py) starts from this run: today's code
    # still reads what its row says
    from reports.flume_section import changes_from_stored

    assert_bounds(f"{cb.NAME}/stored-row", changes_from_stored(r.metrics, r.params))


def test_composite_beach_nested_in_the_dispersive_reference():
    """Case B with SPH nested in the dispersive reference (record=sgn): the reference carries the lab's G4
    wave to the lab's G8 (record_x = 20.86 m), where a piston following its eta and u hands it to SPH, at
    dx = 0.02 to the run-up: only the gauges past the piston are written, and G9, G10 and the wall are read
    against the lab (bounds: thresholds.toml, composite-beach[record=sgn])."""
    cfg = cb.Config(wave_maker="record", record="sgn", record_x="20.86", dx=0.02, c_factor=13.0, stop="wall")
    r = cb.run(cfg, progress=False)
    assert r.status == "ok", r.reason
    assert list(r.series["gauges.csv"].columns) == ["t", "G9", "G10", "wall"]
    assert math.isnan(r.metrics["gauge_peak_rel_error_G8"])
    assert_bounds(f"{cb.NAME}[record=sgn]", r.metrics)
    # the wall's run-up read between the outputs too (cases/_flume.Probe.watch, zeroed as the column is): at
    # or above the outputs' maximum by no more than the sheet's largest rise over one output interval, and
    # within an interval of the outputs' peak
    m, g = r.metrics, r.series["gauges.csv"]
    w = g.wall.to_numpy(dtype=float)
    assert m["wall_runup_max_at_outputs"] == pytest.approx(np.nanmax(w), abs=1e-12)
    assert np.nanmax(w) <= m["wall_runup_max"] <= np.nanmax(w) + np.nanmax(np.diff(w))
    assert abs(m["wall_runup_time"] - g.t.iloc[int(np.nanargmax(w))]) <= 0.05 + 1e-9
    assert m["wall_runup_max"] <= m["wall_top_max"]
    # the water against the wall at the output of the highest run-up (cases/_flume.wall_film), up to its
    # highest fluid; the sheet's top 4 dx read from it (bounds: thresholds.toml, composite-beach[record=sgn])
    film, dx = r.series["wall_film.csv"], cfg.dx
    assert (film.thickness >= 0).all() and film.z.iloc[-1] >= m["wall_runup_max_at_outputs"] - 2 * dx
    sheet = m["wall_runup_max_at_outputs"] + m["wall_rest"]   # that output's reading, before the zeroing
    assert m["wall_sheet_top_thickness_over_dx"] == pytest.approx(fl.film_top_thickness(film, sheet, dx) / dx)


@pytest.mark.parametrize("layout, key", [("lattice", "shifting still water"),
                                         ("bed-fitted", "shifting still water, bed-fitted")])
def test_shifting_runs_in_the_flume_and_keeps_the_still_water(layout, key):
    """Particle shifting (``shifting`` = A, a host hook that moves x) in a whole flume run: BP4's still water
    at the quick spacing for 6 T (sb.rest_readings), its zero where the water is at least 0.5 d deep within the
    bounds of thresholds.toml.  On the lattice (the layout its first bounds were measured on) it settles as it
    does without shifting, not lifted by the shift (only tangential in the surface band).  In bed-fitted
    columns (the default since 2026-12-24 session 23) the shift lifts it 0.03 dx: the fitted rows over the
    slope stand closer than dx, and the anti-clumping term spreads them (0.06 dx while it was scaled by W(dx),
    0.03 against each pair's own spacing, sph/terms/shifting.py).  (Until 2026-12-21
    session 18 the hook read an index set that the backend seam had removed, and ``--set shifting=...``
    stopped every flume case with an AttributeError.)"""
    from conftest import assert_bounds

    zero = {}
    for a in (0.0, 0.05):
        zero[a] = bp4_still_zero(dataclasses.replace(sb.Config.quick(), shifting=a, water_layout=layout),
                                 np.arange(10.0, 20.0 + 1e-9, 0.5))
    assert_bounds(f"{sb.NAME}[{key}]",
                  {"rest_min_over_dx": float(zero[0.05].min()), "rest_max_over_dx": float(zero[0.05].max()),
                   "rest_shift_over_dx": float(zero[0.05].mean() - zero[0.0].mean())})


# ---------------------------------------------------------------------------- default spacing (slow)
@pytest.mark.slow
@pytest.mark.xfail(strict=True, reason="issue-14 BP4 profile target not met at the default dx = 7.5 mm (still "
                   "water in bed-fitted columns, 2026-12-24 session 23): profile_error_lab_over_d 0.0201 d against "
                   "0.02 d (0.0200 d at 5 mm); the run-up meets its 10 % there (R/d 0.514, -6.6 %); strict: it "
                   "fails once the profiles meet theirs")
def test_solitary_beach_default():
    r = sb.run(sb.Config(), progress=False)
    assert r.status == "ok", r.reason
    assert_bounds(sb.NAME, r.metrics, "full")


@pytest.mark.slow
def test_composite_beach_from_the_lab_incident_gauge_2cm():
    """Case B driven from the lab's G4 record at dx = 0.02 (about 3 min on 2 cores): its arrival against the
    issue's 0.2 s target (0.15 s, the lab's clipped G10 read as a bound), regression bounds on its peaks and
    run-up (thresholds.toml, composite-beach[wave_maker=record,dx=0.02])."""
    r = cb.run(dataclasses.replace(cb.Config(), wave_maker="record", dx=0.02, stop="wall"), progress=False)
    assert r.status == "ok", r.reason
    assert_bounds(f"{cb.NAME}[wave_maker=record,dx=0.02]", r.metrics, "full")


@pytest.mark.slow
@pytest.mark.xfail(strict=True, reason="issue-14 targets not met at dx = 0.03 (H/dx = 1.9), h = 2 dx: wall run-up 0.115 m "
                                       "against 0.46 m, gauge peaks 25 % low, arrival 0.45 s early (measured 2026-12-15 "
                                       "session 3); thresholds.toml and the case docstring give what is known")
def test_composite_beach_default():
    r = cb.run(cb.Config(), progress=False)
    assert r.status == "ok", r.reason
    assert_bounds(cb.NAME, r.metrics, "full")


# ---------------------------------------------------------------------------- particle shifting
def test_shifting_row_restores_order_and_spares_the_surface():
    """Lind et al. (2012) shifting, dr = -A h^2 grad C: zero in a perfect lattice, pointing a displaced
    particle back toward its site, and with no normal part at the free surface (top row)."""
    from sph.kernels import get_kernel
    from sph.neighbors import NeighborGrid
    from sph.terms.shifting import DIV_SURFACE, shifting_pass

    dx, h = 0.01, 0.015
    x = fl.lattice((0.0, 0.0), (0.2, 0.1), dx)
    mid = int(np.argmin(np.linalg.norm(x - [0.105, 0.045], axis=1)))
    kick = np.array([0.2 * dx, 0.1 * dx])
    x[mid] += kick
    kern = get_kernel("wendland")
    grid = NeighborGrid((-0.05, -0.05), (0.25, 0.15), 2.0 * h)
    start, nbr, _ = grid.build(x)
    n = x.shape[0]
    m, rho, kind = np.full(n, 1000.0 * dx * dx), np.full(n, 1000.0), np.zeros(n, dtype=np.int8)
    out = np.zeros_like(x)
    shifting_pass(np.arange(n), 2, x, m, rho, kind, start, nbr, grid.box_len, h, kern.norm_grad(h, 2),
                  np.full(n, dx), 0.1 * h * h, DIV_SURFACE, out)
    assert out[mid] @ kick < 0.0
    far = np.linalg.norm(x - x[mid], axis=1) > 2.5 * h
    interior = far & (x[:, 0] > 2.5 * h) & (x[:, 0] < 0.2 - 2.5 * h) & (x[:, 1] > 2.5 * h) & (x[:, 1] < 0.1 - 2.5 * h)
    assert np.abs(out[interior]).max() < 1e-12 * dx
    top = far & (x[:, 1] > 0.1 - dx) & (x[:, 0] > 2.5 * h) & (x[:, 0] < 0.2 - 2.5 * h)
    assert np.abs(out[top, 1]).max() < 1e-12 * dx    # no shift out of (or into) the free surface


# ---------------------------------------------------------------------------- free-slip walls
def test_free_slip_bed_has_no_wall_friction():
    """A layer sliding at uniform speed u over a bed (periodic in x, hydrostatic, the flume's terms):
    the no-slip wall's artificial viscosity decelerates the rows next to the bed, a free-slip wall
    (wall_slip=free-slip: viscous terms between fluid pairs only, Adami et al. 2012 sec. 2.3) leaves
    them unbraked (the bed still pushes through the pressure: only the viscous pairs go)."""
    from sph.particles import FLUID, WALL, Particles, lattice
    from sph.simulation import Physics, Simulation

    dx, depth, u, g, rho0 = 0.02, 0.1, 1.0, 9.81, 1000.0
    length = 20 * dx
    h, c0 = 1.5 * dx, 15.0
    water = lattice((0.0, 0.0), (length, depth), dx)
    bed = lattice((0.0, -3 * dx), (length, 0.0), dx)
    p = rho0 * g * (depth - water[:, 1])
    fluid = Particles(x=water, v=np.tile([u, 0.0], (water.shape[0], 1)), m=rho0 * dx**2, rho=rho0, kind=FLUID, p=p)
    walls = Particles(x=bed, v=np.zeros_like(bed), m=rho0 * dx**2, rho=rho0, kind=WALL)
    acc = {}
    for slip in (False, True):
        pa = Particles.concat(fluid, walls)
        ph = Physics(h=h, rho0=rho0, c0=c0, delta=0.1, alpha=0.02, gravity=(0.0, -g),
                     wall_repulsion=(0.75 * dx, 5 * g * depth), slip_walls=slip)
        sim = Simulation(pa, ph, (0.0, -0.2), (length, 0.3), periodic=(True,))
        sim.evaluate()
        acc[slip] = sim.acc[pa.kind == FLUID].copy()
    first, second = water[:, 1] < dx, (water[:, 1] > dx) & (water[:, 1] < 2 * dx)
    assert acc[False][first, 0].max() < -0.1 * g     # braked by the bed (measured -1.11 m/s^2)
    assert acc[False][second, 0].max() < 0.0         # the next row too (-0.042), through the support
    np.testing.assert_allclose(acc[True][:, 0], 0.0, atol=1e-9)


# ---------------------------------------------------------------------------- the walls' hydrostatic term
def test_hydrostatic_jump_scales_the_along_wall_part():
    """sph.terms.wall_pressure: Adami's b_w = g - a_w across the wall (normal n of any length or sign), and
    along it b_w's part scaled by s = clamp(b_f . b_t / |b_t|^2, 0, 1) for the fluid's b_f = g - a_f;
    Adami's b_w . x_wf where n = 0 and wherever the fluid moves with the wall (b_f = b_w); none along a
    vertical wall for a drop in free fall (b_f = 0); never more than Adami's (a fluid accelerating up)."""
    from sph.terms.wall_pressure import hydrostatic_jump

    rng = np.random.default_rng(3)
    for _ in range(50):
        bw, bf, d, n = rng.normal(size=(4, 3))
        whole = float(bw @ d)
        assert hydrostatic_jump(*bw, *bf, *d, 0.0, 0.0, 0.0) == pytest.approx(whole, rel=1e-14)
        assert hydrostatic_jump(*bw, *bw, *d, *n) == pytest.approx(whole, rel=1e-10)
        u = n / np.linalg.norm(n)
        bt = bw - (bw @ u) * u
        s = min(max(float(bf @ bt) / float(bt @ bt), 0.0), 1.0)
        split = float((bw @ u) * (d @ u) + s * (bt @ d))
        assert hydrostatic_jump(*bw, *bf, *d, *(-2.5 * n)) == pytest.approx(split, rel=1e-10, abs=1e-14)
    g, d, wall = (0.0, -9.81, 0.0), (0.1, 0.3, 0.0), (1.0, 0.0, 0.0)
    assert hydrostatic_jump(*g, 0.0, 0.0, 0.0, *d, *wall) == 0.0                          # free fall
    assert hydrostatic_jump(*g, *g, *d, *wall) == pytest.approx(-9.81 * 0.3)              # still water
    assert hydrostatic_jump(*g, 0.0, -50.0, 0.0, *d, *wall) == pytest.approx(-9.81 * 0.3)  # pushed up: Adami's
    assert hydrostatic_jump(*g, 0.0, 9.81, 0.0, *d, *wall) == 0.0                         # pulled down: none
    assert hydrostatic_jump(*g, 7.0, 2.0, 0.0, *d, 0.0, 1.0, 0.0) == pytest.approx(-9.81 * 0.3)   # a flat bed


def test_wall_normals_of_the_builders():
    """The builders' normals (sph.boundary.box_normals, polyline_normals): unit, perpendicular to the face
    beside a face (box_normals: 0 beyond the box's corners), diagonal beyond a polyline's convex corner; for every wall particle of the BP5 flume, the normal
    of the outline's nearest segment (the end wall's horizontal, the bed's tilted, the paddle's horizontal)."""
    from sph.boundary import box_normals, box_walls, polyline_normals

    walls = box_walls((0.0, 0.0), (1.0, 0.5), 0.1, 3)
    n = box_normals(walls, (0.0, 0.0), (1.0, 0.5))
    side = (walls[:, 0] < 0.0) & (walls[:, 1] > 0.0)
    np.testing.assert_allclose(n[side], np.tile([-1.0, 0.0], (side.sum(), 1)))
    out_x = (walls[:, 0] < 0.0) | (walls[:, 0] > 1.0)
    out_y = (walls[:, 1] < 0.0) | (walls[:, 1] > 0.5)
    assert (out_x & out_y).sum() > 0
    np.testing.assert_array_equal(n[out_x & out_y], 0.0)   # beyond a corner no one face is nearest: Adami's jump
    np.testing.assert_allclose(np.linalg.norm(n[out_x != out_y], axis=1), 1.0)
    poly = np.array([[0.0, 0.0], [1.0, 0.0], [2.0, 0.5], [2.0, 1.0]])
    pts = np.array([[0.5, -0.1], [1.5, 0.1], [2.1, 0.8], [2.1, 1.2]])
    n = polyline_normals(pts, poly)
    slope = np.array([-0.5, 1.0]) / np.sqrt(1.25)
    np.testing.assert_allclose(np.abs(n[:3] @ np.array([[0.0, 1.0], slope, [1.0, 0.0]]).T).diagonal(), 1.0)
    np.testing.assert_allclose(n[3], (pts[3] - poly[3]) / np.linalg.norm(pts[3] - poly[3]))   # past the end

    cfg = cb.Config.quick()
    sc = fl.build(cb.setup(cfg).spec, cfg)
    pa = sc.pa
    wall = pa.kind == 1
    np.testing.assert_allclose(np.linalg.norm(pa.wn[wall], axis=1), 1.0)
    np.testing.assert_array_equal(pa.wn[~wall], 0.0)
    end = wall & (pa.x[:, 0] > sc.spec.bed[-1, 0]) & (pa.x[:, 1] > sc.spec.level)
    assert end.sum() > 0
    np.testing.assert_allclose(np.abs(pa.wn[end, 0]), 1.0)
    adami = fl.build(cb.setup(cfg).spec, dataclasses.replace(cfg, wall_pressure="adami")).pa
    np.testing.assert_array_equal(adami.wn, 0.0)   # wall_pressure=adami: no normals, Adami's jump


def test_thin_water_falls_freely_beside_a_vertical_wall():
    """A lone particle and a 2 x 4 blob released at rest against a vertical free-slip wall, with
    composite-beach's wall terms at BP5 B's wall (benchmarks/wall_film_fall.py): with the hydrostatic
    term along the wall's normal they fall as freely as far from it; Adami's whole offset holds them up."""
    import importlib.util
    import pathlib

    path = pathlib.Path(__file__).parents[1] / "benchmarks" / "wall_film_fall.py"
    spec = importlib.util.spec_from_file_location("wall_film_fall", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    lone, free = mod.fall(1, 1, t_end=0.1)
    blob, _ = mod.fall(2, 4, t_end=0.1)
    held, _ = mod.fall(1, 1, t_end=0.1, normal=False)
    assert_bounds("composite-beach/wall-film-fall", {"lone_fall_over_free_fall": lone / free,
                                      "blob_fall_over_free_fall": blob / free,
                                      "adami_lone_fall_over_free_fall": held / free})
