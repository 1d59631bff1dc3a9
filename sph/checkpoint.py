"""Checkpoints, restarts and clean stops of ``sph run``.

A run's control (:func:`control`, installed by the CLI around ``case.run``) says where the run
writes, how often it checkpoints (seconds of wall time) and whether it restarts; it also turns
SIGINT and SIGTERM into a *stop request* that the step loop honours at the end of the current
step (``Simulation.run(after_step=...)``), so a stopped run leaves a consistent state behind.

``cases._common.run_simulation`` writes the checkpoint: ``DIR/checkpoint/state.pkl`` holds
``Simulation.state()`` (particles, forces, integrator stage, clock, Verlet list, statistics),
the case's measurement rows and the arrays it keeps between outputs, and the VTK frames written
so far; ``DIR/checkpoint/run.json`` the case name and its configuration, so ``sph run --restart
DIR`` needs nothing else.  Every file is written to a temporary name, fsynced and renamed
(:func:`sph.io.atomic_write`), so a run killed at any instant (even by SIGKILL) leaves either
the previous checkpoint or the new one, never half of one.

A checkpoint is a pickle: restart only from folders you trust, as you would run their code.
"""
from __future__ import annotations

import json
import pickle
import signal
import threading
import time
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path

from .io import atomic_write

DEFAULT_EVERY_S = 600.0          # issue 17: a checkpoint every 10 minutes of wall time by default
EXIT_SIGNAL = {signal.SIGINT: 130, signal.SIGTERM: 143}   # 128 + signal number, the shell convention
STATE_FILE, RUN_FILE = "state.pkl", "run.json"


@dataclass
class Control:
    """What ``sph run`` asked of the run now in progress."""

    out_dir: Path
    every_s: float = DEFAULT_EVERY_S
    restart: bool = False
    stop_signal: int | None = None        # the signal that asked the run to stop, if any
    stop_at_step: int | None = None       # stop as SIGINT would once this step is done (scripts, tests)
    info: dict = field(default_factory=dict)   # case, config, vtk: written beside the state (run.json)
    n_written: int = 0                    # checkpoints written by this process
    n_runs: int = 0                       # run_simulation calls so far (a case may run several)

    @property
    def dir(self) -> Path:
        return Path(self.out_dir) / "checkpoint"

    def exit_code(self) -> int:
        return EXIT_SIGNAL.get(self.stop_signal, 130)


_LOCAL = threading.local()   # one run control per thread (a Dask worker may run runs in threads)


def active() -> Control | None:
    """The control of the run in progress (None outside ``sph run``: no checkpoints, no signals)."""
    return getattr(_LOCAL, "ctl", None)


@contextmanager
def control(out_dir, every_s: float = DEFAULT_EVERY_S, restart: bool = False, info: dict | None = None,
            stop_at_step: int | None = None):
    """Install a run control and the SIGINT/SIGTERM stop handlers for the duration of a run."""
    ctl = Control(Path(out_dir), every_s, restart, info=dict(info or {}), stop_at_step=stop_at_step)

    def request_stop(signum, frame):
        if ctl.stop_signal is not None:   # a second signal: stop now, the checkpoint may be older
            raise KeyboardInterrupt
        ctl.stop_signal = signum

    # signal handlers can only be set from the main thread: a run inside a worker thread (sph sweep on
    # Dask) is stopped by its scheduler, not by signals, and keeps its checkpoints
    main = threading.current_thread() is threading.main_thread()
    old = {s: signal.signal(s, request_stop) for s in EXIT_SIGNAL} if main else {}
    _LOCAL.ctl = ctl
    try:
        yield ctl
    finally:
        _LOCAL.ctl = None
        for s, h in old.items():
            signal.signal(s, h)


def write_run_info(out_dir, case: str, config: dict, vtk: bool) -> None:
    """DIR/checkpoint/run.json: what ``--restart DIR`` rebuilds the run from."""
    d = Path(out_dir) / "checkpoint"
    d.mkdir(parents=True, exist_ok=True)
    atomic_write(d / RUN_FILE, json.dumps({"case": case, "config": config, "vtk": bool(vtk)}, indent=2) + "\n")


def read_run_info(out_dir) -> dict:
    """The case, configuration and options of the run checkpointed in DIR (raises FileNotFoundError,
    ValueError on a malformed file)."""
    info = json.loads((Path(out_dir) / "checkpoint" / RUN_FILE).read_text())
    if not isinstance(info, dict) or not isinstance(info.get("case"), str) or not isinstance(info.get("config"), dict):
        raise ValueError("run.json must hold an object with 'case' and 'config'")
    return info


def _state_path(out_dir, k: int) -> Path:
    """The k-th simulation of a case (most run one; some run a second, e.g. a comparison form)."""
    return Path(out_dir) / "checkpoint" / (STATE_FILE if k == 0 else f"state_{k}.pkl")


def save(ctl: Control, k: int, payload: dict) -> Path:
    """Write the k-th simulation's checkpoint (and run.json once) atomically."""
    d = ctl.dir
    d.mkdir(parents=True, exist_ok=True)
    if ctl.info and not (d / RUN_FILE).exists():
        write_run_info(ctl.out_dir, ctl.info["case"], ctl.info["config"], ctl.info.get("vtk", False))
    path = atomic_write(_state_path(ctl.out_dir, k), pickle.dumps(payload, protocol=pickle.HIGHEST_PROTOCOL))
    ctl.n_written += 1
    return path


def load(out_dir, k: int = 0) -> dict | None:
    """The k-th simulation's checkpoint, None when that simulation had not started."""
    p = _state_path(out_dir, k)
    return pickle.loads(p.read_bytes()) if p.exists() else None


def has_state(out_dir) -> bool:
    return _state_path(out_dir, 0).exists()


def discard(out_dir) -> None:
    """Remove DIR/checkpoint/ once a run has finished (ok or diverged): nothing left to continue."""
    import shutil

    shutil.rmtree(Path(out_dir) / "checkpoint", ignore_errors=True)


class StepWatch:
    """The ``after_step`` of one run: checkpoint every ``every_s`` seconds of wall time, and on a
    stop request checkpoint and tell the step loop to stop (returns True)."""

    def __init__(self, ctl: Control, write):
        self.ctl, self.write = ctl, write
        self.last = time.perf_counter()

    def __call__(self, sim) -> bool:
        ctl = self.ctl
        if ctl.stop_at_step is not None and sim.step_no >= ctl.stop_at_step and ctl.stop_signal is None:
            ctl.stop_signal = signal.SIGINT
        if ctl.stop_signal is not None:
            self.write(sim)
            return True
        now = time.perf_counter()
        if now - self.last >= ctl.every_s:
            self.write(sim)
            self.last = now
        return False
