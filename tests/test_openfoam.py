"""OpenFOAM side by side (issue 19): the case folders written from our Configs, read back as
data; the iso-line measurement on a known shape; the refusal without OpenFOAM; the stored
results and the report section drawn from them; and, where OpenFOAM is installed, a coarse
interFoam dam break against its stored result (slow)."""
from __future__ import annotations

import math

import numpy as np
import pytest

from reference import openfoam as of
from reports.thresholds import check

DAM_PATCHES = {"leftWall": "wall", "rightWall": "wall", "lowerWall": "wall", "atmosphere": "patch",
               "frontAndBack": "empty"}


def written(case, tmp_path, sets=(), foam_sets=()):
    """(resolved config, {path: parsed file}) of a case folder written to tmp_path."""
    _, cfg, _, foam = of.build(case, sets, foam_sets)
    d = foam.write(tmp_path / "case")
    return cfg, {p: of.read_foam((d / p).read_text()) for p in foam.files}


def patches(block_mesh: dict) -> dict:
    return {name: body["type"] for item in block_mesh["boundary"] for name, body in item.items()}


def test_dam_break_patches_and_boundary_types(tmp_path):
    cfg, files = written("dam-break-2d", tmp_path, ["n_across=10"])
    mesh = files["system/blockMeshDict"]
    assert patches(mesh) == DAM_PATCHES
    faces = [tuple(f) for item in mesh["boundary"] for body in item.values() for f in body["faces"]]
    assert sorted(faces) == sorted(tuple(float(v) for v in f) for f in of.HEX_FACES.values())
    for name in ("0/U", "0/p_rgh", "0/alpha.water"):
        assert set(files[name]["boundaryField"]) == set(DAM_PATCHES), name
        assert files[name]["boundaryField"]["frontAndBack"]["type"] == "empty"
    u, p = files["0/U"]["boundaryField"], files["0/p_rgh"]["boundaryField"]
    assert {u[w]["type"] for w in ("leftWall", "rightWall", "lowerWall")} == {"noSlip"}
    assert {p[w]["type"] for w in ("leftWall", "rightWall", "lowerWall")} == {"fixedFluxPressure"}
    assert p["atmosphere"]["type"] == "totalPressure"
    assert files["constant/g"]["value"] == [0.0, -cfg.g, 0.0]
    tr = files["constant/transportProperties"]
    assert tr["water"]["rho"] == cfg.rho0 and tr["sigma"] == 0.0
    ctl = files["system/controlDict"]
    assert ctl["application"] == "interFoam" and math.isclose(ctl["endTime"], cfg.t_end, rel_tol=1e-11)
    # one cell thick: the z extent is one spacing and the block has one cell across it
    z = [v[2] for v in mesh["vertices"]]
    assert math.isclose(max(z), cfg.dx, rel_tol=1e-11) and mesh["blocks"][2][2] == 1.0
    _, slip = written("dam-break-2d", tmp_path / "slip", ["n_across=10"], ["walls=slip"])
    assert slip["0/U"]["boundaryField"]["leftWall"]["type"] == "slip"


@pytest.mark.parametrize("sets", [["n_across=10"], ["n_across=16"],
                                  ["a=0.2", "height=0.3", "tank_length=0.9", "dx=0.025"]])
def test_initial_water_column_equals_the_sph_column(tmp_path, sets):
    """The cells setFields fills (their centres inside its box) hold exactly the water of the
    SPH column: n_fluid dx^2 per metre of depth, the lattice particles' volume."""
    from cases._dam_break import build as sph_build
    from sph.particles import FLUID

    cfg, files = written("dam-break-2d", tmp_path, sets)
    mesh, sf = files["system/blockMeshDict"], files["system/setFieldsDict"]
    lengths = np.max(np.array(mesh["vertices"]), axis=0)
    n = np.array(mesh["blocks"][2], dtype=int)
    d = lengths / n
    xc = (np.arange(n[0]) + 0.5) * d[0]
    yc = (np.arange(n[1]) + 0.5) * d[1]
    (lo, hi), = [r["boxToCell"]["box"] for r in sf["regions"]]
    assert sf["regions"][0]["boxToCell"]["fieldValues"] == ["volScalarFieldValue", "alpha.water", 1.0]
    inside = ((xc >= lo[0]) & (xc <= hi[0]))[:, None] & ((yc >= lo[1]) & (yc <= hi[1]))[None, :]
    area_foam = inside.sum() * d[0] * d[1]
    pa = sph_build(cfg, 2)
    area_sph = np.sum(pa.kind == FLUID) * cfg.dx**2
    assert area_foam == pytest.approx(area_sph, rel=1e-12)
    assert area_foam == pytest.approx(cfg.a * cfg.height, rel=1e-12)


def test_conduction_boundary_values(tmp_path):
    sets = ["T_left=400", "T_init=300", "k=50", "rho=7800", "cp=460", "dx=0.004"]
    cfg, files = written("conduction-2d", tmp_path, sets)
    T = files["0/T"]
    assert T["internalField"] == ["uniform", 300.0]
    bf = T["boundaryField"]
    assert bf["heated"] == {"type": "fixedValue", "value": ["uniform", 400.0]}
    assert bf["insulatedEnd"]["type"] == "zeroGradient" and bf["sides"]["type"] == "zeroGradient"
    assert bf["frontAndBack"]["type"] == "empty"
    assert patches(files["system/blockMeshDict"]) == {"heated": "patch", "insulatedEnd": "patch",
                                                      "sides": "patch", "frontAndBack": "empty"}
    assert files["system/blockMeshDict"]["blocks"][2] == [25.0, 1.0, 1.0]
    assert files["constant/transportProperties"]["DT"][2] == pytest.approx(50 / (7800 * 460), rel=1e-11)
    ctl = files["system/controlDict"]
    assert ctl["application"] == "laplacianFoam"
    # written every output interval of the case, at N time steps per interval
    assert ctl["deltaT"] * ctl["writeInterval"] == pytest.approx(cfg.output_interval, rel=1e-11)


def test_front_and_height_from_the_iso_line_ignore_a_droplet():
    """A water block a wide and H high, plus a 2x2-cell droplet ahead of it: the alpha = 0.5
    line of the cell-to-point field runs along the block's faces, so the front reads a and the
    height H exactly; the droplet moves only the furthest point (x_front_max)."""
    import pyvista as pv

    dx, nx, ny = 0.01, 60, 30
    grid = pv.ImageData(dimensions=(nx + 1, ny + 1, 2), spacing=(dx, dx, dx))
    c = np.asarray(grid.cell_centers().points)
    a, H = 0.2, 0.15
    alpha = ((c[:, 0] < a) & (c[:, 1] < H)).astype(float)
    drop = (c[:, 0] > 0.4) & (c[:, 0] < 0.42) & (c[:, 1] < 0.02)
    alpha[drop] = 1.0
    grid.cell_data["alpha.water"] = alpha
    m = of.measure_iso(of.iso_line_points(grid.cell_data_to_point_data()), dx)
    assert m["x_front"] == pytest.approx(a, abs=1e-6)      # VTK points are float32
    assert m["h_left"] == pytest.approx(H, abs=1e-6)
    assert m["x_front_max"] == pytest.approx(0.415, abs=0.5 * dx)


def test_foam_files_round_trip():
    body = {"a": 1.5, "b": "Gauss linear", "c": (0.0, -9.81, 0.0), "d": {"e": of.uniform(2.0)},
            "f": [of.Named("box", {"g": 3})], "h": [], '"alpha.*"': {"i": "yes"}}
    assert of.read_foam(of.foam_file("dictionary", "x", body)) == {
        "FoamFile": {"version": 2.0, "format": "ascii", "class": "dictionary", "object": "x"},
        "a": 1.5, "b": ["Gauss", "linear"], "c": [0.0, -9.81, 0.0], "d": {"e": ["uniform", 2.0]},
        "f": [{"box": {"g": 3.0}}], "h": [], "alpha.*": {"i": "yes"}}


def test_refuses_in_one_line_without_openfoam(monkeypatch, capsys, tmp_path):
    from sph.cli import main

    monkeypatch.setenv("SPH_OPENFOAM_BASHRC", str(tmp_path / "no-bashrc"))
    assert main(["openfoam", "dam-break-2d", "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "OpenFOAM is not installed" in err[0]
    assert not (tmp_path / "o").exists()
    assert main(["openfoam", "couette-fixed"]) == 2          # no scene for it
    assert main(["openfoam", "dam-break-2d", "--foam", "walls=wet"]) == 2
    assert "parameter 'walls'" in capsys.readouterr().err


@pytest.mark.parametrize("case", of.supported())
def test_stored_results_carry_version_command_and_contract(case, bounds):
    runs = of.stored_runs(case)
    assert len(runs) >= 3, f"{case}: {len(runs)} stored spacings, want 3 (make openfoam)"
    spacings = [r["openfoam"]["metrics"]["spacing"] for r in runs]
    assert spacings == sorted(spacings, reverse=True) and len(set(spacings)) == len(spacings)
    for r in runs:
        m = r["openfoam"]["metrics"]
        assert m["case"] == case + of.SUFFIX and m["status"] == "ok" and m["backend"] == "openfoam"
        assert r["provenance"]["openfoam_version"].startswith("v")
        assert r["provenance"]["command"].startswith(f"sph openfoam {case}")
        series = "front.csv" if case.startswith("dam-break") else "profiles.csv"
        assert series in r["openfoam"]["series"]
        assert "sph" in r, f"{case} {r['label']}: no SPH run stored beside it"
        assert r["sph"]["metrics"]["params"]["dx"] == pytest.approx(m["params"]["dx"], rel=1e-12)
    finest = runs[-1]["openfoam"]["metrics"]
    verdicts = check(case + of.SUFFIX, finest, "full", bounds)
    verdicts += check(case + of.SUFFIX + "/stored", stored_figures(runs), "full", bounds)
    assert len(verdicts) >= 3, f"too few bounds for {case}{of.SUFFIX} in reports/thresholds.toml"
    assert all(v.passed for v in verdicts), [v.line() for v in verdicts if not v.passed]


def stored_figures(runs) -> dict:
    """Figures over all stored spacings: the observed order of each code's main error
    (polyfit of log error on log spacing) and, for the dam break, the initial water."""
    out = {}
    dx = np.log([r["openfoam"]["metrics"]["spacing"] for r in runs])
    metric = "max_abs_error_K" if "max_abs_error_K" in runs[0]["openfoam"]["metrics"] else None
    if metric:
        for code in ("openfoam", "sph"):
            err = np.log([r[code]["metrics"][metric] for r in runs])
            out[f"observed_order_{code}"] = float(np.polyfit(dx, err, 1)[0])
    m = runs[0]["openfoam"]["metrics"]
    if "water_area_initial" in m:
        ms = [r["openfoam"]["metrics"] for r in runs]
        out["water_area_initial_rel_error"] = max(abs(x["water_area_initial"] / x["water_area_column"] - 1)
                                                  for x in ms)
    return out


def test_report_section_draws_from_stored_results(tmp_path):
    from reports.openfoam_section import render

    html = render(tmp_path, tmp_path / "figures")
    for case in of.supported():
        assert f'id="{case}-openfoam"' in html
    imgs = sorted((tmp_path / "figures").glob("*.png"))
    assert len(imgs) >= 2 * len(of.supported())


@pytest.mark.slow
@pytest.mark.skipif(of.unavailable_reason() is not None,
                    reason=f"{of.unavailable_reason()} (CI does not install OpenFOAM)")
def test_coarse_interfoam_dam_break_reproduces_the_stored_front(tmp_path, bounds):
    """A fresh a/20 interFoam run: its front at T = 2 within 3 % of the stored a/20 result."""
    stored = {r["label"]: r for r in of.stored_runs("dam-break-2d")}["a_over_20"]["openfoam"]["metrics"]
    res = of.run_case("dam-break-2d", ["n_across=20"], out_dir=tmp_path, progress=False)
    assert res.status == "ok", res.reason
    rel = abs(res.metrics["Z_front_T2"] / stored["Z_front_T2"] - 1.0)
    verdicts = check("dam-break-2d:openfoam/rerun", {"Z_front_T2_rel_to_stored": rel}, "full", bounds)
    assert verdicts and all(v.passed for v in verdicts), [v.line() for v in verdicts]
    boundary = of.read_foam((tmp_path / "case" / "constant" / "polyMesh" / "boundary").read_text())
    items = next(v for k, v in boundary.items() if k != "FoamFile")     # "5 ( name {...} ... )"
    assert {n: b["type"] for it in items for n, b in it.items()} == DAM_PATCHES
