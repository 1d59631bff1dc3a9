"""SPH verification workbench: a weakly-compressible SPH solver written with Numba.

Numba's on-disk cache is invalidated only when the file defining a function changes,
not when a function it inlines from another module does (the fused passes inline the
terms of ``sph/terms``).  So the cache lives in a folder named by a hash of the solver's
sources: any edit to a term selects a fresh cache instead of silently reusing stale code.
Set NUMBA_CACHE_DIR yourself to override.
"""
from __future__ import annotations

import hashlib
import os
import sys
from pathlib import Path

__version__ = "0.1.0"


def _source_hash() -> str:
    root = Path(__file__).resolve().parent
    h = hashlib.sha1()
    for folder in (root, root.parent / "cases"):
        for p in sorted(folder.rglob("*.py")) if folder.is_dir() else ():
            if folder == root and p.relative_to(root).parts[0] == "gui":
                continue   # the browser GUI (sph/gui) holds no compiled code: editing it keeps the cache
            h.update(p.relative_to(folder.parent).as_posix().encode())
            h.update(p.read_bytes())
    return h.hexdigest()[:12]


if "NUMBA_CACHE_DIR" not in os.environ and "numba" not in sys.modules:
    _base = Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache")) / "sph-workbench" / "numba"
    os.environ["NUMBA_CACHE_DIR"] = str(_base / _source_hash())
