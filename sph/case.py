"""What a case returns and how it is written to disk.

Every case module in ``cases/`` exposes ``NAME``, ``Config`` (a frozen dataclass,
see :mod:`sph.config`) and ``run(config, out_dir=None, vtk=False, progress=True) ->
CaseResult``.  The CLI, the tests and the report call that same function, so a
number in the report is the number the tests check.
"""
from __future__ import annotations

import dataclasses
import time
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path

import pandas as pd

from .io import write_csv, write_json


@dataclass
class CaseResult:
    case: str
    status: str                      # "ok" | "diverged"
    params: dict
    n_particles: int
    n_steps: int
    wall_time_s: float
    metrics: dict = field(default_factory=dict)
    series: dict = field(default_factory=dict)     # file name -> DataFrame
    reason: str | None = None                      # divergence message
    extra: dict = field(default_factory=dict)      # arrays for plots (not written)
    backend: str = field(default_factory=lambda: _backend())  # cpu | cuda: where the run stepped

    def metrics_json(self) -> dict:
        out = {"case": self.case, "status": self.status, "params": self.params,
               "n_particles": int(self.n_particles), "n_steps": int(self.n_steps),
               "wall_time_s": float(self.wall_time_s), "backend": self.backend}
        if self.reason:
            out["reason"] = self.reason
        for k, v in self.metrics.items():
            out[k] = v
        return out

    def write(self, out_dir) -> Path:
        out = Path(out_dir)
        out.mkdir(parents=True, exist_ok=True)
        for name, df in self.series.items():
            if isinstance(df, pd.DataFrame):
                write_csv(out / name, df)
        write_json(out / "metrics.json", self.metrics_json())
        return out


def _backend() -> str:
    from .simulation import default_backend
    return default_backend()


def config_params(cfg, **derived) -> dict:
    """Every parameter actually used: the config's fields plus derived values (h, c0, ...)."""
    d = dataclasses.asdict(cfg)
    d.update(derived)
    return d


@contextmanager
def stopwatch():
    t = {"start": time.perf_counter(), "s": 0.0}
    yield t
    t["s"] = time.perf_counter() - t["start"]
