"""The report enforces reports/thresholds.toml: a tightened bound in a copy makes verify fail."""
import re

from reports.build import observed_order, verify
from reports.thresholds import DEFAULT_PATH, check, load


def test_every_bound_names_a_known_case_and_has_a_source():
    from cases import case_names

    names = set(case_names())
    for b in load():
        # "case/aspect" and "case[param=value]" name a variant checked by that case's own tests;
        # "case:openfoam" the same scene run in OpenFOAM (reference/openfoam.py)
        assert b.case.split("/")[0].split("[")[0].split(":")[0] in names, b
        assert b.source.strip(), f"bound without provenance: {b}"


def test_verify_fails_on_a_tightened_bound(tmp_path):
    text = DEFAULT_PATH.read_text()
    assert verify(out_dir=tmp_path / "ok", quick=True, cases=["pressure-gradient"], jobs=1,
                  sweeps=False, maps=False, progress=False) == 0
    tight = re.sub(r'(case = "pressure-gradient"\nmetric = "rel_error_interior"\nmode = "both"\nmax = )[^\n]+',
                   r"\g<1>1e-30", text)
    assert tight != text
    f = tmp_path / "thresholds.toml"
    f.write_text(tight)
    out = tmp_path / "tight"
    assert verify(out_dir=out, quick=True, cases=["pressure-gradient"], jobs=1, thresholds=f,
                  sweeps=False, maps=False, progress=False) == 1
    assert "rel_error_interior" in (out / "summary.md").read_text()
    assert (out / "index.html").exists() and (out / "metrics.csv").exists()


def test_missing_metric_fails():
    verdicts = check("pressure-gradient", {}, "quick")
    assert verdicts and not any(v.passed for v in verdicts)


def test_observed_order():
    dx = [0.1, 0.05, 0.025]
    assert abs(observed_order(dx, [d**2 for d in dx]) - 2.0) < 1e-12


def test_invariants_load_apart_and_old_bounds_still_work(tmp_path):
    """[[invariant]] and kind = "invariant" both load as invariants; a plain [[bound]] (the old
    format other helpers append) is an accuracy bound; a bad kind is refused."""
    from reports.thresholds import accuracy, invariants

    f = tmp_path / "t.toml"
    f.write_text('[[bound]]\ncase = "c"\nmetric = "a"\nmax = 1.0\nsource = "s"\n\n'
                 '[[bound]]\ncase = "c"\nmetric = "b"\nkind = "invariant"\nmax = 0.0\nsource = "s"\n\n'
                 '[[invariant]]\ncase = "c"\nmetric = "m"\nmin = 1.0\nsource = "s"\n')
    bounds = load(f)
    verdicts = check("c", {"a": 0.5, "b": 0.0, "m": 2.0}, "quick", bounds)
    assert [v.bound.metric for v in accuracy(verdicts)] == ["a"]
    assert sorted(v.bound.metric for v in invariants(verdicts)) == ["b", "m"]
    assert all(v.passed for v in verdicts)
    f.write_text('[[bound]]\ncase = "c"\nmetric = "a"\nkind = "exact"\nmax = 1.0\nsource = "s"\n')
    try:
        load(f)
    except ValueError as e:
        assert "kind" in str(e)
    else:
        raise AssertionError("a bad kind must be refused")


def test_the_shipped_invariants_are_apart_from_accuracy():
    """Bounds that hold by construction are marked invariant in reports/thresholds.toml."""
    by_kind = {(b.case, b.metric): b.kind for b in load()}
    for key in [("hydrostatic-bowl", "mass_drift"), ("conduction-2d", "wall_T_max_change_K"),
                ("conduction-2d", "energy_balance_rel_error"), ("surface-tension-square", "t_end_over_t_capillary"),
                ("pressure-gradient", "rel_error_interior"), ("dam-break-2d/cuda", "max_rel_difference")]:
        assert by_kind[key] == "invariant", key
    assert by_kind[("hydrostatic-bowl", "rel_error_slope")] == "accuracy"


def test_the_full_reports_extra_runs_go_through_the_pool(tmp_path, monkeypatch, capsys):
    """The long runs and the float32 runs are tasks of the same pool as the cases' runs (reused the same
    way); one that raises breaks the report with its name and reason instead of stopping it."""
    from reports import long_runs, precision

    def boom(*args):
        raise RuntimeError("boom")

    fake = {k: 1.0 for k in (*precision.FRONTS, "front_rel_error_ko", "dpdz_slope", "rel_error_slope")}
    calls = []
    monkeypatch.setattr(long_runs, "hydrostatic_hold", boom)
    monkeypatch.setattr(long_runs, "basin_at_rest", boom)
    monkeypatch.setattr(precision, "_run", lambda name, prec: calls.append((name, prec)) or dict(fake, status="ok"))
    out = tmp_path / "full"
    assert verify(out_dir=out, quick=False, cases=["pressure-gradient"], jobs=1, sweeps=False, maps=False,
                  progress=False) == 1
    said = capsys.readouterr().out
    n = 1 + len(long_runs.TASKS) + len(precision.TASKS)
    assert f"verify: {n} runs, 0 reused" in said, said
    assert sorted(calls) == sorted(args for _, args in precision.TASKS.values())
    summary = (out / "summary.md").read_text()
    for name in long_runs.CASES:
        assert f"{name}: run error: error: RuntimeError: boom" in summary
    assert "float32" not in summary   # the fake float32 runs read the same as float64: their bounds hold
    # the extras that finished are reused on the next report, the failed ones are run again
    calls.clear()
    assert verify(out_dir=out, quick=False, cases=["pressure-gradient"], jobs=1, sweeps=False, maps=False,
                  progress=False) == 1
    assert f"{n} runs, {n - len(long_runs.TASKS)} reused" in capsys.readouterr().out and not calls
