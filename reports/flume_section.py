"""The report's "Flume convergence" section: the two NTHMP benchmarks at the spacings a report cannot rerun,
from the stored rows of ``benchmarks/flume_convergence.py`` (``benchmarks/results/flume_convergence.csv``).

Each error is drawn against the run's cost in particle-steps (particles x steps: what a run costs on any
machine; its wall time depends on the machine, the threads and what else ran) with the issue-14 target of
``reports/thresholds.toml`` (the full-mode bound of the case, one source for the report, CI and this chart),
and the table gives, for each target, the largest stored spacing that meets it with every finer stored run
meeting it too.  This module holds no physics: the rows were measured by the cases' own readers.
"""

from __future__ import annotations

import html
import math
from pathlib import Path

from reports.cells import fmt, html_table

RESULTS = Path(__file__).resolve().parents[1] / "benchmarks" / "results" / "flume_convergence.csv"
SWEEP = RESULTS.with_name("bp4_runup_sweep.csv")   # BP4 at other H/d, depths, slopes (flume_convergence bp4-h)
SWEEP_CASE = "solitary-beach[other waves]"         # its bound in thresholds.toml
PISTONS = RESULTS.with_name("piston_waves.csv")    # the solitary-wave piston on a flat bed (benchmarks/piston_waves.py)
PISTON_CASE = "composite-beach[wave_maker=solitary H/d=0.5]"   # its crest bound in thresholds.toml
LAB_COT = 19.85
BP5, BP4 = "BP5 case B from G4", "BP4 H/d = 0.3"
# drawn beside each default on its panels: BP4's (its bed shear, Cf = 0.005) over a frictionless bed, BP5's
# (no bed shear) with Cf = 0.005
BP5_NESTED = "BP5 case B nested in SGN at x = 20.86 m"   # composite-beach record=sgn record_x=20.86 (the lab's G8)
# the rows made before 2026-12-24 session 23 laid the still water on the lattice (cases/_flume.fluid_lattice,
# water_layout=lattice), which held dz/2 x the slopes' length less water: ", lattice water"
LATTICE = ", lattice water"
COMPARED = {BP4: ((BP4 + LATTICE, "still water on the lattice (before session 23)"),
                  (BP4 + ", no bed friction, nominal zero", "no bed friction (read above the nominal level)"),
                  (BP4 + ", nominal zero", "read above the nominal level (before gauge_zero, session 17)")),
            BP5: ((BP5 + LATTICE, "still water on the lattice (before session 23)"),
                  (BP5 + ", Cf = 0.005", "bed shear Cf = 0.005"),
                  (BP5_NESTED, "nested in the dispersive reference at G8 (G9, G10 only)"),
                  (BP5_NESTED + ", Adami walls", "the same, Adami's wall pressure (before 2ca4b79)"))}
# (benchmark, stored column, the case and metric whose full-mode bound is the target, panel title)
PANELS = (
    (BP5, "runup_rel_error", "composite-beach", "runup_rel_error", "BP5 B: wall run-up error"),
    (BP5, "peak_error", "composite-beach", "gauge_peak_rel_error_mean", "BP5 B: gauge peaks, mean G5..G10"),
    (BP5, "arrival_error_s", "composite-beach", "gauge_arrival_error_max", "BP5 B: peak arrival, worst [s]"),
    (BP4, "runup_rel_error", "solitary-beach", "runup_rel_error_lab", "BP4: run-up error against R/d 0.55"),
    (BP4, "profile_error_over_d", "solitary-beach", "profile_error_lab_over_d", "BP4: profiles [d]"),
)


def load(path: Path = RESULTS):
    import pandas as pd

    path = Path(path)
    return pd.read_csv(path) if path.exists() else None


def target(case: str, metric: str, bounds=None) -> float | None:
    """The full-mode upper bound on ``metric`` of ``case`` in thresholds.toml (the issue's target)."""
    from reports import thresholds as th

    for b in th.load() if bounds is None else bounds:
        if b.case == case and b.metric == metric and b.mode in ("full", "both") and b.max is not None:
            return float(b.max)
    return None


def largest_meeting(df, benchmark: str, column: str, limit: float | None) -> float:
    """The largest stored spacing whose run meets ``limit`` with every finer stored run of the benchmark
    meeting
    it too (every row at a spacing counts: c_factor and start variants as well); NaN when none does."""
    if limit is None:
        return math.nan
    rows = df[(df.benchmark == benchmark) & df[column].notna()]
    best = math.nan
    for dx in sorted(set(rows.dx)):  # fine to coarse would stop at the first miss: go up from the finest
        if (rows[rows.dx <= dx + 1e-12][column] <= limit).all():
            best = dx
        else:
            break
    return best


def last_change(df, benchmark: str, column: str) -> tuple[float, float]:
    """(change of the mean between the two finest stored spacings, the largest range between runs at one
    spacing) of ``column``: how far from converged a stored quantity is, and how much one spacing's runs
    scatter.  NaN where there are too few rows."""
    rows = df[(df.benchmark == benchmark) & df[column].notna()]
    means = rows.groupby("dx")[column].mean().sort_index()
    step = float(means.iloc[0] - means.iloc[1]) if len(means) >= 2 else math.nan
    spans = rows.groupby("dx")[column].agg(lambda v: float(v.max() - v.min()))
    spread = float(spans.max()) if len(spans) and (rows.groupby("dx").size() > 1).any() else math.nan
    return step, spread


def chart(df, path: Path, bounds=None) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 3, figsize=(13, 7.4))
    axes = axes.ravel()
    for ax, (bench, col, case, metric, title) in zip(axes, PANELS):
        rows = df[(df.benchmark == bench) & df[col].notna()]
        starts = rows.t_start.mode()
        for k, ((cf, t0), g) in enumerate(rows.groupby(["c_factor", "t_start"])):
            g = g.sort_values("particle_steps")
            other = len(starts) and t0 != starts.iloc[0]
            ax.semilogx(
                g.particle_steps,
                g[col],
                ["-o", "--s", ":^", "-.D"][k % 4],
                color=f"C{k}",
                mfc="none",
                label=f"c0 = {cf:g} x wave speed" + (f", run from t = {t0:g} s" if other else ""),
            )
            for ps, e, dx in zip(g.particle_steps, g[col], g.dx):
                ax.annotate(f"{1000 * dx:g}", (ps, e), textcoords="offset points", xytext=(3, 3), fontsize=6)
        styles = (("--x", "0.5"), ("-.+", "C4"), (":+", "C6"), ("--+", "C8"))
        for (other, what), style in zip(COMPARED.get(bench, ()), styles):
            g = df[(df.benchmark == other) & df[col].notna()]
            if len(g):   # one line: its most common c0 and start, the latest run at each spacing
                g = g[(g.c_factor == g.c_factor.mode().iloc[0]) & (g.t_start == g.t_start.mode().iloc[0])]
                g = g.sort_values("date").drop_duplicates("dx", keep="last").sort_values("particle_steps")
                ax.semilogx(g.particle_steps, g[col], style[0], color=style[1], lw=0.9, label=what)
        if col == "peak_error" and rows.peak_error_unclipped.notna().any():
            g = rows[(rows.c_factor == 10) & (rows.t_start == starts.iloc[0])].sort_values("particle_steps")
            ax.semilogx(
                g.particle_steps, g.peak_error_unclipped, "k:", lw=0.8, label="G5..G9 (the lab's unclipped)"
            )
        limit = target(case, metric, bounds)
        if limit is not None:
            ax.axhline(limit, color="r", ls="--", lw=0.9)
            ax.annotate(
                "issue-14 target",
                (0.02, limit),
                xycoords=("axes fraction", "data"),
                xytext=(0, 3),
                textcoords="offset points",
                fontsize=7,
                color="r",
            )
        ax.set(title=title, xlabel="particles x steps", ylim=(0, None))
        _plain_log_ticks(ax.xaxis)
        _finish_panel(ax)
    ax = axes[len(PANELS)]  # cost: particle-steps against particles, both benchmarks
    for k, (bench, g) in enumerate(df[df.benchmark.isin((BP5, BP4))].groupby("benchmark")):
        g = g[(g.c_factor == 10) & (g.t_start == g.t_start.mode().iloc[0])].sort_values("particles")
        ax.loglog(
            g.particles,
            g.particle_steps,
            "-o",
            color=f"C{k + 3}",
            mfc="none",
            label=f"{bench}: slope {cost_exponent(g):.2f}",
        )
    ax.set(title="cost against size (c0 = 10 x)", xlabel="particles", ylabel="particles x steps")
    _plain_log_ticks(ax.xaxis)
    _finish_panel(ax)
    return _save(fig, "NTHMP benchmarks at fine spacings (stored runs; labels: dx in mm)", path)


def _finish_panel(ax, loc="best"):
    ax.title.set_fontsize(9)
    ax.grid(True, which="both", lw=0.3, alpha=0.5)
    ax.legend(fontsize=6, loc=loc)


def _save(fig, title: str, path) -> Path:
    import matplotlib.pyplot as plt

    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def _plain_log_ticks(axis):
    """Log-axis labels at 1, 2 and 5 of each decade in plain numbers (matplotlib's default labels every
    minor tick in 10^x notation, and on less than a decade they overlap)."""
    import matplotlib.ticker

    axis.set_major_locator(matplotlib.ticker.LogLocator(subs=(1.0, 2.0, 5.0)))
    axis.set_major_formatter(matplotlib.ticker.FuncFormatter(lambda v, _: f"{v:.2g}".replace("e+0", "e")))
    axis.set_minor_locator(matplotlib.ticker.LogLocator(subs="auto"))
    axis.set_minor_formatter(matplotlib.ticker.NullFormatter())


def cost_exponent(g) -> float:
    """p in particle-steps ~ particles^p, least squares in log-log (1.5 in 2D at a fixed CFL:
    steps ~ 1/dx)."""
    import numpy as np

    if len(g) < 2:
        return math.nan
    return float(
        np.polyfit(np.log(g.particles.to_numpy(float)), np.log(g.particle_steps.to_numpy(float)), 1)[0]
    )


INTRO = (
    "The cases' spacings that approach the issue-14 targets take 10 minutes to 2 hours each on a 2-core CPU, "
    "more than a report reruns. These are stored runs (<code>benchmarks/flume_convergence.py</code>, "
    "<code>benchmarks/results/flume_convergence.csv</code>): each row keeps its command, commit, machine, "
    "threads and date, and was read by the cases' own readers (BP5: <code>composite_beach.lab_comparison"
    "</code>, the lab's clipped G10 read as a lower bound; run-up reader 'top' is the highest fluid at the "
    "wall, 'sheet' the sheet climbing it, at the 0.05 s outputs, 'sheet, watched' also ten times between "
    "them). BP5 is case B driven from the lab's incident gauge G4 "
    "(<code>wave_maker=record</code>, the NTHMP's way), to the wall run-up; BP4 the breaking case H/d = 0.3 "
    "at the defaults (the bed shear with Cf = 0.005 since 2026-12-21, the profiles zeroed on the settled "
    "still water since session 17, the still water laid out in bed-fitted columns since session 23). The "
    "first grey line on each panel is the same benchmark with the still water on the lattice, as every run "
    "before session 23 had it: it held half a row less water over each slope, which fell at the start and "
    "ran off the beach as a long hollow. On the BP4 panels the others are the case over a frictionless bed "
    "(its default before session 12) and the runs read above the nominal level; on the BP5 panels BP5 with "
    "the bed shear Cf = 0.005 and the nested runs (all with lattice water). "
    "The cost axis is particles x steps; wall seconds are in the table, on the stated "
    "machine and load. The dx = 0.03 BP5 row is the run CI repeats (tests/test_flume.py compares the two)."
)


def render(out_dir: Path, fig_dir: Path, path: Path = RESULTS, bounds=None) -> str:
    out_dir, fig_dir = Path(out_dir), Path(fig_dir)
    parts = [f'<h2 id="flume-convergence">Flume convergence (stored fine-spacing runs)</h2><p>{INTRO}</p>']
    df = load(path)
    if df is None or df.empty:
        parts.append(
            '<p class="warn">no stored flume runs (run <code>benchmarks/flume_convergence.py run bp5 '
            "--dx 0.01</code>)</p>"
        )
        return "\n".join(parts)
    png = chart(df, fig_dir / "flume_convergence.png", bounds)
    parts.append(f'<img src="{png.relative_to(out_dir).as_posix()}" alt="NTHMP benchmarks against cost">')
    met = []
    for bench, col, case, metric, title in PANELS:
        limit = target(case, metric, bounds)
        dx = largest_meeting(df, bench, col, limit)
        finest = df[(df.benchmark == bench) & df[col].notna()]
        best = finest.loc[finest.dx.idxmin()] if len(finest) else None
        step, spread = last_change(df, bench, col)
        met.append(
            f"<tr><td>{html.escape(title)}</td><td>{fmt(limit)}</td><td>"
            f"{'not met at any stored spacing' if math.isnan(dx) else f'{dx:g} m'}</td><td>"
            + (f"{fmt(float(best[col]))} at {fmt(float(best.dx))} m" if best is not None else "-")
            + f"</td><td>{fmt(step)}</td><td>{fmt(spread)}</td></tr>"
        )
    parts.append(
        "<h3>Largest spacing meeting each target</h3><p>'Last refinement': the change of the mean between the "
        "two finest stored spacings (a converged quantity changes by much less than its bound); 'spread': the "
        "largest range between runs at one spacing (still-water history, c0).</p>"
        "<table><tr><th>target</th><th>bound</th>"
        "<th>largest stored dx meeting it (and every finer run)</th><th>finest stored run</th>"
        "<th>last refinement</th><th>spread at one dx</th></tr>"
        + "".join(met)
        + "</table>"
    )
    hidden = ("h_factor", "particle_steps", "arrival_shift_s", "command")   # in the CSV
    df = df.assign(particle_steps_per_s=df.particle_steps / df.wall_s)      # on the row's machine and load
    cols = [c for c in df.columns if c not in hidden]
    cols.insert(cols.index("wall_s") + 1, cols.pop(cols.index("particle_steps_per_s")))
    parts.append(f"<details><summary>every stored run</summary>{html_table(df.to_dict('records'), cols)}</details>")
    parts.append(render_sweep(out_dir, fig_dir, bounds=bounds))
    parts.append(render_pistons(out_dir, fig_dir, bounds=bounds))
    return "\n".join(parts)


def sweep_chart(df, path: Path) -> Path:
    """Run-up against H/d: on the lab's 1:19.85 beach the SPH runs over the lab's 77 runs, Synolakis' law and
    the shallow-water model with the same friction; on other slopes SPH against that model and the law."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    from reference.solitary import bp4_lab_runup, law_max_h_over_d, synolakis_runup

    lab_slope = np.isclose(df.beach_cot, LAB_COT)
    others = sorted(set(df.beach_cot[~lab_slope]))
    fig, axes = plt.subplots(1, 1 + len(others), figsize=(5.6 * (1 + len(others)), 4.2), squeeze=False)
    for ax, cot in zip(axes[0], [LAB_COT, *others]):
        rows = df[np.isclose(df.beach_cot, cot)]
        hd = np.geomspace(0.005, 0.7, 60)
        law = hd <= law_max_h_over_d(cot)
        ax.loglog(hd[law], synolakis_runup(hd[law], cot), "k-", lw=1, label="Synolakis (1987) law (non-breaking)")
        ax.loglog(hd[~law], synolakis_runup(hd[~law], cot), "k:", lw=0.6)
        if cot == LAB_COT:
            lab = bp4_lab_runup()
            ax.loglog(lab.H_over_d, lab.R_over_d, ".", color="0.4", ms=4, label="lab runs (Synolakis 1987)")
        # today's still water (bed-fitted columns) filled; the runs with the lattice's water (before session 23)
        # hollow and thin, beside them
        for k, ((depth, dx), g) in enumerate(rows.groupby(["depth", "dx"])):
            for layout, lg in g.groupby("water_layout"):
                lg = lg.sort_values("H_over_d")
                fitted = layout != "lattice"
                ax.loglog(lg.H_over_d, lg.runup_over_d, "os^Dv"[k % 5], color=f"C{k}",
                          mfc=None if fitted else "none", ms=6 if fitted else 5, alpha=1.0 if fitted else 0.55,
                          label=f"SPH d = {100 * depth:g} cm, dx = {1000 * dx:g} mm (d/dx {depth / dx:.0f})"
                                + ("" if fitted else ", lattice water"))
        g = rows.drop_duplicates("H_over_d").sort_values("H_over_d")
        ax.loglog(g.H_over_d, g.nswe_runup_over_d, "x--", color="g", lw=0.8,
                  label="shallow water, same Cf (reference/nswe)")
        cf = ", ".join(f"{c:g}" for c in sorted(set(rows.bed_friction)))
        ax.set(title=f"beach 1:{cot:g}, bed friction Cf = {cf}", xlabel="H/d", ylabel="R/d",
               xlim=(0.004, 0.8), ylim=(0.01, 2.0))
        _finish_panel(ax, loc="upper left")   # the runs lie along the diagonal, H/d 0.05-0.6
    return _save(fig, "BP4 run-up against wave height (stored runs)", path)


def render_sweep(out_dir: Path, fig_dir: Path, path: Path = SWEEP, bounds=None) -> str:
    """The stored BP4 runs at other H/d, depths and slopes: chart, and each run against the lab's runs near
    its H/d with the run-up bound of thresholds.toml."""
    out_dir, fig_dir = Path(out_dir), Path(fig_dir)
    parts = ['<h3 id="bp4-sweep">BP4 at other waves, depths and slopes (stored runs)</h3>'
             "<p>The defaults were fixed on the lab's H/d = 0.3 at d = 15 cm; these runs keep them (bed friction "
             "Cf = 0.005 included) for other waves and sites.  'lab': the local fit through Synolakis' measured "
             "runs near the run's H/d (reference/solitary.lab_runup_near; 'scatter': the runs' rms spread about "
             "it); on other slopes there is no lab record, and the shallow-water model with the same friction "
             "is the reference.</p>"]
    df = load(path)
    if df is None or df.empty:
        parts.append('<p class="warn">no stored runs (benchmarks/flume_convergence.py run bp4-h --dx 0.01 '
                     "--set H_over_d=0.45)</p>")
        return "\n".join(parts)
    if "water_layout" not in df:   # stored before the column (2026-12-24 session 24): the lattice's water
        df = df.assign(water_layout="lattice")
    png = sweep_chart(df, fig_dir / "bp4_runup_sweep.png")
    parts.append(f'<img src="{png.relative_to(out_dir).as_posix()}" alt="BP4 run-up against H/d">')
    limit = target(SWEEP_CASE, "runup_rel_error_lab", bounds)
    df = df.assign(meets=[("-" if not math.isfinite(e) or limit is None else ("yes" if e <= limit else "no"))
                          for e in df.runup_rel_error_lab])
    cols = ["H_over_d", "depth", "beach_cot", "bed_friction", "dx", "water_layout", "runup_over_d", "lab_over_d",
            "lab_scatter", "runup_rel_error_lab", "meets", "nswe_runup_over_d", "runup_rel_error_nswe",
            "particles", "steps", "wall_s", "threads", "commit", "command"]
    parts.append(f"<p>Bound on the error against the lab: {fmt(limit)} (thresholds.toml, "
                 f"<code>{SWEEP_CASE}</code>).</p>" + html_table(df.to_dict("records"), cols))
    return "\n".join(parts)


def piston_chart(df, path: Path, limit: float | None = None) -> Path:
    """Crest height over H against the distance from the paddle, one panel per H/d, one line per piston wave
    and spacing, with the crest bound as a band about 1."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    waves = sorted(set(df.wave))
    hds = sorted(set(df.H_over_d))
    fig, axes = plt.subplots(1, len(hds), figsize=(5.0 * len(hds), 3.8), squeeze=False)
    for ax, hd in zip(axes[0], hds):
        if limit is not None:
            ax.axhspan(1.0 - limit, 1.0 + limit, color="0.9", label=f"crest bound +-{limit:g} H")
        ax.axhline(1.0, color="k", lw=0.6)
        for k, wave in enumerate(waves):
            for j, (dx, g) in enumerate(df[(df.wave == wave) & (df.H_over_d == hd)].groupby("dx")):
                g = g.sort_values("x_over_d")
                ax.plot(g.x_over_d, g.crest_over_H, "-", marker="osd^v"[j % 5], color=f"C{k}", ms=4, lw=1,
                        label=f"{wave}, dx = {1000 * dx:g} mm (d/dx {g.depth.iloc[0] / dx:.0f})")
        ax.set(title=f"H/d = {hd:g}", xlabel="distance from the paddle / d", ylabel="first crest / H")
        _finish_panel(ax)
    return _save(fig, "Solitary-wave piston on a flat bed: the crest it makes (stored runs)", path)


def render_pistons(out_dir: Path, fig_dir: Path, path: Path = PISTONS, bounds=None) -> str:
    """The stored flat-bed runs of composite-beach's solitary-wave piston for each piston_wave: chart and
    each run's worst crest and arrival."""
    out_dir, fig_dir = Path(out_dir), Path(fig_dir)
    parts = ['<h3 id="piston-waves">Solitary-wave piston on a flat bed (stored runs)</h3>'
             "<p>composite-beach's <code>wave_maker=solitary</code> on a flat bed: the piston moves with the "
             "depth-averaged speed of <code>piston_wave</code>'s solitary wave (Goring 1978): Rayleigh's "
             "(Guizien &amp; Barthelemy 2002, the default), Goring's Boussinesq wave or Grimshaw's third order. "
             "A wave that keeps the height it was made for keeps crest/H at 1 all along; 'arrival': the crest's "
             "time against the piston's t0 + x / c, negative when early.</p>"]
    df = load(path)
    if df is None or df.empty:
        parts.append('<p class="warn">no stored runs (benchmarks/piston_waves.py)</p>')
        return "\n".join(parts)
    limit = crest_limit(bounds)
    png = piston_chart(df, fig_dir / "piston_waves.png", limit)
    parts.append(f'<img src="{png.relative_to(out_dir).as_posix()}" alt="solitary-wave piston crests">')
    rows = []
    for (wave, hd, dx), g in df.groupby(["wave", "H_over_d", "dx"]):
        worst = g.loc[(g.crest_over_H - 1.0).abs().idxmax()]
        rows.append(dict(wave=wave, H_over_d=hd, dx=dx, x_over_d=f"{g.x_over_d.min():g}..{g.x_over_d.max():g}",
                         crest_over_H_first=float(g.sort_values("x_over_d").crest_over_H.iloc[0]),
                         crest_over_H_last=float(g.sort_values("x_over_d").crest_over_H.iloc[-1]),
                         worst_crest_error=float(worst.crest_over_H - 1.0),
                         meets=("-" if limit is None else ("yes" if abs(worst.crest_over_H - 1.0) <= limit else "no")),
                         arrival_error_last_s=float(g.sort_values("x_over_d").arrival_error_s.iloc[-1]),
                         particles=int(g.particles.iloc[0]), steps=int(g.steps.iloc[0]), wall_s=float(g.wall_s.iloc[0]),
                         commit=g.commit.iloc[0], command=g.command.iloc[0]))
    parts.append(f"<p>Crest bound: {fmt(limit)} of H (thresholds.toml, <code>{PISTON_CASE}</code>).</p>"
                 + html_table(rows, list(rows[0])))
    return "\n".join(parts)


def crest_limit(bounds=None) -> float | None:
    """The crest bound the default piston is held to in CI (thresholds.toml, PISTON_CASE, quick mode)."""
    from reports import thresholds as th

    for b in th.load() if bounds is None else bounds:
        if b.case == PISTON_CASE and b.metric == "crest_rel_error_max" and b.max is not None:
            return float(b.max)
    return None


# a stored column and the case metric it was read from (BP5)
BP5_METRICS = {
    "runup": "wall_runup_max",
    "peak_error": "gauge_peak_rel_error_mean",
    "arrival_error_s": "gauge_arrival_error_max",
}


def changes_from_stored(metrics: dict, params: dict, path: Path = RESULTS) -> dict:
    """A fresh BP5 run (case B from G4) against its stored row (same dx, c_factor and start): the run-up's
    relative change, the peak error's and the arrival error's absolute changes (thresholds.toml,
    composite-beach/stored-row).  Raises LookupError when no row matches: the table no longer describes
    what the code runs."""
    df = load(path)
    if df is None:
        raise LookupError(f"no stored runs in {path}")
    rows = df[
        (df.benchmark == BP5)
        & (abs(df.dx - params["dx"]) < 1e-12)
        & (abs(df.c_factor - params["c_factor"]) < 1e-9)
        & (abs(df.t_start - params["t_start"]) < 1e-6)
    ]
    if rows.empty:
        raise LookupError(
            f"no stored BP5 row at dx = {params['dx']:g}, c_factor = {params['c_factor']:g}, "
            f"t_start = {params['t_start']:g} in {path}"
        )
    row = rows.iloc[-1]
    return {
        "runup_rel_change": abs(metrics[BP5_METRICS["runup"]] - row.runup) / row.runup,
        "peak_error_change": abs(metrics[BP5_METRICS["peak_error"]] - row.peak_error),
        "arrival_error_change_s": abs(metrics[BP5_METRICS["arrival_error_s"]] - row.arrival_error_s),
    }
