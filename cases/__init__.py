"""Scenes: one module per case (``cases/<name_with_underscores>.py``).

A module is a case when it defines ``NAME``; modules whose names start with an
underscore hold shared helpers.  Discovery is by file, so adding a case needs no
registry edit.
"""
from __future__ import annotations

import importlib
import pkgutil
from functools import lru_cache


@lru_cache(maxsize=None)
def _module_names() -> tuple[str, ...]:
    return tuple(sorted(m.name for m in pkgutil.iter_modules(__path__) if not m.name.startswith("_")))


def case_names() -> list[str]:
    return [m.replace("_", "-") for m in _module_names()]


def get_case(name: str):
    """The case module for a case name (``dam-break-2d`` -> ``cases.dam_break_2d``)."""
    mod = name.replace("-", "_")
    if mod not in _module_names():
        from sph.config import ConfigError

        raise ConfigError(f"unknown case {name!r}; known: {', '.join(case_names())}")
    return importlib.import_module(f"cases.{mod}")
