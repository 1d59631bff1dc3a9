"""Neighbour search equals brute force (random and lattice sets, 2D/3D, walls, periodic)."""
import numpy as np
import pytest

from sph.neighbors import NeighborGrid, ParticleOutsideGrid, brute_force_pairs
from sph.particles import lattice


def csr_pairs(start, nbr):
    return {(i, int(j)) for i in range(start.shape[0] - 1) for j in nbr[start[i]:start[i + 1]]}


@pytest.mark.parametrize("dim", [2, 3])
@pytest.mark.parametrize("layout", ["random", "lattice", "clustered"])
def test_equals_brute_force(dim, layout):
    rng = np.random.default_rng(7 + dim)
    lo, hi = np.zeros(dim), np.ones(dim)
    if layout == "random":
        x = rng.uniform(0, 1, (600 if dim == 2 else 900, dim))
    elif layout == "lattice":
        x = lattice(lo, hi, 0.1 if dim == 2 else 0.125)
    else:  # dense clump near one wall plus sparse points touching the box faces
        x = np.vstack([rng.uniform(0, 0.15, (300, dim)), rng.uniform(0, 1, (200, dim))])
        x[:5] = 0.0
        x[5:10] = np.nextafter(1.0, 0)
    r_cut = 0.13
    grid = NeighborGrid(lo, hi, r_cut)
    start, nbr, order = grid.build(x)
    assert csr_pairs(start, nbr) == brute_force_pairs(x, r_cut)
    assert sorted(order.tolist()) == list(range(x.shape[0]))


@pytest.mark.parametrize("dim", [2, 3])
def test_wall_wall_pairs_are_not_listed(dim):
    """With kinds given, a wall row lists only its fluid neighbours, in the order of the full
    list (so every sum over them is the same), and a fluid row is the full list's row."""
    rng = np.random.default_rng(11 + dim)
    x = rng.uniform(0, 1, (700, dim))
    kind = (rng.uniform(size=x.shape[0]) < 0.5).astype(np.int8)
    grid = NeighborGrid(np.zeros(dim), np.ones(dim), 0.15)
    start, nbr, _ = grid.build(x, kind)
    assert csr_pairs(start, nbr) == brute_force_pairs(x, 0.15, kind=kind)
    full_start, full_nbr, _ = grid.build(x)
    for i in range(x.shape[0]):
        row, full = nbr[start[i]:start[i + 1]], full_nbr[full_start[i]:full_start[i + 1]]
        expected = full[kind[full] == 0] if kind[i] else full
        assert np.array_equal(row, expected), i


@pytest.mark.parametrize("dim, periodic", [(2, ()), (2, (True, False)), (3, (False, True, False)), (3, ())])
def test_cell_bounds_count_each_cells_stencil(dim, periodic):
    """The bound a one-pass build writes each row within: the particles of the 3^d cells around
    a cell (wrapped on a periodic axis), counted here cell by cell from the particles' cells."""
    from sph.neighbors import cell_bounds

    rng = np.random.default_rng(dim + len(periodic))
    x = rng.uniform(0, 1, (300, dim))
    grid = NeighborGrid(np.zeros(dim), np.ones(dim), 0.24, periodic)
    cell_of, _, cell_start, _ = grid.sort(x)
    n = grid.ncell
    coords = np.stack(np.unravel_index(cell_of, tuple(n[::-1]))[::-1], axis=1)  # (c0, c1, c2) of each particle
    got = cell_bounds(cell_start, n, grid.periodic)
    for c in range(grid.n_cells):
        cc = np.array(np.unravel_index(c, tuple(n[::-1]))[::-1])
        d = np.abs(coords - cc)
        for k in range(dim):
            if grid.periodic[k]:
                d[:, k] = np.minimum(d[:, k], n[k] - d[:, k])
        assert got[c] == int(np.all(d <= 1, axis=1).sum()), c


@pytest.mark.parametrize("chunk", [1, 97])
def test_chunked_build_with_a_short_buffer_equals_brute_force(monkeypatch, chunk):
    """The one-pass CPU build in chunks smaller than a row's bound (one row a chunk) or than a few
    rows', into a buffer that must grow: still every pair, each row in order; periodic x."""
    import sph.neighbors as nb

    monkeypatch.setattr(nb, "CHUNK", chunk)
    rng = np.random.default_rng(5)
    x = rng.uniform(0, 1, (400, 2))
    grid = NeighborGrid(np.zeros(2), np.ones(2), 0.2, (True, False))
    grid._pairs = 10  # the next buffer far too short
    start, nbr, _ = grid.build(x)
    assert csr_pairs(start, nbr) == brute_force_pairs(x, 0.2, np.array([1.0, 0.0]))
    assert all(np.all(np.diff(nbr[start[i]:start[i + 1]]) != 0) for i in range(x.shape[0]))


@pytest.mark.parametrize("dim", [2, 3])
def test_periodic_equals_brute_force(dim):
    rng = np.random.default_rng(3)
    x = rng.uniform(0, 1, (500, dim))
    per = (True,) + (False,) * (dim - 1)
    grid = NeighborGrid(np.zeros(dim), np.ones(dim), 0.2, per)
    start, nbr, _ = grid.build(x)
    box = np.array([1.0] + [0.0] * (dim - 1))
    assert csr_pairs(start, nbr) == brute_force_pairs(x, 0.2, box)


def test_outside_grid_is_rejected():
    grid = NeighborGrid((0, 0), (1, 1), 0.1)
    x = np.array([[0.5, 0.5], [1.2, 0.5]])
    with pytest.raises(ParticleOutsideGrid, match="particle 1 .* outside the domain"):
        grid.build(x)
    with pytest.raises(ParticleOutsideGrid):
        grid.build(np.array([[np.nan, 0.5]]))


def test_periodic_axis_too_short():
    with pytest.raises(ValueError, match="must hold 3 kernel supports"):
        NeighborGrid((0, 0), (0.25, 1), 0.1, (True, False))


def test_reorder_by_cell_keeps_the_original_order_outside():
    """Issue 12 item 3: particles sorted by cell at every rebuild (CPU backend), the host view in
    the original order: same state as without reordering up to round-off (summation order),
    working order sorted by cell, the host neighbour list the pairs of the host positions."""
    from cases import _dam_break, get_case
    from sph.simulation import Simulation

    cfg = get_case("dam-break-2d").Config(n_across=6).resolved()
    sims = []
    for reorder in (True, False):
        s0 = _dam_break.make_simulation(cfg, 2)
        sim = Simulation(s0.pa, s0.ph, s0.grid.lo, s0.grid.hi, cfl=s0.cfl, reorder=reorder)
        sim.run(0.12, progress=False)
        sims.append(sim)
    a, b = sims
    assert a.n_builds >= 3 and a.reorder and not b.reorder
    ids = a.engine.ids
    assert sorted(ids.tolist()) == list(range(a.pa.n)) and not np.array_equal(ids, np.arange(a.pa.n))
    for k in ("x", "v", "rho", "kind", "m"):
        np.testing.assert_allclose(getattr(a.pa, k), getattr(b.pa, k), rtol=1e-9, atol=1e-12, err_msg=k)
    # the working order is the cell order of the positions at the last build
    cell_of, order, _, _ = a.grid.sort(a._x_built)
    assert np.all(np.diff(cell_of) >= 0) and np.array_equal(order, np.arange(a.pa.n))
    x_host = np.empty_like(a._x_built)
    x_host[ids] = a._x_built
    assert csr_pairs(*a.neighbours) == brute_force_pairs(x_host, a.grid.r_cut, kind=a.pa.kind)
