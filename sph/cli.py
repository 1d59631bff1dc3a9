"""Command line: ``sph cases | run | verify | bench`` (also ``python -m sph``).

Exit codes: 0 ok; 1 a verification bound broken (verify); 2 bad input (one line, before
any computing); 3 the run diverged (metrics.json is still written).
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

EXIT_OK, EXIT_THRESHOLD, EXIT_BAD_INPUT, EXIT_DIVERGED = 0, 1, 2, 3


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, exit 2 (argparse prints usage otherwise)
        self.exit(EXIT_BAD_INPUT, f"sph: error: {message}\n")


def _fail(msg: str) -> int:
    print(f"sph: error: {msg}", file=sys.stderr)
    return EXIT_BAD_INPUT


def build_config(case_name: str, sets, quick: bool):
    """Resolve and validate a case's config (raises ConfigError)."""
    from cases import get_case
    from sph.config import apply_overrides, validate

    mod = get_case(case_name)
    cfg = mod.Config.quick() if quick else mod.Config()
    cfg = apply_overrides(cfg, sets, case_name)
    validate(cfg)
    return mod, cfg


def cmd_cases(args) -> int:
    from cases import case_names, get_case
    from sph.config import describe

    for name in case_names():
        mod = get_case(name)
        print(f"{name:24s} {getattr(mod, 'DESCRIPTION', '')}")
        if args.verbose:
            for pname, ptype, default, help_ in describe(mod.Config):
                print(f"    {pname:16s} {ptype:12s} default {default!r:12}  {help_}")
    return EXIT_OK


def cmd_run(args) -> int:
    from sph.config import ConfigError

    try:
        mod, cfg = build_config(args.case, args.set, args.quick)
    except ConfigError as e:
        return _fail(str(e))
    if args.backend == "cuda":
        from sph.cuda import unavailable_reason
        from sph.simulation import set_default_backend

        reason = unavailable_reason()
        if reason:
            return _fail(f"--backend cuda: {reason}")
        set_default_backend("cuda")
    out = Path(args.out) if args.out else Path("out") / args.case
    res = mod.run(cfg, out_dir=out, vtk=args.vtk, progress=not args.no_progress)
    res.write(out)
    if args.vtk and res.status == "ok" and not args.no_render:
        try:
            from sph.render import render_case_media

            render_case_media(out)
        except Exception as e:  # noqa: BLE001 - pictures are a convenience, never a failure
            print(f"sph: note: could not render pictures: {e}", file=sys.stderr)
    print(f"{args.case}: {res.status}, {res.n_particles} particles, {res.n_steps} steps, "
          f"{res.wall_time_s:.1f} s -> {out / 'metrics.json'}")
    if res.status != "ok":
        print(f"sph: {res.reason}", file=sys.stderr)
        return EXIT_DIVERGED
    for k, v in res.metrics.items():
        if isinstance(v, float):
            print(f"  {k:30s} {v:.6g}")
    return EXIT_OK


def cmd_verify(args) -> int:
    from reports.build import verify

    cases = [c.strip() for c in args.cases.split(",")] if args.cases else None
    return verify(out_dir=Path(args.out), quick=args.quick, cases=cases, jobs=args.jobs,
                  thresholds=args.thresholds, sweeps=not args.no_sweeps, maps=not args.no_maps)


def cmd_bench(args) -> int:
    from sph.bench import main as bench_main

    return bench_main(args)


# ---- sph openfoam (issue 19): a case's scene run in OpenFOAM, see reference/openfoam.py
def cmd_openfoam(args) -> int:
    from reference.openfoam import main_args

    return main_args(args)


def _add_openfoam(sub) -> None:
    from reference.openfoam import add_arguments

    o = sub.add_parser("openfoam", help="run a case's scene in OpenFOAM (interFoam, laplacianFoam)")
    add_arguments(o)
    o.set_defaults(func=cmd_openfoam)
# ---- end sph openfoam


def make_parser() -> argparse.ArgumentParser:
    p = _Parser(prog="sph", description="SPH verification workbench")
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)

    c = sub.add_parser("cases", help="list the cases, one line each")
    c.add_argument("-v", "--verbose", action="store_true", help="also list each case's parameters")
    c.set_defaults(func=cmd_cases)

    r = sub.add_parser("run", help="run one case and write DIR/metrics.json")
    r.add_argument("case")
    r.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="override a parameter")
    r.add_argument("--quick", action="store_true", help="the coarse CI configuration")
    r.add_argument("--out", metavar="DIR", help="output folder (default out/CASE)")
    r.add_argument("--vtk", action="store_true", help="write VTK frames (.vtp + .pvd) and pictures")
    r.add_argument("--no-render", action="store_true", help="with --vtk: skip the PNG/GIF pictures")
    r.add_argument("--no-progress", action="store_true", help="no progress bar")
    r.add_argument("--backend", default="cpu", choices=("cpu", "cuda"),
                   help="where the passes run (cuda: numba-cuda kernels of the same row functions)")
    r.set_defaults(func=cmd_run)

    v = sub.add_parser("verify", help="run every case, write the report, check thresholds")
    v.add_argument("--quick", action="store_true", help="quick subset (coarse spacings)")
    v.add_argument("--out", default="reports/build", metavar="DIR")
    v.add_argument("--cases", metavar="A,B", help="only these cases")
    v.add_argument("--jobs", type=int, default=0, help="parallel processes (default: cores)")
    v.add_argument("--thresholds", metavar="FILE", help="thresholds file (default reports/thresholds.toml)")
    v.add_argument("--no-sweeps", action="store_true", help="skip the accuracy-against-cost sweeps")
    v.add_argument("--no-maps", action="store_true", help="skip the stability maps")
    v.set_defaults(func=cmd_verify)

    b = sub.add_parser("bench", help="particle-steps per second, compile time excluded")
    b.add_argument("--case", default="dam-break-2d", choices=("dam-break-2d", "dam-break-3d"))
    b.add_argument("--particles", type=int, default=100_000)
    b.add_argument("--steps", type=int, default=100)
    b.add_argument("--threads", type=int, default=0, help="Numba threads (default: all cores)")
    b.add_argument("--backend", default="cpu", choices=("cpu", "cuda"))
    b.add_argument("--integrator", default="kdk", choices=("kdk", "pec"),
                   help="kdk (the cases' default, 2 neighbour passes a step) or pec (1 fused pass)")
    b.add_argument("--json", action="store_true", help="print one JSON object")
    b.add_argument("--scaling", action="store_true", help="also sweep N over 1e4..1e6 and threads 1..max")
    b.set_defaults(func=cmd_bench)
    _add_openfoam(sub)
    return p


def main(argv=None) -> int:
    args = make_parser().parse_args(argv)
    return int(args.func(args) or 0)


if __name__ == "__main__":
    sys.exit(main())
