"""The verification report: run every case, plot agreement, enforce thresholds, chart
accuracy against cost, and map where each method fails.

Holds no physics: it calls the same ``cases.<name>.run`` the tests and ``sph run`` call,
and reads every tolerance from ``reports/thresholds.toml``.

A case module may declare, besides ``run`` and ``plot``:

- ``SWEEP = dict(metric=..., dx=(...), quick_dx=(...), variants={label: {param: value}}, order=p)``
  for the accuracy-against-cost chart (error against wall time, one line per variant);
- ``stability_map(quick) -> dict(title, x_param, x_values, y_label, y_values: {label: overrides},
  noise_metric, noise_bound, base: overrides, x_to_overrides: callable | None)`` for a grid of
  runs classified stable / noisy / diverged.  ``noise_bound`` is an upper limit the case states
  itself; a limit that lives in thresholds.toml is named instead, ``noise_bound_from=dict(case,
  metric, mode)``, and read here (:func:`noise_limits`): cases never import reports.
"""
from __future__ import annotations

import dataclasses
import html
import math
import os
import platform
import shutil
import time
import traceback
from pathlib import Path

import numpy as np
import pandas as pd

from reports import thresholds as th

CSS = """
body{font-family:system-ui,-apple-system,Segoe UI,Helvetica,Arial,sans-serif;max-width:1100px;margin:2em auto;
padding:0 1em;color:#1b1f24;line-height:1.45}
h1{font-size:1.7em;margin-bottom:.2em} h2{border-bottom:2px solid #d0d7de;padding-bottom:.2em;margin-top:2em}
h3{margin-top:1.4em} table{border-collapse:collapse;margin:.6em 0;font-size:.92em}
td,th{border:1px solid #d0d7de;padding:.25em .6em;text-align:left} th{background:#f6f8fa}
.pass{color:#1a7f37;font-weight:600} .fail{color:#cf222e;font-weight:600} .warn{color:#9a6700;font-weight:600}
img{max-width:100%;border:1px solid #eee;margin:.4em 0} .small{color:#57606a;font-size:.88em}
pre{background:#f6f8fa;padding:.6em;overflow-x:auto;font-size:.85em;white-space:pre-wrap}
.grid{display:flex;flex-wrap:wrap;gap:1em} .grid img{max-width:48%}
"""


# ------------------------------------------------------------------------------ tasks
def _task_config(task: dict):
    """The case module and validated config of a task (raises ConfigError)."""
    from cases import get_case
    from sph.config import apply_overrides, validate

    mod = get_case(task["case"])
    cfg = mod.Config.quick() if task["quick"] else mod.Config()
    sets = [f"{k}={v}" for k, v in task.get("overrides", {}).items()]
    cfg = apply_overrides(cfg, sets, task["case"])
    validate(cfg)
    return mod, cfg


#: the report's runs outside the cases' own (full report only), run beside them in the same pool and reused the
#: same way: kind "extra", the function ``fn`` (module:name) of a section module called with ``args``.  Until
#: 2026-12-24 session 25 the sections ran them one after another once every case had finished (about 8 min).
EXTRA_MODULES = ("reports.long_runs", "reports.precision")


def _extra_tasks(quick: bool) -> list[dict]:
    import importlib

    if quick:
        return []
    return [dict(case=label, kind="extra", quick=False, fn=f"{m}:{fn}", args=list(args))
            for m in EXTRA_MODULES for label, (fn, args) in importlib.import_module(m).TASKS.items()]


def _run_extra(task: dict) -> dict:
    import importlib

    t0 = time.perf_counter()
    module, fn = task["fn"].split(":")
    value = getattr(importlib.import_module(module), fn)(*task["args"])
    return {"ok": True, "status": "ok", "reason": None, "metrics": {}, "params": {}, "value": value,
            "wall_time_s": time.perf_counter() - t0, "n_particles": 0, "n_steps": 0}


def extra_values(results, module: str) -> dict:
    """{label: what the extra task returned, or its error line} of ``module``'s extra tasks."""
    return {r["task"]["case"]: r["value"] if r.get("status") == "ok" else f"{r['status']}: {r['reason']}"
            for r in results if r["task"]["kind"] == "extra" and r["task"]["fn"].startswith(module + ":")}


def _run_task(task: dict) -> dict:
    """Run one case configuration (or an extra task) in a worker process; never raises."""
    t0 = time.perf_counter()
    try:
        if task["kind"] == "extra":
            out = _run_extra(task)
            out["task"], out["elapsed_s"] = task, time.perf_counter() - t0
            return out
        mod, cfg = _task_config(task)
        out_dir = task.get("out_dir")
        res = mod.run(cfg, out_dir=out_dir, vtk=task.get("vtk", False), progress=False)
        if out_dir is not None:
            res.write(out_dir)
        out = {"ok": True, "status": res.status, "reason": res.reason, "metrics": res.metrics,
               "params": res.params, "wall_time_s": res.wall_time_s, "n_particles": res.n_particles,
               "n_steps": res.n_steps}
        if task["kind"] == "main":
            out["result"] = res
        if task.get("vtk") and out_dir is not None and res.status == "ok":
            try:
                from sph.render import render_case_media

                out["media"] = [str(p) for p in (render_case_media(out_dir) or [])]
            except Exception as e:  # noqa: BLE001 - a picture is never a failure of the physics
                out["media_error"] = f"{type(e).__name__}: {e}"
    except Exception as e:  # noqa: BLE001 - one broken case must not hide the others
        out = {"ok": False, "status": "error", "reason": f"{type(e).__name__}: {e}",
               "traceback": traceback.format_exc(), "metrics": {}, "params": {}, "wall_time_s": 0.0,
               "n_particles": 0, "n_steps": 0}
    out["task"] = task
    out["elapsed_s"] = time.perf_counter() - t0
    return out


def _plan(names, quick, sweeps, maps, out_dir) -> list[dict]:
    from cases import get_case

    tasks = []
    for name in names:
        mod = get_case(name)
        media = getattr(mod, "MEDIA", False)
        tasks.append(dict(case=name, kind="main", quick=quick, overrides={},
                          out_dir=str(out_dir / "cases" / name), vtk=bool(media)))
        sw = getattr(mod, "SWEEP", None) if sweeps else None
        if sw:
            dxs = sw.get("quick_dx", sw["dx"]) if quick else sw["dx"]
            variants = sw.get("variants") or {"default": {}}
            for label, ov in variants.items():
                for dx in dxs:
                    tasks.append(dict(case=name, kind="sweep", quick=quick, variant=label,
                                      overrides={**ov, "dx": dx}, metric=sw["metric"]))
        smap = getattr(mod, "stability_map", None) if maps else None
        if smap:
            spec = smap(quick)
            for ylab, yov in spec["y_values"].items():
                for xv in spec["x_values"]:
                    xov = spec["x_to_overrides"](xv) if spec.get("x_to_overrides") else {spec["x_param"]: xv}
                    tasks.append(dict(case=name, kind="map", quick=quick, x=xv, y=ylab,
                                      overrides={**spec.get("base", {}), **yov, **xov}))
    return tasks


def _task_key(task: dict) -> str | None:
    """A run's identity for reuse: case, validated config, code version, and what it writes
    (None when the task's config is invalid: it is run, and fails, again)."""
    import hashlib
    import importlib
    import json

    from sph.sweep import code_version, run_key

    if task["kind"] == "extra":   # its section module is outside the code version's folders: hash it too
        module = importlib.import_module(task["fn"].split(":")[0])
        blob = json.dumps({"fn": task["fn"], "args": task["args"], "code": code_version(),
                           "module": hashlib.sha1(Path(module.__file__).read_bytes()).hexdigest()})
        return hashlib.sha1(blob.encode()).hexdigest()[:16]
    try:
        _, cfg = _task_config(task)
    except Exception:  # noqa: BLE001 - _run_task reports it
        return None
    return run_key(task["case"], cfg, vtk=bool(task.get("vtk")), out_dir=task.get("out_dir"),
                   main=task["kind"] == "main")


def _same_as_main(tasks) -> dict[int, int]:
    """The sweep and map points whose validated configuration is their case's main run's own (a sweep's
    default spacing): task index -> the main task's index.  Such a point is that run, so it is not run a
    second time: it takes the main run's result.  (2026-12-24 session 25, the full report: five such
    points, composite-beach's paddle at 3 cm, tsunami-bowl's flat seabed at 2 cm, hydrostatic-bowl,
    surface-tension-square and pressure-gradient at their defaults, 407 s of the runs' 3857 s of worker
    time; each had read every metric and step count the same as its main run, to the last digit.)"""
    mains, same = {}, {}
    for i, t in enumerate(tasks):
        if t["kind"] == "main":
            try:
                mains[(t["case"], t["quick"])] = (i, _task_config(t)[1])
            except Exception:  # noqa: BLE001 - _run_task reports it
                pass
    for i, t in enumerate(tasks):
        m = mains.get((t["case"], t["quick"]))
        if t["kind"] in ("sweep", "map") and m is not None:
            try:
                if _task_config(t)[1] == m[1]:
                    same[i] = m[0]
            except Exception:  # noqa: BLE001
                pass
    return same


_FAILED = {"ok": False, "reason": None, "metrics": {}, "params": {}, "wall_time_s": 0.0, "n_particles": 0,
           "n_steps": 0}


def _execute(tasks, jobs, progress=True, scheduler=None, cache=None):
    """Every task's result, in task order, and the number of workers that ran them.

    Results in ``cache`` (a :class:`sph.sweep.RunCache`) with the task's key are reused; the
    others run in this process (``jobs == 1`` and no scheduler) or on Dask (a LocalCluster of
    ``jobs`` processes, one Numba thread each, or the scheduler at ``scheduler``), and each
    finished one is put in the cache as it arrives, so an interrupted report resumes.
    """
    from sph.sweep import DONE, dask_client, map_runs

    same = _same_as_main(tasks)
    keys = [_task_key(t) if cache is not None and i not in same else None for i, t in enumerate(tasks)]
    results = [None] * len(tasks)
    for i, k in enumerate(keys):
        r = cache.get(k) if k else None
        files = tasks[i].get("out_dir")
        if r and r.get("status") in DONE and (files is None or (Path(files) / "metrics.json").exists()):
            results[i] = {**r, "task": tasks[i]}
    todo = [i for i, r in enumerate(results) if r is None and i not in same]
    reused = len(tasks) - len(todo) - len(same)
    if cache is not None:
        print(f"verify: {len(tasks)} runs, {reused} reused from {cache.folder} (same case, configuration and "
              f"code version), {len(same)} the main run's own configuration, {len(todo)} to compute")

    def with_main_results(n_workers):
        for i, m in same.items():   # the main run's numbers; its pictures and CaseResult stay with it
            r = results[m]
            compile_s = getattr(r.get("result"), "compile_s", math.nan)
            wall = r["wall_time_s"] - (compile_s if math.isfinite(compile_s) else 0.0)  # as a later run's
            results[i] = {**{k: v for k, v in r.items() if k not in ("result", "media")},
                          "task": tasks[i], "same_as_main": True, "wall_time_s": wall}
        return results, n_workers
    for i in todo:  # a main run starts in a clean folder
        if tasks[i].get("out_dir"):
            shutil.rmtree(tasks[i]["out_dir"], ignore_errors=True)

    def record(j, r):
        i = todo[j]
        results[i] = {**_FAILED, **r, "task": tasks[i]}
        if keys[i] and r.get("status") in DONE:
            cache.put(keys[i], results[i])

    if not todo:
        return with_main_results(0)
    if jobs <= 1 and not scheduler:  # in this process: its Numba threads are whatever it already runs with
        from tqdm import tqdm

        os.environ.setdefault("MPLBACKEND", "Agg")
        bar = tqdm(total=len(tasks), initial=reused + len(same), desc="verify", disable=not progress)
        for j, i in enumerate(todo):
            bar.set_postfix_str(f"{tasks[i]['case']} {tasks[i]['kind']} {tasks[i].get('overrides', {})}"[:60])
            record(j, _run_task(tasks[i]))
            bar.update()
        bar.close()
        return with_main_results(1)
    # main runs and the longest configurations first, so the workers end together
    priority = [(tasks[i]["kind"] in ("main", "extra")) * 10**6 + len(str(tasks[i])) for i in todo]
    labels = [f"{tasks[i]['case']} {tasks[i]['kind']}" for i in todo]
    with dask_client(scheduler, jobs) as (client, n_workers):
        map_runs(client, _run_task, [tasks[i] for i in todo], labels, progress=progress, desc="verify",
                 on_result=record, priority=priority, reused=reused + len(same))
    return with_main_results(n_workers)


# ------------------------------------------------------------------------------ analysis
def observed_order(dx, err) -> float:
    """Slope of log(err) against log(dx) (least squares); nan when undefined."""
    dx, err = np.asarray(dx, float), np.asarray(err, float)
    ok = np.isfinite(err) & (err > 0)
    if ok.sum() < 2:
        return float("nan")
    return float(np.polyfit(np.log(dx[ok]), np.log(err[ok]), 1)[0])


def noise_limits(spec: dict, mode: str, bounds=None) -> tuple[float | None, float | None]:
    """(min, max) of a stability map's noise metric: the case's own ``noise_bound`` (a max), or
    the min and max of the thresholds.toml bound that ``noise_bound_from`` names (its case and
    metric, and its mode, else the report's)."""
    ref = spec.get("noise_bound_from")
    if ref is None:
        return None, spec.get("noise_bound")
    mode = ref.get("mode", mode)
    bound = next((b for b in (th.load() if bounds is None else bounds)
                  if b.case == ref["case"] and b.metric == ref["metric"] and b.applies(ref["case"], mode)), None)
    if bound is None:
        raise KeyError(f"stability map: no bound {ref['metric']} for {ref['case']} in mode {mode}")
    return bound.min, bound.max


def classify(r: dict, noise_metric: str | None, noise_bound: float | None, noise_min: float | None = None) -> str:
    """diverged / error (the run's status), noisy (noise_metric missing, or outside
    [noise_min, noise_bound] where they are given), else stable."""
    if r["status"] != "ok":
        return "diverged" if r["status"] == "diverged" else "error"
    if noise_metric and (noise_bound is not None or noise_min is not None):
        v = r["metrics"].get(noise_metric)
        if (v is None or not np.isfinite(v) or (noise_bound is not None and v > noise_bound)
                or (noise_min is not None and v < noise_min)):
            return "noisy"
    return "stable"


def _savefig(fig, path: Path) -> str:
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    import matplotlib.pyplot as plt

    plt.close(fig)
    return path.as_posix()


def _sweep_figure(name, rows, metric, fig_dir):
    import matplotlib.pyplot as plt

    df = pd.DataFrame(rows)
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 3.8))
    table = []
    for label, g in df.groupby("variant", sort=False):
        g = g.sort_values("dx")
        ok = g.status == "ok"
        ax1.loglog(g.wall_time_s[ok], g.error[ok], "o-", label=label)
        ax2.loglog(g.dx[ok], g.error[ok], "o-", label=label)
        for _, row in g[~ok].iterrows():
            ax2.axvline(row.dx, color="r", alpha=0.2)
        table.append(dict(variant=label, order=observed_order(g.dx[ok], g.error[ok]),
                          **{f"err(dx={d:g})": e for d, e in zip(g.dx, g.error)},
                          **{f"time(dx={d:g}) [s]": w for d, w in zip(g.dx, g.wall_time_s)}))
    ax1.set_xlabel("wall time [s]")
    ax1.set_ylabel(metric)
    ax1.set_title("accuracy against cost")
    ax2.set_xlabel("dx [m]")
    ax2.set_title("convergence")
    for ax in (ax1, ax2):
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    path = _savefig(fig, fig_dir / f"{name}_sweep.png")
    return path, pd.DataFrame(table)


def _map_figure(name, spec, rows, fig_dir):
    import matplotlib.pyplot as plt
    from matplotlib.colors import ListedColormap

    codes = {"stable": 0, "noisy": 1, "diverged": 2, "error": 3}
    xs, ys = list(spec["x_values"]), list(spec["y_values"])
    grid = np.full((len(ys), len(xs)), np.nan)
    for r in rows:
        grid[ys.index(r["y"]), xs.index(r["x"])] = codes[r["class"]]
    fig, ax = plt.subplots(figsize=(max(7.0, 3.0 + 0.9 * len(xs)), 1.2 + 0.55 * len(ys)))
    cmap = ListedColormap(["#2da44e", "#d4a72c", "#cf222e", "#6e7781"])
    ax.imshow(grid, cmap=cmap, vmin=0, vmax=3, aspect="auto")
    ax.set_xticks(range(len(xs)), [f"{x:g}" for x in xs])
    ax.set_yticks(range(len(ys)), ys)
    ax.set_xlabel(spec.get("x_label", spec.get("x_param", "")))
    ax.set_ylabel(spec.get("y_label", ""))
    for (yi, xi), v in np.ndenumerate(grid):
        if np.isfinite(v):
            ax.text(xi, yi, ["stable", "noisy", "diverged", "error"][int(v)], ha="center", va="center",
                    fontsize=7, color="white")
    ax.set_title(spec.get("title", name), fontsize=10)
    fig.tight_layout()
    return _savefig(fig, fig_dir / f"{name}_stability.png")


# ------------------------------------------------------------------------------ writing
def _table(df: pd.DataFrame) -> str:
    return df.to_html(index=False, float_format=lambda v: f"{v:.4g}", border=0, escape=True)


def _fmt(v):
    if isinstance(v, float):
        return f"{v:.6g}"
    return html.escape(str(v))


def verify(out_dir: Path = Path("reports/build"), quick: bool = False, cases=None, jobs: int = 0,
           thresholds=None, sweeps: bool = True, maps: bool = True, progress: bool = True,
           scheduler: str | None = None, fresh: bool = False) -> int:
    """Run the report; returns 0 when every bound holds, 1 otherwise (2 on bad input).

    ``jobs``: worker processes (1: in this process); ``scheduler``: a Dask scheduler address
    instead of a local cluster; the runs of ``out_dir/runs`` that finished with the same case,
    configuration and code version are reused unless ``fresh``.
    """
    import matplotlib

    matplotlib.use("Agg")
    from cases import case_names, get_case
    from sph.config import ConfigError
    from sph.sweep import RunCache, code_version

    t_start = time.perf_counter()
    out_dir = Path(out_dir)
    names = cases or case_names()
    try:
        for n in names:
            get_case(n)
        bounds = th.load(thresholds)
    except (ConfigError, OSError, ValueError) as e:
        print(f"sph: error: {e}")
        return 2
    shutil.rmtree(out_dir / "figures", ignore_errors=True)
    out_dir.mkdir(parents=True, exist_ok=True)
    fig_dir = out_dir / "figures"
    mode = "quick" if quick else "full"
    tasks = _plan(names, quick, sweeps, maps, out_dir) + _extra_tasks(quick)
    jobs = jobs or min(os.cpu_count() or 1, len(tasks))
    cache = RunCache(out_dir / "runs" / code_version())
    for old in (out_dir / "runs").glob("*"):  # results of other code versions can never be reused
        if old != cache.folder or fresh:
            shutil.rmtree(old, ignore_errors=True)
    try:
        results, used = _execute(tasks, jobs, progress, scheduler, cache)
    except ConfigError as e:  # no scheduler at that address
        print(f"sph: error: {e}")
        return 2
    jobs = used or jobs

    sections, summary_rows, metric_rows, failed_lines = [], [], [], []
    for name in names:
        mod = get_case(name)
        main = next(r for r in results if r["task"]["case"] == name and r["task"]["kind"] == "main")
        verdicts = th.check(name, main["metrics"], mode, bounds) if main["ok"] else []
        bad = th.failures(verdicts)
        problems = [v.line() for v in bad]
        if main["status"] != "ok":
            problems.insert(0, f"{name}: run {main['status']}: {main['reason']}")
        failed_lines += problems
        if main["ok"] and not verdicts:
            problems.append(f"{name}: no bound in reports/thresholds.toml for mode {mode}")
            failed_lines.append(problems[-1])
        acc, inv = th.accuracy(verdicts), th.invariants(verdicts)
        summary_rows.append(dict(case=name, status=main["status"],
                                 bounds=f"{len(acc) - len(th.failures(acc))}/{len(acc)} pass",
                                 invariants=f"{len(inv) - len(th.failures(inv))}/{len(inv)} hold",
                                 particles=main["n_particles"], steps=main["n_steps"],
                                 wall_time_s=main["wall_time_s"]))
        metric_rows.append({"case": name, "mode": mode, "status": main["status"],
                            "n_particles": main["n_particles"], "n_steps": main["n_steps"],
                            "wall_time_s": main["wall_time_s"],
                            **{k: v for k, v in main["metrics"].items() if isinstance(v, (int, float))}})
        parts = [f'<h2 id="{name}">{html.escape(name)} '
                 f'<span class="{"pass" if not problems else "fail"}">{"pass" if not problems else "FAIL"}</span></h2>']
        parts.append(f"<p>{html.escape(getattr(mod, 'DESCRIPTION', ''))}. Equations of the paper exercised: "
                     f"{html.escape(getattr(mod, 'EQUATIONS', '-'))}.</p>")
        doc = (mod.__doc__ or "").strip()
        if doc:
            parts.append(f"<details><summary>method and setup</summary><pre>{html.escape(doc)}</pre></details>")
        if main["status"] != "ok":
            parts.append(f'<p class="fail">{html.escape(str(main["reason"]))}</p>')
            if "traceback" in main:
                parts.append(f"<pre>{html.escape(main['traceback'])}</pre>")
        # agreement plot
        res = main.get("result")
        if res is not None and hasattr(mod, "plot"):
            try:
                figs = mod.plot(res)
                figs = figs if isinstance(figs, (list, tuple)) else [figs]
                for k, fig in enumerate(figs):
                    p = _savefig(fig, fig_dir / f"{name}_{k}.png")
                    parts.append(f'<img src="{Path(p).relative_to(out_dir).as_posix()}" alt="{name} plot {k}">')
            except Exception as e:  # noqa: BLE001
                parts.append(f'<p class="warn">plot failed: {html.escape(repr(e))}</p>')
        if getattr(mod, "MEDIA", False) and main["status"] == "ok" and main["task"].get("out_dir"):
            try:
                pics = _key_pictures(Path(main["task"]["out_dir"]), mod.MEDIA, fig_dir, name)
                parts.append("<h3>The flow</h3><p class='small'>Particles coloured by speed at key times "
                             "(walls grey); the animation below.</p><div class='grid'>" + "".join(
                                 f'<img src="{Path(q).relative_to(out_dir).as_posix()}" alt="{name} at t = {t:.3g} s">'
                                 for t, q in pics) + "</div>")
            except Exception as e:  # noqa: BLE001 - a picture is never a failure of the physics
                parts.append(f'<p class="warn">key-time pictures not rendered: {html.escape(repr(e))}</p>')
        for m in main.get("media", []):
            rel = Path(m).resolve().relative_to(out_dir.resolve()).as_posix()
            parts.append(f'<img src="{rel}" alt="{name} picture">')
        if main.get("media_error"):
            parts.append(f'<p class="warn">pictures not rendered: {html.escape(main["media_error"])}</p>')
        # thresholds: the accuracy measurements, then the invariants (hold by construction)
        for title, subset in (("Errors against thresholds", th.accuracy(verdicts)),
                              ("Invariants (hold by construction; a failure is a broken implementation)",
                               th.invariants(verdicts))):
            if subset:
                parts.append(f"<h3>{html.escape(title)}</h3>{_verdict_table(subset)}")
        other = {k: v for k, v in main["metrics"].items() if k not in {v.bound.metric for v in verdicts}}
        if other:
            rows = "".join(f"<tr><td>{html.escape(k)}</td><td>{_fmt(v)}</td></tr>" for k, v in other.items())
            parts.append(f"<details><summary>all metrics</summary><table>{rows}</table></details>")
        if main["params"]:
            rows = "".join(f"<tr><td>{html.escape(k)}</td><td>{_fmt(v)}</td></tr>" for k, v in main["params"].items())
            parts.append(f"<details><summary>parameters used</summary><table>{rows}</table></details>")
        parts.append(f'<p class="small">{main["n_particles"]} particles, {main["n_steps"]} steps, '
                     f'wall time {main["wall_time_s"]:.1f} s.</p>')
        # sweep
        srows = [dict(variant=r["task"]["variant"], dx=r["task"]["overrides"]["dx"], status=r["status"],
                      error=r["metrics"].get(r["task"]["metric"], float("nan")) if r["status"] == "ok" else float("nan"),
                      wall_time_s=r["wall_time_s"], reason=r["reason"])
                 for r in results if r["task"]["case"] == name and r["task"]["kind"] == "sweep"]
        if srows:
            sw = mod.SWEEP
            p, tab = _sweep_figure(name, srows, sw["metric"], fig_dir)
            exp = sw.get("order")
            parts.append(f"<h3>Accuracy against cost</h3><p>{html.escape(sw['metric'])} over spacings and method "
                         f"variants{f' (expected order {exp})' if exp else ''}; the cheapest setting meeting a "
                         f"tolerance is the leftmost point below it.</p>")
            parts.append(f'<img src="{Path(p).relative_to(out_dir).as_posix()}" alt="{name} sweep">')
            parts.append(_table(tab))
            shared = [f'{r["task"]["variant"]} dx={r["task"]["overrides"]["dx"]:g}' for r in results
                      if r["task"]["case"] == name and r["task"]["kind"] == "sweep" and r.get("same_as_main")]
            if shared:
                parts.append(f'<p class="small">{html.escape(", ".join(shared))}: the main run above (the same '
                             f'configuration, not run twice; its time without compiling, its VTK output '
                             f'included).</p>')
            for r in srows:
                if r["status"] != "ok":
                    parts.append(f'<p class="small">{html.escape(r["variant"])} dx={r["dx"]:g}: '
                                 f'{html.escape(str(r["reason"]))}</p>')
        # stability map
        mrows = [r for r in results if r["task"]["case"] == name and r["task"]["kind"] == "map"]
        if mrows:
            spec = mod.stability_map(quick)
            lo, hi = noise_limits(spec, mode)
            cls_rows = []
            for r in mrows:
                r["class"] = classify(r, spec.get("noise_metric"), hi, lo)
                cls_rows.append(dict(x=r["task"]["x"], y=r["task"]["y"], **{"class": r["class"]},
                                     noise=r["metrics"].get(spec.get("noise_metric"), float("nan")),
                                     wall_time_s=r["wall_time_s"], reason=r["reason"] or ""))
            mp = _map_figure(name, spec, [dict(x=r["task"]["x"], y=r["task"]["y"], **{"class": r["class"]})
                                          for r in mrows], fig_dir)
            parts.append(f"<h3>Where it fails</h3><p>{html.escape(spec.get('title', ''))}. "
                         f"Noisy: {html.escape(str(spec.get('noise_metric')))} "
                         f"{' or '.join(t for t in (lo is not None and f'below {lo:g}', hi is not None and f'above {hi:g}') if t)}; "
                         "diverged: the solver's own divergence check stopped the run (reason below).</p>")
            parts.append(f'<img src="{Path(mp).relative_to(out_dir).as_posix()}" alt="{name} stability">')
            parts.append(f"<details><summary>each run and the solver's reason</summary>"
                         f"{_table(pd.DataFrame(cls_rows))}</details>")
        sections.append("\n".join(parts))

    # sections apart from the cases: long runs that should stay still (issue 17), and SPH beside
    # OpenFOAM from the stored runs of reference/data/openfoam (issue 19; no OpenFOAM needed)
    from reports import long_runs, openfoam_section
    sections.append(long_runs.section(out_dir, quick, failed_lines, extra_values(results, "reports.long_runs")))
    sections.append(openfoam_section.render(out_dir, fig_dir))
    from reports import flume_section  # the NTHMP benchmarks at the spacings a report cannot rerun (issue 14)
    sections.append(flume_section.render(out_dir, fig_dir))
    from reports import precision  # issue 12 item 4: float32 storage against float64
    sections.append(precision.section(out_dir, quick, failed_lines, extra_values(results, "reports.precision")))
    from reports import peer_section  # SPH beside PySPH from benchmarks/results (issue 16; no PySPH needed)
    sections.append(peer_section.render(out_dir, fig_dir))

    elapsed = time.perf_counter() - t_start
    summary = pd.DataFrame(summary_rows)
    pd.DataFrame(metric_rows).to_csv(out_dir / "metrics.csv", index=False)
    head = _header(mode, elapsed, summary, failed_lines, jobs, len(tasks))
    (out_dir / "index.html").write_text(
        f"<!doctype html><html><head><meta charset='utf-8'><title>SPH verification report ({mode})</title>"
        f"<style>{CSS}</style></head><body>{head}{''.join(sections)}</body></html>")
    md = [f"# SPH verification report ({mode})", "",
          f"Run time {elapsed:.0f} s ({len(tasks)} runs on {jobs} processes). "
          f"{'All bounds hold.' if not failed_lines else f'{len(failed_lines)} problem(s):'}", ""]
    md += [f"- {line}" for line in failed_lines]
    md += ["", summary.to_markdown(index=False) if _has_tabulate() else summary.to_string(index=False), ""]
    (out_dir / "summary.md").write_text("\n".join(md))
    print(f"report: {out_dir / 'index.html'} ({elapsed:.0f} s)")
    for line in failed_lines:
        print(f"FAIL {line}")
    return 1 if failed_lines else 0


#: Key times of a case's pictures, as fractions of its last output time (a case's MEDIA may
#: be True or a dict with "times" of its own).
KEY_TIME_FRACTIONS = (0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0)


def _key_pictures(case_dir: Path, media, fig_dir: Path, name: str) -> list[tuple[float, str]]:
    """PNG frames of the VTK series a case wrote, coloured by speed, at its key times (sph.render);
    returns [(t, path)].  The view and colour range are those of the whole series, so the
    pictures compare."""
    from sph.render import make_view, read_series, render_frame

    frames = read_series(case_dir)
    fractions = media.get("times", KEY_TIME_FRACTIONS) if isinstance(media, dict) else KEY_TIME_FRACTIONS
    t_last = frames[-1].t
    view = make_view(frames, "speed")
    bounds = tuple(v for pair in zip(view.lo, view.hi) for v in pair)
    out = []
    for k, f in enumerate(fractions):
        frame = min(frames, key=lambda fr: abs(fr.t - f * t_last))
        path = render_frame([frame], fig_dir / f"{name}_t{k}.png", "speed", clim=view.clim, bounds=bounds,
                            title=name)
        out.append((frame.t, path.as_posix()))
    return out


def _verdict_table(verdicts) -> str:
    rows = "".join(
        f"<tr><td>{html.escape(v.bound.metric)}</td><td>{_fmt(v.value)}</td><td>{html.escape(v.bound.describe())}</td>"
        f'<td class="{"pass" if v.passed else "fail"}">{"pass" if v.passed else "FAIL"}</td>'
        f'<td class="small">{html.escape(v.bound.source)}</td></tr>' for v in verdicts)
    return ("<table><tr><th>metric</th><th>value</th><th>bound</th><th>verdict</th>"
            f"<th>source of the bound</th></tr>{rows}</table>")


def _has_tabulate() -> bool:
    try:
        import tabulate  # noqa: F401
    except ImportError:
        return False
    return True


def _header(mode, elapsed, summary, failed_lines, jobs, n_tasks) -> str:
    import numba

    rows = "".join(
        f'<tr><td><a href="#{r.case}">{html.escape(r.case)}</a></td><td class="{"pass" if r.status == "ok" else "fail"}">'
        f'{html.escape(r.status)}</td><td>{html.escape(r.bounds)}</td><td>{html.escape(r.invariants)}</td>'
        f"<td>{r.particles}</td><td>{r.steps}</td>"
        f"<td>{r.wall_time_s:.1f}</td></tr>" for r in summary.itertuples())
    verdict = ('<p class="pass">Every bound of reports/thresholds.toml holds.</p>' if not failed_lines else
               '<p class="fail">Broken:</p><ul>' + "".join(f"<li>{html.escape(x)}</li>" for x in failed_lines) + "</ul>")
    return (f"<h1>SPH verification report <span class='small'>({mode})</span></h1>"
            f"<p class='small'>Generated {time.strftime('%Y-%m-%d %H:%M:%S')} on {html.escape(platform.node())} "
            f"({os.cpu_count()} cores, Python {platform.python_version()}, Numba {numba.__version__}). "
            f"<b>Report run time {elapsed:.0f} s</b> for {n_tasks} runs on {jobs} processes.</p>"
            f"{verdict}<table><tr><th>case</th><th>status</th><th>accuracy bounds</th><th>invariants</th>"
            f"<th>particles</th><th>steps</th>"
            f"<th>wall time [s]</th></tr>{rows}</table>"
            "<p class='small'>Each case below: what it checks, the plot of SPH against its reference, the errors "
            "with their thresholds (accuracy: measurements that can fail; invariants apart: properties that hold by "
            "construction), pictures of the particles for free-surface cases, the accuracy-against-cost sweep and the stability map where the case has them. "
            "Numbers come from the same <code>cases.&lt;name&gt;.run</code> that <code>sph run</code> and the tests call.</p>")


__all__ = ["verify", "observed_order", "classify", "dataclasses", "math"]
