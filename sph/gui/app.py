"""The trame (Vuetify 3) page: set up a case, run it in a worker process, post-process it.

Every state variable is prefixed ``gui_`` (a state named like a JavaScript keyword, e.g. a
parameter called ``case``, would break the page's templates).  Parameter values live in
``gui_v_<module>__<parameter>``, one per field of every case, and the form of each case is
built once and shown with ``v-if``.  Runs are subprocesses (:mod:`sph.gui.runner`); pictures
are drawn in one worker thread (:mod:`sph.gui.figures`), so the page stays responsive.
"""
from __future__ import annotations

import asyncio
import concurrent.futures
import hashlib
import sys
import time
from pathlib import Path

from aiohttp import web

from . import figures
from .model import (
    MAX_UPLOAD_BYTES,
    PathRefused,
    UploadError,
    csv_columns,
    form_spec,
    form_values,
    metric_rows,
    parse_csv_upload,
    read_metrics,
    run_files,
    safe_path,
    store_upload,
    validate_form,
    value_text,
)
from .runner import ACTIVE, RunManager

FILES_ROUTE = "/sph-files/"
REPORT_ROUTE = "/sph-report/"
FIELDS = ("speed", "pressure", "density", "temperature")


def _var(mod_name: str, field: str, what: str = "v") -> str:
    return f"gui_{what}_{mod_name}__{field}"


def _duration(s) -> str:
    if s is None:
        return "—"
    s = float(s)
    return f"{s:.0f} s" if s < 120 else f"{s / 60:.1f} min"


def file_response(root: Path, rel: str, download: bool) -> web.StreamResponse:
    """A file under the runs folder, or 403 for a path that would leave it, 404 when missing."""
    try:
        p = safe_path(root, rel)
    except PathRefused as e:
        return web.Response(status=403, text=str(e))
    if not p.is_file():
        return web.Response(status=404, text="no such file")
    headers = {"Cache-Control": "no-store"}
    if download:
        headers["Content-Disposition"] = f'attachment; filename="{p.name}"'
    return web.FileResponse(p, headers=headers)


class App:
    """One GUI server over one runs folder."""

    def __init__(self, runs_dir, report_dir=None, server_name: str = "sph-gui"):
        from trame.app import get_server

        from cases import case_names, get_case

        self.root = Path(runs_dir).resolve()
        self.root.mkdir(parents=True, exist_ok=True)
        self.cache = self.root / ".gui" / "cache"
        self.report_dir = Path(report_dir).resolve() if report_dir else None
        self.manager = RunManager(self.root)
        self.cases = {name: get_case(name) for name in case_names()}
        self.specs = {name: form_spec(mod) for name, mod in self.cases.items()}
        self.pool = concurrent.futures.ThreadPoolExecutor(max_workers=1, thread_name_prefix="sph-gui-draw")
        self._shown = {}          # what the post-process panel last drew, to redraw only on change
        self.server = get_server(server_name, client_type="vue3")
        self.state, self.ctrl = self.server.state, self.server.controller
        self._init_state()
        self._bind()
        self._build_ui()

    # ------------------------------------------------------------------ helpers
    @staticmethod
    def mod_name(case: str) -> str:
        return case.replace("-", "_")

    def url(self, path: Path, download: bool = False) -> str:
        rel = Path(path).resolve().relative_to(self.root).as_posix()
        q = f"?v={int(Path(path).stat().st_mtime_ns)}" if Path(path).exists() else ""
        if download:
            q += ("&" if q else "?") + "download=1"
        return FILES_ROUTE + rel + q

    def values(self, case: str) -> dict[str, str]:
        mn = self.mod_name(case)
        out = {}
        for f in self.specs[case]:
            v = self.state[_var(mn, f.name)]
            out[f.name] = value_text(bool(v)) if f.kind == "bool" else ("" if v is None else str(v))
        return out

    def _draw(self, fn, *args):
        """Run a drawing function in the drawing thread; the awaitable gives its result or None."""
        loop = asyncio.get_event_loop()

        async def go():
            try:
                return await loop.run_in_executor(self.pool, fn, *args)
            except Exception as e:  # noqa: BLE001 - a picture that fails is reported, not fatal
                print(f"sph gui: drawing failed: {type(e).__name__}: {e}", file=sys.stderr)
                return None
        return go()

    # ------------------------------------------------------------------ state
    def _init_state(self):
        s = self.state
        names = list(self.cases)
        first = names[0]
        s.gui_cases = names
        s.gui_case = first
        s.gui_case_info = {}
        for case, specs in self.specs.items():
            mn = self.mod_name(case)
            defaults = self.cases[case].Config()
            for f in specs:
                v = getattr(defaults, f.name)
                s[_var(mn, f.name)] = bool(v) if f.kind == "bool" else value_text(v)
                if f.kind == "csv":
                    s[_var(mn, f.name, "upload")] = None
                    s[_var(mn, f.name, "text")] = self._csv_text(value_text(v))
        s.gui_err = {}
        s.gui_form_err = ""
        s.gui_invalid = False
        s.gui_vtk = True
        s.gui_preview_src = ""
        s.gui_preview_msg = ""
        s.gui_runs = []
        s.gui_selected = None
        s.gui_sel = {"name": "", "status": "", "message": "", "progress": 0, "detail": "",
                     "can_cancel": False}
        s.gui_compare = None
        s.gui_compare_items = []
        s.gui_metrics = []
        s.gui_metric_heads = []
        s.gui_plot_srcs = []
        s.gui_pfields = []
        s.gui_pfield = "speed"
        s.gui_frame_times = []
        s.gui_frame = 0
        s.gui_frame_src = ""
        s.gui_series_files = []
        s.gui_series_file = None
        s.gui_series_src = ""
        s.gui_files = []
        s.gui_report_url = ""
        s.gui_upload_limit = f"uploads up to {MAX_UPLOAD_BYTES // 1024} KiB, CSV with a header row"

    def _csv_text(self, value: str) -> str:
        p = Path(value) if value else None
        try:
            if p is not None and p.is_file() and p.stat().st_size <= MAX_UPLOAD_BYTES:
                return p.read_text()
        except OSError:
            pass
        return ""

    # ------------------------------------------------------------------ reactions
    def _bind(self):
        s, ctrl = self.state, self.ctrl
        all_values = [_var(self.mod_name(c), f.name) for c, sp in self.specs.items() for f in sp]
        s.change("gui_case")(lambda **_: self.on_case())
        s.change(*all_values)(lambda **_: self.on_values())
        uploads = [(c, f.name) for c, sp in self.specs.items() for f in sp if f.kind == "csv"]
        for case, name in uploads:
            var = _var(self.mod_name(case), name, "upload")
            s.change(var)(lambda case=case, name=name, **_: self.on_upload(case, name))
        s.change("gui_selected", "gui_compare")(lambda **_: self.on_selected(force=True))
        s.change("gui_pfield", "gui_frame")(lambda **_: self.on_frame())
        s.change("gui_series_file")(lambda **_: self.on_series())
        ctrl.gui_run = self.on_run
        ctrl.gui_cancel = self.on_cancel
        ctrl.gui_quick = self.on_quick
        ctrl.gui_defaults = self.on_defaults
        ctrl.gui_preview = self.on_preview
        ctrl.gui_apply_csv = self.on_apply_csv
        ctrl.on_server_bind.add(self._routes)
        ctrl.on_server_ready.add(self._ready)

    def _routes(self, wslink_server):
        async def files(request):
            return file_response(self.root, request.match_info["tail"], "download" in request.query)

        routes = [web.get(FILES_ROUTE + "{tail:.*}", files)]
        if self.report_dir is not None and (self.report_dir / "index.html").is_file():
            report = self.report_dir

            async def report_file(request):
                return file_response(report, request.match_info["tail"] or "index.html", False)
            routes.append(web.get(REPORT_ROUTE + "{tail:.*}", report_file))
            self.state.gui_report_url = REPORT_ROUTE + "index.html"
        wslink_server.app.add_routes(routes)

    def _ready(self, **_):
        self.on_case()
        self.refresh_runs()
        self._tick_task = asyncio.get_event_loop().create_task(self._ticker())

    async def _ticker(self):
        while True:
            await asyncio.sleep(0.5)
            try:
                self.manager.poll()
                with self.state:
                    self.refresh_runs()
            except Exception as e:  # noqa: BLE001 - keep serving whatever one refresh did
                print(f"sph gui: refresh failed: {type(e).__name__}: {e}", file=sys.stderr)

    def on_case(self):
        case = self.state.gui_case
        mod = self.cases.get(case)
        if mod is None:
            return
        doc = (mod.__doc__ or "").strip().split("\n\n")[0].replace("\n", " ")
        self.state.gui_case_info = {"description": getattr(mod, "DESCRIPTION", ""),
                                    "equations": getattr(mod, "EQUATIONS", ""), "doc": doc,
                                    "has_csv": any(f.kind == "csv" for f in self.specs[case])}
        self.state.gui_preview_src = ""
        self.state.gui_preview_msg = ""
        self.on_values()

    def on_values(self):
        case = self.state.gui_case
        mod = self.cases.get(case)
        if mod is None:
            return
        errors, cfg, _ = validate_form(mod, self.values(case), case)
        keep = {k: v for k, v in (self.state.gui_err or {}).items() if k.startswith("upload:")}
        self.state.gui_err = {**{k: v for k, v in errors.items() if k}, **keep}
        self.state.gui_form_err = errors.get("", "")
        self.state.gui_invalid = bool(errors) or bool(keep)
        if cfg is not None and self.state.gui_case_info.get("has_csv"):
            self.on_preview()

    def on_quick(self):
        self._fill(self.cases[self.state.gui_case].Config.quick())

    def on_defaults(self):
        self._fill(self.cases[self.state.gui_case].Config())

    def _fill(self, cfg):
        mn = self.mod_name(self.state.gui_case)
        kinds = {f.name: f.kind for f in self.specs[self.state.gui_case]}
        for k, v in form_values(cfg).items():
            self.state[_var(mn, k)] = (v == "true") if kinds[k] == "bool" else v

    def _set_csv(self, case: str, name: str, content, origin: str) -> None:
        mod, mn = self.cases[case], self.mod_name(case)
        err = dict(self.state.gui_err or {})
        err.pop(f"upload:{name}", None)
        try:
            df = parse_csv_upload(content, name, *csv_columns(mod)[name], origin=origin)
        except UploadError as e:
            err[f"upload:{name}"] = str(e)
            self.state.gui_err = err
            self.state.gui_invalid = True
            return
        path = store_upload(df, self.root, case, name)
        self.state.gui_err = err
        self.state[_var(mn, name, "text")] = path.read_text()
        self.state[_var(mn, name)] = str(path)     # triggers validation (the case's own checks) and preview

    def on_upload(self, case: str, name: str):
        from trame.app.file_upload import ClientFile

        var = _var(self.mod_name(case), name, "upload")
        raw = self.state[var]
        if isinstance(raw, list):
            raw = raw[0] if raw else None
        if not raw:
            return
        f = ClientFile(raw)
        size = f.size or 0
        if size > MAX_UPLOAD_BYTES:
            err = dict(self.state.gui_err or {})
            err[f"upload:{name}"] = (f"{name} upload: file of {size} bytes is larger than the "
                                     f"{MAX_UPLOAD_BYTES} byte limit")
            self.state.gui_err, self.state.gui_invalid = err, True
            return
        self._set_csv(case, name, f.content or b"", f"{name} upload ({f.name})")

    def on_apply_csv(self, name: str):
        case = self.state.gui_case
        self._set_csv(case, name, self.state[_var(self.mod_name(case), name, "text")] or "", f"{name} text")

    def on_preview(self):
        case = self.state.gui_case
        mod = self.cases[case]
        errors, cfg, sets = validate_form(mod, self.values(case), case)
        if cfg is None:
            self.state.gui_preview_msg = "fix the parameters first"
            return
        key = hashlib.sha256(repr((case, sets)).encode()).hexdigest()[:12]
        path = self.cache / "preview" / f"{case}-{key}.png"
        self.state.gui_preview_msg = "drawing the scene at t = 0 ..."

        async def go():
            out = path if path.exists() else await self._draw(figures.scene_preview, mod, cfg, path)
            with self.state:
                if self.state.gui_case == case:
                    self.state.gui_preview_src = self.url(out) if out else ""
                    self.state.gui_preview_msg = "" if out else "no preview for this case"
        asyncio.get_event_loop().create_task(go())

    def on_run(self):
        case = self.state.gui_case
        errors, cfg, sets = validate_form(self.cases[case], self.values(case), case)
        if errors or any(k.startswith("upload:") for k in (self.state.gui_err or {})):
            self.on_values()
            return
        name = self.manager.submit(case, sets, vtk=bool(self.state.gui_vtk))
        self.state.gui_selected = name
        self.refresh_runs()

    def on_cancel(self, name=None):
        """Cancel the run the clicking tab showed (named by the click, not by the shared state)."""
        name = name or self.state.gui_selected
        if name:
            self.manager.cancel(name)
            self.manager.poll()
            self.refresh_runs()

    # ------------------------------------------------------------------ runs and post-processing
    def refresh_runs(self):
        runs = self.manager.runs()
        items = []
        for r in runs:
            items.append({"name": r["name"], "case": r.get("case", ""), "status": r.get("status", ""),
                          "progress": int(round(100 * r["fraction"])), "sets": " ".join(r.get("sets") or [])})
        if items != self.state.gui_runs:
            self.state.gui_runs = items
            self.state.gui_compare_items = [i["name"] for i in items if i["status"] == "ok"]
        sel = next((r for r in runs if r["name"] == self.state.gui_selected), None)
        if sel is None and runs:
            sel = runs[0]
            self.state.gui_selected = sel["name"]
        if sel is None:
            return
        st = sel.get("status", "")
        detail = [f"simulated t = {sel['t']:.4g} / {sel['t_end']:.4g} s" if sel.get("t_end") else None,
                  f"steps {sel['step']}" if sel.get("step") is not None else None,
                  f"elapsed {_duration(sel['elapsed_s'])}" if sel.get("started") else None,
                  f"about {_duration(sel['eta_s'])} left" if sel.get("eta_s") is not None else None]
        info = {"name": sel["name"], "case": sel.get("case", ""), "status": st,
                "message": sel.get("message", ""),
                "progress": int(round(100 * sel["fraction"])), "detail": ", ".join(d for d in detail if d),
                "can_cancel": st in ACTIVE, "sets": " ".join(sel.get("sets") or []) or "defaults"}
        if info != self.state.gui_sel:
            self.state.gui_sel = info
        self.on_selected()

    def on_selected(self, force: bool = False):
        """Redraw the post-process panel when the selected run (or the one compared) changed state."""
        name, other = self.state.gui_selected, self.state.gui_compare
        meta = self.manager.meta.get(name) if name else None
        if meta is None:
            return
        key = (name, meta.get("status"), other)
        if not force and self._shown.get("key") == key:
            return
        self._shown["key"] = key
        folder = self.manager.folder(name)
        mod = self.cases.get(meta.get("case", ""))
        self.state.gui_files = [{"name": f["name"], "url": FILES_ROUTE + f["rel"] + "?download=1",
                                 "size": f"{f['size'] / 1024:.1f} KiB"} for f in run_files(folder, self.root)]
        runs = [(name, folder)]
        if other and other != name and other in self.manager.meta:
            runs.append((other, self.manager.folder(other)))
        metrics = [read_metrics(f) for _, f in runs]
        self.state.gui_metric_heads = [n for n, _ in runs]
        self.state.gui_metrics = metric_rows(metrics, mod=mod) if metrics[0] else []
        csvs = sorted(p.name for p in folder.glob("*.csv"))
        self.state.gui_series_files = csvs
        if self.state.gui_series_file not in csvs:
            prefer = [c for c in csvs if c.startswith("gauges")] or csvs
            self.state.gui_series_file = prefer[0] if prefer else None
        frames = []
        pvd = sorted((folder / "vtk").glob("*.pvd")) if (folder / "vtk").is_dir() else []
        if pvd:
            from sph.render import _pvd_entries

            frames = [t for t, _ in _pvd_entries(pvd[0])]
        self.state.gui_frame_times = frames
        if self.state.gui_frame >= len(frames):
            self.state.gui_frame = max(0, len(frames) - 1)
        self.state.gui_plot_srcs = []
        self.state.gui_frame_src = ""
        if meta.get("status") in ACTIVE:
            return
        self._draw_plots(runs)
        self.on_series()
        self.on_frame()

    def _draw_plots(self, runs):
        jobs = []
        for label, folder in runs:
            m = self.manager.meta.get(label, {})
            mod = self.cases.get(m.get("case", ""))
            if mod is not None and m.get("status") == "ok":
                jobs.append((label, mod, folder, self.cache / label / "plot.png"))

        key = self._shown.get("key")

        async def go():
            srcs = []
            for label, mod, folder, path in jobs:
                out = path if path.exists() else await self._draw(figures.case_plot, mod, folder, path)
                if out:
                    srcs.append({"label": label, "src": self.url(out)})
            with self.state:
                if self._shown.get("key") == key:       # not a stale answer for an earlier selection
                    self.state.gui_plot_srcs = srcs
        asyncio.get_event_loop().create_task(go())

    def on_series(self):
        name, file = self.state.gui_selected, self.state.gui_series_file
        if not name or not file:
            self.state.gui_series_src = ""
            return
        runs = [(name, self.manager.folder(name))]
        other = self.state.gui_compare
        if other and other != name and other in self.manager.meta:
            runs.append((other, self.manager.folder(other)))
        tag = hashlib.sha256(repr([r for r, _ in runs]).encode()).hexdigest()[:10]
        path = self.cache / name / f"series-{Path(file).stem}-{tag}.png"

        async def go():
            out = await self._draw(figures.time_series, runs, file, path)
            with self.state:
                # not a stale answer for an earlier selection
                if (self.state.gui_selected, self.state.gui_series_file) == (name, file):
                    self.state.gui_series_src = self.url(out) if out else ""
        asyncio.get_event_loop().create_task(go())

    def on_frame(self):
        name, times = self.state.gui_selected, self.state.gui_frame_times or []
        if not name or not times:
            self.state.gui_frame_src = ""
            return
        k = min(max(int(self.state.gui_frame or 0), 0), len(times) - 1)
        field = self.state.gui_pfield or "speed"
        folder = self.manager.folder(name)
        path = self.cache / name / f"frame-{field}-{k:05d}.png"

        async def go():
            out = path if path.exists() else await self._draw(figures.particle_frame, folder, field,
                                                              times[k], path)
            with self.state:
                if self.state.gui_selected == name:
                    self.state.gui_frame_src = self.url(out) if out else ""
                    if out is None and field != "speed":
                        self.state.gui_pfield = "speed"   # this run has no such field
        asyncio.get_event_loop().create_task(go())

    # ------------------------------------------------------------------ layout
    def _build_ui(self):
        from trame.ui.vuetify3 import SinglePageLayout
        from trame.widgets import html
        from trame.widgets import vuetify3 as v3

        with SinglePageLayout(self.server, full_height=True) as layout:
            layout.title.set_text("SPH verification workbench")
            layout.footer.hide()
            with layout.toolbar:
                v3.VSpacer()
                html.A("verification report", href=("gui_report_url",), target="_blank",
                       v_if="gui_report_url", classes="mr-4 text-white")
                html.Span(f"runs in {self.root}", classes="text-caption mr-4")
            with layout.content:
                with v3.VContainer(fluid=True):
                    with v3.VRow():
                        with v3.VCol(cols=12, md=4):
                            self._setup_card(v3, html)
                        with v3.VCol(cols=12, md=8):
                            self._runs_card(v3, html)
                            self._post_card(v3, html)
        self.layout = layout

    def _setup_card(self, v3, html):
        with v3.VCard(title="Set up"):
            with v3.VCardText():
                v3.VSelect(label="Case", v_model=("gui_case",), items=("gui_cases",), density="compact")
                html.P("{{ gui_case_info.description }}", classes="text-body-2")
                html.P("paper equations {{ gui_case_info.equations }}", v_if="gui_case_info.equations",
                       classes="text-caption")
                html.P("{{ gui_case_info.doc }}", classes="text-caption text-medium-emphasis")
                for case, specs in self.specs.items():
                    mn = self.mod_name(case)
                    with html.Div(v_if=f"gui_case === '{case}'"):
                        for f in specs:
                            self._field(v3, html, mn, f)
                html.Div("{{ gui_form_err }}", v_if="gui_form_err", role="alert",
                         classes="text-error text-body-2")
                v3.VCheckbox(label="write VTK frames and pictures (--vtk)", v_model=("gui_vtk",),
                             density="compact",
                             hide_details=True)
                with v3.VCardActions():
                    v3.VBtn("Run", click=self.ctrl.gui_run, disabled=("gui_invalid",), color="primary",
                            variant="flat")
                    v3.VBtn("Quick values", click=self.ctrl.gui_quick, variant="text")
                    v3.VBtn("Defaults", click=self.ctrl.gui_defaults, variant="text")
                    v3.VBtn("Preview", click=self.ctrl.gui_preview, disabled=("gui_invalid",), variant="text")
                html.Div("{{ gui_preview_msg }}", v_if="gui_preview_msg", classes="text-caption")
                html.Img(src=("gui_preview_src",), v_if="gui_preview_src", alt="the scene at t = 0",
                         style="max-width: 100%")

    def _field(self, v3, html, mn, f):
        var = _var(mn, f.name)
        err = f"gui_err['{f.name}'] || []"
        if f.kind == "choice":
            v3.VSelect(label=f.name, v_model=(var,), items=(list(f.choices),), hint=f.hint,
                       persistent_hint=True,
                       error_messages=(err,), density="compact", classes="mb-2")
        elif f.kind == "bool":
            v3.VCheckbox(label=f.name, v_model=(var,), hint=f.hint, persistent_hint=True,
                         error_messages=(err,),
                         density="compact", classes="mb-2")
        else:
            v3.VTextField(label=f.name, v_model=(var,), hint=f.hint, persistent_hint=True,
                          error_messages=(err,),
                          suffix=f.unit or None, density="compact", classes="mb-2", spellcheck="false")
        if f.kind == "csv":
            up_err = f"gui_err['upload:{f.name}'] || []"
            v3.VFileInput(label=f"upload {f.name} CSV", v_model=(_var(mn, f.name, "upload"),),
                          accept=".csv,text/csv",
                          hint=("gui_upload_limit",), persistent_hint=True, error_messages=(up_err,),
                          density="compact", show_size=True)
            v3.VTextarea(label=f"edit {f.name} CSV", v_model=(_var(mn, f.name, "text"),), rows=4,
                         auto_grow=False,
                         density="compact", spellcheck="false", classes="mt-2")
            v3.VBtn(f"Apply {f.name}", click=(self.ctrl.gui_apply_csv, f"['{f.name}']"), size="small",
                    variant="tonal", classes="mb-3")

    def _runs_card(self, v3, html):
        with v3.VCard(title="Runs", classes="mb-4"):
            with v3.VCardText():
                with v3.VRow(dense=True):
                    with v3.VCol(cols=12, sm=5):
                        html.Div("no runs yet in this folder", v_if="gui_runs.length === 0",
                                 classes="text-caption")
                        with v3.VList(density="compact", max_height=260, classes="overflow-y-auto",
                                      raw_attrs=['aria-label="runs"']):
                            with v3.VListItem(v_for="r in gui_runs", key="r.name", value=("r.name",),
                                              active=("r.name === gui_selected",),
                                              click="gui_selected = r.name",
                                              raw_attrs=[':data-run="r.name"']):
                                html.Div("{{ r.name }}", classes="text-body-2")
                                html.Div("{{ r.status }} "
                                         "{{ r.status === 'running' ? r.progress + ' %' : '' }}"
                                         " {{ r.sets }}", classes="text-caption")
                    with v3.VCol(cols=12, sm=7, v_show="gui_sel.name"):
                        html.Div("{{ gui_sel.name }}", classes="text-subtitle-1",
                                 raw_attrs=['id="gui-sel-name"'])
                        html.Div("{{ gui_sel.case }}: {{ gui_sel.sets }}", v_if="gui_sel.name",
                                 classes="text-caption")
                        with html.Div(classes="my-2"):
                            html.Span("status: ", classes="text-body-2")
                            html.Span("{{ gui_sel.status }}", raw_attrs=['id="gui-status"', 'role="status"'],
                                      classes=("{'text-success': gui_sel.status === 'ok', 'text-error': "
                                               "['diverged', 'error'].includes(gui_sel.status), "
                                               "'font-weight-bold': true}",))
                        v3.VProgressLinear(model_value=("gui_sel.progress",), height=18, color="primary",
                                           raw_attrs=['aria-label="run progress"'],
                                           striped=("gui_sel.status === 'running'",))
                        html.Div("{{ gui_sel.progress }} %   {{ gui_sel.detail }}", classes="text-caption",
                                 raw_attrs=['id="gui-sel-detail"'])
                        html.Div("{{ gui_sel.message }}", v_if="gui_sel.message", classes="text-body-2 mt-1",
                                 style="white-space: pre-wrap", raw_attrs=['id="gui-sel-message"'])
                        v3.VBtn("Cancel", click=(self.ctrl.gui_cancel, "[gui_sel.name]"),
                                disabled=("!gui_sel.can_cancel",),
                                color="error", variant="tonal", classes="mt-2")

    def _post_card(self, v3, html):
        with v3.VCard(title="Results",
                      v_if="gui_sel.name && !['queued', 'running'].includes(gui_sel.status)"):
            with v3.VCardText():
                html.Div("this run wrote no metrics.json (it stopped before the end); its files are listed "
                         "below", v_if="gui_metrics.length === 0", classes="text-body-2 mb-2")
                v3.VSelect(label="Compare with", v_model=("gui_compare",), items=("gui_compare_items",),
                           clearable=True, density="compact",
                           hint="another finished run: metrics, series and "
                           "plots side by side", persistent_hint=True, classes="mb-3")
                with v3.VTable(density="compact", v_if="gui_metrics.length"):
                    html.Caption("Metrics", classes="text-subtitle-1 text-left")
                    with html.Thead():
                        with html.Tr():
                            html.Th("metric")
                            html.Th("{{ h }}", v_for="h in gui_metric_heads", key="h")
                            html.Th("bound")
                            html.Th("result")
                    with html.Tbody():
                        with html.Tr(v_for="m in gui_metrics", key="m.name"):
                            html.Td("{{ m.name }}")
                            html.Td("{{ v }}", v_for="(v, k) in m.values", key="k")
                            html.Td("{{ m.bound }}", title=("m.source",))
                            html.Td("{{ m.verdicts.filter(x => x).join(' / ') }}",
                                    classes=("{'text-error': m.verdicts.includes('FAIL'), "
                                             "'text-success': m.verdicts.includes('pass') && "
                                             "!m.verdicts.includes('FAIL')}",))
                with v3.VRow(classes="mt-2"):
                    with v3.VCol(v_for="p in gui_plot_srcs", key="p.label", cols=12,
                                 md=("gui_plot_srcs.length > 1 ? 6 : 12",)):
                        html.Div("{{ p.label }}: the case's agreement plot", classes="text-caption")
                        html.Img(src=("p.src",), alt=("'agreement plot of ' + p.label",),
                                 style="max-width: 100%")
                with v3.VRow(classes="mt-2"):
                    with v3.VCol(cols=12, md=6, v_if="gui_frame_times.length"):
                        html.Div("Particles", classes="text-subtitle-1")
                        v3.VSelect(label="colour by", v_model=("gui_pfield",), items=(list(FIELDS),),
                                   density="compact")
                        v3.VSlider(label="output", v_model=("gui_frame",), min=0,
                                   max=("gui_frame_times.length - 1",), step=1, density="compact",
                                   hide_details=True)
                        html.Div("t = {{ gui_frame_times[gui_frame] }} s", classes="text-caption")
                        html.Img(src=("gui_frame_src",), v_if="gui_frame_src", alt="particles",
                                 style="max-width: 100%")
                    with v3.VCol(cols=12, md=("gui_frame_times.length ? 6 : 12",),
                                 v_if="gui_series_files.length"):
                        html.Div("Series", classes="text-subtitle-1")
                        v3.VSelect(label="series file", v_model=("gui_series_file",),
                                   items=("gui_series_files",),
                                   density="compact")
                        html.Img(src=("gui_series_src",), v_if="gui_series_src", alt="series",
                                 style="max-width: 100%")
                html.Div("Downloads", classes="text-subtitle-1 mt-2")
                html.Div("(no files)", v_if="gui_files.length === 0", classes="text-caption")
                with html.Ul():
                    with html.Li(v_for="f in gui_files", key="f.name"):
                        html.A("{{ f.name }}", href=("f.url",), download=("f.name",))
                        html.Span(" ({{ f.size }})", classes="text-caption")

    # ------------------------------------------------------------------ serve
    def start(self, port: int, open_browser: bool):
        argv, sys.argv = sys.argv, sys.argv[:1]   # trame parses sys.argv: hide `sph gui`'s own options
        try:
            self.server.start(port=port, host="127.0.0.1", open_browser=open_browser, timeout=0,
                              show_connection_info=False)
        finally:
            sys.argv = argv
            self.manager.shutdown()
            self.pool.shutdown(wait=False, cancel_futures=True)


def serve(port: int = 8765, runs_dir="out/gui", open_browser: bool = True, report_dir="reports/build") -> int:
    """Serve the GUI on 127.0.0.1:port until interrupted."""
    import socket

    with socket.socket() as probe:   # a clear one-line error instead of a traceback deep in aiohttp
        probe.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)   # as aiohttp binds (TIME_WAIT is fine)
        try:
            probe.bind(("127.0.0.1", port))
        except OSError as e:
            print(f"sph: error: --port {port}: cannot listen on 127.0.0.1:{port} ({e.strerror})",
                  file=sys.stderr)
            return 2
    app = App(runs_dir, report_dir)
    print(f"sph gui: http://127.0.0.1:{port}/  (runs in {app.root}; Ctrl-C stops)", flush=True)
    t0 = time.time()
    app.start(port, open_browser)
    print(f"sph gui: stopped after {time.time() - t0:.0f} s", flush=True)
    return 0
