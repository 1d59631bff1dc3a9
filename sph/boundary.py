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
from .terms.eos import density_from_pressure


def still_water_masses(p, rho0: float, c0: float, cell: float, gamma: float = 7.0) -> np.ndarray:
    """Masses m = rho(p) cell of particles that start in still water at pressure ``p`` [Pa] (rho from
    the Tait equation), fluid and wall alike: the wall particles then continue the fluid's mass field.

    Why the walls too: the pressure force's (p_i / rho_i^2) sum_j m_j grad W_ij part sees a step in m
    where rho0 cell walls meet compressed water, and pulls the rows within 2h of the wall toward it
    (a 0.2 m hydrostatic column at c0 = 10 sqrt(g d): 0.19 m/s^2 on the bottom row against 0.008 m/s^2
    in the interior, cases/hydrostatic_bowl).  Wall particles above the water take p = 0, m = rho0 cell."""
    return density_from_pressure(np.maximum(np.asarray(p, dtype=float), 0.0), rho0, c0, gamma) * cell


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


def box_normals(points, lo, hi) -> np.ndarray:
    """Unit normals (N, d) of the box [lo, hi]'s surface nearest each wall point outside it
    (sph.terms.wall_pressure): the face's normal beside a face; 0 for a point inside, and beyond an
    edge or a corner, where no one face is nearest (Adami's whole jump there).

    Why 0 beyond an edge: with the diagonal there (until 2026-12-21 session 18) dam-break-3d's surge
    tongue sank a fluid centre 3.2e-5 m (0.0026 dx) into the floor at t = 0.259 s at a/12, against its
    no-penetration bound; with 0 at the edges and corners it stays out (0, as with Adami's walls
    everywhere), the front's errors the same to 5e-5 (0.0583 / 0.0820 against Koshizuka-Oka /
    Martin-Moyce)."""
    points = np.asarray(points, dtype=float)
    off = points - np.clip(points, np.asarray(lo, dtype=float), np.asarray(hi, dtype=float))
    off[np.count_nonzero(off, axis=1) > 1] = 0.0
    return _unit(off)


def polyline_normals(points: np.ndarray, poly) -> np.ndarray:
    """Unit normals (N, 2) of a polyline (vertices (M, 2)) at its point nearest each 2D point
    (sph.terms.wall_pressure): the segment's normal beside a segment, the direction from the vertex
    beyond a convex corner; 0 for a point on the line.  Where two segments are equally near (a
    concave corner's bisector) the earlier one's normal is taken."""
    return _unit(_nearest(np.asarray(points, dtype=float), np.asarray(poly, dtype=float))[1])


def _nearest(points: np.ndarray, poly: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The distance from each point to the polyline, and the offset from the nearest point on it
    (the earliest segment's, of those within 1e-12 m of the nearest).  A repeated vertex (a segment of
    length 0) is skipped: the segments on either side reach it."""
    dist = np.full(points.shape[0], np.inf)
    best = np.full(points.shape[0], np.inf)
    off = np.zeros_like(points)
    for a, b in zip(poly[:-1], poly[1:]):
        ab = b - a
        if ab @ ab <= 0.0:
            continue
        t = np.clip(((points - a) @ ab) / (ab @ ab), 0.0, 1.0)
        r = points - (a + t[:, None] * ab)
        d = np.linalg.norm(r, axis=1)
        dist = np.minimum(dist, d)
        closer = d < best - 1e-12
        best[closer] = d[closer]
        off[closer] = r[closer]
    return dist, off


def _unit(v: np.ndarray) -> np.ndarray:
    n = np.linalg.norm(v, axis=1)
    out = np.zeros_like(v)
    ok = n > 0.0
    out[ok] = v[ok] / n[ok, None]
    return out


def polyline_distance(points: np.ndarray, poly: np.ndarray) -> np.ndarray:
    """Unsigned distance from each 2D point to a polyline (vertices (M, 2))."""
    return _nearest(np.asarray(points, dtype=float), np.asarray(poly, dtype=float))[0]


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


# ---------------------------------------------------------------------------- walls along a polyline (issue 14)
def solid_mask(points: np.ndarray, poly, depth: float = 1e3) -> np.ndarray:
    """Mask of 2D points inside the solid below a ground outline.

    ``poly`` (M, 2) runs left to right with x non-decreasing (a vertical face is two vertices at
    one x, so sea walls and the end wall are allowed); the solid is the polygon closed by going
    ``depth`` below the outline's lowest point at both ends."""
    from matplotlib.path import Path

    poly = np.asarray(poly, dtype=float)
    lo = poly[:, 1].min() - depth
    ring = np.vstack([poly, [poly[-1, 0] + depth, poly[-1, 1]], [poly[-1, 0] + depth, lo],
                      [poly[0, 0] - depth, lo], [poly[0, 0] - depth, poly[0, 1]]])
    return Path(ring).contains_points(points)


def offset_polyline(poly: np.ndarray, d: float) -> np.ndarray:
    """The outline moved by ``d`` into the solid (to the right of the direction of travel).

    Each vertex moves along the mitre n_a + n_b scaled by d / (1 + n_a . n_b) (n: the unit
    normals of its two segments), so straight pieces move by exactly d and corners stay sharp."""
    seg = np.diff(poly, axis=0)
    t = seg / np.linalg.norm(seg, axis=1)[:, None]
    n = np.stack([t[:, 1], -t[:, 0]], axis=1)
    na = np.vstack([n[:1], n])    # normal before each vertex (the first segment's at the start)
    nb = np.vstack([n, n[-1:]])   # normal after each vertex
    m = na + nb
    return poly + d * m / (1.0 + np.sum(na * nb, axis=1))[:, None]


def resample(poly: np.ndarray, ds: float) -> np.ndarray:
    """Points at arc lengths (k + 1/2) ds along a polyline (vertices (M, 2))."""
    seg = np.linalg.norm(np.diff(poly, axis=0), axis=1)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    n = int(math.floor(s[-1] / ds + 1e-9))
    sk = (np.arange(n) + 0.5) * ds
    return np.stack([np.interp(sk, s, poly[:, 0]), np.interp(sk, s, poly[:, 1])], axis=1)


def polyline_layers(poly, dx: float, n_layers: int) -> np.ndarray:
    """Wall particles in ``n_layers`` rows parallel to a ground outline (not a lattice staircase).

    Row k lies (k + 1/2) dx inside the solid (:func:`offset_polyline`), its particles dx apart along
    it, so a slope is as smooth to the fluid as a flat floor: the wall surface is the outline itself
    at every angle.  Points that a thin solid (a sea wall narrower than 2 n_layers dx) folds out of
    the solid, or that come closer than dx/2 to a point already placed (convex corners), are dropped.
    """
    from scipy.spatial import cKDTree

    poly = np.asarray(poly, dtype=float)
    keep = np.concatenate([[True], np.linalg.norm(np.diff(poly, axis=0), axis=1) > 1e-12])
    poly = poly[keep]
    rows = [resample(offset_polyline(poly, (k + 0.5) * dx), dx) for k in range(n_layers)]
    pts = np.vstack(rows)
    inside = solid_mask(pts, poly) & (polyline_distance(pts, poly) <= n_layers * dx + 1e-9)
    pts = pts[inside]
    dropped = np.zeros(pts.shape[0], dtype=bool)
    for i, j in sorted(cKDTree(pts).query_pairs(0.5 * dx)):  # greedy thinning: the earlier point stays
        if not dropped[i]:
            dropped[j] = True
    taken = ~dropped
    return pts[taken]
