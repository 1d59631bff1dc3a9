"""Finite-element reference for transient Couette flow (scikit-fem).

Stands in for the COMSOL solution of the paper's Couette cases.  It solves the
same problems as :func:`reference.analytic.couette_fixed` and
:func:`reference.analytic.couette_moving` on a grid, so that the grid solver is
itself verified against the series before it is used to judge SPH.

PDE and boundary conditions (unidirectional flow, Batchelor 1967 sec. 4.3)::

    u_t = nu u_yy,  0 <= y <= gap,  u(y, 0) = u0 for 0 < y < gap,
    u(0, t) = 0,  u(gap, t) = 0 (``moving=False``) or u0 (``moving=True``).

Discrete scheme
---------------
* Space: continuous Galerkin on a uniform :class:`skfem.MeshLine` with quadratic
  Lagrange elements (P2); mass M = (u, v) and stiffness K = (u', v') assembled
  with ``BilinearForm``; Dirichlet rows removed with ``skfem.condense``.
* Time: Crank-Nicolson, (M + dt/2 nu K) u^{n+1} = (M - dt/2 nu K) u^n, with
  the Rannacher start (Luskin & Rannacher 1982, SIAM J. Numer. Anal. 19:93;
  Rannacher 1984, Numer. Math. 43:309): the first two CN steps are replaced by
  four backward-Euler steps of half the size.  CN alone does not damp the
  high-wavenumber error of the initial jump at the walls (its amplification
  factor tends to -1), which would leave an oscillation of order u0 near the
  walls; the implicit-Euler steps damp it, and second order in time is kept.
  Each distinct step size is factorised once with ``scipy.sparse.linalg.splu``.
* Initial condition: nodal interpolation of u0 at the interior nodes, the wall
  nodes carry the boundary values, so the jump is smeared over one element.

Accuracy limit
--------------
The jump makes the exact solution singular at t = 0 (u_t ~ t^(-1/2) near the
walls).  After the Rannacher start the remaining error is the time-stepping
error of that start-up layer, which falls like (dt/t)^2: measured, the maximum
deviation from the series is about 0.09 u0 (dt/t)^2 and does not change when
the mesh is refined (100 to 400 elements).  With the defaults (200 P2 elements,
dt = 1e-4 gap^2/nu) that is below 1e-4 u0 for t >= ``T_MIN_FRACTION`` gap^2/nu
(3.8e-5 u0 at 5e-3 gap^2/nu, 9e-6 u0 at 1e-2, < 1e-6 u0 after 5e-2); earlier
output times need a smaller dt.  Run time is about 0.4 s per diffusion time
gap^2/nu simulated.
"""

from __future__ import annotations

import numpy as np
from scipy.sparse.linalg import splu
from skfem import Basis, BilinearForm, ElementLineP2, MeshLine, asm, condense

#: Smallest output time, as a fraction of the diffusion time gap^2/nu, from
#: which the default discretisation is within 1e-4 u0 of the series
#: (error ~ 0.09 u0 (dt/t)^2 gives 3.8e-5 u0 here; see the module docstring).
T_MIN_FRACTION = 5e-3

#: Default time step, as a fraction of gap^2/nu (CN error ~ (lambda dt)^2 for
#: the slowest modes, and the start-up layer needs steps well below T_MIN_FRACTION).
DT_FRACTION = 1e-4

#: Number of backward-Euler half steps of the Rannacher start.
N_RANNACHER_HALF_STEPS = 4


@BilinearForm
def _mass(u, v, _):
    return u * v


@BilinearForm
def _laplace(u, v, _):
    return u.grad[0] * v.grad[0]


def solve_couette(y, times, u0, gap, nu, moving, n_elements=200, dt=None):
    """Velocity u(y, t) of transient Couette flow by P2 finite elements.

    Parameters
    ----------
    y : array_like, shape (n_y,)
        Output points, distance from the fixed wall [m], within [0, gap].
    times : array_like, shape (n_t,)
        Output times [s], non-decreasing, >= 0.  t = 0 returns the FE
        interpolant of the initial condition.
    u0 : float
        Initial fluid velocity [m/s] (and the wall speed at y = gap if moving).
    gap : float
        Plate separation [m].
    nu : float
        Kinematic viscosity [m^2/s].
    moving : bool
        False: both walls fixed; True: the wall at y = gap moves at u0.
    n_elements : int
        Number of P2 elements (2 n_elements + 1 nodes).
    dt : float, optional
        Target time step [s]; default ``DT_FRACTION * gap**2 / nu``.  Each output
        interval is split into equal steps no larger than dt, so every output
        time is hit exactly.

    Returns
    -------
    ndarray, shape (n_t, n_y)
        Velocity [m/s] at each output time and point.
    """
    y = np.atleast_1d(np.asarray(y, dtype=float))
    times = np.atleast_1d(np.asarray(times, dtype=float))
    if np.any(times < 0) or np.any(np.diff(times) < 0):
        raise ValueError("times must be non-negative and non-decreasing")
    if np.any(y < 0) or np.any(y > gap):
        raise ValueError("y must lie within [0, gap]")
    if dt is None:
        dt = DT_FRACTION * gap**2 / nu

    mesh = MeshLine(np.linspace(0.0, gap, n_elements + 1))
    basis = Basis(mesh, ElementLineP2())
    mass = asm(_mass, basis)
    stiffness = nu * asm(_laplace, basis)

    wall_dofs = basis.get_dofs().all()  # both end nodes
    u = np.full(basis.N, float(u0))
    u_wall = np.zeros(basis.N)
    top = basis.get_dofs(lambda x: np.isclose(x[0], gap)).all()
    if moving:
        u_wall[top] = u0
    u[wall_dofs] = u_wall[wall_dofs]

    # Rows of y: the FE basis evaluated at the caller's points.
    probe = basis.probes(y[np.newaxis, :]).tocsr()

    factor_cache = {}

    def step(u, h, theta):
        """One theta-step of size h; the walls keep their (constant) values."""
        key = (h, theta)
        if key not in factor_cache:
            lhs = (mass + theta * h * stiffness).tocsr()
            rhs_op = (mass - (1.0 - theta) * h * stiffness).tocsr()
            # condense with x = wall values returns the reduced matrix and the
            # lifting -A_ID u_D, which is constant because the walls are steady.
            lhs_ii, lift, _, interior = condense(lhs, np.zeros(basis.N), x=u_wall, D=wall_dofs)
            factor_cache[key] = (splu(lhs_ii.tocsc()), rhs_op, lift, interior)
        lu, rhs_op, lift, interior = factor_cache[key]
        new = u.copy()
        new[interior] = lu.solve((rhs_op @ u)[interior] + lift)
        return new

    out = np.empty((times.size, y.size))
    t_now = 0.0
    half_steps_left = N_RANNACHER_HALF_STEPS
    for i, t_out in enumerate(times):
        span = t_out - t_now
        if span > 0:
            n_steps = max(1, int(np.ceil(span / dt - 1e-9)))
            h = span / n_steps
            for _ in range(n_steps):
                if half_steps_left > 0:
                    # Rannacher start: two implicit-Euler half steps per CN step.
                    u = step(step(u, 0.5 * h, 1.0), 0.5 * h, 1.0)
                    half_steps_left -= 2
                else:
                    u = step(u, h, 0.5)
            t_now = t_out
        out[i] = probe @ u
    return out
