import matplotlib

matplotlib.use("Agg")

import pytest

from seislvl.presets import get_preset


@pytest.fixture
def fig13():
    return get_preset("fig13").config
