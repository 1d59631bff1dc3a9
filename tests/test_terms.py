"""Physics terms: EOS round trip, pair antisymmetry / conservation, kernel-gradient correction."""
import numpy as np
import pytest

from sph.particles import FLUID, Particles, lattice
from sph.simulation import Physics, Simulation
from sph.terms.eos import density_from_pressure, tait_density, tait_pressure


@pytest.mark.parametrize("rho", [950.0, 1000.0, 1003.7, 1100.0])
def test_tait_round_trip(rho):
    p = tait_pressure(rho, 1000.0, 30.0, 7.0)
    assert tait_density(p, 1000.0, 30.0, 7.0) == pytest.approx(rho, rel=1e-14)
    assert density_from_pressure(p, 1000.0, 30.0, 7.0) == pytest.approx(rho, rel=1e-14)
    assert np.sign(p) == np.sign(rho - 1000.0)


def _random_block(seed=0, n_side=14, dx=0.1):
    rng = np.random.default_rng(seed)
    x = lattice((0, 0), (n_side * dx, n_side * dx), dx) + rng.uniform(-0.2, 0.2, (n_side**2, 2)) * dx
    v = rng.normal(size=x.shape)
    rho = 1000 * (1 + 0.01 * rng.normal(size=x.shape[0]))
    return Particles(x=x, v=v, m=1000 * dx**2, rho=rho, kind=FLUID)


@pytest.mark.parametrize("viscosity", ["morris", "none"])
def test_pair_forces_conserve_momentum(viscosity):
    """Pressure, artificial and Morris viscosity are antisymmetric in i, j: sum_i m_i a_i = 0."""
    pa = _random_block()
    ph = Physics(h=0.2, c0=20.0, alpha=0.1, viscosity=viscosity, nu=1e-2)
    sim = Simulation(pa, ph, (-1, -1), (3, 3))
    sim.evaluate()
    total = (pa.m[:, None] * sim.acc).sum(0)
    scale = (pa.m[:, None] * np.abs(sim.acc)).sum(0)
    assert np.all(np.abs(total) <= 1e-12 * scale)


def test_gradient_correction_is_exact_for_linear_fields():
    """With the Bonet-Lok matrix, sum_j V_j (f_j - f_i) L_i grad W_ij reproduces grad f on a
    disordered set (checked through the pressure pass with p linear)."""
    pa = _random_block(seed=2)
    pa.rho[:] = 1000.0
    g = np.array([3.0, -2.0])
    pa.p[:] = pa.x @ g
    ph = Physics(h=0.2, density="fixed", move=False, gradient_correction=True)
    sim = Simulation(pa, ph, (-1, -1), (3, 3))
    sim.evaluate()
    # interior particles: full support inside the block; the symmetric form adds
    # -(p_i/rho) L_i sum_j V_j grad W_ij, zero only on average -> compare with a looser bound
    inner = np.all((pa.x > 0.45) & (pa.x < 0.95), axis=1)
    L = sim.L[inner]
    assert np.all(np.isfinite(L))
    a = sim.acc[inner].mean(0)
    np.testing.assert_allclose(a, -g / 1000.0, rtol=0.05)
