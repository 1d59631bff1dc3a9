"""Closed-form reference solutions, each defined once.

Tests, cases and reports import these functions; nothing else in the project
writes an exact solution a second time.  All functions take SI quantities and
return numpy arrays evaluated at the caller's points (and times), so that every
comparison uses one grid.

The three transient solutions are all the 1D heat equation with a jump between
the initial value and a held boundary value, so they share one dimensionless
kernel, :func:`_unit_step_decay`.  It is evaluated with two equivalent series
(Carslaw & Jaeger 1959, sec. 3.3):

* the Fourier sine series, which converges fast for late times, and
* the method-of-images (``erfc``) series, which converges fast for early times,

switching at a dimensionless time where both need only a handful of terms to
reach ``SERIES_TOL``.  The number of terms is chosen from the tail bound of the
series in use, so the result is converged to ``SERIES_TOL`` (relative to the
jump) for every t > 0; t = 0 returns the initial condition exactly.

References
----------
Carslaw, H. S. & Jaeger, J. C. (1959) *Conduction of Heat in Solids*, 2nd ed.,
    Oxford, sec. 3.3 (slab with prescribed surface temperatures / insulated face).
Morris, J. P., Fox, P. J. & Zhu, Y. (1997) Modeling low Reynolds number
    incompressible flows using SPH, J. Comput. Phys. 136:214-226 (Couette start-up).
Batchelor, G. K. (1967) *An Introduction to Fluid Dynamics*, Cambridge, sec. 4.3
    (unsteady unidirectional flow) and sec. 1.4 (hydrostatics).
"""

from __future__ import annotations

import numpy as np
from scipy.special import erfc

#: Absolute truncation error of the series, relative to the size of the jump
#: (u0 or T_init - T_left).  Tail bounds below guarantee it for t > 0.
SERIES_TOL = 1e-12

#: Dimensionless time nu*t/gap**2 below which the images series is used.  At this
#: value the Fourier series needs ~8 odd modes and the images series ~3 images.
_TAU_SWITCH = 0.05

# ln(1/SERIES_TOL), the exponent both tail bounds must exceed.
_LOG_TOL = np.log(1.0 / SERIES_TOL)


def _unit_step_decay(s, tau, n_terms=None):
    """Dimensionless solution theta(s, tau) of the unit-jump problem.

    PDE: theta_tau = theta_ss on 0 <= s <= 1, theta(0) = theta(1) = 0,
    theta(s, 0) = 1 for 0 < s < 1 (a slab whose two faces are suddenly held at 0).

    Fourier form (Carslaw & Jaeger 1959, sec. 3.3, eq. 3)::

        theta = sum_{m odd} 4/(m pi) sin(m pi s) exp(-m^2 pi^2 tau)

    Images form (same section, the erfc series)::

        theta = 1 - sum_{k>=0} (-1)^k [erfc((k + s)/(2 sqrt(tau)))
                                       + erfc((k + 1 - s)/(2 sqrt(tau)))]

    Parameters
    ----------
    s, tau : array_like, broadcastable; s = y/gap in [0, 1], tau = nu t/gap^2 >= 0.
    n_terms : int, optional
        Force the Fourier series with this many odd modes (for truncation studies);
        by default the representation and its length are chosen per time value.

    Returns
    -------
    ndarray of shape ``np.broadcast(s, tau).shape``.
    """
    s, tau = np.broadcast_arrays(np.asarray(s, dtype=float), np.asarray(tau, dtype=float))
    if np.any(tau < 0):
        raise ValueError("time must be non-negative")
    out = np.empty(s.shape)

    # t = 0: the initial condition; the walls already carry the boundary value.
    at_start = tau == 0
    out[at_start] = np.where((s[at_start] > 0) & (s[at_start] < 1), 1.0, 0.0)

    if n_terms is not None:
        fourier = ~at_start
        images = np.zeros_like(fourier)
    else:
        fourier = tau >= _TAU_SWITCH
        images = (~at_start) & (~fourier)

    if np.any(fourier):
        ss, tt = s[fourier], tau[fourier]
        if n_terms is None:
            # Tail of sum_{m > M} e^{-a m^2}/m is below e^{-a M^2}/(2 a M^2) with
            # a = pi^2 tau; a M^2 >= ln(1/tol) makes it < tol (the 4/pi prefactor
            # is absorbed by the margin of two extra modes).
            m_max = np.sqrt(_LOG_TOL / (np.pi**2 * tt.min()))
            n_modes = int(np.ceil(m_max / 2.0)) + 2
        else:
            n_modes = int(n_terms)
        m = 2.0 * np.arange(n_modes) + 1.0
        total = np.zeros(ss.shape)
        for mk in m:  # loop over modes keeps memory at one array of points
            total += 4.0 / (mk * np.pi) * np.sin(mk * np.pi * ss) * np.exp(-(mk * np.pi) ** 2 * tt)
        out[fourier] = total

    if np.any(images):
        ss, tt = s[images], tau[images]
        width = 2.0 * np.sqrt(tt)
        # erfc(z) < e^{-z^2}: images with k >= 2 sqrt(tau ln(1/tol)) are below tol
        # and alternate in sign, so the neglected tail is bounded by the first one.
        n_images = int(np.ceil(2.0 * np.sqrt(tt.max() * _LOG_TOL))) + 2
        total = np.zeros(ss.shape)
        for k in range(n_images):
            sign = -1.0 if k % 2 else 1.0
            total += sign * (erfc((k + ss) / width) + erfc((k + 1.0 - ss) / width))
        out[images] = 1.0 - total
    return out


def couette_fixed(y, t, u0, gap, nu, n_terms=None):
    """Velocity of fluid between two fixed plates that starts moving at ``u0``.

    PDE (unsteady unidirectional flow, Batchelor 1967 sec. 4.3)::

        u_t = nu u_yy,  0 <= y <= gap,
        u(0, t) = u(gap, t) = 0,  u(y, 0) = u0 for 0 < y < gap.

    Solution (Carslaw & Jaeger 1959 sec. 3.3; the start-up problem of
    Morris, Fox & Zhu 1997 with the walls stopped instead of started)::

        u = u0 sum_{m odd} 4/(m pi) sin(m pi y/gap) exp(-nu (m pi/gap)^2 t)

    evaluated by :func:`_unit_step_decay` (Fourier or images series, converged to
    ``SERIES_TOL * u0`` for t > 0).

    Parameters
    ----------
    y : array_like, distance from the wall at y = 0 [m].
    t : array_like, time [s], >= 0; broadcast against ``y``.
    u0 : float, initial fluid velocity [m/s].
    gap : float, plate separation [m].
    nu : float, kinematic viscosity [m^2/s].
    n_terms : int, optional, force a Fourier series of this many odd modes.

    Returns
    -------
    ndarray, shape ``np.broadcast(y, t).shape``, velocity [m/s].
    """
    s = np.asarray(y, dtype=float) / gap
    tau = nu * np.asarray(t, dtype=float) / gap**2
    return u0 * _unit_step_decay(s, tau, n_terms)


def couette_moving(y, t, u0, gap, nu, n_terms=None):
    """Velocity between a fixed plate (y = 0) and a plate moving with the fluid.

    PDE (Batchelor 1967 sec. 4.3)::

        u_t = nu u_yy,  0 <= y <= gap,
        u(0, t) = 0,  u(gap, t) = u0,  u(y, 0) = u0 for 0 < y <= gap.

    The fluid relaxes to plane Couette flow u0 y/gap.  Writing u = u0 y/gap + w,
    w has homogeneous walls and w(y, 0) = u0 (1 - y/gap), whose sine coefficients
    are 2 u0/(n pi) (Carslaw & Jaeger 1959 sec. 3.3; Morris, Fox & Zhu 1997)::

        u = u0 y/gap + u0 sum_{n>=1} 2/(n pi) sin(n pi y/gap) exp(-nu (n pi/gap)^2 t)

    Evaluated as u = u0 (1 - psi) with psi from :func:`_wall_step` (Fourier or
    images series, converged to ``SERIES_TOL * u0`` for t > 0).

    Parameters
    ----------
    y, t, u0, gap, nu, n_terms : as in :func:`couette_fixed`; y is measured from
        the fixed wall.

    Returns
    -------
    ndarray, shape ``np.broadcast(y, t).shape``, velocity [m/s].
    """
    s, tau = np.broadcast_arrays(np.asarray(y, dtype=float) / gap,
                                 nu * np.asarray(t, dtype=float) / gap**2)
    if np.any(tau < 0):
        raise ValueError("time must be non-negative")
    u = np.empty(s.shape)
    at_start = tau == 0
    # t = 0: the initial condition, with the fixed wall already at rest.
    u[at_start] = np.where(s[at_start] > 0, 1.0, 0.0)
    rest = ~at_start
    u[rest] = 1.0 - _wall_step(s[rest], tau[rest], n_terms)
    return u0 * u


def _wall_step(s, tau, n_terms=None):
    """psi(s, tau): psi(0) = 1, psi(1) = 0, psi(s, 0) = 0, psi_tau = psi_ss; tau > 0.

    Fourier form::   psi = 1 - s - sum_{n>=1} 2/(n pi) sin(n pi s) e^{-n^2 pi^2 tau}
    Images form::    psi = sum_{k>=0} [erfc((2k + s)/(2 sqrt tau)) - erfc((2k + 2 - s)/(2 sqrt tau))]
    (Carslaw & Jaeger 1959, sec. 3.3.)  Same switching and tail bounds as
    :func:`_unit_step_decay`.
    """
    out = np.empty(s.shape)
    fourier = np.ones(s.shape, bool) if n_terms is not None else tau >= _TAU_SWITCH
    images = ~fourier
    if np.any(fourier):
        ss, tt = s[fourier], tau[fourier]
        if n_terms is None:
            n_modes = int(np.ceil(np.sqrt(_LOG_TOL / (np.pi**2 * tt.min())))) + 2
        else:
            n_modes = int(n_terms)
        total = 1.0 - ss
        for n in range(1, n_modes + 1):
            total -= 2.0 / (n * np.pi) * np.sin(n * np.pi * ss) * np.exp(-(n * np.pi) ** 2 * tt)
        out[fourier] = total
    if np.any(images):
        ss, tt = s[images], tau[images]
        width = 2.0 * np.sqrt(tt)
        # Terms fall like e^{-(2k)^2/(4 tau)}; k >= sqrt(tau ln(1/tol)) suffices.
        n_images = int(np.ceil(np.sqrt(tt.max() * _LOG_TOL))) + 2
        total = np.zeros(ss.shape)
        for k in range(n_images):
            total += erfc((2 * k + ss) / width) - erfc((2 * k + 2.0 - ss) / width)
        out[images] = total
    return out


def slab_conduction(x, t, T_left, T_init, length, alpha, n_terms=None):
    """Temperature of a slab heated at x = 0 and insulated at x = length.

    PDE::

        T_t = alpha T_xx,  0 <= x <= length,
        T(0, t) = T_left,  dT/dx(length, t) = 0,  T(x, 0) = T_init for x > 0.

    Solution (Carslaw & Jaeger 1959, sec. 3.3), odd half-wave modes::

        T = T_left + (T_init - T_left) sum_{n>=0} 4/((2n+1) pi)
                      sin((n + 1/2) pi x/length) exp(-alpha ((n + 1/2) pi/length)^2 t)

    The insulated face is a symmetry plane, so this is exactly the fixed-plate
    problem :func:`couette_fixed` on a gap of ``2*length``; it is evaluated with the
    same converged series (error below ``SERIES_TOL * |T_init - T_left|``).

    Parameters
    ----------
    x : array_like, distance from the held face [m].
    t : array_like, time [s], >= 0; broadcast against ``x``.
    T_left : float, held temperature at x = 0 [K].
    T_init : float, initial temperature [K].
    length : float, slab length [m].
    alpha : float, thermal diffusivity k/(rho cp) [m^2/s].
    n_terms : int, optional, force a Fourier series of this many modes.

    Returns
    -------
    ndarray, shape ``np.broadcast(x, t).shape``, temperature [K].
    """
    s = np.asarray(x, dtype=float) / (2.0 * length)
    tau = alpha * np.asarray(t, dtype=float) / (2.0 * length) ** 2
    theta = _unit_step_decay(s, tau, n_terms)
    return T_left + (T_init - T_left) * theta


def hydrostatic_pressure(depth, rho0, g, c0=None, gamma=7.0):
    """Hydrostatic gauge pressure [Pa] at ``depth`` [m] below the free surface (array_like);
    ``rho0`` [kg/m^3], ``g`` [m/s^2].

    Incompressible (``c0`` None): p = rho0 g depth (Batchelor 1967, sec. 1.4).

    A weakly compressible column with the Tait law p = B ((rho/rho0)^gamma - 1), B = rho0 c0^2 /
    gamma (paper eq. 5): dp/d(depth) = rho(p) g = rho0 g (1 + p/B)^(1/gamma), integrated from
    p = 0 at the surface,

        p = B [(1 + (gamma - 1)/gamma * rho0 g depth / B)^(gamma/(gamma - 1)) - 1]
          = rho0 g depth (1 + g depth / (2 c0^2) + ...),

    so its slope at depth d exceeds rho0 g by g d / c0^2: the exact profile of the equations a
    weakly compressible scheme solves (the depth is the compressed column's own coordinate).
    """
    depth = np.asarray(depth, dtype=float)
    if c0 is None:
        return rho0 * g * depth
    b = rho0 * c0 * c0 / gamma
    # (1 + x)^n - 1 as expm1(n log1p(x)): no cancellation when c0 is large and x tiny
    return b * np.expm1(gamma / (gamma - 1.0) * np.log1p((gamma - 1.0) / gamma * rho0 * g * depth / b))


def pressure_gradient_force(p_left, p_right, width, rho):
    """Force per unit mass -(1/rho) dp/dx [m/s^2] for a linear pressure field.

    The pressure rises linearly from ``p_left`` at x = 0 to ``p_right`` at
    x = ``width``, so dp/dx = (p_right - p_left)/width and the force per unit
    mass along +x is -(p_right - p_left)/(width rho) (Euler equation,
    Batchelor 1967 sec. 3.1), the same at every point.
    """
    return -(p_right - p_left) / (width * rho)


def _composite_slab_modes(k1, c1, k2, c2, a, b, rate_max):
    """Decay rates lambda^2 [1/s] and mode data of the composite slab below ``rate_max``.

    With beta_m = lambda / sqrt(alpha_m), the modes are X = sin(beta1 x) for x < a and
    X = A cos(beta2 (L - x)) for x >= a (held at 0, insulated at L); continuity of X and of the
    flux k X' at x = a gives the eigen-equation (Carslaw & Jaeger 1959, sec. 3.6; Mikhailov &
    Ozisik 1984, *Unified Analysis and Solutions of Heat and Mass Diffusion*, ch. 7)

        G(lambda) = (k1/sqrt(alpha1)) cos(beta1 a) cos(beta2 b) - (k2/sqrt(alpha2)) sin(beta1 a) sin(beta2 b) = 0,

    a smooth function (no poles), whose roots are found by a sign scan at a twentieth of the
    mean root spacing, each refined by brentq.
    """
    from scipy.optimize import brentq

    s1, s2 = np.sqrt(k1 / c1), np.sqrt(k2 / c2)          # sqrt(alpha)
    g1, g2 = k1 / s1, k2 / s2

    def G(lam):
        return g1 * np.cos(lam * a / s1) * np.cos(lam * b / s2) - g2 * np.sin(lam * a / s1) * np.sin(lam * b / s2)

    travel = a / s1 + b / s2                              # roots are about pi / travel apart
    lam_max = np.sqrt(rate_max)
    grid = np.arange(1, int(np.ceil(lam_max * travel / np.pi * 20.0)) + 2) * (np.pi / travel / 20.0)
    values = G(grid)
    roots = [brentq(G, grid[i], grid[i + 1], xtol=1e-14 * grid[i + 1], rtol=1e-15)
             for i in np.nonzero(np.sign(values[:-1]) != np.sign(values[1:]))[0]]
    roots = np.array(roots)
    # a root on a grid point is found from both sides: keep one
    if roots.size:
        roots = roots[np.r_[True, np.diff(roots) > 1e-9 * roots[1:]]]
    b1, b2 = roots / s1, roots / s2
    # the amplitude A from whichever matching condition is better conditioned
    cos_b, sin_b = np.cos(b2 * b), np.sin(b2 * b)
    use_value = np.abs(cos_b) >= np.abs(sin_b)
    with np.errstate(divide="ignore", invalid="ignore"):
        amp = np.where(use_value, np.sin(b1 * a) / cos_b, k1 * b1 * np.cos(b1 * a) / (k2 * b2 * sin_b))
    norm = (c1 * (a / 2 - np.sin(2 * b1 * a) / (4 * b1))
            + c2 * amp**2 * (b / 2 + np.sin(2 * b2 * b) / (4 * b2)))
    coef = (c1 * (1 - np.cos(b1 * a)) / b1 + c2 * amp * sin_b / b2) / norm
    return roots**2, b1, b2, amp, coef


def composite_slab_conduction(x, t, T_left, T_init, length, k, rho, cp, k2, rho2, cp2, interface,
                              tol=SERIES_TOL):
    """Temperature of a two-layer slab heated at x = 0 and insulated at x = length.

    PDE::

        rho cp T_t = d/dx (k dT/dx),  (k, rho cp) = (k, rho cp) for x < interface, (k2, rho2 cp2) beyond,
        T(0, t) = T_left,  dT/dx(length, t) = 0,  T(x, 0) = T_init,  T and k dT/dx continuous at the interface.

    Solution by the eigenfunctions of the composite medium (Carslaw & Jaeger 1959, sec. 3.6;
    Mikhailov & Ozisik 1984, ch. 7), orthogonal with the weight rho cp::

        T = T_left + (T_init - T_left) sum_n c_n X_n(x) exp(-lambda_n^2 t),
        c_n = int rho cp X_n dx / int rho cp X_n^2 dx,

    X_n and lambda_n from :func:`_composite_slab_modes`.  The sum keeps every mode with
    exp(-lambda^2 t_min) above ``tol`` (t_min the smallest positive time asked), so the truncation
    is about ``tol`` times the jump for t well above 0; for very early times the number of modes
    grows like 1/sqrt(t_min).  t = 0 returns the initial condition exactly.

    Parameters
    ----------
    x : array_like, distance from the held face [m], within [0, length].
    t : array_like, time [s], >= 0; broadcast against ``x``.
    T_left, T_init : float, held and initial temperatures [K].
    length, interface : float, slab length and the position where material 2 starts [m].
    k, rho, cp, k2, rho2, cp2 : float, the two materials (SI).

    Returns
    -------
    ndarray, shape ``np.broadcast(x, t).shape``, temperature [K].
    """
    x, t = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(t, dtype=float))
    if np.any(t < 0):
        raise ValueError("time must be non-negative")
    if not 0.0 < interface < length:
        raise ValueError("interface must lie strictly inside (0, length)")
    a, b = interface, length - interface
    c1, c2 = rho * cp, rho2 * cp2
    out = np.where(x > 0, 1.0, 0.0)
    later = t > 0
    if np.any(later):
        rate_max = np.log(1.0 / tol) / t[later].min()
        rates, b1, b2, amp, coef = _composite_slab_modes(k, c1, k2, c2, a, b, rate_max)
        xs, ts = x[later], t[later]
        theta = np.zeros(xs.shape)
        one = xs < a
        for rate, p1, p2, A, c in zip(rates, b1, b2, amp, coef):   # a mode at a time: flat memory
            mode = np.where(one, np.sin(p1 * xs), A * np.cos(p2 * (length - xs)))
            theta += c * mode * np.exp(-rate * ts)
        out = out.astype(float)
        out[later] = theta
    return T_left + (T_init - T_left) * out
