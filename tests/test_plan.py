"""The plan step (sph.plan) and the pass declarations (sph.passes.Pass), tested without compiling:
which passes a scene runs, in which order, with which flags, time-step limits and hooks."""
import pytest

from sph import integrate as I
from sph import passes as P
from sph.plan import make_plan
from sph.simulation import Physics


def names(plan):
    return plan.names


def test_dam_break_kdk_plan():
    ph = Physics(h=0.01, c0=20.0, alpha=0.02, delta=0.1, gravity=(0.0, -9.81), wall_no_tension=True)
    plan = make_plan(ph, 2, has_walls=True, gravity_on=True)
    assert names(plan) == ("eos", "walls", "forces")
    assert plan.density_rate is P.DENSITY_RATE
    assert plan.step == (I.KICK, I.DRIFT, I.ADVANCE_DENSITY)
    cfg = plan.cfg
    assert (cfg[P.F_DIM], cfg[P.F_PRES], cfg[P.F_AV], cfg[P.F_GRAV], cfg[P.F_WNT], cfg[P.F_DELTA]) == (2, 1, 1, 1, 1, 1)
    assert cfg[P.F_DENS] == 0 and cfg[P.F_VISC] == P.VISC_NONE and cfg[P.F_WALLP] == 1
    assert plan.dt_limits == ("cfl", "force")


def test_pec_fuses_the_density_pass_into_the_forces():
    ph = Physics(h=0.01, c0=20.0, delta=0.1)
    plan = make_plan(ph, 2, has_walls=False, integrator="pec")
    assert plan.density_rate is None and plan.cfg[P.F_DENS] == 1
    assert plan.step == (I.PEC_PREDICT, I.PEC_CORRECT)
    assert names(plan) == ("eos", "forces")  # no walls: no wall pass


def test_static_conduction_plan():
    ph = Physics(h=0.01, pressure=False, conduction=True, density="fixed", move=False)
    plan = make_plan(ph, 2, has_walls=True, alpha_thermal=1e-4)
    # walls are read by no term here (conduction uses the particles' own or image T)
    assert names(plan) == ("forces",) and plan.density_rate is None
    assert plan.step == (I.ADVANCE_ENTHALPY,) and plan.dt_limits == ("diffusive",)
    assert plan.cfg[P.F_COND] == 1 and plan.cfg[P.F_PRES] == 0


def test_summation_correction_viscosity_order():
    ph = Physics(h=0.01, c0=10.0, density="summation", gradient_correction=True, viscosity="morris", nu=1e-6)
    plan = make_plan(ph, 3, has_walls=True, moving_walls=True)
    assert names(plan) == ("summation", "eos", "walls", "correction", "forces")
    assert plan.cfg[P.F_VISC] == P.VISC_MORRIS and plan.cfg[P.F_MOVEW] == 1 and plan.cfg[P.F_DIM] == 3
    assert "viscous" in plan.dt_limits


def test_couette_walls_extrapolate_velocity_only():
    ph = Physics(h=0.01, c0=0.0, pressure=False, viscosity="morris", nu=1e-2, density="fixed")
    plan = make_plan(ph, 2, has_walls=True)
    assert names(plan) == ("walls", "forces") and plan.cfg[P.F_WALLP] == 0


def test_pass_masks_the_flags_it_ignores():
    cfg = P.make_cfg(2, 1, pressure=True, artvisc=True, delta=True)
    assert P.SUMMATION.cfg(cfg) == P.make_cfg(2, 1)
    assert P.DENSITY_RATE.cfg(cfg) == P.make_cfg(2, 1, delta=True)
    assert P.FORCES.cfg(cfg) == cfg


def test_declarations_match_their_rows():
    import inspect
    for p in (P.SUMMATION, P.WALLS, P.CORRECTION, P.DENSITY_RATE, P.FORCES, I.KICK, I.DRIFT, I.EOS,
              I.ADVANCE_DENSITY, I.ADVANCE_ENTHALPY, I.PEC_PREDICT, I.PEC_CORRECT, I.SET_ROWS):
        assert tuple(inspect.signature(p.row.py_func).parameters)[2:] == p.args
        assert set(p.writes) <= set(p.args)


def test_a_declaration_that_disagrees_with_its_row_is_refused():
    with pytest.raises(TypeError, match="takes"):
        P.Pass("bad", P.summation_row, reads=("m", "x", "kind") + P.NEIGHBOURS, writes=("rho",))
    with pytest.raises(TypeError, match="unknown flags"):
        P.make_cfg(2, 0, presure=True)


def _imports(path):
    import ast
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            yield from (a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            yield node.module or ""


def test_core_layering():
    """sph core never imports cases or reports; cases never import reports (a stability map names
    its thresholds.toml bound, the report reads it)."""
    from pathlib import Path
    root = Path(__file__).resolve().parents[1]
    app = {"cli.py", "bench.py", "render.py", "__main__.py"}  # the application layer sits above cases
    for path in (root / "sph").rglob("*.py"):
        if path.name in app or "gui" in path.parts:
            continue
        bad = [m for m in _imports(path) if m.split(".")[0] in ("cases", "reports")]
        assert not bad, f"{path.relative_to(root)} imports {bad}"
    offenders = {path.relative_to(root).as_posix() for path in (root / "cases").rglob("*.py")
                 if any(m.split(".")[0] == "reports" for m in _imports(path))}
    assert not offenders, f"cases import reports: {sorted(offenders)}"


def test_stability_map_bounds_are_read_by_the_report():
    """A case's stability map names its thresholds.toml bound; reports/build.py reads it (the
    same limits the case read itself before), and a run outside them is classed noisy."""
    from cases import couette_fixed, surface_tension_square
    from reports.build import classify, noise_limits
    from reports.thresholds import load

    bounds = load()
    for mod, metric, mode in ((couette_fixed, "l2_rel_error_morris", "full"),
                              (surface_tension_square, "min_pair_distance_rel", "quick")):
        spec = mod.stability_map(quick=True)
        assert "noise_bound" not in spec and spec["noise_bound_from"]["metric"] == metric
        b = next(b for b in bounds if b.case == mod.NAME and b.metric == metric and b.applies(mod.NAME, mode))
        lo, hi = noise_limits(spec, "quick", bounds)
        assert (lo, hi) == (b.min, b.max)
        inside = b.max / 2 if b.max is not None else 2 * b.min
        outside = 2 * b.max if b.max is not None else b.min / 2
        run = {"status": "ok", "metrics": {spec["noise_metric"]: inside}}
        assert classify(run, spec["noise_metric"], hi, lo) == "stable"
        run["metrics"][spec["noise_metric"]] = outside
        assert classify(run, spec["noise_metric"], hi, lo) == "noisy"
