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

Accuracy limit
--------------
As for the FE Couette solver, the jump at t = 0 leaves a start-up error that
falls like (h/t)^2, about 0.1 |T_left - T_init| (h/t)^2.  With the defaults
(200 cells) the copper plate of ``COPPER_PLATE`` matches the series to better
than 0.01 K for t >= ``T_MIN_FRACTION`` L^2/alpha; measured maximum deviations
are 9.6e-3 K at 0.01, 1.5e-3 to 3.2e-3 K at 0.02 (depending on the output
times, which shorten steps) and below 1e-3 K from 0.05 to 1.0
L^2/alpha.  Solving to 0.5 L^2/alpha takes about 1.6 s (~7 ms per FiPy step).
For two materials the scheme is second order in space (the interface is a
face); see tests/test_reference.py.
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

#: Default first time step as a fraction of length^2/alpha (alpha of the slower
#: material); steps then grow as STEP_GROWTH * t up to DT_MAX_FRACTION.
DT_FRACTION = 2.5e-4
#: Step size relative to the current time once the steps grow (h = c t): the
#: start-up error is about 0.1 |T_left - T_init| c^2, 5e-3 K for the copper plate.
STEP_GROWTH = 0.025
#: Largest step as a fraction of length^2/alpha: the CN error of the slowest mode,
#: ~|T_left - T_init| lambda^3 h^2 t/12, stays below 1e-3 K for t < length^2/alpha.
DT_MAX_FRACTION = 5e-3

#: Smallest output time, as a fraction of length^2/alpha, from which the default
#: discretisation is within 0.01 K of the series for the copper plate
#: (T_left - T_init = 85 K).
T_MIN_FRACTION = 2e-2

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
                     n_cells=200, dt=None):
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
        First (smallest) time step [s]; default ``DT_FRACTION * length**2 /
        alpha_min`` with alpha_min the smaller diffusivity.  Later steps grow as
        ``STEP_GROWTH * t`` up to ``max(dt, DT_MAX_FRACTION * length**2 /
        alpha_min)``, and are shortened to land on every output time; a dt at or
        above that cap gives uniform steps of size dt.

    Returns
    -------
    ndarray, shape (n_t, n_x)
        Temperature [K]; piecewise-linear through the cell centres and the
        faces, with each interior face at its flux-continuous value, the held
        value at x = 0 and the adjacent cell value at the insulated face (zero
        gradient there).  For a single material this is linear interpolation
        between cell centres.
    """
    x = np.atleast_1d(np.asarray(x, dtype=float))
    times = np.atleast_1d(np.asarray(times, dtype=float))
    if np.any(times < 0) or np.any(np.diff(times) < 0):
        raise ValueError("times must be non-negative and non-decreasing")
    if np.any(x < 0) or np.any(x > length):
        raise ValueError("x must lie within [0, length]")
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
    dt_max = max(dt, DT_MAX_FRACTION * diffusion_time)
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
            h_rule = min(max(dt, STEP_GROWTH * t_now), dt_max)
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
