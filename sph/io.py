"""Outputs: metrics.json, CSV series, and VTK frames (.vtp per output + a .pvd series) for ParaView."""
from __future__ import annotations

import json
import math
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


def write_json(path: Path, obj: dict) -> None:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(_jsonable(obj), indent=2, sort_keys=False) + "\n")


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
        cloud.save(self.dir / fname, binary=True)
        self.frames.append((t, fname))
        self._write_pvd()
        return self.dir / fname

    def _write_pvd(self):
        rows = "\n".join(
            f'    <DataSet timestep="{t:.9g}" group="" part="0" file={quoteattr(f)}/>' for t, f in self.frames)
        xml = ('<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1" byte_order="LittleEndian">\n'
               f"  <Collection>\n{rows}\n  </Collection>\n</VTKFile>\n")
        (self.dir / f"{self.name}.pvd").write_text(xml)
