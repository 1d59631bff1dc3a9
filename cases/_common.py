"""Helpers shared by the case scripts: run a Simulation with outputs, VTK, divergence handling,
checkpoints and restarts.

The measurement history API (issue 17).  A case measures in its ``on_output(sim)`` callback
and *returns* the row it measured, a dict of numbers (or None to record nothing)::

    def record(s):
        return {"t": s.t, "x_front": ..., "kinetic_energy": s.kinetic_energy()}

    out = run_simulation(sim, cfg.t_end, cfg.output_every, record, out_dir, vtk, progress)
    front = pd.DataFrame(out.rows, columns=[...])

``run_simulation`` collects the rows in output order (``outcome.rows``), saves them with each
checkpoint and restores them on ``sph run --restart``, so a restarted run ends with the rows of
the uninterrupted run.  A measurement that carries state from one output to the next beyond its
rows (a mask of particles that ever crossed a line, the best state so far) hands it over as
``keep={"name": obj}``: numpy arrays and dicts, saved likewise and restored *in place* (the
array's contents copied back, the dict updated), so the callback's closure sees them.

A case module run as a script ends in one call, ``if __name__ == "__main__": main(__name__)``
(:func:`main`).
"""
from __future__ import annotations

import sys
import time
from dataclasses import dataclass, field

import numpy as np

from sph import checkpoint
from sph.case import compile_seconds
from sph.config import ConfigError, apply_overrides, validate
from sph.io import VtkSeries
from sph.simulation import SimulationDiverged


@dataclass
class RunOutcome:
    status: str                      # "ok" | "diverged" | "interrupted"
    reason: str | None
    n_steps: int
    wall_time_s: float
    stats: object
    rows: list = field(default_factory=list)   # what on_output returned, one dict per output
    compile_s: float = 0.0                     # of wall_time_s: Numba compiling or loading from its cache


def _restore_in_place(keep: dict, saved: dict) -> None:
    for name, obj in keep.items():
        if name not in saved:
            raise ValueError(f"checkpoint lacks the measurement state {name!r}")
        if isinstance(obj, np.ndarray):
            obj[...] = saved[name]
        elif isinstance(obj, dict):
            obj.clear()
            obj.update(saved[name])
        else:
            raise TypeError(f"keep[{name!r}] must be a numpy array or a dict, got {type(obj).__name__}")


def run_simulation(sim, t_end: float, output_every: float, on_output=None, out_dir=None, vtk: bool = False,
                   progress: bool = True, desc: str = "sph", vtk_extra=None, keep=None, on_step=None) -> RunOutcome:
    """Run ``sim`` to t_end; on divergence keep what was recorded and return status 'diverged'.

    ``on_output(sim)`` is called at every output time; a dict it returns is one row of
    ``outcome.rows``.  Under ``sph run`` (a :func:`sph.checkpoint.control` is active) the run
    checkpoints every ``--checkpoint-every`` seconds of wall time, continues from DIR's checkpoint
    with ``--restart``, and on SIGINT/SIGTERM stops at the end of the current step with a
    checkpoint and status 'interrupted'."""
    series = VtkSeries(out_dir) if (vtk and out_dir is not None) else None
    keep = keep or {}
    rows: list = []
    ctl = checkpoint.active() if out_dir is not None else None

    def output(s):
        if on_output is not None:
            row = on_output(s)
            if row is not None:
                rows.append(row)
        if series is not None:
            series.write(s.pa, s.t, vtk_extra(s) if vtk_extra else None)

    k_run = 0
    if ctl is not None:
        k_run, ctl.n_runs = ctl.n_runs, ctl.n_runs + 1

    def write_checkpoint(s):
        checkpoint.save(ctl, k_run, {"sim": s.state(), "rows": rows, "keep": keep,
                                     "vtk_frames": list(series.frames) if series is not None else []})

    saved = checkpoint.load(out_dir, k_run) if (ctl is not None and ctl.restart) else None
    if saved is not None:  # a simulation that had finished before the stop ends at once, its rows restored
        sim.load_state(saved["sim"])
        rows.extend(saved["rows"])
        _restore_in_place(keep, saved["keep"])
        if series is not None:
            series.frames = list(saved["vtk_frames"])
    after_step = checkpoint.StepWatch(ctl, write_checkpoint) if ctl is not None else None
    if on_step is not None:
        stop_watch = after_step

        def after_step(s):
            on_step(s)
            return stop_watch(s) if stop_watch is not None else False

    t0, c0 = time.perf_counter(), compile_seconds()
    status, reason = "ok", None
    try:
        sim.run(t_end, output_every, on_output=output, progress=progress, desc=desc, after_step=after_step)
        if ctl is not None and ctl.stop_signal is not None:
            status, reason = "interrupted", (f"stopped by signal {ctl.stop_signal} at step {sim.step_no}, "
                                             f"t = {sim.t:.6g} s; continue with sph run --restart {out_dir}")
        elif ctl is not None:  # a later simulation of the case may yet be stopped: keep this one's end
            write_checkpoint(sim)
    except SimulationDiverged as e:
        status, reason = "diverged", str(e)
        if series is not None:  # the last state, to see what blew up
            try:
                series.write(sim.pa, sim.t)
            except Exception:  # noqa: BLE001 - a broken state must not hide the divergence
                pass
    return RunOutcome(status, reason, sim.step_no, time.perf_counter() - t0, sim.stats, rows,
                      compile_seconds() - c0)


def main(module_name: str, argv=None) -> int:
    """``python -m cases.<case> [--quick] [KEY=VALUE ...]``: the case's default (or quick) config
    with the overrides, validated, run; then its status, cost and metrics, one per line.  A bad
    parameter prints its one-line ConfigError and returns 2, as ``sph run`` does."""
    mod = sys.modules[module_name]
    args = sys.argv[1:] if argv is None else list(argv)
    try:
        cfg = apply_overrides(mod.Config.quick() if "--quick" in args else mod.Config(),
                              [a for a in args if a != "--quick"], mod.NAME)
        validate(cfg)
    except ConfigError as e:
        print(f"{mod.NAME}: error: {e}")
        return 2
    r = mod.run(cfg)
    print(r.status, r.reason, f"{r.wall_time_s:.1f} s", r.n_steps, "steps", r.n_particles, "particles")
    for k, v in r.metrics.items():
        print(f"    {k:28s} {v:.6g}")
    return 0
