"""Pictures the GUI shows, drawn by the project's own code and saved as PNG files.

The agreement plot is the case's ``plot(result)`` (the report's figure), the particle
frames are :func:`sph.render.render_frame` over the run's VTK series, and the t = 0
preview is the case's ``scene_preview(cfg)`` when it has one, else its ``build(cfg)``
particles drawn by the same renderer.  Only the gauge / time-series overlay is drawn
here: the CSV columns against time, one line per column and run, nothing computed.
All functions run in one worker thread of the server (matplotlib's pyplot and VTK are
not thread-safe), never in the request handlers.
"""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")


def save_figure(fig, path: Path) -> Path:
    import matplotlib.pyplot as plt

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path


def case_plot(mod, folder: Path, path: Path) -> Path | None:
    """The case's own agreement plot of a finished run, from the files the run wrote."""
    from .model import load_result

    if not hasattr(mod, "plot"):
        return None
    result = load_result(folder)
    if result is None or result.status != "ok":
        return None
    fig = mod.plot(result)
    if isinstance(fig, (list, tuple)):
        fig = fig[0]
    return save_figure(fig, path)


def scene_preview(mod, cfg, path: Path) -> Path:
    """The scene at t = 0: ``mod.scene_preview(cfg)`` (a matplotlib figure, particles or a geometry
    dict) or ``mod.build(cfg)``."""
    from sph.render import render_frame

    if hasattr(mod, "scene_preview"):
        out = mod.scene_preview(cfg)
    elif hasattr(mod, "build"):
        out = mod.build(cfg)
    else:
        raise ValueError(f"case {mod.NAME} has neither scene_preview(cfg) nor build(cfg)")
    if hasattr(out, "savefig"):
        return save_figure(out, path)
    if isinstance(out, dict):
        return save_figure(scene_figure(out, f"{mod.NAME} at t = 0"), path)
    particles = out[0] if isinstance(out, tuple) else out
    return render_frame(particles, path, "pressure", title=f"{mod.NAME} at t = 0 (walls grey)",
                        window_size=(720, 480))


def scene_figure(scene: dict, title: str):
    """A flume geometry as the case describes it (``scene_preview(cfg)`` returning a dict): ``bed``
    [[x, z], ...], ``water`` polygon, ``level``, ``paddle_x`` and ``paddle_travel``, ``wall_x``,
    ``gauges`` {name: x}; keys that are absent are not drawn."""
    import matplotlib.pyplot as plt
    import numpy as np

    fig, ax = plt.subplots(figsize=(8, 3.2))
    if scene.get("water"):
        w = np.asarray(scene["water"], dtype=float)
        ax.fill(w[:, 0], w[:, 1], color="tab:blue", alpha=0.35, lw=0, label="water")
    if scene.get("bed"):
        b = np.asarray(scene["bed"], dtype=float)
        ax.fill_between(b[:, 0], b[:, 1], b[:, 1].min() - 0.05 * max(np.ptp(b[:, 1]), 0.1), color="0.6",
                        label="bed")
        ax.plot(b[:, 0], b[:, 1], "k-", lw=1)
    top = scene.get("level") or 0.0
    if scene.get("paddle_x") is not None:
        ax.axvline(scene["paddle_x"], color="tab:red", lw=2, label="paddle")
        if scene.get("paddle_travel"):
            lo, hi = scene["paddle_travel"]
            ax.axvspan(lo, hi, color="tab:red", alpha=0.12, label="paddle travel")
    if scene.get("wall_x") is not None:
        ax.axvline(scene["wall_x"], color="k", lw=2)
    for name, x in (scene.get("gauges") or {}).items():
        ax.axvline(x, color="tab:green", ls="--", lw=0.8)
        ax.text(x, top, f" {name}", rotation=90, va="bottom", fontsize=7, color="tab:green")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("z [m]")
    ax.set_title(title, fontsize=10)
    ax.legend(fontsize=7, loc="upper left")
    fig.tight_layout()
    return fig


def particle_frame(folder: Path, color_by: str, time: float, path: Path) -> Path:
    from sph.render import render_frame

    return render_frame(Path(folder), path, color_by, time=time, window_size=(720, 480))


def time_series(runs: list[tuple[str, Path]], file: str, path: Path) -> Path | None:
    """Columns of ``file`` against its first column (``t`` for gauges), overlaid for several runs.

    A file whose first column repeats (profiles at several times) is drawn at its last time.
    """
    import matplotlib.pyplot as plt
    import pandas as pd

    fig, ax = plt.subplots(figsize=(7.5, 3.6))
    drawn = 0
    styles = ("-", "--", ":", "-.")
    for k, (label, folder) in enumerate(runs):
        p = Path(folder) / file
        if not p.is_file():
            continue
        df = pd.read_csv(p)
        if df.shape[1] < 2:
            continue
        x = df.columns[0]
        if x == "t" and df[x].duplicated().any() and df.shape[1] > 2:
            last = df[df[x] == df[x].max()]
            df, x = last.drop(columns=[x]), last.columns[1]
        for c in df.columns:
            if c == x or not pd.api.types.is_numeric_dtype(df[c]):
                continue
            ax.plot(df[x], df[c], styles[k % len(styles)], lw=1.2, marker="." if len(df) <= 30 else None,
                    label=f"{c} ({label})" if len(runs) > 1 else c)
            drawn += 1
    if not drawn:
        plt.close(fig)
        return None
    ax.set_xlabel(x)
    ax.set_title(file, fontsize=10)
    if drawn <= 14:
        ax.legend(fontsize=7, ncol=2)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    return save_figure(fig, path)
