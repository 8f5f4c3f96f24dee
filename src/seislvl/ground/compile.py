"""The forward kernel's one-off compilation: said when it happens, and made shorter.

Numba compiles :mod:`seislvl.ground.kernel` on its first call and caches the machine code on
disk (``cache=True``), so a process after the first loads it in well under a second.  The
first call after an install (or after a change to the kernel's sources) compiles it: this
module says so on standard error before it starts and when it ends, with the time taken
(and an elapsed-time bar on a terminal), and compiles at LLVM optimisation level
:data:`KERNEL_OPT_LEVEL` unless ``NUMBA_OPT`` is set.  The trade-off is measured by
``benchmarks/bench_startup.py --opt-levels`` (README, Benchmarks): level 1 compiles in less
than half the time of Numba's default level 3, and the compiled kernel runs about a tenth
slower (its inner loops are laid out across lanes by hand, :mod:`seislvl.ground.lanes`, so
LLVM's deeper passes add little); ``NUMBA_OPT=3`` with an empty cache chooses the other.
"""

from __future__ import annotations

import os
import sys
import threading
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

__all__ = [
    "KERNEL_OPT_LEVEL",
    "compile_here",
    "compiling",
    "expect_background_compile",
    "is_cached",
    "kernel_elsewhere",
    "python_child_environment",
]

#: LLVM optimisation level of the kernel's compilation (Numba's ``NUMBA_OPT``; its default is
#: 3).  An environment variable ``NUMBA_OPT`` takes precedence.
KERNEL_OPT_LEVEL = 1

#: Held while a compilation runs in a process of its own (:func:`compiling`'s ``elsewhere``).
_ELSEWHERE = threading.Lock()

#: Compilations that this process started in other processes and has not yet waited for,
#: by the cache folder they fill (:func:`expect_background_compile`).
_BACKGROUND: dict[str, list[Any]] = {}


def python_child_environment() -> dict[str, str]:
    """The environment for a Python child process that must import this very copy of
    seislvl (a compilation for this process's cache): this one's, with the folder that holds
    the package first on ``PYTHONPATH`` unless it is a site-packages folder (an installed
    copy, which the child imports anyway; put first, it could hide standard modules)."""
    import site

    home = Path(__file__).resolve().parents[2]
    sites = [*site.getsitepackages(), site.getusersitepackages()]
    if any(Path(p).resolve() == home for p in sites if Path(p).is_dir()):
        return dict(os.environ)
    path = [str(home), *filter(None, os.environ.get("PYTHONPATH", "").split(os.pathsep))]
    return {**os.environ, "PYTHONPATH": os.pathsep.join(path)}


#: Whether a cold cache compiles the forward kernel in this process (:func:`compile_here`);
#: by default it compiles in a process of its own (:func:`kernel_elsewhere`).
_COMPILE = {"here": False}


def compile_here() -> None:
    """Have a cold cache compile the forward kernel in this process: for the process that
    compiles it for the others (``python -m seislvl.ground.warm``)."""
    _COMPILE["here"] = True


def kernel_elsewhere(cache_path: str) -> Callable[[], int] | None:
    """:func:`compiling`'s ``elsewhere`` for the forward kernel, whose cache folder is
    ``cache_path``: it compiles the kernel there in a process of its own
    (``python -m seislvl.ground.warm``, its messages on this one's standard error) and
    returns its exit status; None where this process compiles it itself
    (:func:`compile_here`) or has no cache folder.

    Every process then runs the code loaded from the cache: compiled in the calling process
    itself, it rounded the last bits of some results otherwise (each process
    deterministic), and a first run gave other bits than later ones.
    """
    if _COMPILE["here"] or not cache_path:
        return None

    def elsewhere() -> int:
        import subprocess

        done = subprocess.run(
            [sys.executable, "-m", "seislvl.ground.warm", str(os.getpid())],
            env=python_child_environment(), stdin=subprocess.DEVNULL,
            stdout=subprocess.DEVNULL,
        )  # fmt: skip
        return done.returncode

    return elsewhere


def expect_background_compile(job: Any, *, cache_path: str) -> None:
    """Have this process's first uncached compilation into ``cache_path`` wait for ``job``.

    ``job`` compiles in another process and fills the disk cache folder ``cache_path``
    (:class:`seislvl.ground.warm.BackgroundCompile`, anything with a ``wait()``).  A call
    that needs a function cached there before its caller waited for ``job`` then waits in
    :func:`compiling` and loads what ``job`` cached, instead of compiling the same code a
    second time beside it.  Functions cached elsewhere do not wait.

    Parameters
    ----------
    job
        The running compilation; its ``wait()`` returns when it has ended.
    cache_path
        The Numba cache folder it fills (a dispatcher's ``stats.cache_path``).
    """
    _BACKGROUND.setdefault(str(cache_path), []).append(job)


def is_cached(dispatcher: Any) -> bool:
    """Whether Numba's disk cache holds an index for ``dispatcher`` (a ``cache=True``
    function): the next call loads it instead of compiling.

    Parameters
    ----------
    dispatcher
        A Numba dispatcher compiled with ``cache=True``.

    Returns
    -------
    bool
        True when an index file of the function, current for its source file and this
        Numba, is in its cache folder.
    """
    path = getattr(getattr(dispatcher, "stats", None), "cache_path", None)
    if not path:
        return False
    name = getattr(dispatcher, "py_func", dispatcher).__qualname__
    stem = Path(dispatcher.py_func.__code__.co_filename).stem
    return any(Path(path).glob(f"{stem}.{name}-*.nbi")) and _current(dispatcher)


def _current(dispatcher: Any) -> bool:
    """Whether Numba would load ``dispatcher`` from its cache index: one written by this
    Numba for its source file as it is now (Numba ignores an index of an older file and
    compiles again).  Numba's own reading of the index decides; where this Numba has no such
    reader, an index counts as current."""
    index = getattr(getattr(dispatcher, "_cache", None), "_cache_file", None)
    reader = getattr(index, "_load_index", None)
    if reader is None:
        return True
    try:
        return bool(reader())
    except Exception:  # an index it cannot read: it would compile again
        return False


@contextmanager
def compiling(
    dispatcher: Any,
    what: str = "the forward kernel",
    *,
    elsewhere: Callable[[], int] | None = None,
) -> Iterator[None]:
    """Around the first call of ``dispatcher``: when it is not cached, say that it compiles
    (once) and how long it took, and compile at :data:`KERNEL_OPT_LEVEL`.

    The level applies to the passes run while the block runs; the first Numba compilation of
    a process also fixes its target machine's level, which later compilations share.

    Parameters
    ----------
    dispatcher
        The Numba dispatcher about to be called.
    what
        Its name in the messages.
    elsewhere
        Compiles ``dispatcher`` into its cache folder in another process and returns that
        process's exit status.  Given, a cache miss calls it (after waiting for any
        compilation expected with :func:`expect_background_compile`, where that left the
        cache empty; one thread at a time, so that two first calls at once start one) and
        the block then loads what it cached; only where the cache is still empty after it
        does the block compile here, saying so.

    Yields
    ------
    None
        The block that calls ``dispatcher``.
    """
    folder = str(getattr(dispatcher.stats, "cache_path", ""))
    if _BACKGROUND.get(folder) and not (dispatcher.signatures or is_cached(dispatcher)):
        jobs = _BACKGROUND.pop(folder)  # a function it compiled already does not wait
        if any(getattr(job, "running", True) for job in jobs):  # not one stopped already
            print(
                f"seislvl: waiting for {what} to compile in another process",
                file=sys.stderr,
                flush=True,
            )
        for job in jobs:
            job.wait()
    if elsewhere is not None and not (dispatcher.signatures or is_cached(dispatcher)):
        with _ELSEWHERE:  # one process of its own at a time: another thread's fills the cache
            status = None if is_cached(dispatcher) else elsewhere()
        if status is not None and not is_cached(dispatcher):
            print(
                f"seislvl: {what} is still not in this process's cache after compiling in a "
                f"process of its own (exit status {status}): it compiles in this one",
                file=sys.stderr,
                flush=True,
            )
    if dispatcher.signatures or is_cached(dispatcher):  # compiled in this process, or on disk
        yield
        return
    import numba
    from numba.core import config

    where = dispatcher.stats.cache_path
    print(
        f"seislvl: compiling {what} (once: it is cached in {where}); the time it takes is "
        "printed when it ends",
        file=sys.stderr,
        flush=True,
    )
    old = config.OPT
    if "NUMBA_OPT" not in os.environ:
        config.OPT = type(old)(KERNEL_OPT_LEVEL)  # Numba's own int subclass
    from seislvl.progress import elapsed

    t0 = time.perf_counter()
    try:
        with elapsed("compiling"):
            yield
    finally:
        config.OPT = old
        # an interrupted (or failed) compilation is not said to be compiled
        state = "compiled in" if dispatcher.signatures else "not compiled: stopped after"
        print(
            f"seislvl: {what} {state} {time.perf_counter() - t0:.0f} s (numba {numba.__version__})",
            file=sys.stderr,
            flush=True,
        )
