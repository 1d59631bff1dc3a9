"""Long runs that should stay still (issue 17, item 5): the hydrostatic tank held 20 s at the
default spacing and the tsunami-bowl basin with its piston still for 10 s (reports/long_runs.py,
bounds in reports/thresholds.toml).  Minutes each: slow tests, and the report's "long-run
stability" section."""
import pytest

from reports import long_runs
from reports.thresholds import check


@pytest.mark.slow
@pytest.mark.parametrize("name, fn", [(long_runs.CASES[0], long_runs.hydrostatic_hold),
                                      (long_runs.CASES[1], long_runs.basin_at_rest)])
def test_long_run_stays_still(name, fn):
    res = fn()
    verdicts = check(name, res["figures"], "full")
    assert len(verdicts) >= 3, "bounds missing from reports/thresholds.toml"
    bad = [v.line() for v in verdicts if not v.passed]
    assert not bad, bad
