"""Rendering: figures to PNG (in a helper process while the sections compute, or in this one),
the HTML page from its jinja2 template, and ``results.json``.
"""

from __future__ import annotations

import json
import math
import multiprocessing
import os
import threading
import time
from concurrent.futures import Future, ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from pathlib import Path
from types import TracebackType
from typing import Any

import numpy as np

from seislvl.data import DATA_ENV
from seislvl.report.numbers import percent_text, relative_text
from seislvl.report.results import FigureSpec, Heading, Paragraph, SectionResult, Table

__all__ = [
    "DPI",
    "FigureRenderer",
    "draw_figure",
    "end_with_parent",
    "json_default",
    "render_html",
    "start_method",
    "write_json",
]

#: Resolution of the report's PNG figures [dots per inch].
DPI = 110


def draw_figure(spec: FigureSpec, path: str) -> str:
    """Draw ``spec`` and save it as PNG at ``path``; returns the file name.  Runs in the
    helper process as well as in this one.  The figure is drawn on a canvas of its own
    (:func:`seislvl.canvas.detached_figures`): the report never switches Matplotlib's
    backend nor leaves a figure open in pyplot."""
    from seislvl.canvas import detached_figures

    with detached_figures():  # figures with their own canvas: pyplot and its backend untouched
        out = spec.draw(*spec.args, **spec.kwargs)
    fig = getattr(out, "figure", out)
    fig.savefig(path, dpi=DPI)
    return Path(path).name


def start_method() -> str:
    """How the helper process starts: ``fork`` on Linux (it then shares the modules already
    imported, at no cost in time and little in memory), else ``spawn`` (a fresh interpreter;
    forking is unsafe on macOS).  The helper only draws figures and runs self-contained
    NumPy/SciPy sections: it never uses the Numba thread pool, and OpenBLAS restarts its
    threads after a fork."""
    import os
    import sys

    forced = os.environ.get("SEISLVL_REPORT_START")
    if forced in ("fork", "spawn", "forkserver"):
        return forced
    return "fork" if sys.platform.startswith("linux") else "spawn"


def end_with_parent(parent_pid: int, *, poll_s: float = 1.0) -> None:
    """In a helper process: end it when the process that started it is gone (a killed
    ``reproduce`` would otherwise leave its helper drawing), checked every ``poll_s``."""

    def watch() -> None:
        while True:
            time.sleep(poll_s)
            if os.getppid() != parent_pid:  # re-parented: the parent has ended
                os._exit(0)

    threading.Thread(target=watch, daemon=True, name="end-with-parent").start()


class FigureRenderer:
    """Draws the sections' figures into a folder.

    With ``workers`` >= 1 the figures are drawn by that many helper processes
    (:func:`start_method`) while the next sections compute, on the machine's other core;
    with 0, or if the helper cannot start or dies, they are drawn here, in order.
    :meth:`call` runs other work in the helper (a whole section).  Use as a context manager:
    leaving it waits for every figure (and raises the first drawing error).
    """

    def __init__(self, out_dir: Path, *, workers: int = 1) -> None:
        self.out_dir = Path(out_dir)
        self.workers = int(workers)
        self.written: list[str] = []
        self.seconds_waited = 0.0
        self._pool: ProcessPoolExecutor | None = None
        self._failed = False
        self._queue: list[tuple[FigureSpec, Future[str] | str]] = []

    def __enter__(self) -> FigureRenderer:
        return self

    def _start(self) -> None:
        """Start the helper on first use (a run without figures never starts one)."""
        if self._pool is None and self.workers > 0 and not self._failed:
            try:
                self._pool = ProcessPoolExecutor(
                    max_workers=self.workers,
                    mp_context=multiprocessing.get_context(start_method()),
                    initializer=end_with_parent,
                    initargs=(os.getpid(),),
                )
            except (OSError, ValueError):  # no processes here: draw in this one
                self._failed = True

    @property
    def parallel(self) -> bool:
        """Whether figures and :meth:`call` go to a helper process."""
        return self.workers > 0 and not self._failed

    def call(self, fn: Any, *args: Any) -> Future[Any] | None:
        """Run ``fn(*args)`` (module-level, picklable) in the helper, ahead of the figures
        queued after it; None without a helper (the caller then runs it itself)."""
        self._start()
        if self._pool is None:
            return None
        try:
            return self._pool.submit(fn, *args)
        except (BrokenProcessPool, RuntimeError):
            self._pool, self._failed = None, True
            return None

    def submit(self, spec: FigureSpec) -> None:
        """Queue one figure (or draw it now without a helper)."""
        path = str(self.out_dir / spec.name)
        self._start()
        if self._pool is not None:
            try:
                self._queue.append((spec, self._pool.submit(draw_figure, spec, path)))
                return
            except (BrokenProcessPool, RuntimeError):
                self._pool, self._failed = None, True
        self._queue.append((spec, draw_figure(spec, path)))

    def wait(self) -> list[str]:
        """Wait for the queued figures; returns the names written, in submission order.

        Figures the helper has not started yet are taken back and drawn here meanwhile (from
        the end of the queue), so that both processes work until the last one is done.
        """
        t0 = time.perf_counter()
        names: dict[int, str] = {}
        for k in range(len(self._queue) - 1, -1, -1):
            spec, item = self._queue[k]
            if isinstance(item, str):
                names[k] = item
            elif item.cancel():
                names[k] = draw_figure(spec, str(self.out_dir / spec.name))
        for k, (spec, item) in enumerate(self._queue):
            if k in names:
                continue
            try:
                names[k] = item.result()  # type: ignore[union-attr]
            except BrokenProcessPool:  # the helper died: draw the rest here
                names[k] = draw_figure(spec, str(self.out_dir / spec.name))
        self.written += [names[k] for k in sorted(names)]
        self._queue.clear()
        self.seconds_waited += time.perf_counter() - t0
        return self.written

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        try:
            if exc_type is None:
                self.wait()
        finally:
            if self._pool is not None:
                self._pool.shutdown(wait=True, cancel_futures=True)


def json_default(obj: Any) -> Any:
    """``json.dumps`` fallback for NumPy arrays and scalars."""
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, np.generic):
        return obj.item()
    raise TypeError(type(obj))


def _finite(obj: Any) -> Any:
    """NaN and infinity as None (JSON has neither)."""
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    if isinstance(obj, dict):
        return {k: _finite(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [_finite(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return _finite(obj.tolist())
    if isinstance(obj, np.generic):
        return _finite(obj.item())
    return obj


def write_json(path: Path, results: dict[str, Any]) -> None:
    """Write ``results.json`` (NaN and infinity as null)."""
    path.write_text(
        json.dumps(_finite(results), indent=1, allow_nan=False, default=json_default),
        encoding="utf-8",
    )


def _cell(x: Any, percent: bool = False, signed: bool = False) -> str:
    """A table cell: a float to 4 significant figures (NaN empty), in a column of
    percentages to 3 (:func:`seislvl.report.numbers.percent_text`: zero to round-off as
    ``< 1e-10``, NaN as "n/a"), with its sign in a column of differences."""
    if isinstance(x, bool | np.bool_):
        return str(bool(x))
    if isinstance(x, float | np.floating):
        if percent:
            return percent_text(float(x), sign=signed)
        return "" if not math.isfinite(x) else f"{float(x):.4g}"
    if isinstance(x, tuple | list):
        return "-".join(_cell(v, percent, signed) for v in x)
    return str(x)


def _block(b: Paragraph | Heading | Table | FigureSpec) -> dict[str, Any]:
    if isinstance(b, Paragraph):
        return {"kind": "text", "text": b.text}
    if isinstance(b, Heading):
        return {"kind": "heading", "text": b.text}
    if isinstance(b, Table):
        percent = ["%" in h for h in b.header]  # "diff %", "error [%]": percentages
        signed = ["diff" in h.lower() for h in b.header]  # a difference: with its sign
        flags = list(zip(percent, signed, strict=True))
        rows = [[_cell(c, p, sg) for c, (p, sg) in zip(r, flags, strict=False)] for r in b.rows]
        return {"kind": "table", "header": b.header, "rows": rows}
    return {"kind": "figure", "name": b.name, "caption": b.caption}


def render_html(
    path: Path,
    *,
    title: str,
    metadata: list[tuple[str, str]],
    sections: list[tuple[str, SectionResult]],
    stages: tuple[str, ...],
    real_data: dict[str, Any],
) -> None:
    """Write the HTML page from ``templates/report.html.j2``.

    Parameters
    ----------
    path : pathlib.Path
        The HTML file to write.
    title : str
        Title of the page.
    metadata
        (label, value) rows of the run metadata.
    sections
        (stage, result) in report order.
    stages : tuple of str
        The stages, in report order (:data:`seislvl.report.registry.STAGES`).
    real_data
        The ``results.json`` ``real_data`` entry.
    """
    import jinja2

    env = jinja2.Environment(
        loader=jinja2.PackageLoader("seislvl.report", "templates"),
        autoescape=True,
        trim_blocks=True,
        lstrip_blocks=True,
        undefined=jinja2.StrictUndefined,
    )
    env.filters["cell"] = _cell
    views = []
    for stage, sec in sections:
        views.append(
            {
                "name": sec.name,
                "stage": stage,
                "title": sec.title,
                "blocks": [_block(b) for b in sec.blocks],
                "comparisons": [
                    {
                        "quantity": c.quantity,
                        "source": c.paper.source,
                        "paper": c.paper.printed,
                        "unit": c.paper.unit,
                        "tolerance": c.paper.tolerance_note,
                        "model": _cell(c.model),
                        "relative": relative_text(c),
                        "status": c.status,
                        "explanation": c.explanation
                        or ("(no explanation)" if c.unexplained else ""),
                    }
                    for c in sec.comparisons
                ],
                "checks": [
                    {
                        "statement": c.statement.text,
                        "source": c.statement.source,
                        "status": c.status,
                        "evidence": c.evidence,
                        "explanation": c.explanation
                        or ("(no explanation)" if c.unexplained else ""),
                    }
                    for c in sec.checks
                ],
            }
        )
    counts = {"agrees": 0, "differs": 0, "holds": 0, "does not hold": 0, "unexplained": 0}
    for _, sec in sections:
        for item in (*sec.comparisons, *sec.checks):
            counts[item.status] += 1
            counts["unexplained"] += int(item.unexplained)
    page = env.get_template("report.html.j2").render(
        title=title,
        metadata=metadata,
        sections=views,
        stages=[s for s in stages if any(v["stage"] == s for v in views)],
        counts=counts,
        real_data=real_data,
        data_env=DATA_ENV,
    )
    path.write_text(page, encoding="utf-8")
