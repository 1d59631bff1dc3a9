"""Outputs: metrics.json, CSV series, and VTK frames (.vtp per output + a .pvd series) for ParaView; and the
one reader of a user's input tables (bathymetry, paddle and record files), which the CLI and the GUI share."""
from __future__ import annotations

import json
import math
import os
import re
import tempfile
from pathlib import Path
from xml.sax.saxutils import quoteattr

import numpy as np

from .config import ConfigError


def _jsonable(v):
    if isinstance(v, dict):
        return {str(k): _jsonable(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_jsonable(x) for x in v]
    if isinstance(v, (np.integer,)):
        return int(v)
    if isinstance(v, (np.floating, float)):
        f = float(v)
        return f if math.isfinite(f) else None
    if isinstance(v, np.ndarray):
        return _jsonable(v.tolist())
    if isinstance(v, np.bool_):
        return bool(v)
    return v


def atomic_write(path, data) -> Path:
    """Write ``data`` (str or bytes) to ``path`` so that a reader, or a run killed at any instant,
    sees the old file or the new one, never part of one: a temporary file in the same folder,
    flushed and fsynced, then renamed over ``path`` (rename is atomic within a file system),
    then the folder fsynced so the rename itself survives a power cut."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    raw = data.encode() if isinstance(data, str) else data
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(raw)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    try:
        dfd = os.open(path.parent, os.O_RDONLY)
    except OSError:  # some systems cannot open a folder; the rename stands anyway
        return path
    try:
        os.fsync(dfd)
    except OSError:
        pass
    finally:
        os.close(dfd)
    return path


def write_json(path: Path, obj: dict) -> None:
    atomic_write(path, json.dumps(_jsonable(obj), indent=2, sort_keys=False) + "\n")


def write_csv(path: Path, df) -> None:
    """A DataFrame as CSV (header row, 10 significant digits), written atomically."""
    atomic_write(path, df.to_csv(index=False, float_format="%.10g"))


def _fsync_rename(tmp: Path, path: Path) -> None:
    with open(tmp, "rb+") as f:
        os.fsync(f.fileno())
    os.replace(tmp, path)


class VtkSeries:
    """One .vtp file per output time plus ``<name>.pvd`` indexing them by time.

    Point data: velocity (vector), pressure, density, kind, and temperature when present.
    The .pvd is rewritten after each frame, so a run that stops early leaves a valid series.
    """

    def __init__(self, out_dir: Path, name: str = "particles"):
        self.dir = Path(out_dir) / "vtk"
        self.dir.mkdir(parents=True, exist_ok=True)
        self.name = name
        self.frames: list[tuple[float, str]] = []

    def write(self, pa, t: float, extra: dict | None = None) -> Path:
        import pyvista as pv

        pts = pa.x if pa.dim == 3 else np.column_stack([pa.x, np.zeros(pa.n)])
        cloud = pv.PolyData(np.ascontiguousarray(pts))
        vel = pa.v if pa.dim == 3 else np.column_stack([pa.v, np.zeros(pa.n)])
        cloud.point_data["velocity"] = vel
        cloud.point_data["speed"] = np.linalg.norm(pa.v, axis=1)
        cloud.point_data["pressure"] = pa.p
        cloud.point_data["density"] = pa.rho
        cloud.point_data["kind"] = pa.kind.astype(np.int32)
        if np.any(pa.T):
            cloud.point_data["temperature"] = pa.T
        for k, a in (extra or {}).items():
            cloud.point_data[k] = a
        fname = f"{self.name}_{len(self.frames):05d}.vtp"
        # complete or absent: VTK writes to a hidden temporary name, fsync + rename makes it the frame
        tmp = self.dir / f".{fname}.tmp.vtp"
        cloud.save(tmp, binary=True)
        _fsync_rename(tmp, self.dir / fname)
        self.frames.append((t, fname))
        self._write_pvd()
        return self.dir / fname

    def _write_pvd(self):
        rows = "\n".join(
            f'    <DataSet timestep="{t:.9g}" group="" part="0" file={quoteattr(f)}/>' for t, f in self.frames)
        xml = ('<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1" byte_order="LittleEndian">\n'
               f"  <Collection>\n{rows}\n  </Collection>\n</VTKFile>\n")
        atomic_write(self.dir / f"{self.name}.pvd", xml)


# ---------------------------------------------------------------------------- input tables
# The tables a case reads from a user's file: parameter -> (columns, optional columns).  The flume's readers
# (cases/_flume) and the GUI's uploads (sph/gui) take them from here.
INPUT_TABLES = {"bathymetry": (("x", "z"), ()), "paddle": (("t", "x"), ()), "record": (("t", "eta"), ("u",))}
_UNIT = re.compile(r"\s*[\[(][^\])]*[\])]")     # "x [m]", "t (s)": a bracketed unit after a name


def _split(line: str, sep):
    return [c.strip() for c in (line.split() if sep is None else line.split(sep))]


def _number(cell: str) -> float | None:
    try:
        return float(cell)
    except ValueError:
        return None


def read_table(text: str, param_name: str, columns: tuple, optional: tuple = (), origin: str = ""):
    """(values (n, len(columns) + k), file line of each row, the column names) of a user's table.

    The text is what a spreadsheet, a GIS or a script writes: cells separated by commas, else by
    semicolons, else by tabs or spaces (the first line that is not a comment decides); lines starting
    with '#' and blank lines skipped; a header row naming the ``columns`` in any order and case, a
    bracketed unit allowed ("x [m]", "t (s)"), the ``optional`` columns taken when named; or no header
    at all, the first row numbers, read as the ``columns`` then the ``optional`` in that order.  Every
    row has as many cells as the first; every cell is a finite number.  A bad table raises ConfigError
    naming ``param_name``, ``origin`` (the file) and the line, before any computing.
    """
    where_ = f"{origin} " if origin else ""

    def refuse(k, why):
        raise ConfigError(f"parameter '{param_name}': {where_}line {k}: {why}")

    sep, names, idx, n_cells, vals, lines = None, None, None, 0, [], []
    for k, line in enumerate(text.lstrip("\ufeff").splitlines(), start=1):
        s = line.strip()
        if not s or s.startswith("#"):
            continue
        if names is None:
            sep = "," if "," in s else ";" if ";" in s else None
            cells = _split(s, sep)
            if not all(_number(c) is not None for c in cells):
                cells = _split(_UNIT.sub("", s), sep)
            n_cells = len(cells)
            if all(_number(c) is not None for c in cells):          # no header: the columns by position
                if n_cells < len(columns):
                    refuse(k, f"{s!r} has {n_cells} value(s) and no header; a table without a header "
                              f"holds the columns {','.join(columns)} in that order")
                names = list(columns + optional)[:n_cells]
                idx = list(range(len(names)))
            else:
                header = [c.lower() for c in cells]
                missing = [c for c in columns if c not in header]
                if missing:
                    refuse(k, f"header {s!r} lacks column(s) {', '.join(missing)} (needs {','.join(columns)}"
                              + (f"; optional {','.join(optional)}" if optional else "") + ")")
                names = list(columns) + [c for c in optional if c in header]
                idx = [header.index(c) for c in names]
                continue
        cells = _split(s, sep)
        if len(cells) != n_cells:
            refuse(k, f"{s!r} has {len(cells)} value(s), the first row {n_cells} ({','.join(names)})")
        row = []
        for i, name in zip(idx, names):
            v = _number(cells[i])
            if v is None:
                hint = " (a decimal comma? write 0.5, not 0,5)" if sep != "," and "," in cells[i] else ""
                refuse(k, f"column '{name}': {cells[i]!r} is not a number{hint}")
            if not math.isfinite(v):
                refuse(k, f"column '{name}': {s!r} has NaN or infinity")
            row.append(v)
        vals.append(row)
        lines.append(k)
    if len(vals) < 2:
        raise ConfigError(f"parameter '{param_name}': {origin or 'the table'} has {len(vals)} data row(s); "
                          "needs at least 2")
    return np.array(vals), lines, names
