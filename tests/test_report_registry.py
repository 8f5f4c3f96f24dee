"""The registry of sections: names, order, stages, and a helpful error for an unknown name
(seislvl.report.registry)."""

import pytest

from seislvl.errors import ConfigError
from seislvl.report import SECTIONS, STAGES, section_names, select_sections


def test_names_are_unique_and_in_report_order():
    names = section_names()
    assert len(set(names)) == len(names) == len(SECTIONS)
    assert names[0] == "table1" and "resonance" in names and "layout-sensitivity" in names
    assert all(s.stage in STAGES for s in SECTIONS)
    stages = [STAGES.index(s.stage) for s in SECTIONS]
    assert stages == sorted(stages)  # the table of contents follows the stages


def test_selection_keeps_report_order_and_each_once():
    from seislvl.defaults import ON_REQUEST_SECTIONS

    assert select_sections(None) == tuple(s for s in SECTIONS if s.name not in ON_REQUEST_SECTIONS)
    assert ON_REQUEST_SECTIONS == ("instrument",) and select_sections(["instrument"])
    got = select_sections(["inversion", "table1", "inversion"])
    assert [s.name for s in got] == ["table1", "inversion"]
    assert [s.name for s in select_sections("ground")] == ["ground"]


def test_unknown_name_lists_the_valid_ones():
    with pytest.raises(ConfigError) as err:
        select_sections(["table1", "fig99"])
    assert "fig99" in str(err.value)
    for name in section_names():
        assert name in str(err.value)
    with pytest.raises(ConfigError, match="one or more of"):
        select_sections([])
