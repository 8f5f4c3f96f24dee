"""The kernel's one-off compilation is said, timed and made at a lower optimisation level
(seislvl.ground.compile)."""

import importlib.util
import sys

import pytest
from numba.core import config

from seislvl.ground.compile import KERNEL_OPT_LEVEL, compiling, is_cached

SOURCE = """
import numba

@numba.njit(cache=True)
def twice(x):
    return 2.0 * x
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
