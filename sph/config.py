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


# Magnitudes a number of the physical world in SI units takes (issue 17): a non-zero float
# parameter outside 1e-12..1e12, or an integer above 1e6 without a declared max, is a typo or a
# probe for overflow (rho = 1e-300 made p / rho^2 overflow and the metrics NaN; t_end = 1e308
# overflowed the output count); param(..., magnitude=(lo, hi)) widens it for a parameter.
MAGNITUDE = (1e-12, 1e12)
INT_MAX = 10**6
# A run whose step count would exceed this is refused before it starts (a lower bound on the
# count, from the case's own dt limits; 1e8 steps of the smallest scene take about a day).
MAX_STEPS = 10**8


def param(default, *, help: str = "", positive: bool = False, min=None, max=None, choices=None,
          nonnegative: bool = False, magnitude=MAGNITUDE):
    return field(default=default, metadata=dict(help=help, positive=positive, min=min, max=max,
                                                choices=choices, nonnegative=nonnegative, magnitude=magnitude))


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
    # a parameter the config derived from others (solitary-beach's dx = depth/20 by default) is derived again
    # from the new values, unless it is set itself
    again = {k: known[k].default for k in getattr(cfg, "_derived_fields", ()) if k not in changes}
    return dataclasses.replace(cfg, **again, **changes)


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
            lo, hi = md.get("magnitude") or MAGNITUDE
            if t is float and v != 0 and not lo <= abs(v) <= hi:
                raise ConfigError(f"parameter '{f.name}' must lie within {lo:g}..{hi:g} in magnitude "
                                  f"(SI units), got {v:g}")
            if t is int and md.get("max") is None and abs(v) > INT_MAX:
                raise ConfigError(f"parameter '{f.name}' must be at most {INT_MAX:g}, got {v:g}")
        elif t in (float, int) or (t is bool and not isinstance(v, bool)):
            raise ConfigError(f"parameter '{f.name}' must be {_type_name(t)}, got {v!r}")
        elif t is str and not isinstance(v, str):
            raise ConfigError(f"parameter '{f.name}' must be a string, got {v!r}")
        if t is int and isinstance(v, float) and v != int(v):
            raise ConfigError(f"parameter '{f.name}' must be an integer, got {v!r}")
        if md.get("choices") is not None and v not in md["choices"]:
            raise ConfigError(f"parameter '{f.name}' must be one of {'|'.join(md['choices'])}, got {v!r}")
    cfg.check()
    if isinstance(cfg, StepConfig):
        check_steps(cfg)


def _resolved(cfg):
    return cfg.resolved() if hasattr(cfg, "resolved") else cfg


def steps_estimate(cfg) -> tuple[float, str]:
    """A lower bound on a time-stepping run's step count, and the parameter that sets it.

    The step is at most each limit the configuration alone fixes (sph.integrate.time_step:
    acoustic cfl h / c0, viscous 0.125 h^2 / nu, diffusive 0.1 h^2 / alpha; a fixed ``dt``
    is the step), and every output time is hit by a step, so the run takes at least
    t_end / min(limits) and t_end / output_every steps.  Duck-typed over what a Config
    exposes (``resolved()``, ``end_time``, ``output_interval``, ``c0``, ``nu``,
    ``diffusivities()``), so a new case is covered without code here."""
    r = _resolved(cfg)
    t_end = float(getattr(r, "end_time", r.t_end))
    out = float(getattr(r, "output_interval", r.output_every) or 0.0)
    h = float(r.h)
    if r.dt > 0:
        steps, name = t_end / r.dt, "dt"
    else:
        limits = {}
        c0 = float(getattr(r, "c0", 0.0) or 0.0)
        if c0 > 0:
            limits["cfl"] = r.cfl * h / c0
        nu = getattr(r, "nu", 0.0)
        if isinstance(nu, (int, float)) and nu > 0:
            limits["nu"] = 0.125 * h * h / nu
        if hasattr(r, "diffusivities"):
            limits["dx"] = 0.1 * h * h / max(r.diffusivities())
        if not limits:
            return (t_end / out if out > 0 else 0.0), "output_every"
        name = min(limits, key=limits.get)
        steps = t_end / limits[name]
        # a tiny cfl names cfl; otherwise the run is long because t_end is
        name = "cfl" if name == "cfl" and r.cfl < 0.01 else "t_end"
    if out > 0 and t_end / out > steps:
        return t_end / out, "output_every"
    return steps, name


def check_steps(cfg) -> None:
    """Refuse a run whose step count would be absurd, before any computing (like check_memory)."""
    steps, name = steps_estimate(cfg)
    if not steps <= MAX_STEPS:  # also catches inf and nan
        raise ConfigError(f"parameter '{name}' ({getattr(_resolved(cfg), name):g}) makes the run take at least "
                          f"{steps:.3g} steps, more than {MAX_STEPS:.0e}: raise cfl or dt, or shorten t_end")


def or_default(value, default):
    """The "0 means default" idiom of case parameters declared ``param(0.0, nonnegative=True,
    help="...; 0 = gap/40")``: ``value`` when it is set (> 0), else ``default`` (derived from the
    other parameters, so the scene scales with them)."""
    return value if value > 0 else default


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
