"""Runs of the GUI: a queue of ``python -m sph run`` subprocesses writing into DIR.

Each run is ``sys.executable -m sph run CASE --set K=V ... --out DIR/<case>-<timestamp>/``, so
its folder holds exactly what the CLI writes.  The GUI's own bookkeeping lives beside it in
``DIR/.gui/runs/<name>.json`` (case, parameters, status, times), ``<name>.log`` (the run's
stdout and stderr) and ``<name>.progress.json`` (written by the run loop through
``SPH_PROGRESS_FILE``, see ``sph.simulation``).  The runs list is read back from these files,
so it survives a browser reload and a server restart; runs still queued when the server
stopped are queued again.

The manager never blocks: :meth:`RunManager.poll` (called by the server every half second)
reaps finished processes and starts queued ones.  Folder names are claimed with an atomic
``mkdir``, so two tabs (or two servers) pressing Run in the same second get two folders.
"""
from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

from .model import read_metrics

ACTIVE = ("queued", "running")
KILL_AFTER_S = 10.0       # SIGKILL a run that has not stopped this long after SIGTERM


def _write_json(path: Path, obj: dict) -> None:
    tmp = path.with_name(f".{path.name}.{os.getpid()}.{threading.get_ident()}.tmp")
    tmp.write_text(json.dumps(obj, indent=1))
    os.replace(tmp, path)


def _read_json(path: Path) -> dict | None:
    try:
        return json.loads(Path(path).read_text())
    except (OSError, ValueError):
        return None


def _pid_runs(pid: int | None, folder: Path) -> bool:
    """Whether process ``pid`` is alive and is the run writing ``folder`` (not a reused pid)."""
    if not pid:
        return False
    try:
        cmd = Path(f"/proc/{pid}/cmdline").read_bytes().split(b"\0")
    except OSError:
        return False
    return str(folder).encode() in cmd


def _last_line(path: Path) -> str:
    try:
        lines = [ln.strip() for ln in Path(path).read_text(errors="replace").splitlines() if ln.strip()]
    except OSError:
        return ""
    for ln in reversed(lines):
        if ln.startswith("sph: error:") or ln.startswith("sph:"):
            return ln
    return lines[-1] if lines else ""


class RunManager:
    """Queue and track runs under ``root``; ``max_parallel`` of them at a time."""

    def __init__(self, root, max_parallel: int = 1, python: str | None = None, env: dict | None = None):
        self.root = Path(root).resolve()
        self.meta_dir = self.root / ".gui" / "runs"
        self.meta_dir.mkdir(parents=True, exist_ok=True)
        self.max_parallel = max(1, int(max_parallel))
        self.python = python or sys.executable
        self.env = dict(os.environ if env is None else env)
        self._lock = threading.RLock()
        self._procs: dict[str, subprocess.Popen] = {}
        self._term_sent: dict[str, float] = {}
        self._first_progress: dict[str, tuple[float, float]] = {}
        self.meta: dict[str, dict] = {}
        self._load()

    # ------------------------------------------------------------------ bookkeeping
    def _meta_path(self, name: str) -> Path:
        return self.meta_dir / f"{name}.json"

    def log_path(self, name: str) -> Path:
        return self.meta_dir / f"{name}.log"

    def progress_path(self, name: str) -> Path:
        return self.meta_dir / f"{name}.progress.json"

    def folder(self, name: str) -> Path:
        return self.root / name

    def _save(self, name: str) -> None:
        _write_json(self._meta_path(name), self.meta[name])

    def _load(self) -> None:
        """Read the runs back from DIR: the GUI's records, then folders any `sph run --out` wrote."""
        for p in sorted(self.meta_dir.glob("*.json")):
            if p.name.endswith(".progress.json"):
                continue
            m = _read_json(p)
            if not m or "name" not in m:
                continue
            self.meta[m["name"]] = m
            if m.get("status") == "running" and not _pid_runs(m.get("pid"), self.folder(m["name"])):
                self._resolve(m["name"], None, server_gone=True)
        for d in sorted(self.root.iterdir()):
            if d.is_dir() and not d.name.startswith(".") and d.name not in self.meta:
                metrics = read_metrics(d)
                if metrics is not None:
                    self.meta[d.name] = {"name": d.name, "case": metrics.get("case", ""), "sets": [],
                                         "status": metrics.get("status", "error"),
                                         "message": metrics.get("reason", ""),
                                         "submitted": d.stat().st_mtime, "external": True}

    # ------------------------------------------------------------------ actions
    def submit(self, case: str, sets: list[str], vtk: bool = True) -> str:
        """Queue a run of ``case`` with ``--set`` pairs; returns its name (the folder under DIR)."""
        stamp = time.strftime("%Y%m%d-%H%M%S")
        with self._lock:
            for k in range(1, 10_000):
                name = f"{case}-{stamp}" + ("" if k == 1 else f"-{k}")
                try:
                    self.folder(name).mkdir(parents=True, exist_ok=False)
                    break
                except FileExistsError:
                    continue
            self.meta[name] = {"name": name, "case": case, "sets": list(sets), "vtk": bool(vtk),
                               "status": "queued",
                               "message": "", "submitted": time.time(), "started": None, "finished": None,
                               "pid": None, "returncode": None, "cancel_requested": False}
            self._save(name)
        self.poll()
        return name

    def command(self, name: str) -> list[str]:
        m = self.meta[name]
        cmd = [self.python, "-m", "sph", "run", m["case"]]
        for kv in m["sets"]:
            cmd += ["--set", kv]
        cmd += ["--out", str(self.folder(name)), "--no-progress"]
        if m.get("vtk"):
            cmd.append("--vtk")
        return cmd

    def _start(self, name: str) -> None:
        m = self.meta[name]
        env = dict(self.env, SPH_PROGRESS_FILE=str(self.progress_path(name)))
        self.folder(name).mkdir(parents=True, exist_ok=True)
        with open(self.log_path(name), "ab") as log:
            # a session of its own: Ctrl-C on the server reaches the runs only through shutdown()
            p = subprocess.Popen(self.command(name), stdout=log, stderr=subprocess.STDOUT, env=env,
                                 stdin=subprocess.DEVNULL, start_new_session=True)
        self._procs[name] = p
        m.update(status="running", started=time.time(), pid=p.pid)
        self._save(name)

    def cancel(self, name: str) -> bool:
        """Cancel a queued run, or stop a running one with SIGTERM (its folder is kept)."""
        with self._lock:
            m = self.meta.get(name)
            if not m or m.get("status") not in ACTIVE:
                return False
            m["cancel_requested"] = True
            if m["status"] == "queued":
                m.update(status="cancelled", finished=time.time(), message="cancelled before it started")
            else:
                self._signal(name, signal.SIGTERM)
                self._term_sent[name] = time.monotonic()
            self._save(name)
            return True

    def _signal(self, name: str, sig) -> None:
        p = self._procs.get(name)
        pid = p.pid if p is not None else self.meta[name].get("pid")
        if p is not None and p.poll() is not None:
            return
        if p is None and not _pid_runs(pid, self.folder(name)):
            return
        try:
            os.kill(pid, sig)
        except (ProcessLookupError, TypeError):
            pass

    def poll(self) -> None:
        """Reap finished runs, escalate ignored cancels, start queued runs while slots are free."""
        with self._lock:
            for name in [n for n, m in self.meta.items() if m.get("status") == "running"]:
                p = self._procs.get(name)
                if p is not None:
                    rc = p.poll()
                    if rc is not None:
                        self._procs.pop(name, None)
                        self._resolve(name, rc)
                        continue
                elif not _pid_runs(self.meta[name].get("pid"), self.folder(name)):
                    self._resolve(name, None)    # adopted from an earlier server, now gone
                    continue
                sent = self._term_sent.get(name)
                if sent is not None and time.monotonic() - sent > KILL_AFTER_S:
                    self._signal(name, signal.SIGKILL)
                    self._term_sent.pop(name, None)
            running = sum(1 for m in self.meta.values() if m.get("status") == "running")
            queued = sorted((m for m in self.meta.values() if m.get("status") == "queued"),
                            key=lambda m: m["submitted"])
            for m in queued[: max(0, self.max_parallel - running)]:
                self._start(m["name"])

    def _resolve(self, name: str, rc: int | None, server_gone: bool = False) -> None:
        """The final status of a run from its exit code, its metrics.json and whether it was cancelled."""
        m = self.meta[name]
        metrics = read_metrics(self.folder(name))
        prog = _read_json(self.progress_path(name)) or {}
        where = f" at step {prog['step']}, t = {prog['t']:.4g} s" if "step" in prog and "t" in prog else ""
        if m.get("cancel_requested"):
            status, msg = "cancelled", m.get("message") or f"cancelled{where}; what it wrote is kept"
        elif metrics is not None and metrics.get("status") == "ok" and rc in (0, None):
            status, msg = "ok", ""
        elif metrics is not None and metrics.get("status") == "diverged":
            status, msg = "diverged", metrics.get("reason", "")
        elif server_gone or rc is None:
            status, msg = "error", f"the server stopped before the run finished{where}"
        else:
            status, msg = "error", _last_line(self.log_path(name)) or f"exit code {rc}"
        m.update(status=status, message=msg, returncode=rc, finished=time.time())
        self._term_sent.pop(name, None)
        self._save(name)

    def shutdown(self, timeout: float = 5.0) -> None:
        """Stop running runs (they are marked cancelled: the server stopped); queued runs stay queued."""
        with self._lock:
            names = [n for n, m in self.meta.items() if m.get("status") == "running"]
            for n in names:
                self.meta[n].update(cancel_requested=True, message="cancelled: the server stopped")
                self._signal(n, signal.SIGTERM)
            t0 = time.monotonic()
            for n in names:
                p = self._procs.get(n)
                if p is None:
                    continue
                try:
                    p.wait(max(0.1, timeout - (time.monotonic() - t0)))
                except subprocess.TimeoutExpired:
                    p.kill()
                    p.wait()
            self.poll_finished_only()

    def poll_finished_only(self) -> None:
        for name in [n for n, m in self.meta.items() if m.get("status") == "running"]:
            p = self._procs.pop(name, None)
            self._resolve(name, None if p is None else p.returncode)

    # ------------------------------------------------------------------ views
    def progress(self, name: str) -> dict:
        """Fraction done (simulated time / t_end), steps, elapsed and estimated remaining wall time."""
        m = self.meta[name]
        status = m.get("status")
        prog = _read_json(self.progress_path(name)) or {}
        frac = 0.0
        if prog.get("t_end"):
            frac = min(1.0, max(0.0, float(prog["t"]) / float(prog["t_end"])))
        if status == "ok":
            frac = 1.0
        started, finished = m.get("started"), m.get("finished")
        elapsed = ((finished or time.time()) - started) if started else 0.0
        # the rate since the first progress seen after step 0, so that JIT compilation (in the
        # first step) does not inflate the estimate
        eta = None
        if status == "running" and prog.get("step") and prog.get("t_end"):
            first = self._first_progress.setdefault(name, (float(prog["t"]), float(prog["elapsed_s"])))
            dt_sim, dt_wall = float(prog["t"]) - first[0], float(prog["elapsed_s"]) - first[1]
            if dt_sim > 0 and dt_wall > 0:
                eta = dt_wall / dt_sim * (float(prog["t_end"]) - float(prog["t"]))
        return {"fraction": frac, "t": prog.get("t"), "t_end": prog.get("t_end"), "step": prog.get("step"),
                "elapsed_s": elapsed, "eta_s": eta}

    def runs(self) -> list[dict]:
        """Every run, newest first, each with its record and progress."""
        with self._lock:
            out = []
            for name, m in self.meta.items():
                out.append({**m, **self.progress(name), "folder": str(self.folder(name))})
        return sorted(out, key=lambda r: r.get("submitted") or 0.0, reverse=True)
