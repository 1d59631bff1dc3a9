"""Gravity (paper eq. 9): a constant body force dv_i/dt = g, applied to fluid particles only."""
from numba import njit


@njit(cache=True, inline="always")
def gravity(g_k):
    return g_k
