"""The forward kernel compiled in a process of its own, while other work goes on.

A first run after an install compiles the kernel once (about a minute or more on a 2-core
machine: ``benchmarks/bench_startup.py --first-run``, :mod:`seislvl.ground.compile`).  A
program with other work to do first (the report's model, response and rotation sections)
starts the compilation here, in a separate process that fills
Numba's disk cache, and waits for it only where it needs the kernel; the kernel then loads
from the cache in well under a second.  ``python -m seislvl.ground.warm`` is that process:
one certified forward solve of fig13, which compiles the driver with the types every caller
passes (C-contiguous float64, :func:`seislvl.ground.kernel.certified_pairs`).  It is also
the process in which any other first call compiles the kernel (and waits for it), so that
every process runs the machine code loaded from the cache.
"""

from __future__ import annotations

import os
import subprocess
import sys
import threading
import time
from typing import IO, Any

from seislvl.ground.compile import (
    compile_here,
    expect_background_compile,
    python_child_environment,
)

__all__ = ["BackgroundCompile", "start_background_compile", "warm_up"]


class BackgroundCompile:
    """The compiling process (:func:`start_background_compile`), or nothing to wait for
    (``process`` None); a context manager that ends the process with the block."""

    def __init__(self, process: subprocess.Popen | None = None) -> None:
        self._process = process
        #: The process's exit status once waited for (0: compiled), else None.
        self.returncode: int | None = None
        if process is not None:  # a first call of the kernel here waits for it
            from seislvl.ground.kernel import cache_folder

            expect_background_compile(self, cache_path=cache_folder())

    @property
    def running(self) -> bool:
        """Whether a compilation was started and not yet waited for."""
        return self._process is not None

    def wait(self) -> float:
        """Wait until the compilation ends; returns the seconds waited (0 if there was none
        or it was waited for already).  A failed compilation is not an error: the kernel
        then compiles where it is called."""
        if self._process is None:
            return 0.0
        t0 = time.perf_counter()
        self.returncode = self._process.wait()
        self._process = None
        return time.perf_counter() - t0

    def stop(self) -> None:
        """End the process if it is still running (the caller is ending)."""
        if self._process is None:
            return
        if self._process.poll() is None:
            self._process.terminate()
        self.returncode = self._process.wait()
        self._process = None  # nothing to wait for (a call of the kernel compiles elsewhere)

    def __enter__(self) -> BackgroundCompile:
        return self

    def __exit__(self, *exc: object) -> None:
        self.stop()


def start_background_compile(*, stderr: IO[Any] | None = None) -> BackgroundCompile | None:
    """Start compiling the forward kernel in another process, unless it is ready.

    Until it is waited for, a call of the kernel in this process waits for it in
    :func:`seislvl.ground.compile.compiling` and then loads the kernel from the cache.

    Parameters
    ----------
    stderr
        An open file for the process's messages; default: this process's standard error.

    Returns
    -------
    BackgroundCompile or None
        The running compilation, or None when the kernel is compiled or in the disk cache
        already.
    """
    from seislvl.ground.kernel import is_compiled

    if is_compiled():
        return None
    process = subprocess.Popen(
        [sys.executable, "-m", "seislvl.ground.warm", str(os.getpid())],
        env=python_child_environment(),
        stdin=subprocess.DEVNULL,
        stdout=subprocess.DEVNULL,
        stderr=stderr,
    )
    return BackgroundCompile(process)


def warm_up() -> None:
    """Compile the forward kernel (or load it from the cache): one forward solve of fig13."""
    import numpy as np

    from seislvl.ground.forward import forward_geometry, horizontal_frequencies
    from seislvl.model import preset_config

    geometry = forward_geometry(preset_config("fig13"))
    one = {"kh_g": np.array([2.9e5]), "c_g": np.array([1.7e4]), "kv_g": np.array([1e6])}
    horizontal_frequencies(geometry, **one)


def _end_with(parent_pid: int) -> None:
    """End this process when ``parent_pid`` is gone (killed without being able to stop it)."""

    def watch() -> None:
        while os.getppid() == parent_pid:
            time.sleep(1.0)
        os._exit(1)

    threading.Thread(target=watch, daemon=True).start()


if __name__ == "__main__":
    if len(sys.argv) > 1:
        _end_with(int(sys.argv[1]))
    compile_here()  # this is the process of its own that compiles the kernel for the others
    warm_up()
