"""Helpers shared by the case scripts: run a Simulation with outputs, VTK and divergence handling."""
from __future__ import annotations

import time
from dataclasses import dataclass

from sph.io import VtkSeries
from sph.simulation import SimulationDiverged


@dataclass
class RunOutcome:
    status: str
    reason: str | None
    n_steps: int
    wall_time_s: float
    stats: object


def run_simulation(sim, t_end: float, output_every: float, on_output=None, out_dir=None, vtk: bool = False,
                   progress: bool = True, desc: str = "sph", vtk_extra=None) -> RunOutcome:
    """Run ``sim`` to t_end; on divergence keep what was recorded and return status 'diverged'."""
    series = VtkSeries(out_dir) if (vtk and out_dir is not None) else None

    def output(s):
        if on_output is not None:
            on_output(s)
        if series is not None:
            series.write(s.pa, s.t, vtk_extra(s) if vtk_extra else None)

    t0 = time.perf_counter()
    status, reason = "ok", None
    try:
        sim.run(t_end, output_every, on_output=output, progress=progress, desc=desc)
    except SimulationDiverged as e:
        status, reason = "diverged", str(e)
        if series is not None:  # the last state, to see what blew up
            try:
                series.write(sim.pa, sim.t)
            except Exception:  # noqa: BLE001 - a broken state must not hide the divergence
                pass
    return RunOutcome(status, reason, sim.step_no, time.perf_counter() - t0, sim.stats)
