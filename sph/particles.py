"""Particles as a structure of arrays.

Objects stay in Python; only the flat float64/int arrays cross into @njit code.
Shapes: N particles in d = 2 or 3 dimensions; vectors are (N, d), scalars (N,).
"""
from __future__ import annotations

from dataclasses import dataclass, field, fields

import numpy as np

FLUID = 0
WALL = 1  # dummy wall particle (Adami, Hu & Adams 2012): its p, rho and ghost velocity are extrapolated

BYTES_PER_PARTICLE_ESTIMATE = {2: 420, 3: 640}  # arrays below plus work arrays of one step (measured by sph bench)


def _owned(a, n, dtype):
    """A writeable, contiguous (n,) copy of a scalar or array."""
    return np.array(np.broadcast_to(a, (n,)), dtype=dtype, order="C", copy=True)


@dataclass
class Particles:
    x: np.ndarray                 # (N, d) position [m]
    v: np.ndarray                 # (N, d) velocity [m/s]; for walls the prescribed wall velocity
    m: np.ndarray                 # (N,) mass [kg per m^(3-d)]
    rho: np.ndarray               # (N,) density [kg/m^d]
    kind: np.ndarray              # (N,) int8: FLUID or WALL
    p: np.ndarray = None          # (N,) pressure [Pa]
    T: np.ndarray = None          # (N,) temperature [K]
    H: np.ndarray = None          # (N,) enthalpy per mass [J/kg], T = H / cp
    k: np.ndarray = None          # (N,) thermal conductivity [W/(m K)]
    cp: np.ndarray = None         # (N,) specific heat [J/(kg K)]
    vv: np.ndarray = None         # (N, d) velocity seen by viscous terms (walls: no-slip ghost velocity)
    aw: np.ndarray = None         # (N, d) prescribed wall acceleration (Adami's g - a_w)
    wn: np.ndarray = None         # (N, d) unit normal of the wall surface nearest a wall particle (0: none given)
    extra: dict = field(default_factory=dict)

    def __getattribute__(self, name):
        # a Simulation's backend may hold the arrays in another (cell) order or on a device:
        # reading a field through this object brings them back first (sph.simulation._host_view)
        if name in _FIELDS:
            sync = object.__getattribute__(self, "__dict__").get("_sync")
            if sync is not None:
                sync()
        return object.__getattribute__(self, name)

    def __getstate__(self):
        state = dict(self.__dict__)
        state.pop("_sync", None)
        return state

    def __post_init__(self):
        self.x = np.ascontiguousarray(self.x, dtype=np.float64)
        n, d = self.x.shape
        if d not in (2, 3):
            raise ValueError(f"particles must be 2D or 3D, got {d}")
        self.v = np.ascontiguousarray(self.v, dtype=np.float64).reshape(n, d)
        self.m = _owned(self.m, n, np.float64)
        self.rho = _owned(self.rho, n, np.float64)
        self.kind = _owned(self.kind, n, np.int8)
        for name in ("p", "T", "H", "k", "cp"):
            a = getattr(self, name)
            setattr(self, name, _owned(0.0 if a is None else a, n, np.float64))
        self.vv = self.v.copy() if self.vv is None else np.ascontiguousarray(self.vv, dtype=np.float64)
        self.aw = np.zeros((n, d)) if self.aw is None else np.ascontiguousarray(self.aw, dtype=np.float64)
        self.wn = np.zeros((n, d)) if self.wn is None else np.ascontiguousarray(self.wn, dtype=np.float64).reshape(n, d)

    @property
    def n(self) -> int:
        return self.x.shape[0]

    @property
    def dim(self) -> int:
        return self.x.shape[1]

    @property
    def fluid(self) -> np.ndarray:
        return self.kind == FLUID

    @property
    def wall(self) -> np.ndarray:
        return self.kind == WALL

    def arrays(self):
        return {f.name: getattr(self, f.name) for f in fields(self) if f.name != "extra"}

    def permute(self, order: np.ndarray) -> None:
        """Reorder every per-particle array in place (used to sort particles by cell)."""
        for name, a in self.arrays().items():
            setattr(self, name, np.ascontiguousarray(a[order]))
        for name, a in self.extra.items():
            if isinstance(a, np.ndarray) and a.shape[:1] == (self.n,):
                self.extra[name] = np.ascontiguousarray(a[order])

    @staticmethod
    def concat(*parts: "Particles") -> "Particles":
        arrays = {name: np.concatenate([getattr(p, name) for p in parts]) for name in parts[0].arrays()}
        return Particles(**arrays)

    def nbytes(self) -> int:
        return sum(a.nbytes for a in self.arrays().values())


_FIELDS = frozenset(f.name for f in fields(Particles))


def lattice(lo, hi, dx: float) -> np.ndarray:
    """Cell-centred square/cubic lattice filling the box [lo, hi]: points lo + (k + 1/2) dx.

    The box extents are rounded to whole multiples of dx (the number of points along
    an axis is round((hi - lo) / dx)), so the particle volumes tile the box exactly.
    """
    lo = np.asarray(lo, dtype=float)
    hi = np.asarray(hi, dtype=float)
    counts = np.maximum(np.rint((hi - lo) / dx).astype(int), 0)
    axes = [lo[k] + (np.arange(counts[k]) + 0.5) * dx for k in range(lo.shape[0])]
    grids = np.meshgrid(*axes, indexing="ij")
    return np.stack([g.ravel() for g in grids], axis=1)
