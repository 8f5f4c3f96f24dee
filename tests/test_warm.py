"""The forward kernel compiled in a process of its own (seislvl.ground.warm): by a first call
of the kernel, and by the report on a first run while its other sections compute."""

import os
import subprocess
import sys

import numpy as np
import pytest
from conftest import first_run_process
from first_run import answers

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


@pytest.fixture(scope="module")
def first_run(session_first_run, tmp_path_factory):
    """A first run on a cold cache (``tests/first_run.py``): its environment, exit status,
    messages and answers.  On a fresh install it is the run's own, started with it (conftest's
    ``pytest_sessionstart``) into the cache every test uses; with the kernel cached before
    the run, one into an empty cache folder of its own."""
    if session_first_run is not None:
        status, said, out = session_first_run
        return dict(os.environ), status, said, out
    folder = tmp_path_factory.mktemp("first-run")
    env = {**os.environ, "NUMBA_CACHE_DIR": str(folder / "cache")}
    proc = first_run_process(folder / "answers.npy", env=env, stderr=subprocess.PIPE)
    _, err = proc.communicate(timeout=900)
    return env, proc.returncode, err.decode(), folder / "answers.npy"


def test_a_first_run_compiles_once_and_the_next_process_loads_it(first_run):
    """With an empty cache, the first call of the kernel compiles it once, in a process of its
    own (``python -m seislvl.ground.warm``, whose messages it passes on), not again in the
    calling process; a later process finds the kernel in the cache and calls it without
    compiling."""
    env, status, said, _ = first_run
    assert status == 0, said
    assert said.count("seislvl: compiling the forward kernel (once") == 1
    assert "it compiles in this one" not in said  # compiling.elsewhere left the cache empty
    second = subprocess.run(
        [sys.executable, "-c", _CHECK], env=env, capture_output=True, text=True, timeout=600
    )
    assert second.returncode == 0 and second.stdout.strip() == "READY"
    assert "compiling" not in second.stderr


def test_a_first_run_gives_the_bits_of_the_cached_kernel(first_run):
    """The first run's answers are bit for bit those of this process, which loaded the kernel
    from the cache: the process that compiles the kernel is not the one that answers.  (The
    code compiled in the calling process rounded the last bits otherwise on most of these
    draws.)"""
    _, status, said, out = first_run
    assert status == 0, said
    np.testing.assert_array_equal(np.load(out), answers())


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


def test_a_stopped_compile_has_nothing_to_wait_for():
    """``stop()`` ends the process and leaves nothing to wait for (what a later call of the
    kernel then does: ``tests/test_compile.py``, a stopped background compile)."""
    from seislvl.ground.warm import BackgroundCompile

    job = BackgroundCompile(subprocess.Popen([sys.executable, "-c", "import time; time.sleep(60)"]))
    assert job.running
    job.stop()
    assert not job.running and job.returncode is not None and job.wait() == 0.0
