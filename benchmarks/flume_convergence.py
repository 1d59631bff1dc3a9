"""Fine-spacing runs of the two NTHMP benchmarks, stored for the report's "Flume convergence" section
(reports/flume_section.py) in benchmarks/results/flume_convergence.csv.

`sph verify` reruns each flume case at its default spacing and sweeps three coarse ones; the spacings that
reach the issue-14 targets cost 10 minutes to 2 hours of a 2-core CPU each, beyond what a report should rerun.
This script runs one of them and stores its row, or stores the row of a run already made:

    python benchmarks/flume_convergence.py run bp5 --dx 0.0075   # case B driven from G4, to the wall
    python benchmarks/flume_convergence.py run bp4 --dx 0.005           # BP4, H/d = 0.3
    python benchmarks/flume_convergence.py collect bp5 DIR [DIR ...] --commit HASH --threads N --note TEXT
    python benchmarks/flume_convergence.py run bp4-h --dx 0.01 --set H_over_d=0.45   # BP4 at another H/d

``bp4-h`` rows (any H/d, depth or slope of solitary-beach) go to benchmarks/results/bp4_runup_sweep.csv, the
report's run-up-against-H/d chart: each with the lab's R/d near its H/d (cases/solitary_beach.lab_runup, on
the lab's slope) and the shallow-water model's with the run's friction, computed by today's reference when
the row is stored (reference/nswe.plane_beach_solitary, cells of d/100, to the run's end).

A row is read from the run's own files (metrics.json, gauges.csv, history.csv) by today's readers: BP5's
gauges against the lab with cases/composite_beach.lab_comparison (the clipped G10 read as a bound), zeroed on
the settled still water where the run was made before gauge_zero existed (it wrote them above the nominal
level); BP4's metrics as the case wrote them.  The wall run-up of a BP5 run made before 2026-12-20 session 10
is the highest fluid at the wall (``runup_reader`` = top), later the sheet climbing it (sheet; the two read
the same but where a drop stays on the face, cases/_flume.wall_runup), read at the outputs (0.05 s) until
2026-12-21 session 18 and since then ten times between them too (sheet, watched: cases/_flume.Probe.watch).  Each row keeps the command, the
commit, the machine, the threads and the date: ``wall_s`` depends on them and on the machine's load (the
note says where another run shared it), ``particle_steps`` does not, so the report's cost axis is that.
"""

from __future__ import annotations

import argparse
import datetime as _dt
import json
import math
import os
import platform
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
RESULTS = ROOT / "benchmarks" / "results" / "flume_convergence.csv"
BENCHMARKS = {"bp5": "BP5 case B from G4", "bp4": "BP4 H/d = 0.3"}
# parameters added after runs were stored: the value a run made before then had (its params lack the key)
PARAMS_BEFORE = {"bed_friction": 0.0, "water_layout": "lattice"}
CASES = {"bp5": "composite-beach", "bp4": "solitary-beach", "bp4-h": "solitary-beach"}
COLUMNS = ("benchmark", "dx", "h_factor", "c_factor", "t_start", "particles", "steps", "particle_steps",
           "wall_s", "threads", "runup", "runup_unit", "runup_reader", "runup_rel_error", "peak_error",
           "peak_error_unclipped", "arrival_error_s", "arrival_shift_s", "profile_error_over_d",
           "c0_over_max_speed", "commit", "date", "machine", "command", "note")
BP5_GAUGES = ["G5", "G6", "G7", "G8", "G9", "G10"]
SWEEP = ROOT / "benchmarks" / "results" / "bp4_runup_sweep.csv"
SWEEP_COLUMNS = ("H_over_d", "depth", "beach_cot", "bed_friction", "dx", "water_layout", "h_factor", "c_factor",
                 "particles", "steps", "particle_steps", "wall_s", "threads", "status", "runup_over_d",
                 "runup_tip_over_d",
                 "lab_over_d", "lab_scatter", "runup_rel_error_lab", "nswe_runup_over_d", "runup_rel_error_nswe",
                 "law_over_d", "c0_over_max_speed", "commit", "date", "machine", "command", "note")
SWEEP_KEY = ["H_over_d", "depth", "beach_cot", "bed_friction", "dx", "water_layout", "commit"]


def machine() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return f"{line.split(':', 1)[1].strip()}, {os.cpu_count()} cores"
    except OSError:
        pass
    return f"{platform.processor() or platform.machine()}, {os.cpu_count()} cores"


def _metrics(run_dir: Path) -> dict:
    return json.loads((Path(run_dir) / "metrics.json").read_text())


def _common(m: dict, benchmark: str) -> dict:
    p = m["params"]
    return dict(
        benchmark=benchmark,
        dx=float(p["dx"]),
        h_factor=float(p.get("h_factor", math.nan)),
        c_factor=float(p.get("c_factor", math.nan)),
        t_start=float(p.get("t_start", 0.0)),
        particles=int(m["n_particles"]),
        steps=int(m["n_steps"]),
        particle_steps=float(m["n_particles"]) * float(m["n_steps"]),
        wall_s=float(m["wall_time_s"]),
        c0_over_max_speed=float(m.get("c0_over_max_speed", math.nan)),
    )


def _friction(benchmark: str, params: dict) -> str:
    """The label's suffix for a run's bed shear: none at its case's default Cf, else the Cf it had."""
    cf = float(params.get("bed_friction", PARAMS_BEFORE["bed_friction"]))
    if cf == case_config(benchmark)().bed_friction:
        return ""
    return ", no bed friction" if cf == 0 else f", Cf = {cf:g}"


def row_bp5(run_dir) -> dict:
    """The row of a composite-beach run (the lab's case A or B, wave_maker=record), its gauges re-read against the lab."""
    import pandas as pd

    from cases import composite_beach as cb

    run_dir = Path(run_dir)
    m = _metrics(run_dir)
    p = m["params"]
    case = p.get("case", "B")
    if case not in ("A", "B") or p.get("wave_maker") != "record" or p.get("bathymetry"):
        raise SystemExit(
            f"{run_dir}: not the lab's case A or B driven by a record (case={p.get('case')}, "
            f"wave_maker={p.get('wave_maker')})"
        )
    if p.get("gauge_zero") == "still":
        g = pd.read_csv(run_dir / "gauges.csv", comment="#")
        g["t_clock"] = g.t
    else:  # written above the nominal level: zero on the still water before the wave maker's first move
        h = pd.read_csv(run_dir / "history.csv")
        st = cb.setup(cb.Config(case=case, wave_maker="record", dx=float(p["dx"]), stop="wall"))
        t_front = st.spec.t_clock + st.t_move  # the record's 5 % front, on its clock
        cb.zero_gauges(h, BP5_GAUGES + ["wall"], t_front - float(h.t_clock.iloc[0]))
        g = h.assign(t=h.t_clock)
    # runs since 2026-12-21 session 18 read the wall between the outputs too (cases/_flume.Probe.watch)
    watched = "wall_runup_max_at_outputs" in m and math.isfinite(m.get("wall_runup_max", math.nan))
    runup = float(m["wall_runup_max"]) if watched else float(g.wall.max())
    more, _ = cb.lab_comparison(case, g, runup)
    record = p.get("record", "")
    if record == "sgn":       # SPH nested in the dispersive reference, from record_x to the wall
        label = f"BP5 case {case} nested in SGN at x = {p['record_x']} m"
    elif record:
        label = f"BP5 case {case} from {Path(record).name} at x = {p['record_x']} m"
    else:
        label = BENCHMARKS["bp5"].replace("case B", f"case {case}")
    if float(p.get("shifting", 0.0)) > 0:   # particle shifting (sph/terms/shifting.py), off by default
        label += f", shifting A = {float(p['shifting']):g}"
    if p.get("wall_pressure") == "adami":   # sph.terms.wall_pressure (rows before 2ca4b79 were all Adami's)
        label += ", Adami walls"
    return dict(
        _common(m, label + _friction("bp5", p) + _layout(p)),
        runup=runup,
        runup_unit="m",
        runup_reader=("sheet, watched" if watched else "sheet") if "wall_top_max" in m else "top",
        runup_rel_error=abs(runup - more["wall_runup_lab"]) / more["wall_runup_lab"],
        peak_error=more["gauge_peak_rel_error_mean"],
        peak_error_unclipped=more.get("gauge_peak_rel_error_mean_unclipped", math.nan),
        arrival_error_s=more["gauge_arrival_error_max"],
        arrival_shift_s=more["gauge_arrival_shift_mean"],
        profile_error_over_d=math.nan,
    )


def _layout(params: dict) -> str:
    """The label's suffix for a run whose still water stood on the lattice (water_layout=lattice: every run
    before 2026-12-24 session 23, when the flume began laying it out in bed-fitted columns)."""
    return ", lattice water" if params.get("water_layout", PARAMS_BEFORE["water_layout"]) == "lattice" else ""


def _zero(benchmark: str, params: dict) -> str:
    """The label's suffix for a BP4 run read above the nominal level (gauge_zero=nominal: every run before
    2026-12-21 session 17, when solitary-beach began zeroing its profiles on the settled still water)."""
    zero = params.get("gauge_zero", "nominal")
    return "" if zero == case_config(benchmark)().gauge_zero else ", nominal zero"


def row_bp4(run_dir) -> dict:
    """The row of a solitary-beach run at H/d = 0.3, from its metrics."""
    run_dir = Path(run_dir)
    m = _metrics(run_dir)
    if round(float(m["params"]["H_over_d"]), 4) != 0.3:
        raise SystemExit(f"{run_dir}: H/d = {m['params']['H_over_d']}, not the lab's breaking case 0.3")
    p = m["params"]
    piston = p.get("generation") == "piston"   # a row apart: the report's lines are BP4's own wave
    return dict(
        _common(m, BENCHMARKS["bp4"] + (", Goring piston" if piston else "") + _friction("bp4", p) + _zero("bp4", p)
                + _layout(p)),
        runup=float(m["runup_over_d"]),
        runup_unit="R/d",
        runup_reader="contact line",
        runup_rel_error=float(m.get("runup_rel_error_lab", math.nan)),
        peak_error=math.nan,
        peak_error_unclipped=math.nan,
        arrival_error_s=math.nan,
        arrival_shift_s=math.nan,
        profile_error_over_d=float(m.get("profile_error_lab_over_d", math.nan)),
    )


def row_bp4_h(run_dir) -> dict:
    """The row of a solitary-beach run at any H/d, depth or slope: its run-up against the lab's runs near its
    H/d and against the shallow-water model with its friction (the run's own, or run now for older runs)."""
    import dataclasses

    from cases import solitary_beach as sb
    from reference.nswe import plane_beach_solitary

    m = _metrics(Path(run_dir))
    p = m["params"]
    names = {f.name for f in dataclasses.fields(sb.Config)}
    cfg = sb.Config(**{k: v for k, v in p.items() if k in names})
    lab, scatter = sb.lab_runup(cfg)
    r_nswe = float(m.get("nswe_runup_over_d", math.nan))
    if "t_end_run" not in p or not math.isfinite(r_nswe):
        # made before 2026-12-21 session 13 (the case's reference had no friction then, and the run ended at
        # t_end or the old 45 T) or without the reference: run it now, to the run's end
        t_end = float(p.get("t_end_run", cfg.t_end or 45.0 * cfg.T)) / cfg.T
        _, _, r_nswe = plane_beach_solitary(cfg.H_over_d, cfg.beach_cot, list(np.arange(1.0, t_end + 1e-9, 1.0)),
                                            dx=0.01, long_wave_velocity=cfg.initial_velocity == "long-wave",
                                            friction=cfg.bed_friction)
    runup = float(m["runup_over_d"])
    return dict(
        H_over_d=cfg.H_over_d, depth=cfg.depth, beach_cot=cfg.beach_cot, bed_friction=cfg.bed_friction,
        dx=cfg.dx, water_layout=p.get("water_layout", PARAMS_BEFORE["water_layout"]), h_factor=cfg.h_factor,
        c_factor=cfg.c_factor, particles=int(m["n_particles"]),
        steps=int(m["n_steps"]), particle_steps=float(m["n_particles"]) * float(m["n_steps"]),
        wall_s=float(m["wall_time_s"]), status=m.get("status", ""), runup_over_d=runup,
        runup_tip_over_d=float(m.get("runup_tip_over_d", math.nan)), lab_over_d=lab, lab_scatter=scatter,
        runup_rel_error_lab=abs(runup - lab) / lab, nswe_runup_over_d=r_nswe,
        runup_rel_error_nswe=abs(runup - r_nswe) / r_nswe, law_over_d=cfg.law(),
        c0_over_max_speed=float(m.get("c0_over_max_speed", math.nan)),
    )


ROWS = {"bp5": row_bp5, "bp4": row_bp4, "bp4-h": row_bp4_h}


def case_config(benchmark: str):
    """The Config class of a benchmark's case."""
    from cases import composite_beach as cb
    from cases import solitary_beach as sb

    return cb.Config if CASES[benchmark] == cb.NAME else sb.Config


def changed_params(benchmark: str, params: dict) -> list[str]:
    """The ``KEY=VALUE`` settings of a run's parameters that differ from its case's defaults: the command
    that makes it again."""
    import dataclasses

    default = case_config(benchmark)()
    params = dict(params)
    if benchmark != "bp5" and "t_end_run" not in params and not params.get("t_end"):
        # made before 2026-12-21 session 13, when t_end = 0 meant 45 T for every wave (now Config.run_time)
        params["t_end"] = round(45.0 * math.sqrt(float(params["depth"]) / float(params.get("g", 9.81))), 4)
    out = []
    for f in dataclasses.fields(default):
        v = params.get(f.name, PARAMS_BEFORE.get(f.name))
        if v is not None and v != getattr(default, f.name):
            out.append(f"{f.name}={v:g}" if isinstance(v, float) else f"{f.name}={v}")
    return out


def command_of(benchmark: str, params: dict) -> str:
    """The command that makes a run with these parameters again (:func:`changed_params`), its spacing always
    spelled out: a default spacing changes (solitary-beach's 1 cm became 7.5 mm in 2026-12-24 session 24)."""
    sets = [s for s in changed_params(benchmark, params) if not s.startswith("dx=")]
    head = f"python -m sph run {CASES[benchmark]} --set dx={float(params['dx']):g}"
    return head + "".join(f" --set {s}" for s in sets)


def store(rows: list[dict], path: Path = RESULTS, columns=COLUMNS,
          key=("benchmark", "dx", "c_factor", "t_start", "commit"),
          order=(["benchmark", "dx", "c_factor", "t_start"], [True, False, True, True])) -> Path:
    """Add rows to the CSV; a row with the same ``key`` (benchmark, dx, c_factor, t_start and commit)
    replaces the old one."""
    import pandas as pd

    new = pd.DataFrame(rows, columns=list(columns))
    if path.exists():
        old = pd.read_csv(path)
        key = list(key)
        merged = old.merge(new[key], on=key, how="left", indicator=True)
        old = old[(merged["_merge"] == "left_only").to_numpy()]
        new = pd.concat([old, new], ignore_index=True)
    new = new.sort_values(order[0], ascending=order[1])
    path.parent.mkdir(parents=True, exist_ok=True)
    new.to_csv(path, index=False, float_format="%.6g")
    return path


def _commit() -> str:
    head = subprocess.run(
        ["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True, text=True
    ).stdout.strip()
    # the stored tables themselves are not code: a run beside another that has written its row is not dirty
    dirty = subprocess.run(
        ["git", "status", "--porcelain", "--untracked-files=no", "--", ".", ":(exclude)benchmarks/results"],
        cwd=ROOT, capture_output=True, text=True
    ).stdout.strip()
    return f"{head}{'-dirty' if dirty else ''}" or "unknown"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(
        description=__doc__.split("\n\n")[0], formatter_class=argparse.RawTextHelpFormatter
    )
    sub = ap.add_subparsers(dest="what", required=True)
    r = sub.add_parser("run", help="run one spacing and store its row")
    r.add_argument("benchmark", choices=sorted(ROWS))
    r.add_argument("--dx", type=float, required=True)
    r.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="more case parameters")
    r.add_argument("--out", help="keep the run's files here (default: a temporary folder)")
    r.add_argument("--note", default="")
    c = sub.add_parser("collect", help="store the rows of runs already made")
    c.add_argument("benchmark", choices=sorted(ROWS))
    c.add_argument("dirs", nargs="+")
    c.add_argument("--commit", required=True, help="the code the runs were made with")
    c.add_argument("--threads", type=int, default=0)
    c.add_argument("--date", default="", help="when they ran (default: their metrics.json's time)")
    c.add_argument("--note", default="")
    c.add_argument("--command", default="", help="the command (default: rebuilt from the run's parameters)")
    a = ap.parse_args(argv)
    rows = []
    if a.what == "run":
        sets = (["wave_maker=record", "stop=wall"] if a.benchmark == "bp5" else []) + [f"dx={a.dx:g}"] + a.set
        out = Path(a.out) if a.out else Path(tempfile.mkdtemp(prefix=f"{a.benchmark}_"))
        cmd = [sys.executable, "-m", "sph", "run", CASES[a.benchmark], *sum((["--set", s] for s in sets), []),
               "--out", str(out)]
        commit = _commit()
        rc = subprocess.run(cmd, cwd=ROOT).returncode
        if rc != 0:
            print(f"flume_convergence: the run failed (exit {rc}); nothing stored", file=sys.stderr)
            return rc
        row = ROWS[a.benchmark](out)
        row.update(
            threads=int(os.environ.get("NUMBA_NUM_THREADS", os.cpu_count() or 1)),
            commit=commit,
            date=_dt.datetime.now(_dt.timezone.utc).strftime("%Y-%m-%d %H:%M"),
            machine=machine(),
            command=command_of(a.benchmark, _metrics(out)["params"]),
            note=a.note,
        )
        rows.append(row)
    else:
        for d in a.dirs:
            row = ROWS[a.benchmark](d)
            p = _metrics(Path(d))["params"]
            when = a.date or _dt.datetime.fromtimestamp(
                (Path(d) / "metrics.json").stat().st_mtime, _dt.timezone.utc
            ).strftime("%Y-%m-%d %H:%M")
            row.update(
                threads=a.threads or math.nan,
                commit=a.commit,
                date=when,
                machine=machine(),
                command=a.command or command_of(a.benchmark, p),
                note=a.note,
            )
            rows.append(row)
    if a.benchmark == "bp4-h":
        path = store(rows, SWEEP, SWEEP_COLUMNS, SWEEP_KEY, (["beach_cot", "depth", "H_over_d", "dx"],
                                                             [True, True, True, False]))
        for row in rows:
            print(f"BP4 H/d = {row['H_over_d']:g}, d = {row['depth']:g} m, 1:{row['beach_cot']:g}, "
                  f"Cf = {row['bed_friction']:g}, dx = {row['dx']:g}: R/d {row['runup_over_d']:.4f} (lab "
                  f"{row['lab_over_d']:.4f}, error {row['runup_rel_error_lab']:.3f}; shallow water "
                  f"{row['nswe_runup_over_d']:.4f}); {row['particles']} particles, {row['steps']} steps, "
                  f"{row['wall_s']:.0f} s -> {path}")
        return 0
    path = store(rows)
    for row in rows:
        print(
            f"{row['benchmark']} dx={row['dx']:g}: run-up {row['runup']:.4g} {row['runup_unit']} "
            f"(error {row['runup_rel_error']:.3f}), peaks {row['peak_error']:.3f}, "
            f"arrival {row['arrival_error_s']:.2f} s, profiles {row['profile_error_over_d']:.4f} d; "
            f"{row['particles']} particles, {row['steps']} steps, "
            f"{row['wall_s']:.0f} s -> {path}"
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
