"""The forward kernel compiled in a process of its own (seislvl.ground.warm), as the report
does on a first run while its other sections compute."""

import os
import subprocess
import sys

import numpy as np

from seislvl import preset_config
from seislvl.ground import forward_geometry, horizontal_frequencies
from seislvl.ground.kernel import is_compiled
from seislvl.ground.warm import start_background_compile, warm_up

_CHECK = """
import sys
from seislvl.ground.kernel import is_compiled
from seislvl.ground.warm import warm_up
ready = is_compiled()
warm_up()
print("READY" if ready else "COLD")
"""


def test_a_background_compile_fills_the_cache_for_the_next_process(tmp_path, session_compile):
    """With an empty cache, ``python -m seislvl.ground.warm`` compiles (and says so); a later
    process finds the kernel in the cache and calls it without compiling.

    On a fresh install the run itself compiles the kernel that way from its start (conftest's
    ``pytest_sessionstart``), into the cache every test uses, and that process is the one
    checked; with the kernel cached before the run, it compiles into an empty cache folder of
    its own.
    """
    if session_compile is not None:
        env, (status, said) = dict(os.environ), session_compile
    else:
        env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "cache")}
        first = subprocess.run(
            [sys.executable, "-m", "seislvl.ground.warm", str(os.getpid())],
            env=env, capture_output=True, text=True, timeout=600,
        )  # fmt: skip
        status, said = first.returncode, first.stderr
    assert status == 0 and "compiling the forward kernel" in said
    second = subprocess.run(
        [sys.executable, "-c", _CHECK], env=env, capture_output=True, text=True, timeout=600
    )
    assert second.returncode == 0 and second.stdout.strip() == "READY"
    assert "compiling" not in second.stderr


def test_nothing_starts_when_the_kernel_is_ready():
    warm_up()  # compiled (or loaded) in this process
    assert is_compiled() and start_background_compile() is None


def test_the_compiling_process_ends_when_its_parent_is_gone():
    """Given the id of a process that has ended (its parent is gone), it ends at once,
    without compiling (exit code 1)."""
    gone = subprocess.Popen([sys.executable, "-c", "pass"])
    gone.wait()
    done = subprocess.run(
        [sys.executable, "-m", "seislvl.ground.warm", str(gone.pid)],
        capture_output=True, timeout=120,
    )  # fmt: skip
    assert done.returncode == 1 and b"compiling" not in done.stderr


def test_an_idle_compile_waits_for_nothing():
    from seislvl.ground.warm import BackgroundCompile

    with BackgroundCompile() as idle:
        assert not idle.running and idle.wait() == 0.0


def test_threads_do_not_change_a_draw():
    """The chunks run in threads; each draw's answer depends on its own parameters only: the
    same draws alone and among 5000 others give the same bits."""
    geometry = forward_geometry(preset_config("fig13"))
    rng = np.random.default_rng(3)
    draws = {
        "kh_g": 10 ** rng.uniform(4, 7, (5000, 3)),
        "c_g": 10 ** rng.uniform(2, 6, (5000, 3)),
        "kv_g": 10 ** rng.uniform(5, 8, (5000, 3)),
    }
    many = horizontal_frequencies(geometry, **draws)
    few = horizontal_frequencies(geometry, **{k: v[4321:4330] for k, v in draws.items()})
    np.testing.assert_array_equal(few, many[4321:4330])
