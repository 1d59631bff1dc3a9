"""The default-spacing ("full") bounds of the cheap cases, checked in CI (issue 13 item 8).

``make test`` runs ``pytest -m "not slow"``, which once skipped every full-mode bound of
reports/thresholds.toml: the figures the README quotes at the default spacing were checked by
nobody.  These cases are cheap enough at their defaults to run in CI (about 1 min together on
one core); the expensive ones (hydrostatic bowl, dam breaks, surface tension, bimaterial) stay
behind @pytest.mark.slow and in ``sph verify``.  The README lists which bounds CI checks at
which spacing.
"""
import pytest
from conftest import assert_bounds

from cases import conduction_2d, couette_fixed, couette_moving, pressure_gradient

#: The cases whose default configuration CI runs, with the spacing that default means.
CI_FULL_CASES = [
    pytest.param(pressure_gradient, id="pressure-gradient dx=0.1"),
    pytest.param(couette_fixed, id="couette-fixed gap/40"),
    pytest.param(couette_moving, id="couette-moving gap/40"),
    pytest.param(conduction_2d, id="conduction-2d length/100", marks=pytest.mark.slow),  # 46 s (CI over 20 min on the 2-core AMD machine of 2026-12-18)
]


@pytest.mark.parametrize("case", CI_FULL_CASES)
def test_default_spacing_meets_the_full_bounds(case):
    """Every full-mode bound (accuracy and invariants) of the case at its own defaults."""
    r = case.run(case.Config(), progress=False)
    assert r.status == "ok", r.reason
    verdicts = assert_bounds(case.NAME, r, "full")
    assert any(v.bound.mode == "full" for v in verdicts), f"no full-mode bound for {case.NAME}"
