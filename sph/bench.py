"""``sph bench``: particle-steps per second of a scene, compile time excluded.

Runs S steps of the dam break scaled to about N particles (fluid and walls) after a
warm-up, and reports particle-steps per second, neighbour interactions per second (pairs
inside the kernel support, both passes of a step), the time split by phase, the compile
(or cache-load) time of the first evaluation and step separately, and the memory per
particle (arrays held by the simulation, and the process's peak resident set).

The scene is the same ``cases._dam_break`` builds for ``sph run dam-break-2d``; the steps
measured are the first S after release (the column collapsing), at the adaptive dt.

Time to solution is reported beside the throughput: a faster step that must be taken more
often is no gain to a user.  ``steps_per_sim_s`` = S / sum(dt) over the timed steps (the
scene's dt, set by its sound speed and time-step factor), ``wall_s_per_sim_s`` = wall / sum(dt),
and ``wall_s_to_t_end_estimate`` = that times the scene's t_end (an estimate at the early
dt: later in the run dt shrinks a little as the flow speeds up).  ``fluid_particle_steps_per_s``
counts fluid particles only (walls are cheaper and are not what a user asks for).
"""
from __future__ import annotations

import json
import math
import os
import resource
import sys
import time


def _scene(case: str, n_target: int, integrator: str = "kdk"):
    from cases import _dam_break as db
    from cases import get_case

    mod = get_case(case)
    dim = 3 if case.endswith("3d") else 2

    def count(n_across):
        cfg = mod.Config(n_across=n_across, integrator=integrator).resolved()
        return cfg, db.estimate_particles(cfg, dim)

    lo, hi = 4, 4000
    while hi - lo > 1:  # particle count grows monotonically with n_across
        mid = (lo + hi) // 2
        if count(mid)[1] < n_target:
            lo = mid
        else:
            hi = mid
    cfg = min((count(lo), count(hi)), key=lambda c: abs(c[1] - n_target))[0]
    return cfg, dim, db.make_simulation(cfg, dim)


def measure(case="dam-break-2d", particles=100_000, steps=100, threads=0, backend="cpu", integrator="kdk") -> dict:
    import numba

    from .simulation import set_default_backend

    if backend == "cuda":
        from .cuda import unavailable_reason

        reason = unavailable_reason()
        if reason:
            raise SystemExit(f"sph: error: --backend cuda: {reason}")
    if threads:
        numba.set_num_threads(threads)
    t0 = time.perf_counter()
    set_default_backend(backend)
    try:
        cfg, dim, sim = _scene(case, particles, integrator)
    finally:
        set_default_backend("cpu")
    t_build = time.perf_counter() - t0
    pa = sim.pa
    t0 = time.perf_counter()
    sim.evaluate()
    dt, _ = sim.stable_dt()
    sim.step(dt)
    compile_s = time.perf_counter() - t0
    for _ in range(3):  # warm-up: caches, page faults, first neighbour rebuilds
        sim.step(sim.stable_dt()[0])
    for k in sim.stats.split:
        sim.stats.split[k] = 0.0
    builds0 = sim.n_builds
    pairs = 0
    step_s = []
    sim_time = 0.0
    limits = {}
    t0 = time.perf_counter()
    for _ in range(steps):
        t1 = time.perf_counter()
        dt, limit = sim.stable_dt()
        sim.step(dt)
        step_s.append(time.perf_counter() - t1)
        sim_time += dt
        limits[limit] = limits.get(limit, 0) + 1
        pairs += sim.stats.n_pairs_last  # listed pairs (no copy of a device list)
    wall = time.perf_counter() - t0
    step_median = sorted(step_s)[len(step_s) // 2]
    n = pa.n
    n_fluid = int(pa.fluid.sum())
    nbytes = pa.nbytes() + sim.acc.nbytes + sim.drho.nbytes + sim.dH.nbytes + sim.L.nbytes
    nbytes += sim._x0.nbytes + sim._v0.nbytes + sim._rho0.nbytes  # the PEC corrector's copy of t_n
    n_listed = sim.stats.n_pairs_last
    nbytes += 8 * (n + 1) + 4 * n_listed + (sim._x_built.nbytes if sim._x_built is not None else 0)
    device_nbytes = sim.device_nbytes() if backend == "cuda" else 0
    t0 = time.perf_counter()
    for _ in range(3):  # one full rebuild, timed apart: the skin makes rebuilds rare early in the run
        sim.grid.build(pa.x, pa.kind)
    build_ms = 1e3 * (time.perf_counter() - t0) / 3
    start, _ = sim.neighbours  # pairs listed in fluid rows: the work a user's fluid costs
    fi = sim.index["fluid"]
    fluid_pairs = int((start[fi + 1] - start[fi]).sum())
    split = {k: v / steps for k, v in sim.stats.split.items()}
    passes = 2 if sim.plan.density_rate is not None else 1  # kdk: density + force pass; pec: one fused pass
    return {
        "case": case, "backend": backend, "threads": numba.get_num_threads(), "particles": n,
        "integrator": integrator, "neighbour_passes_per_step": passes,
        "cuda_simulator": backend == "cuda" and os.environ.get("NUMBA_ENABLE_CUDASIM", "0") == "1",
        "fluid_particles": n_fluid, "dx": cfg.dx, "h_factor": cfg.h_factor, "kernel": cfg.kernel,
        "steps": steps, "wall_s": wall, "step_ms": 1e3 * wall / steps,
        "particle_steps_per_s": n * steps / wall,
        "particle_steps_per_s_median_step": n / step_median,  # robust to a shared machine's hiccups
        "fluid_particle_steps_per_s": n_fluid * steps / wall,
        "cfl": cfg.cfl, "c0": cfg.c0, "dt_mean_s": sim_time / steps, "dt_limits": limits,
        "steps_per_sim_s": steps / sim_time, "wall_s_per_sim_s": wall / sim_time,
        "t_end_s": cfg.t_end, "wall_s_to_t_end_estimate": wall / sim_time * cfg.t_end,
        "interactions_per_s": passes * pairs / wall,
        "neighbours_per_particle": n_listed / n,
        # fluid rows' listed pairs x passes per second (the last list; walls' rows are the rest)
        "fluid_interactions_per_s": passes * fluid_pairs * steps / wall,
        "fluid_row_pair_fraction": fluid_pairs / max(1, n_listed),
        "neighbour_rebuilds": sim.n_builds - builds0,
        "neighbour_build_ms": build_ms,
        "compile_s": compile_s, "scene_build_s": t_build,
        "bytes_per_particle": nbytes / n,
        "device_bytes_per_particle": device_nbytes / n,
        "peak_rss_bytes_per_particle": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024 / n,
        "split": split,
        "split_fraction": {k: v / (wall / steps) for k, v in split.items()},
    }


def _print(r: dict) -> None:
    print(f"{r['case']} [{r['backend']}, {r['threads']} threads, {r['integrator']}]: {r['particles']} particles "
          f"({r['fluid_particles']} fluid), {r['steps']} steps")
    print(f"  {r['particle_steps_per_s'] / 1e6:.3f} M particle-steps/s   {r['step_ms']:.2f} ms/step   "
          f"{r['interactions_per_s'] / 1e6:.1f} M interactions/s   {r['neighbours_per_particle']:.1f} listed neighbours")
    print(f"  {r['fluid_particle_steps_per_s'] / 1e6:.3f} M fluid particle-steps/s   time to solution: "
          f"{r['steps_per_sim_s']:.4g} steps per simulated s (dt {r['dt_mean_s']:.3g} s, cfl {r['cfl']:g}, "
          f"c0 {r['c0']:.3g} m/s), {r['wall_s_per_sim_s']:.3g} wall s per simulated s, "
          f"about {r['wall_s_to_t_end_estimate']:.3g} s to t_end = {r['t_end_s']:.3g} s")
    print(f"  compile/cache load {r['compile_s']:.1f} s   memory {r['bytes_per_particle']:.0f} B/particle "
          f"(peak RSS {r['peak_rss_bytes_per_particle']:.0f} B/particle)   rebuilds {r['neighbour_rebuilds']}, "
          f"one rebuild {r['neighbour_build_ms']:.1f} ms")
    print("  split: " + ", ".join(f"{k} {100 * v:.0f}%" for k, v in r["split_fraction"].items()))


def main(args) -> int:
    if args.scaling:
        return scaling(args)
    r = measure(args.case, args.particles, args.steps, args.threads, args.backend, args.integrator)
    if args.json:
        print(json.dumps(r))
    else:
        _print(r)
    return 0


def scaling(args) -> int:
    """Cost per particle-step over N (all threads) and the thread speed-up at args.particles,
    each measurement in a fresh process so memory and thread pools do not interfere."""
    import subprocess

    rows = []
    n_max = os.cpu_count() or 1
    plan = [(n, 0) for n in (10_000, 30_000, 100_000, 300_000, 1_000_000)]
    plan += [(args.particles, t) for t in range(1, n_max + 1)]
    for n, t in plan:
        steps = max(10, min(args.steps, int(2e7 / n)))
        cmd = [sys.executable, "-m", "sph", "bench", "--case", args.case, "--particles", str(n),
               "--steps", str(steps), "--threads", str(t), "--integrator", args.integrator, "--json"]
        out = subprocess.run(cmd, capture_output=True, text=True)
        if out.returncode != 0:
            print(out.stderr.strip().splitlines()[-1] if out.stderr else "bench failed", file=sys.stderr)
            continue
        rows.append(json.loads(out.stdout.strip().splitlines()[-1]))
        r = rows[-1]
        print(f"N={r['particles']:>8d} threads={r['threads']}  {r['particle_steps_per_s'] / 1e6:7.3f} M p-steps/s  "
              f"{1e9 / r['particle_steps_per_s']:8.1f} ns/particle-step  "
              f"{r['fluid_particle_steps_per_s'] / 1e6:7.3f} M fluid p-steps/s  "
              f"nbr {100 * r['split_fraction']['neighbours']:.0f}%  "
              f"{r['bytes_per_particle']:.0f} B/p", flush=True)
    if args.json:
        print(json.dumps(rows))
    base = [r for r in rows if r["threads"] == 1 and r["particles"] == rows[-1]["particles"]]
    best = [r for r in rows if r["threads"] == n_max and r["particles"] == rows[-1]["particles"]]
    if base and best:
        print(f"thread speed-up {n_max}/1 at N={best[-1]['particles']}: "
              f"{best[-1]['particle_steps_per_s'] / base[-1]['particle_steps_per_s']:.2f}x")
    sweep = [r for r in rows[:5] if r["threads"] == n_max]
    if len(sweep) > 1:
        ns = [1e9 / r["particle_steps_per_s"] for r in sweep]
        print(f"cost per particle-step over N = {sweep[0]['particles']}..{sweep[-1]['particles']}: "
              f"{min(ns):.0f}..{max(ns):.0f} ns, spread {100 * (max(ns) / min(ns) - 1):.0f}% "
              f"(O(N) means a constant)")
    return 0


__all__ = ["measure", "main", "math"]
