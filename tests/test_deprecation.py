"""Old forms that still work for one release (:mod:`seislvl.deprecation`): they give the
same answer as the new ones and a warning naming the new form."""

import numpy as np
import pytest

from seislvl.deprecation import keyword_only, renamed_attribute
from seislvl.errors import SeislvlDeprecationWarning


def test_keyword_only_takes_the_old_positions_and_warns():
    @keyword_only("b", "c")
    def f(a, *, b, c=3):
        return a, b, c

    assert f(1, b=2) == (1, 2, 3)
    with pytest.warns(SeislvlDeprecationWarning, match="b= by keyword"):
        assert f(1, 2) == (1, 2, 3)
    with pytest.warns(SeislvlDeprecationWarning, match="b=, c= by keyword"):
        assert f(1, 2, 4) == (1, 2, 4)


def test_renamed_attributes_warn_and_give_the_new_value(fig13):
    from seislvl.ground import monte_carlo

    r = monte_carlo(fig13, (45.4, 45.4), draws=2000, seed=0, progress=False)
    with pytest.warns(SeislvlDeprecationWarning, match="MonteCarloResult.freq_hz"):
        old = r.freq_hz
    assert old is r.horizontal_frequencies_hz and old.shape == (r.chi2.size, 2)

    class Thing:
        new = np.arange(3)

        @property
        def old(self):
            return renamed_attribute(self, "old", "new")

    with pytest.warns(SeislvlDeprecationWarning, match=r"Thing\.old is deprecated: use Thing\.new"):
        assert Thing().old is Thing.new
