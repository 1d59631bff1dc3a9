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

Accuracy, and how the reference adapts
--------------------------------------
The jump makes the exact solution singular at t = 0 (u_t ~ t^(-1/2) near the
walls).  After the Rannacher start the remaining error is the time-stepping
error of that start-up layer, which falls like (dt/t)^2: measured, the maximum
deviation from the series is about 0.09 u0 (dt/t)^2 and does not change when
the mesh is refined (100 to 400 elements).  So the steps are tied to the first
output time: within each output interval the step is at most
``FIRST_STEP_FRACTION`` of the first output time or ``STEP_GROWTH`` of the
interval's start time, whichever is larger, and never above ``DT_FRACTION``
gap^2/nu; there is no earliest output time the solver cannot serve (the old
fixed dt needed t >= 5e-3 gap^2/nu).  :func:`couette_reference`, which the
cases call, solves on a ladder of levels with twice the elements and half of
every step (:func:`reference.refine.refine_until`) until two agree to
``REF_TOL_FRACTION`` u0, and returns the finer one with that difference as its
error estimate.  Run time is about 0.4 s per diffusion time gap^2/nu simulated
at level 0.
"""

from __future__ import annotations

import numpy as np
from scipy.sparse.linalg import splu
from skfem import Basis, BilinearForm, ElementLineP2, MeshLine, asm, condense

from reference.refine import Refined, points_and_times, refine_until

#: Step at most this fraction of the first output time: the start-up error there,
#: ~0.09 u0 (dt/t)^2, is then ~3.6e-5 u0 (before refinement).
FIRST_STEP_FRACTION = 0.02

#: Later intervals: step at most this fraction of the interval's start time.
STEP_GROWTH = 0.02

#: Tolerance of :func:`couette_reference` (difference of two levels), fraction of u0.
REF_TOL_FRACTION = 1e-5

#: Default time step, as a fraction of gap^2/nu (CN error ~ (lambda dt)^2 for
#: the slowest modes, and the start-up layer needs steps tied to the first output time, FIRST_STEP_FRACTION).
DT_FRACTION = 1e-4

#: Number of backward-Euler half steps of the Rannacher start.
N_RANNACHER_HALF_STEPS = 4


@BilinearForm
def _mass(u, v, _):
    return u * v


@BilinearForm
def _laplace(u, v, _):
    return u.grad[0] * v.grad[0]


def solve_couette(y, times, u0, gap, nu, moving, n_elements=200, dt=None, first_dt=None,
                  step_growth=STEP_GROWTH):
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
        Largest time step [s]; default ``DT_FRACTION * gap**2 / nu``.
    first_dt : float, optional
        Step in the first output interval [s]; default ``FIRST_STEP_FRACTION``
        times the first positive output time.  Each output interval [t_a, t_b]
        is split into equal steps no larger than min(dt, max(first_dt,
        step_growth t_a)), so every output time is hit exactly.
    step_growth : float
        Step over the interval's start time once steps grow.

    Returns
    -------
    ndarray, shape (n_t, n_y)
        Velocity [m/s] at each output time and point.
    """
    y, times = points_and_times(y, times, gap, "y", "gap")
    if dt is None:
        dt = DT_FRACTION * gap**2 / nu
    positive = times[times > 0]
    if first_dt is None:
        first_dt = FIRST_STEP_FRACTION * float(positive[0]) if positive.size else dt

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
        while t_now < t_out:
            # Graded steps: the start-up error falls like (h/t)^2, so h may grow with t.  The
            # rule is rounded down to first_dt times a power of two, so only a few distinct
            # steps (each factorised once) occur; the rest of an interval is split evenly.
            h_rule = min(dt, max(first_dt, step_growth * t_now))
            h_rule = min(dt, first_dt * 2.0 ** np.floor(np.log2(h_rule / first_dt) + 1e-12))
            remaining = t_out - t_now
            n_left = int(np.ceil(remaining / h_rule - 1e-9))
            h = remaining / max(n_left, 1) if n_left <= 2 else h_rule
            if half_steps_left > 0:
                # Rannacher start: two implicit-Euler half steps per CN step.
                u = step(step(u, 0.5 * h, 1.0), 0.5 * h, 1.0)
                half_steps_left -= 2
            else:
                u = step(u, h, 0.5)
            t_now = t_out if n_left <= 1 else t_now + h
        out[i] = probe @ u
    return out


def couette_reference(y, times, u0, gap, nu, moving, n_elements=200, tol=None) -> Refined:
    """:func:`solve_couette` refined until accurate at ``times``: level l has ``n_elements *
    2**l`` elements and every step bound (dt, first_dt, step_growth) divided by 2**l; levels are
    added until two agree to ``tol`` [m/s] (default ``REF_TOL_FRACTION * u0``).  Returns
    :class:`reference.refine.Refined` (values (n_t, n_y) [m/s], ``error_estimate`` [m/s])."""
    times = np.atleast_1d(np.asarray(times, dtype=float))
    tol = REF_TOL_FRACTION * abs(u0) if tol is None else tol
    positive = times[times > 0]
    dt0 = DT_FRACTION * gap**2 / nu
    first0 = FIRST_STEP_FRACTION * float(positive[0]) if positive.size else dt0

    def level(n):
        f = 2.0 ** -n
        return solve_couette(y, times, u0, gap, nu, moving, n_elements=n_elements * 2**n, dt=dt0 * f,
                             first_dt=first0 * f, step_growth=STEP_GROWTH * f)

    return refine_until(level, tol)
