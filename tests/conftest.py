import matplotlib

matplotlib.use("Agg")

import pytest  # noqa: E402

from seislvl.presets import get_preset  # noqa: E402


@pytest.fixture
def fig13():
    return get_preset("fig13").config
