"""The report enforces reports/thresholds.toml: a tightened bound in a copy makes verify fail."""
import re

from reports.build import observed_order, verify
from reports.thresholds import DEFAULT_PATH, check, load


def test_every_bound_names_a_known_case_and_has_a_source():
    from cases import case_names

    names = set(case_names())
    for b in load():
        # "case/aspect" and "case[param=value]" name a variant checked by that case's own tests
        assert b.case.split("/")[0].split("[")[0] in names, b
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
