"""Paper values are stored once, as printed, with their source and the tolerance the print
allows (seislvl.report.published)."""

import math

import pytest

from seislvl.errors import ConfigError
from seislvl.model import TABLE1, validation_ladder
from seislvl.report import (
    PUBLISHED,
    STATEMENTS,
    PaperValue,
    ladder_value,
    paper_value,
    statement,
    table1_value,
)
from seislvl.report.published import half_unit


@pytest.mark.parametrize(
    ("printed", "half"),
    [("45.4", 0.05), ("15", 0.5), ("0.35", 0.005), ("1548", 0.5), ("8e5", 5e4), ("1.4e3", 50)],
)
def test_half_unit_of_the_last_printed_digit(printed, half):
    assert half_unit(printed) == pytest.approx(half)


def test_half_unit_refuses_text():
    with pytest.raises(ConfigError, match="decimal number"):
        half_unit("about 10")


def test_value_tolerance_and_agreement():
    v = PaperValue("x", "45.4", "Hz", "Table 1 row 1")
    assert v.value == 45.4 and v.tolerance == pytest.approx(0.05)
    assert v.agrees(45.44) and not v.agrees(45.5) and not v.agrees(math.nan)
    stated = PaperValue("y", "45.4", "Hz", "Table 1", uncertainty=0.3, uncertainty_source="s")
    assert (
        stated.tolerance == 0.3
        and stated.agrees(45.17)
        and "+-0.3 Hz (s)" in (stated.tolerance_note)
    )
    # a single paper value against the span of two model values (e.g. two bands)
    assert v.agrees((45.0, 46.0)) and not v.agrees((46.0, 47.0))


def test_range_values():
    r = PaperValue("r", "5e2-1.4e3", "N m/rad", "Sect. 5.1.1")
    assert r.is_range and r.value == (500.0, 1400.0)
    assert r.tolerance == (pytest.approx(50.0), pytest.approx(50.0))
    assert r.agrees((521.0, 1360.0)) and not r.agrees((521.0, 1337.0))
    assert not r.agrees(900.0)  # a range needs a range


def test_every_published_value_parses_and_names_its_source():
    for key, v in PUBLISHED.items():
        assert v.key == key and v.source and v.unit is not None
        assert v.value is not None and v.tolerance is not None
        assert v.to_dict()["printed"] == v.printed
    for key, s in STATEMENTS.items():
        assert s.key == key and s.text and s.source


def test_table1_values_come_from_the_model_table():
    for row in TABLE1:
        fx = table1_value(row.number, "fx_hz")
        assert fx.value == row.fx_hz and fx.tolerance == 0.3  # Sect. 3.4 uncertainty
        tilt = table1_value(row.number, "tilt_x_deg")
        assert tilt.value == row.tilt_x_deg
    assert table1_value(2, "tilt_x_deg").tolerance == 0.5  # printed "15"
    assert table1_value(5, "tilt_x_deg").tolerance == pytest.approx(0.05)  # printed "12.9"
    assert "SP axes" in table1_value(6, "fy_hz").source
    with pytest.raises(ConfigError, match="1-6"):
        table1_value(7, "fx_hz")
    with pytest.raises(ConfigError, match="fx_hz"):
        table1_value(1, "mass")


def test_ladder_values_come_from_the_steps():
    steps = {s.key: s for s in validation_ladder()}
    assert ladder_value(steps["b"]).printed == "119.7"
    assert ladder_value(steps["c"]).value == steps["c"].paper_hz
    with pytest.raises(ConfigError, match="printed frequency"):
        ladder_value(steps["a"])


def test_unknown_keys_list_the_known_ones():
    with pytest.raises(ConfigError, match=r"poulos_davis\.ratio"):
        paper_value("nope")
    with pytest.raises(ConfigError, match=r"sect6\.decimation"):
        statement("nope")
