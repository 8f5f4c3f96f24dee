import importlib
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import pytest

from seislvl.data import DATA_ENV, INSIGHT_FILES, find_data_dir
from seislvl.model import get_preset

#: The run's first run of the forward kernel (:func:`pytest_sessionstart`): its process, the
#: files of its messages and answers, or absent when the kernel was in Numba's disk cache.
_FIRST_RUN: dict = {}


def pytest_sessionstart(session):
    """With the kernel not yet in Numba's disk cache (a fresh install), start a first run of
    it (``tests/first_run.py``) while the first tests run: it compiles the kernel once, as
    any first call does (in a process of its own), and loads it from the cache.

    The first test that calls the kernel waits for it (as for a
    :class:`seislvl.ground.warm.BackgroundCompile`) and loads the kernel from the cache, as
    every later one does; ``test_warm`` checks this very run instead of compiling the kernel
    a second time into an empty cache of its own.
    """
    from seislvl.ground.kernel import is_compiled
    from seislvl.ground.warm import BackgroundCompile

    if is_compiled():
        return
    folder = Path(tempfile.mkdtemp(prefix="seislvl-first-run-"))
    log = (folder / "stderr.txt").open("w+")
    job = BackgroundCompile(first_run_process(folder / "answers.npy", stderr=log))
    _FIRST_RUN.update(job=job, log=log, folder=folder)


def first_run_process(out: Path, *, env: dict | None = None, stderr=None) -> subprocess.Popen:
    """``tests/first_run.py`` in a process of its own, writing its answers into ``out``."""
    script = Path(__file__).with_name("first_run.py")
    return subprocess.Popen(
        [sys.executable, str(script), str(out)],
        env=env, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=stderr,
    )  # fmt: skip


def pytest_sessionfinish(session):
    if _FIRST_RUN:
        _FIRST_RUN["job"].stop()
        _FIRST_RUN["log"].close()
        shutil.rmtree(_FIRST_RUN["folder"], ignore_errors=True)


@pytest.fixture(scope="session")
def session_first_run() -> tuple[int, str, Path] | None:
    """The run's own first run of the kernel (:func:`pytest_sessionstart`), waited for: its
    exit status, its messages and the file of its answers; None when the kernel was cached
    before the run began."""
    if not _FIRST_RUN:
        return None
    job, log = _FIRST_RUN["job"], _FIRST_RUN["log"]
    job.wait()
    log.seek(0)
    return job.returncode, log.read(), _FIRST_RUN["folder"] / "answers.npy"


@pytest.fixture
def fig13():
    return get_preset("fig13").config


#: The series-law tripod: rigid vertical links, the CoG in the attachment plane, isotropic
#: inertia and near-massless legs, so each leg is kh_p, kh_g and C_g / L^2 in series.
SERIES = {"length": 0.1, "kh_p": 8e5, "kh_g": 3e5, "c_g": 2e4}


@pytest.fixture
def series_tripod():
    """The series-law configuration of :data:`SERIES` (LVLConfig)."""
    import math

    from seislvl.model import LVLConfig

    return LVLConfig(
        leg_lengths_m=(SERIES["length"],) * 3,
        kh_p=SERIES["kh_p"],
        kh_g=SERIES["kh_g"],
        c_g=SERIES["c_g"],
        kv_g=math.inf,
        kv_p=math.inf,
        cg_height_m=0.0,
        total_inertia_kg_m2=((0.24, 0.0, 0.0), (0.0, 0.24, 0.0), (0.0, 0.0, 0.108)),
        leg_masses_kg=(1e-5,) * 3,
    )


def _under_ci() -> bool:
    return os.environ.get("CI", "").lower() == "true"


def require(module: str):
    """Import an optional test dependency (e.g. ``distributed`` of the ``test`` extra).

    The ``test`` extra installs it, so under ``CI=true`` a missing module fails the test;
    elsewhere the test is skipped, saying what to install.
    """
    try:
        return importlib.import_module(module)
    except ImportError as exc:
        msg = f"{module} is not installed ({exc}); pip install '.[test]'"
        if _under_ci():
            pytest.fail(msg)
        pytest.skip(msg, allow_module_level=True)  # also when called at import time


def insight_path(role: str):
    """Path of a real InSight file (roles of ``seislvl.data.INSIGHT_FILES``), found as the
    package finds it (``SEISLVL_DATA``, then the repository's ../shared/data/insight).

    Under ``CI=true``, where ../shared is always present, a missing file fails the test;
    elsewhere the test is skipped, saying why.
    """
    name = INSIGHT_FILES[role]
    d = find_data_dir()
    path = d.file(name) if d is not None else None
    if path is None:
        where = f"{d.path} (from {d.source})" if d is not None else "no data folder"
        msg = f"InSight file {name} not found: {where}; set {DATA_ENV} or provide ../shared"
        if _under_ci():
            pytest.fail(msg)
        pytest.skip(msg)
    return path


@pytest.fixture
def vbb_inventory_path():
    return insight_path("vbb_inventory")


@pytest.fixture
def vbb_record_path():
    return insight_path("vbb_record")


@pytest.fixture
def sp_resp_path():
    return insight_path("sp_resp")
