"""The browser GUI (issue 15): unit tests of its model, and one end-to-end session in Chromium.

The end-to-end test drives `sph gui` (a real server subprocess over a temporary runs folder)
with Playwright for Python against Debian's chromium (`apt-get install chromium`, which
.ci/run does; Playwright's own browser download is not used).  Screenshots of each state go
to reports/build/gui/.
"""
from __future__ import annotations

import http.client
import json
import os
import re
import shutil
import signal
import socket
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest

from sph.gui.model import (
    MAX_UPLOAD_BYTES,
    PathRefused,
    UploadError,
    csv_columns,
    form_spec,
    metric_rows,
    parse_csv_upload,
    safe_path,
    validate_form,
)
from sph.gui.runner import RunManager

ROOT = Path(__file__).resolve().parents[1]
SHOTS = ROOT / "reports" / "build" / "gui"
CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
CHROMIUM_ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
                 "--disable-component-update", "--disable-sync", "--no-first-run"]


# ---------------------------------------------------------------------------- paths
@pytest.mark.parametrize("rel", ["../secret", "a/../../secret", "/etc/passwd", "..", "", ".", "a/..",
                                 "run/..\\..\\secret", "run/\x00x", "./../secret"])
def test_safe_path_refuses_leaving_dir(tmp_path, rel):
    root = tmp_path / "runs"
    (root / "a").mkdir(parents=True)
    with pytest.raises(PathRefused):
        safe_path(root, rel)


def test_safe_path_refuses_symlink_out_and_allows_inside(tmp_path):
    root = tmp_path / "runs"
    (root / "run1").mkdir(parents=True)
    (root / "run1" / "metrics.json").write_text("{}")
    (tmp_path / "secret.txt").write_text("no")
    (root / "run1" / "link.txt").symlink_to(tmp_path / "secret.txt")
    with pytest.raises(PathRefused):
        safe_path(root, "run1/link.txt")
    assert safe_path(root, "run1/metrics.json") == (root / "run1" / "metrics.json").resolve()


# ---------------------------------------------------------------------------- uploads
def test_upload_parses_numbers_and_names_bad_lines():
    df = parse_csv_upload(b"x,z\n0,-0.5\n# a comment\n\n10, 0.2\n", "bathymetry", ("x", "z"))
    assert list(df.columns) == ["x", "z"] and df.shape == (2, 2) and df.z.iloc[1] == pytest.approx(0.2)
    # line numbers count the header, comments and blank lines as the file has them
    with pytest.raises(UploadError, match=r"line 5: column 'z': 'abc' is not a number"):
        parse_csv_upload("x,z\n0,1\n# note\n\n2,abc\n", "bathymetry", ("x", "z"))
    with pytest.raises(UploadError, match=r"line 3: '1,2,3' has 3 value\(s\), the first row 2"):
        parse_csv_upload("t,x\n0,0\n1,2,3\n", "paddle", ("t", "x"))
    with pytest.raises(UploadError, match=r"line 3: column 'x': '1,inf' has NaN or infinity"):
        parse_csv_upload("t,x\n0,0\n1,inf\n", "paddle", ("t", "x"))
    with pytest.raises(UploadError, match=r"line 1: header 'time,pos' lacks column\(s\) t, x"):
        parse_csv_upload("time,pos\n0,0\n1,1\n", "paddle", ("t", "x"))
    with pytest.raises(UploadError, match="has 1 data row\\(s\\); needs at least 2"):
        parse_csv_upload("t,x\n0,0\n", "paddle", ("t", "x"))
    with pytest.raises(UploadError, match="byte limit"):
        parse_csv_upload(b"t,x\n" + b"0,0\n" * (MAX_UPLOAD_BYTES // 4 + 1), "paddle", ("t", "x"))
    # data only: a formula is a string that is not a number, never evaluated
    with pytest.raises(UploadError, match=r"line 2: column 't': '__import__\(\"os\"\)' is not a number"):
        parse_csv_upload('t,x\n__import__("os"),0\n1,1\n', "paddle", ("t", "x"))
    # the optional column a record may carry is kept, as the CLI's reader keeps it
    df = parse_csv_upload("t,eta,u\n0,0,0\n1,0.02,0.14\n", "record", ("t", "eta"), ("u",))
    assert list(df.columns) == ["t", "eta", "u"] and df.u.iloc[1] == pytest.approx(0.14)


def test_an_upload_and_the_same_file_given_to_the_cli_read_alike(tmp_path):
    """One reader for both: every table the flume's file reader accepts or refuses, the upload does too,
    with the same values and the same line in the message."""
    from cases import _flume as fl
    from sph.config import ConfigError

    for text in ("x,z\n0,0\n5,0.1\n", "\ufeffX [m];Z [m]\n0;0\n5;0.1\n", "# survey\n0\t0\n5\t0.1\n",
                 "x,z\n0,0\n5,0,1\n", "x z\n0 0\n5 0,1\n", "x,z\n0,0\n"):
        f = tmp_path / "bed.csv"
        f.write_bytes(text.encode())
        try:
            cli = fl.read_bathymetry(str(f))
        except ConfigError as e:
            with pytest.raises(UploadError) as up:
                parse_csv_upload(text.encode(), "bathymetry", ("x", "z"))
            line = re.search(r"line \d+|data row", str(e)).group(0)
            assert line in str(up.value), (text, str(e), str(up.value))
            continue
        df = parse_csv_upload(text.encode(), "bathymetry", ("x", "z"))
        assert np.array_equal(df[["x", "z"]].to_numpy(), cli), text


# ---------------------------------------------------------------------------- form and validation
def test_form_comes_from_config_and_errors_are_the_cli_messages():
    from cases import get_case
    from sph.cli import build_config
    from sph.config import ConfigError

    mod = get_case("pressure-gradient")
    spec = {f.name: f for f in form_spec(mod)}
    assert spec["dx"].unit == "m" and spec["dx"].bounds == "> 0" and spec["dx"].default == "0.1"
    assert spec["h_factor"].bounds == ">= 1.2 and <= 2" and spec["kernel"].choices == ("wendland", "cubic")
    assert spec["gradient_correction"].kind == "bool"
    for sets in (["dx=-1"], ["width=abc"], ["dx=5"]):
        key, value = sets[0].split("=")
        with pytest.raises(ConfigError) as cli:
            build_config("pressure-gradient", sets, quick=False)
        errors, cfg, _ = validate_form(mod, {key: value}, "pressure-gradient")
        assert cfg is None and errors == {key: str(cli.value)}
    # every broken field gets its own message; fixed, the form yields the --set pairs that differ
    errors, _, _ = validate_form(mod, {"dx": "-1", "rho": "x"}, "pressure-gradient")
    assert set(errors) == {"dx", "rho"}
    errors, cfg, sets = validate_form(mod, {"dx": "0.2", "kernel": "cubic"}, "pressure-gradient")
    assert errors == {} and cfg.dx == 0.2 and sets == ["dx=0.2", "kernel=cubic"]


def test_metric_rows_carry_bounds_and_verdicts():
    from cases import get_case

    mod = get_case("pressure-gradient")
    good = {"case": "pressure-gradient", "status": "ok", "params": {"dx": 0.2}, "rel_error_interior": 1e-9,
            "force_reference": 0.05}
    bad = dict(good, rel_error_interior=0.5)
    rows = metric_rows([good, bad], mod=mod)
    first = next(r for r in rows if r["name"] == "rel_error_interior")
    assert first["verdicts"] == ["pass", "FAIL"]
    assert "<= 0.0001" in first["bound"] and first["values"] == ["1e-09", "0.5"]
    # every bounded metric of the case has a row (a missing one fails its bound), then the others
    from reports import thresholds as th
    bounded = {b.metric for b in th.load() if b.case == "pressure-gradient" and b.mode in ("quick", "both")}
    assert {r["name"] for r in rows} == bounded | {"force_reference"}
    assert all(r["verdicts"] == ["FAIL", "FAIL"] for r in rows if r["values"] == ["—", "—"])


def test_scene_preview_draws_the_case_scene(tmp_path):
    """The t = 0 picture: the case's scene_preview(cfg) when it has one, else its build(cfg) particles."""
    from types import SimpleNamespace

    import matplotlib.pyplot as plt

    from cases import get_case
    from sph.gui.figures import scene_preview
    from sph.render import image_stats

    mod = get_case("hydrostatic-bowl")
    png = scene_preview(mod, mod.Config.quick(), tmp_path / "built.png")
    assert image_stats(png)["drawn_fraction"] > 0.05

    def own_preview(cfg):
        fig, ax = plt.subplots()
        ax.fill_between([0, cfg.width], [0, 0], [cfg.depth, cfg.depth])
        return fig
    fake = SimpleNamespace(NAME="fake-flume", scene_preview=own_preview, build=None)
    png = scene_preview(fake, SimpleNamespace(width=2.0, depth=0.5), tmp_path / "own.png")
    assert image_stats(png)["drawn_fraction"] > 0.05
    # the flume scenes describe their geometry as a dict (bed, water polygon, paddle, gauges)
    geometry = {"bed": [[0, 0], [2, 0], [5, 0.3]], "level": 0.2, "water": [[0, 0.2], [0, 0], [2, 0], [4,
                                                                                                      0.2]],
                "paddle_x": 0.0, "paddle_travel": [0.0, 0.3], "gauges": {"G1": 1.0, "G2": 3.0}, "wall_x": 5.0}
    fake = SimpleNamespace(NAME="fake-flume", scene_preview=lambda cfg: geometry)
    png = scene_preview(fake, None, tmp_path / "dict.png")
    assert image_stats(png)["drawn_fraction"] > 0.05


# ---------------------------------------------------------------------------- run manager
def _wait(manager, names, timeout=30.0):
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout:
        manager.poll()
        if all(manager.meta[n]["status"] not in ("queued", "running") for n in names):
            return
        time.sleep(0.05)
    raise AssertionError(f"runs still active: {[manager.meta[n]['status'] for n in names]}")


def test_concurrent_submits_get_separate_folders(tmp_path):
    """Two tabs pressing Run in the same second: one folder each, nothing shared."""
    true = shutil.which("true")
    m = RunManager(tmp_path, max_parallel=2, python=true)
    names, barrier = [], threading.Barrier(8)

    def submit(k):
        barrier.wait()
        names.append(m.submit("pressure-gradient", [f"dx=0.{k + 1}"], vtk=False))
    threads = [threading.Thread(target=submit, args=(k,)) for k in range(8)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    _wait(m, names)
    assert len(set(names)) == 8 and all((tmp_path / n).is_dir() for n in names)
    sets = sorted(m.meta[n]["sets"][0] for n in names)
    assert sets == sorted(f"dx=0.{k + 1}" for k in range(8))


def test_runs_are_read_back_after_a_restart(tmp_path):
    from sph.case import CaseResult

    true = shutil.which("true")
    m = RunManager(tmp_path, max_parallel=1, python=true)
    done = m.submit("hydrostatic-bowl", ["dt=0.02"], vtk=False)
    queued = m.submit("pressure-gradient", [], vtk=False)
    m.meta[done].update(status="running", pid=None)       # as if the server died during the run
    m._save(done)
    CaseResult("hydrostatic-bowl", "diverged", {}, 10, 2, 0.1, {"x": 1.0},
               reason="diverged at step 2, t = 0.04 s: speed beyond bound").write(tmp_path / done)
    m.meta[queued].update(status="queued")
    m._save(queued)
    CaseResult("pressure-gradient", "ok", {}, 5, 0, 0.1,
               {"rel_error_interior": 1e-9}).write(tmp_path / "by-cli")

    again = RunManager(tmp_path, max_parallel=1, python=true)
    runs = {r["name"]: r for r in again.runs()}
    assert runs[done]["status"] == "diverged" and "step 2, t = 0.04 s" in runs[done]["message"]
    assert runs["by-cli"]["status"] == "ok" and runs["by-cli"]["case"] == "pressure-gradient"
    assert runs[queued]["status"] == "queued"
    _wait(again, [queued])          # a run queued before the restart is started again
    assert again.meta[queued]["started"] is not None


def test_a_run_the_cli_refuses_shows_its_one_line_error(tmp_path):
    """The worker is the real CLI: bad input that reaches it comes back as status error with its message."""
    m = RunManager(tmp_path, env=dict(os.environ, PYTHONPATH=str(ROOT)))
    name = m.submit("pressure-gradient", ["dx=-1"], vtk=False)
    _wait(m, [name], timeout=120)
    run = {r["name"]: r for r in m.runs()}[name]
    assert run["status"] == "error" and run["returncode"] == 2
    assert run["message"] == "sph: error: parameter 'dx' must be > 0, got -1"
    assert (tmp_path / name).is_dir()


def test_progress_file_of_the_run_loop(tmp_path, monkeypatch):
    from sph.simulation import _ProgressFile

    path = tmp_path / "p.json"
    monkeypatch.setenv("SPH_PROGRESS_FILE", str(path))
    note = _ProgressFile(2.0, time.perf_counter())
    note(0.5, 10)
    first = json.loads(path.read_text())
    note(0.6, 11)                   # within 0.5 s: not written again
    assert json.loads(path.read_text()) == first and first["t"] == 0.5 and first["step"] == 10
    note(2.0, 40, force=True)
    last = json.loads(path.read_text())
    assert last["t"] == 2.0 and last["t_end"] == 2.0 and last["step"] == 40
    assert not list(tmp_path.glob("*.tmp"))


# ---------------------------------------------------------------------------- end to end
def _pick(page, label: str, name: str) -> None:
    """Choose ``name`` in the Vuetify select labelled ``label`` and wait until it shows it (the
    select is found by its combobox role: while its menu is open the listbox carries the same label).  A click on an option
    can be lost while the menu's opening transition runs or the page re-lays out after a finished
    run (seen on a loaded 2-core CI machine: the menu stayed open on the old case), so the choice is
    made again, up to four times (pointer, pointer, the option's click event, the keyboard), until the select's
    value is the option's; a screenshot is kept when all fail."""
    from playwright.sync_api import expect

    select = page.get_by_role("combobox", name=label, exact=True)
    for attempt in range(4):
        if select.get_attribute("aria-expanded") != "true":
            select.click(force=True)
        option = page.get_by_role("option", name=name, exact=True)
        option.wait_for(state="visible", timeout=30_000)
        if attempt < 2:
            option.click()
        else:
            # 2026-12-20 CI (2 workers): three pointer clicks in a row left the "Compare with" menu open and
            # its value empty; the item's own click handler, reached without the pointer, then the keyboard
            if attempt == 2:
                option.dispatch_event("click")
            else:
                option.focus()
                page.keyboard.press("Enter")
        try:
            expect(select).to_have_value(name, timeout=10_000)
            return
        except AssertionError:
            if attempt == 3:
                SHOTS.mkdir(parents=True, exist_ok=True)
                page.screenshot(path=SHOTS / f"pick-failed-{label.replace(' ', '-')}.png", full_page=True)
                raise


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _start_server(runs: Path, port: int, log: Path) -> subprocess.Popen:
    env = dict(os.environ, PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""),
               NUMBA_NUM_THREADS=os.environ.get("NUMBA_NUM_THREADS", "1"))
    p = subprocess.Popen([sys.executable, "-m", "sph", "gui", "--port", str(port), "--runs", str(runs),
                          "--no-browser"], cwd=ROOT, env=env, stdout=open(log, "ab"),
                         stderr=subprocess.STDOUT)
    t0 = time.monotonic()
    while time.monotonic() - t0 < 60:
        if p.poll() is not None:
            raise AssertionError(f"sph gui exited: {log.read_text()[-2000:]}")
        try:
            with socket.create_connection(("127.0.0.1", port), timeout=0.5):
                return p
        except OSError:
            time.sleep(0.2)
    p.kill()
    raise AssertionError("sph gui did not listen within 60 s")


def _stop_server(p: subprocess.Popen) -> None:
    if p.poll() is None:
        p.send_signal(signal.SIGINT)
        try:
            p.wait(15)
        except subprocess.TimeoutExpired:
            p.kill()
            p.wait()


def _listening_addresses(port: int) -> set[str]:
    """Local addresses (hex, as /proc/net/tcp{,6} write them) listening on ``port``."""
    out = set()
    for table in ("/proc/net/tcp", "/proc/net/tcp6"):
        try:
            rows = Path(table).read_text().splitlines()[1:]
        except OSError:
            continue
        for row in rows:
            local, state = row.split()[1], row.split()[3]
            addr, p = local.split(":")
            if int(p, 16) == port and state == "0A":
                out.add(addr)
    return out


def _get(port: int, raw_path: str) -> int:
    c = http.client.HTTPConnection("127.0.0.1", port, timeout=10)
    c.request("GET", raw_path)
    status = c.getresponse().status
    c.close()
    return status


@pytest.fixture
def browser():
    if not Path(CHROMIUM).exists():
        pytest.skip(f"chromium not installed at {CHROMIUM} (.ci/run installs it: apt-get install chromium)")
    sync_api = pytest.importorskip("playwright.sync_api")
    with sync_api.sync_playwright() as pw:
        b = pw.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
        yield b
        b.close()


def test_gui_end_to_end(browser, tmp_path):
    """Pick pressure-gradient, bad value -> inline error and Run disabled, fix, run to ok with its metric,
    cancel a long run (folder kept), a queued run that diverges, reload and restart -> runs still listed."""
    from playwright.sync_api import expect

    expect.set_options(timeout=30_000)  # a loaded 2-core CI machine re-renders the form in seconds, not ms

    SHOTS.mkdir(parents=True, exist_ok=True)
    runs, port, log = tmp_path / "runs", _free_port(), tmp_path / "server.log"
    server = _start_server(runs, port, log)
    if Path("/proc/net/tcp").exists():
        assert _listening_addresses(port) == {"0100007F"}, "sph gui must listen on 127.0.0.1 only"
    outside = []
    try:
        page = browser.new_page(viewport={"width": 1500, "height": 1100})
        page.route("**/*", lambda route: route.continue_() if route.request.url.split("/")[2].startswith(
            ("127.0.0.1", "localhost")) else (outside.append(route.request.url), route.abort()))
        url = f"http://127.0.0.1:{port}/"
        page.goto(url)
        case = page.get_by_label("Case", exact=True)
        case.wait_for(timeout=30_000)
        run = page.get_by_role("button", name="Run", exact=True)
        status = page.locator("#gui-status")
        page.screenshot(path=SHOTS / "01-open.png", full_page=True)

        # 1. pick pressure-gradient; a bad value shows the CLI's message inline and disables Run
        _pick(page, "Case", "pressure-gradient")
        dx = page.get_by_label("dx", exact=True)
        expect(dx).to_have_value("0.1")
        dx.fill("-1")
        expect(page.get_by_text("parameter 'dx' must be > 0, got -1")).to_be_visible()
        expect(run).to_be_disabled()
        page.screenshot(path=SHOTS / "02-invalid-dx.png", full_page=True)

        # 2. fix it and run to completion: progress 100 %, status ok, the case's metric in the table
        dx.fill("0.2")
        expect(run).to_be_enabled()
        run.click()
        expect(status).to_have_text("ok", timeout=120_000)
        bar = page.get_by_role("progressbar", name="run progress")
        expect(bar).to_have_attribute("aria-valuenow", "100")
        first_col = page.locator("table tbody tr td:first-child")
        name_cell = first_col.filter(has_text=re.compile(r"^\s*rel_error_interior\s*$"))
        expect(name_cell).to_have_count(1, timeout=20_000)
        row = page.locator("table tbody tr").filter(
            has=page.locator("td:first-child").filter(has_text=re.compile(r"^\s*rel_error_interior\s*$")))
        expect(row).to_contain_text("pass")
        expect(page.get_by_role("img", name="agreement plot of pressure-gradient-",
                                exact=False)).to_be_visible(
            timeout=60_000)
        page.screenshot(path=SHOTS / "03-run-ok.png", full_page=True)
        ok_run = page.locator("#gui-sel-name").inner_text()
        metrics = json.loads((runs / ok_run / "metrics.json").read_text())
        assert metrics["status"] == "ok" and metrics["params"]["dx"] == 0.2

        # 3. a long run and a queued one behind it (fixed dt far beyond stability: it diverges)
        _pick(page, "Case", "hydrostatic-bowl")
        expect(page.get_by_label("t_end", exact=True)).to_have_value("3.0")
        run.click()
        expect(status).to_have_text("running", timeout=20_000)
        long_run = page.locator("#gui-sel-name").inner_text()
        for k, v in (("dx", "0.04"), ("t_end", "0.2"), ("dt", "0.02")):
            page.get_by_label(k, exact=True).fill(v)
        expect(run).to_be_enabled()
        run.click()
        expect(status).to_have_text("queued", timeout=20_000)
        queued_run = page.locator("#gui-sel-name").inner_text()
        page.locator(f'[data-run="{long_run}"]').click()
        expect(page.locator("#gui-sel-name")).to_have_text(long_run)
        # the progress channel: steps appear once the run loop has started (after compilation)
        expect(page.locator("#gui-sel-detail")).to_contain_text("steps", timeout=90_000)
        page.screenshot(path=SHOTS / "04-running-and-queued.png", full_page=True)
        page.get_by_role("button", name="Cancel", exact=True).click()
        expect(status).to_have_text("cancelled", timeout=30_000)
        assert (runs / long_run).is_dir()
        page.screenshot(path=SHOTS / "05-cancelled.png", full_page=True)

        page.locator(f'[data-run="{queued_run}"]').click()
        expect(status).to_have_text("diverged", timeout=120_000)
        expect(page.locator("#gui-sel-message")).to_contain_text("diverged at step")
        # what it wrote stays: the VTK frames (t = 0 and the state that failed) coloured by a chosen field
        frame = page.get_by_role("img", name="particles", exact=True)
        expect(frame).to_be_visible(timeout=60_000)
        before = frame.get_attribute("src")
        _pick(page, "colour by", "pressure")
        expect(frame).not_to_have_attribute("src", before, timeout=60_000)
        page.screenshot(path=SHOTS / "06-diverged.png", full_page=True)

        # 4. downloads stay inside DIR
        assert _get(port, f"/sph-files/{ok_run}/metrics.json") == 200
        for bad in ("/sph-files/../../etc/passwd", "/sph-files/%2e%2e/%2e%2e/etc/passwd",
                    "/sph-files/..%2F..%2Fetc%2Fpasswd", f"/sph-files/{ok_run}/..%2f..%2f..%2fetc%2fpasswd"):
            assert _get(port, bad) in (403, 404), bad

        # 5. reload, then restart the server: the runs are read back from DIR
        page.reload()
        for name, st in ((ok_run, "ok"), (long_run, "cancelled"), (queued_run, "diverged")):
            expect(page.locator(f'[data-run="{name}"]')).to_contain_text(st, timeout=30_000)
        page.screenshot(path=SHOTS / "07-reloaded.png", full_page=True)
        _stop_server(server)
        server = _start_server(runs, port, log)
        page.goto(url)
        for name, st in ((ok_run, "ok"), (long_run, "cancelled"), (queued_run, "diverged")):
            page.locator(f'[data-run="{name}"]').click()
            expect(status).to_have_text(st, timeout=30_000)
        page.screenshot(path=SHOTS / "08-after-restart.png", full_page=True)

        # 6. two spacings side by side
        _pick(page, "Case", "pressure-gradient")
        page.get_by_label("dx", exact=True).fill("0.3")
        run.click()
        expect(status).to_have_text("ok", timeout=120_000)
        second = page.locator("#gui-sel-name").inner_text()
        _pick(page, "Compare with", ok_run)
        heads = page.locator("table thead th")
        expect(heads).to_have_text(["metric", second, ok_run, "bound", "result"], timeout=20_000)
        expect(page.get_by_role("img", name=f"agreement plot of {ok_run}")).to_be_visible(timeout=60_000)
        page.screenshot(path=SHOTS / "09-compare.png", full_page=True)

        # 7. two tabs pressing Run together: two runs, two folders, both complete
        tab2 = browser.new_page(viewport={"width": 1500, "height": 1100})
        tab2.goto(url)
        tab2.get_by_label("Case", exact=True).wait_for(timeout=30_000)
        before = {p.name for p in runs.iterdir() if not p.name.startswith(".")}
        run.click()
        tab2.get_by_role("button", name="Run", exact=True).click()
        expect(tab2.locator("[data-run]")).to_have_count(len(before) + 2, timeout=30_000)
        new = sorted({p.name for p in runs.iterdir() if not p.name.startswith(".")} - before)
        assert len(new) == 2
        for name in new:
            expect(page.locator(f'[data-run="{name}"]')).to_contain_text("ok", timeout=120_000)
            assert json.loads((runs / name / "metrics.json").read_text())["status"] == "ok"
        tab2.screenshot(path=SHOTS / "10-two-tabs.png", full_page=True)
        assert not outside, f"the page asked for outside resources: {outside}"
    finally:
        _stop_server(server)
    log_text = log.read_text()
    assert "Traceback" not in log_text, log_text[-3000:]


def _csv_case():
    """A case with a bathymetry/paddle CSV parameter (the flume scenes), or None while there is none."""
    from cases import case_names, get_case

    for name in case_names():
        if any(f.kind == "csv" for f in form_spec(get_case(name))):
            return name
    return None


@pytest.mark.skipif(_csv_case() is None,
                    reason="no case has a bathymetry/paddle CSV parameter yet (the flume scenes, issue 14)")
def test_gui_csv_upload_inline_error(browser, tmp_path):
    """A malformed bathymetry upload shows the row inline and disables Run; a good one clears it."""
    from playwright.sync_api import expect

    expect.set_options(timeout=30_000)  # a loaded 2-core CI machine re-renders the form in seconds, not ms

    from cases import get_case

    case_name = _csv_case()
    field = next(f for f in form_spec(get_case(case_name)) if f.kind == "csv")
    cols = csv_columns(get_case(case_name))[field.name][0]
    bad, good = tmp_path / "bad.csv", tmp_path / "good.csv"
    bad.write_text(f"{cols[0]},{cols[1]}\n0,0\n1,abc\n")
    good.write_text(f"{cols[0]},{cols[1]}\n0,0\n1,0.1\n2,0.2\n")
    port, log = _free_port(), tmp_path / "server.log"
    server = _start_server(tmp_path / "runs", port, log)
    try:
        page = browser.new_page(viewport={"width": 1500, "height": 1100})
        page.goto(f"http://127.0.0.1:{port}/")
        case = page.get_by_label("Case", exact=True)
        case.wait_for(timeout=30_000)
        _pick(page, "Case", case_name)
        upload = page.get_by_label(f"upload {field.name} CSV", exact=True)
        upload.set_input_files(str(bad))
        expect(page.get_by_text("line 3: column ")).to_be_visible(timeout=20_000)
        expect(page.get_by_role("button", name="Run", exact=True)).to_be_disabled()
        page.screenshot(path=SHOTS / "11-bad-upload.png", full_page=True)
        upload.set_input_files(str(good))
        expect(page.get_by_text("line 3: column ")).to_have_count(0, timeout=20_000)
        expect(page.get_by_label(field.name, exact=True)).to_have_value(re.compile(r"\.gui/uploads/"),
                                                                        timeout=20_000)
        assert list((tmp_path / "runs" / ".gui" / "uploads").glob(f"{case_name}-{field.name}-*.csv"))
        page.screenshot(path=SHOTS / "12-good-upload.png", full_page=True)
    finally:
        _stop_server(server)


def test_gui_refuses_a_busy_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        s.listen()
        port = s.getsockname()[1]
        r = subprocess.run([sys.executable, "-m", "sph", "gui", "--port", str(port), "--no-browser"],
                           capture_output=True, text=True, cwd=ROOT, timeout=60,
                           env=dict(os.environ, PYTHONPATH=str(ROOT)))
    assert r.returncode == 2 and r.stderr.strip().startswith(f"sph: error: --port {port}")
    assert len(r.stderr.strip().splitlines()) == 1

