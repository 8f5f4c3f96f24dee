"""The kernel's one-off compilation is said, timed and made at a lower optimisation level
(seislvl.ground.compile)."""

import importlib.util
import subprocess
import sys

import pytest
from numba.core import config

from seislvl.ground.compile import (
    KERNEL_OPT_LEVEL,
    compiling,
    expect_background_compile,
    is_cached,
)

SOURCE = """
import numba

@numba.njit(cache=True)
def twice(x):
    return 2.0 * x


@numba.njit(cache=True)
def thrice(x):
    return 3.0 * x
"""


@pytest.fixture
def fresh(tmp_path, monkeypatch):
    """A cache=True function in a module of its own, with its own empty cache folder."""
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path / "cache"))
    monkeypatch.setattr(config, "CACHE_DIR", str(tmp_path / "cache"))
    path = tmp_path / "tiny_kernel.py"
    path.write_text(SOURCE)
    spec = importlib.util.spec_from_file_location("tiny_kernel", path)
    module = importlib.util.module_from_spec(spec)
    sys.modules["tiny_kernel"] = module  # importable, as Numba's cache needs when it loads
    spec.loader.exec_module(module)
    yield module.twice
    sys.modules.pop("tiny_kernel", None)


def test_a_first_compile_is_said_and_timed_and_the_level_restored(fresh, capsys, monkeypatch):
    monkeypatch.delenv("NUMBA_OPT", raising=False)
    before = int(config.OPT)
    assert not is_cached(fresh)
    seen = []
    with compiling(fresh, "the tiny kernel"):
        seen.append(int(config.OPT))
        assert fresh(2.0) == 4.0
    err = capsys.readouterr().err
    assert "compiling the tiny kernel (once: it is cached in" in err
    assert "the tiny kernel compiled in" in err
    assert seen == [KERNEL_OPT_LEVEL] and int(config.OPT) == before
    assert is_cached(fresh)  # the index is on disk now
    with compiling(fresh, "the tiny kernel"):  # compiled: nothing to say
        fresh(3.0)
    assert capsys.readouterr().err == ""


def test_numba_opt_set_by_the_user_is_kept(fresh, capsys, monkeypatch):
    monkeypatch.setenv("NUMBA_OPT", "3")
    before = int(config.OPT)
    with compiling(fresh):
        seen = int(config.OPT)
        fresh(1.0)
    assert seen == before and "compiled in" in capsys.readouterr().err


class _CompileElsewhere:
    """A compilation in another process (as :mod:`seislvl.ground.warm` starts one): a Python
    that imports the same module file and calls the function, filling the shared cache."""

    def __init__(self, dispatcher):
        self.path = dispatcher.py_func.__code__.co_filename
        self.waited = 0

    def wait(self):
        code = (
            "import importlib.util as u, sys; s = u.spec_from_file_location('tiny_kernel', "
            f"{self.path!r}); m = u.module_from_spec(s); sys.modules['tiny_kernel'] = m; "
            "s.loader.exec_module(m); m.twice(1.0)"
        )
        if not self.waited:  # a process that has ended returns at once
            subprocess.run([sys.executable, "-c", code], check=True, timeout=300)
        self.waited += 1
        return 0.0


def test_a_first_call_waits_for_a_compile_elsewhere_and_loads_its_cache(fresh, capsys):
    """With a compilation of the same function expected from another process
    (``expect_background_compile``), the first call waits for it and loads the machine code
    it cached: nothing is compiled here.  A compilation into another cache folder is not
    waited for."""
    job, elsewhere = _CompileElsewhere(fresh), _CompileElsewhere(fresh)
    expect_background_compile(elsewhere, cache_path=fresh.stats.cache_path + "-another")
    expect_background_compile(job, cache_path=fresh.stats.cache_path)
    assert not is_cached(fresh)
    with compiling(fresh, "the tiny kernel"):
        assert fresh(2.0) == 4.0
    err = capsys.readouterr().err
    assert job.waited == 1 and "waiting for the tiny kernel to compile in another process" in err
    assert "compiling the tiny kernel" not in err
    assert sum(fresh.stats.cache_hits.values()) == 1 and not fresh.stats.cache_misses
    with compiling(fresh, "the tiny kernel"):  # waited for once: nothing more to wait for
        fresh(3.0)
    assert job.waited == 1 and capsys.readouterr().err == ""
    assert elsewhere.waited == 0  # it fills another folder
    with compiling(fresh, "the tiny kernel"):
        fresh(4.0)
    assert elsewhere.waited == 0


def test_a_function_cached_already_does_not_use_up_the_wait(fresh, capsys):
    """The compilation elsewhere has cached one function and goes on with the others: a call
    of the cached one loads it without waiting, and the wait is kept for the next uncached
    function of the same folder."""
    job = _CompileElsewhere(fresh)
    expect_background_compile(job, cache_path=fresh.stats.cache_path)
    job.wait()  # as if it had cached ``twice`` and were compiling the next function
    with compiling(fresh, "the tiny kernel"):
        fresh(1.0)
    assert job.waited == 1 and capsys.readouterr().err == ""
    thrice = fresh.py_func.__globals__["thrice"]  # the same module: the same cache folder
    with compiling(thrice, "the other tiny kernel"):
        assert thrice(1.0) == 3.0
    err = capsys.readouterr().err
    assert job.waited == 2 and "waiting for the other tiny kernel to compile" in err


def test_a_compile_elsewhere_is_loaded_here(fresh, capsys):
    """Given ``elsewhere`` (a compilation in a process of its own), a cache miss runs it and
    the call loads what it cached: it compiles nothing here and says nothing of its own."""
    job = _CompileElsewhere(fresh)
    with compiling(fresh, "the tiny kernel", elsewhere=lambda: job.wait() or 0):
        assert fresh(2.0) == 4.0
    assert job.waited == 1 and capsys.readouterr().err == ""
    assert sum(fresh.stats.cache_hits.values()) == 1 and not fresh.stats.cache_misses
    with compiling(fresh, "the tiny kernel", elsewhere=lambda: job.wait() or 0):
        fresh(3.0)  # compiled: nothing to run elsewhere
    assert job.waited == 1


def test_a_compile_elsewhere_that_caches_nothing_compiles_here(fresh, capsys):
    """``elsewhere`` failed (exit status 3, the cache still empty): the call says so and
    compiles here, as without it."""
    with compiling(fresh, "the tiny kernel", elsewhere=lambda: 3):
        assert fresh(2.0) == 4.0
    err = capsys.readouterr().err
    assert "after compiling in a process of its own (exit status 3): it compiles in this" in err
    assert "compiling the tiny kernel (once" in err and is_cached(fresh)


def test_an_index_of_an_older_source_is_not_cached(fresh):
    """Numba ignores an index written for an older version of the source file (and compiles
    again): ``is_cached`` says so too for a process that imports the edited file, so that
    the compilation is said (and, given ``elsewhere``, made in a process of its own)."""
    fresh(1.0)
    assert is_cached(fresh)
    source = fresh.py_func.__code__.co_filename
    with open(source, "a") as f:
        f.write("\n# edited\n")
    spec = importlib.util.spec_from_file_location("tiny_kernel", source)
    edited = importlib.util.module_from_spec(spec)
    sys.modules["tiny_kernel"] = edited
    spec.loader.exec_module(edited)
    assert not is_cached(edited.twice)
    edited.twice(1.0)  # compiled again, for the file as it is now
    assert is_cached(edited.twice)


def test_two_first_calls_at_once_compile_elsewhere_once(fresh, capsys):
    """Two threads reach the first call together: one runs ``elsewhere``, the other waits for
    it and loads the cache (two processes of their own would compile the same code twice)."""
    import threading

    job, calls = _CompileElsewhere(fresh), []

    def elsewhere():
        calls.append(threading.get_ident())
        return job.wait() or 0

    start = threading.Barrier(2)
    results = []

    def first_call():
        start.wait()
        with compiling(fresh, "the tiny kernel", elsewhere=elsewhere):
            results.append(fresh(2.0))

    threads = [threading.Thread(target=first_call) for _ in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert len(calls) == 1 and results == [4.0, 4.0]
    assert "compiling the tiny kernel" not in capsys.readouterr().err


class _Stopped:
    """A background compilation that was stopped before it cached anything."""

    running = False

    def wait(self):
        return 0.0


def test_a_stopped_background_compile_leaves_the_call_to_elsewhere(fresh, capsys):
    """The expected compilation was stopped (or failed): the call does not say it waits, and
    compiles in a process of its own, as without it."""
    expect_background_compile(_Stopped(), cache_path=fresh.stats.cache_path)
    job = _CompileElsewhere(fresh)
    with compiling(fresh, "the tiny kernel", elsewhere=lambda: job.wait() or 0):
        assert fresh(2.0) == 4.0
    err = capsys.readouterr().err
    assert job.waited == 1 and "waiting" not in err and "compiling the tiny kernel" not in err


def test_a_child_process_imports_this_copy_of_the_package(tmp_path):
    """A process that imported seislvl from a copy of its own (a folder put first on
    ``sys.path``) gives its compiling child that copy too (``python_child_environment``)."""
    import shutil
    from pathlib import Path

    import seislvl

    copy = tmp_path / "other"
    shutil.copytree(Path(seislvl.__file__).parent, copy / "seislvl",
                    ignore=shutil.ignore_patterns("__pycache__", "*.nb[ic]"))  # fmt: skip
    code = (
        f"import sys; sys.path.insert(0, {str(copy)!r}); import subprocess, seislvl; "
        "from seislvl.ground.compile import python_child_environment as env; "
        "print(seislvl.__file__); sys.stdout.flush(); "
        "subprocess.run([sys.executable, '-c', 'import seislvl; print(seislvl.__file__)'], "
        "env=env())"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    parent, child = done.stdout.split()
    assert parent == child and parent.startswith(str(copy))


def test_an_interrupted_compile_is_not_said_to_be_compiled(fresh, capsys):
    """The block ends before the function compiled (Ctrl-C, say): the message says so, not
    "compiled in"."""

    class Interrupted(Exception):
        pass

    with pytest.raises(Interrupted), compiling(fresh, "the tiny kernel"):
        raise Interrupted
    err = capsys.readouterr().err
    assert "the tiny kernel not compiled: stopped after" in err and "compiled in" not in err


def test_the_kernel_compiles_elsewhere_unless_this_process_compiles_it():
    """``kernel_elsewhere`` gives a compilation in a process of its own for a cache folder;
    none without a folder, and none in the process that compiles the kernel for the others
    (``compile_here``, set in a process of its own here: it lasts for the process)."""
    code = (
        "from seislvl.ground.compile import compile_here, kernel_elsewhere as where\n"
        "assert callable(where('/some/cache')) and where('') is None\n"
        "compile_here()\n"
        "assert where('/some/cache') is None\n"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
