"""Physics terms, one small module per term.

Each term is a pure per-pair (or per-particle) scalar function compiled with
``@njit(inline="always")``: it takes scalars, returns the pair's contribution and
has no mode flags inside.  The pass loops in :mod:`sph.passes` fuse the terms a
scene selects into one neighbour loop; the plain Python function of each term
(``term.py_func``) is what a GPU backend compiles, so the physics exists once.

Notation: x_ij = x_i - x_j, r = |x_ij|, grad_i W_ij = F_ij x_ij with
F_ij = |grad W|/r (negative), V_j = m_j / rho_j.
"""
