import os

import matplotlib

matplotlib.use("Agg")

import pytest

from seislvl.data import DATA_ENV, INSIGHT_FILES, find_data_dir
from seislvl.model import get_preset


@pytest.fixture
def fig13():
    return get_preset("fig13").config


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
        if os.environ.get("CI", "").lower() == "true":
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
