"""Run diagnostics shared by cases and the report (no physics of their own).

They read host copies (``sim.to_host`` first, ``sim.neighbours`` is a host list on every
backend), so they run the same after a CPU or a CUDA step."""
from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from .passes import P_H, P_NW, kernel_w, pair_geometry


@njit(cache=True, parallel=True)
def _shepard_pressure(x, p, m, rho, kind, start, nbr, box_len, prm, kid, out):
    h, nw = prm[P_H], prm[P_NW]
    dim = x.shape[1]
    for i in prange(x.shape[0]):
        if kind[i] != 0:
            out[i] = np.nan
            continue
        w0 = nw * kernel_w(kid, 0.0) * m[i] / rho[i]
        sw = w0
        sp = w0 * p[i]
        for s in range(start[i], start[i + 1]):
            j = nbr[s]
            if kind[j] != 0:
                continue
            r2 = pair_geometry(i, j, x, box_len, dim)[3]
            w = nw * kernel_w(kid, math.sqrt(r2) / h) * m[j] / rho[j]
            sw += w
            sp += w * p[j]
        out[i] = sp / sw


def pressure_noise(sim, p_scale: float) -> float:
    """RMS over fluid particles of p_i minus its Shepard-smoothed neighbourhood average,
    divided by ``p_scale`` (e.g. rho0 g H): the particle-scale pressure noise that weak
    compressibility without enough diffusion leaves (checkerboard / acoustic noise)."""
    from .passes import KERNEL_ID

    pa = sim.pa
    sim.update_neighbours()
    sim.to_host(("x", "p", "m", "rho"))  # a diagnostic of host copies, whatever the backend
    start, nbr = sim.neighbours
    smooth = np.empty(pa.n)
    _shepard_pressure(pa.x, pa.p, pa.m, pa.rho, pa.kind, start, nbr, sim.grid.box_len, sim.prm,
                      KERNEL_ID[sim.ph.kernel], smooth)
    f = pa.kind == 0
    if not np.any(f):
        return 0.0
    return float(np.sqrt(np.mean((pa.p[f] - smooth[f]) ** 2)) / p_scale)
