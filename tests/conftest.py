import os

import pytest

os.environ.setdefault("MPLBACKEND", "Agg")


@pytest.fixture(scope="session")
def bounds():
    from reports.thresholds import load

    return load()


def assert_bounds(case: str, metrics, mode: str = "quick", *, metric: str | None = None,
                  kind: str | None = None, bounds=None):
    """Assert every bound of reports/thresholds.toml on ``case`` in ``mode`` holds for ``metrics``
    (a dict, or a CaseResult: its ``.metrics``), and that at least one applies.  ``metric``: only
    the bounds on that metric (a quantity the test measured itself); ``kind``: only "accuracy" or
    only "invariant" bounds.  Returns the verdicts, for checks of which bounds applied.

    The one way tests check bounds: ``from conftest import assert_bounds``."""
    from reports.thresholds import check, failures

    metrics = getattr(metrics, "metrics", metrics)
    verdicts = [v for v in check(case, metrics, mode, bounds)
                if (metric is None or v.bound.metric == metric) and (kind is None or v.bound.kind == kind)]
    what = " ".join(w for w in (kind, f"bound on {metric}" if metric else "bounds") if w)
    assert verdicts, f"no {what} for {case} in mode {mode}"
    bad = failures(verdicts)
    assert not bad, "; ".join(v.line() for v in bad)
    return verdicts
