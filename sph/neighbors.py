"""Neighbour search: cell-linked list (counting sort by cell) and a CSR neighbour list.

Cells are at least the kernel support wide, so the neighbours of a particle lie in
its own cell and the 3^d around it: O(N) work for a bounded number density.
Particles are bucketed by a stable counting sort (DualSPHysics-style "sorted by
cell, scanned by cell range").  On the CPU the CSR list is built in one distance pass:
each row is filled at an offset bounded by the particles in its cell's stencil (exact,
so no capacity is guessed; JAX-MD would have to), chunk by chunk, then packed.  On CUDA
it is two passes, count then fill.  Each i writes only its own row under prange, so the
list is race-free and identical from run to run, on both.

Periodic axes use the minimum image; an axis is periodic when ``box_len[k] > 0``.

Pairs of two walls are not listed when the particles' kinds are given (``kind != 0`` is a wall,
sph.particles): no pass reads a wall's wall neighbours (the wall pass extrapolates from fluid
neighbours only, every other neighbour pass runs over fluid rows), and in the 3D dam break they
were 60 % of the list.  Each row keeps its other neighbours in the same order, so every sum
is the same, bit for bit.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit, prange


CHUNK = 1 << 22  # rows' bounds per chunk of a CPU list build (a 16 MB scratch buffer)


class ParticleOutsideGrid(ValueError):
    """A particle lies outside the neighbour grid (it left the domain)."""


@njit(cache=True, inline="always")
def minimum_image(d, box_len_k):
    """Wrap one component of x_i - x_j onto (-L/2, L/2] on a periodic axis (L > 0)."""
    if box_len_k > 0.0:
        d -= box_len_k * math.floor(d / box_len_k + 0.5)
    return d


@njit(cache=True)
def first_outside(x, lo, hi):
    """Index of the first particle outside [lo, hi) (or not finite), -1 if none."""
    n, dim = x.shape
    for i in range(n):
        for k in range(dim):
            xi = x[i, k]
            if not (xi >= lo[k] and xi < hi[k]):
                return i
    return -1


@njit(cache=True)
def _cell_index(x, lo, cell_size, ncell, cell_of):
    n, dim = x.shape
    for i in range(n):
        c = 0
        stride = 1
        for k in range(dim):
            ck = int((x[i, k] - lo[k]) / cell_size[k])
            if ck >= ncell[k]:  # x == hi up to rounding
                ck = ncell[k] - 1
            c += ck * stride
            stride *= ncell[k]
        cell_of[i] = c


@njit(cache=True)
def _counting_sort(cell_of, n_cells, order, cell_start):
    counts = np.zeros(n_cells + 1, dtype=np.int64)
    for i in range(cell_of.shape[0]):
        counts[cell_of[i] + 1] += 1
    for c in range(n_cells):
        counts[c + 1] += counts[c]
    cell_start[:] = counts
    fill = counts[:-1].copy()
    for i in range(cell_of.shape[0]):  # stable: particles keep their relative order
        c = cell_of[i]
        order[fill[c]] = i
        fill[c] += 1


@njit(cache=True, parallel=True)
def _gather_rows(x, order):
    out = np.empty_like(x)
    for s in prange(x.shape[0]):
        for k in range(x.shape[1]):
            out[s, k] = x[order[s], k]
    return out


@njit(cache=True, inline="always")
def _stencil_coord(c, off, n, periodic):
    """Cell coordinate c + off on an axis of n cells; -1 when it falls off a closed axis."""
    k = c + off
    if k < 0 or k >= n:
        if periodic:
            k = k + n if k < 0 else k - n
        else:
            k = -1
    return k


@njit(cache=True, inline="always")
def _scan_run(i, xi0, xi1, xi2, wall_i, s_lo, s_hi, xs, kind, box_len, r2cut, order, fill, pos, nbr, cnt):
    """Test the candidates xs[s_lo:s_hi] (cell order) against particle i at (xi0, xi1, xi2); each
    j within reach is counted and, when ``fill``, written at nbr[pos + cnt].  Returns the count."""
    dim = xs.shape[1]
    for s in range(s_lo, s_hi):
        j = order[s]
        if j == i or (wall_i and kind[j] != 0):
            continue
        d = minimum_image(xi0 - xs[s, 0], box_len[0])
        r2 = d * d
        d = minimum_image(xi1 - xs[s, 1], box_len[1])
        r2 += d * d
        if dim == 3:
            d = minimum_image(xi2 - xs[s, 2], box_len[2])
            r2 += d * d
        if r2 < r2cut:
            if fill:
                nbr[pos + cnt] = j
            cnt += 1
    return cnt


@njit(cache=True, inline="always")
def csr_row_into(i, x, xs, kind, ncell, box_len, r2cut, order, cell_start, cell_of, fill, pos, nbr):
    """The neighbours of particle i: every j != i within sqrt(r2cut) in the 3^d cells around i's
    cell, except j with kind[j] != 0 when kind[i] != 0 (wall-wall pairs; all zero kinds list every
    pair), counted and, when ``fill``, written from nbr[pos] on.  Returns the count.  ``xs = x[order]``
    holds the positions in cell order, so the candidates of a cell are read from contiguous memory;
    on a closed axis 0 the (up to) three cells of a stencil row are one run of that memory.  Scalars
    only (no per-particle allocation): the same row runs on the CPU and as a CUDA kernel."""
    dim = x.shape[1]
    n0 = ncell[0]
    n1 = ncell[1]
    n2 = ncell[2] if dim == 3 else 1
    c = cell_of[i]
    c0 = c % n0
    c1 = (c // n0) % n1
    c2 = c // (n0 * n1) if dim == 3 else 0
    xi0, xi1 = x[i, 0], x[i, 1]
    xi2 = x[i, 2] if dim == 3 else 0.0
    wall_i = kind[i] != 0
    wrap0 = box_len[0] > 0.0
    lo0 = max(c0 - 1, 0)
    hi0 = min(c0 + 1, n0 - 1)
    cnt = 0
    for o2 in range(3 if dim == 3 else 1):
        k2 = _stencil_coord(c2, o2 - 1, n2, box_len[2] > 0.0) if dim == 3 else 0
        if k2 < 0:
            continue
        for o1 in range(3):
            k1 = _stencil_coord(c1, o1 - 1, n1, box_len[1] > 0.0)
            if k1 < 0:
                continue
            row = n0 * (k1 + n1 * k2)
            if not wrap0:  # cells lo0..hi0 of this row are contiguous in cell order
                cnt = _scan_run(i, xi0, xi1, xi2, wall_i, cell_start[row + lo0], cell_start[row + hi0 + 1], xs,
                                kind, box_len, r2cut, order, fill, pos, nbr, cnt)
                continue
            for o0 in range(3):
                k0 = _stencil_coord(c0, o0 - 1, n0, True)
                cnt = _scan_run(i, xi0, xi1, xi2, wall_i, cell_start[row + k0], cell_start[row + k0 + 1], xs,
                                kind, box_len, r2cut, order, fill, pos, nbr, cnt)
    return cnt


@njit(cache=True, inline="always")
def csr_row(i, x, xs, kind, ncell, box_len, r2cut, order, cell_start, cell_of, count_only, start, nbr):
    """Count (count_only: start[i + 1] = count) or fill (from nbr[start[i]] on) the CSR row of
    particle i (:func:`csr_row_into`): the two passes of the CUDA list build."""
    cnt = csr_row_into(i, x, xs, kind, ncell, box_len, r2cut, order, cell_start, cell_of, not count_only,
                       start[i], nbr)
    if count_only:
        start[i + 1] = cnt


def cell_bounds(cell_start, ncell, periodic) -> np.ndarray:
    """Particles in each cell's 3^d stencil (a bound on the row length of any particle in the
    cell): the cell counts summed over a box of 3 cells along each axis in turn, wrapped on a
    periodic axis, zero-padded on a closed one."""
    dim = len(ncell)
    b = np.diff(cell_start).reshape(tuple(int(n) for n in ncell[::-1]))  # axes (2,) 1, 0: c0 fastest
    for k in range(dim):
        ax = dim - 1 - k
        if periodic[k]:
            b = b + np.roll(b, 1, axis=ax) + np.roll(b, -1, axis=ax)
        else:
            s = b.copy()
            lo = [slice(None)] * dim
            hi = [slice(None)] * dim
            lo[ax], hi[ax] = slice(1, None), slice(None, -1)
            s[tuple(lo)] += b[tuple(hi)]
            s[tuple(hi)] += b[tuple(lo)]
            b = s
    return b.ravel()


@njit(cache=True, parallel=True)
def _csr(x, xs, kind, ncell, box_len, r_cut, order, cell_start, cell_of, bound, start, size_hint, chunk):
    """The CSR list in one distance pass: rows are taken in chunks whose bounds (:func:`cell_bounds`)
    sum to at most ``chunk`` entries; a chunk's rows are filled in parallel into a scratch buffer at
    those bounds' offsets, then packed into the list (grown when ``size_hint`` falls short).
    Returns (nbr buffer, number of pairs); start[1:] is filled with the row ends."""
    n, dim = x.shape
    r2cut = r_cut * r_cut
    nbr = np.empty(max(size_hint, 1), dtype=np.int32)
    scratch = np.empty(chunk, dtype=np.int32)
    loc = np.empty(n + 1, dtype=np.int64)
    start[0] = 0
    i0 = 0
    while i0 < n:
        i1 = i0
        loc[i0] = 0
        while i1 < n and (i1 == i0 or loc[i1] + bound[cell_of[i1]] <= chunk):
            loc[i1 + 1] = loc[i1] + bound[cell_of[i1]]
            i1 += 1
        if loc[i1] > scratch.shape[0]:  # one row longer than a chunk
            scratch = np.empty(loc[i1], dtype=np.int32)
        for i in prange(i0, i1):
            start[i + 1] = csr_row_into(i, x, xs, kind, ncell, box_len, r2cut, order, cell_start, cell_of, True,
                                        loc[i], scratch)
        for i in range(i0, i1):
            start[i + 1] += start[i]
        if start[i1] > nbr.shape[0]:
            grown = np.empty(start[i1] + start[i1] // 4, dtype=np.int32)
            for q in range(start[i0]):  # (a slice assignment here trips Numba's parallel size check)
                grown[q] = nbr[q]
            nbr = grown
        for i in prange(i0, i1):
            p = start[i]
            for q in range(loc[i], loc[i] + start[i + 1] - p):
                nbr[p] = scratch[q]
                p += 1
        i0 = i1
    return nbr, start[n]


@dataclass
class NeighborGrid:
    """A fixed uniform cell grid over the domain box [lo, hi).

    ``periodic`` marks axes that wrap; along such an axis the box length must hold
    at least three cells so that the 3^d stencil never counts a cell twice.
    """

    lo: np.ndarray
    hi: np.ndarray
    r_cut: float
    periodic: tuple = ()

    def __post_init__(self):
        self.lo = np.asarray(self.lo, dtype=np.float64)
        self.hi = np.asarray(self.hi, dtype=np.float64)
        dim = self.lo.shape[0]
        per = tuple(bool(p) for p in self.periodic) + (False,) * (dim - len(self.periodic))
        self.periodic = per[:dim]
        if not np.all(self.hi > self.lo):
            raise ValueError("neighbour grid: hi must exceed lo on every axis")
        if not self.r_cut > 0:
            raise ValueError("neighbour grid: r_cut must be positive")
        length = self.hi - self.lo
        ncell = np.maximum(np.floor(length / self.r_cut), 1).astype(np.int64)
        for k in range(dim):
            if self.periodic[k] and ncell[k] < 3:
                raise ValueError(
                    f"periodic axis {k}: length {length[k]:g} must hold 3 kernel supports ({3 * self.r_cut:g})")
        self.ncell = ncell
        self.cell_size = length / ncell  # >= r_cut on every axis
        self.box_len = np.where(np.array(self.periodic), length, 0.0)
        self.n_cells = int(np.prod(ncell))
        self.dim = dim
        self._pairs = 0  # pairs of the last list built (sizes the next one's buffer)

    def check_inside(self, x: np.ndarray) -> None:
        i = first_outside(x, self.lo, self.hi)
        if i >= 0:
            raise ParticleOutsideGrid(
                f"particle {i} at {np.array2string(x[i], precision=4)} is outside the domain "
                f"[{np.array2string(self.lo, precision=4)}, {np.array2string(self.hi, precision=4)})")

    def sort(self, x: np.ndarray):
        """(cell_of, order, cell_start, xs): each particle's cell, the particles sorted by cell
        (stable counting sort), where each cell's run starts, and the positions in that order."""
        self.check_inside(x)
        n = x.shape[0]
        cell_of = np.empty(n, dtype=np.int64)
        _cell_index(x, self.lo, self.cell_size, self.ncell, cell_of)
        order = np.empty(n, dtype=np.int64)
        cell_start = np.empty(self.n_cells + 1, dtype=np.int64)
        _counting_sort(cell_of, self.n_cells, order, cell_start)
        return cell_of, order, cell_start, _gather_rows(x, order)

    def build(self, x: np.ndarray, kind: np.ndarray | None = None):
        """Return (start, nbr, order): CSR neighbours of every particle (self excluded; no
        wall-wall pairs when ``kind`` is given) and the cell-sorted particle order (for
        reordering arrays to improve locality)."""
        cell_of, order, cell_start, xs = self.sort(x)
        start, nbr = self.csr(x, xs, order, cell_start, cell_of, kind)
        return start, nbr, order

    def csr(self, x, xs, order, cell_start, cell_of, kind=None):
        """(start, nbr) from a cell sort (:meth:`sort`); after the particles themselves were
        reordered by cell, ``xs = x`` and ``order = arange(n)``.  ``kind`` (in the order of x;
        None: list every pair): pairs of two particles of non-zero kind (walls) are left out."""
        n = x.shape[0]
        kind = np.zeros(n, dtype=np.int8) if kind is None else kind
        start = np.empty(n + 1, dtype=np.int64)
        # the buffer: the last list's size and a little more (the flow changes it slowly)
        hint = self._pairs + self._pairs // 16 if self._pairs else 32 * n
        bound = cell_bounds(cell_start, self.ncell, self.periodic)
        nbr, n_pairs = _csr(x, xs, kind, self.ncell, self.box_len, self.r_cut, order, cell_start, cell_of, bound,
                            start, hint, CHUNK)
        self._pairs = int(n_pairs)
        return start, nbr[:n_pairs]


@njit(cache=True)
def permute_csr(start, nbr, inv, ids):
    """The CSR list of particles in working order (slot s = original particle ids[s]) in the
    original order: row o is slot inv[o]'s row with every neighbour slot mapped through ids."""
    n = start.shape[0] - 1
    out_start = np.zeros(n + 1, dtype=np.int64)
    for o in range(n):
        s = inv[o]
        out_start[o + 1] = out_start[o] + start[s + 1] - start[s]
    out = np.empty(out_start[n], dtype=np.int32)
    for o in range(n):
        s = inv[o]
        p = out_start[o]
        for q in range(start[s], start[s + 1]):
            out[p] = ids[nbr[q]]
            p += 1
    return out_start, out


def brute_force_pairs(x: np.ndarray, r_cut: float, box_len=None, kind=None):
    """All (i, j) with |x_i - x_j| < r_cut, i != j (and not both of non-zero ``kind`` when
    given), by O(N^2) numpy; for tests."""
    d = x[:, None, :] - x[None, :, :]
    if box_len is not None:
        bl = np.asarray(box_len, dtype=float)
        per = bl > 0
        d[..., per] -= bl[per] * np.floor(d[..., per] / bl[per] + 0.5)
    r2 = (d * d).sum(-1)
    np.fill_diagonal(r2, math.inf)
    if kind is not None:
        wall = np.asarray(kind) != 0
        r2[np.ix_(wall, wall)] = math.inf
    return set(zip(*np.nonzero(r2 < r_cut * r_cut)))
