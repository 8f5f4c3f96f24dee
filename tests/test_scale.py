"""Dask is an optional extra: without it, a --dask request says what to install."""

import sys

import pytest

from seislvl.errors import ConfigError
from seislvl.scale import dask_client


def test_missing_dask_names_the_extra(monkeypatch):
    monkeypatch.setitem(sys.modules, "distributed", None)  # import raises ImportError
    with pytest.raises(ConfigError, match=r"seislvl\[dask\]"), dask_client("local"):
        pass


def test_malformed_local_spec_is_refused():
    with pytest.raises(ConfigError, match="local:N"), dask_client("local:zero"):
        pass
