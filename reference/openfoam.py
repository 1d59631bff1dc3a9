"""OpenFOAM side by side: the same scene, written from a case's own Config, run in OpenFOAM
and measured by the case's own functions.

* ``dam-break-2d``: interFoam (VOF, algebraic MULES interface capturing; Weller's
  interFoam as in OpenFOAM's damBreak tutorial), 2D as one cell thick with ``empty``
  front and back.  The tank is the SPH tank (0 <= x <= tank_length, walls to
  WALL_HEIGHT x height, open top: a ``totalPressure`` atmosphere); setFields fills the cells
  whose centres lie in the column 0 <= x <= a, 0 <= y <= height with water.  No surface
  tension by default (the SPH scene has none); walls ``noSlip`` with water's viscosity
  (``slip`` is the SPH's near-free-slip wall).  Measured every output time from the
  alpha.water = 0.5 iso-line: the front is the iso-line's largest x in the connected bulk
  (the same friends-of-friends bulk as SPH, ``cases._dam_break.measure``), h_left its largest
  y within two cells of the left wall; then ``cases._dam_break.compare`` against Koshizuka &
  Oka and Martin & Moyce.
* ``conduction-2d``: laplacianFoam (dT/dt = DT laplacian T, DT = k / (rho cp)), N cells along
  the plate, one across (the field depends on x only), held edge ``fixedValue`` T_left, the
  other edges ``zeroGradient`` (insulated), ``backward`` (second-order) time steps of
  output interval / N, so time and space errors both fall as N^-2.  Profiles at the cell
  centres (i + 1/2) dx, the SPH particle positions, against the same FiPy reference and
  series as SPH (``cases._conduction.reference``, ``reference.analytic.slab_conduction``).

The mesh spacing is the Config's own ``dx`` (or ``n_across`` for the dam break), so an
OpenFOAM run and an SPH run with the same ``--set`` resolve the same spacing.

Adding a scene is one :class:`Scene` entry: a writer ``(cfg, opts) -> FoamCase`` built from
:func:`box_mesh` and :func:`field`, a ``measure(reader, cfg, foam) -> (metrics, series)``,
and the spacing label.

Results follow the ``sph run`` contract (metrics.json, CSV series) with the case name suffixed
``:openfoam``; the solver's log is kept in the case folder and its tail beside the results.
OpenFOAM is found through its etc/bashrc (Debian's ``openfoam`` package puts it in
/usr/share/openfoam/etc/bashrc and its binaries in /usr/bin; ``SPH_OPENFOAM_BASHRC`` points
elsewhere); without it :func:`unavailable_reason` says so in one line.
"""
from __future__ import annotations

import argparse
import dataclasses
import glob
import json
import math
import os
import re
import resource
import shlex
import subprocess
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

import numpy as np

from sph.config import ConfigError, apply_overrides, param, validate

SUFFIX = ":openfoam"
DATA_DIR = Path(__file__).parent / "data" / "openfoam"
BASHRC_CANDIDATES = ("/usr/share/openfoam/etc/bashrc", "/usr/lib/openfoam/openfoam*/etc/bashrc",
                     "/opt/openfoam*/etc/bashrc", "/opt/OpenFOAM-*/etc/bashrc")
LOG_TAIL_LINES = 40
BAR_FORMAT = "{desc}: {percentage:3.0f}%|{bar}| t = {n:.4g}/{total:.4g} s [{elapsed}]"


# ============================================================================ dictionaries
@dataclass(frozen=True)
class Raw:
    """Text written as is (a blockMesh ``hex (...) (...) simpleGrading (...)`` entry)."""
    text: str


@dataclass(frozen=True)
class Named:
    """A named sub-dictionary inside a list: ``name { ... }`` (blockMesh patches, setFields regions)."""
    name: str
    body: dict


def foam_value(v) -> str:
    """One OpenFOAM value: numbers with 12 significant digits, sequences as ``(a b c)``."""
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    if isinstance(v, (float, np.floating)):
        return f"{float(v):.12g}"
    if isinstance(v, Raw):
        return v.text
    if isinstance(v, (tuple, list)):
        return "(" + " ".join(foam_value(x) for x in v) + ")"
    return str(v)


def foam_body(d: dict, indent: int = 0) -> str:
    """A dictionary's entries, ``key value;`` or ``key { ... }``; a list of dictionaries or of
    Raw/Named items is written one item a line between ``(`` and ``)``."""
    pad = "    " * indent
    out = []
    for key, v in d.items():
        if isinstance(v, dict):
            out.append(f"{pad}{key}\n{pad}{{\n{foam_body(v, indent + 1)}{pad}}}\n")
        elif isinstance(v, list) and any(isinstance(x, (Named, Raw, list)) for x in v):
            items = []
            for x in v:
                if isinstance(x, Named):
                    inner = foam_body(x.body, indent + 2)
                    items.append(f"{pad}    {x.name}\n{pad}    {{\n{inner}{pad}    }}\n")
                else:
                    items.append(f"{pad}    {foam_value(x)}\n")
            out.append(f"{pad}{key}\n{pad}(\n{''.join(items)}{pad});\n")
        else:
            out.append(f"{pad}{key:<15s} {foam_value(v)};\n")
    return "".join(out)


def foam_file(cls: str, obj: str, body: dict) -> str:
    """A whole OpenFOAM file: the FoamFile header, then the body."""
    head = {"version": 2.0, "format": "ascii", "class": cls, "object": obj}
    return ("/* written by reference/openfoam.py from the case's Config */\n"
            + foam_body({"FoamFile": head}) + "\n" + foam_body(body))


_TOKEN = re.compile(r'"[^"]*"|[(){};\[\]]|[^\s(){};\[\]]+')


def read_foam(text: str) -> dict:
    """An OpenFOAM dictionary file (ours, or one OpenFOAM wrote, e.g. polyMesh/boundary) as data.

    ``key value;`` -> number, word, or a list of them; ``key { ... }`` -> dict; ``( ... )`` and
    ``[ ... ]`` -> lists, in which ``name { ... }`` becomes ``{name: {...}}``.  A bare top-level
    list with a count (``5 ( ... )``, as in polyMesh/boundary) is stored under its count.
    Enough of the format for checking case files; not a full OpenFOAM parser (no macros).
    """
    text = re.sub(r"/\*.*?\*/", " ", text, flags=re.S)
    text = re.sub(r"//[^\n]*", " ", text)
    toks = _TOKEN.findall(text)
    d, _ = _entries(toks, 0, None)
    return d


def _atom(tok: str):
    try:
        return float(tok)
    except ValueError:
        return tok.strip('"')


def _entries(toks, i, end):
    d = {}
    while i < len(toks) and toks[i] != end:
        key = toks[i].strip('"')
        if i + 1 < len(toks) and toks[i + 1] == "{":
            d[key], i = _entries(toks, i + 2, "}")
            i += 1
            continue
        vals, i = _values(toks, i + 1, (";", end))
        d[key] = vals[0] if len(vals) == 1 else vals
        i += 1 if i < len(toks) and toks[i] == ";" else 0
    return d, i


def _values(toks, i, stops):
    out = []
    while i < len(toks) and toks[i] not in stops:
        t = toks[i]
        if t in "([":
            inner, i = _values(toks, i + 1, (")" if t == "(" else "]",))
            out.append(inner)
            i += 1
        elif i + 1 < len(toks) and toks[i + 1] == "{":
            sub, i = _entries(toks, i + 2, "}")
            out.append({t.strip('"'): sub})
            i += 1
        else:
            out.append(_atom(t))
            i += 1
    return out, i


@dataclass
class FoamCase:
    """An OpenFOAM case as data: ``files`` maps a path inside the case to (class, object, body);
    ``commands`` are run in order in the case folder (the last one is the solver)."""
    solver: str
    files: dict
    commands: list
    end_time: float
    n_cells: int
    info: dict = field(default_factory=dict)

    def render(self) -> dict[str, str]:
        return {path: foam_file(cls, Path(path).name, body) for path, (cls, body) in self.files.items()}

    def write(self, case_dir) -> Path:
        case_dir = Path(case_dir)
        for path, text in self.render().items():
            p = case_dir / path
            p.parent.mkdir(parents=True, exist_ok=True)
            p.write_text(text)
        (case_dir / "case.foam").touch()  # what pyvista's OpenFOAM reader opens
        return case_dir


# Faces of the hex (0 1 2 3 4 5 6 7), vertices 0-3 at z = 0 counter-clockwise from the origin,
# 4-7 above them: each face ordered so that its normal points out of the block.
HEX_FACES = {"x_min": (0, 4, 7, 3), "x_max": (2, 6, 5, 1), "y_min": (1, 5, 4, 0),
             "y_max": (3, 7, 6, 2), "z_min": (0, 3, 2, 1), "z_max": (4, 5, 6, 7)}


def box_mesh(lengths, cells, patches: dict) -> dict:
    """blockMeshDict body of one box [0, Lx] x [0, Ly] x [0, Lz] with (nx, ny, nz) uniform cells.

    ``patches``: name -> (type, [faces of HEX_FACES]); every face must be named once.
    """
    lx, ly, lz = lengths
    named = [f for _, faces in patches.values() for f in faces]
    if sorted(named) != sorted(HEX_FACES):
        raise ValueError(f"box_mesh: patches must name each face of {sorted(HEX_FACES)} once, got {named}")
    verts = [(x, y, z) for z in (0, lz) for x, y in ((0, 0), (lx, 0), (lx, ly), (0, ly))]
    return {"scale": 1.0,
            "vertices": [Raw(foam_value(tuple(float(c) for c in v))) for v in verts],
            "blocks": [Raw(f"hex (0 1 2 3 4 5 6 7) {foam_value(tuple(int(n) for n in cells))} "
                           "simpleGrading (1 1 1)")],
            "edges": [],
            "boundary": [Named(name, {"type": typ, "faces": [Raw(foam_value(HEX_FACES[f])) for f in faces]})
                         for name, (typ, faces) in patches.items()],
            "mergePatchPairs": []}


def field(dimensions: str, internal, boundary: dict) -> dict:
    """Body of a volume field file: dimensions, a uniform internal value, one entry per patch."""
    return {"dimensions": Raw(dimensions), "internalField": Raw(f"uniform {foam_value(internal)}"),
            "boundaryField": boundary}


def uniform(v) -> Raw:
    return Raw(f"uniform {foam_value(v)}")


def control_dict(solver: str, end_time: float, dt: float, write_interval: float, **extra) -> dict:
    """controlDict body: binary writes (the fields are read back, never stored), 10-digit time names."""
    return {"application": solver, "startFrom": "startTime", "startTime": 0, "stopAt": "endTime",
            "endTime": end_time, "deltaT": dt, "writeControl": extra.pop("writeControl", "adjustableRunTime"),
            "writeInterval": write_interval, "purgeWrite": 0, "writeFormat": "binary", "writePrecision": 10,
            "writeCompression": "off", "timeFormat": "general", "timePrecision": 10,
            "runTimeModifiable": "no", **extra}


# ============================================================================ options
@dataclass(frozen=True)
class FoamOptions:
    """OpenFOAM-side settings (``--foam KEY=VALUE``); the scene itself comes from the case's Config."""

    walls: str = param("noSlip", choices=("noSlip", "slip"),
                       help="dam break: wall velocity condition (noSlip with water's viscosity, or slip)")
    sigma: float = param(0.0, nonnegative=True,
                         help="dam break: surface tension [N/m] (0: the SPH scene has none)")
    nu_water: float = param(1e-6, positive=True, help="dam break: water kinematic viscosity [m^2/s]")
    rho_air: float = param(1.0, positive=True, help="dam break: air density [kg/m^3]")
    nu_air: float = param(1.48e-5, positive=True, help="dam break: air kinematic viscosity [m^2/s]")
    max_co: float = param(0.5, positive=True, max=1.0, help="dam break: largest Courant number (adaptive dt)")
    steps_per_output: int = param(0, min=0,
                                  help="conduction: time steps per output interval (0 = cells along x)")

    def check(self) -> None:
        """No cross-field rules."""


# ============================================================================ environment
def find_bashrc() -> str | None:
    """OpenFOAM's etc/bashrc: ``SPH_OPENFOAM_BASHRC`` if set, else the first installed candidate."""
    env = os.environ.get("SPH_OPENFOAM_BASHRC")
    if env is not None:
        return env if os.path.isfile(env) else None
    for pattern in BASHRC_CANDIDATES:
        hits = sorted(glob.glob(pattern))
        if hits:
            return hits[-1]
    return None


def unavailable_reason() -> str | None:
    """None when OpenFOAM can run here, else one line saying why not and how to get it."""
    rc = find_bashrc()
    if rc is None:
        where = os.environ.get("SPH_OPENFOAM_BASHRC") or " or ".join(BASHRC_CANDIDATES[:1])
        return (f"OpenFOAM is not installed (no {where}); install Debian's package with "
                "`make openfoam` or `apt-get install -y openfoam`")
    return None


_ENV_CACHE: dict = {}


def foam_environment() -> dict:
    """The environment after sourcing etc/bashrc (PATH, FOAM_*, WM_*), read once."""
    rc = find_bashrc()
    if rc not in _ENV_CACHE:
        out = subprocess.run(["bash", "-c", f". {shlex.quote(rc)} >/dev/null 2>&1; env -0"],
                             capture_output=True, check=True).stdout
        env = dict(kv.split("=", 1) for kv in out.decode().split("\0") if "=" in kv)
        _ENV_CACHE[rc] = env
    return dict(_ENV_CACHE[rc])


def openfoam_version() -> str:
    """``v1912 (Debian openfoam 1912.200626-1+b1)``: the project version and, when known, the package's."""
    env = foam_environment()
    ver = env.get("WM_PROJECT_VERSION", "unknown")
    try:
        pkg = subprocess.run(["dpkg-query", "-W", "-f=${Version}", "openfoam"], capture_output=True,
                             text=True).stdout.strip()
    except OSError:
        pkg = ""
    return f"{ver} (Debian openfoam {pkg})" if pkg else ver


_TIME_LINE = re.compile(r"^Time = ([0-9.eE+-]+)\s*$")


def _children_cpu_s() -> float:
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def run_tool(argv: list, case_dir: Path, env: dict, end_time: float | None = None,
             progress: bool = True) -> tuple[int, float, float, int]:
    """Run one OpenFOAM command in ``case_dir``, its output kept in ``log.<command>``.

    With ``end_time`` (the solver) a progress line follows the ``Time = t`` lines it prints.
    Returns (exit code, wall time [s], CPU time [s], number of time steps seen).  The CPU time
    is what a quiet core would take; on a shared machine the wall time is longer.
    """
    from tqdm import tqdm

    log = case_dir / f"log.{argv[0]}"
    cpu0 = _children_cpu_s()
    t0 = time.perf_counter()
    steps = 0
    bar = tqdm(total=end_time, unit="s", desc=argv[0], disable=not progress or end_time is None,
               leave=False, bar_format=BAR_FORMAT)
    with open(log, "w") as fh:
        proc = subprocess.Popen(argv, cwd=case_dir, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                text=True, bufsize=1)
        for line in proc.stdout:
            fh.write(line)
            m = _TIME_LINE.match(line)
            if m:
                steps += 1
                bar.n = min(float(m.group(1)), end_time or 0.0)
                bar.refresh()
        rc = proc.wait()
    bar.close()
    return rc, time.perf_counter() - t0, _children_cpu_s() - cpu0, steps


def log_tail(path: Path, n: int = LOG_TAIL_LINES) -> str:
    lines = Path(path).read_text(errors="replace").splitlines() if Path(path).exists() else []
    return "\n".join(lines[-n:]) + "\n"


def fatal_reason(path: Path) -> str:
    """The first line after OpenFOAM's ``FOAM FATAL`` banner, or the log's last line."""
    lines = [x.strip() for x in Path(path).read_text(errors="replace").splitlines() if x.strip()]
    for i, x in enumerate(lines):
        if "FOAM FATAL" in x:
            return " ".join(lines[i:i + 3])
    return lines[-1] if lines else "no output"


# ============================================================================ reading back
def open_reader(case_dir: Path):
    """pyvista's OpenFOAM reader on the case, cell data also interpolated to points."""
    import pyvista as pv

    reader = pv.POpenFOAMReader(str(Path(case_dir) / "case.foam"))
    reader.cell_to_point_creation = True      # the iso-line is drawn on point data
    return reader


def internal_mesh(reader, t: float):
    reader.set_active_time_value(t)
    return reader.read()["internalMesh"]


# ============================================================================ dam break
def dam_break_case(cfg, opts: FoamOptions) -> FoamCase:
    """interFoam case of the SPH tank (resolved DamBreakConfig ``cfg``): mesh spacing cfg.dx."""
    from cases._dam_break import WALL_HEIGHT

    dx = cfg.dx
    top = WALL_HEIGHT * cfg.height
    nx, ny = round(cfg.tank_length / dx), math.ceil(top / dx - 1e-9)
    patches = {"leftWall": ("wall", ["x_min"]), "rightWall": ("wall", ["x_max"]),
               "lowerWall": ("wall", ["y_min"]), "atmosphere": ("patch", ["y_max"]),
               "frontAndBack": ("empty", ["z_min", "z_max"])}
    walls = ("leftWall", "rightWall", "lowerWall")
    wall_u = {"type": "noSlip"} if opts.walls == "noSlip" else {"type": "slip"}
    u = field("[0 1 -1 0 0 0 0]", (0.0, 0.0, 0.0),
              {**{w: dict(wall_u) for w in walls},
               "atmosphere": {"type": "pressureInletOutletVelocity", "value": uniform((0.0, 0.0, 0.0))},
               "frontAndBack": {"type": "empty"}})
    p_rgh = field("[1 -1 -2 0 0 0 0]", 0.0,
                  {**{w: {"type": "fixedFluxPressure", "value": uniform(0.0)} for w in walls},
                   "atmosphere": {"type": "totalPressure", "p0": uniform(0.0)},
                   "frontAndBack": {"type": "empty"}})
    alpha = field("[0 0 0 0 0 0 0]", 0.0,
                  {**{w: {"type": "zeroGradient"} for w in walls},
                   "atmosphere": {"type": "inletOutlet", "inletValue": uniform(0.0), "value": uniform(0.0)},
                   "frontAndBack": {"type": "empty"}})
    # cell centres lie half a cell inside the column's edges (dx divides a and height), so
    # the box selects exactly the a/dx x height/dx cells the SPH lattice fills
    set_fields = {"defaultFieldValues": [Raw("volScalarFieldValue alpha.water 0")],
                  "regions": [Named("boxToCell", {
                      "box": Raw(f"{foam_value((0.0, 0.0, -1.0))} {foam_value((cfg.a, cfg.height, 1.0))}"),
                      "fieldValues": [Raw("volScalarFieldValue alpha.water 1")]})]}
    transport = {"phases": Raw("(water air)"),
                 "water": {"transportModel": "Newtonian", "nu": opts.nu_water, "rho": cfg.rho0},
                 "air": {"transportModel": "Newtonian", "nu": opts.nu_air, "rho": opts.rho_air},
                 "sigma": opts.sigma}
    v_scale = math.sqrt(2.0 * cfg.g * cfg.height)          # free-fall speed from the column top
    control = control_dict("interFoam", cfg.t_end, 0.1 * opts.max_co * dx / v_scale, cfg.output_every,
                           adjustTimeStep="yes", maxCo=opts.max_co, maxAlphaCo=opts.max_co, maxDeltaT=1.0)
    schemes = {"ddtSchemes": {"default": "Euler"}, "gradSchemes": {"default": "Gauss linear"},
               "divSchemes": {"div(rhoPhi,U)": "Gauss linearUpwind grad(U)",
                              "div(phi,alpha)": "Gauss vanLeer",
                              "div(phirb,alpha)": "Gauss linear",
                              "div(((rho*nuEff)*dev2(T(grad(U)))))": "Gauss linear"},
               "laplacianSchemes": {"default": "Gauss linear corrected"},
               "interpolationSchemes": {"default": "linear"}, "snGradSchemes": {"default": "corrected"}}
    solution = {"solvers": {
        '"alpha.water.*"': {"nAlphaCorr": 2, "nAlphaSubCycles": 1, "cAlpha": 1, "MULESCorr": "yes",
                            "nLimiterIter": 5, "solver": "smoothSolver", "smoother": "symGaussSeidel",
                            "tolerance": 1e-8, "relTol": 0},
        '"pcorr.*"': {"solver": "PCG", "preconditioner": "DIC", "tolerance": 1e-5, "relTol": 0},
        "p_rgh": {"solver": "PCG", "preconditioner": "DIC", "tolerance": 1e-7, "relTol": 0.05},
        "p_rghFinal": {"solver": "PCG", "preconditioner": "DIC", "tolerance": 1e-7, "relTol": 0},
        "U": {"solver": "smoothSolver", "smoother": "symGaussSeidel", "tolerance": 1e-6, "relTol": 0}},
        "PIMPLE": {"momentumPredictor": "no", "nOuterCorrectors": 1, "nCorrectors": 3,
                   "nNonOrthogonalCorrectors": 0}}
    mesh = box_mesh((cfg.tank_length, top, dx), (nx, ny, 1), patches)
    files = {"system/blockMeshDict": ("dictionary", mesh),
             "system/setFieldsDict": ("dictionary", set_fields),
             "system/controlDict": ("dictionary", control),
             "system/fvSchemes": ("dictionary", schemes),
             "system/fvSolution": ("dictionary", solution),
             "constant/transportProperties": ("dictionary", transport),
             "constant/turbulenceProperties": ("dictionary", {"simulationType": "laminar"}),
             "constant/g": ("uniformDimensionedVectorField",
                            {"dimensions": Raw("[0 1 -2 0 0 0 0]"), "value": (0.0, -cfg.g, 0.0)}),
             "0/U": ("volVectorField", u), "0/p_rgh": ("volScalarField", p_rgh),
             "0/alpha.water": ("volScalarField", alpha)}
    return FoamCase("interFoam", files, [["blockMesh"], ["setFields"], ["interFoam"]], cfg.t_end, nx * ny,
                    info={"thickness": dx, "walls": opts.walls})


def iso_line_points(mesh, value: float = 0.5) -> np.ndarray:
    """(x, y) of the alpha.water = value iso-surface of the one-cell-thick mesh (its two faces
    z = 0 and z = dx give the same line)."""
    iso = mesh.contour([value], scalars="alpha.water")
    if iso.n_points == 0:
        return np.zeros((0, 2))
    return np.unique(np.round(np.asarray(iso.points)[:, :2], 12), axis=0)


def measure_iso(points: np.ndarray, dx: float) -> dict:
    """x_front, x_front_max, h_left of an iso-line with the SPH case's own ``measure``.

    ``measure`` takes particle centres and adds half a spacing (a particle stands for its
    cell); an iso-line already is the surface, so that half spacing is taken back.
    """
    from cases._dam_break import measure

    m = measure(points, dx, 2)
    return {k: (v - 0.5 * dx if v > 0 else v) for k, v in m.items()}


def measure_dam_break(reader, cfg, foam: FoamCase) -> tuple[dict, dict]:
    import pandas as pd

    from cases._dam_break import compare

    rows = []
    vol0 = None
    for t in reader.time_values:
        mesh = internal_mesh(reader, t)
        alpha = np.asarray(mesh.cell_data["alpha.water"])
        vol = np.asarray(mesh.compute_cell_sizes(length=False, area=False)["Volume"])
        water = float(np.dot(alpha, vol)) / foam.info["thickness"]     # per metre of depth [m^2]
        vol0 = water if vol0 is None else vol0
        rows.append({"t": float(t), **measure_iso(iso_line_points(mesh), cfg.dx), "water_area": water})
    front = pd.DataFrame(rows, columns=["t", "x_front", "h_left", "x_front_max", "water_area"])
    hit = front.x_front.to_numpy() >= cfg.tank_length - cfg.dx
    s = math.sqrt(2.0 * cfg.g / cfg.a)
    T_wall = float(front.t[hit].iloc[0]) * s if hit.any() else math.inf
    metrics = {"water_area_initial": vol0, "water_area_column": cfg.a * cfg.height,
               "water_area_drift": float(np.max(np.abs(front.water_area - vol0)) / vol0),
               "T_end": float(front.t.iloc[-1]) * s if len(front) else math.nan,
               "T_front_at_far_wall": T_wall if math.isfinite(T_wall) else -1.0}
    if len(front) > 1 and abs(cfg.height / (2.0 * cfg.a) - 1.0) < 1e-9:
        metrics.update(compare(front, cfg.a, cfg.g, T_wall))
    return metrics, {"front.csv": front}


# ============================================================================ conduction
def conduction_case(cfg, opts: FoamOptions) -> FoamCase:
    """laplacianFoam case of the plate (ConductionConfig ``cfg``): cfg.n_columns cells along x."""
    n, dx = cfg.n_columns, cfg.spacing
    patches = {"heated": ("patch", ["x_min"]), "insulatedEnd": ("patch", ["x_max"]),
               "sides": ("patch", ["y_min", "y_max"]), "frontAndBack": ("empty", ["z_min", "z_max"])}
    temp = field("[0 0 0 1 0 0 0]", cfg.T_init,
                 {"heated": {"type": "fixedValue", "value": uniform(cfg.T_left)},
                  "insulatedEnd": {"type": "zeroGradient"}, "sides": {"type": "zeroGradient"},
                  "frontAndBack": {"type": "empty"}})
    steps = opts.steps_per_output or n
    dt = cfg.output_interval / steps
    control = control_dict("laplacianFoam", cfg.end_time, dt, steps, writeControl="timeStep")
    schemes = {"ddtSchemes": {"default": "backward"}, "gradSchemes": {"default": "Gauss linear"},
               "divSchemes": {"default": "none"}, "laplacianSchemes": {"default": "Gauss linear corrected"},
               "interpolationSchemes": {"default": "linear"}, "snGradSchemes": {"default": "corrected"}}
    solution = {"solvers": {"T": {"solver": "PCG", "preconditioner": "DIC", "tolerance": 1e-12, "relTol": 0}},
                "SIMPLE": {"nNonOrthogonalCorrectors": 0}}
    files = {"system/blockMeshDict": ("dictionary", box_mesh((n * dx, dx, dx), (n, 1, 1), patches)),
             "system/controlDict": ("dictionary", control),
             "system/fvSchemes": ("dictionary", schemes),
             "system/fvSolution": ("dictionary", solution),
             "constant/transportProperties": ("dictionary", {"DT": Raw(
                 f"DT [0 2 -1 0 0 0 0] {foam_value(cfg.k / (cfg.rho * cfg.cp))}")}),
             "0/T": ("volScalarField", temp)}
    return FoamCase("laplacianFoam", files, [["blockMesh"], ["laplacianFoam"]], cfg.end_time, n,
                    info={"dt": dt, "steps_per_output": steps})


def measure_conduction(reader, cfg, foam: FoamCase) -> tuple[dict, dict]:
    import pandas as pd

    from cases._conduction import reference
    from reference.analytic import slab_conduction

    times, profiles = [], []
    x = None
    for t in reader.time_values:
        if t <= 0:
            continue
        mesh = internal_mesh(reader, t)
        xc = np.asarray(mesh.cell_centers().points)[:, 0]
        order = np.argsort(xc)
        x = xc[order]
        times.append(float(t))
        profiles.append(np.asarray(mesh.cell_data["T"])[order])
    t = np.array(times)
    T = np.array(profiles)
    T_ref, _ = reference(cfg, x, t)
    alpha = cfg.k / (cfg.rho * cfg.cp)
    tt, xx = np.repeat(t, x.size), np.tile(x, t.size)
    T_series = slab_conduction(xx, tt, cfg.T_left, cfg.T_init, cfg.length, alpha)
    # column names follow the case's contract: T_sph holds the computed (here OpenFOAM's) T
    prof = pd.DataFrame({"t": tt, "x": xx, "T_sph": T.ravel(), "T_ref": T_ref.ravel(), "T_series": T_series})
    e, es = T - T_ref, T - T_series.reshape(T.shape)
    metrics = {"n_columns": int(x.size), "n_outputs": int(t.size), "dt": foam.info["dt"],
               "max_abs_error_K": float(np.max(np.abs(e))), "l2_error_K": float(np.sqrt(np.mean(e * e))),
               "max_abs_error_series_K": float(np.max(np.abs(es))),
               "l2_error_series_K": float(np.sqrt(np.mean(es * es))), "t_first_output_s": float(t[0])}
    errors = pd.DataFrame({"t": t, "max_abs_error_K": np.max(np.abs(e), axis=1),
                           "l2_error_K": np.sqrt(np.mean(e * e, axis=1)),
                           "max_abs_error_series_K": np.max(np.abs(es), axis=1)})
    return metrics, {"profiles.csv": prof, "errors.csv": errors}


# ============================================================================ registry
@dataclass(frozen=True)
class Scene:
    """What OpenFOAM needs of one case: its writer, its measurement and the name of a spacing."""
    write: Callable
    measure: Callable
    resolve: Callable          # the case Config -> the config the writer reads
    label: Callable            # resolved config -> spacing folder name, e.g. "a_over_20"
    spacing: Callable          # resolved config -> mesh spacing [m]
    # work the SPH case does besides SPH (its reference solve), done untimed before the SPH run
    # so that a cache serves it and the SPH cost is SPH's alone
    sph_untimed: Callable | None = None


def _prime_conduction_reference(cfg) -> None:
    """The FiPy solution at exactly the output times ``Simulation.run`` lands on (t = 0, every
    interval, t_end), cached by ``cases._conduction.reference``."""
    from cases._conduction import reference

    x = (np.arange(cfg.n_columns) + 0.5) * cfg.spacing
    reference(cfg, x, np.r_[0.0, cfg.output_times()])


SCENES = {
    "dam-break-2d": Scene(dam_break_case, measure_dam_break, lambda c: c.resolved(),
                          lambda r: f"a_over_{round(r.a / r.dx)}", lambda r: r.dx),
    "conduction-2d": Scene(conduction_case, measure_conduction, lambda c: c,
                           lambda r: f"length_over_{r.n_columns}", lambda r: r.spacing,
                           sph_untimed=_prime_conduction_reference),
}


def supported() -> list[str]:
    return sorted(SCENES)


def build(case: str, sets=(), foam_sets=(), spacing: float | None = None):
    """(case module, resolved config, FoamOptions, FoamCase), validated before anything runs."""
    from cases import get_case

    if case not in SCENES:
        raise ConfigError(f"no OpenFOAM scene for case {case!r}; supported: {', '.join(supported())}")
    mod = get_case(case)
    sets = list(sets) + ([f"dx={spacing!r}"] if spacing else [])
    cfg = apply_overrides(mod.Config(), sets, case)
    validate(cfg)
    opts = apply_overrides(FoamOptions(), foam_sets, f"{case} (--foam)")
    validate(opts)
    scene = SCENES[case]
    rcfg = scene.resolve(cfg)
    return mod, rcfg, opts, scene.write(rcfg, opts)


def run_case(case: str, sets=(), foam_sets=(), spacing=None, out_dir=None, progress: bool = True,
             command: str = ""):
    """Write, run and measure one OpenFOAM case; returns a CaseResult named ``case:openfoam``.

    ``out_dir`` receives metrics.json, the CSV series, log_tail.txt and provenance.json; the
    OpenFOAM case itself (mesh, fields, full logs) lives in ``out_dir/case``.
    """
    from sph.case import CaseResult, config_params
    from sph.io import write_json

    mod, cfg, opts, foam = build(case, sets, foam_sets, spacing)
    reason = unavailable_reason()
    if reason:
        raise ConfigError(reason)
    scene = SCENES[case]
    out_dir = Path(out_dir or Path("out") / f"{case}-openfoam" / scene.label(cfg))
    case_dir = out_dir / "case"
    if case_dir.exists():
        import shutil

        shutil.rmtree(case_dir)
    foam.write(case_dir)
    env = foam_environment()
    t_all, cpu_all, status, why, n_steps, solver_s = 0.0, 0.0, "ok", None, 0, 0.0
    for argv in foam.commands:
        is_solver = argv[0] == foam.solver
        rc, wall, cpu, steps = run_tool(argv, case_dir, env, foam.end_time if is_solver else None, progress)
        t_all += wall
        cpu_all += cpu
        if is_solver:
            n_steps, solver_s = steps, wall
        if rc != 0:
            status, why = ("diverged" if is_solver else "error"), f"{argv[0]} exit {rc}: " \
                f"{fatal_reason(case_dir / f'log.{argv[0]}')}"
            break
    t_read = time.perf_counter()
    metrics, series = scene.measure(open_reader(case_dir), cfg, foam) if status == "ok" else ({}, {})
    metrics.update(n_cells=foam.n_cells, spacing=scene.spacing(cfg), cpu_time_s=cpu_all,
                   solver_wall_time_s=solver_s, readback_s=time.perf_counter() - t_read)
    params = config_params(cfg, **{f"foam_{k}": v for k, v in dataclasses.asdict(opts).items()})
    res = CaseResult(mod.NAME + SUFFIX, status, params, foam.n_cells, n_steps, t_all, metrics, series, why,
                     backend="openfoam")
    res.write(out_dir)
    (out_dir / "log_tail.txt").write_text(log_tail(case_dir / f"log.{foam.solver}"))
    write_json(out_dir / "provenance.json", {
        "openfoam_version": openfoam_version(), "solver": foam.solver,
        "tools": [" ".join(a) for a in foam.commands], "command": command,
        "date_utc": time.strftime("%Y-%m-%d %H:%M:%S", time.gmtime()), "cpu_count": os.cpu_count(),
        "note": "serial run on a machine shared with other jobs; wall times are under load"})
    return res


# ============================================================================ stored results
def stored_runs(case: str, root: Path = DATA_DIR) -> list[dict]:
    """Stored runs of one case, coarse to fine: dicts with the label, the OpenFOAM metrics
    and series, and the SPH run stored beside it (``sph/``) when there is one."""
    out = []
    for d in sorted((root / case).glob("*/metrics.json")):
        d = d.parent
        run = {"label": d.name, "openfoam": _load_run(d)}
        prov = d / "provenance.json"
        run["provenance"] = json.loads(prov.read_text()) if prov.exists() else {}
        if (d / "sph" / "metrics.json").exists():
            run["sph"] = _load_run(d / "sph")
        out.append(run)
    return sorted(out, key=lambda r: -r["openfoam"]["metrics"].get("spacing", 0.0))


def _load_run(d: Path) -> dict:
    import pandas as pd

    return {"metrics": json.loads((d / "metrics.json").read_text()),
            "series": {p.name: pd.read_csv(p) for p in sorted(d.glob("*.csv"))}}


def run_sph_beside(case: str, sets, spacing, out_dir: Path, progress: bool = True):
    """The SPH run of the same Config (same --set, same spacing) into ``out_dir/sph``."""
    from cases import get_case

    mod = get_case(case)
    sets = list(sets) + ([f"dx={spacing!r}"] if spacing else [])
    cfg = apply_overrides(mod.Config(), sets, case)
    validate(cfg)
    # a few steps of the same scene first, untimed: the wall time then excludes Numba's
    # compilation (or cache load), as `sph bench` does, and compares with OpenFOAM's run alone
    mod.run(dataclasses.replace(cfg, t_end=1e-4, output_every=1e-4), progress=False)
    if SCENES[case].sph_untimed is not None:
        SCENES[case].sph_untimed(cfg)
    cpu0 = time.process_time()    # NUMBA_NUM_THREADS=1: the process's CPU time is the run's
    res = mod.run(cfg, out_dir=out_dir / "sph", progress=progress)
    res.metrics["cpu_time_s"] = time.process_time() - cpu0
    res.write(out_dir / "sph")
    return res


# ============================================================================ command line
def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("case", help=f"one of: {', '.join(supported())}")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                   help="a parameter of the case's Config (as for `sph run`); dx/n_across: the mesh spacing")
    p.add_argument("--foam", action="append", default=[], metavar="KEY=VALUE",
                   help="an OpenFOAM-side option: "
                   + ", ".join(f.name for f in dataclasses.fields(FoamOptions)))
    p.add_argument("--spacing", type=float, metavar="DX", help="mesh spacing [m] (the same as --set dx=DX)")
    p.add_argument("--out", metavar="DIR", help="results folder (default out/CASE-openfoam/SPACING)")
    p.add_argument("--store", action="store_true",
                   help="write into reference/data/openfoam/CASE/SPACING (the report's stored results)")
    p.add_argument("--with-sph", action="store_true", help="also run SPH on the same Config into DIR/sph")
    p.add_argument("--sph-only", action="store_true",
                   help="only the SPH run into DIR/sph (no OpenFOAM needed): refreshes the stored SPH side")
    p.add_argument("--no-progress", action="store_true", help="no progress line")


def main_args(args) -> int:
    """`sph openfoam` / `python -m reference.openfoam`: exit 0 ok, 2 bad input or no OpenFOAM, 3 failed."""
    import shutil

    try:
        _, cfg, _, _ = build(args.case, args.set, args.foam, args.spacing)
        reason = None if args.sph_only else unavailable_reason()
        if reason:
            raise ConfigError(reason)
    except ConfigError as e:
        print(f"sph: error: {e}", file=sys.stderr)
        return 2
    label = SCENES[args.case].label(cfg)
    out = Path(args.out) if args.out else (DATA_DIR / args.case / label if args.store
                                          else Path("out") / f"{args.case}-openfoam" / label)
    if args.sph_only:
        return _sph_beside_cli(args, out)
    work = out if not args.store else Path("out") / f"{args.case}-openfoam" / label
    argv = ["sph", "openfoam", args.case] + [f"--set {s}" for s in args.set] + \
        [f"--foam {s}" for s in args.foam] + ([f"--spacing {args.spacing!r}"] if args.spacing else []) + \
        (["--store"] if args.store else []) + (["--with-sph"] if args.with_sph else [])
    res = run_case(args.case, args.set, args.foam, args.spacing, work, not args.no_progress, " ".join(argv))
    if args.store:  # small files only: no case folder, no field dumps
        out.mkdir(parents=True, exist_ok=True)
        for p in work.iterdir():
            if p.is_file():
                shutil.copy2(p, out / p.name)
    print(f"{res.case}: {res.status}, {res.n_particles} cells, {res.n_steps} steps, {res.wall_time_s:.1f} s "
          f"-> {out / 'metrics.json'}")
    if res.status != "ok":
        print(f"sph: {res.reason}", file=sys.stderr)
        return 3
    for k, v in res.metrics.items():
        if isinstance(v, float):
            print(f"  {k:30s} {v:.6g}")
    if args.with_sph:
        return _sph_beside_cli(args, out)
    return 0


def _sph_beside_cli(args, out: Path) -> int:
    s = run_sph_beside(args.case, args.set, args.spacing, out, not args.no_progress)
    print(f"{s.case} (SPH): {s.status}, {s.n_particles} particles, {s.wall_time_s:.1f} s -> {out / 'sph'}")
    return 0 if s.status == "ok" else 3


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m reference.openfoam", description=__doc__.splitlines()[0])
    add_arguments(p)
    return main_args(p.parse_args(argv))


if __name__ == "__main__":
    sys.exit(main())
