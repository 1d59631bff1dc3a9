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
