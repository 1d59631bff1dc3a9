"""CUDA backend: the CPU's per-particle rows compiled as CUDA kernels, state on the device.

Every pass of a step (density rate, density summation, EOS, wall extrapolation, kernel
correction, fused forces) and every integrator update is a *row* function in
:mod:`sph.passes`, :mod:`sph.integrate` or :mod:`sph.terms.eos`; the CPU backend loops it
under ``prange``, this module launches it as one CUDA thread per particle.  Numba-CUDA
compiles a CPU ``@njit`` function called from a kernel as a device function from the same
Python source, so the physics exists once.  Under the CUDA simulator
(``NUMBA_ENABLE_CUDASIM=1``, used by CI) kernels run as Python and call the rows' Python
source (``py_func``), which in turn calls the compiled per-pair terms.

What stays on the host: the cell sort of a neighbour-list rebuild (the distance tests run
on the device, from the same ``csr_row`` as the CPU build; scenes with host force hooks
build the whole list on the host, since the hooks read it), force hooks (per-particle forces
such as surface tension) and wall-temperature callables (on host copies), and outputs,
which download the state first.  Reductions (time step limits,
the Verlet check, the divergence check) are atomics into one small device array.
"""
from __future__ import annotations

import math
import os
from functools import lru_cache

import numpy as np

from . import integrate as _int
from . import passes as _ps
from .terms.eos import pressure_row

try:  # module level: the simulator swaps this global for its own inside kernels
    from numba import cuda
except ImportError:  # pragma: no cover - numba-cuda is a dependency; reported by unavailable_reason
    cuda = None

SIM = os.environ.get("NUMBA_ENABLE_CUDASIM", "0") == "1"
TPB = 128  # threads per block


def unavailable_reason() -> str | None:
    """None when kernels can run here (a GPU, or the simulator), else why not (one line)."""
    if cuda is None:
        return "numba-cuda is not installed; pip install numba-cuda"
    try:
        if not cuda.is_available():
            return "no CUDA device or driver found (set NUMBA_ENABLE_CUDASIM=1 to use the simulator)"
    except Exception as e:  # driver errors surface here
        return f"CUDA driver error: {e}"
    return None


def _dev(fn):
    """The device form of a row: the Numba function on a GPU, its Python source in the simulator."""
    return fn.py_func if SIM else fn


def _grid(n: int) -> tuple[int, int]:
    return (max(1, (n + TPB - 1) // TPB), TPB)


# ---------------------------------------------------------------- pass kernels (one per cfg)

@lru_cache(maxsize=None)
def summation_kernel(cfg):
    row, CFG = _dev(_ps.summation_row), cfg

    @cuda.jit
    def k(idx, x, m, kind, start, nbr, box_len, prm, rho):
        r = cuda.grid(1)
        if r < idx.shape[0]:
            row(idx[r], CFG, x, m, kind, start, nbr, box_len, prm, rho)
    return k


@lru_cache(maxsize=None)
def wall_kernel(cfg):
    row, CFG = _dev(_ps.wall_row), cfg

    @cuda.jit
    def k(idx, x, v, rho, p, kind, aw, start, nbr, box_len, prm, vv):
        r = cuda.grid(1)
        if r < idx.shape[0]:
            row(idx[r], CFG, x, v, rho, p, kind, aw, start, nbr, box_len, prm, vv)
    return k


@lru_cache(maxsize=None)
def correction_kernel(cfg):
    row, CFG = _dev(_ps.correction_row), cfg

    @cuda.jit
    def k(idx, x, m, rho, kind, start, nbr, box_len, prm, L):
        r = cuda.grid(1)
        if r < idx.shape[0]:
            row(idx[r], CFG, x, m, rho, kind, start, nbr, box_len, prm, L)
    return k


@lru_cache(maxsize=None)
def density_rate_kernel(cfg):
    row, CFG = _dev(_ps.density_rate_row), cfg

    @cuda.jit
    def k(idx, x, v, rho, m, kind, start, nbr, box_len, prm, drho):
        r = cuda.grid(1)
        if r < idx.shape[0]:
            row(idx[r], CFG, x, v, rho, m, kind, start, nbr, box_len, prm, drho)
    return k


@lru_cache(maxsize=None)
def force_kernel(cfg):
    row, CFG = _dev(_ps.force_row), cfg

    @cuda.jit
    def k(idx, x, v, vv, rho, p, m, kind, temp, kcond, start, nbr, box_len, L, prm, acc, dH, drho):
        r = cuda.grid(1)
        if r < idx.shape[0]:
            row(idx[r], CFG, x, v, vv, rho, p, m, kind, temp, kcond, start, nbr, box_len, L, prm, acc, dH, drho)
    return k


@lru_cache(maxsize=None)
def csr_kernel():
    """Count or fill the neighbour rows (sph.neighbors.csr_row), one thread per particle."""
    from .neighbors import csr_row
    row = _dev(csr_row)

    @cuda.jit
    def k(x, xs, ncell, box_len, r2cut, order, cell_start, cell_of, count_only, start, nbr):
        i = cuda.grid(1)
        if i < x.shape[0]:
            row(i, x, xs, ncell, box_len, r2cut, order, cell_start, cell_of, count_only, start, nbr)
    return k


# ---------------------------------------------------------------- integrator kernels

@lru_cache(maxsize=None)
def integrator_kernels():
    """kick, drift, density/enthalpy updates, EOS, wall motion and the reductions."""
    kick_r, drift_r = _dev(_int.kick_row), _dev(_int.drift_row)
    adv_rho_r, adv_h_r = _dev(_int.advance_density_row), _dev(_int.advance_enthalpy_row)
    eos_r, disp_r = _dev(pressure_row), _dev(_int.displacement2_row)
    ext_r, check_r = _dev(_int.speed2_accel2_row), _dev(_int.check_row)
    pred_r, corr_r = _dev(_int.pec_predict_row), _dev(_int.pec_correct_row)

    @cuda.jit
    def pec_predict(x, v, rho, x0, v0, rho0, kind, acc, drho, half_dt, lo, box_len, move_walls):
        i = cuda.grid(1)
        if i < x.shape[0]:
            pred_r(i, x, v, rho, x0, v0, rho0, kind, acc, drho, half_dt, lo, box_len, move_walls)

    @cuda.jit
    def pec_correct(x, v, rho, x0, v0, rho0, kind, acc, drho, dt, lo, box_len, move_walls):
        i = cuda.grid(1)
        if i < x.shape[0]:
            corr_r(i, x, v, rho, x0, v0, rho0, kind, acc, drho, dt, lo, box_len, move_walls)

    @cuda.jit
    def kick(v, kind, acc, half_dt):
        i = cuda.grid(1)
        if i < v.shape[0]:
            kick_r(i, v, kind, acc, half_dt)

    @cuda.jit
    def drift(x, v, kind, dt, lo, box_len, move_walls):
        i = cuda.grid(1)
        if i < x.shape[0]:
            drift_r(i, x, v, kind, dt, lo, box_len, move_walls)

    @cuda.jit
    def advance_density(rho, kind, drho, dt):
        i = cuda.grid(1)
        if i < rho.shape[0]:
            adv_rho_r(i, rho, kind, drho, dt)

    @cuda.jit
    def advance_enthalpy(H, T, cp, kind, dH, dt):
        i = cuda.grid(1)
        if i < H.shape[0]:
            adv_h_r(i, H, T, cp, kind, dH, dt)

    @cuda.jit
    def eos(rho, kind, rho0, c0, gamma, p):
        i = cuda.grid(1)
        if i < rho.shape[0]:
            eos_r(i, rho, kind, rho0, c0, gamma, p)

    @cuda.jit
    def set_rows(a, idx, value):
        """a[idx[r], :] = value (prescribed wall velocity or acceleration)."""
        r = cuda.grid(1)
        if r < idx.shape[0]:
            for k in range(a.shape[1]):
                a[idx[r], k] = value[k]

    @cuda.jit
    def reduce_state(x, v, rho, H, acc, kind, x_ref, box_len, lo, hi, chk, out):
        """out[0] = max |v|^2, out[1] = max |a|^2 (fluid), out[2] = max displacement^2 since the
        last neighbour build; iout-like out[3] = smallest index failing the divergence check
        (n when none).  chk = (rho0, rho_tol, v_limit)."""
        i = cuda.grid(1)
        if i < x.shape[0]:
            s, t = ext_r(i, v, acc, kind)
            cuda.atomic.max(out, 0, s)
            cuda.atomic.max(out, 1, t)
            cuda.atomic.max(out, 2, disp_r(i, x, x_ref, box_len))
            if check_r(i, x, v, rho, H, kind, lo, hi, chk[0], chk[1], chk[2]) != 0:
                cuda.atomic.min(out, 3, float(i))

    return dict(kick=kick, drift=drift, advance_density=advance_density, advance_enthalpy=advance_enthalpy,
                eos=eos, set_rows=set_rows, reduce_state=reduce_state, pec_predict=pec_predict,
                pec_correct=pec_correct)


# ---------------------------------------------------------------- device-resident stepping

class CudaMixin:
    """Mixed in front of :class:`sph.simulation.Simulation` (or a case's subclass of it) by
    ``Simulation(..., backend="cuda")``: the same step, every pass on the device.

    ``self.pa`` and ``self.acc`` are host mirrors, refreshed by :meth:`to_host` before every
    output and at the end of a run; code that reads them between outputs sees the state of
    the last output."""

    backend = "cuda"
    _HOST_FIELDS = ("x", "v", "vv", "rho", "p", "T", "H")

    def _setup_device(self):
        reason = unavailable_reason()
        if reason:
            raise RuntimeError(f"backend cuda: {reason}")
        self._cu = cuda
        self.d = {name: cuda.to_device(np.ascontiguousarray(a)) for name, a in super()._arrays().items()}
        self.d["hi"] = cuda.to_device(np.ascontiguousarray(self.grid.hi, dtype=np.float64))
        self.d["x_ref"] = cuda.to_device(self.pa.x)
        self._red = cuda.to_device(np.zeros(4))
        self._wall_rows = [cuda.to_device(np.flatnonzero(w.mask).astype(np.int64)) for w in self.moving_walls]
        self._reduced = None  # (vmax^2, amax^2, dmax^2, first_bad) of the current state
        self._host_fresh = True
        # the loops of sph.simulation's step, as kernels of the same rows and cfg tuples
        sel = self._selection
        self._k = integrator_kernels()
        self._fn = dict(self._k)
        self._fn.update({
            "summation": summation_kernel(_ps.summation_cfg(*sel["summation"])) if sel["summation"] else None,
            "walls": wall_kernel(_ps.wall_cfg(*sel["walls"])) if sel["walls"] else None,
            "correction": correction_kernel(_ps.summation_cfg(*sel["correction"])) if sel["correction"] else None,
            "density_rate": density_rate_kernel(_ps.density_rate_cfg(*sel["density_rate"]))
            if sel["density_rate"] else None,
            "forces": force_kernel(_ps.force_cfg(*sel["forces"])),
        })

    # ------------------------------------------------------------ the step's primitives, on the device
    def _arrays(self) -> dict:
        return self.d

    def _call(self, name, *args):
        self._launch(self._fn[name], args[0].shape[0], *args)

    def _sync(self):
        self._cu.synchronize()

    def _pass_neighbours(self):
        return self._dnbrs

    def _temperature(self, a):
        if self.wall_temperature is None:
            return a["T"]
        self._ensure_host()
        return self._cu.to_device(np.ascontiguousarray(self.wall_temperature(self.pa)))

    def _run_hooks(self):
        """Host-side hooks (surface tension, the conduction ledger) on host copies: they add to
        self.acc, which goes back to the device."""
        self._ensure_host()
        self.d["acc"].copy_to_host(self.acc)
        super()._run_hooks()
        self.d["acc"].copy_to_device(self.acc)

    # ------------------------------------------------------------ transfers
    def to_host(self) -> None:
        """Copy the evolving state and the last rates into self.pa, self.acc, self.drho, self.dH."""
        for name in self._HOST_FIELDS:
            self.d[name].copy_to_host(getattr(self.pa, name))
        for name in ("acc", "drho", "dH"):
            self.d[name].copy_to_host(getattr(self, name))
        self._host_fresh = True

    def _ensure_host(self):
        if not self._host_fresh:
            self.to_host()

    def _launch(self, kern, n, *args):
        kern[_grid(n)](*args)
        self._reduced = None  # any launch may change what the reductions and the host copy saw
        self._host_fresh = False

    # ------------------------------------------------------------ neighbours
    def update_neighbours(self):
        d = self.d
        if self._nbrs is not None:
            if not self.ph.move and not self.any_moving_walls:
                return self._nbrs
            if math.sqrt(self._reduce()[2]) < 0.5 * self.skin:
                return self._nbrs
        import time
        t0 = time.perf_counter()
        d["x"].copy_to_host(self.pa.x)
        if self.force_hooks:  # host-side hooks read the list: build it on the host, upload it
            start, nbr, _ = self.grid.build(self.pa.x)
            self._dnbrs = (self._cu.to_device(start), self._cu.to_device(nbr))
        else:
            start, nbr = self._build_on_device()
        self._nbrs = (start, nbr)
        d["x_ref"].copy_to_device(d["x"])
        self._reduced = None
        self.n_builds += 1
        self.stats.n_pairs_last = int(nbr.shape[0])
        self._timed("neighbours", t0)
        return self._nbrs

    def _build_on_device(self):
        """CSR list with the distance tests (the O(N x candidates) part) on the device: the
        cell sort runs on the host (a stable counting sort keeps the neighbour order, hence
        the summation order, identical to the CPU backend's), the count and fill rows of
        sph.neighbors.csr_row run as kernels, the row offsets are summed on the host.
        Returns (start on the host, nbr on the device)."""
        cu, g, n = self._cu, self.grid, self.pa.n
        cell_of, order, cell_start, xs = g.sort(self.pa.x)
        args = (self.d["x"], cu.to_device(xs), cu.to_device(g.ncell), self.d["box_len"], g.r_cut * g.r_cut,
                cu.to_device(order), cu.to_device(cell_start), cu.to_device(cell_of))
        start_d = cu.to_device(np.zeros(n + 1, dtype=np.int64))
        kern = csr_kernel()
        self._launch(kern, n, *args, True, start_d, cu.device_array(1, dtype=np.int32))
        start = np.cumsum(start_d.copy_to_host())
        start_d = cu.to_device(start)
        nbr_d = cu.device_array(max(int(start[-1]), 1), dtype=np.int32)
        self._launch(kern, n, *args, False, start_d, nbr_d)
        self._dnbrs = (start_d, nbr_d)
        return start, nbr_d[:int(start[-1])]

    def _reduce(self):
        """(max |v|^2, max |a|^2, max displacement^2, first failing index) of the device state."""
        if self._reduced is None:
            d, n = self.d, self.pa.n
            ph = self.ph
            chk = np.array([ph.rho0 if (ph.move and ph.density != "fixed") else 0.0, ph.rho_tol, ph.v_limit])
            self._red.copy_to_device(np.array([0.0, 0.0, 0.0, float(n)]))
            self._launch(self._k["reduce_state"], n, d["x"], d["v"], d["rho"], d["H"], d["acc"], d["kind"],
                         d["x_ref"], d["box_len"], d["lo"], d["hi"], chk, self._red)
            self._reduced = self._red.copy_to_host()
        return self._reduced

    # ------------------------------------------------------------ passes
    def _apply_wall_motion(self, w, t):
        super()._apply_wall_motion(w, t)
        if getattr(self, "d", None) is None:  # constructor: device arrays not yet made
            return
        idx = self._wall_rows[self.moving_walls.index(w)]
        self._launch(self._k["set_rows"], idx.shape[0], self.d["v"], idx,
                     np.asarray(w.velocity(t), dtype=float))
        if w.acceleration is not None:
            self._launch(self._k["set_rows"], idx.shape[0], self.d["aw"], idx,
                         np.asarray(w.acceleration(t), dtype=float))

    def _extrema(self):
        r = self._reduce()
        return math.sqrt(r[0]), math.sqrt(r[1])

    def check(self) -> None:
        if self._reduce()[3] < self.pa.n:  # a particle failed: name it with the CPU check
            self.to_host()
            super().check()

    def run(self, t_end, output_every=0.0, on_output=None, **kw):
        def out(sim):
            sim.to_host()
            on_output(sim)

        try:
            return super().run(t_end, output_every, out if on_output is not None else None, **kw)
        finally:
            self.to_host()

    def device_nbytes(self) -> int:
        """Bytes held on the device (particle arrays, forces, neighbour list)."""
        total = sum(a.nbytes for a in self.d.values())
        if self._nbrs is not None:
            total += sum(a.nbytes for a in self._dnbrs)
        return total


@lru_cache(maxsize=None)
def cuda_class(cls):
    """``cls`` with the device stepping of :class:`CudaMixin` in front (cached per class)."""
    return type(f"Cuda{cls.__name__}", (CudaMixin, cls), {})
