"""Property-based input tests (issue 17, item 4), over every case's Config from the registry
(``cases.case_names()``), so a case added later is covered without an edit here.

Inputs as a user types them (``--set KEY=VALUE``) and as Python callers pass them: in-range
values, out of range, NaN, inf, negative, huge, tiny, wrong type, unknown keys, and for string
parameters without fixed choices (file paths) files that do not exist or are malformed.
Either the configuration validates, or a ConfigError of one line names a parameter; nothing
else is raised and nothing hangs (hypothesis deadline).  Real runs (in-process ``sph run`` and a
few subprocesses) exit 0, 2 or 3, never with a traceback, never status ok beside a NaN or an
infinite metric.
"""
import dataclasses
import json
import math
import re
import subprocess
import sys

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from cases import case_names, get_case
from sph.cli import build_config, main
from sph.config import ConfigError, _field_type, check_memory, validate

CASES = case_names()
FAST = settings(max_examples=40, deadline=5000, suppress_health_check=[HealthCheck.function_scoped_fixture])
NASTY_FLOATS = ["nan", "inf", "-inf", "-1", "0", "1e308", "-1e308", "1e-300", "1e400", "0x10", "1,5", "", " ",
                "abc", "None", "[1]", "1e", "--1"]


def _fields(name):
    return dataclasses.fields(get_case(name).Config)


def _names_a_parameter(msg: str, name: str, keys) -> bool:
    known = {f.name for f in _fields(name)} | set(keys)
    quoted = set(re.findall(r"'([A-Za-z_][A-Za-z0-9_]*)'", msg))
    return bool(quoted & known) or "--set" in msg


def _value_strategy(f, cfg_cls):
    """Strings a user might type for field f: around its default, at and past its bounds, nasty."""
    t = _field_type(cfg_cls, f)
    md = f.metadata
    if t is bool:
        return st.sampled_from(["true", "false", "1", "0", "yes", "maybe", "2", "", "nan"])
    if t is str:
        choices = list(md.get("choices") or ())
        return st.one_of(st.sampled_from(choices or [f.default]), st.text(max_size=12))
    d = f.default if f.default else 1.0
    scale = st.floats(0.25, 4.0).map(lambda s: d * s)
    edges = [v for v in (md.get("min"), md.get("max")) if v is not None]
    around = st.sampled_from(edges).flatmap(lambda e: st.sampled_from([e, e * (1 - 1e-9), e * (1 + 1e-9),
                                                                      e - 1, e + 1])) if edges else scale
    raw = st.one_of(scale, around, st.floats(allow_nan=True, allow_infinity=True),
                    st.floats(-1e6, 1e6), st.integers(-10**20, 10**20))
    typed = raw.map(lambda v: str(int(v)) if t is int and isinstance(v, float) and math.isfinite(v) else repr(v))
    return st.one_of(typed, st.sampled_from(NASTY_FLOATS))


@st.composite
def overrides(draw, name):
    """1-3 KEY=VALUE strings for case ``name``; sometimes an unknown key or no '='."""
    cls = get_case(name).Config
    fs = _fields(name)
    out = []
    for _ in range(draw(st.integers(1, 3))):
        kind = draw(st.sampled_from(["field"] * 8 + ["unknown", "noeq"]))
        if kind == "unknown":
            key = draw(st.from_regex(r"[a-z_]{1,10}", fullmatch=True))
            out.append(f"{key}={draw(st.sampled_from(['1', 'x', 'nan']))}")
        elif kind == "noeq":
            out.append(draw(st.sampled_from([f.name for f in fs])))
        else:
            f = draw(st.sampled_from(fs))
            out.append(f"{f.name}={draw(_value_strategy(f, cls))}")
    return out


@pytest.mark.parametrize("name", CASES)
def test_overrides_validate_or_name_a_parameter(name):
    """Through the CLI's own resolution (what --set does): valid, or one-line ConfigError naming
    a parameter; no other exception, no hang (deadline)."""
    @FAST
    @given(sets=overrides(name), quick=st.booleans())
    def check(sets, quick):
        try:
            build_config(name, sets, quick)
        except ConfigError as e:
            msg = str(e)
            assert "\n" not in msg and msg
            assert _names_a_parameter(msg, name, [s.split("=", 1)[0] for s in sets]), msg

    check()


PY_VALUES = [math.nan, math.inf, -math.inf, -1.0, 0.0, 1e308, 1e-300, -(10**30), 10**30, "x", None, [1.0], (1, 2),
             {"a": 1}, True, 1.5, 3]


@pytest.mark.parametrize("name", CASES)
def test_python_values_validate_or_name_a_parameter(name):
    """Python callers (the GUI, sweeps) put objects of any type into a Config: validate() refuses
    the wrong ones with a ConfigError naming the parameter."""
    cls = get_case(name).Config

    @FAST
    @given(f=st.sampled_from(_fields(name)), v=st.sampled_from(PY_VALUES), quick=st.booleans())
    def check(f, v, quick):
        cfg = dataclasses.replace(cls.quick() if quick else cls(), **{f.name: v})
        try:
            validate(cfg)
        except ConfigError as e:
            assert "\n" not in str(e) and _names_a_parameter(str(e), name, [f.name]), str(e)

    check()


def _path_fields():
    out = []
    for name in CASES:
        cls = get_case(name).Config
        out += [(name, f.name) for f in _fields(name)
                if _field_type(cls, f) is str and not f.metadata.get("choices")]
    return out or [pytest.param(None, None, marks=pytest.mark.skip(reason="no case has a file parameter yet"))]


@pytest.mark.parametrize("name, key", _path_fields())
@pytest.mark.parametrize("content", [None, b"", b"\x00\xff garbage,,\n1,2,3\nnan,x\n", b"t,x\n0,0\n1\n"])
def test_file_parameters_missing_or_malformed(name, key, content, tmp_path, capsys):
    """A string parameter without fixed choices names a file: missing or malformed is exit 2
    (one line naming it) or a finished run, never a traceback."""
    path = tmp_path / "input.csv"
    if content is not None:
        path.write_bytes(content)
    code = main(["run", name, "--quick", "--set", f"{key}={path}", "--out", str(tmp_path / "o"), "--no-progress"])
    err = capsys.readouterr().err.strip().splitlines()
    assert code in (0, 2, 3)
    if code == 2:
        assert len(err) == 1 and key in err[0]


def test_check_memory_refuses_100_gb():
    """A spacing that would need about 100 GB is refused before anything is allocated."""
    from sph.particles import BYTES_PER_PARTICLE_ESTIMATE

    n = 100e9 / (BYTES_PER_PARTICLE_ESTIMATE[2] * (1 + 2**2))   # particles that need 100 GB
    with pytest.raises(ConfigError, match=r"parameter 'dx' is too fine: about .* ~9\d\.\d GiB"):
        check_memory(n, 2)
    hb = get_case("hydrostatic-bowl").Config
    # a spacing that divides the depth and the width (the case refuses any other before its memory rule)
    cell = math.gcd(round(1000 * hb().depth), round(1000 * hb().width)) / 1000   # 0.2 m for 0.6 x 1.0
    dx = cell / math.ceil(cell * math.sqrt(n / (hb().width * hb().tank_height)))
    with pytest.raises(ConfigError, match="'dx' is too fine"):
        validate(hb(dx=dx))


def _finite_or_listed(m: dict):
    for k, v in m.items():
        if isinstance(v, float) or v is None:
            assert v is not None and math.isfinite(v), (k, v)


@pytest.mark.slow  # 125 s of CI even at 3 examples, mostly compiling the cubic kernel's variant (CI over 20 min
# on the 2-core AMD machine of 2026-12-18); the slow suite keeps the 6 examples
@settings(max_examples=6, deadline=None)   # each example is a run (about a second on a quiet machine)
@given(width=st.floats(4.0, 12.0), rho=st.sampled_from([1e-12, 1e-3, 1.0, 1000.0, 1e6, 1e12]),
       p_right=st.sampled_from([-1e12, -450.0, 0.0, 1e-12, 1e9]), h_factor=st.floats(1.2, 2.0),
       kernel=st.sampled_from(["wendland", "cubic"]))
def test_pressure_gradient_runs_never_ok_with_nan(width, rho, p_right, h_factor, kernel):
    """Real runs of the one-evaluation case over in-range extremes: exit 0 with every metric
    finite, or 2 or 3 (rho = 1e-300 used to report ok with NaN metrics)."""
    import tempfile

    with tempfile.TemporaryDirectory() as tmp:
        sets = [f"width={width}", f"rho={rho}", f"p_right={p_right}", f"h_factor={h_factor}", f"kernel={kernel}",
                "dx=0.3"]
        code = main(["run", "pressure-gradient", *sum((["--set", s] for s in sets), []), "--out", tmp,
                     "--no-progress"])
        assert code in (0, 2, 3)
        if code != 2:
            m = json.loads(open(f"{tmp}/metrics.json").read())
            assert m["status"] == ("ok" if code == 0 else "diverged")
            if code == 0:
                _finite_or_listed(m)


REPRODUCTIONS = [
    (("dam-break-2d", "--set", "t_end=1e308"), "'t_end'"),                 # was OverflowError, exit 1
    (("dam-break-2d", "--quick", "--out", "/proc/x"), "--out /proc/x"),   # was FileNotFoundError after the run
    (("pressure-gradient", "--set", "rho=1e-300"), "'rho'"),               # was status ok with NaN metrics
    (("dam-break-2d", "--quick", "--set", "cfl=1e-300"), "'cfl'"),        # ran forever
    (("dam-break-2d", "--quick", "--set", "cfl=1e-9"), "'cfl'"),          # 8e11 steps
]


@pytest.mark.parametrize("args, needle", REPRODUCTIONS)
def test_issue_reproductions_refused_up_front(args, needle, tmp_path, capsys):
    out = [] if "--out" in args else ["--out", str(tmp_path / "o")]
    assert main(["run", *args, *out]) == 2
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 1 and needle in lines[0]
    assert not (tmp_path / "o" / "metrics.json").exists()


def test_issue_reproductions_no_traceback_in_a_real_process(tmp_path):
    """The first two as a user meets them (a separate process: nothing caught by the test)."""
    for args, needle in REPRODUCTIONS[:2]:
        out = [] if "--out" in args else ["--out", str(tmp_path / "o")]
        r = subprocess.run([sys.executable, "-m", "sph", "run", *args, *out], capture_output=True, text=True,
                           timeout=120)
        assert r.returncode == 2 and "Traceback" not in r.stderr and needle in r.stderr
