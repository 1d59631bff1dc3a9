"""Tolerances: the one place they live is ``reports/thresholds.toml``.

Each ``[[bound]]`` names a case, a metric, a mode (``quick``, ``full`` or ``both``), a
``max`` and/or ``min``, and ``source`` (where the value comes from).  The report, the
tests and ``sph verify`` all check results through :func:`check`.

Two kinds of bound (``kind``):

* ``"accuracy"`` (the default): a measurement against a reference that can fail when the
  physics or the numerics get worse;
* ``"invariant"``: a property that holds by construction (constant masses, a wall temperature
  the update never touches, an energy ledger summing the same antisymmetric pairs, a
  configuration value, bit-identity of two backends).  It still guards against a broken
  implementation, but it says nothing about accuracy, so the report lists it apart.

An invariant is written either as ``[[invariant]]`` (same keys as ``[[bound]]``) or as a
``[[bound]]`` with ``kind = "invariant"``; both load the same.  :func:`accuracy` and
:func:`invariants` split a list of verdicts.
"""
from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass
from pathlib import Path

DEFAULT_PATH = Path(__file__).with_name("thresholds.toml")


@dataclass(frozen=True)
class Bound:
    case: str
    metric: str
    mode: str = "both"
    max: float | None = None
    min: float | None = None
    source: str = ""
    kind: str = "accuracy"

    def applies(self, case: str, mode: str) -> bool:
        return self.case == case and self.mode in ("both", mode)

    def describe(self) -> str:
        parts = []
        if self.min is not None:
            parts.append(f">= {self.min:g}")
        if self.max is not None:
            parts.append(f"<= {self.max:g}")
        return " and ".join(parts)


@dataclass(frozen=True)
class Verdict:
    bound: Bound
    value: float | None
    passed: bool

    def line(self) -> str:
        v = "missing" if self.value is None else f"{self.value:.4g}"
        return (f"{self.bound.case}: {self.bound.metric} = {v} "
                f"({'ok' if self.passed else 'FAILS'} {self.bound.describe()})")


KINDS = ("accuracy", "invariant")


def load(path: Path | str | None = None) -> list[Bound]:
    data = tomllib.loads(Path(path or DEFAULT_PATH).read_text())
    out = []
    entries = [(b, b.get("kind", "accuracy")) for b in data.get("bound", [])]
    entries += [(b, b.get("kind", "invariant")) for b in data.get("invariant", [])]
    for b, kind in entries:
        if b.get("mode", "both") not in ("quick", "full", "both"):
            raise ValueError(f"thresholds: mode must be quick|full|both in {b}")
        if "max" not in b and "min" not in b:
            raise ValueError(f"thresholds: bound without max or min: {b}")
        if kind not in KINDS:
            raise ValueError(f"thresholds: kind must be one of {'|'.join(KINDS)} in {b}")
        if not b.get("source"):
            raise ValueError(f"thresholds: bound without its source: {b}")
        out.append(Bound(b["case"], b["metric"], b.get("mode", "both"), b.get("max"), b.get("min"),
                         b.get("source", ""), kind))
    return out


def check(case: str, metrics: dict, mode: str, bounds: list[Bound] | None = None) -> list[Verdict]:
    """Verdicts of every bound for this case and mode; a missing or non-finite metric fails."""
    bounds = load() if bounds is None else bounds
    out = []
    for b in bounds:
        if not b.applies(case, mode):
            continue
        v = metrics.get(b.metric)
        ok = v is not None and isinstance(v, (int, float)) and math.isfinite(v)
        if ok and b.max is not None:
            ok = v <= b.max
        if ok and b.min is not None:
            ok = v >= b.min
        out.append(Verdict(b, None if v is None else float(v), bool(ok)))
    return out


def failures(verdicts: list[Verdict]) -> list[Verdict]:
    return [v for v in verdicts if not v.passed]


def accuracy(verdicts: list[Verdict]) -> list[Verdict]:
    """The verdicts of measurements that can fail (kind "accuracy")."""
    return [v for v in verdicts if v.bound.kind == "accuracy"]


def invariants(verdicts: list[Verdict]) -> list[Verdict]:
    """The verdicts of properties that hold by construction (kind "invariant")."""
    return [v for v in verdicts if v.bound.kind == "invariant"]
