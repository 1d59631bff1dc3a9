"""Validated case configurations.

A case's config is a frozen dataclass whose fields are declared with :func:`param`
(default, bounds, choices, help).  :func:`apply_overrides` turns ``KEY=VALUE`` strings
into a new config and :func:`validate` checks every rule before any computing, raising
:class:`ConfigError` with one line that names the parameter and the rule.
"""
from __future__ import annotations

import dataclasses
import math
import os
from dataclasses import dataclass, field, fields

from .particles import BYTES_PER_PARTICLE_ESTIMATE


class ConfigError(ValueError):
    """Bad input: one line naming the parameter and the rule it breaks."""


def param(default, *, help: str = "", positive: bool = False, min=None, max=None, choices=None,
          nonnegative: bool = False):
    return field(default=default, metadata=dict(help=help, positive=positive, min=min, max=max,
                                                choices=choices, nonnegative=nonnegative))


@dataclass(frozen=True)
class StepConfig:
    """Parameters every time-stepping case accepts (ARCHITECTURE.md)."""

    dx: float = param(0.02, positive=True, help="particle spacing [m]")
    t_end: float = param(1.0, positive=True, help="end time [s]")
    h_factor: float = param(2.0, min=1.2, max=2.0, help="smoothing length over spacing h/dx")
    kernel: str = param("wendland", choices=("wendland", "cubic"), help="smoothing kernel")
    cfl: float = param(0.25, positive=True, max=1.5, help="time-step factor (acoustic CFL and force limit)")
    dt: float = param(0.0, nonnegative=True, help="fixed time step [s] overriding the adaptive one (0 = adaptive)")
    output_every: float = param(0.0, nonnegative=True, help="output interval [s] (0 = case default)")

    @property
    def h(self) -> float:
        return self.h_factor * self.dx

    def check(self) -> None:
        """Cross-field rules of a case; override and call super().check()."""

    @classmethod
    def quick(cls):
        """A coarse configuration for CI and the quick report."""
        return cls()


def _type_name(t) -> str:
    return {float: "a number", int: "an integer", str: "a string", bool: "true or false"}.get(t, str(t))


def _field_type(cfg_cls, f):
    t = f.type
    if isinstance(t, str):
        t = {"float": float, "int": int, "str": str, "bool": bool}.get(t, str)
    return t


def convert(cfg_cls, f, raw: str):
    t = _field_type(cfg_cls, f)
    s = raw.strip()
    if t is bool:
        low = s.lower()
        if low in ("1", "true", "yes", "on"):
            return True
        if low in ("0", "false", "no", "off"):
            return False
        raise ConfigError(f"parameter '{f.name}' must be true or false, got {raw!r}")
    if t is int:
        try:
            return int(s)
        except ValueError:
            raise ConfigError(f"parameter '{f.name}' must be an integer, got {raw!r}") from None
    if t is float:
        try:
            return float(s)
        except ValueError:
            raise ConfigError(f"parameter '{f.name}' must be a number, got {raw!r}") from None
    return s


def apply_overrides(cfg, pairs, case_name: str = ""):
    """Return cfg with ``KEY=VALUE`` overrides applied (not yet validated)."""
    known = {f.name: f for f in fields(cfg)}
    changes = {}
    for item in pairs or ():
        if "=" not in item:
            raise ConfigError(f"--set {item!r}: expected KEY=VALUE")
        key, raw = item.split("=", 1)
        key = key.strip()
        if key not in known:
            raise ConfigError(f"unknown parameter '{key}' for case {case_name or type(cfg).__name__}; "
                              f"known: {', '.join(sorted(known))}")
        if raw.strip() == "":
            raise ConfigError(f"parameter '{key}' has no value (use {key}=VALUE)")
        changes[key] = convert(type(cfg), known[key], raw)
    return dataclasses.replace(cfg, **changes)


def validate(cfg) -> None:
    """Check every field against its declared rule, then the case's cross-field rules."""
    for f in fields(cfg):
        v = getattr(cfg, f.name)
        md = f.metadata
        t = _field_type(type(cfg), f)
        if t in (float, int) and not isinstance(v, bool) and isinstance(v, (int, float)):
            if not math.isfinite(v):
                raise ConfigError(f"parameter '{f.name}' must be finite, got {v}")
            if md.get("positive") and not v > 0:
                raise ConfigError(f"parameter '{f.name}' must be > 0, got {v:g}")
            if md.get("nonnegative") and v < 0:
                raise ConfigError(f"parameter '{f.name}' must be >= 0, got {v:g}")
            if md.get("min") is not None and v < md["min"]:
                raise ConfigError(f"parameter '{f.name}' must be >= {md['min']:g}, got {v:g}")
            if md.get("max") is not None and v > md["max"]:
                raise ConfigError(f"parameter '{f.name}' must be <= {md['max']:g}, got {v:g}")
        elif t in (float, int):
            raise ConfigError(f"parameter '{f.name}' must be {_type_name(t)}, got {v!r}")
        if md.get("choices") is not None and v not in md["choices"]:
            raise ConfigError(f"parameter '{f.name}' must be one of {'|'.join(md['choices'])}, got {v!r}")
    cfg.check()


def check_memory(n_particles: float, dim: int, what: str = "dx") -> None:
    """Refuse a spacing whose particles would not fit in memory (before allocating)."""
    need = n_particles * BYTES_PER_PARTICLE_ESTIMATE[dim] * (1 + 2 ** dim)  # particles + neighbour lists
    try:
        avail = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_AVPHYS_PAGES")
    except (ValueError, OSError):
        avail = 16 * 2**30
    if need > 0.8 * avail:
        raise ConfigError(f"parameter '{what}' is too fine: about {n_particles:.3g} particles need "
                          f"~{need / 2**30:.1f} GiB, more than the {avail / 2**30:.1f} GiB available")


def describe(cfg_cls) -> list[tuple[str, str, object, str]]:
    """(name, type, default, help) of each parameter, for `sph cases -v` and the report."""
    out = []
    for f in fields(cfg_cls):
        out.append((f.name, _type_name(_field_type(cfg_cls, f)), f.default, f.metadata.get("help", "")))
    return out
