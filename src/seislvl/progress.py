"""Progress bars for long work: tqdm on standard error, shown only on a terminal unless asked.

Every long loop of the package (Monte Carlo draws, windows of a record) takes
``progress=None`` (a bar when standard error is a terminal), ``True`` or ``False`` and gets its
bar here, so the rule is the same everywhere.
"""

from __future__ import annotations

import sys
from typing import Any

__all__ = ["progress_bar", "show_progress"]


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
