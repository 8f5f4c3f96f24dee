"""Progress bars for long work: tqdm on standard error, shown only on a terminal unless asked.

Every long loop of the package (Monte Carlo draws, windows of a record) takes
``progress=None`` (a bar when standard error is a terminal), ``True`` or ``False`` and gets its
bar here, so the rule is the same everywhere.
"""

from __future__ import annotations

import sys
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

__all__ = ["elapsed", "progress_bar", "show_progress"]


def show_progress(progress: bool | None) -> bool:
    """Whether to draw a bar: ``progress``, or when None whether standard error is a
    terminal (not a file or a pipe)."""
    return sys.stderr.isatty() if progress is None else bool(progress)


def progress_bar(
    iterable: Any = None, *, total: int | None = None, progress: bool | None = None, **kwargs: Any
) -> Any:
    """A :func:`tqdm.auto.tqdm` bar over ``iterable`` (or of ``total`` steps), disabled
    unless :func:`show_progress`; ``kwargs`` go to tqdm (``desc``, ``unit``, ...)."""
    from tqdm.auto import tqdm

    return tqdm(iterable, total=total, disable=not show_progress(progress), **kwargs)


@contextmanager
def elapsed(desc: str, *, progress: bool | None = None) -> Iterator[None]:
    """An elapsed-time bar (seconds, ticking once a second) while the block runs, for work
    with no count of steps (a report section, a compilation); removed when the block ends.
    Shown as :func:`progress_bar` decides (``progress``; by default on a terminal)."""
    if not show_progress(progress):
        yield
        return
    done = threading.Event()

    def tick() -> None:
        with progress_bar(total=None, desc=desc, unit="s", leave=False, progress=True) as bar:
            while not done.wait(1.0):
                bar.update(1)

    ticker = threading.Thread(target=tick, daemon=True)
    ticker.start()
    try:
        yield
    finally:
        done.set()
        ticker.join()
