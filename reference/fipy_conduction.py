"""Finite-volume reference for transient heat conduction (FiPy).

Stands in for the COMSOL solution of the paper's conduction cases (a plate
heated on its left edge, single material or two materials side by side).  The
plate's top and bottom edges are insulated and its right edge is insulated, so
the temperature depends on x only and the 2D plate reduces exactly to this 1D
problem.

PDE and boundary conditions::

    rho cp T_t = d/dx (k dT/dx),  0 <= x <= length,
    T(0, t) = T_left,  k dT/dx (length, t) = 0,  T(x, 0) = T_init,

with (k, rho, cp) = material 1 for x < interface and material 2 for
x >= interface when a second material is given.  Across the interface T and
the heat flux k dT/dx are continuous.  The single-material case is checked
against :func:`reference.analytic.slab_conduction`.

Discrete scheme
---------------
* Space: FiPy cell-centred finite volumes on a :class:`fipy.Grid1D`,
  ``TransientTerm(coeff=rho*cp) == DiffusionTerm(coeff=k_f)``.  The face
  conductivity ``k_f`` is the harmonic mean of the neighbouring cells
  (``CellVariable.harmonicFaceValue``), which is the series resistance of the
  two half cells and so makes the interface flux exact for piecewise-constant k
  (Patankar 1980, *Numerical Heat Transfer and Fluid Flow*, sec. 4.2-3).  The
  mesh is built so that the interface is a cell face: material 1 gets
  round(n_cells * interface/length) cells, material 2 the rest, each uniform.
  ``T.constrain(T_left, mesh.facesLeft)`` holds the left face; the right face
  keeps FiPy's default zero flux.
* Time: Crank-Nicolson, written as an implicit and an explicit half of the
  diffusion term (``DiffusionTerm(k_f/2) + ExplicitDiffusionTerm(k_f/2)``), on
  graded steps h = clip(STEP_GROWTH t, dt, dt_max) (FiPy rebuilds the matrix
  every step, so steps are spent where the solution changes fastest), with
  the Rannacher start (Rannacher 1984, Numer. Math. 43:309): the first two CN
  steps are replaced by four backward-Euler half steps, which damp the
  high-wavenumber part of the initial jump at x = 0 that CN alone would leave
  as an undamped oscillation.  Linear systems are solved with the SciPy LU
  solver chosen explicitly, so no PETSc/pysparse/Trilinos is needed.

Accuracy, and how the reference adapts
--------------------------------------
As for the FE Couette solver, the jump at t = 0 leaves a start-up error that
falls like (h/t)^2, about 0.1 |T_left - T_init| (h/t)^2, so the first step is
tied to the first output time (``FIRST_STEP_FRACTION``) as well as to the
diffusion time: there is no earliest output time the solver cannot serve.
:func:`conduction_reference` is what the cases call: it solves on a ladder of
levels, each with twice the cells and half of every step size
(:func:`reference.refine.refine_until`), until two levels agree to
``REF_TOL_FRACTION`` |T_left - T_init|, and returns the finer field with that
difference as its own error estimate (about three times its true error, the
scheme being second order in space and time).  Measured against the series
(tests/test_reference.py): the copper plate to 0.5 L^2/alpha, and an aluminium
plate 5 cm long sampled every 0.3 s from t = 0.3 s (0.012 L^2/alpha, earlier
than the old fixed discretisation could serve).  Solving to 0.5 L^2/alpha
takes about 1.6 s per level 0 (~7 ms per FiPy step), twice that per level.
For two materials the scheme is second order in space (the interface is a
face); see tests/test_reference.py, and it is checked against the composite
slab series :func:`reference.analytic.composite_slab_conduction`.
"""

from __future__ import annotations

import numpy as np
from fipy import (
    CellVariable,
    DiffusionTerm,
    ExplicitDiffusionTerm,
    FaceVariable,
    Grid1D,
    TransientTerm,
)
from fipy.solvers.scipy import LinearLUSolver

from reference.refine import Refined, points_and_times, refine_until

#: Default first time step as a fraction of length^2/alpha (alpha of the slower
#: material); steps then grow as STEP_GROWTH * t up to DT_MAX_FRACTION.
DT_FRACTION = 2.5e-4
#: Step size relative to the current time once the steps grow (h = c t): the
#: start-up error is about 0.1 |T_left - T_init| c^2, 5e-3 K for the copper plate.
STEP_GROWTH = 0.025
#: Largest step as a fraction of length^2/alpha: the CN error of the slowest mode,
#: ~|T_left - T_init| lambda^3 h^2 t/12, stays below 1e-3 K for t < length^2/alpha.
DT_MAX_FRACTION = 5e-3

#: The first step is at most this fraction of the first positive output time: the
#: start-up error there, ~0.1 |T_left - T_init| (h/t)^2, is then ~1.6e-5 of the jump.
FIRST_STEP_FRACTION = 1.0 / 80.0

#: Tolerance of :func:`conduction_reference` (difference of two successive levels),
#: as a fraction of |T_left - T_init| (1.7e-3 K for the paper's 85 K jump).
REF_TOL_FRACTION = 2e-5

#: Number of backward-Euler half steps of the Rannacher start.
N_RANNACHER_HALF_STEPS = 4

#: Default plate for checks: copper (k, rho, cp at room temperature), 0.1 m
#: long (our choice), held at the paper's T_left = 368 K from T_init = 283 K.
COPPER_PLATE = {"T_left": 368.0, "T_init": 283.0, "length": 0.1,
                "k": 401.0, "rho": 8960.0, "cp": 385.0}
#: Second material of the bimaterial check: carbon steel, as keyword arguments.
STEEL_SECOND = {"k2": 50.0, "rho2": 7850.0, "cp2": 490.0}


def _mesh(length, n_cells, interface):
    """Grid1D with uniform cells on each side of ``interface`` (a face)."""
    if interface is None:
        return Grid1D(nx=n_cells, dx=length / n_cells)
    if not 0.0 < interface < length:
        raise ValueError("interface must lie strictly inside (0, length)")
    n1 = int(round(n_cells * interface / length))
    n1 = min(max(n1, 1), n_cells - 1)
    dx = np.concatenate([np.full(n1, interface / n1),
                         np.full(n_cells - n1, (length - interface) / (n_cells - n1))])
    return Grid1D(dx=dx)


def solve_conduction(x, times, T_left, T_init, length, k, rho, cp,
                     k2=None, rho2=None, cp2=None, interface=None,
                     n_cells=200, dt=None, step_growth=STEP_GROWTH, dt_max=None):
    """Temperature T(x, t) of a plate heated at x = 0, by FiPy finite volumes.

    Parameters
    ----------
    x : array_like, shape (n_x,)
        Output points, distance from the held face [m], within [0, length].
    times : array_like, shape (n_t,)
        Output times [s], non-decreasing, >= 0 (t = 0 returns the initial field).
    T_left : float
        Held temperature at x = 0 [K].
    T_init : float
        Initial temperature [K].
    length : float
        Plate length [m].
    k, rho, cp : float
        Conductivity [W/(m K)], density [kg/m^3], specific heat [J/(kg K)] of
        material 1 (the only material when ``interface`` is None).
    k2, rho2, cp2 : float, optional
        Material 2, occupying x >= interface; all three and ``interface`` must be
        given together.
    interface : float, optional
        Position of the material interface [m].
    n_cells : int
        Number of finite-volume cells.
    dt : float, optional
        First (smallest) time step [s]; default the smaller of ``DT_FRACTION *
        length**2 / alpha_min`` (alpha_min the smaller diffusivity) and
        ``FIRST_STEP_FRACTION`` times the first positive output time.  Later
        steps grow as ``step_growth * t`` up to ``dt_max`` (default ``max(dt,
        DT_MAX_FRACTION * length**2 / alpha_min)``), and are shortened to land on
        every output time; a dt at or above that cap gives uniform steps of size dt.
    step_growth : float
        Step over current time once the steps grow (``STEP_GROWTH``).
    dt_max : float, optional
        Largest step [s].

    Returns
    -------
    ndarray, shape (n_t, n_x)
        Temperature [K]; piecewise-linear through the cell centres and the
        faces, with each interior face at its flux-continuous value, the held
        value at x = 0 and the adjacent cell value at the insulated face (zero
        gradient there).  For a single material this is linear interpolation
        between cell centres.
    """
    x, times = points_and_times(x, times, length)
    second = (k2, rho2, cp2, interface)
    if any(v is not None for v in second) and any(v is None for v in second):
        raise ValueError("k2, rho2, cp2 and interface must be given together")

    mesh = _mesh(length, n_cells, interface)
    centres = np.asarray(mesh.cellCenters[0])
    conductivity = CellVariable(mesh=mesh, value=float(k))
    heat_capacity = CellVariable(mesh=mesh, value=float(rho * cp))
    alpha_min = k / (rho * cp)
    if interface is not None:
        in_two = centres >= interface
        conductivity.setValue(k2, where=in_two)
        heat_capacity.setValue(rho2 * cp2, where=in_two)
        alpha_min = min(alpha_min, k2 / (rho2 * cp2))
    diffusion_time = length**2 / alpha_min
    if dt is None:
        dt = DT_FRACTION * diffusion_time
        positive = times[times > 0]
        if positive.size:
            dt = min(dt, FIRST_STEP_FRACTION * float(positive[0]))
    dt_max = max(dt, DT_MAX_FRACTION * diffusion_time if dt_max is None else dt_max)
    # Harmonic face average, frozen into plain FaceVariables: the coefficients do
    # not change in time, and FiPy would otherwise re-evaluate the expression tree
    # at every step.
    k_face = FaceVariable(mesh=mesh, value=np.asarray(conductivity.harmonicFaceValue))
    half_k_face = FaceVariable(mesh=mesh, value=0.5 * np.asarray(k_face))

    T = CellVariable(mesh=mesh, value=float(T_init), hasOld=True)
    T.constrain(float(T_left), mesh.facesLeft)
    # The explicit half of Crank-Nicolson is built from T.old, which does not
    # inherit T's constraint; without this the old level would see an
    # insulated left face.
    T.old.constrain(float(T_left), mesh.facesLeft)

    implicit_euler = TransientTerm(coeff=heat_capacity) == DiffusionTerm(coeff=k_face)
    crank_nicolson = (TransientTerm(coeff=heat_capacity)
                      == DiffusionTerm(coeff=half_k_face) + ExplicitDiffusionTerm(coeff=half_k_face))
    # FiPy's default criterion accepts the old field once the residual is below
    # 1e-5 |b|; b holds rho cp T_old/dt, so late in the transient (small change per
    # step) the solve would silently do nothing and the field would freeze.  Asking
    # for a reduction of the initial residual forces a real LU solve every step.
    solver = LinearLUSolver(tolerance=1e-10, criterion="initial")

    def advance(equation, h):
        T.updateOld()
        equation.solve(var=T, dt=h, solver=solver)

    # Sampling nodes: cell centres and faces.  Each interior face gets the value
    # that makes the two half-cell fluxes equal (the same series resistance the
    # harmonic mean expresses), so the piecewise-linear sample keeps the kink of
    # T at the interface; interpolating straight between the two centres across
    # it would be only first-order accurate there.
    faces = np.asarray(mesh.faceCenters[0])
    k_cells = np.asarray(conductivity)
    g_left = k_cells[:-1] / (faces[1:-1] - centres[:-1])   # conductance, left half cell
    g_right = k_cells[1:] / (centres[1:] - faces[1:-1])    # conductance, right half cell
    x_nodes = np.empty(2 * n_cells + 1)
    x_nodes[0::2] = faces
    x_nodes[1::2] = centres

    def sample():
        cells = np.asarray(T.value)
        nodes = np.empty(2 * n_cells + 1)
        nodes[1::2] = cells
        nodes[0] = T_left
        nodes[-1] = cells[-1]  # insulated face: zero gradient
        nodes[2:-1:2] = (g_left * cells[:-1] + g_right * cells[1:]) / (g_left + g_right)
        return np.interp(x, x_nodes, nodes)

    out = np.empty((times.size, x.size))
    t_now = 0.0
    half_steps_left = N_RANNACHER_HALF_STEPS
    for i, t_out in enumerate(times):
        while t_now < t_out:
            # Graded step: the start-up error scales like (h/t)^2, so h may grow
            # in proportion to t; dt_max bounds the error of the slow modes.
            # The rest of the interval is split evenly, so no sliver step is left.
            h_rule = min(max(dt, step_growth * t_now), dt_max)
            remaining = t_out - t_now
            n_left = int(np.ceil(remaining / h_rule - 1e-9))
            h = remaining / max(n_left, 1)
            if half_steps_left > 0:
                advance(implicit_euler, 0.5 * h)
                advance(implicit_euler, 0.5 * h)
                half_steps_left -= 2
            else:
                advance(crank_nicolson, h)
            t_now = t_out if n_left <= 1 else t_now + h
        if t_out == 0.0:
            # At t = 0 the field is uniform except at x = 0 itself, as in the series.
            out[i] = np.where(x > 0, T_init, T_left)
        else:
            out[i] = sample()
    return out


def conduction_reference(x, times, T_left, T_init, length, k, rho, cp, k2=None, rho2=None, cp2=None,
                         interface=None, n_cells=200, tol=None) -> Refined:
    """:func:`solve_conduction` refined until accurate at ``times``: level l has
    ``n_cells * 2**l`` cells and every step size (first step, growth, cap) divided by 2**l;
    levels are added until two agree to ``tol`` [K] (default ``REF_TOL_FRACTION *
    |T_left - T_init|``).  Returns :class:`reference.refine.Refined` (values shape
    (n_t, n_x) [K], ``error_estimate`` [K], the level reached).  Never refuses a time range."""
    times = np.atleast_1d(np.asarray(times, dtype=float))
    if tol is None:
        tol = REF_TOL_FRACTION * max(abs(T_left - T_init), 1e-12)
    alpha_min = k / (rho * cp) if interface is None else min(k / (rho * cp), k2 / (rho2 * cp2))
    diffusion_time = length**2 / alpha_min
    positive = times[times > 0]
    dt0 = DT_FRACTION * diffusion_time
    if positive.size:
        dt0 = min(dt0, FIRST_STEP_FRACTION * float(positive[0]))
    dt_max0 = max(dt0, DT_MAX_FRACTION * diffusion_time)

    def level(n):
        f = 2.0 ** -n
        return solve_conduction(x, times, T_left, T_init, length, k, rho, cp, k2, rho2, cp2, interface,
                                n_cells=n_cells * 2**n, dt=dt0 * f, step_growth=STEP_GROWTH * f,
                                dt_max=dt_max0 * f)

    return refine_until(level, tol)
