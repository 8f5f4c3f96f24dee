"""Table 2 and the leg-length laws between its ends (Sects. 2, 4.1 and 4.2)."""

import math

import numpy as np
import pytest

from seislvl.errors import ConfigError
from seislvl.model import (
    KH_P_EXTRACTED_N_M,
    KH_P_RETRACTED_N_M,
    LEG_LENGTH_MAX_M,
    LEG_LENGTH_MIN_M,
    check_leg_length,
    kh_p_from_length,
    leg_mass_from_length,
)


def test_stroke_is_59_mm():
    assert LEG_LENGTH_MAX_M - LEG_LENGTH_MIN_M == pytest.approx(0.059, abs=1e-12)
    assert LEG_LENGTH_MAX_M == pytest.approx(0.1345)


def test_length_laws_hit_table2_ends():
    assert leg_mass_from_length(LEG_LENGTH_MIN_M) == pytest.approx(0.052)
    assert leg_mass_from_length(LEG_LENGTH_MAX_M) == pytest.approx(0.098)
    assert kh_p_from_length(LEG_LENGTH_MIN_M) == pytest.approx(KH_P_RETRACTED_N_M)
    assert kh_p_from_length(LEG_LENGTH_MAX_M) == pytest.approx(KH_P_EXTRACTED_N_M)


def test_linear_kh_p_law_against_mean_extraction_value():
    """Sect. 4.2 quotes kh_p = 7.9e5 N/m for "a mean extraction".

    The linear law reaches 7.9e5 N/m at L = 107.4 mm (54 % of the stroke) and gives
    8.25e5 N/m at half stroke, 4.4 % above the quoted value.
    """
    assert kh_p_from_length(0.0755 + 0.059 * 4.6 / 8.5) == pytest.approx(7.9e5, rel=1e-12)
    assert kh_p_from_length(0.0755 + 0.0295) == pytest.approx(8.25e5, rel=1e-12)


def test_laws_are_monotone():
    lengths = np.linspace(LEG_LENGTH_MIN_M, LEG_LENGTH_MAX_M, 20)
    assert np.all(np.diff([leg_mass_from_length(x) for x in lengths]) > 0)
    assert np.all(np.diff([kh_p_from_length(x) for x in lengths]) < 0)


def test_leg_length_check_names_the_field():
    assert check_leg_length(LEG_LENGTH_MAX_M + 1e-13, "x") == LEG_LENGTH_MAX_M + 1e-13
    for bad in (LEG_LENGTH_MIN_M - 1e-9, LEG_LENGTH_MAX_M + 1e-9, math.nan, math.inf):
        with pytest.raises(ConfigError, match="leg_lengths_m\\[2\\]"):
            check_leg_length(bad, "leg_lengths_m[2]")
    with pytest.raises(ConfigError, match="leg_length_m"):
        leg_mass_from_length(0.2)
