"""Pictures of particle scenes: PNG frames and animated GIFs, 2D and 3D, off-screen.

Stable API (cases and the report call these):

    render_frame(source, path_png, color_by="speed", ...)        -> Path
    render_animation(source, path_gif, color_by="speed", ...)    -> Path
    render_case_media(out_dir, color_by="speed", ...)            -> [png Path, gif Path]
    read_series(source)                                          -> list[Frame]

``source`` is any of: a :class:`sph.particles.Particles`, a pyvista data set, a ``.vtp``
file, a ``.pvd`` series, a folder holding one (``out_dir`` or ``out_dir/vtk`` as written by
:class:`sph.io.VtkSeries`), or a list of those (or of ``(t, item)`` pairs).  ``color_by`` is
``"speed"`` (|v|, also accepted as ``"velocity"``), ``"pressure"``, ``"density"`` or any other
point-data array of the frames.  Fluid particles are coloured, wall particles drawn grey
(opaque in 2D; faint in 3D so the water stays visible).

Rendering uses VTK through ``pyvista.Plotter(off_screen=True)``: it works on this headless
machine (no X, no GPU; VTK prints a "bad X server connection" warning and renders off
screen anyway).  ``backend="auto"`` first probes that in a child process (a broken OpenGL
stack can kill the process rather than raise) and falls back to matplotlib scatter plots
when it fails; ``backend="pyvista"`` or ``"matplotlib"`` forces one.  GIFs are assembled
with Pillow from the rendered frames, whichever backend drew them.

A 2D scene is viewed along -z with a parallel projection and particles drawn as squares
one spacing wide (the spacing is read from the nearest-neighbour distance), so the picture
shows the particle lattice at its true size; a 3D scene is viewed obliquely from the front
left and above.  The view and the colour range are fixed over an animation (the bounds of
all frames, the 0-99.5 percentile range of the coloured field), so frames are comparable.
"""
from __future__ import annotations

import math
import os
import subprocess
import sys
import warnings
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path

import numpy as np

FLUID_KIND = 0
_LABELS = {"speed": "speed [m/s]", "pressure": "p [Pa]", "density": "rho [kg/m^3]",
           "temperature": "T [K]"}
_CMAPS = {"speed": "turbo", "pressure": "viridis", "density": "coolwarm", "temperature": "inferno"}


@dataclass
class Frame:
    """One output time: points (N, 3) (z = 0 in 2D), kind (N,), point data by name."""

    t: float
    points: np.ndarray
    kind: np.ndarray
    data: dict = field(default_factory=dict)

    @property
    def dim(self) -> int:
        z = self.points[:, 2]
        return 3 if z.size and float(z.max() - z.min()) > 0.0 else 2

    @property
    def fluid(self) -> np.ndarray:
        return self.kind == FLUID_KIND

    def values(self, color_by: str) -> np.ndarray:
        name = "speed" if color_by == "velocity" else color_by
        if name in self.data:
            return np.asarray(self.data[name], dtype=float)
        if name == "speed" and "velocity" in self.data:
            return np.linalg.norm(np.asarray(self.data["velocity"], dtype=float), axis=1)
        raise ValueError(f"color_by={color_by!r}: no such point data (have {', '.join(sorted(self.data))})")


# ---------------------------------------------------------------------------- reading
def _frame_from_particles(pa, t: float) -> Frame:
    pts = pa.x if pa.dim == 3 else np.column_stack([pa.x, np.zeros(pa.n)])
    data = {"speed": np.linalg.norm(pa.v, axis=1), "pressure": pa.p.copy(), "density": pa.rho.copy()}
    if np.any(pa.T):
        data["temperature"] = pa.T.copy()
    return Frame(t, np.array(pts, dtype=float), pa.kind.astype(np.int32), data)


def _frame_from_dataset(ds, t: float) -> Frame:
    pts = np.asarray(ds.points, dtype=float)
    data = {k: np.asarray(ds.point_data[k]) for k in ds.point_data.keys()}
    kind = data.pop("kind", np.zeros(pts.shape[0])).astype(np.int32)
    return Frame(t, pts, kind, data)


def _pvd_entries(pvd: Path) -> list[tuple[float, Path]]:
    root = ET.parse(pvd).getroot()
    out = [(float(d.get("timestep", i)), pvd.parent / d.get("file"))
           for i, d in enumerate(root.iter("DataSet"))]
    return sorted(out, key=lambda e: e[0])


def _find_pvd(folder: Path) -> Path:
    for d in (folder, folder / "vtk"):
        found = sorted(d.glob("*.pvd")) if d.is_dir() else []
        if found:
            return found[0]
    raise FileNotFoundError(f"no .pvd series in {folder} or {folder / 'vtk'}")


def read_series(source) -> list[Frame]:
    """The frames of ``source`` (see the module docstring), sorted by time."""
    import pyvista as pv

    if isinstance(source, Frame):
        return [source]
    if isinstance(source, tuple) and len(source) == 2 and isinstance(source[0], (int, float)):
        t, it = source       # one (t, item) pair
        return [Frame(float(t), f.points, f.kind, f.data) for f in read_series(it)]
    if isinstance(source, (list, tuple)):
        frames = []
        for k, item in enumerate(source):
            if isinstance(item, Frame):
                frames.append(item)
            elif isinstance(item, tuple) and len(item) == 2 and isinstance(item[0], (int, float)):
                frames.extend(read_series(item))
            else:
                frames.extend(Frame(float(k), f.points, f.kind, f.data) for f in read_series(item))
        return frames
    if hasattr(source, "x") and hasattr(source, "kind") and hasattr(source, "v"):
        return [_frame_from_particles(source, 0.0)]
    if isinstance(source, pv.DataSet):
        return [_frame_from_dataset(source, 0.0)]
    path = Path(source)
    if path.is_dir():
        path = _find_pvd(path)
    if path.suffix == ".pvd":
        return [_frame_from_dataset(pv.read(f), t) for t, f in _pvd_entries(path)]
    if path.exists():
        return [_frame_from_dataset(pv.read(path), 0.0)]
    raise FileNotFoundError(f"render: no frames at {path}")


# ---------------------------------------------------------------------------- view
@dataclass(frozen=True)
class View:
    """What stays fixed over an animation: bounds, colour range, particle size, window."""

    dim: int
    lo: tuple
    hi: tuple
    clim: tuple
    spacing: float
    window_size: tuple


def particle_spacing(points: np.ndarray) -> float:
    """Median nearest-neighbour distance of (a sample of) the points."""
    from scipy.spatial import cKDTree

    if points.shape[0] < 2:
        return 1.0
    rng = np.random.default_rng(0)
    sample = points[rng.choice(points.shape[0], min(points.shape[0], 4000), replace=False)]
    d, _ = cKDTree(points).query(sample, k=2)
    return float(np.median(d[:, 1]))


def make_view(frames: list[Frame], color_by: str, clim=None, window_size=None, show_walls=True,
              bounds=None) -> View:
    f0 = frames[0]
    dim = f0.dim
    sel = [f.points if show_walls else f.points[f.fluid] for f in frames]
    allp = np.concatenate(sel) if bounds is None else None
    spacing = particle_spacing(f0.points[f0.fluid] if f0.fluid.any() else f0.points)
    if bounds is not None:
        b = np.asarray(bounds, dtype=float)
        lo, hi = b[0::2], b[1::2]
        if lo.size == 2:
            lo, hi = np.append(lo, 0.0), np.append(hi, 0.0)
    else:
        lo = allp.min(axis=0) - 0.5 * spacing
        hi = allp.max(axis=0) + 0.5 * spacing
    if clim is None:
        vals = np.concatenate([f.values(color_by)[f.fluid] for f in frames])
        vals = vals[np.isfinite(vals)]
        if vals.size == 0:
            clim = (0.0, 1.0)
        else:
            lo_v = 0.0 if color_by in ("speed", "velocity") else float(np.percentile(vals, 0.5))
            hi_v = float(np.percentile(vals, 99.5))
            clim = (lo_v, hi_v if hi_v > lo_v else lo_v + 1.0)
    if window_size is None:
        if dim == 2:
            w = 1200
            ext = np.maximum(hi - lo, 1e-12)
            window_size = (w, int(np.clip(w * 0.84 / ext[0] * ext[1] / 0.84, 320, 900)))
        else:
            window_size = (1200, 800)
    return View(dim, tuple(lo), tuple(hi), tuple(float(c) for c in clim), spacing,
                tuple(int(s) for s in window_size))


# ---------------------------------------------------------------------------- pyvista backend
@lru_cache(maxsize=None)
def _quiet_vtk_log() -> None:
    """Without a display VTK's X window logs "bad X server connection" as a warning on each first render, then
    renders off screen all the same (the probe of :func:`offscreen_available` has checked that it does): keep
    VTK's log to errors there, so a headless `make verify` does not print a warning that is not one."""
    if os.environ.get("DISPLAY"):
        return
    from vtkmodules.vtkCommonCore import vtkLogger

    vtkLogger.SetStderrVerbosity(vtkLogger.VERBOSITY_ERROR)


def _pv_image(frame: Frame, view: View, color_by: str, cmap: str, title: str, show_walls: bool) -> np.ndarray:
    import pyvista as pv

    _quiet_vtk_log()
    win_w, win_h = view.window_size
    pl = pv.Plotter(off_screen=True, window_size=list(view.window_size))
    pl.set_background("white")
    lo, hi = np.array(view.lo), np.array(view.hi)
    fl = frame.fluid
    label = _LABELS.get(color_by if color_by != "velocity" else "speed", color_by)
    sbar = dict(title=label, color="black", vertical=True, position_x=0.87, position_y=0.12,
                width=0.05, height=0.7, fmt="%.3g", title_font_size=16, label_font_size=14)
    if view.dim == 2:
        # parallel projection: the domain fills the left 84 % (the colour bar takes the rest)
        ext = np.maximum(hi - lo, 1e-12)
        ppm = min(0.84 * win_w / ext[0], 0.84 * win_h / ext[1])      # pixels per metre
        ps = float(max(1, math.ceil(view.spacing * ppm)))   # whole pixels: no seams between squares
        if show_walls and (~fl).any():
            pl.add_points(frame.points[~fl], color="#9a9a9a", point_size=ps, render_points_as_spheres=False)
        if fl.any():
            pl.add_points(frame.points[fl], scalars=frame.values(color_by)[fl], cmap=cmap, clim=view.clim,
                          point_size=ps, render_points_as_spheres=False, scalar_bar_args=sbar)
        c = 0.5 * (lo + hi)
        focal = np.array([c[0] + (0.5 - 0.43) * win_w / ppm, c[1] + (0.5 - 0.46) * win_h / ppm, 0.0])
        pl.enable_parallel_projection()
        pl.camera.focal_point = tuple(focal)
        pl.camera.position = tuple(focal + np.array([0.0, 0.0, 10.0 * float(ext.max())]))
        pl.camera.up = (0.0, 1.0, 0.0)
        pl.camera.parallel_scale = 0.5 * win_h / ppm
    else:
        ext = float(np.max(hi - lo))
        ps = max(2.0, min(12.0, 1.6 * view.spacing / ext * win_w))
        if show_walls and (~fl).any():
            pl.add_points(frame.points[~fl], color="#8a8a8a", opacity=0.08, point_size=max(1.0, 0.6 * ps),
                          render_points_as_spheres=False)
        if fl.any():
            pl.add_points(frame.points[fl], scalars=frame.values(color_by)[fl], cmap=cmap, clim=view.clim,
                          point_size=ps, render_points_as_spheres=True, scalar_bar_args=sbar)
        box = pv.Box(bounds=(lo[0], hi[0], lo[1], hi[1], lo[2], hi[2]))
        pl.add_mesh(box.outline(), color="black", line_width=1)
        c = 0.5 * (lo + hi)
        d = np.array([-0.55, -1.0, 0.75])       # from the front left, above the floor
        d /= np.linalg.norm(d)
        pl.camera.focal_point = tuple(c)
        pl.camera.position = tuple(c + 2.2 * ext * d)
        pl.camera.up = (0.0, 0.0, 1.0)
        pl.reset_camera(bounds=(lo[0], hi[0], lo[1], hi[1], lo[2], hi[2]))
        pl.camera.zoom(1.15)
    if title:
        pl.add_text(title, position=(12, win_h - 34), font_size=12, color="black")
    img = pl.screenshot(return_img=True)
    pl.close()
    return np.asarray(img)


# ---------------------------------------------------------------------------- matplotlib backend
def _mpl_image(frame: Frame, view: View, color_by: str, cmap: str, title: str,
               show_walls: bool) -> np.ndarray:
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    win_w, win_h = view.window_size
    dpi = 100
    fig = Figure(figsize=(win_w / dpi, win_h / dpi), dpi=dpi)
    FigureCanvasAgg(fig)
    lo, hi = np.array(view.lo), np.array(view.hi)
    fl = frame.fluid
    label = _LABELS.get(color_by if color_by != "velocity" else "speed", color_by)
    if view.dim == 2:
        ax = fig.add_axes([0.04, 0.06, 0.78, 0.84])
        ax.set_xlim(lo[0], hi[0])
        ax.set_ylim(lo[1], hi[1])
        ax.set_aspect("equal")
        # marker size: one spacing, in points, at the axes' scale
        bbox = ax.get_window_extent()
        ppm = min(bbox.width / (hi[0] - lo[0]), bbox.height / (hi[1] - lo[1]))
        s = (max(0.5, view.spacing * ppm) * 72.0 / dpi) ** 2
        if show_walls and (~fl).any():
            ax.scatter(frame.points[~fl, 0], frame.points[~fl, 1], s=s, c="#9a9a9a", marker="s", linewidths=0)
        sc = ax.scatter(frame.points[fl, 0], frame.points[fl, 1], s=s, c=frame.values(color_by)[fl],
                        cmap=cmap,
                        vmin=view.clim[0], vmax=view.clim[1], marker="s", linewidths=0)
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
    else:
        ax = fig.add_axes([0.0, 0.0, 0.85, 0.92], projection="3d")
        if show_walls and (~fl).any():
            w = frame.points[~fl]
            ax.scatter(w[:, 0], w[:, 1], w[:, 2], s=0.3, c="#9a9a9a", alpha=0.05, linewidths=0)
        p = frame.points[fl]
        sc = ax.scatter(p[:, 0], p[:, 1], p[:, 2], s=2.0, c=frame.values(color_by)[fl], cmap=cmap,
                        vmin=view.clim[0], vmax=view.clim[1], linewidths=0, depthshade=False)
        ax.set_xlim(lo[0], hi[0])
        ax.set_ylim(lo[1], hi[1])
        ax.set_zlim(lo[2], hi[2])
        ax.set_box_aspect(tuple(np.maximum(hi - lo, 1e-12)))
        ax.view_init(elev=30, azim=-60)
    cax = fig.add_axes([0.87, 0.12, 0.03, 0.7])
    fig.colorbar(sc, cax=cax, label=label)
    if title:
        fig.text(0.02, 0.95, title, fontsize=12)
    fig.canvas.draw()
    return np.asarray(fig.canvas.buffer_rgba())[:, :, :3].copy()


# ---------------------------------------------------------------------------- backend choice
@lru_cache(maxsize=None)
def offscreen_available() -> bool:
    """Whether VTK renders off screen here (probed once, in a child process)."""
    probe = ("import numpy as np, pyvista as pv\n"
             "pl = pv.Plotter(off_screen=True, window_size=[64, 64])\n"
             "pl.add_points(np.random.rand(10, 3))\n"
             "img = pl.screenshot(return_img=True)\n"
             "assert img.shape[0] == 64\n")
    try:
        r = subprocess.run([sys.executable, "-c", probe], capture_output=True, timeout=120)
    except (OSError, subprocess.TimeoutExpired):
        return False
    return r.returncode == 0


def _backend(name: str) -> str:
    if name not in ("auto", "pyvista", "matplotlib"):
        raise ValueError(f"backend must be auto|pyvista|matplotlib, got {name!r}")
    if name != "auto":
        return name
    if offscreen_available():
        return "pyvista"
    warnings.warn("VTK off-screen rendering is not available here: falling back to matplotlib", stacklevel=3)
    return "matplotlib"


def _draw(frame, view, color_by, cmap, title, show_walls, backend) -> np.ndarray:
    draw = _pv_image if backend == "pyvista" else _mpl_image
    return draw(frame, view, color_by, cmap or _CMAPS.get(color_by, "viridis"), title, show_walls)


def _title(frame: Frame, label: str | None) -> str:
    t = f"t = {frame.t:.3f} s"
    return f"{label}   {t}" if label else t


# ---------------------------------------------------------------------------- public API
def render_frame(source, path_png, color_by: str = "speed", *, time: float | None = None, clim=None,
                 cmap: str | None = None, title: str | None = None, show_walls: bool = True,
                 window_size=None, bounds=None, backend: str = "auto") -> Path:
    """Render one frame of ``source`` to a PNG and return its path.

    ``time`` picks the frame of a series nearest that time (default: the last one);
    ``title`` is prefixed to "t = ... s"; ``bounds`` = (xmin, xmax, ymin, ymax[, zmin, zmax])
    frames the view (default: all particles of the frame).
    """
    from PIL import Image

    frames = read_series(source)
    if not frames:
        raise ValueError("render_frame: source holds no frames")
    if time is None:
        frame = frames[-1]
    else:
        frame = min(frames, key=lambda f: abs(f.t - time))
    view = make_view([frame], color_by, clim, window_size, show_walls, bounds)
    img = _draw(frame, view, color_by, cmap, _title(frame, title), show_walls, _backend(backend))
    path = Path(path_png)
    path.parent.mkdir(parents=True, exist_ok=True)
    Image.fromarray(img).save(path)
    return path


def render_animation(source, path_gif, color_by: str = "speed", *, fps: float = 10.0, max_frames: int = 60,
                     clim=None, cmap: str | None = None, title: str | None = None, show_walls: bool = True,
                     window_size=None, bounds=None, backend: str = "auto") -> Path:
    """Render the frames of a series (at most ``max_frames``, evenly picked, the last kept) to an
    animated GIF played at ``fps`` and return its path.  View and colour range are fixed."""
    from PIL import Image

    frames = read_series(source)
    if not frames:
        raise ValueError("render_animation: source holds no frames")
    if len(frames) > max_frames:
        pick = np.unique(np.rint(np.linspace(0, len(frames) - 1, max_frames)).astype(int))
        frames = [frames[i] for i in pick]
    if window_size is None and frames[0].dim == 3:
        window_size = (960, 640)
    view = make_view(frames, color_by, clim, window_size, show_walls, bounds)
    if window_size is None and view.dim == 2:   # animations a little smaller than stills
        w, h = view.window_size
        view = View(view.dim, view.lo, view.hi, view.clim, view.spacing, (900, int(h * 900 / w)))
    be = _backend(backend)
    images = [Image.fromarray(_draw(f, view, color_by, cmap, _title(f, title), show_walls, be))
              .convert("P", palette=Image.ADAPTIVE, colors=256) for f in frames]
    path = Path(path_gif)
    path.parent.mkdir(parents=True, exist_ok=True)
    images[0].save(path, save_all=True, append_images=images[1:], duration=int(round(1000.0 / fps)),
                   loop=0, optimize=False)
    return path


def render_case_media(out_dir, color_by: str = "speed", *, name: str | None = None, time: float | None = None,
                      title: str | None = None, fps: float = 10.0, max_frames: int = 60,
                      backend: str = "auto",
                      **kwargs) -> list[Path]:
    """One PNG (the frame nearest ``time``, default the last) and one animated GIF of the VTK
    series a case wrote with ``--vtk`` into ``out_dir`` (``out_dir/vtk/*.pvd``).

    Writes ``out_dir/<name>.png`` and ``out_dir/<name>.gif`` (name defaults to the series'
    file stem plus the field, e.g. ``particles_speed``) and returns ``[png, gif]``.
    """
    out = Path(out_dir)
    pvd = _find_pvd(out)
    stem = name or f"{pvd.stem}_{color_by}"
    be = _backend(backend)
    frames = read_series(pvd)
    png = render_frame(frames, out / f"{stem}.png", color_by, time=time, title=title, backend=be, **kwargs)
    gif = render_animation(frames, out / f"{stem}.gif", color_by, fps=fps, max_frames=max_frames, title=title,
                           backend=be, **kwargs)
    return [png, gif]


def image_stats(path_png) -> dict:
    """Size and the share of non-background pixels of a picture (a cheap check that it shows something)."""
    from PIL import Image

    img = np.asarray(Image.open(path_png).convert("RGB")).astype(int)
    drawn = np.any(np.abs(img - 255) > 8, axis=2)
    return {"width": img.shape[1], "height": img.shape[0], "drawn_fraction": float(drawn.mean())}


__all__ = ["Frame", "View", "read_series", "render_frame", "render_animation", "render_case_media",
           "offscreen_available", "particle_spacing", "image_stats"]
