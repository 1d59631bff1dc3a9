"""Smoothing kernels: Wendland C2 (default) and the cubic B-spline, in 2D and 3D.

Both have compact support r < 2h.  Each kernel is written in its dimensionless
shape q = r/h and a normalisation sigma_d / h**d, so that a pair loop needs only

    W(r)          = (sigma_d / h**d)        * w(q)
    grad_i W_ij   = (sigma_d / h**(d+2))    * dw_q(q) * x_ij       (x_ij = x_i - x_j)
    lap W(r)      = (sigma_d / h**(d+2))    * lap_q(q, d)

``dw_q(q) = w'(q)/q`` is |grad W|/r up to the constant, the DualSPHysics "fac":
it is regular at q = 0 for Wendland C2 and avoids a division by r in the loop.
The normalisation constants are derived here in code, never typed as decimals.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from numba import njit

SUPPORT = 2.0  # kernel support radius in units of h, for both kernels


# ---- Wendland C2 (Wendland 1995; normalisation as in Dehnen & Aly 2012, support 2h) ----
@njit(cache=True, inline="always")
def wendland_w(q):
    if q >= 2.0:
        return 0.0
    a = 1.0 - 0.5 * q
    return a * a * a * a * (2.0 * q + 1.0)


@njit(cache=True, inline="always")
def wendland_dw_q(q):
    """w'(q)/q = -5 (1 - q/2)^3."""
    if q >= 2.0:
        return 0.0
    a = 1.0 - 0.5 * q
    return -5.0 * a * a * a


@njit(cache=True, inline="always")
def wendland_lap_q(q, dim):
    """w''(q) + (d-1) w'(q)/q = -5 (1-q/2)^2 [(1 - 2q) + (d-1)(1 - q/2)]."""
    if q >= 2.0:
        return 0.0
    a = 1.0 - 0.5 * q
    return -5.0 * a * a * ((1.0 - 2.0 * q) + (dim - 1) * a)


# ---- cubic B-spline (Monaghan & Lattanzio 1985; Monaghan 1992) ----
@njit(cache=True, inline="always")
def cubic_w(q):
    if q >= 2.0:
        return 0.0
    if q < 1.0:
        return 1.0 - 1.5 * q * q + 0.75 * q * q * q
    b = 2.0 - q
    return 0.25 * b * b * b


@njit(cache=True, inline="always")
def cubic_dw_q(q):
    if q >= 2.0:
        return 0.0
    if q < 1.0:
        return -3.0 + 2.25 * q
    b = 2.0 - q
    return -0.75 * b * b / q


@njit(cache=True, inline="always")
def cubic_lap_q(q, dim):
    if q >= 2.0:
        return 0.0
    if q < 1.0:
        return (-3.0 + 4.5 * q) + (dim - 1) * (-3.0 + 2.25 * q)
    b = 2.0 - q
    return 1.5 * b + (dim - 1) * (-0.75 * b * b / q)


def _wendland_sigma(dim: int) -> float:
    # sigma = 1 / integral of w(|q|) over R^d (support 2); C2 is the 2D/3D member of the family.
    return {2: 7.0 / (4.0 * math.pi), 3: 21.0 / (16.0 * math.pi)}[dim]


def _cubic_sigma(dim: int) -> float:
    return {1: 2.0 / 3.0, 2: 10.0 / (7.0 * math.pi), 3: 1.0 / math.pi}[dim]


@dataclass(frozen=True)
class Kernel:
    """A kernel as its shape functions plus its normalisation; pass loops freeze the functions."""

    name: str
    w: object
    dw_q: object
    lap_q: object
    sigma_fn: object
    support: float = SUPPORT

    def sigma(self, dim: int) -> float:
        if dim not in (2, 3):
            raise ValueError(f"kernel {self.name}: dimension must be 2 or 3, got {dim}")
        return self.sigma_fn(dim)

    def norm_w(self, h: float, dim: int) -> float:
        """sigma_d / h^d: multiply w(q) by this to get W."""
        return self.sigma(dim) / h**dim

    def norm_grad(self, h: float, dim: int) -> float:
        """sigma_d / h^(d+2): multiply dw_q(q) * x_ij by this to get grad_i W_ij."""
        return self.sigma(dim) / h ** (dim + 2)

    # Python-side scalar evaluations (tests, plots); the solver calls the njit functions directly.
    def W(self, r: float, h: float, dim: int) -> float:
        return self.norm_w(h, dim) * self.w(r / h)

    def dW_dr(self, r: float, h: float, dim: int) -> float:
        q = r / h
        return self.norm_grad(h, dim) * self.dw_q(q) * r

    def lap_W(self, r: float, h: float, dim: int) -> float:
        return self.norm_grad(h, dim) * self.lap_q(r / h, dim)


WENDLAND = Kernel("wendland", wendland_w, wendland_dw_q, wendland_lap_q, _wendland_sigma)
CUBIC = Kernel("cubic", cubic_w, cubic_dw_q, cubic_lap_q, _cubic_sigma)
KERNELS = {"wendland": WENDLAND, "cubic": CUBIC}


def get_kernel(name: str) -> Kernel:
    try:
        return KERNELS[name]
    except KeyError:
        raise ValueError(f"kernel must be one of {sorted(KERNELS)}, got {name!r}") from None
