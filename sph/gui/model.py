"""What the GUI shows, computed without any web code (so it is tested without a browser).

A thin layer over the case API: the form comes from a case's ``Config`` fields
(:func:`sph.config.param` metadata), the inline errors are the one-line
:class:`sph.config.ConfigError` messages of :func:`sph.config.apply_overrides` and
:func:`sph.config.validate` (the CLI's own code), the verdicts come from
:func:`reports.thresholds.check`, and the agreement plot is the case's own ``plot(result)``.
"""
from __future__ import annotations

import dataclasses
import hashlib
import json
import math
import re
from dataclasses import dataclass, fields
from pathlib import Path

import pandas as pd

from sph.config import ConfigError, _field_type, apply_overrides, validate
from sph.io import INPUT_TABLES, read_table

# Uploads are data: at most this many bytes, read as numbers (never evaluated) by the CLI's own reader.
MAX_UPLOAD_BYTES = 1 << 20
MAX_UPLOAD_ROWS = 100_000
# str parameters that hold a CSV file (the flume scenes) are those of sph.io.INPUT_TABLES, (columns each must
# have, optional columns); a case may override with a module attribute
# CSV_COLUMNS = {"name": (("col", ...), ("optional col", ...))}.
# Keys of metrics.json that describe the run rather than measure it.
RUN_KEYS = ("case", "status", "params", "n_particles", "n_steps", "wall_time_s", "compile_s", "backend", "reason")
_PARAM_IN_MESSAGE = re.compile(r"parameter '([^']+)'")


# ---------------------------------------------------------------------------- the form
@dataclass(frozen=True)
class FieldSpec:
    """One input of the set-up form: what the Config declares about a parameter."""

    name: str
    kind: str            # number | integer | text | choice | bool | csv
    default: str         # as typed in the form (the --set VALUE spelling)
    help: str
    unit: str
    bounds: str          # "> 0", ">= 1.2 and <= 2", "" (none)
    choices: tuple = ()

    @property
    def hint(self) -> str:
        parts = [self.help or self.name, f"default {self.default}"]
        if self.bounds:
            parts.append(self.bounds)
        if self.choices:
            parts.append("one of " + " | ".join(self.choices))
        return " · ".join(parts)


def value_text(v) -> str:
    """A Config value spelled as ``--set`` takes it."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return repr(v)
    return str(v)


def _bounds(md) -> str:
    out = []
    if md.get("positive"):
        out.append("> 0")
    if md.get("nonnegative"):
        out.append(">= 0")
    if md.get("min") is not None:
        out.append(f">= {md['min']:g}")
    if md.get("max") is not None:
        out.append(f"<= {md['max']:g}")
    return " and ".join(out)


def csv_columns(mod) -> dict:
    return {**INPUT_TABLES, **getattr(mod, "CSV_COLUMNS", {})}


def form_spec(mod) -> list[FieldSpec]:
    """The form of a case module: one FieldSpec per Config field, in declaration order."""
    cfg_cls, out = mod.Config, []
    csv = csv_columns(mod)
    for f in fields(cfg_cls):
        md, t = f.metadata, _field_type(cfg_cls, f)
        help_ = md.get("help", "")
        m = re.search(r"\[([^\]]+)\]\s*$", help_) or re.search(r"\[([^\]]+)\]", help_)
        unit = m.group(1) if m else ""
        choices = tuple(md.get("choices") or ())
        if choices:
            kind = "choice"
        elif t is bool:
            kind = "bool"
        elif t is str and f.name in csv:
            kind = "csv"
        else:
            kind = {float: "number", int: "integer"}.get(t, "text")
        out.append(FieldSpec(f.name, kind, value_text(f.default), help_, unit, _bounds(md), choices))
    return out


def form_values(cfg) -> dict[str, str]:
    return {f.name: value_text(getattr(cfg, f.name)) for f in fields(cfg)}


def _named(msg: str, known) -> str | None:
    m = _PARAM_IN_MESSAGE.search(msg)
    return m.group(1) if m and m.group(1) in known else None


def validate_form(mod, values: dict[str, str], case_name: str = ""):
    """Errors of a filled form and, when there are none, the config and its ``--set`` pairs.

    Returns ``(errors, cfg, sets)``: ``errors`` maps a parameter name to the one-line message
    the CLI would print (key ``""`` for a message naming no parameter); ``sets`` are the
    ``KEY=VALUE`` pairs that differ from the case's defaults.  Each value goes through
    :func:`apply_overrides` (types) and the whole config through :func:`validate` (bounds and
    the case's cross-field rules); after an error its parameter is reset to its default and
    validation repeats, so every broken field gets its own message.
    """
    base = mod.Config()
    known = [f.name for f in fields(base)]
    errors, good = {}, {}
    for name in known:
        raw = values.get(name, value_text(getattr(base, name)))
        if raw == value_text(getattr(base, name)):
            continue        # the default itself (may be "" for an optional file): nothing to override
        try:
            apply_overrides(base, [f"{name}={raw}"], case_name)
            good[name] = raw
        except ConfigError as e:
            errors[name] = str(e)
    cfg = apply_overrides(base, [f"{k}={v}" for k, v in good.items()], case_name)
    for _ in range(len(known) + 1):
        try:
            validate(cfg)
            break
        except ConfigError as e:
            name = _named(str(e), known)
            if name is None or name in errors:
                errors.setdefault("" if name is None else name, str(e))
                break
            errors[name] = str(e)
            cfg = dataclasses.replace(cfg, **{name: getattr(base, name)})
    if errors:
        return errors, None, []
    sets = [f"{k}={good[k]}" for k in known if k in good and getattr(cfg, k) != getattr(base, k)]
    return {}, cfg, sets


# ---------------------------------------------------------------------------- uploads
class UploadError(ValueError):
    """A malformed upload: one line naming the row (or the size, or the columns)."""


def parse_csv_upload(content, name: str, columns: tuple, optional: tuple = (),
                     origin: str | None = None) -> pd.DataFrame:
    """The numeric table of an uploaded CSV (bytes or str) for parameter ``name``, read by the CLI's own
    reader (sph.io.read_table: the same delimiters, header, comments and line numbers as a file given
    with --set), so an upload is refused exactly where the file would be.

    Refuses more than MAX_UPLOAD_BYTES or MAX_UPLOAD_ROWS, text that is not UTF-8, a header without the
    ``columns``, fewer than two rows, a row of another length, and any cell that is not a finite number,
    naming its line in the file.  The frame holds the ``columns`` then the ``optional`` ones uploaded.
    """
    origin = origin or f"{name} upload"
    raw = content.encode() if isinstance(content, str) else bytes(content or b"")
    if len(raw) > MAX_UPLOAD_BYTES:
        raise UploadError(f"{origin}: file of {len(raw)} bytes is larger than the "
                          f"{MAX_UPLOAD_BYTES} byte limit")
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError as e:
        raise UploadError(f"{origin}: not UTF-8 text (byte {e.start})") from None
    if not text.strip():
        raise UploadError(f"{origin}: the file is empty")
    try:
        vals, _, names = read_table(text, name, tuple(columns), tuple(optional), origin=origin)
    except ConfigError as e:
        raise UploadError(_PARAM_IN_MESSAGE.sub("", str(e), count=1).lstrip(": ")) from None
    if len(vals) > MAX_UPLOAD_ROWS:
        raise UploadError(f"{origin}: more than {MAX_UPLOAD_ROWS} rows")
    return pd.DataFrame(vals, columns=names)


def store_upload(df: pd.DataFrame, runs_dir: Path, case: str, name: str) -> Path:
    """Write a parsed upload under DIR/.gui/uploads/ (named by its content) and return the path."""
    text = df.to_csv(index=False, float_format="%.10g")
    digest = hashlib.sha256(text.encode()).hexdigest()[:12]
    path = Path(runs_dir) / ".gui" / "uploads" / f"{case}-{name}-{digest}.csv"
    path.parent.mkdir(parents=True, exist_ok=True)
    if not path.exists():
        path.write_text(text)
    return path.resolve()


# ---------------------------------------------------------------------------- files inside DIR
class PathRefused(ValueError):
    """A requested path that would leave the runs folder."""


def safe_path(root: Path, rel: str) -> Path:
    """``root/rel`` resolved, refusing anything outside ``root`` (``..``, absolute paths, symlinks
    pointing out, NUL bytes).  Raises :class:`PathRefused`."""
    if not isinstance(rel, str) or "\x00" in rel or "\\" in rel:
        raise PathRefused(f"refused path {rel!r}")
    parts = [p for p in rel.split("/") if p not in ("", ".")]
    if rel.startswith("/") or any(p == ".." for p in parts) or not parts:
        raise PathRefused(f"refused path {rel!r}")
    base = Path(root).resolve()
    p = base.joinpath(*parts).resolve()
    if not p.is_relative_to(base) or p == base:
        raise PathRefused(f"refused path {rel!r}")
    return p


# ---------------------------------------------------------------------------- results read back
def read_metrics(folder: Path) -> dict | None:
    try:
        return json.loads((Path(folder) / "metrics.json").read_text())
    except (OSError, ValueError):
        return None


def load_result(folder: Path):
    """A :class:`sph.case.CaseResult` read back from what ``sph run --out`` wrote (metrics + CSVs)."""
    from sph.case import CaseResult

    m = read_metrics(folder)
    if m is None:
        return None
    series = {}
    for p in sorted(Path(folder).glob("*.csv")):
        try:
            series[p.name] = pd.read_csv(p)
        except (OSError, ValueError, pd.errors.ParserError):
            continue
    own = {k: v for k, v in m.items() if k not in RUN_KEYS}
    return CaseResult(m.get("case", ""), m.get("status", ""), m.get("params", {}), m.get("n_particles", 0),
                      m.get("n_steps", 0), m.get("wall_time_s", 0.0), own, series, m.get("reason"),
                      backend=m.get("backend", "cpu"), compile_s=m.get("compile_s", math.nan))


def threshold_mode(mod, params: dict) -> str:
    """``quick`` when the run used the case's quick configuration, else ``full``."""
    try:
        quick = form_values(mod.Config.quick())
    except Exception:  # noqa: BLE001 - a case without a quick config is judged by its full bounds
        return "full"
    for k, v in quick.items():
        if k in params and value_text(params[k]) != v:
            return "full"
    return "quick"


def metric_rows(metrics_list: list[dict | None], mode: str | None = None, mod=None,
                bounds=None) -> list[dict]:
    """Rows of the metrics table for one run or several side by side (first one sets the bounds).

    Each row: ``name``, ``values`` (text per run), ``bound`` (text), ``verdicts`` (per run
    ``pass``/``FAIL``/``""``).  Bounded metrics come first, in thresholds.toml order.
    """
    from reports.thresholds import check

    first = next((m for m in metrics_list if m), None)
    if first is None:
        return []
    case = first.get("case", "")
    if mode is None:
        mode = threshold_mode(mod, first.get("params", {})) if mod is not None else "full"
    names = []
    for m in metrics_list:
        for k, v in (m or {}).items():
            if k not in RUN_KEYS and k not in names and (isinstance(v, (int, float)) or v is None):
                names.append(k)
    verdicts = [{v.bound.metric: v for v in check(case, m or {}, mode,
                                                  bounds)} if m else {} for m in metrics_list]
    bounded = [v.bound.metric for v in check(case, first, mode, bounds)]
    order = bounded + [n for n in names if n not in bounded]
    rows = []
    for n in order:
        vd = [vs.get(n) for vs in verdicts]
        b = next((x.bound for x in vd if x is not None), None)
        rows.append({"name": n,
                     "values": [_fmt((m or {}).get(n)) for m in metrics_list],
                     "bound": f"{b.describe()} ({mode})" if b else "",
                     "source": b.source if b else "",
                     "verdicts": ["" if x is None else ("pass" if x.passed else "FAIL") for x in vd]})
    return rows


def _fmt(v) -> str:
    if v is None:
        return "—"
    if isinstance(v, bool):
        return str(v).lower()
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        return f"{v:.6g}"
    return str(v)


def run_files(folder: Path, root: Path) -> list[dict]:
    """The files a run wrote (relative to DIR), for the download list."""
    folder, root = Path(folder), Path(root).resolve()
    out = []
    if folder.is_dir():
        for p in sorted(folder.rglob("*")):
            if p.is_file() and not p.is_symlink():
                out.append({"name": str(p.relative_to(folder)), "rel": str(p.resolve().relative_to(root)),
                            "size": p.stat().st_size})
    return out
