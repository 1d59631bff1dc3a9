"""Browser GUI (``sph gui``): set up, run and post-process cases; trame (Vuetify 3) + pyvista.

:mod:`sph.gui.model` holds what the page shows, computed without web code (form, validation,
uploads, metrics table, safe paths); :mod:`sph.gui.runner` the queue of ``sph run``
subprocesses; :mod:`sph.gui.figures` the pictures; :mod:`sph.gui.app` the page and the server.
"""
from __future__ import annotations


def serve(port: int = 8765, runs_dir="out/gui", open_browser: bool = True, report_dir="reports/build") -> int:
    import sys

    try:
        import trame  # noqa: F401
        import trame_vuetify  # noqa: F401
    except ImportError as e:
        print(f"sph: error: sph gui needs trame and trame-vuetify ({e.name} is missing): "
              "pip install -e '.[gui]'", file=sys.stderr)
        return 2
    from .app import serve as _serve

    return _serve(port, runs_dir, open_browser, report_dir)
