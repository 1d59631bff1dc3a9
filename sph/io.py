"""Outputs: metrics.json, CSV series, and VTK frames (.vtp per output + a .pvd series) for ParaView."""
from __future__ import annotations

import json
import math
import os
import tempfile
from pathlib import Path
from xml.sax.saxutils import quoteattr

import numpy as np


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
