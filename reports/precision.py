"""float32 storage against float64 (issue 12, item 4): the dam-break front and the hydrostatic
pressure slope of the quick configurations run twice, ``--precision float64`` (the default) and
``--precision float32`` (x, v, rho, p stored in float32; pair sums, rates, reductions and the
force, drho/dt and enthalpy arrays stay float64, see sph.simulation).

Figures: ``front_rel_diff`` = max over T = 1, 2, 2.5 of |Z32 - Z64| / Z64 (dam-break-2d front
positions Z_front_T*), ``front_error_shift`` = |front_rel_error_ko(32) - front_rel_error_ko(64)|
(the change of the error against Koshizuka & Oka), ``slope_rel_diff`` = |dpdz32 - dpdz64| / dpdz64
and ``slope_error_shift`` = |rel_error_slope(32) - rel_error_slope(64)| (hydrostatic-bowl).
Bounds: ``dam-break-2d/float32`` and ``hydrostatic-bowl/float32`` in reports/thresholds.toml,
read by the report section (:func:`section`) and tests/test_cuda.py::test_float32_storage.
"""
from __future__ import annotations

import dataclasses
import html

FRONTS = ("Z_front_T1", "Z_front_T2", "Z_front_T2_5")


def _run(name: str, precision: str) -> dict:
    from cases import get_case
    from sph.simulation import set_default_precision

    mod = get_case(name)
    set_default_precision(precision)
    try:
        r = mod.run(dataclasses.replace(mod.Config.quick()), progress=False)
    finally:
        set_default_precision(None)
    return dict(r.metrics, status=r.status)


#: the report's tasks (reports/build.py runs them beside the cases' runs): label -> (function, args)
TASKS = {f"{name}/{prec}": ("_run", (name, prec)) for name in ("dam-break-2d", "hydrostatic-bowl")
         for prec in ("float64", "float32")}


def compare(runs: dict | None = None) -> dict:
    """{pseudo-case: {figure: value}} of the four quick runs (about 1.5 min on one core), from ``runs``
    ({label of :data:`TASKS`: what :func:`_run` returned}) or, when None, run here."""
    runs = runs or {label: _run(*args) for label, (_, args) in TASKS.items()}
    d64, d32 = runs["dam-break-2d/float64"], runs["dam-break-2d/float32"]
    h64, h32 = runs["hydrostatic-bowl/float64"], runs["hydrostatic-bowl/float32"]
    ok = float(all(r["status"] == "ok" for r in (d64, d32, h64, h32)))
    return {
        "dam-break-2d/float32": {
            "status_ok": ok,
            "front_rel_diff": max(abs(d32[k] - d64[k]) / abs(d64[k]) for k in FRONTS),
            "front_error_shift": abs(d32["front_rel_error_ko"] - d64["front_rel_error_ko"]),
            **{f"{k}_float64": d64[k] for k in FRONTS}, **{f"{k}_float32": d32[k] for k in FRONTS}},
        "hydrostatic-bowl/float32": {
            "status_ok": ok,
            "slope_rel_diff": abs(h32["dpdz_slope"] - h64["dpdz_slope"]) / abs(h64["dpdz_slope"]),
            "slope_error_shift": abs(h32["rel_error_slope"] - h64["rel_error_slope"]),
            "rel_error_slope_float64": h64["rel_error_slope"], "rel_error_slope_float32": h32["rel_error_slope"]},
    }


def section(out_dir, quick: bool, failed_lines: list, runs: dict | None = None) -> str:
    """The report's "float32 storage" section (HTML, full report): the figures of :func:`compare`
    (from ``runs``, {label: :func:`_run`'s figures or an error line}; None: run here) against their bounds;
    broken bounds and failed runs are appended to failed_lines."""
    from reports.thresholds import check

    head = '<h2 id="precision">float32 storage</h2>'
    doc = html.escape(__doc__.split(chr(10) + chr(10))[0])
    if quick:  # four more runs (minutes): the full report only
        return f"{head}<p>{doc}</p><p>Full report only: <code>sph verify</code>.</p>"
    errors = {k: r for k, r in (runs or {}).items() if isinstance(r, str)}
    if errors:
        failed_lines += [f"{k}: run error: {r}" for k, r in errors.items()]
        return f"{head}<p>{doc}</p>" + "".join(f'<p class="fail">{html.escape(k)}: {html.escape(r)}</p>'
                                               for k, r in errors.items())
    results = compare(runs)
    lines, figs = [], []
    for name, figures in results.items():
        for v in check(name, figures, "quick"):
            if not v.passed:
                failed_lines.append(v.line())
            lines.append((name, v.bound.metric, f"{v.value:.3g}", v.bound.describe(), "ok" if v.passed else "FAILS",
                          v.bound.source))
        figs += [(name, k, f"{x:.6g}") for k, x in figures.items()]
    cell = lambda row: "".join(f"<td>{html.escape(str(c))}</td>" for c in row)  # noqa: E731
    return (f"{head}<p>{doc}</p><table><tr><th>pseudo-case</th><th>figure</th><th>value</th><th>bound</th>"
            f"<th></th><th>source</th></tr>{''.join(f'<tr>{cell(r)}</tr>' for r in lines)}</table>"
            f"<details><summary>the runs' figures</summary><table>{''.join(f'<tr>{cell(r)}</tr>' for r in figs)}"
            f"</table></details>")


if __name__ == "__main__":
    import json

    print(json.dumps(compare(), indent=1))
