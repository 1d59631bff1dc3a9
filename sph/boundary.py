"""Geometry builders for dummy wall particles (Adami, Hu & Adams 2012).

Walls are layers of particles on the same lattice as the fluid, thick enough to fill
the kernel support of a fluid particle touching the wall: ``n_layers = ceil(2h/dx)``.
The wall surface (where the no-slip and no-penetration conditions hold) lies half a
spacing outside the outermost fluid layer, i.e. on the boundary of the fluid box.
"""
from __future__ import annotations

import math

import numpy as np

from .particles import lattice


def wall_layers(h: float, dx: float, support: float = 2.0) -> int:
    """Number of wall layers that fill the kernel support."""
    return int(math.ceil(support * h / dx - 1e-9))


def box_walls(lo, hi, dx: float, n_layers: int, open_faces=("top",)) -> np.ndarray:
    """Wall particles around the box [lo, hi] (the fluid container), ``n_layers`` thick.

    ``open_faces`` names faces without a wall: "left"/"right" (x), "bottom"/"top" (y in 2D,
    z in 3D), "front"/"back" (y in 3D).  Points lie on the lattice lo + (k + 1/2) dx
    extended outward, so the walls continue the fluid lattice.
    """
    lo = np.asarray(lo, dtype=float)
    hi = np.asarray(hi, dtype=float)
    dim = lo.shape[0]
    names = {2: (("left", "right"), ("bottom", "top")),
             3: (("left", "right"), ("front", "back"), ("bottom", "top"))}[dim]
    t = n_layers * dx
    ext_lo = lo.copy()
    ext_hi = hi.copy()
    for k, (a, b) in enumerate(names):
        if a not in open_faces:
            ext_lo[k] -= t
        if b not in open_faces:
            ext_hi[k] += t
    pts = lattice(ext_lo, ext_hi, dx)
    inside = np.all((pts > lo) & (pts < hi), axis=1)
    return pts[~inside]


def polyline_distance(points: np.ndarray, poly: np.ndarray) -> np.ndarray:
    """Unsigned distance from each 2D point to a polyline (vertices (M, 2))."""
    d = np.full(points.shape[0], np.inf)
    for a, b in zip(poly[:-1], poly[1:]):
        ab = b - a
        t = np.clip(((points - a) @ ab) / (ab @ ab), 0.0, 1.0)
        proj = a + t[:, None] * ab
        d = np.minimum(d, np.linalg.norm(points - proj, axis=1))
    return d


def ground_profile(poly: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Height of a ground polyline y(x) (vertices sorted by x) at the given x."""
    return np.interp(x, poly[:, 0], poly[:, 1])


def polyline_walls(poly, lo, hi, dx: float, n_layers: int) -> np.ndarray:
    """Wall particles filling the band of thickness ``n_layers*dx`` below a ground polyline.

    ``poly`` is (M, 2) with x increasing (a seabed, a beach, a barrier crest).  Lattice
    points of the box [lo, hi] are kept when they lie below the ground y(x) and within
    the band's thickness of the polyline, so slopes and corners are filled without gaps.
    """
    poly = np.asarray(poly, dtype=float)
    if poly.ndim != 2 or poly.shape[1] != 2 or np.any(np.diff(poly[:, 0]) < 0):
        raise ValueError("polyline must be (M, 2) with non-decreasing x")
    pts = lattice(lo, hi, dx)
    below = pts[:, 1] < ground_profile(poly, pts[:, 0])
    near = polyline_distance(pts, poly) <= n_layers * dx
    return pts[below & near]


def above_ground(points: np.ndarray, poly, clearance: float) -> np.ndarray:
    """Mask of points at least ``clearance`` from the ground polyline and above it."""
    poly = np.asarray(poly, dtype=float)
    above = points[:, 1] > ground_profile(poly, points[:, 0])
    return above & (polyline_distance(points, poly) >= clearance)
