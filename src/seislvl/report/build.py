"""``seislvl reproduce``: regenerate the paper's model results as an HTML report.

Writes ``DIR/index.html``, ``DIR/results.json`` and the figures (PNG) beside them.  The sections
are pure functions in :data:`seislvl.report.registry.SECTIONS` (Table 1, the validation ladder,
the modes, the sweeps and assumptions, the transfer functions and matrix, the decimation, the
ground and its inversion, the synthetic lab records, rotational seismology); each returns its
text, tables, figures, numbers and comparisons with the paper
(:class:`seislvl.report.results.SectionResult`), and :mod:`seislvl.report.render` turns them
into the page.  Every paper value comes from :mod:`seislvl.report.published` with its source
and tolerance; every difference carries its reason.

The page starts with the run metadata (version, command line, date, quick or full, the
sizes, library versions, the data files found) and a table of contents; each section prints
one progress line on standard error.  ``reproduce(..., sections=[...])`` builds a subset.
"""

from __future__ import annotations

import datetime
import json
import shlex
import sys
import time
from collections.abc import Iterable
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from seislvl import __version__
from seislvl.data import DATA_ENV, INSIGHT_FILES, DataDir, find_data_dir
from seislvl.errors import ConfigError, DataError
from seislvl.io_safe import check_output_dir, replace_dir
from seislvl.progress import elapsed
from seislvl.report.registry import SECTIONS, STAGES, section, select_sections
from seislvl.report.render import FigureRenderer, draw_figure, render_html, write_json
from seislvl.report.results import Context, FigureSpec, SectionResult, Settings

__all__ = ["LIBRARIES", "Report", "reproduce", "run_metadata", "run_section_by_name"]

#: Libraries whose versions the run metadata records.
LIBRARIES = ("numpy", "scipy", "matplotlib", "numba", "obspy", "jinja2", "emcee")

_TITLE = f"seislvl {__version__}: reproduction of Fayon et al. (2018)"
_STAGE_OF = {s.name: s.stage for s in SECTIONS}


@dataclass
class Report:
    """What :func:`reproduce` wrote.

    Attributes
    ----------
    out_dir
        Output folder.
    results
        The content of ``results.json``.
    figures
        Names of the figure files written.
    real_data
        One entry per section that can use the real InSight files: ``section``, ``file``,
        ``ran`` (on the real file) and ``detail`` (where it was found, or why not).
    sections
        The names of the sections to build (report order); empty: all.
    section_results
        What each section returned.
    metadata
        (label, value) rows of the run metadata shown at the top of the page.
    figure_workers
        Helper processes drawing the figures (0: in this process).
    progress
        Elapsed-time bars while each section runs (None: on a terminal).
    instrument
        The described instrument of the section "instrument" (None: its default).
    """

    out_dir: Path
    results: dict[str, Any] = field(default_factory=dict)
    figures: list[str] = field(default_factory=list)
    real_data: list[dict[str, Any]] = field(default_factory=list)
    sections: tuple[str, ...] = ()
    section_results: list[SectionResult] = field(default_factory=list)
    metadata: list[tuple[str, str]] = field(default_factory=list)
    figure_workers: int = 1
    progress: bool | None = None
    instrument: Any = None

    @property
    def index_html(self) -> Path:
        """The report's page."""
        return self.out_dir / "index.html"

    def write(self) -> None:
        """Write ``index.html`` and ``results.json`` from what the sections returned."""
        render_html(
            self.index_html,
            title=_TITLE,
            metadata=self.metadata,
            sections=[(_STAGE_OF.get(s.name, ""), s) for s in self.section_results],
            stages=STAGES,
            real_data=self.results.get("real_data", _real_data_entry(None, self.real_data)),
        )
        write_json(self.out_dir / "results.json", self.results)


def _real_data_entry(data: DataDir | None, uses: list[dict[str, Any]]) -> dict[str, Any]:
    return {
        "data_dir": None if data is None else str(data.path),
        "source": None if data is None else data.source,
        "files": {
            role: (str(data.file(name)) if data is not None and data.file(name) else None)
            for role, name in INSIGHT_FILES.items()
        },
        "sections": uses,
    }


def _version(name: str) -> str:
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version(name)
    except PackageNotFoundError:
        return "not installed"


def run_metadata(settings: Settings, data: DataDir | None, names: Iterable[str]) -> dict[str, Any]:
    """What identifies a run: version, command line, date, mode, sizes, libraries, data.

    Parameters
    ----------
    settings : Settings
        The sizes of the run (quick or full).
    data : DataDir or None
        The folder of real InSight files found, if any.
    names : iterable of str
        The sections run.

    Returns
    -------
    dict
        JSON-ready metadata.
    """
    return {
        "seislvl_version": __version__,
        "command_line": shlex.join(sys.argv) if sys.argv and sys.argv[0] else "(Python call)",
        "date_utc": datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds"),
        "mode": "quick" if settings.quick else "full",
        "settings": settings.to_dict(),
        "python": sys.version.split()[0],
        "libraries": {name: _version(name) for name in LIBRARIES},
        "data_dir": None if data is None else f"{data.path} (from {data.source})",
        "data_files": {
            name: (data is not None and data.file(name) is not None)
            for name in INSIGHT_FILES.values()
        },
        "sections": list(names),
    }


def _metadata_rows(meta: dict[str, Any]) -> list[tuple[str, str]]:
    s = meta["settings"]
    found = [n for n, ok in meta["data_files"].items() if ok]
    missing = [n for n, ok in meta["data_files"].items() if not ok]
    return [
        ("seislvl", meta["seislvl_version"]),
        ("command line", meta["command_line"]),
        ("date (UTC)", meta["date_utc"]),
        ("mode", meta["mode"]),
        (
            "sizes",
            f"sweeps {s['sweep_points']} points, transfer functions "
            f"{s['transfer_points']} frequencies, inversion {s['inversion_draws']:,} "
            f"draws per row ({s['inversion_draws_kv_free']:,} with kv_g drawn), "
            f"{s['record_hours']} synthetic lab hour(s) per preset, calibration "
            f"{s['calibration_draws']} draws ({s['one_at_a_time_draws']} per error "
            f"alone, {s['layout_draws']} per layout variant)",
        ),
        (
            "Python and libraries",
            f"Python {meta['python']}; "
            + ", ".join(f"{k} {v}" for k, v in meta["libraries"].items()),
        ),
        ("data folder", meta["data_dir"] or f"none (give --data DIR or set {DATA_ENV})"),
        (
            "data files",
            ("found: " + ", ".join(found) if found else "none found")
            + ("; not found: " + ", ".join(missing) if missing else ""),
        ),
        ("sections", ", ".join(meta["sections"])),
    ]


def reproduce(
    out_dir: str | Path = "seislvl-report",
    *,
    quick: bool = False,
    data: str | Path | None = None,
    sections: Iterable[str] | None = None,
    figure_workers: int = 1,
    progress: bool | None = None,
    instrument: Any = None,
) -> Report:
    """Regenerate the paper's model results into ``out_dir`` as an HTML report.

    Parameters
    ----------
    out_dir : str or pathlib.Path, default "seislvl-report"
        Folder for ``index.html``, ``results.json`` and the figures (created if needed).
        The report is built in a temporary sibling folder that replaces ``out_dir`` when
        complete: an error or an interruption leaves the previous report (or nothing).  An
        existing ``out_dir`` must be empty or a previous report.
    quick : bool, default False
        Smaller sizes (:meth:`seislvl.report.results.Settings.for_mode`): coarser sweeps,
        fewer Monte Carlo draws, one synthetic lab hour per preset.  Every Monte Carlo
        result states its uncertainty either way.
    data : str or pathlib.Path, optional
        Folder with the real InSight files (:func:`seislvl.data.find_data_dir`: default
        ``SEISLVL_DATA``, then the repository's ``../shared/data/insight``).  The report lists
        which sections ran on real data and which were skipped, and why.
    sections : iterable of str, optional
        Names of the sections to build (:func:`seislvl.report.registry.section_names`), in
        any order (they are built in report order); default all.
    figure_workers : int, default 1
        Helper processes that draw the figures while the sections compute (0: draw them in
        this process).
    progress : bool or None, optional
        An elapsed-time bar on standard error while each section runs (and while the
        kernel's compilation is awaited); default: when standard error is a terminal.
    instrument : Instrument, optional
        A described instrument (:class:`seislvl.model.instrument.Instrument`) for the
        section "instrument", which is then the default selection and the only one allowed
        (the others reproduce the paper's LVL).

    Returns
    -------
    Report
        The folder, the content of ``results.json``, the figures written and what each
        section returned.

    Raises
    ------
    ConfigError
        If ``data`` or ``SEISLVL_DATA`` names something that is not a folder, a section
        name is unknown (the message lists the valid names), or a section other than
        "instrument" is asked for with ``instrument``.
    DataError
        If ``out_dir`` is a file, is not writable, or is a folder holding other files.

    Notes
    -----
    Sections for Table 1, the validation ladder of Sect. 4.2 (Fig. 10), the modes of Fig. 11,
    the sweeps of Figs. 12 and 16, the assumptions the paper leaves open, the transfer functions of
    Figs. 13-15 (Eq. 14) and matrix (Eq. 22), the decimation of Sect. 6, the ground of
    Eq. 17 and its inversion (Eqs. 18-19, Fig. 21), the lab records (Sect. 3.3), and the
    rotational seismology of Sect. 5.2 (Eq. 20, Table 3, Figs. 23-26).  Each compares its
    numbers with the paper's (:mod:`seislvl.report.published`) and says why they differ.

    References
    ----------
    .. [1] Fayon, L. et al. (2018). A numerical model of the SEIS leveling system transfer
       matrix and resonances. Space Sci. Rev. 214:119.

    Examples
    --------
    Table 1 alone, in a fresh folder:

    >>> import pathlib, tempfile
    >>> from seislvl.report import reproduce
    >>> out = pathlib.Path(tempfile.mkdtemp()) / "report"
    >>> report = reproduce(out, quick=True, sections=["table1"], figure_workers=0)
    >>> report.sections, sorted(p.name for p in out.iterdir())
    (('table1',), ['.seislvl-report.json', 'index.html', 'results.json'])
    """
    if instrument is not None:
        wanted = ["instrument"] if sections is None else list(sections)
        other = [n for n in wanted if n != "instrument"]
        if other:
            raise ConfigError("section", other[0], "only instrument with an instrument (the "
                              "other sections reproduce the paper's LVL)")  # fmt: skip
        sections = wanted
    chosen = tuple(s.name for s in select_sections(sections))
    data_dir = find_data_dir(data)
    out, keep = _check_report_dir(out_dir)
    with replace_dir(out, "output") as tmp:  # the report appears whole or not at all
        rep = _build(
            Report(
                tmp,
                sections=chosen,
                figure_workers=int(figure_workers),
                progress=progress,
                instrument=instrument,
            ),
            quick,
            data_dir,
        )
        written = sorted(p.name for p in tmp.iterdir())
        (tmp / MANIFEST).write_text(json.dumps({"written": written}, indent=1) + "\n")
        _carry(out, tmp, keep)
    return replace(rep, out_dir=out)


#: The file, in the report folder, that lists what the report wrote (so that a later run
#: replaces only those and keeps the user's own files).
MANIFEST = ".seislvl-report.json"


def _check_report_dir(out_dir: str | Path) -> tuple[Path, list[str]]:
    """The report folder (new, empty or a previous report) and the files in it that the
    previous report did not write (kept in the new one)."""
    out = check_output_dir(out_dir, "output")
    if not out.is_dir():
        return out, []
    names = {p.name for p in out.iterdir()}
    if not names:
        return out, []
    manifest = out / MANIFEST
    if manifest.is_file():
        try:
            ours = set(json.loads(manifest.read_text())["written"]) | {MANIFEST}
        except (ValueError, KeyError, TypeError, OSError):
            ours = None
        if ours is not None:
            return out, sorted(names - ours)
    if {"index.html", "results.json"} <= names:  # a report written before the manifest
        return out, sorted(n for n in names if n not in ("index.html", "results.json")
                           and not n.endswith(".png"))  # fmt: skip
    raise DataError(
        "output",
        str(out_dir),
        "a new or empty folder, or a previous report (holding index.html and results.json), "
        "whose files are replaced",
    )


def _carry(old: Path, new: Path, names: list[str]) -> None:
    """Copy the user's files of the previous report folder into the new one, and say so."""
    import shutil
    import warnings

    kept = []
    for name in names:
        src, dst = old / name, new / name
        if dst.exists():  # the report writes a file of that name now: the report's wins
            continue
        if src.is_dir():
            shutil.copytree(src, dst, symlinks=True)
        else:
            shutil.copy2(src, dst, follow_symlinks=False)
        kept.append(name)
    if kept:
        warnings.warn(
            f"kept {len(kept)} file(s) in {old} that the report did not write: "
            + ", ".join(kept[:10])
            + (" ..." if len(kept) > 10 else ""),
            stacklevel=3,
        )


def run_section_by_name(
    name: str, quick: bool, data: DataDir | None, out_dir: str
) -> tuple[SectionResult, float]:
    """Run one section in a fresh context and draw its figures into ``out_dir``.

    This is what the helper process runs for a self-contained section
    (:attr:`seislvl.report.registry.Section.self_contained`).  The figures in the returned
    result keep their names and captions but not their data (they are drawn already).

    Parameters
    ----------
    name : str
        The section (:func:`seislvl.report.registry.section_names`).
    quick : bool
        Quick sizes (:meth:`seislvl.report.results.Settings.for_mode`).
    data : DataDir or None
        The folder of real InSight files, if any.
    out_dir : str
        Folder the figures are drawn into.

    Returns
    -------
    (SectionResult, seconds)
    """
    t0 = time.perf_counter()
    result = section(name).run(Context(Settings.for_mode(quick), data))
    for spec in result.figures:
        draw_figure(spec, str(Path(out_dir) / spec.name))
    result.blocks = [
        FigureSpec(b.name, b.caption, b.draw) if isinstance(b, FigureSpec) else b
        for b in result.blocks
    ]
    return result, time.perf_counter() - t0


def _start_kernel_compile(chosen: tuple[Any, ...]) -> Any:
    """Start the kernel's compilation beside the other sections when a section needs it, the
    cache is empty, and other sections can run meanwhile (a
    :class:`seislvl.ground.warm.BackgroundCompile`, idle otherwise)."""
    from seislvl.ground.warm import BackgroundCompile, start_background_compile

    if len(chosen) < 2 or not any(s.uses_kernel for s in chosen):
        return BackgroundCompile()
    return start_background_compile() or BackgroundCompile()


def _progress(text: str) -> None:
    print(f"reproduce: {text}", file=sys.stderr, flush=True)


def _build(rep: Report, quick: bool, data_dir: DataDir | None) -> Report:
    """Run the report's sections (``rep.sections``, default all) and write the report."""
    settings = Settings.for_mode(quick)
    chosen = select_sections(rep.sections or None)
    ctx = Context(settings, data_dir, rep.instrument)
    meta = run_metadata(settings, data_dir, [s.name for s in chosen])
    rep.results.update(seislvl_version=__version__, quick=quick, metadata=meta)
    timings: dict[str, float] = {}
    t_start = time.perf_counter()
    # with an empty cache the kernel compiles in a process of its own meanwhile
    kernel = _start_kernel_compile(chosen)
    with FigureRenderer(rep.out_dir, workers=rep.figure_workers) as renderer, kernel:
        # self-contained sections go to the helper first; the others compute meanwhile and
        # the helper's results are collected after them
        helped = {
            s.name: renderer.call(run_section_by_name, s.name, quick, data_dir, str(rep.out_dir))
            for s in chosen
            if s.self_contained and renderer.parallel and len(chosen) > 1
        }
        done: dict[str, SectionResult] = {}
        drawn_in_helper: list[str] = []
        here = [s for s in chosen if helped.get(s.name) is None]
        order = [s for s in here if not (kernel.running and s.uses_kernel)]
        order += [s for s in here if kernel.running and s.uses_kernel]
        order += [s for s in chosen if helped.get(s.name) is not None]
        for k, sec in enumerate(order, start=1):
            waited = 0.0
            if sec.uses_kernel and kernel.running:
                with elapsed("waiting for the kernel", progress=rep.progress):
                    waited = kernel.wait()
            if waited > 0.05:
                _progress(f"waited {waited:.1f} s for the forward kernel's compilation")
            t0 = time.perf_counter()
            future = helped.get(sec.name)
            bar = elapsed(f"[{k}/{len(order)}] {sec.name}", progress=rep.progress)
            if future is not None:
                with bar:
                    done[sec.name], seconds = future.result()
                drawn_in_helper += [f.name for f in done[sec.name].figures]
                where = f" (in the helper process; {time.perf_counter() - t0:.1f} s waited)"
            else:
                with bar:
                    done[sec.name] = sec.run(ctx)
                for spec in done[sec.name].figures:
                    renderer.submit(spec)
                seconds, where = time.perf_counter() - t0, ""
            timings[sec.name] = round(seconds, 2)
            _progress(f"[{k}/{len(order)}] {sec.name}: {seconds:.1f} s{where}")
        renderer.wait()
    for sec in chosen:  # report order
        result = done[sec.name]
        rep.section_results.append(result)
        clash = set(result.results) & set(rep.results)
        if clash:
            raise DataError("section results", sorted(clash), "keys unique over the report")
        rep.results.update(result.results)
        rep.real_data.extend(u.to_dict() for u in result.real_data)
    rep.figures = list(renderer.written) + drawn_in_helper
    if renderer.seconds_waited > 0.05:
        _progress(
            f"figures: {len(rep.figures)} drawn, {renderer.seconds_waited:.1f} s after "
            "the last section"
        )
    comparisons = [c for s in rep.section_results for c in s.comparisons]
    checks = [c for s in rep.section_results for c in s.checks]
    rep.results["comparisons"] = [c.to_dict() for c in comparisons]
    rep.results["checks"] = [c.to_dict() for c in checks]
    rep.results["unexplained"] = [c.quantity for c in comparisons if c.unexplained] + [
        c.statement.text for c in checks if c.unexplained
    ]
    rep.results["real_data"] = _real_data_entry(data_dir, rep.real_data)
    rep.results["section_seconds"] = {s.name: timings[s.name] for s in chosen}
    meta["seconds"] = round(time.perf_counter() - t_start, 1)
    rep.metadata = [*_metadata_rows(meta), ("time", f"{meta['seconds']} s")]
    rep.write()
    return rep
